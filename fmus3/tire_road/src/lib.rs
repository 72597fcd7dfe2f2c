//! The TireRoad FMI 3.0 FMU: see `suspension::components::TireRoad`. Generated from
//! `suspension::for_every_fmu!` by `cargo xtask descriptions`: do not edit.
#![allow(non_snake_case)] // library `<Id>_fmi3`, packaged as `binaries/<platform>/<Id>.<ext>`
suspension::export_fmi3!(suspension::components::TireRoad);
