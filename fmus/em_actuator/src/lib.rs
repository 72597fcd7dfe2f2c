//! The EmActuator FMU: see `suspension::components::EmActuator`.
#![allow(non_snake_case)] // the crate (library) name is the FMI model identifier
suspension::export_fmi2!(suspension::components::EmActuator);
