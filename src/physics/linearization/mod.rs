//! Generalized discrete harmonic linearization of section 5.4 (5.14)-(5.32), (5.39), (5.40):
//! the stochastic response of the quarter car (5.1), (5.2) and of the in-plane bounce-pitch
//! vehicle (5.3)-(5.8) with nonlinear shock absorbers, as response PSDs beside the
//! time-domain (Welch) PSDs of the co-simulated system.
//!
//! # The method
//! At each discrete frequency `f_j` of a [`FrequencyGrid`]:
//! 1. the road amplitude `X_1(omega_j) = psi [int s_1 d omega]^(1/2)` over a band around
//!    `omega_j` (5.29) ([`LinearizationOptions::psi`], [`LinearizationOptions::band_octaves`]);
//! 2. each nonlinear damper is replaced by its local equivalent damping `c_eq(omega_j, Z)`
//!    and stiffness `k_eq(omega_j, Z)` (5.14), from the energy similarity of section 5.4.1:
//!    (5.16)-(5.19) fixed orifice, (5.20)-(5.22) pressure limited, (5.23)-(5.28) gas spring
//!    ([`crate::physics::damper`]);
//! 3. the amplitude `Z` of the relative displacement across each damper is the response of
//!    the linear equivalent vehicle to the harmonic road of amplitude `X_1(omega_j)` (front
//!    and rear inputs with the wheelbase delay `tau`, (5.35), (5.36));
//! 4. the coefficients are iterated until the error vector (5.31) between assumed and
//!    computed coefficients is below [`LinearizationOptions::tol`] (relative); a frequency
//!    that does not converge within [`LinearizationOptions::max_iter`] is reported in
//!    [`LinearizedPsd::converged`], never hidden;
//! 5. the response PSD matrix is `H S_1 H^H` (5.32), (5.40) with the road's auto- and
//!    cross-spectral matrix (5.38) ([`crate::physics::road::road_spectral_matrix`]).
//!
//! # Amplitude rules
//! [`AmplitudeRule::Band`] is the thesis's method as above. [`AmplitudeRule::TotalRms`] (not
//! in the thesis) evaluates the coefficients at `psi` times the RMS of each damper's whole
//! deflection and deflection rate over the grid, one global fixed point: the random damper
//! sees every frequency at once. On the Fig. 5.15 case (fixed orifice) it lands within about
//! 10 % of the Welch band RMS of the nonlinear co-simulation where the band rule is off by
//! up to 45 % (numbers in `docs/validation.md`; band RMS values of every rule: the
//! `linearization` benchmark, `benches/linearization.rs`).
//!
//! # Cost
//! One Fig. 5.15 case (800 frequencies, fixed orifice, rule `band`): 150 M instructions
//! (`total_rms`: 175 M), against 34 G for the time-domain estimate of the same PSD (410 s
//! co-simulated at 1 ms, `cosim run`, about 5.5 s of CPU): about 230 x cheaper (callgrind,
//! 2026-12-17; `benches/linearization.rs` says how to count them). The iteration's deflections use the
//! second-order `d x d` form of the body; the full state-space response is formed once per
//! frequency for the outputs.
//!
//! # The linear equivalent vehicle
//! The body's own state-space matrices `xdot = A x + B u` (the ones its FMU integrates,
//! [`crate::physics::bodies::LinearBody`]), closed by the element laws the co-simulated
//! system connects to the body inputs: the damper force `f_s = c_eq zdot + k_eq z` (the
//! `TunableDamper` FMU's `f = f_d + f_a`; its `m`, `k` enter only its static balance (3.5)
//! and tuning rule (3.37), the suspension spring `k_s` is the body's) and the tire force
//! `f_t = k_t (x_u - x_r) + c_t (xdot_u - xdot_r)` ([`crate::physics::tire`]). Every output
//! of the body FMU (named as its variables) and the element forces `f_s*`, `f_t*` (named as
//! the body inputs) get a PSD.
//!
//! # Readings
//! See `docs/thesis-readings.md#harmonic-linearization` for what (5.29)-(5.32) leave open
//! (psi, the band, the update rule, the conjugation convention of (5.32) / (5.40)).
#![allow(non_snake_case)]

