//! FMI 2.0 Co-Simulation export layer.
//!
//! A model is written in safe Rust against [`Model`]: it declares its variables once through a
//! [`Declarer`], keeps its values in a [`Store`], and implements initialization, outputs and
//! `do_step`. [`export_fmu!`] turns such a model into the 34 unprefixed `fmi2*` C functions of
//! FMI 2.0 (common and co-simulation), and [`xml`] writes its `modelDescription.xml` from the
//! same declarations.
//!
//! Layout:
//! - [`variables`], [`store`], [`model`]: the safe API models use (no `unsafe`);
//! - [`interface`]: a model's declarations, gathered and checked once per instance;
//! - [`instance`]: one FMU instance, the FMI 2.0 state machine and the rules of set/get, safe;
//! - [`fmu_state`]: versioned, checked serialization of an instance's state;
//! - [`abi`]: the only `unsafe` code: C types (bindgen of the official headers, `fmi-sys`), pointer handling, the
//!   host logger, and the panic trap around every entry point;
//! - [`xml`], [`guid`], [`docs`]: `modelDescription.xml`, its GUID, and `documentation/index.html`.
#![deny(missing_docs)]

pub mod abi;
pub mod docs;
pub mod fmu_state;
pub mod guid;
pub mod instance;
pub mod interface;
pub mod model;
pub mod params;
pub mod store;
pub mod testing;
pub mod variables;
pub mod xml;

pub use model::{
    Context, DefaultExperiment, Documentation, InterfaceSource, LogLevel, Model, ModelError,
    ModelMeta, ModelResult, Resource, Text, log_categories, texts,
};
pub use store::Store;
pub use variables::{
    BaseType, Boolean, Causality, Declarer, Initial, Integer, Real, RealArray, Str, VarKind,
    VarRef, Variability, Variable,
};

/// Log category for warnings (declared in every model's `LogCategories`).
pub const LOG_WARNING: &str = "logStatusWarning";
/// Log category for errors.
pub const LOG_ERROR: &str = "logStatusError";
/// Log category for fatal errors.
pub const LOG_FATAL: &str = "logStatusFatal";
/// Log category tracing every FMI call (off unless enabled by `fmi2SetDebugLogging`).
pub const LOG_CALLS: &str = "logCalls";
