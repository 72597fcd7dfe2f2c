//! The SdofBody FMI 2.0 FMU: see `suspension::components::SdofBody`. Generated from
//! `suspension::for_every_fmu!` by `cargo xtask descriptions`: do not edit.
#![allow(non_snake_case)] // the crate (library) name is the FMI model identifier
suspension::export_fmi2!(suspension::components::SdofBody);