use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};

use super::bodies::{PitchPlaneParams, QuarterCarParams};
use super::damper::{
    DamperModel, DamperParams, StaticEquilibrium, damper_outputs, fixed_orifice_equivalent_damping,
    gas_spring_equivalent_stiffness, pressure_limited_equivalent_damping, static_equilibrium,
};
use super::error::{PResult, PhysicsError, require_finite, require_non_negative, require_positive};
use super::relief_damper::{DamperVariant, TunableDamperParams};
use super::road::{RoadKind, RoadParams};
use super::tire::TireParams;
use crate::params::ParamEnum;

pub mod cases;
mod iteration;
mod response;
#[cfg(test)]
mod tests;

pub use iteration::linearized_psd;

/// Complex numbers of the frequency responses.
pub type C64 = Complex<f64>;

/// The item name of an enumeration value (for error messages).
fn item_name<E: ParamEnum>(e: E) -> &'static str {
    E::TYPE.items[(e.index() - 1) as usize].0
}

// ---------------------------------------------------------------------------------------------
// The nonlinear elements
// ---------------------------------------------------------------------------------------------

/// The damping law of a damper site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum DamperLaw {
    /// Fixed orifice `f_d = c_2 |zdot| zdot` (3.23): `c_eq = 8 c_2 omega Z / (3 pi)` (5.16)-(5.19).
    FixedOrifice,
    /// Ideal tunable pressure-limited damper (3.31) with `F_0 = alpha (p_12)_0` ((3.37), `nu`):
    /// `c_eq` of (5.20)-(5.22).
    PressureLimited,
    /// A linear viscous damper `f_d = c zdot` (N s/m): exact, not iterated (the exactness test;
    /// not a `TunableDamper` variant).
    Viscous { c: f64 },
}

/// One shock absorber between body and wheel: its damping law, the `TunableDamper`
/// parameters (orifices, gas charge, static balance, `nu`) and whether its gas spring
/// (3.24) is part of the force (it always is in the `TunableDamper` FMU's `f`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DamperSite {
    pub law: DamperLaw,
    pub params: DamperParams,
    /// Gas-spring force `f_a` (3.24) linearized by `k_eq` (5.28); false: `k_eq = 0`.
    pub gas_spring: bool,
}

/// Local equivalent coefficients (5.14) of one damper at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Coefficients {
    /// Equivalent damping `c_eq` (N s/m).
    pub c_eq: f64,
    /// Equivalent stiffness `k_eq` (N/m) of the gas spring.
    pub k_eq: f64,
}

impl DamperSite {
    /// The site of a `TunableDamper` FMU with its parameters as the user gives them
    /// (defaults of the FMU, then the system's values): `damper_model` 1 (fixed orifice) or
    /// 2 (ideal pressure limited), gas spring on. The on-off schemes (3.25), (3.27) switch
    /// on the motion's phase and the higher-order variants have valve dynamics: the energy
    /// rules of section 5.4.2 do not cover them, so they are refused (error names why).
    /// The regularized orifice law (`u_t > 0`) is refused too: (5.17), (5.22) are the
    /// square-root law's.
    pub fn from_tunable(p: &TunableDamperParams) -> PResult<Self> {
        p.damper.validate()?;
        let law = match p.damper_model {
            DamperVariant::FixedOrifice => DamperLaw::FixedOrifice,
            DamperVariant::IdealPressureLimited => DamperLaw::PressureLimited,
            other => {
                return Err(PhysicsError::new(format!(
                    "damper_model = {} ({}): the harmonic linearization covers the fixed-orifice (1) \
                     and ideal pressure-limited (2) dampers only; the on-off schemes switch on the \
                     phase of the motion and the higher-order variants have valve dynamics, which \
                     the energy rules (5.16)-(5.28) do not describe",
                    other.index(),
                    item_name(other)
                )));
            }
        };
        if p.damper.u_t > 0.0 {
            return Err(PhysicsError::new(format!(
                "u_t = {} m/s: the equivalent coefficients (5.17), (5.22) are those of the pure \
                 square-root orifice law (u_t = 0)",
                p.damper.u_t
            )));
        }
        Ok(Self {
            law,
            params: p.damper.clone(),
            gas_spring: true,
        })
    }

