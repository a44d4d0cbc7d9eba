"""The result format every master of the project writes (the Rust ``cosim``, ``fmpy_master.py``,
``libcosim_run.py``): CSV, first column ``time`` (s), then ``<component>.<variable>`` for every
output of every component, in ``.ssd`` component order then ``modelDescription.xml`` order. Floats
are written with :func:`repr`, which round-trips, so two bit-identical runs give identical files."""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def format_value(v: float | int | bool) -> str:
    """A value as written to the CSV: ``repr`` for floats, 0/1 for booleans."""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, int):
        return str(v)
    return repr(float(v))


class CsvWriter:
    """Writes rows as they come (the masters record one row per communication point)."""

    def __init__(self, path: str | os.PathLike, columns: list[str]):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "w", newline="")
        self._writer = csv.writer(self._file, lineterminator="\n")
        self._writer.writerow(["time", *columns])

    def row(self, time: float, values: list[float | int | bool]) -> None:
        self._writer.writerow([format_value(time), *(format_value(v) for v in values)])

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> "CsvWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@dataclass
class Result:
    """A result file in memory: ``time`` and one column per recorded signal."""

    path: Path
    time: np.ndarray
    columns: dict[str, np.ndarray]

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "time":
            return self.time
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"{self.path}: no column {name!r}; columns: "
                           f"{', '.join(self.columns)}") from None

    def find(self, suffix: str) -> str:
        """The one column whose name ends with ``.<suffix>`` (e.g. ``"u"`` finds
        ``controller.u``); raises KeyError when none or several match."""
        hits = [c for c in self.columns if c == suffix or c.endswith("." + suffix)]
        if len(hits) != 1:
            raise KeyError(f"{self.path}: {len(hits)} columns end with {suffix!r}: "
                           f"{', '.join(self.columns)}")
        return hits[0]


def read_csv(path: str | os.PathLike) -> Result:
    """Read a result file written by any of the masters."""
    path = Path(path)
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0][0] != "time":
        raise ValueError(f"{path}: not a result file (the first column must be 'time')")
    header = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=float).reshape(-1, len(header))
    return Result(path, data[:, 0], {h: data[:, i] for i, h in enumerate(header) if i > 0})
