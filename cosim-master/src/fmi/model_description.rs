//! The parts of an FMI 2.0 `modelDescription.xml` that a co-simulation
//! master needs (FMI 2.0.x standard, §2.2 and §4.3.1).

use crate::value::{Value, VarType};
use crate::xml::{self, Element};

/// `causality` of a scalar variable (FMI 2.0 §2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// A value the environment may set before initialization (or while running, if tunable).
    Parameter,
    /// A value computed from parameters in initialization mode.
    CalculatedParameter,
    /// A value the environment sets.
    Input,
    /// A value the FMU computes for the environment.
    Output,
    /// An internal value (the default).
    Local,
    /// The independent variable (time).
    Independent,
}

impl Causality {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "parameter" => Causality::Parameter,
            "calculatedParameter" => Causality::CalculatedParameter,
            "input" => Causality::Input,
            "output" => Causality::Output,
            "local" => Causality::Local,
            "independent" => Causality::Independent,
            _ => return None,
        })
    }

    /// The spelling used in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// `variability` of a scalar variable (FMI 2.0 §2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Changes only at events the environment triggers (parameter changes).
    Tunable,
    /// Changes only at events.
    Discrete,
    /// May change at any time (Real only; the default).
    Continuous,
}

impl Variability {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "constant" => Variability::Constant,
            "fixed" => Variability::Fixed,
            "tunable" => Variability::Tunable,
            "discrete" => Variability::Discrete,
            "continuous" => Variability::Continuous,
            _ => return None,
        })
    }

    /// The spelling used in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial` of a scalar variable (FMI 2.0 §2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// The start value is a guess the FMU may change.
    Approx,
    /// The FMU computes the initial value.
    Calculated,
}

impl Initial {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "exact" => Initial::Exact,
            "approx" => Initial::Approx,
            "calculated" => Initial::Calculated,
            _ => return None,
        })
    }

    /// The spelling used in modelDescription.xml.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone)]
pub struct ScalarVariable {
    /// Unique name within the FMU.
    pub name: String,
    /// The value reference passed to fmi2Get/Set.
    pub value_reference: u32,
    /// Free-text description.
    pub description: Option<String>,
    /// Base type.
    pub var_type: VarType,
    /// Causality (default `local`).
    pub causality: Causality,
    /// Variability (default `continuous`; for non-Real types the XML must state it,
    /// and `discrete` is assumed when it does not).
    pub variability: Variability,
    /// `initial` as written, or `None` if absent (use [`ScalarVariable::effective_initial`]).
    pub initial: Option<Initial>,
    /// The start value, if any.
    pub start: Option<Value>,
    /// Unit (Real only), possibly inherited from the declared type.
    pub unit: Option<String>,
    /// Declared type name, if any.
    pub declared_type: Option<String>,
    /// Lower bound, as written.
    pub min: Option<String>,
    /// Upper bound, as written.
    pub max: Option<String>,
}

impl ScalarVariable {
    /// The `initial` attribute, or its default from the table in FMI 2.0 §2.2.7.
    pub fn effective_initial(&self) -> Option<Initial> {
        use Causality as C;
        use Variability as V;
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (C::Parameter, V::Fixed | V::Tunable) => Some(Initial::Exact),
            (C::CalculatedParameter, V::Fixed | V::Tunable) => Some(Initial::Calculated),
            (C::Input, _) | (C::Independent, _) => None,
            (_, V::Constant) => Some(Initial::Exact),
            (C::Output | C::Local, _) => Some(Initial::Calculated),
            _ => None,
        }
    }

    /// True for a variable the environment may set before initialization:
    /// `causality="parameter"` with variability fixed or tunable.
    pub fn is_parameter(&self) -> bool {
        self.causality == Causality::Parameter
            && matches!(self.variability, Variability::Fixed | Variability::Tunable)
    }
}

/// One output of `<ModelStructure><Outputs>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputDependency {
    /// Index into [`ModelDescription::variables`] (0-based; the XML is 1-based).
    pub variable: usize,
    /// Indices (0-based) of the variables this output depends on directly, or
    /// `None` when the attribute is absent, which means "may depend on every input".
    pub dependencies: Option<Vec<usize>>,
}

/// `<CoSimulation>` attributes.
#[derive(Debug, Clone, Default)]
pub struct CoSimulation {
    /// Name of the shared library in `binaries/<platform>/`, without extension.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (sic, as in the standard).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
}

/// `<DefaultExperiment>` (all times in seconds).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime`.
    pub start_time: Option<f64>,
    /// `stopTime`.
    pub stop_time: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `stepSize`.
    pub step_size: Option<f64>,
}

