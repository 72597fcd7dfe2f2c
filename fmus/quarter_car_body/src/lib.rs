//! The QuarterCarBody FMU: see `suspension::components::QuarterCarBody`.
#![allow(non_snake_case)] // the crate (library) name is the FMI model identifier
suspension::export_fmi2!(suspension::components::QuarterCarBody);
