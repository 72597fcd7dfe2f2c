//! Roll-plane vehicle with beam axle (6.1)-(6.12) and steady-turning roll moment
//! (6.133)-(6.136); Table 6.1.
#![allow(non_snake_case)]

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::super::elements::G;
use super::super::error::{PResult, require_finite, require_non_negative, require_positive};
use super::{
    BodyInputs, ExactStepper, FromVector, ROUNDED_STEP_99_PERCENT, RigidBody, ToVector,
    require_finite_step, require_positive_sum, rounded_step, state_vector,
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

crate::signals! {
    /// Inputs of the roll-plane vehicle (also used for their rates). Forces in N, tension +.
    pub struct RollPlaneInputs, list roll_plane_inputs {
        f_l: "N", "Left strut force f_kl + f_dl between body and axle, positive in tension (6.1-6.4)";
        f_r: "N", "Right strut force f_kr + f_dr between body and axle, positive in tension (6.1-6.4)";
        f_tl: "N", "Left tire force on the axle, positive in tension: k_tl z_tl + c_tl zdot_tl (6.3, 6.4, 6.12)";
        f_tr: "N", "Right tire force on the axle, positive in tension: k_tr z_tr + c_tr zdot_tr (6.3, 6.4, 6.12)";
        a_lat_in: "m/s2", "External lateral acceleration, added to the built-in maneuver; positive toward the right side (6.135)";
    }
}

impl RollPlaneInputs {
    /// Input vector of the state-space model; the last entry is the maneuver's target `w`
    /// (`a_lat` after `t_turn`, 0 before).
    fn to_vector(self, maneuver_target: f64) -> SVector<f64, 6> {
        let [f_l, f_r, f_tl, f_tr, a_lat_in] = self.to_array();
        SVector::from([f_l, f_r, f_tl, f_tr, a_lat_in, maneuver_target])
    }
    fn values(self) -> SVector<f64, 5> {
        SVector::from(self.to_array())
    }
    fn from_vector(u: &SVector<f64, 5>) -> Self {
        Self::from_array((*u).into())
    }
}

crate::signals! {
    /// Outputs of the roll-plane vehicle.
    pub struct RollPlaneOutputs, list roll_plane_outputs {
        x_s: "m", "Bounce of the sprung-mass cg from static equilibrium, up positive (6.1, 6.5)";
        xdot_s: "m/s", "Sprung-mass bounce velocity";
        xddot_s: "m/s2", "Sprung-mass bounce acceleration (6.1)", depends(f_l, f_r), init(m_1);
        phi_s: "rad", "Roll angle of the sprung mass, positive when the right side rises (6.2, 6.5)";
        phidot_s: "rad/s", "Sprung-mass roll rate";
        phiddot_s: "rad/s2", "Sprung-mass roll acceleration (6.2)", depends(f_l, f_r, a_lat_in), init(m_1, I_1, l_l, l_r, h_2);
        x_u: "m", "Bounce of the axle (unsprung mass) cg, up positive (6.3, 6.5)";
        xdot_u: "m/s", "Axle bounce velocity";
        xddot_u: "m/s2", "Axle bounce acceleration (6.3)", depends(f_l, f_r, f_tl, f_tr), init(m_2);
        phi_u: "rad", "Roll angle of the axle, positive when the right side rises (6.4, 6.5)";
        phidot_u: "rad/s", "Axle roll rate";
        phiddot_u: "rad/s2", "Axle roll acceleration (6.4)", depends(f_l, f_r, f_tl, f_tr), init(I_2, l_l, l_r, l_wl, l_wr);
        z_l: "m", "Left strut deflection, extension positive (6.8, 6.10)";
        zdot_l: "m/s", "Left strut deflection rate (6.10)";
        z_r: "m", "Right strut deflection, extension positive (6.8, 6.10)";
        zdot_r: "m/s", "Right strut deflection rate (6.10)";
        x_tl: "m", "Left tire upper (axle) point displacement x_u - l_wl phi_u (6.9, 6.11)";
        xdot_tl: "m/s", "Left tire upper point velocity (6.11)";
        x_tr: "m", "Right tire upper (axle) point displacement x_u + l_wr phi_u (6.9, 6.11)";
        xdot_tr: "m/s", "Right tire upper point velocity (6.11)";
        a_l: "m/s2", "Total lateral acceleration: built-in maneuver (rounded step 3.38) plus a_lat_in", depends(a_lat_in);
        T_sphi: "N.m", "External roll moment on the sprung mass m_1 h_2 (a_l + g phi_s) (6.133-6.136)", depends(a_lat_in), init(m_1, h_2);
    }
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
        let a = Self::evaluate(p, s, i);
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

    /// Every output at an instant (inputs unchecked): the accelerations (6.1)-(6.4) as
    /// `M qddot = -TzM^T f_strut - TzM1^T f_tire + [0, 0, T_sphi, 0]`, `M = diag(m_1, m_2, I_1, I_2)`
    /// (tension forces do virtual work `-f . dz`, so the transposes of the coordinate transforms
    /// (6.10), (6.11) map them to generalized forces: geometry written once), the strut
    /// deflections (6.8, 6.10), the tire points (6.9, 6.11) and the roll moment (6.133).
    #[inline]
    fn evaluate(p: &RollPlaneParams, s: &RollPlaneState, i: &RollPlaneInputs) -> RollPlaneOutputs {
        let strut = SVector::<f64, 2>::from([i.f_l, i.f_r]);
        let tire = SVector::<f64, 2>::from([i.f_tl, i.f_tr]);
        let a_l = s.a_man + i.a_lat_in;
        let T_sphi = Self::roll_moment(p, s.phi_s, a_l);
        let Q = -(p.TzM().transpose() * strut) - p.TzM1().transpose() * tire
            + SVector::<f64, 4>::from([0.0, 0.0, T_sphi, 0.0]);
        let (q, qdot) = (s.q(), s.qdot());
        let (z, zdot) = (p.TzM() * q, p.TzM() * qdot);
        let (x_t, xdot_t) = (p.TzM1() * q, p.TzM1() * qdot);
        RollPlaneOutputs {
            x_s: s.x_s,
            xdot_s: s.xdot_s,
            xddot_s: Q[0] / p.m_1,
            phi_s: s.phi_s,
            phidot_s: s.phidot_s,
            phiddot_s: Q[2] / p.I_1,
            x_u: s.x_u,
            xdot_u: s.xdot_u,
            xddot_u: Q[1] / p.m_2,
            phi_u: s.phi_u,
            phidot_u: s.phidot_u,
            phiddot_u: Q[3] / p.I_2,
            z_l: z[0],
            zdot_l: zdot[0],
            z_r: z[1],
            zdot_r: zdot[1],
            x_tl: x_t[0],
            xdot_tl: xdot_t[0],
            x_tr: x_t[1],
            xdot_tr: xdot_t[1],
            a_l,
            T_sphi,
        }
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

    /// Exact step from time `t` to `t + h` for inputs `inputs + rates * s`; the step containing
    /// `t_turn` is split there. On error the state is unchanged.
    fn step_at(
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

    #[inline]
    fn outputs(
        &self,
        state: &RollPlaneState,
        inputs: &RollPlaneInputs,
    ) -> PResult<RollPlaneOutputs> {
        inputs.validate(false)?;
        Ok(Self::evaluate(&self.params, state, inputs))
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
mod tests;
