//! Frequency response of the linear equivalent vehicle (5.39) from the body matrices.
//!
//! The body is `xdot = A x + B u`, `y = C x + D u` ([`LinearBody`]: the matrices its FMU
//! integrates). The co-simulated system closes its inputs with the element laws, here
//! linear: each damper site `u_s = k_eq z + c_eq zdot` (5.14), each tire
//! `u_t = k_t (x_w - x_r) + c_t (xdot_w - xdot_r)`, with `z`, `zdot`, `x_w`, `xdot_w` body
//! outputs. So `u = K x + G r` for the road `r = R e^(i omega t)` (`K` real, `G` complex:
//! `-(k_t + i omega c_t)` in the tire rows), and the state amplitude is
//! `X = (i omega I - A - B K)^(-1) B G R`. That is (5.39) written in state space: the
//! second-order form `([k_eq] - omega^2 [m] + i omega [c_eq])^(-1) ([k_t] + i omega [c_t])`
//! is its position block. The outputs are `y = (C + D K) X + D G R` and the inputs
//! `u = K X + G R` (the element forces).
#![allow(non_snake_case)]

use nalgebra::DVector;

use super::*;
use crate::physics::bodies::{LinearBody, PitchPlaneBody, QuarterCarBody};

/// Where a damper site sits in the body model: its input (force) and the output rows of its
/// deflection and deflection rate.
#[derive(Debug, Clone, Copy)]
struct SiteIndex {
    input: usize,
    z: usize,
    zdot: usize,
}

/// Where a tire sits: its input, the output rows of the wheel displacement and velocity,
/// and its linear law.
#[derive(Debug, Clone, Copy)]
struct TireIndex {
    input: usize,
    x: usize,
    xdot: usize,
    k_t: f64,
    c_t: f64,
}

/// The body's matrices and the element connections, prepared once per vehicle.
#[derive(Debug, Clone)]
pub(super) struct LinearModel {
    A: DMatrix<f64>,
    B: DMatrix<f64>,
    C: DMatrix<f64>,
    D: DMatrix<f64>,
    names: Vec<&'static str>,
    sites: Vec<SiteIndex>,
    tires: Vec<TireIndex>,
}

fn position(names: &[&'static str], name: &str) -> PResult<usize> {
    names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| PhysicsError::new(format!("internal: the body has no variable {name}")))
}

impl LinearModel {
    /// `sites`: (input, z, zdot) names per damper; `tires`: (input, x, xdot) names and law.
    fn of_body<Bd: LinearBody>(
        body: &Bd,
        sites: &[(&str, &str, &str)],
        tires: &[(&str, &str, &str, &TireParams)],
    ) -> PResult<Self> {
        let (A, B) = body.state_matrices();
        let (C, D) = body.output_matrices()?;
        let (out, inp) = (Bd::OUTPUTS, Bd::INPUTS);
        let sites = sites
            .iter()
            .map(|(u, z, zdot)| {
                Ok(SiteIndex {
                    input: position(inp, u)?,
                    z: position(out, z)?,
                    zdot: position(out, zdot)?,
                })
            })
            .collect::<PResult<Vec<_>>>()?;
        let tires = tires
            .iter()
            .map(|(u, x, xdot, t)| {
                t.validate()?;
                Ok(TireIndex {
                    input: position(inp, u)?,
                    x: position(out, x)?,
                    xdot: position(out, xdot)?,
                    k_t: t.k_t,
                    c_t: t.c_t,
                })
            })
            .collect::<PResult<Vec<_>>>()?;
        Ok(Self {
            A,
            B,
            C,
            D,
            names: out.iter().chain(inp).copied().collect(),
            sites,
            tires,
        })
    }

    pub(super) fn new(vehicle: &Vehicle) -> PResult<Self> {
        match vehicle {
            Vehicle::QuarterCar { body, tire, .. } => Self::of_body(
                &QuarterCarBody::new(body.clone())?,
                &[("f_s", "z", "zdot")],
                &[("f_t", "x_u", "xdot_u", tire)],
            ),
            Vehicle::PitchPlane {
                body,
                tire_f,
                tire_r,
                ..
            } => Self::of_body(
                &PitchPlaneBody::new(body.clone())?,
                &[("f_s1", "z_1", "zdot_1"), ("f_s2", "z_2", "zdot_2")],
                &[
                    ("f_t1", "x_1", "xdot_1", tire_f),
                    ("f_t2", "x_2", "xdot_2", tire_r),
                ],
            ),
        }
    }

    /// Output names: the body outputs, then its inputs.
    pub(super) fn names(&self) -> &[&'static str] {
        &self.names
    }

    /// Number of road inputs.
    pub(super) fn n_roads(&self) -> usize {
        self.tires.len()
    }

