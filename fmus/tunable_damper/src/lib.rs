//! The TunableDamper FMU: see `suspension::components::TunableDamper`.
suspension::export_fmi2!(suspension::components::TunableDamper);