    /// The static equilibrium (3.5)-(3.7) the gas spring is linearized about (`None` when
    /// the gas spring is off), checked with the parameters.
    fn equilibrium(&self) -> PResult<Option<StaticEquilibrium>> {
        if let DamperLaw::Viscous { c } = self.law {
            require_non_negative("c (viscous damper)", c)?;
        } else {
            self.params.validate()?;
        }
        Ok(if self.gas_spring {
            Some(static_equilibrium(&self.params)?)
        } else {
            None
        })
    }

    /// [`DamperSite::coefficients`] about a known equilibrium.
    fn coefficients_at(
        &self,
        eq: Option<&StaticEquilibrium>,
        Z: f64,
        omega: f64,
    ) -> PResult<Coefficients> {
        let c_eq = match self.law {
            DamperLaw::FixedOrifice => fixed_orifice_equivalent_damping(&self.params, Z, omega)?,
            DamperLaw::PressureLimited => {
                pressure_limited_equivalent_damping(&self.params, Z, omega)?
            }
            DamperLaw::Viscous { c } => c,
        };
        let k_eq = match eq {
            Some(eq) => gas_spring_equivalent_stiffness(eq, &self.params, Z)?,
            None => 0.0,
        };
        Ok(Coefficients { c_eq, k_eq })
    }

    /// `c_eq`, `k_eq` for the relative displacement `z = Z sin(omega t)` across the damper
    /// ((5.15); `Z >= 0` m, `omega > 0` rad/s): (5.17), (5.22) or the viscous `c`; (5.28)
    /// when the gas spring is on (its `Z -> 0` limit `gamma p_0 A_r^2 / V_0` at `Z = 0`).
    pub fn coefficients(&self, Z: f64, omega: f64) -> PResult<Coefficients> {
        self.coefficients_at(self.equilibrium()?.as_ref(), Z, omega)
    }

    /// The nonlinear forces `(f_d, f_a)` (N, tension +) of this site at `(z, zdot)`: the same
    /// functions the `TunableDamper` FMU evaluates (for Figs. 5.11, 5.12: the equivalent
    /// forces are `c_eq zdot` and `k_eq z`).
    pub fn nonlinear_forces(&self, z: f64, zdot: f64) -> PResult<(f64, f64)> {
        let eq = self.equilibrium()?;
        let model = match self.law {
            DamperLaw::FixedOrifice => DamperModel::FixedOrifice,
            DamperLaw::PressureLimited => DamperModel::PressureLimited,
            DamperLaw::Viscous { c } => {
                let f_a = match &eq {
                    Some(eq) => {
                        damper_outputs(DamperModel::FixedOrifice, z, 0.0, 0.0, &self.params, eq)?
                            .f_a
                    }
                    None => 0.0,
                };
                require_finite("zdot", zdot)?;
                return Ok((c * zdot, f_a));
            }
        };
        // Without the gas spring the orifice force does not depend on the equilibrium.
        let eq = eq.unwrap_or(StaticEquilibrium {
            X_st: 0.0,
            p_0: self.params.p_a,
            V_0: self.params.V_a,
        });
        let o = damper_outputs(model, z, zdot, 0.0, &self.params, &eq)?;
        Ok((o.f_d, if self.gas_spring { o.f_a } else { 0.0 }))
    }
}

// ---------------------------------------------------------------------------------------------
// The vehicle
// ---------------------------------------------------------------------------------------------

/// A vehicle of chapter 5 with its nonlinear dampers and linear tires, as the co-simulated
/// systems connect them (`examples/quarter_car_bump.json`, `examples/pitch_plane_random_road.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Vehicle {
    /// Quarter car (5.1), (5.2), Table 5.1; one damper (body input `f_s`), one tire (`f_t`).
    QuarterCar {
        body: QuarterCarParams,
        damper: DamperSite,
        tire: TireParams,
    },
    /// In-plane bounce-pitch vehicle (5.3)-(5.8), Table 5.2; dampers at the body inputs
    /// `f_s1` (front), `f_s2` (rear), tires at `f_t1`, `f_t2`.
    PitchPlane {
        body: PitchPlaneParams,
        front: DamperSite,
        rear: DamperSite,
        tire_f: TireParams,
        tire_r: TireParams,
    },
}