/// The parsed `modelDescription.xml` of an FMI 2.0 Co-Simulation FMU.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    /// `fmiVersion` (always starts with "2.").
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, passed to fmi2Instantiate.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// The Co-Simulation capabilities.
    pub co_simulation: CoSimulation,
    /// `<DefaultExperiment>`, if present.
    pub default_experiment: Option<DefaultExperiment>,
    /// All scalar variables in document order.
    pub variables: Vec<ScalarVariable>,
    /// `<ModelStructure><Outputs>` in document order.
    pub outputs: Vec<OutputDependency>,
}

impl ModelDescription {
    /// Parses the text of a modelDescription.xml. The error is a message with a line number.
    pub fn parse(text: &str) -> Result<Self, String> {
        let root = xml::parse(text)?;
        if root.local_name() != "fmiModelDescription" {
            return Err(format!(
                "the root element is <{}>, expected <fmiModelDescription>",
                root.name
            ));
        }
        let fmi_version = required(&root, "fmiVersion")?.to_string();
        if !fmi_version.starts_with("2.") {
            return Err(format!(
                "fmiVersion is \"{fmi_version}\": only FMI 2.0 FMUs are supported"
            ));
        }
        let cs = root.child("CoSimulation").ok_or_else(|| {
            "no <CoSimulation> element: this is not a Co-Simulation FMU (Model Exchange is not supported)"
                .to_string()
        })?;
        let co_simulation = CoSimulation {
            model_identifier: required(cs, "modelIdentifier")?.to_string(),
            needs_execution_tool: flag(cs, "needsExecutionTool")?,
            can_handle_variable_communication_step_size: flag(
                cs,
                "canHandleVariableCommunicationStepSize",
            )?,
            can_interpolate_inputs: flag(cs, "canInterpolateInputs")?,
            max_output_derivative_order: match cs.attr("maxOutputDerivativeOrder") {
                None => 0,
                Some(v) => v.parse().map_err(|_| {
                    format!(
                        "line {}: maxOutputDerivativeOrder=\"{v}\" is not a count",
                        cs.line
                    )
                })?,
            },
            can_run_asynchronuously: flag(cs, "canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: flag(
                cs,
                "canBeInstantiatedOnlyOncePerProcess",
            )?,
            can_not_use_memory_management_functions: flag(
                cs,
                "canNotUseMemoryManagementFunctions",
            )?,
            can_get_and_set_fmu_state: flag(cs, "canGetAndSetFMUstate")?,
            can_serialize_fmu_state: flag(cs, "canSerializeFMUstate")?,
            provides_directional_derivative: flag(cs, "providesDirectionalDerivative")?,
        };
        let default_experiment = match root.child("DefaultExperiment") {
            None => None,
            Some(de) => Some(DefaultExperiment {
                start_time: real_attr(de, "startTime")?,
                stop_time: real_attr(de, "stopTime")?,
                tolerance: real_attr(de, "tolerance")?,
                step_size: real_attr(de, "stepSize")?,
            }),
        };
        let units_of_types = type_units(&root);
        let variables = match root.child("ModelVariables") {
            None => Vec::new(),
            Some(mv) => mv
                .children_named("ScalarVariable")
                .map(|sv| variable(sv, &units_of_types))
                .collect::<Result<Vec<_>, _>>()?,
        };
        let mut names = std::collections::HashSet::new();
        for v in &variables {
            if !names.insert(v.name.as_str()) {
                return Err(format!("variable name \"{}\" is used twice", v.name));
            }
        }
        let outputs = match root
            .child("ModelStructure")
            .and_then(|ms| ms.child("Outputs"))
        {
            None => Vec::new(),
            Some(outs) => outs
                .children_named("Unknown")
                .map(|u| unknown(u, variables.len()))
                .collect::<Result<Vec<_>, _>>()?,
        };
        for o in &outputs {
            if variables[o.variable].causality != Causality::Output {
                return Err(format!(
                    "ModelStructure/Outputs lists \"{}\", which is not an output",
                    variables[o.variable].name
                ));
            }
        }
        Ok(ModelDescription {
            fmi_version,
            model_name: required(&root, "modelName")?.to_string(),
            guid: required(&root, "guid")?.to_string(),
            description: root.attr("description").map(str::to_string),
            generation_tool: root.attr("generationTool").map(str::to_string),
            co_simulation,
            default_experiment,
            variables,
            outputs,
        })
    }

    /// The index of the variable with this name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// The variable with this name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The closest variable name to `name` (edit distance at most 3), for "did you mean".
    pub fn suggest(&self, name: &str) -> Option<&str> {
        closest(name, self.variables.iter().map(|v| v.name.as_str()))
    }

