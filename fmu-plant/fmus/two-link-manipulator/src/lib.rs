//! The `TwoLinkManipulator` FMU: the FMI 2.0 C functions of [`fmu_plant::TwoLinkManipulator`].
#![allow(non_snake_case)]
fmi2_export::export_fmu!(fmu_plant::TwoLinkManipulator);
