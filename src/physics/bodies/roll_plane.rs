//! Roll-plane vehicle with beam axle (6.1)-(6.12) and steady-turning roll moment
//! (6.133)-(6.136); Table 6.1.
#![allow(non_snake_case)]

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::super::elements::G;
use super::super::error::{PResult, require_finite, require_non_negative, require_positive};
use super::{
    BodyInputs, ExactStepper, FromVector, ROUNDED_STEP_99_PERCENT, RigidBody, ToVector,
    require_finite_step, require_inputs_finite, require_positive_sum, rounded_step, state_vector,
};

crate::params! {
    /// Parameters of the roll-plane vehicle. Body defaults: Table 6.1; maneuver defaults: see fields.
    ///
    /// The thesis' roll-plane body has NO built-in springs: the suspension forces `f_kj + f_dj` of
    /// (6.1)-(6.4) come entirely from the hydro-pneumatic struts (`f_kj = f_aj`, the gas spring, 6.28),
    /// which are separate elements here. Table 6.1 also lists `h_1` = 1.2 m (cg above ground), which no
    /// equation of the body uses: it is in the block for the FMU's interface only. (Note: `h_2` = 1.4 m above the roll centre
    /// with `h_1` = 1.2 m above ground puts the roll centre below ground; the table values are kept.)
    pub struct RollPlaneParams {
        m_1: f64 = 1460.0, "kg", "Sprung mass (Table 6.1)", min = crate::params::POSITIVE;
        /// Taken about the roll centre in (6.2), as the thesis does, although (6.1)-(6.2) write
        /// bounce and roll about the cg.
        I_1: f64 = 2020.0, "kg.m2", "Roll inertia of the sprung mass (Table 6.1)", min = crate::params::POSITIVE;
        m_2: f64 = 120.0, "kg", "Unsprung (beam axle) mass (Table 6.1)", min = crate::params::POSITIVE;
        I_2: f64 = 140.0, "kg.m2", "Roll inertia of the axle (Table 6.1)", min = crate::params::POSITIVE;
        l_l: f64 = 0.6, "m", "Lateral distance of the left strut from the cg (Table 6.1)";
        l_r: f64 = 0.6, "m", "Lateral distance of the right strut from the cg (Table 6.1)";
        l_wl: f64 = 1.25, "m", "Lateral distance of the left tire from the axle cg (Table 6.1)";
        l_wr: f64 = 1.25, "m", "Lateral distance of the right tire from the axle cg (Table 6.1)";
        h_1: f64 = 1.2, "m", "Height of the sprung-mass cg above ground (Table 6.1); not used by any equation of the model, listed for the interface";
        h_2: f64 = 1.4, "m", "Height of the sprung-mass cg above the roll centre (Table 6.1; 6.135, 6.136)";
        g: f64 = G, "m/s2", "Acceleration of gravity in (6.136) (not stated in the thesis)", min = 0.0;
        a_lat: f64 = 0.0, "m/s2", "Steady lateral acceleration of the built-in turn (0: no turn; Figs. 6.8, 6.9, 6.13, 6.14: 0.5; Figs. 6.10-6.12, 6.15: 1.0)";
        t_turn: f64 = 0.0, "s", "Onset time of the built-in turn";
        /// `lambda = 6.638 / t_rise` ([`ROUNDED_STEP_99_PERCENT`]); 0.5 s is an assumption, the
        /// thesis says only "a rounded step with steep rise".
        t_rise: f64 = 0.5, "s", "Time for the turn's rounded step (3.38) to reach 99 % of a_lat (assumed: Fig. 6.7 is lost)", min = crate::params::POSITIVE;
    }
}

impl RollPlaneParams {
    /// Masses and inertias > 0, `l_l + l_r > 0`, `l_wl + l_wr > 0`, `g >= 0`, `t_rise > 0`,
    /// `h_2`, `a_lat`, `t_turn` finite.
    pub fn validate(&self) -> PResult<()> {
        require_positive("m_1", self.m_1)?;
        require_positive("m_2", self.m_2)?;
        require_positive("I_1", self.I_1)?;
        require_positive("I_2", self.I_2)?;
        require_positive_sum("l_l", self.l_l, "l_r", self.l_r, "the strut track")?;
        require_positive_sum("l_wl", self.l_wl, "l_wr", self.l_wr, "the tire track")?;
        require_finite("h_2", self.h_2)?;
        require_non_negative("g", self.g)?;
        require_finite("a_lat", self.a_lat)?;
        require_finite("t_turn", self.t_turn)?;
        require_positive("t_rise", self.t_rise)
    }

    /// The static load of each tire, `(m_1 + m_2) g / 2`: 7749.9 N with Table 6.1 (the
    /// vehicle is symmetric there, `l_l = l_r`, `l_wl = l_wr`).
    pub fn static_tire_load(&self) -> f64 {
        (self.m_1 + self.m_2) * self.g / 2.0
    }