    /// Indices of the outputs in document order of `ModelStructure/Outputs`, or of
    /// the variables with causality output if ModelStructure lists none.
    pub fn output_indices(&self) -> Vec<usize> {
        if self.outputs.is_empty() {
            (0..self.variables.len())
                .filter(|&i| self.variables[i].causality == Causality::Output)
                .collect()
        } else {
            self.outputs.iter().map(|o| o.variable).collect()
        }
    }

    /// The inputs (variable indices) that output `output` depends on directly.
    ///
    /// An output missing from ModelStructure, or listed without a `dependencies`
    /// attribute, depends on every input (FMI 2.0 §2.2.8). Dependencies on
    /// non-inputs (states, parameters) are dropped: only inputs matter for ordering.
    pub fn input_dependencies(&self, output: usize) -> Vec<usize> {
        let all_inputs = || {
            (0..self.variables.len())
                .filter(|&i| self.variables[i].causality == Causality::Input)
                .collect()
        };
        match self.outputs.iter().find(|o| o.variable == output) {
            Some(OutputDependency {
                dependencies: Some(deps),
                ..
            }) => deps
                .iter()
                .copied()
                .filter(|&d| self.variables[d].causality == Causality::Input)
                .collect(),
            _ => all_inputs(),
        }
    }
}

/// The candidate closest to `name` by edit distance, if within 3 edits.
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .map(|c| (strsim::levenshtein(name, c), c))
        .filter(|(d, _)| *d <= 3)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn required<'a>(el: &'a Element, attr: &str) -> Result<&'a str, String> {
    el.attr(attr)
        .ok_or_else(|| format!("line {}: <{}> has no {attr} attribute", el.line, el.name))
}

fn flag(el: &Element, attr: &str) -> Result<bool, String> {
    match el.attr(attr) {
        None | Some("false") | Some("0") => Ok(false),
        Some("true") | Some("1") => Ok(true),
        Some(v) => Err(format!(
            "line {}: {attr}=\"{v}\" is not a boolean (true or false)",
            el.line
        )),
    }
}

fn real_attr(el: &Element, attr: &str) -> Result<Option<f64>, String> {
    el.attr(attr)
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("line {}: {attr}=\"{v}\" is not a number", el.line))
        })
        .transpose()
}

/// Units declared on `<TypeDefinitions><SimpleType name=..><Real unit=..>`.
fn type_units(root: &Element) -> Vec<(String, String)> {
    let Some(defs) = root.child("TypeDefinitions") else {
        return Vec::new();
    };
    defs.children_named("SimpleType")
        .filter_map(|st| {
            let name = st.attr("name")?;
            let unit = st.child("Real")?.attr("unit")?;
            Some((name.to_string(), unit.to_string()))
        })
        .collect()
}

fn variable(sv: &Element, type_units: &[(String, String)]) -> Result<ScalarVariable, String> {
    let name = required(sv, "name")?.to_string();
    let vr_text = required(sv, "valueReference")?;
    let value_reference = vr_text.parse::<u32>().map_err(|_| {
        format!(
            "line {}: variable \"{name}\": valueReference=\"{vr_text}\" is not an unsigned integer",
            sv.line
        )
    })?;
    let type_el = sv
        .children
        .iter()
        .find(|c| VarType::from_name(c.local_name()).is_some())
        .ok_or_else(|| {
            format!(
                "line {}: variable \"{name}\" has no type element (Real, Integer, Boolean, String or Enumeration)",
                sv.line
            )
        })?;
    let var_type = VarType::from_name(type_el.local_name()).unwrap_or(VarType::Real);
    let causality = match sv.attr("causality") {
        None => Causality::Local,
        Some(c) => Causality::parse(c).ok_or_else(|| {
            format!(
                "line {}: variable \"{name}\": unknown causality \"{c}\"",
                sv.line
            )
        })?,
    };
    let variability = match sv.attr("variability") {
        None if var_type == VarType::Real => Variability::Continuous,
        None => Variability::Discrete,
        Some(v) => Variability::parse(v).ok_or_else(|| {
            format!(
                "line {}: variable \"{name}\": unknown variability \"{v}\"",
                sv.line
            )
        })?,
    };
    let initial = match sv.attr("initial") {
        None => None,
        Some(i) => Some(Initial::parse(i).ok_or_else(|| {
            format!(
                "line {}: variable \"{name}\": unknown initial \"{i}\"",
                sv.line
            )
        })?),
    };
    let start = match type_el.attr("start") {
        None => None,
        Some(s) => Some(
            var_type
                .parse_value(s)
                .map_err(|e| format!("line {}: variable \"{name}\": start {e}", type_el.line))?,
        ),
    };
    let declared_type = type_el.attr("declaredType").map(str::to_string);
    let unit = type_el.attr("unit").map(str::to_string).or_else(|| {
        let dt = declared_type.as_deref()?;
        type_units
            .iter()
            .find(|(n, _)| n == dt)
            .map(|(_, u)| u.clone())
    });
    Ok(ScalarVariable {
        name,
        value_reference,
        description: sv.attr("description").map(str::to_string),
        var_type,
        causality,
        variability,
        initial,
        start,
        unit,
        declared_type,
        min: type_el.attr("min").map(str::to_string),
        max: type_el.attr("max").map(str::to_string),
    })
}

