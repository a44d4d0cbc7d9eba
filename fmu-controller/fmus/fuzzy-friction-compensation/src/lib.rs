//! The `FuzzyFrictionCompensation` FMU: the FMI 2.0 C functions of [`fmu_controller::FuzzyFrictionCompensation`].
#![allow(non_snake_case)]
fmi2_export::export_fmu!(fmu_controller::FuzzyFrictionCompensation);
