//! The tunable damper of chapters 3 and 4 as its user sets it: the variant
//! ([`DamperVariant`], 1..6) and [`TunableDamperParams`], whose fields are the parameters
//! of the `TunableDamper` FMU (same names, units and defaults: Tables 4.1, 4.2), and
//! [`TunableDamperParams::resolve`], which derives what the equations of the variant need.

use super::super::damper::{DamperModel, DamperParams};
use super::super::error::{PResult, PhysicsError};
use super::{ComplianceParams, ReliefDamperParams, ValveParams, table_4_1_damper};
use serde::{Deserialize, Serialize};

/// Damper variant of chapters 3 and 4, numbered as the FMU's `damper_model` (1..6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum DamperVariant {
    /// 1: passive fixed-orifice damper with gas spring (3.22)-(3.24).
    FixedOrifice,
    /// 2: ideal tunable pressure-limited damper (3.29)-(3.31), (3.37).
    IdealPressureLimited,
    /// 3: semi-active on-off scheme I, relative-displacement switching (3.25).
    OnOffI,
    /// 4: semi-active on-off scheme II, skyhook-type switching (3.27).
    OnOffII,
    /// 5: higher-order tunable damper: relief-valve dynamics and compliance (4.1)-(4.44).
    HigherOrderTunable,
    /// 6: higher-order fixed-orifice damper: compliance, relief valves closed (Fig. 4.5).
    HigherOrderFixedOrifice,
}

impl DamperVariant {
    /// The variants in the order of their numbers 1..6.
    pub const ALL: [DamperVariant; 6] = [
        DamperVariant::FixedOrifice,
        DamperVariant::IdealPressureLimited,
        DamperVariant::OnOffI,
        DamperVariant::OnOffII,
        DamperVariant::HigherOrderTunable,
        DamperVariant::HigherOrderFixedOrifice,
    ];

    /// The variant numbered `code` (1..6); the error names `damper_model`.
    pub fn from_code(code: i32) -> PResult<Self> {
        usize::try_from(code)
            .ok()
            .and_then(|i| i.checked_sub(1))
            .and_then(|i| Self::ALL.get(i).copied())
            .ok_or_else(|| PhysicsError(format!("damper_model = {code}: must be one of 1..=6")))
    }

    /// The variant's number (1..6).
    pub fn code(self) -> i32 {
        self as i32 + 1
    }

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

/// Every parameter of the tunable damper, as the user gives it (the FMU's parameters).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TunableDamperParams {
    /// The variant (FMU `damper_model`). Default 2, the ideal pressure-limited damper.
    pub damper_model: DamperVariant,
    /// Damper and SDOF parameters (chapter 3 and (4.25)); Table 4.1.
    pub damper: DamperParams,
    /// Compliance of variants 5, 6; Table 4.2.
    pub compliance: ComplianceParams,
    /// Compression relief valve of variant 5 (FMU names suffixed `_c`); Table 4.2.
    pub compression: ValveParams,
    /// Extension relief valve of variant 5 (FMU names suffixed `_e`); Table 4.2.
    pub extension: ValveParams,
}

impl Default for TunableDamperParams {
    /// Variant 2; Tables 4.1 and 4.2.
    fn default() -> Self {
        TunableDamperParams {
            damper_model: DamperVariant::IdealPressureLimited,
            damper: table_4_1_damper(),
            compliance: ComplianceParams::default(),
            compression: ValveParams::default(),
            extension: ValveParams::default(),
        }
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
