#!/usr/bin/env python3
"""Run an SSP system of FMI 2.0 Co-Simulation FMUs with fmpy's low-level ``FMU2Slave`` API.

This is the second implementation of the Rust master (crate ``cosim-master``, binary ``cosim``):
it performs the same FMI calls in the same order with the same arguments, so the two results
agree bit for bit (the tests allow 1e-12). The semantics, shared with ``cosim``:

* **Time grid.** ``n = round((stop - start) / H)`` steps; ``t_k = start + k*H`` (a product, never
  an accumulated sum) and the last point is ``stop`` exactly. Step ``k`` is
  ``doStep(t_k, t_{k+1} - t_k)``.
* **Initialization.** For every component in ``.ssd`` order: instantiate,
  ``setupExperiment(start, stop)``, set parameters (SSP bindings, then ``--param`` overrides).
  Then for every component ``enterInitializationMode``; propagate the connections in dependency
  order; ``exitInitializationMode`` for every component; propagate again; record ``t_0``.
* **Propagation in dependency order** (Gauss-Seidel): a variable graph with an edge for every
  connection (output -> input) and for every ``ModelStructure`` output dependency inside an FMU
  (input -> output; an output without a ``dependencies`` attribute depends on every input) is
  sorted topologically; each connection is transferred (get the output, set the input) in the
  order of its source output. An algebraic loop is an error.
* **Gauss-Seidel step** (default): ``doStep`` every component over ``[t_k, t_{k+1}]``, then
  propagate in dependency order and record ``t_{k+1}``.
* **Jacobi step** (``--algorithm jacobi``, libcosim's scheme): ``doStep`` every component, read
  every output, record, then set every input from the values read; each connection delays its
  signal by one step.
* **Record.** ``time`` then ``<component>.<variable>`` for every output, ``.ssd`` component order
  then ``modelDescription.xml`` order, floats as ``repr`` (see :mod:`fsmc_tools.results`).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402

from fsmc_tools.results import CsvWriter  # noqa: E402
from fsmc_tools.ssp import SspError, System, load_system  # noqa: E402

ALGORITHMS = ("gauss-seidel", "jacobi")


class MasterError(Exception):
    """A run that cannot proceed; the message says what to fix."""


@dataclass
class Instance:
    """One component: its FMU, model description and the value references we use."""

    name: str
    md: object
    slave: FMU2Slave
    variables: dict  # name -> fmpy ScalarVariable
    outputs: list  # output ScalarVariables in modelDescription order
    inputs: list  # input ScalarVariables in modelDescription order
    # output name -> set of input names it depends on
    depends: dict[str, set[str]] = field(default_factory=dict)

    def var(self, name: str):
        try:
            return self.variables[name]
        except KeyError:
            close = [v for v in self.variables if v.lower() == name.lower()]
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise MasterError(f"component {self.name!r} ({self.md.modelName}) has no variable "
                              f"{name!r}{hint}") from None

    def get(self, v):
        t = v.type
        if t == "Real":
            return self.slave.getReal([v.valueReference])[0]
        if t in ("Integer", "Enumeration"):
            return self.slave.getInteger([v.valueReference])[0]
        if t == "Boolean":
            return bool(self.slave.getBoolean([v.valueReference])[0])
        return self.slave.getString([v.valueReference])[0].decode()

    def set(self, v, value) -> None:
        t = v.type
        if t == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif t in ("Integer", "Enumeration"):
            self.slave.setInteger([v.valueReference], [int(value)])
        elif t == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        else:
            self.slave.setString([v.valueReference], [str(value).encode()])


def parse_override(text: str) -> tuple[str, str, str]:
    """``component.variable=value`` -> (component, variable, value text)."""
    if "=" not in text or "." not in text.split("=", 1)[0]:
        raise MasterError(f"--param {text!r}: expected <component>.<variable>=<value>")
    key, value = text.split("=", 1)
    comp, var = key.split(".", 1)
    return comp, var, value


def convert(text: str, type_: str, where: str):
    try:
        if type_ == "Real":
            return float(text)
        if type_ in ("Integer", "Enumeration"):
            return int(text)
        if type_ == "Boolean":
            if text.lower() in ("true", "1"):
                return True
            if text.lower() in ("false", "0"):
                return False
            raise ValueError(text)
        return text
    except ValueError:
        raise MasterError(f"{where}: {text!r} is not a valid {type_}") from None


class Master:
    """A loaded system, ready to run (see the module docstring for the semantics)."""

    def __init__(self, system: System, workdir: Path):
        self.system = system
        self.instances: list[Instance] = []
        self._extracted: dict[Path, tuple[object, Path]] = {}
        for comp in system.components:
            if not comp.source.exists():
                raise MasterError(f"component {comp.name!r}: FMU {comp.source} not found "
                                  "(run scripts/build-fmus first)")
            if comp.source not in self._extracted:
                md = read_model_description(str(comp.source))
                if md.coSimulation is None:
                    raise MasterError(f"{comp.source}: not a Co-Simulation FMU")
                unzip = (Path(extract(str(comp.source), unzipdir=str(workdir / comp.name)))
                         if comp.source.is_file() else comp.source)
                self._extracted[comp.source] = (md, unzip)
            md, unzip = self._extracted[comp.source]
            slave = FMU2Slave(guid=md.guid, unzipDirectory=str(unzip),
                              modelIdentifier=md.coSimulation.modelIdentifier,
                              instanceName=comp.name)
            variables = {v.name: v for v in md.modelVariables}
            outputs = [v for v in md.modelVariables if v.causality == "output"]
            inputs = [v for v in md.modelVariables if v.causality == "input"]
            inst = Instance(comp.name, md, slave, variables, outputs, inputs)
            input_names = {v.name for v in inputs}
            listed = {u.variable.name: u for u in md.outputs}
            for v in outputs:
                u = listed.get(v.name)
                if u is None or u.dependencies is None:
                    inst.depends[v.name] = set(input_names)
                else:
                    inst.depends[v.name] = {d.name for d in u.dependencies
                                            if d.name in input_names}
            self.instances.append(inst)
        self.by_name = {i.name: i for i in self.instances}
        self.connections = self._resolve_connections()
        self.order = self._dependency_order()

    # --- wiring ---------------------------------------------------------------------------------
    def _resolve_connections(self):
        out = []
        for c in self.system.connections:
            src, dst = self.by_name[c.start_element], self.by_name[c.end_element]
            sv, dv = src.var(c.start_connector), dst.var(c.end_connector)
            if sv.causality != "output":
                raise MasterError(f"connection {c.start_element}.{c.start_connector} -> "
                                  f"{c.end_element}.{c.end_connector}: the start is not an output "
                                  f"(causality {sv.causality})")
            if dv.causality != "input":
                raise MasterError(f"connection {c.start_element}.{c.start_connector} -> "
                                  f"{c.end_element}.{c.end_connector}: the end is not an input "
                                  f"(causality {dv.causality})")
            out.append((src, sv, dst, dv))
        return out

    def _dependency_order(self):
        """Connections sorted so that every input is set before an output depending on it is
        read (Kahn's algorithm on the variable graph, ties broken by .ssd order)."""
        nodes: list[tuple[str, str]] = []
        index: dict[tuple[str, str], int] = {}

        def node(key):
            if key not in index:
                index[key] = len(nodes)
                nodes.append(key)
            return index[key]

        edges: dict[int, list[int]] = {}
        for inst in self.instances:
            for v in inst.inputs:
                node((inst.name, v.name))
            for v in inst.outputs:
                node((inst.name, v.name))
        for inst in self.instances:
            for out, ins in inst.depends.items():
                for i in sorted(ins, key=lambda n: index[(inst.name, n)]):
                    edges.setdefault(index[(inst.name, i)], []).append(index[(inst.name, out)])
        for src, sv, dst, dv in self.connections:
            edges.setdefault(index[(src.name, sv.name)], []).append(index[(dst.name, dv.name)])
        indeg = [0] * len(nodes)
        for a, bs in edges.items():
            for b in bs:
                indeg[b] += 1
        ready = sorted(i for i in range(len(nodes)) if indeg[i] == 0)
        rank: dict[int, int] = {}
        while ready:
            n = ready.pop(0)
            rank[n] = len(rank)
            for b in edges.get(n, []):
                indeg[b] -= 1
                if indeg[b] == 0:
                    ready.append(b)
                    ready.sort()
        if len(rank) < len(nodes):
            loop = [f"{nodes[i][0]}.{nodes[i][1]}" for i in range(len(nodes)) if i not in rank]
            raise MasterError("algebraic loop through " + ", ".join(loop) +
                              " (declare exact ModelStructure dependencies, or use "
                              "--algorithm jacobi)")
        return sorted(self.connections, key=lambda c: rank[index[(c[0].name, c[1].name)]])

    # --- phases --------------------------------------------------------------------------------
    def columns(self) -> list[str]:
        return [f"{i.name}.{v.name}" for i in self.instances for v in i.outputs]

    def record(self) -> list:
        return [i.get(v) for i in self.instances for v in i.outputs]

    def propagate(self) -> None:
        for src, sv, dst, dv in self.order:
            dst.set(dv, src.get(sv))

    def _parameters(self, overrides: list[str]) -> list[tuple[Instance, object, object]]:
        todo = []
        for p in self.system.parameters:
            inst = self.by_name[p.component]
            todo.append((inst, inst.var(p.name), p.value))
        for text in overrides:
            comp, var, value = parse_override(text)
            if comp not in self.by_name:
                raise MasterError(f"--param {text!r}: no component {comp!r} (components: "
                                  f"{', '.join(self.by_name)})")
            inst = self.by_name[comp]
            v = inst.var(var)
            todo.append((inst, v, convert(value, v.type, f"--param {text!r}")))
        return todo

    def run(self, output: Path, algorithm: str = "gauss-seidel", step: float | None = None,
            stop: float | None = None, overrides: list[str] = ()) -> int:
        """Run and write ``output``; returns the number of steps taken."""
        if algorithm not in ALGORITHMS:
            raise MasterError(f"unknown algorithm {algorithm!r} (use one of {ALGORITHMS})")
        t0 = self.system.start_time
        h = step if step is not None else self.system.step_size
        t_end = stop if stop is not None else self.system.stop_time
        if h is None or not h > 0:
            raise MasterError(f"{self.system.ssd_path}: no step size (give --step or an "
                              "osp:FixedStepAlgorithm baseStepSize)")
        if t_end is None or not t_end > t0:
            raise MasterError(f"{self.system.ssd_path}: no stop time after the start time (give "
                              "--stop or a DefaultExperiment stopTime)")
        n = max(1, round((t_end - t0) / h))
        grid = [t0 + k * h for k in range(n)] + [t_end]
        params = self._parameters(list(overrides))
        started = []
        try:
            for inst in self.instances:
                inst.slave.instantiate()
                started.append(inst)
                inst.slave.setupExperiment(startTime=t0, stopTime=t_end)
            for inst, v, value in params:
                inst.set(v, value)
            for inst in self.instances:
                inst.slave.enterInitializationMode()
            self.propagate()
            for inst in self.instances:
                inst.slave.exitInitializationMode()
            self.propagate()
            with CsvWriter(output, self.columns()) as csv_out:
                csv_out.row(t0, self.record())
                for k in range(n):
                    tk, hk = grid[k], grid[k + 1] - grid[k]
                    for inst in self.instances:
                        try:
                            inst.slave.doStep(tk, hk)
                        except Exception as err:
                            raise MasterError(f"{inst.name}: doStep({tk!r}, {hk!r}) failed: "
                                              f"{err}") from err
                    if algorithm == "gauss-seidel":
                        self.propagate()
                        csv_out.row(grid[k + 1], self.record())
                    else:
                        values = [src.get(sv) for src, sv, _, _ in self.connections]
                        csv_out.row(grid[k + 1], self.record())
                        for (_, _, dst, dv), value in zip(self.connections, values):
                            dst.set(dv, value)
            for inst in self.instances:
                inst.slave.terminate()
        finally:
            for inst in started:
                inst.slave.freeInstance()
        return n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("system", help="system folder (with SystemStructure.ssd), .ssd or .ssp")
    ap.add_argument("--output", "-o", required=True, help="CSV file to write")
    ap.add_argument("--algorithm", choices=ALGORITHMS, default="gauss-seidel")
    ap.add_argument("--step", type=float, help="communication step, s (default: the .ssd's "
                    "osp:FixedStepAlgorithm baseStepSize)")
    ap.add_argument("--stop", type=float, help="stop time, s (default: DefaultExperiment)")
    ap.add_argument("--param", action="append", default=[], metavar="COMP.VAR=VALUE",
                    help="override a parameter after the SSP bindings (repeatable)")
    args = ap.parse_args(argv)
    workdir = Path(tempfile.mkdtemp(prefix="fmpy_master-"))
    try:
        master = Master(load_system(args.system), workdir)
        n = master.run(Path(args.output), args.algorithm, args.step, args.stop, args.param)
    except (MasterError, SspError) as err:
        print(f"fmpy_master: {err}", file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    print(f"fmpy_master: {n} steps ({args.algorithm}) -> {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