    /// The static loads of the left and right struts (6.14), `m_1 g l_r / (l_l + l_r)` and
    /// `m_1 g l_l / (l_l + l_r)`: 7161.3 N each with Table 6.1.
    pub fn static_strut_loads(&self) -> [f64; 2] {
        let track = self.l_l + self.l_r;
        [
            self.m_1 * self.g * self.l_r / track,
            self.m_1 * self.g * self.l_l / track,
        ]
    }

    /// Rate `lambda` (1/s) of the maneuver's rounded step (3.38).
    pub fn maneuver_rate(&self) -> f64 {
        ROUNDED_STEP_99_PERCENT / self.t_rise
    }

    /// Closed form of the built-in maneuver's lateral acceleration at time `t`: the rounded step
    /// (3.38) `a_lat (1 - e^{-lambda tau} (1 + lambda tau))`, `tau = t - t_turn`.
    pub fn maneuver_lateral_acceleration(&self, t: f64) -> f64 {
        self.a_lat * rounded_step(self.maneuver_rate(), t - self.t_turn)
    }

    /// (6.10): `[z_l, z_r] = TzM q`, `q = [x_s, x_u, phi_s, phi_u]` (6.5). The matrix is the
    /// authority (the text's `z_l` has a typo `l_r phi_u`, see
    /// `docs/thesis-readings.md#roll-plane-deflection`). Left strut at `-l_l`.
    pub fn TzM(&self) -> SMatrix<f64, 2, 4> {
        SMatrix::<f64, 2, 4>::new(
            1.0, -1.0, -self.l_l, self.l_l, //
            1.0, -1.0, self.l_r, -self.l_r,
        )
    }

    /// (6.11): tire upper (contact-point) displacements `[x_tl, x_tr] = TzM1 q`; with (6.12) the
    /// tire deflections are `z_t = TzM1 q - x_road`.
    pub fn TzM1(&self) -> SMatrix<f64, 2, 4> {
        SMatrix::<f64, 2, 4>::new(
            0.0, 1.0, 0.0, -self.l_wl, //
            0.0, 1.0, 0.0, self.l_wr,
        )
    }
}

/// State of the roll-plane vehicle: `q = [x_s, x_u, phi_s, phi_u]` (6.5), its rates, and the
/// state of the built-in maneuver (its lateral acceleration and the rate of that).
/// `phi_s > 0` raises the right side (the right strut is at `+l_r`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct RollPlaneState {
    pub x_s: f64,
    pub x_u: f64,
    pub phi_s: f64,
    pub phi_u: f64,
    pub xdot_s: f64,
    pub xdot_u: f64,
    pub phidot_s: f64,
    pub phidot_u: f64,
    /// Lateral acceleration of the built-in maneuver (m/s^2), the rounded step (3.38).
    pub a_man: f64,
    /// Its rate (m/s^3).
    pub adot_man: f64,
}

state_vector!(RollPlaneState, 10;
    x_s, x_u, phi_s, phi_u, xdot_s, xdot_u, phidot_s, phidot_u, a_man, adot_man);

impl RollPlaneState {
    /// The 8 mechanical states (all but the maneuver's).
    fn mechanical(&self) -> SVector<f64, 8> {
        SVector::from([
            self.x_s,
            self.x_u,
            self.phi_s,
            self.phi_u,
            self.xdot_s,
            self.xdot_u,
            self.phidot_s,
            self.phidot_u,
        ])
    }
    /// The state with these mechanical states and the maneuver at rest.
    fn from_mechanical(v: &SVector<f64, 8>) -> Self {
        Self {
            x_s: v[0],
            x_u: v[1],
            phi_s: v[2],
            phi_u: v[3],
            xdot_s: v[4],
            xdot_u: v[5],
            phidot_s: v[6],
            phidot_u: v[7],
            a_man: 0.0,
            adot_man: 0.0,
        }
    }
    fn q(&self) -> SVector<f64, 4> {
        SVector::from([self.x_s, self.x_u, self.phi_s, self.phi_u])
    }
    fn qdot(&self) -> SVector<f64, 4> {
        SVector::from([self.xdot_s, self.xdot_u, self.phidot_s, self.phidot_u])
    }
}

/// Inputs of the roll-plane vehicle (also used for their rates). Forces in N, tension +.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct RollPlaneInputs {
    /// Left / right strut forces `f_l = f_kl + f_dl`, `f_r` (6.1)-(6.4).
    pub f_l: f64,
    pub f_r: f64,
    /// Left / right tire forces `f_tl = k_tl z_tl + c_tl zdot_tl`, `f_tr` (6.3, 6.4).
    pub f_tl: f64,
    pub f_tr: f64,
    /// External lateral acceleration (m/s^2), added to the built-in maneuver; positive toward
    /// the right side (`+l_r`), i.e. the centripetal acceleration of a turn to the right.
    pub a_lat_in: f64,
}

