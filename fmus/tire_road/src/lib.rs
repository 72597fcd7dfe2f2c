//! The TireRoad FMU: see `suspension::components::TireRoad`.
suspension::export_fmi2!(suspension::components::TireRoad);
