//! The tunable damper of chapters 3 and 4 as its user sets it: the variant
//! ([`DamperVariant`], 1..6) and [`TunableDamperParams`], whose fields are the parameters
//! of the `TunableDamper` FMU (same names, units and defaults: Tables 4.1, 4.2), and
//! [`TunableDamperParams::resolve`], which derives what the equations of the variant need.

use super::super::damper::{DamperModel, DamperParams};
use super::super::error::PResult;
use super::{ComplianceParams, ReliefDamperParams, ValveParams, table_4_1_damper};

crate::param_enum! {
    /// Damper variant of chapters 3 and 4, numbered as the FMU's `damper_model` (1..6).
    pub enum DamperVariant: "DamperModel", "Damper variant of chapters 3 and 4" {
        FixedOrifice = "fixed_orifice",
            "Passive fixed-orifice damper with gas spring (3.22)-(3.24)";
        IdealPressureLimited = "ideal_pressure_limited",
            "Ideal tunable pressure-limited damper (3.29)-(3.31), (3.37)";
        OnOffI = "on_off_I",
            "Semi-active on-off scheme I, relative-displacement switching (3.25)";
        OnOffII = "on_off_II",
            "Semi-active on-off scheme II, skyhook-type switching (3.27)";
        HigherOrderTunable = "higher_order_tunable",
            "Higher-order tunable damper: relief-valve dynamics and compliance (4.1)-(4.44)";
        HigherOrderFixedOrifice = "higher_order_fixed_orifice",
            "Higher-order fixed-orifice damper: compliance, relief valves closed (4.1)-(4.44)";
    }
}

impl DamperVariant {
    /// The chapter-3 model of variants 1-4 (algebraic, no state); `None` for 5, 6.
    pub fn chapter_3(self) -> Option<DamperModel> {
        match self {
            DamperVariant::FixedOrifice => Some(DamperModel::FixedOrifice),
            DamperVariant::IdealPressureLimited => Some(DamperModel::PressureLimited),
            DamperVariant::OnOffI => Some(DamperModel::OnOffI),
            DamperVariant::OnOffII => Some(DamperModel::OnOffII),
            DamperVariant::HigherOrderTunable | DamperVariant::HigherOrderFixedOrifice => None,
        }
    }
}

crate::params! {
    /// Every parameter of the tunable damper, as the user gives it: the FMU's parameters
    /// (Tables 4.1, 4.2; the valves' names suffixed `_c`, `_e`).
    pub struct TunableDamperParams {
        damper_model: DamperVariant = DamperVariant::IdealPressureLimited, "",
            "Damper variant (ch. 3, 4)";
    }
    nested {
        /// Damper and SDOF parameters (chapter 3 and (4.25)); Table 4.1.
        damper: DamperParams = table_4_1_damper(), "";
        /// Compliance of variants 5, 6; Table 4.2.
        compliance: ComplianceParams = ComplianceParams::default(), "";
        /// Compression relief valve of variant 5; Table 4.2.
        compression: ValveParams = ValveParams::default(), "_c"
            { valve = "compression", motion = "(4.6)", force = "(4.8)" };
        /// Extension relief valve of variant 5; Table 4.2.
        extension: ValveParams = ValveParams::default(), "_e"
            { valve = "extension", motion = "(4.7)", force = "(4.9)" };
    }
}

/// What the equations of the selected variant need, from [`TunableDamperParams::resolve`].
#[derive(Debug, Clone, PartialEq)]
pub enum ResolvedDamper {
    /// Variants 1-4: the chapter-3 model on [`TunableDamperParams::damper`] as given.
    Chapter3(DamperModel),
    /// Variants 5, 6: the higher-order damper.
    Chapter4(ReliefDamperParams),
}

impl TunableDamperParams {
    /// Validate the damper parameters and derive the selected variant's model; the error
    /// names the variable.
    pub fn resolve(&self) -> PResult<ResolvedDamper> {
        self.damper.validate()?;
        Ok(match self.damper_model.chapter_3() {
            Some(model) => ResolvedDamper::Chapter3(model),
            None => ResolvedDamper::Chapter4(ReliefDamperParams::resolve(
                &self.damper,
                &self.compliance,
                [&self.compression, &self.extension],
                self.damper_model == DamperVariant::HigherOrderTunable,
            )?),
        })
    }
}