impl RollPlaneInputs {
    const NAMES: [&'static str; 5] = ["f_l", "f_r", "f_tl", "f_tr", "a_lat_in"];
    /// Input vector of the state-space model; the last entry is the maneuver's target `w`
    /// (`a_lat` after `t_turn`, 0 before).
    fn to_vector(self, maneuver_target: f64) -> SVector<f64, 6> {
        let (f_l, f_r, f_tl, f_tr, a_lat_in) =
            (self.f_l, self.f_r, self.f_tl, self.f_tr, self.a_lat_in);
        SVector::from([f_l, f_r, f_tl, f_tr, a_lat_in, maneuver_target])
    }
    fn values(self) -> SVector<f64, 5> {
        SVector::from([self.f_l, self.f_r, self.f_tl, self.f_tr, self.a_lat_in])
    }
    fn from_vector(u: &SVector<f64, 5>) -> Self {
        Self {
            f_l: u[0],
            f_r: u[1],
            f_tl: u[2],
            f_tr: u[3],
            a_lat_in: u[4],
        }
    }
}

impl BodyInputs for RollPlaneInputs {
    fn validate(&self, rate: bool) -> PResult<()> {
        let values = [self.f_l, self.f_r, self.f_tl, self.f_tr, self.a_lat_in];
        require_inputs_finite(&Self::NAMES, &values, rate)
    }
}

/// Accelerations of the roll-plane vehicle.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct RollPlaneAccelerations {
    pub xddot_s: f64,
    pub xddot_u: f64,
    pub phiddot_s: f64,
    pub phiddot_u: f64,
}

/// Outputs of the roll-plane vehicle.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct RollPlaneOutputs {
    pub x_s: f64,
    pub x_u: f64,
    pub phi_s: f64,
    pub phi_u: f64,
    pub xdot_s: f64,
    pub xdot_u: f64,
    pub phidot_s: f64,
    pub phidot_u: f64,
    pub xddot_s: f64,
    pub xddot_u: f64,
    pub phiddot_s: f64,
    pub phiddot_u: f64,
    /// Strut deflections (6.8, 6.10), extension +, and rates.
    pub z_l: f64,
    pub z_r: f64,
    pub zdot_l: f64,
    pub zdot_r: f64,
    /// Tire contact-point (upper tire point) motions (6.9, 6.11).
    pub x_tl: f64,
    pub x_tr: f64,
    pub xdot_tl: f64,
    pub xdot_tr: f64,
    /// Total lateral acceleration `a_l = a_man + a_lat_in` (m/s^2).
    pub a_l: f64,
    /// Total external roll moment on the sprung mass `T_sphi` (N m), (6.133).
    pub T_sphi: f64,
}

/// Roll-plane vehicle with beam axle (6.1)-(6.12) and steady-turning roll moment (6.133)-(6.136).
///
/// Maneuver: the lateral acceleration of the built-in turn is the rounded step (3.38), generated
/// exactly by the critically damped filter `a_man'' = lambda^2 (w - a_man) - 2 lambda a_man'`,
/// `w = a_lat` for `t >= t_turn`, else 0, started at rest; it is part of the linear state, so a step
/// is exact. The one step that contains `t_turn` is split there (two uncached sub-steps).
/// Because the maneuver lives in the state, a run that starts after `t_turn` from a state at rest
/// begins its turn at its start time; [`RollPlaneParams::maneuver_lateral_acceleration`] is the
/// closed form for a run that starts before `t_turn`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RollPlaneBody {
    params: RollPlaneParams,
    stepper: ExactStepper<10, 6>,
    /// The 8 mechanical states with the 5 inputs, for steps without a built-in maneuver
    /// (`a_lat = 0` and the maneuver state at rest, which it then stays at). Such a step of the
    /// 10-state system adds only exact zeros (`Phi_ij 0`, `Gamma_ij 0`) to the mechanical
    /// states, so this one is the same step (up to the rounding of its matrix exponential,
    /// ~1e-16) with two thirds of the work.
    mechanical: ExactStepper<8, 5>,
}

impl RollPlaneBody {
    pub fn new(params: RollPlaneParams) -> PResult<Self> {
        params.validate()?;
        let p = params.clone();
        let stepper = ExactStepper::from_linear_rhs(|x, u: &SVector<f64, 6>| {
            let i = RollPlaneInputs::from_vector(&u.fixed_rows::<5>(0).into_owned());
            Self::rate(&p, &RollPlaneState::from_vector(x), &i, u[5])
        });
        let mechanical = ExactStepper::from_linear_rhs(|x, u| {
            let s = RollPlaneState::from_mechanical(x);
            Self::rate(&p, &s, &RollPlaneInputs::from_vector(u), 0.0)
                .fixed_rows::<8>(0)
                .into_owned()
        });
        Ok(Self {
            params,
            stepper,
            mechanical,
        })
    }

    pub fn params(&self) -> &RollPlaneParams {
        &self.params
    }

    /// Time derivative of the state `(q, qdot, a_man, adot_man)`: the accelerations
    /// (6.1)-(6.4) and the critically damped maneuver filter
    /// `a_man'' = lambda^2 (w - a_man) - 2 lambda a_man'` toward the target `w`.
    fn rate(
        p: &RollPlaneParams,
        s: &RollPlaneState,
        i: &RollPlaneInputs,
        maneuver_target: f64,
    ) -> SVector<f64, 10> {
        let a = Self::accelerations_unchecked(p, s, i);
        let lambda = p.maneuver_rate();
        let addot_man = lambda * lambda * (maneuver_target - s.a_man) - 2.0 * lambda * s.adot_man;
        SVector::from([
            s.xdot_s,
            s.xdot_u,
            s.phidot_s,
            s.phidot_u,
            a.xddot_s,
            a.xddot_u,
            a.phiddot_s,
            a.phiddot_u,
            s.adot_man,
            addot_man,
        ])
    }