impl Vehicle {
    /// The damper sites, in the order of [`LinearizedPsd::sites`]: `["suspension"]` for the
    /// quarter car, `["front", "rear"]` for the in-plane vehicle.
    pub fn sites(&self) -> Vec<(&'static str, &DamperSite)> {
        match self {
            Vehicle::QuarterCar { damper, .. } => vec![("suspension", damper)],
            Vehicle::PitchPlane { front, rear, .. } => vec![("front", front), ("rear", rear)],
        }
    }

    /// Number of road inputs `m` of (5.39): 1 (quarter car) or 2 (front, rear).
    pub fn n_inputs(&self) -> usize {
        match self {
            Vehicle::QuarterCar { .. } => 1,
            Vehicle::PitchPlane { .. } => 2,
        }
    }

    /// Names of the outputs of [`Vehicle::frequency_response`] and [`LinearizedPsd::outputs`]:
    /// the body FMU's output variables, then its inputs (the element forces).
    pub fn output_names(&self) -> Vec<&'static str> {
        response::output_names(self)
    }

    /// Complex frequency response `H` (outputs x road inputs, (5.39)) of the linear
    /// equivalent vehicle at `f` (Hz) with the damper coefficients `coefficients` (one per
    /// site): output `k` is `H[(k, i)] X e^{i omega t}` for the road `X e^{i omega t}` under
    /// tire `i` alone. Outputs: [`Vehicle::output_names`]; the suspension deflections
    /// (`z`, `z_1`, `z_2`) are the amplitudes the iteration feeds to (5.17)-(5.28).
    pub fn frequency_response(
        &self,
        coefficients: &[Coefficients],
        f: f64,
    ) -> PResult<DMatrix<C64>> {
        response::frequency_response(self, coefficients, f)
    }
}

// ---------------------------------------------------------------------------------------------
// Road input and frequency grid
// ---------------------------------------------------------------------------------------------

/// The random road of (5.33)-(5.38) under the vehicle: the spectrum `s(f) = s(mu)/v` the
/// `TireRoad` FMU samples, and the delay `tau` of the rear input behind the front (5.36).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RoadInput {
    /// Roughness coefficient `s(mu_0)` (m^3/cycle), Table 5.3.
    pub S_0: f64,
    pub w_1: f64,
    pub w_2: f64,
    /// Vehicle speed `v` (m/s).
    pub v: f64,
    /// Delay `tau` (s) of the rear road input behind the front, `l_fr / v` (5.36); unused by
    /// the quarter car.
    pub tau: f64,
}

impl RoadInput {
    /// From the `TireRoad` parameters of the front tire and (in-plane vehicle) the rear tire:
    /// both must be `road = random` with the same spectrum and speed; `tau` is
    /// `rear.delay - front.delay`.
    pub fn from_road_params(front: &RoadParams, rear: Option<&RoadParams>) -> PResult<Self> {
        for (which, r) in std::iter::once(("front", front)).chain(rear.map(|r| ("rear", r))) {
            r.validate()
                .map_err(|e| PhysicsError::new(format!("{which} road: {e}")))?;
            if r.road != RoadKind::Random {
                return Err(PhysicsError::new(format!(
                    "{which} road: road = {} ({}), the linearized PSD needs the random road (5)",
                    r.road.index(),
                    item_name(r.road)
                )));
            }
        }
        if let Some(r) = rear {
            for (name, a, b) in [
                ("S_0", front.S_0, r.S_0),
                ("w_1", front.w_1, r.w_1),
                ("w_2", front.w_2, r.w_2),
                ("v", front.v, r.v),
            ] {
                if a != b {
                    return Err(PhysicsError::new(format!(
                        "{name}: front {a} and rear {b} differ; (5.35) assumes the rear wheel \
                         follows the front wheel's profile"
                    )));
                }
            }
        }
        Ok(Self {
            S_0: front.S_0,
            w_1: front.w_1,
            w_2: front.w_2,
            v: front.v,
            tau: rear.map_or(0.0, |r| r.delay - front.delay),
        })
    }