    /// `K` (inputs x states) and `G` (inputs x roads) of `u = K x + G r`.
    fn closure(&self, coefficients: &[Coefficients], omega: f64) -> (DMatrix<f64>, DMatrix<C64>) {
        let (n, m) = (self.A.nrows(), self.B.ncols());
        let mut K = DMatrix::<f64>::zeros(m, n);
        let mut G = DMatrix::<C64>::zeros(m, self.tires.len());
        for (s, c) in self.sites.iter().zip(coefficients) {
            let row = self.C.row(s.z) * c.k_eq + self.C.row(s.zdot) * c.c_eq;
            K.row_mut(s.input).copy_from(&row);
        }
        for (j, t) in self.tires.iter().enumerate() {
            let row = self.C.row(t.x) * t.k_t + self.C.row(t.xdot) * t.c_t;
            K.row_mut(t.input).copy_from(&row);
            G[(t.input, j)] = -C64::new(t.k_t, omega * t.c_t);
        }
        (K, G)
    }

    /// State response `X` (states x roads) and the closure `K`, `G`.
    fn states(
        &self,
        coefficients: &[Coefficients],
        f: f64,
    ) -> PResult<(DMatrix<C64>, DMatrix<f64>, DMatrix<C64>)> {
        if coefficients.len() != self.sites.len() {
            return Err(PhysicsError::new(format!(
                "{} coefficient pairs for {} damper sites",
                coefficients.len(),
                self.sites.len()
            )));
        }
        for c in coefficients {
            require_finite("c_eq", c.c_eq)?;
            require_finite("k_eq", c.k_eq)?;
        }
        require_positive("f (Hz)", f)?;
        let omega = std::f64::consts::TAU * f;
        let (K, G) = self.closure(coefficients, omega);
        let closed = (&self.A + &self.B * &K).map(|a| C64::new(-a, 0.0));
        let mut M = closed;
        for i in 0..M.nrows() {
            M[(i, i)] += C64::new(0.0, omega);
        }
        let rhs = self.B.map(|b| C64::new(b, 0.0)) * &G;
        let X = M.lu().solve(&rhs).ok_or_else(|| {
            PhysicsError::new(format!(
                "f = {f} Hz: the linear equivalent vehicle is singular (an undamped mode at this frequency)"
            ))
        })?;
        Ok((X, K, G))
    }

    /// Output rows `rows` of the response (rows of [`LinearModel::names`] among the body
    /// outputs).
    fn output_rows(
        &self,
        rows: &[usize],
        X: &DMatrix<C64>,
        K: &DMatrix<f64>,
        G: &DMatrix<C64>,
    ) -> DMatrix<C64> {
        let U = K.map(|k| C64::new(k, 0.0)) * X + G; // inputs (element forces)
        let mut H = DMatrix::<C64>::zeros(rows.len(), X.ncols());
        for (r, &row) in rows.iter().enumerate() {
            let c = self.C.row(row).map(|v| C64::new(v, 0.0));
            let d = self.D.row(row).map(|v| C64::new(v, 0.0));
            H.row_mut(r).copy_from(&(c * X + d * &U));
        }
        H
    }

    /// Response of every output ([`LinearModel::names`]) to each road input.
    pub(super) fn response(&self, coefficients: &[Coefficients], f: f64) -> PResult<DMatrix<C64>> {
        let (X, K, G) = self.states(coefficients, f)?;
        let p = self.C.nrows();
        let rows: Vec<usize> = (0..p).collect();
        let body = self.output_rows(&rows, &X, &K, &G);
        let U = K.map(|k| C64::new(k, 0.0)) * &X + &G;
        let mut H = DMatrix::<C64>::zeros(p + U.nrows(), X.ncols());
        H.view_mut((0, 0), (p, X.ncols())).copy_from(&body);
        H.view_mut((p, 0), (U.nrows(), X.ncols())).copy_from(&U);
        Ok(H)
    }

    /// Response of each site's deflection `z` to each road input (sites x roads).
    pub(super) fn deflections(
        &self,
        coefficients: &[Coefficients],
        f: f64,
    ) -> PResult<DMatrix<C64>> {
        let (X, K, G) = self.states(coefficients, f)?;
        let rows: Vec<usize> = self.sites.iter().map(|s| s.z).collect();
        Ok(self.output_rows(&rows, &X, &K, &G))
    }
}

/// The road phasors `R` of the inputs for a unit front amplitude: `[1]`, or `[1, e^(-i omega tau)]`
/// (the rear wheel follows the front one `tau` later, (5.35)).
pub(super) fn road_phasors(n_roads: usize, f: f64, tau: f64) -> DVector<C64> {
    DVector::from_fn(n_roads, |j, _| {
        if j == 0 {
            C64::new(1.0, 0.0)
        } else {
            C64::from_polar(1.0, -std::f64::consts::TAU * f * tau)
        }
    })
}

pub(super) fn output_names(vehicle: &Vehicle) -> Vec<&'static str> {
    match vehicle {
        Vehicle::QuarterCar { .. } => QuarterCarBody::OUTPUTS
            .iter()
            .chain(QuarterCarBody::INPUTS)
            .copied()
            .collect(),
        Vehicle::PitchPlane { .. } => PitchPlaneBody::OUTPUTS
            .iter()
            .chain(PitchPlaneBody::INPUTS)
            .copied()
            .collect(),
    }
}

pub(super) fn frequency_response(
    vehicle: &Vehicle,
    coefficients: &[Coefficients],
    f: f64,
) -> PResult<DMatrix<C64>> {
    LinearModel::new(vehicle)?.response(coefficients, f)
}
