//! The RollPlaneBody FMU: see `suspension::components::RollPlaneBody`.
#![allow(non_snake_case)] // the crate (library) name is the FMI model identifier
suspension::export_fmi2!(suspension::components::RollPlaneBody);
