//! The EmActuator FMU: see `suspension::components::EmActuator`.
suspension::export_fmi2!(suspension::components::EmActuator);