    /// External roll moment (6.133)-(6.136): `T_sphi = m_1 a_l h_2 + m_1 g h_2 phi_s`. Sign: the
    /// thesis' `+T` on the right of (6.2) drives `+phi_s`, and the gravity term has the sign of
    /// `phi_s` (destabilizing). So `a_l > 0` rolls the body to `+phi_s` (left side down): the outward
    /// roll of a turn to the right; with `phi_s` the cg moves over the roll centre toward the low side.
    pub fn roll_moment(p: &RollPlaneParams, phi_s: f64, a_l: f64) -> f64 {
        p.m_1 * p.h_2 * (a_l + p.g * phi_s)
    }

    /// (6.1)-(6.4) as `M qddot = -TzM^T f_strut - TzM1^T f_tire + [0, 0, T_sphi, 0]`,
    /// `M = diag(m_1, m_2, I_1, I_2)`: tension forces do virtual work `-f . dz`, so the transposes of
    /// the coordinate transforms (6.10), (6.11) map them to generalized forces (geometry written once).
    #[inline]
    fn accelerations_unchecked(
        p: &RollPlaneParams,
        s: &RollPlaneState,
        i: &RollPlaneInputs,
    ) -> RollPlaneAccelerations {
        let strut = SVector::<f64, 2>::from([i.f_l, i.f_r]);
        let tire = SVector::<f64, 2>::from([i.f_tl, i.f_tr]);
        let T_sphi = Self::roll_moment(p, s.phi_s, s.a_man + i.a_lat_in);
        let Q = -(p.TzM().transpose() * strut) - p.TzM1().transpose() * tire
            + SVector::<f64, 4>::from([0.0, 0.0, T_sphi, 0.0]);
        RollPlaneAccelerations {
            xddot_s: Q[0] / p.m_1,
            xddot_u: Q[1] / p.m_2,
            phiddot_s: Q[2] / p.I_1,
            phiddot_u: Q[3] / p.I_2,
        }
    }

    /// Accelerations at the current instant (direct feedthrough of the forces), (6.1)-(6.4).
    #[inline]
    pub fn accelerations(
        &self,
        state: &RollPlaneState,
        inputs: &RollPlaneInputs,
    ) -> PResult<RollPlaneAccelerations> {
        inputs.validate(false)?;
        Ok(Self::accelerations_unchecked(&self.params, state, inputs))
    }

    /// Exact step from time `t` to `t + h` for inputs `inputs + rates * s`; the step containing
    /// `t_turn` is split there. On error the state is unchanged.
    pub fn step(
        &mut self,
        state: &mut RollPlaneState,
        t: f64,
        inputs: &RollPlaneInputs,
        rates: &RollPlaneInputs,
        h: f64,
    ) -> PResult<()> {
        require_finite("t", t)?;
        require_positive("h (step size, s)", h)?;
        let (a_lat, t_turn) = (self.params.a_lat, self.params.t_turn);
        if a_lat == 0.0 && state.a_man == 0.0 && state.adot_man == 0.0 {
            let x = self.mechanical.advance(
                &state.mechanical(),
                &inputs.values(),
                &rates.values(),
                h,
            )?;
            require_finite_step(&x, "RollPlaneBody", inputs, rates)?;
            *state = RollPlaneState::from_mechanical(&x);
            return Ok(());
        }
        let x0 = state.to_vector();
        let x = if t >= t_turn || t + h <= t_turn {
            let target = if t >= t_turn { a_lat } else { 0.0 };
            self.stepper
                .advance(&x0, &inputs.to_vector(target), &rates.to_vector(0.0), h)?
        } else {
            let h_before = t_turn - t;
            let x_mid = self.stepper.advance_uncached(
                &x0,
                &inputs.to_vector(0.0),
                &rates.to_vector(0.0),
                h_before,
            )?;
            let u_mid = inputs.to_vector(a_lat) + rates.to_vector(0.0) * h_before;
            self.stepper
                .advance_uncached(&x_mid, &u_mid, &rates.to_vector(0.0), h - h_before)?
        };
        require_finite_step(&x, "RollPlaneBody", inputs, rates)?;
        *state = RollPlaneState::from_vector(&x);
        Ok(())
    }
}

impl RigidBody for RollPlaneBody {
    type Params = RollPlaneParams;
    type State = RollPlaneState;
    type Inputs = RollPlaneInputs;
    type Outputs = RollPlaneOutputs;

    fn build(params: RollPlaneParams) -> PResult<Self> {
        Self::new(params)
    }

