//! The HydroPneumaticSuspension FMU: see `suspension::components::HydroPneumaticSuspension`.
suspension::export_fmi2!(suspension::components::HydroPneumaticSuspension);