    /// Variance (m^2) of the road between `f_a` and `f_b` (Hz), the bracket of (5.29).
    pub fn band_variance(&self, f_a: f64, f_b: f64) -> f64 {
        super::road::band_variance(self.S_0, self.w_1, self.w_2, self.v, f_a, f_b)
    }

    fn validate(&self) -> PResult<()> {
        require_non_negative("S_0", self.S_0)?;
        require_finite("w_1", self.w_1)?;
        require_finite("w_2", self.w_2)?;
        require_positive("v", self.v)?;
        require_finite("tau", self.tau)
    }

    /// One-sided temporal PSD `s(f)` (m^2/Hz) (5.33), (5.34).
    pub fn psd(&self, f: f64) -> f64 {
        super::road::temporal_psd(self.S_0, self.w_1, self.w_2, self.v, f)
    }
}

/// Discrete frequencies `f_j` (Hz), each the geometric centre of its band
/// `[edges[j], edges[j + 1]]`. [`FrequencyGrid::of_random_road`] gives exactly the
/// sinusoids of the `TireRoad` FMU's random road.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyGrid {
    pub f: Vec<f64>,
    /// `f.len() + 1` band edges (Hz), increasing.
    pub edges: Vec<f64>,
}

impl FrequencyGrid {
    /// `n` bands of equal logarithmic width between `f_min` and `f_max` (Hz).
    pub fn log_bands(f_min: f64, f_max: f64, n: usize) -> PResult<Self> {
        require_positive("f_min", f_min)?;
        require_finite("f_max", f_max)?;
        if f_max <= f_min || n == 0 {
            return Err(PhysicsError::new(format!(
                "grid f_min = {f_min} Hz, f_max = {f_max} Hz, n = {n}: needs f_min < f_max and n >= 1"
            )));
        }
        let bands = super::road::log_bands(f_min, f_max, n);
        let mut edges: Vec<f64> = bands.iter().map(|b| b.0).collect();
        edges.push(f_max);
        Ok(Self {
            f: bands.iter().map(|(a, b)| (a * b).sqrt()).collect(),
            edges,
        })
    }

    /// The bands and frequencies of the random road of `road` (`f_min`, `f_max`, `n_freq`),
    /// the same as the `TireRoad` FMU's sinusoids (5.29), (5.30).
    pub fn of_random_road(road: &RoadParams) -> PResult<Self> {
        road.validate()?;
        Self::log_bands(road.f_min, road.f_max, road.n_freq as usize)
    }
}

// ---------------------------------------------------------------------------------------------
// Options and result
// ---------------------------------------------------------------------------------------------

crate::param_enum! {
    /// Initial guess of the coefficients at each frequency (section 5.4.3 leaves it open).
    pub enum InitialGuess: "InitialGuess", "Initial local coefficients of the iteration (5.31)" {
        /// The converged coefficients of the previous (lower) frequency; at the first
        /// frequency, the coefficients at `Z = X_1(omega_j)`.
        Continuation = "continuation", "Converged coefficients of the previous frequency";
        /// The coefficients at `Z = X_1(omega_j)` (relative motion equal to the road's).
        RoadAmplitude = "road_amplitude", "Coefficients at Z = X_1(omega_j)";
        /// `initial_c`, `initial_k` at every frequency and site.
        Given = "given", "initial_c and initial_k at every frequency";
    }
}

crate::param_enum! {
    /// Which amplitude the equivalent coefficients at `f_j` are evaluated at.
    pub enum AmplitudeRule: "AmplitudeRule", "Amplitude of the energy similarity at each frequency" {
        /// Section 5.4.3: the response at `f_j` to the road amplitude (5.29) of the band around
        /// `f_j`, iterated per frequency.
        Band = "band", "Thesis (5.29)-(5.31): the response amplitude to the band's road amplitude, per frequency";
        /// Not in the thesis: each damper moves with the velocity amplitude
        /// `psi sigma_zdot` (and displacement amplitude `psi sigma_z` for the gas spring), the
        /// RMS values of its whole response over the grid (the sinusoid of equal variance for
        /// `psi = sqrt(2)`); one iteration over all frequencies at once. The random
        /// counterpart of (5.14): the damper sees every frequency at once.
        TotalRms = "total_rms", "Not in the thesis: amplitudes psi times the RMS of the whole response, one global iteration";
    }
}