    #[inline]
    fn step_at(
        &mut self,
        state: &mut RollPlaneState,
        t: f64,
        inputs: &RollPlaneInputs,
        rates: &RollPlaneInputs,
        h: f64,
    ) -> PResult<()> {
        self.step(state, t, inputs, rates, h)
    }

    #[inline]
    fn outputs(
        &self,
        state: &RollPlaneState,
        inputs: &RollPlaneInputs,
    ) -> PResult<RollPlaneOutputs> {
        let a = self.accelerations(state, inputs)?;
        let p = &self.params;
        let (q, qdot) = (state.q(), state.qdot());
        let (z, zdot) = (p.TzM() * q, p.TzM() * qdot);
        let (x_t, xdot_t) = (p.TzM1() * q, p.TzM1() * qdot);
        let a_l = state.a_man + inputs.a_lat_in;
        Ok(RollPlaneOutputs {
            x_s: state.x_s,
            x_u: state.x_u,
            phi_s: state.phi_s,
            phi_u: state.phi_u,
            xdot_s: state.xdot_s,
            xdot_u: state.xdot_u,
            phidot_s: state.phidot_s,
            phidot_u: state.phidot_u,
            xddot_s: a.xddot_s,
            xddot_u: a.xddot_u,
            phiddot_s: a.phiddot_s,
            phiddot_u: a.phiddot_u,
            z_l: z[0],
            z_r: z[1],
            zdot_l: zdot[0],
            zdot_r: zdot[1],
            x_tl: x_t[0],
            x_tr: x_t[1],
            xdot_tl: xdot_t[0],
            xdot_tr: xdot_t[1],
            a_l,
            T_sphi: Self::roll_moment(p, state.phi_s, a_l),
        })
    }

    /// [`Self::rate`] at time `t` (the maneuver's target is `a_lat` from `t_turn` on, 0 before),
    /// with the inputs checked: the continuous-time view for a monolithic reference.
    fn state_rate(
        &self,
        t: f64,
        state: &RollPlaneState,
        inputs: &RollPlaneInputs,
    ) -> PResult<RollPlaneState> {
        inputs.validate(false)?;
        let p = &self.params;
        let target = if t >= p.t_turn { p.a_lat } else { 0.0 };
        Ok(RollPlaneState::from_vector(&Self::rate(
            p, state, inputs, target,
        )))
    }

