//! Components: each implements [`crate::model::Model`] over the physics of [`crate::physics`].
//!
//! [`FMUS`] lists every FMU of the product; the packager and the tests iterate over it.

pub mod bodies;
pub mod em_actuator;
pub mod hydropneumatic;
pub mod tire_road;
pub mod tunable_damper;

pub use bodies::{PitchPlaneBody, QuarterCarBody, RollPlaneBody, SdofBody};
pub use em_actuator::EmActuator;
pub use hydropneumatic::HydroPneumaticSuspension;
pub use tire_road::TireRoad;
pub use tunable_damper::TunableDamper;

use crate::model::Model;

/// One FMU of the product: its model identifier, the crate under `fmus/` that exports it,
/// and the generators of its modelDescription.xml and documentation.
pub struct FmuEntry {
    pub identifier: &'static str,
    /// Cargo package name of the FMU crate.
    pub package: &'static str,
    pub model_description: fn() -> Result<String, String>,
    pub documentation: fn() -> String,
    pub guid: fn() -> String,
}

const fn entry<M: Model>(package: &'static str) -> FmuEntry {
    FmuEntry {
        identifier: M::INFO.identifier,
        package,
        model_description: crate::description::model_description::<M>,
        documentation: crate::description::documentation_html::<M>,
        guid: crate::model::guid::<M>,
    }
}

/// Every FMU of the product.
pub const FMUS: &[FmuEntry] = &[
    entry::<TireRoad>("fmu-tire-road"),
    entry::<TunableDamper>("fmu-tunable-damper"),
    entry::<EmActuator>("fmu-em-actuator"),
    entry::<SdofBody>("fmu-sdof-body"),
    entry::<QuarterCarBody>("fmu-quarter-car-body"),
    entry::<PitchPlaneBody>("fmu-pitch-plane-body"),
    entry::<RollPlaneBody>("fmu-roll-plane-body"),
    entry::<HydroPneumaticSuspension>("fmu-hydropneumatic-suspension"),
];
