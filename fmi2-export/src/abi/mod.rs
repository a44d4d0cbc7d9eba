//! The C ABI (to be written). Placeholder macro so dependents compile.

/// Export a [`crate::Model`] as the FMI 2.0 C functions.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {};
}
