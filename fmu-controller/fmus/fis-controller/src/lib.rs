//! The `FisController` binary: the FMI 2.0 C functions of [`fmu_controller::FisController`].
//! `fis2fmu` copies it into every FMU it writes as `binaries/linux64/<modelIdentifier>.so`
//! (the functions are unprefixed, so the file name is free); the interface is read from the
//! FMU's `resources/` at `fmi2Instantiate`.
#![allow(non_snake_case)]
fmi2_export::export_fmu!(fmu_controller::FisController);
