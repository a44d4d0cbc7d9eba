//! FMI 2.0 variable types and values as the master moves them around.

use std::fmt;

/// The base type of a scalar variable (FMI 2.0 §2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    /// `Real`, read and written with `fmi2GetReal`/`fmi2SetReal`.
    Real,
    /// `Integer`, read and written with `fmi2GetInteger`/`fmi2SetInteger`.
    Integer,
    /// `Boolean`, read and written with `fmi2GetBoolean`/`fmi2SetBoolean`.
    Boolean,
    /// `String`, read and written with `fmi2GetString`/`fmi2SetString`.
    String,
    /// `Enumeration`, accessed through the Integer functions.
    Enumeration,
}

impl VarType {
    /// The name used in modelDescription.xml and in SSP (`Real`, `Integer`, ...).
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
        }
    }

    /// Parses a type element name (`Real`, `Integer`, `Boolean`, `String`, `Enumeration`).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "Real" => VarType::Real,
            "Integer" => VarType::Integer,
            "Boolean" => VarType::Boolean,
            "String" => VarType::String,
            "Enumeration" => VarType::Enumeration,
            _ => return None,
        })
    }

    /// Parses a value written as text (XML attribute, command line) as this type.
    ///
    /// Booleans accept `true`/`false`/`1`/`0`.
    pub fn parse_value(self, text: &str) -> Result<Value, String> {
        let t = text.trim();
        match self {
            VarType::Real => t
                .parse::<f64>()
                .map(Value::Real)
                .map_err(|_| format!("'{text}' is not a Real number")),
            VarType::Integer | VarType::Enumeration => t
                .parse::<i32>()
                .map(Value::Integer)
                .map_err(|_| format!("'{text}' is not a 32-bit Integer")),
            VarType::Boolean => match t {
                "true" | "1" => Ok(Value::Boolean(true)),
                "false" | "0" => Ok(Value::Boolean(false)),
                _ => Err(format!("'{text}' is not a Boolean (use true, false, 1 or 0)")),
            },
            VarType::String => Ok(Value::String(text.to_string())),
        }
    }
}

impl fmt::Display for VarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A value of one scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A Real value.
    Real(f64),
    /// An Integer or Enumeration value.
    Integer(i32),
    /// A Boolean value.
    Boolean(bool),
    /// A String value.
    String(String),
}

impl fmt::Display for Value {
    /// Shortest text that parses back to the same value (`{}` of f64 round-trips);
    /// Booleans are written as `1`/`0` so that result files stay numeric.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v}"),
            Value::Integer(v) => write!(f, "{v}"),
            Value::Boolean(v) => f.write_str(if *v { "1" } else { "0" }),
            Value::String(v) => f.write_str(v),
        }
    }
}
