//! The TunableDamper FMI 3.0 FMU: see `suspension::components::TunableDamper`.
#![allow(non_snake_case)] // library `<Id>_fmi3`, packaged as `binaries/x86_64-linux/<Id>.so`
suspension::export_fmi3!(suspension::components::TunableDamper);
