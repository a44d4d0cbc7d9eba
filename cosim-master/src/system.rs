//! A system ready to simulate: components with loaded FMUs, connections
//! resolved to variables and checked, parameter values checked against the
//! FMUs' variables.

use crate::error::{Error, Result};
use crate::fmi::model_description::closest;
use crate::fmi::{Causality, Fmu, ScalarVariable};
use crate::ssp::SystemStructure;
use crate::value::{Value, VarType};

/// One variable of one component: indices into [`System::components`] and
/// into that component's `ModelDescription::variables`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Port {
    /// Component index.
    pub component: usize,
    /// Variable index in the component's model description.
    pub variable: usize,
}

/// A connection from an output to an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Link {
    /// The output that is read.
    pub from: Port,
    /// The input that is set.
    pub to: Port,
}

/// A value to set on a component before initialization.
#[derive(Debug, Clone)]
pub struct ParameterSetting {
    /// Variable index in the component's model description.
    pub variable: usize,
    /// The value (already of the variable's type).
    pub value: Value,
    /// Where it came from, for messages (`SystemStructure.ssd line 14`, `command line`).
    pub origin: String,
}

/// A component: a name and an FMU, plus the values to set before initialization.
#[derive(Debug, Clone)]
pub struct Component {
    /// Unique name; the prefix of `name.variable`.
    pub name: String,
    /// The loaded FMU.
    pub fmu: Fmu,
    /// Parameter values in the order they are applied.
    pub parameters: Vec<ParameterSetting>,
}

/// Components and checked connections.
#[derive(Debug, Clone)]
pub struct System {
    /// Components in the order of the system file.
    pub components: Vec<Component>,
    /// Connections in the order of the system file.
    pub links: Vec<Link>,
}

impl System {
    /// Loads every FMU of an SSP system and checks its connections, connectors
    /// and parameter bindings against the FMUs.
    pub fn from_ssp(ssp: &SystemStructure) -> Result<Self> {
        let mut system = System {
            components: Vec::new(),
            links: Vec::new(),
        };
        for c in &ssp.components {
            if !c.source.is_file() {
                return Err(Error::System(format!(
                    "component {} (line {} of {}): the FMU {} does not exist",
                    c.name,
                    c.line,
                    ssp.path.display(),
                    c.source.display()
                )));
            }
            let fmu = Fmu::load(&c.source)?;
            let index = system.add_component(&c.name, fmu)?;
            for connector in &c.connectors {
                system.check_connector(index, connector, &ssp.path)?;
            }
            for p in &c.parameters {
                system.bind_parameter(index, &p.name, p.value.clone(), &p.origin)?;
            }
        }
        for conn in &ssp.connections {
            system
                .connect(
                    &conn.start_element,
                    &conn.start_connector,
                    &conn.end_element,
                    &conn.end_connector,
                )
                .map_err(|e| match e {
                    Error::System(m) => {
                        Error::System(format!("{} line {}: {m}", ssp.path.display(), conn.line))
                    }
                    other => other,
                })?;
        }
        Ok(system)
    }

    /// An empty system, to build programmatically.
    pub fn new() -> Self {
        System {
            components: Vec::new(),
            links: Vec::new(),
        }
    }

    /// Adds a component and returns its index.
    pub fn add_component(&mut self, name: &str, fmu: Fmu) -> Result<usize> {
        if self.components.iter().any(|c| c.name == name) {
            return Err(Error::System(format!(
                "a second component named \"{name}\""
            )));
        }
        self.components.push(Component {
            name: name.to_string(),
            fmu,
            parameters: Vec::new(),
        });
        Ok(self.components.len() - 1)
    }