crate::params! {
    /// Options of the linearization (section 5.4.3). Defaults and why:
    /// `docs/thesis-readings.md#harmonic-linearization`.
    pub struct LinearizationOptions {
        amplitude: AmplitudeRule = AmplitudeRule::Band, "",
            "Amplitude rule of the equivalent coefficients: band (thesis 5.29-5.31) or total_rms";
        psi: f64 = std::f64::consts::SQRT_2, "",
            "Constant psi of (5.29) (and of total_rms); sqrt(2): the sinusoid whose variance X^2/2 is the band's", min = 0.0;
        band_octaves: f64 = 1.0, "",
            "Width of the band of (5.29) around f_j in octaves (geometric centre f_j); 0: the grid band of f_j (the TireRoad sinusoid amplitude)", min = 0.0;
        tol: f64 = 1e-9, "",
            "Relative tolerance on each component of the error vector (5.31)", min = 0.0;
        max_iter: i32 = 100, "",
            "Largest number of coefficient updates per frequency", min = 1;
        initial: InitialGuess = InitialGuess::Continuation, "",
            "Initial coefficients of the iteration";
        initial_c: f64 = 1000.0, "N.s/m",
            "Initial c_eq with initial = given", min = 0.0;
        initial_k: f64 = 0.0, "N/m",
            "Initial k_eq with initial = given", min = 0.0;
    }
}

/// The PSD of one output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputPsd {
    /// The body FMU's variable name ([`Vehicle::output_names`]).
    pub name: String,
    /// One-sided PSD (unit^2/Hz) at each grid frequency.
    pub psd: Vec<f64>,
}

/// Per-frequency record of one damper site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SiteRecord {
    /// `"suspension"`, `"front"`, `"rear"` ([`Vehicle::sites`]).
    pub name: String,
    /// Amplitude `Z` (m) of the relative displacement at convergence.
    pub Z: Vec<f64>,
    pub c_eq: Vec<f64>,
    pub k_eq: Vec<f64>,
}

/// The result of [`linearized_psd`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearizedPsd {
    pub grid: FrequencyGrid,
    /// Road amplitude `X_1(omega_j)` (m) of (5.29).
    pub X_1: Vec<f64>,
    /// Road PSD `s(f_j)` (m^2/Hz).
    pub road_psd: Vec<f64>,
    pub outputs: Vec<OutputPsd>,
    pub sites: Vec<SiteRecord>,
    /// Whether (5.31) fell below the tolerance at `f_j`.
    pub converged: Vec<bool>,
    /// Coefficient updates used at `f_j`.
    pub iterations: Vec<u32>,
    /// Largest relative component of the last error vector (5.31) at `f_j`.
    pub error: Vec<f64>,
}

impl LinearizedPsd {
    /// The PSD of output `name`.
    pub fn psd(&self, name: &str) -> Option<&[f64]> {
        self.outputs
            .iter()
            .find(|o| o.name == name)
            .map(|o| o.psd.as_slice())
    }

    /// RMS of output `name` in `[f_a, f_b]` (Hz): `sqrt(sum_j S(f_j) |band_j cap [f_a, f_b]|)`,
    /// each grid PSD value held over its band.
    pub fn band_rms(&self, name: &str, f_a: f64, f_b: f64) -> Option<f64> {
        let psd = self.psd(name)?;
        let e = &self.grid.edges;
        let variance: f64 = (0..psd.len())
            .map(|j| psd[j] * (e[j + 1].min(f_b) - e[j].max(f_a)).max(0.0))
            .sum();
        Some(variance.sqrt())
    }

    /// Frequencies (Hz) where the iteration did not converge.
    pub fn non_converged(&self) -> Vec<f64> {
        self.grid
            .f
            .iter()
            .zip(&self.converged)
            .filter(|(_, c)| !**c)
            .map(|(f, _)| *f)
            .collect()
    }
}
