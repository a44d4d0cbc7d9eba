//! Importing FMI 2.0 Co-Simulation FMUs: the model description, the loaded
//! library and running instances.

mod ffi;
pub mod fmu;
pub mod model_description;

pub use fmu::{Fmu, Instance, LogLevel};
pub use model_description::{Causality, Initial, ModelDescription, ScalarVariable, Variability};