    /// The index of the component with this name, or an error with a suggestion.
    pub fn component_index(&self, name: &str) -> Result<usize> {
        self.components
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| {
                let hint = closest(name, self.components.iter().map(|c| c.name.as_str()))
                    .map(|s| format!("; did you mean '{s}'?"))
                    .unwrap_or_else(|| {
                        let names: Vec<_> =
                            self.components.iter().map(|c| c.name.as_str()).collect();
                        format!(" (the components are: {})", names.join(", "))
                    });
                Error::System(format!("there is no component '{name}'{hint}"))
            })
    }

    /// Resolves `variable` of component `component` to a port.
    pub fn port(&self, component: usize, variable: &str) -> Result<Port> {
        let c = &self.components[component];
        let md = c.fmu.description();
        md.index_of(variable)
            .map(|v| Port {
                component,
                variable: v,
            })
            .ok_or_else(|| {
                let hint = md
                    .suggest(variable)
                    .map(|s| format!("; did you mean '{s}'?"))
                    .unwrap_or_default();
                Error::System(format!(
                    "component {} has no variable '{variable}'{hint}",
                    c.name
                ))
            })
    }

    /// Resolves `component.variable` (split at the first '.').
    pub fn port_by_path(&self, path: &str) -> Result<Port> {
        let (comp, var) = path.split_once('.').ok_or_else(|| {
            Error::Config(format!("'{path}' is not of the form component.variable"))
        })?;
        let c = self.component_index(comp)?;
        self.port(c, var)
    }

    /// The variable at a port.
    pub fn variable(&self, port: Port) -> &ScalarVariable {
        &self.components[port.component].fmu.description().variables[port.variable]
    }

    /// `component.variable` of a port.
    pub fn port_name(&self, port: Port) -> String {
        format!(
            "{}.{}",
            self.components[port.component].name,
            self.variable(port).name
        )
    }

    /// Connects output `from_comp.from_var` to input `to_comp.to_var`, checking
    /// causality, type, unit and that the input has no other driver.
    pub fn connect(
        &mut self,
        from_comp: &str,
        from_var: &str,
        to_comp: &str,
        to_var: &str,
    ) -> Result<()> {
        let from_c = self.component_index(from_comp)?;
        let to_c = self.component_index(to_comp)?;
        let from = self.port(from_c, from_var)?;
        let to = self.port(to_c, to_var)?;
        let (fv, tv) = (self.variable(from), self.variable(to));
        let (fname, tname) = (self.port_name(from), self.port_name(to));
        if fv.causality != Causality::Output {
            return Err(Error::System(format!(
                "connection {fname} -> {tname}: the start {fname} has causality {}, but a connection must start at an output",
                fv.causality.name()
            )));
        }
        if tv.causality != Causality::Input {
            return Err(Error::System(format!(
                "connection {fname} -> {tname}: the end {tname} has causality {}, but a connection must end at an input",
                tv.causality.name()
            )));
        }
        let same_kind = |a: VarType, b: VarType| {
            a == b
                || matches!(
                    (a, b),
                    (VarType::Integer, VarType::Enumeration)
                        | (VarType::Enumeration, VarType::Integer)
                )
        };
        if !same_kind(fv.var_type, tv.var_type) {
            return Err(Error::System(format!(
                "connection {fname} -> {tname}: type mismatch, {fname} is {} but {tname} is {}",
                fv.var_type, tv.var_type
            )));
        }
        if let (Some(fu), Some(tu)) = (&fv.unit, &tv.unit)
            && fu != tu
        {
            return Err(Error::System(format!(
                "connection {fname} -> {tname}: unit mismatch, {fname} is in {fu} but {tname} in {tu} (unit conversion is not supported)"
            )));
        }
        if let Some(other) = self.links.iter().find(|l| l.to == to) {
            return Err(Error::System(format!(
                "connection {fname} -> {tname}: the input {tname} is already driven by {}; an input can have only one source",
                self.port_name(other.from)
            )));
        }
        self.links.push(Link { from, to });
        Ok(())
    }

    fn check_connector(
        &self,
        component: usize,
        c: &crate::ssp::Connector,
        ssd: &std::path::Path,
    ) -> Result<()> {
        let at = |m: String| Error::System(format!("{} line {}: {m}", ssd.display(), c.line));
        let port = self
            .port(component, &c.name)
            .map_err(|e| at(e.to_string()))?;
        let v = self.variable(port);
        if let Some(t) = c.var_type
            && t != v.var_type
        {
            return Err(at(format!(
                "connector {}.{} is declared {} but the FMU's variable is {}",
                self.components[component].name, c.name, t, v.var_type
            )));
        }
        let kind_ok = match c.kind.as_str() {
            "input" => v.causality == Causality::Input,
            "output" => v.causality == Causality::Output,
            "parameter" => v.causality == Causality::Parameter,
            "calculatedParameter" => v.causality == Causality::CalculatedParameter,
            "inout" => matches!(v.causality, Causality::Input | Causality::Output),
            other => {
                return Err(at(format!(
                    "connector {}: unknown kind \"{other}\"",
                    c.name
                )));
            }
        };
        if !kind_ok {
            return Err(at(format!(
                "connector {}.{} has kind=\"{}\" but the FMU's variable has causality {}",
                self.components[component].name,
                c.name,
                c.kind,
                v.causality.name()
            )));
        }
        Ok(())
    }

    /// Adds a value to set before initialization. The variable must be a
    /// parameter (causality parameter, variability fixed or tunable), and the
    /// value of its type (an Integer value is accepted for a Real variable).
    pub fn bind_parameter(
        &mut self,
        component: usize,
        name: &str,
        value: Value,
        origin: &str,
    ) -> Result<()> {
        let at = |m: String| Error::System(format!("{origin}: {m}"));
        let port = self
            .port(component, name)
            .map_err(|e| at(format!("parameter binding: {e}")))?;
        let v = self.variable(port);
        let cname = &self.components[component].name;
        if !v.is_parameter() {
            return Err(at(format!(
                "{cname}.{name} is not a parameter (causality {}, variability {}); only parameters can be set before a run",
                v.causality.name(),
                v.variability.name()
            )));
        }
        let value = match (v.var_type, value) {
            (VarType::Real, Value::Integer(i)) => Value::Real(f64::from(i)),
            (VarType::Real, x @ Value::Real(_))
            | (VarType::Integer | VarType::Enumeration, x @ Value::Integer(_))
            | (VarType::Boolean, x @ Value::Boolean(_))
            | (VarType::String, x @ Value::String(_)) => x,
            (t, x) => {
                return Err(at(format!(
                    "{cname}.{name} is {t} but the value {x:?} is not"
                )));
            }
        };
        self.components[component]
            .parameters
            .push(ParameterSetting {
                variable: port.variable,
                value,
                origin: origin.to_string(),
            });
        Ok(())
    }

    /// Applies a command-line override `component.variable=value`; the value
    /// is parsed as the variable's type.
    pub fn override_parameter(&mut self, assignment: &str) -> Result<()> {
        let (path, text) = assignment.split_once('=').ok_or_else(|| {
            Error::Config(format!(
                "-p '{assignment}': expected component.variable=value"
            ))
        })?;
        let port = self.port_by_path(path.trim())?;
        let v = self.variable(port);
        let value = v
            .var_type
            .parse_value(text)
            .map_err(|e| Error::Config(format!("-p {assignment}: {e}")))?;
        let name = v.name.clone();
        self.bind_parameter(port.component, &name, value, "command line (-p)")
    }
}

impl Default for System {
    fn default() -> Self {
        Self::new()
    }
}