    /// The outputs read the maneuver only through `a_man` (`a_l`, `T_sphi`), whose rate
    /// `adot_man` is a state: the time-dependent target (through `addot_man`) does not enter.
    fn output_rates(
        &self,
        state: &RollPlaneState,
        inputs: &RollPlaneInputs,
        rates: &RollPlaneInputs,
    ) -> PResult<RollPlaneOutputs> {
        inputs.validate(false)?;
        let rate = Self::rate(&self.params, state, inputs, 0.0);
        self.outputs(&RollPlaneState::from_vector(&rate), rates)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::bodies::test_support::{rk4, simpson};
    use approx::assert_relative_eq;

    fn no_turn() -> RollPlaneParams {
        RollPlaneParams {
            a_lat: 0.0,
            ..Default::default()
        }
    }

    /// Without a maneuver the step runs on the 8 mechanical states; it must give the numbers of
    /// the 10-state system (whose maneuver rows and columns only add zeros) up to the rounding
    /// of the two matrix exponentials.
    #[test]
    fn the_mechanical_step_is_the_full_step_without_a_maneuver() {
        let params = RollPlaneParams {
            l_r: 0.7, // asymmetric: bounce and roll coupled
            l_wr: 1.1,
            ..no_turn()
        };
        let mut body = RollPlaneBody::new(params).unwrap();
        let (mut state, h) = (RollPlaneState::default(), 1e-3);
        for k in 0..400 {
            let t = k as f64 * h;
            let inputs = RollPlaneInputs {
                f_l: 300.0 * (7.0 * t).sin(),
                f_r: -120.0 * (3.0 * t).cos(),
                f_tl: 50.0 * (11.0 * t).sin(),
                f_tr: 80.0,
                a_lat_in: 0.4 * (2.0 * t).sin(),
            };
            let rates = RollPlaneInputs {
                f_l: 2100.0 * (7.0 * t).cos(),
                f_r: 360.0 * (3.0 * t).sin(),
                f_tl: 550.0 * (11.0 * t).cos(),
                f_tr: 0.0,
                a_lat_in: 0.8 * (2.0 * t).cos(),
            };
            let full = body
                .stepper
                .advance(
                    &state.to_vector(),
                    &inputs.to_vector(0.0),
                    &rates.to_vector(0.0),
                    h,
                )
                .unwrap();
            body.step(&mut state, t, &inputs, &rates, h).unwrap();
            let scale = full.amax();
            for (a, b) in state.to_vector().iter().zip(full.iter()) {
                assert!((a - b).abs() <= 1e-13 * scale, "step {k}: {a} vs {b}");
            }
            state = RollPlaneState::from_vector(&full); // compare single steps
        }
        assert!(
            state.phi_s.abs() > 1e-4 && state.x_s.abs() > 1e-5,
            "{state:?}"
        );
    }

    #[test]
    fn roll_plane_newton_at_t0_by_hand() {
        let body = RollPlaneBody::new(no_turn()).unwrap();
        let at_rest = RollPlaneState::default();
        // Left strut pulling 100 N (at -0.6 m): body down and rolling + (left side down), axle up.
        let a = body
            .accelerations(
                &at_rest,
                &RollPlaneInputs {
                    f_l: 100.0,
                    ..Default::default()
                },
            )
            .unwrap();
        assert_relative_eq!(a.xddot_s, -100.0 / 1460.0, max_relative = 1e-14);
        assert_relative_eq!(a.phiddot_s, 100.0 * 0.6 / 2020.0, max_relative = 1e-14);
        assert_relative_eq!(a.xddot_u, 100.0 / 120.0, max_relative = 1e-14);
        assert_relative_eq!(a.phiddot_u, -100.0 * 0.6 / 140.0, max_relative = 1e-14);
        // Right tire pulling 300 N (at +1.25 m): axle down and rolling -.
        let a = body
            .accelerations(
                &at_rest,
                &RollPlaneInputs {
                    f_tr: 300.0,
                    ..Default::default()
                },
            )
            .unwrap();
        assert_relative_eq!(a.xddot_u, -300.0 / 120.0, max_relative = 1e-14);
        assert_relative_eq!(a.phiddot_u, -300.0 * 1.25 / 140.0, max_relative = 1e-14);
        assert_eq!((a.xddot_s, a.phiddot_s), (0.0, 0.0));
        // Lateral acceleration 1 m/s^2 and roll 0.01 rad: T = 1460 * 1.4 * (1 + 9.81 * 0.01).
        let s = RollPlaneState {
            phi_s: 0.01,
            ..Default::default()
        };
        let o = body
            .outputs(
                &s,
                &RollPlaneInputs {
                    a_lat_in: 1.0,
                    ..Default::default()
                },
            )
            .unwrap();
        assert_relative_eq!(o.T_sphi, 1460.0 * 1.4 * 1.0981, max_relative = 1e-14);
        assert_relative_eq!(
            o.phiddot_s,
            1460.0 * 1.4 * 1.0981 / 2020.0,
            max_relative = 1e-14
        );
        // Deflections (6.10) and contact points (6.11).
        let s = RollPlaneState {
            x_s: 0.01,
            x_u: 0.002,
            phi_s: 0.02,
            phi_u: -0.004,
            ..Default::default()
        };
        let o = body.outputs(&s, &RollPlaneInputs::default()).unwrap();
        assert_relative_eq!(
            o.z_l,
            (0.01 - 0.6 * 0.02) - (0.002 + 0.6 * 0.004),
            max_relative = 1e-14
        );
        assert_relative_eq!(
            o.z_r,
            (0.01 + 0.6 * 0.02) - (0.002 - 0.6 * 0.004),
            max_relative = 1e-14
        );
        assert_relative_eq!(o.x_tl, 0.002 + 1.25 * 0.004, max_relative = 1e-14);
        assert_relative_eq!(o.x_tr, 0.002 - 1.25 * 0.004, max_relative = 1e-14);
    }

    /// Opposite strut forces roll without bounce; equal strut forces bounce without roll (l_l = l_r).
    #[test]
    fn roll_plane_pure_roll_and_pure_bounce() {
        let mut body = RollPlaneBody::new(RollPlaneParams {
            a_lat: 0.0,
            ..Default::default()
        })
        .unwrap();
        for (f_l, f_r, expect_roll) in [(500.0, -500.0, true), (500.0, 500.0, false)] {
            let (mut s, mut t) = (RollPlaneState::default(), 0.0);
            let i = RollPlaneInputs {
                f_l,
                f_r,
                f_tl: 0.2 * f_l,
                f_tr: 0.2 * f_r,
                a_lat_in: 0.0,
            };
            let r = RollPlaneInputs {
                f_l: -f_l,
                f_r: -f_r,
                ..Default::default()
            };
            let a = body.accelerations(&s, &i).unwrap();
            for _ in 0..200 {
                body.step(&mut s, t, &i, &r, 5e-3).unwrap();
                t += 5e-3;
            }
            let (roll, bounce) = (s.phi_s.abs() + s.phi_u.abs(), s.x_s.abs() + s.x_u.abs());
            if expect_roll {
                assert!(a.xddot_s == 0.0 && a.xddot_u == 0.0 && a.phiddot_s != 0.0);
                assert!(
                    roll > 1e-3 && bounce < 1e-14 * roll,
                    "roll {roll}, bounce {bounce}"
                );
            } else {
                assert!(a.phiddot_s == 0.0 && a.phiddot_u == 0.0 && a.xddot_s != 0.0);
                assert!(
                    bounce > 1e-3 && roll < 1e-14 * bounce,
                    "roll {roll}, bounce {bounce}"
                );
            }
        }
    }

    /// Without strut forces (no built-in springs), (6.136) makes the sprung roll unstable:
    /// `phi_s = phi_0 cosh(sqrt(m_1 g h_2 / I_1) t)`.
    #[test]
    fn roll_plane_gravity_roll_divergence_closed_form() {
        let p = no_turn();
        let rate = (p.m_1 * p.g * p.h_2 / p.I_1).sqrt();
        let mut body = RollPlaneBody::new(p).unwrap();
        let mut s = RollPlaneState {
            phi_s: 1e-3,
            ..Default::default()
        };
        let zero = RollPlaneInputs::default();
        for k in 1..=400 {
            body.step(&mut s, 0.0, &zero, &zero, 5e-3).unwrap();
            assert_relative_eq!(
                s.phi_s,
                1e-3 * (rate * k as f64 * 5e-3).cosh(),
                max_relative = 1e-12
            );
        }
        assert_eq!((s.x_s, s.x_u, s.phi_u), (0.0, 0.0, 0.0));
    }

    #[test]
    fn roll_plane_zero_inputs_stay_at_rest() {
        let mut body = RollPlaneBody::new(no_turn()).unwrap();
        let mut s = RollPlaneState::default();
        for k in 0..1000 {
            body.step(
                &mut s,
                k as f64 * 1e-3,
                &RollPlaneInputs::default(),
                &RollPlaneInputs::default(),
                1e-3,
            )
            .unwrap();
        }
        assert_eq!(s, RollPlaneState::default());
    }

    /// The maneuver state follows the closed form (3.38) also across a split step at `t_turn`; the
    /// angular momentum `I_1 phidot_s + I_2 phidot_u` gains exactly `int T dt` (g = 0, no forces).
    #[test]
    fn roll_plane_maneuver_exact_and_angular_impulse() {
        let p = RollPlaneParams {
            a_lat: 1.0,
            t_turn: 0.1234,
            t_rise: 0.4,
            g: 0.0,
            ..Default::default()
        };
        let lambda = p.maneuver_rate();
        assert_relative_eq!(rounded_step(lambda, p.t_rise), 0.99, max_relative = 1e-14);
        let mut body = RollPlaneBody::new(p.clone()).unwrap();
        let (mut s, h) = (RollPlaneState::default(), 0.01);
        let zero = RollPlaneInputs::default();
        for k in 0..150 {
            let t = k as f64 * h;
            body.step(&mut s, t, &zero, &zero, h).unwrap();
            assert_relative_eq!(
                s.a_man,
                p.maneuver_lateral_acceleration(t + h),
                epsilon = 1e-14,
                max_relative = 1e-12
            );
        }
        let tau = 1.5 - p.t_turn;
        let integral_a = p.a_lat
            * (tau - 2.0 / lambda * (1.0 - (-lambda * tau).exp()) + tau * (-lambda * tau).exp());
        let H = p.I_1 * s.phidot_s + p.I_2 * s.phidot_u;
        assert_relative_eq!(H, p.m_1 * p.h_2 * integral_a, max_relative = 1e-11);
    }

    /// Exact steps with forces, external lateral input and maneuver (split at t_turn) vs RK4 driven
    /// by the closed-form maneuver; linear momentum balance and energy balance (g = 0).
    #[test]
    fn roll_plane_rk4_momentum_and_energy() {
        let p = RollPlaneParams {
            l_r: 0.7,
            l_wr: 1.3,
            g: 0.0,
            a_lat: 0.8,
            t_turn: 0.2555,
            t_rise: 0.3,
            ..Default::default()
        };
        let body = RollPlaneBody::new(p.clone()).unwrap();
        let i = RollPlaneInputs {
            f_l: 400.0,
            f_r: -150.0,
            f_tl: 100.0,
            f_tr: 250.0,
            a_lat_in: 0.2,
        };
        let r = RollPlaneInputs {
            f_l: -600.0,
            f_r: 900.0,
            f_tl: -300.0,
            f_tr: 100.0,
            a_lat_in: -0.4,
        };
        let at = |t: f64| RollPlaneInputs {
            f_l: i.f_l + r.f_l * t,
            f_r: i.f_r + r.f_r * t,
            f_tl: i.f_tl + r.f_tl * t,
            f_tr: i.f_tr + r.f_tr * t,
            a_lat_in: i.a_lat_in + r.a_lat_in * t,
        };
        let (h, n) = (1e-3, 1000);
        let mut s = RollPlaneState {
            x_s: 0.01,
            phi_u: 0.002,
            phidot_s: 0.01,
            ..Default::default()
        };
        let reference = rk4(
            SVector::<f64, 8>::from_iterator(s.to_vector().iter().copied().take(8)),
            h * n as f64,
            20 * n,
            |x, t| {
                let mut st = RollPlaneState::default();
                (
                    st.x_s,
                    st.x_u,
                    st.phi_s,
                    st.phi_u,
                    st.xdot_s,
                    st.xdot_u,
                    st.phidot_s,
                    st.phidot_u,
                ) = (x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
                st.a_man = p.maneuver_lateral_acceleration(t);
                let a = RollPlaneBody::accelerations_unchecked(&p, &st, &at(t));
                SVector::from([
                    x[4],
                    x[5],
                    x[6],
                    x[7],
                    a.xddot_s,
                    a.xddot_u,
                    a.phiddot_s,
                    a.phiddot_u,
                ])
            },
        );
        let momentum = |s: &RollPlaneState| p.m_1 * s.xdot_s + p.m_2 * s.xdot_u;
        let kinetic = |s: &RollPlaneState| {
            0.5 * (p.m_1 * s.xdot_s.powi(2)
                + p.m_2 * s.xdot_u.powi(2)
                + p.I_1 * s.phidot_s.powi(2)
                + p.I_2 * s.phidot_u.powi(2))
        };
        let power = |s: &RollPlaneState, t: f64| {
            let f = at(t);
            let o = body.outputs(s, &f).unwrap();
            -f.f_l * o.zdot_l - f.f_r * o.zdot_r - f.f_tl * o.xdot_tl - f.f_tr * o.xdot_tr
                + o.T_sphi * s.phidot_s
        };
        let (P0, E0) = (momentum(&s), kinetic(&s));
        let mut samples = vec![power(&s, 0.0)];
        let mut stepper = body.clone();
        for k in 0..n {
            let t = k as f64 * h;
            stepper.step(&mut s, t, &at(t), &r, h).unwrap();
            samples.push(power(&s, t + h));
        }
        for (got, want) in s.to_vector().iter().zip(reference.iter()) {
            assert_relative_eq!(*got, *want, epsilon = 1e-11, max_relative = 1e-9);
        }
        let T_end = h * n as f64;
        let tire_impulse = (i.f_tl + i.f_tr) * T_end + 0.5 * (r.f_tl + r.f_tr) * T_end * T_end;
        assert_relative_eq!(momentum(&s) - P0, -tire_impulse, max_relative = 1e-10);
        // The maneuver's rate jumps in slope at t_turn = 0.2555 (C1): Simpson error stays small.
        assert_relative_eq!(kinetic(&s) - E0, simpson(&samples, h), max_relative = 1e-7);
    }

    /// Saving and restoring the state reproduces a run bit-exactly (also across the split step).
    #[test]
    fn roll_plane_state_restore_is_bit_exact() {
        let mut body = RollPlaneBody::new(RollPlaneParams {
            a_lat: 0.5,
            t_turn: 0.0125,
            ..Default::default()
        })
        .unwrap();
        let i = RollPlaneInputs {
            f_l: 10.0,
            f_r: -3.0,
            f_tl: 1.0,
            f_tr: 2.0,
            a_lat_in: 0.1,
        };
        let mut s = RollPlaneState::default();
        body.step(&mut s, 0.0, &i, &i, 0.01).unwrap();
        let saved = s;
        let mut first = s;
        for k in 1..5 {
            body.step(&mut first, k as f64 * 0.01, &i, &i, 0.01)
                .unwrap();
        }
        let mut again = saved;
        let mut fresh = RollPlaneBody::new(body.params().clone()).unwrap();
        for k in 1..5 {
            fresh
                .step(&mut again, k as f64 * 0.01, &i, &i, 0.01)
                .unwrap();
        }
        assert_eq!(first, again);
        assert!(first.a_man > 0.0);
    }

    #[test]
    fn roll_plane_validation() {
        for (p, start) in [
            (
                RollPlaneParams {
                    l_l: 0.0,
                    l_r: 0.0,
                    ..Default::default()
                },
                "l_l + l_r",
            ),
            (
                RollPlaneParams {
                    l_wl: -2.0,
                    ..Default::default()
                },
                "l_wl + l_wr",
            ),
            (
                RollPlaneParams {
                    I_1: -1.0,
                    ..Default::default()
                },
                "I_1 = -1",
            ),
            (
                RollPlaneParams {
                    m_2: 0.0,
                    ..Default::default()
                },
                "m_2 = 0",
            ),
            (
                RollPlaneParams {
                    t_rise: 0.0,
                    ..Default::default()
                },
                "t_rise = 0",
            ),
            (
                RollPlaneParams {
                    h_2: f64::NAN,
                    ..Default::default()
                },
                "h_2 = NaN",
            ),
        ] {
            let e = p.validate().unwrap_err();
            assert!(e.0.starts_with(start), "{e}");
            assert!(RollPlaneBody::new(p).is_err());
        }
        let mut body = RollPlaneBody::new(RollPlaneParams::default()).unwrap();
        let mut s = RollPlaneState::default();
        let bad = RollPlaneInputs {
            a_lat_in: f64::NAN,
            ..Default::default()
        };
        assert!(
            body.step(&mut s, 0.0, &bad, &RollPlaneInputs::default(), 0.01)
                .unwrap_err()
                .0
                .starts_with("a_lat_in")
        );
        assert!(
            body.step(
                &mut s,
                f64::NAN,
                &RollPlaneInputs::default(),
                &RollPlaneInputs::default(),
                0.01
            )
            .is_err()
        );
        // A step so large that e^(A h) overflows (the free roll is unstable) is an error, not inf.
        assert!(
            body.step(
                &mut s,
                0.0,
                &RollPlaneInputs::default(),
                &RollPlaneInputs::default(),
                1e6
            )
            .is_err()
        );
        assert_eq!(s, RollPlaneState::default());
    }
}