fn unknown(u: &Element, n_vars: usize) -> Result<OutputDependency, String> {
    let to_index = |text: &str| -> Result<usize, String> {
        let i: usize = text
            .parse()
            .map_err(|_| format!("line {}: \"{text}\" is not a variable index", u.line))?;
        if i == 0 || i > n_vars {
            return Err(format!(
                "line {}: variable index {i} is out of range 1..={n_vars}",
                u.line
            ));
        }
        Ok(i - 1)
    };
    let variable = to_index(required(u, "index")?)?;
    let dependencies = match u.attr("dependencies") {
        None => None,
        Some(list) => Some(
            list.split_whitespace()
                .map(to_index)
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    Ok(OutputDependency {
        variable,
        dependencies,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Ctl" guid="{abc}" generationTool="hand">
  <CoSimulation modelIdentifier="Ctl" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true"/>
  <UnitDefinitions><Unit name="rad"/></UnitDefinitions>
  <TypeDefinitions><SimpleType name="Angle"><Real unit="rad"/></SimpleType></TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="theta" valueReference="1" causality="input" variability="continuous"><Real declaredType="Angle" start="0"/></ScalarVariable>
    <ScalarVariable name="dtheta" valueReference="2" causality="input"><Real start="0" unit="rad/s"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="3" causality="parameter" variability="fixed"><Integer start="2"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="4" causality="output"><Real unit="N"/></ScalarVariable>
    <ScalarVariable name="t_ref" valueReference="5" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="fis" valueReference="6" causality="parameter" variability="fixed"><String start="a.fis"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="1 2"/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn parses_variables_structure_and_flags() {
        let md = ModelDescription::parse(MD).unwrap();
        assert_eq!(md.guid, "{abc}");
        assert_eq!(md.co_simulation.model_identifier, "Ctl");
        assert!(md.co_simulation.can_get_and_set_fmu_state);
        assert!(!md.co_simulation.can_interpolate_inputs);
        assert_eq!(
            md.default_experiment.as_ref().unwrap().step_size,
            Some(0.001)
        );
        assert_eq!(md.variables.len(), 6);
        let theta = md.variable("theta").unwrap();
        assert_eq!(theta.unit.as_deref(), Some("rad"));
        assert_eq!(theta.causality, Causality::Input);
        let mode = md.variable("mode").unwrap();
        assert_eq!(mode.start, Some(Value::Integer(2)));
        assert_eq!(mode.effective_initial(), Some(Initial::Exact));
        assert!(mode.is_parameter());
        assert_eq!(
            md.variable("u").unwrap().effective_initial(),
            Some(Initial::Calculated)
        );
        assert_eq!(md.output_indices(), vec![3, 4]);
        assert_eq!(md.input_dependencies(3), vec![0, 1]);
        assert!(md.input_dependencies(4).is_empty());
        assert_eq!(md.suggest("thetaa"), Some("theta"));
    }

    #[test]
    fn output_without_dependencies_depends_on_every_input() {
        let md = ModelDescription::parse(&MD.replace(r#" dependencies="""#, "")).unwrap();
        assert_eq!(md.input_dependencies(4), vec![0, 1]);
    }

    #[test]
    fn rejects_fmi1_and_model_exchange() {
        let e = ModelDescription::parse(&MD.replace("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\""))
            .unwrap_err();
        assert!(e.contains("only FMI 2.0"), "{e}");
        let e = ModelDescription::parse(&MD.replace("CoSimulation", "ModelExchange")).unwrap_err();
        assert!(e.contains("not a Co-Simulation FMU"), "{e}");
    }

    #[test]
    fn rejects_bad_index() {
        let e = ModelDescription::parse(&MD.replace(r#"index="5""#, r#"index="9""#)).unwrap_err();
        assert!(e.contains("out of range"), "{e}");
    }
}
