//! The `ServoPlant` FMU: the FMI 2.0 C functions of [`fmu_plant::ServoPlant`].
#![allow(non_snake_case)]
fmi2_export::export_fmu!(fmu_plant::ServoPlant);
