//! The `SwitchingFuzzySMC` FMU: the FMI 2.0 C functions of [`fmu_controller::SwitchingFuzzySMC`].
#![allow(non_snake_case)]
fmi2_export::export_fmu!(fmu_controller::SwitchingFuzzySMC);
