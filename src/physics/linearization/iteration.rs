//! The iteration of section 5.4.3 per discrete frequency, (5.29)-(5.32).
//!
//! Unknowns at `f_j`: the coefficients `p` of the nonlinear elements (`c_eq` of each orifice
//! damper, `k_eq` of each gas spring; a viscous damper's `c` and a switched-off gas spring's
//! `k_eq = 0` are fixed). The update `G(p)` is section 5.4.3's: the linear equivalent vehicle
//! with `p`, driven by the road of amplitude `X_1(omega_j)` (5.29) under the front wheel and
//! the same delayed by `tau` under the rear, gives the deflection amplitude `Z` of each
//! damper, and (5.17), (5.22), (5.28) give the new coefficients. The error vector (5.31) is
//! `p - G(p)`; it is driven to zero by Newton's method on `p - G(p)` (finite-difference
//! Jacobian, at most 4 x 4) with a backtracking line search, and a damped fixed-point step
//! where Newton does not decrease the error. The thesis does not say how it updates the
//! assumed coefficients (`docs/thesis-readings.md#harmonic-linearization`); plain
//! substitution `p <- G(p)` oscillates near the wheel-hop resonance where `dG/dp < -1`.
//! Convergence: every component of (5.31) below `tol` relative to the coefficient.
#![allow(non_snake_case)]

use nalgebra::{DMatrix, DVector};

use super::response::{LinearModel, road_phasors};
use super::*;

/// One nonlinear unknown: site `site`, damping (`true`) or stiffness.
#[derive(Debug, Clone, Copy)]
struct Unknown {
    site: usize,
    damping: bool,
}

/// The vehicle prepared for the iteration.
struct Problem<'a> {
    model: LinearModel,
    sites: Vec<&'a DamperSite>,
    eqs: Vec<Option<StaticEquilibrium>>,
    unknowns: Vec<Unknown>,
    tau: f64,
}

impl Problem<'_> {
    /// Coefficients of every site for the unknowns `p` (the fixed ones filled in).
    fn coefficients(&self, p: &[f64]) -> Vec<Coefficients> {
        let mut c: Vec<Coefficients> = self
            .sites
            .iter()
            .map(|s| Coefficients {
                c_eq: match s.law {
                    DamperLaw::Viscous { c } => c,
                    _ => 0.0,
                },
                k_eq: 0.0,
            })
            .collect();
        for (u, v) in self.unknowns.iter().zip(p) {
            if u.damping {
                c[u.site].c_eq = *v;
            } else {
                c[u.site].k_eq = *v;
            }
        }
        c
    }

    /// Deflection amplitudes `Z` (m) of every site for the coefficients `p` at `f`, road
    /// amplitude `X`.
    fn amplitudes(&self, p: &[f64], f: f64, X: f64) -> PResult<Vec<f64>> {
        let Hz = self.model.deflections(&self.coefficients(p), f)?;
        let r = road_phasors(self.model.n_roads(), f, self.tau);
        Ok((Hz * r).iter().map(|h| X * h.norm()).collect())
    }

    /// The unknowns' coefficients at the amplitudes `Z`.
    fn from_amplitudes(&self, Z: &[f64], omega: f64) -> PResult<Vec<f64>> {
        self.unknowns
            .iter()
            .map(|u| {
                let c = self.sites[u.site].coefficients_at(
                    self.eqs[u.site].as_ref(),
                    Z[u.site],
                    omega,
                )?;
                Ok(if u.damping { c.c_eq } else { c.k_eq })
            })
            .collect()
    }

    /// The update `G(p)` of section 5.4.3.
    fn update(&self, p: &[f64], f: f64, X: f64) -> PResult<Vec<f64>> {
        let Z = self.amplitudes(p, f, X)?;
        self.from_amplitudes(&Z, std::f64::consts::TAU * f)
    }
}

/// Largest relative component of the error vector (5.31) `p - g`.
fn relative_error(p: &[f64], g: &[f64]) -> f64 {
    p.iter()
        .zip(g)
        .map(|(a, b)| {
            let scale = a.abs().max(b.abs());
            if scale == 0.0 {
                0.0
            } else {
                (a - b).abs() / scale
            }
        })
        .fold(0.0, f64::max)
}

/// Result of the iteration at one frequency.
struct Solved {
    p: Vec<f64>,
    converged: bool,
    iterations: u32,
    error: f64,
}

/// Newton on `R(p) = p - G(p)` from `p0` (see the module doc).
fn solve(
    problem: &Problem,
    p0: Vec<f64>,
    f: f64,
    X: f64,
    tol: f64,
    max_iter: u32,
) -> PResult<Solved> {
    let n = p0.len();
    let mut p = p0;
    let mut g = problem.update(&p, f, X)?;
    let mut error = relative_error(&p, &g);
    let norm = |p: &[f64], g: &[f64]| -> f64 {
        p.iter()
            .zip(g)
            .map(|(a, b)| {
                let s = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
                ((a - b) / s).powi(2)
            })
            .sum::<f64>()
    };
    let mut iterations = 0;
    while error > tol && iterations < max_iter {
        iterations += 1;
        // Jacobian of R = p - G(p) by forward differences.
        let mut J = DMatrix::<f64>::identity(n, n);
        for k in 0..n {
            let h = 1e-7 * p[k].abs().max(g[k].abs()).max(1e-3);
            let mut q = p.clone();
            q[k] += h;
            let gq = problem.update(&q, f, X)?;
            for i in 0..n {
                J[(i, k)] -= (gq[i] - g[i]) / h;
            }
        }
        let R = DVector::from_iterator(n, p.iter().zip(&g).map(|(a, b)| a - b));
        let step = J.lu().solve(&(-R));
        let current = norm(&p, &g);
        let mut accepted = None;
        if let Some(step) = step {
            let mut lambda = 1.0;
            for _ in 0..30 {
                let q: Vec<f64> = p
                    .iter()
                    .zip(step.iter())
                    .map(|(a, d)| (a + lambda * d).max(0.0))
                    .collect();
                if let Ok(gq) = problem.update(&q, f, X) {
                    if norm(&q, &gq) < current {
                        accepted = Some((q, gq));
                        break;
                    }
                }
                lambda *= 0.5;
            }
        }
        let (q, gq) = match accepted {
            Some(a) => a,
            None => {
                // Damped substitution p <- p + (G(p) - p) / 2.
                let q: Vec<f64> = p.iter().zip(&g).map(|(a, b)| 0.5 * (a + b)).collect();
                let gq = problem.update(&q, f, X)?;
                (q, gq)
            }
        };
        (p, g) = (q, gq);
        error = relative_error(&p, &g);
    }
    Ok(Solved {
        converged: error <= tol,
        p,
        iterations,
        error,
    })
}

/// The linearized response PSDs of `vehicle` on `road` at the frequencies of `grid`
/// (section 5.4.3, (5.29)-(5.32), (5.39), (5.40)). Errors: invalid parameters, a grid
/// outside `(0, inf)`; non-convergence is not an error (see [`LinearizedPsd::converged`]).
///
/// Per frequency `f_j` with band `[f_a, f_b]` (the grid band, or `band_octaves` octaves
/// centred geometrically on `f_j`): `X_1 = psi sqrt(int_{f_a}^{f_b} s(f) df)` (5.29),
/// coefficients from the iteration above, and the PSD of output `k`,
/// `S_k = sum_ab conj(H_ka) S_ab H_kb` (5.32) with the spectral matrix (5.38) at `f_j`
/// ([`crate::physics::road::road_spectral_matrix`]), one-sided (unit^2/Hz) like the road's.
pub fn linearized_psd(
    vehicle: &Vehicle,
    road: &RoadInput,
    grid: &FrequencyGrid,
    options: &LinearizationOptions,
) -> PResult<LinearizedPsd> {
    road.validate()?;
    validate_options(options)?;
    if grid.f.is_empty() || grid.edges.len() != grid.f.len() + 1 {
        return Err(PhysicsError::new(format!(
            "grid: {} frequencies need {} band edges, got {}",
            grid.f.len(),
            grid.f.len() + 1,
            grid.edges.len()
        )));
    }
    for (j, &f) in grid.f.iter().enumerate() {
        let (a, b) = (grid.edges[j], grid.edges[j + 1]);
        if !(a > 0.0 && a <= f && f <= b && b.is_finite()) {
            return Err(PhysicsError::new(format!(
                "grid: f_{j} = {f} Hz must lie in its band [{a}, {b}] Hz within (0, inf)"
            )));
        }
    }
    let sites: Vec<&DamperSite> = vehicle.sites().into_iter().map(|(_, s)| s).collect();
    let eqs = sites
        .iter()
        .map(|s| s.equilibrium())
        .collect::<PResult<Vec<_>>>()?;
    let mut unknowns = vec![];
    for (i, s) in sites.iter().enumerate() {
        if !matches!(s.law, DamperLaw::Viscous { .. }) {
            unknowns.push(Unknown {
                site: i,
                damping: true,
            });
        }
        if s.gas_spring {
            unknowns.push(Unknown {
                site: i,
                damping: false,
            });
        }
    }
    let problem = Problem {
        model: LinearModel::new(vehicle)?,
        sites,
        eqs,
        unknowns,
        tau: road.tau,
    };
    let names = problem.model.names().to_vec();
    let n = grid.f.len();
    let mut out = LinearizedPsd {
        grid: grid.clone(),
        X_1: Vec::with_capacity(n),
        road_psd: Vec::with_capacity(n),
        outputs: names
            .iter()
            .map(|name| OutputPsd {
                name: name.to_string(),
                psd: Vec::with_capacity(n),
            })
            .collect(),
        sites: vehicle
            .sites()
            .iter()
            .map(|(name, _)| SiteRecord {
                name: name.to_string(),
                Z: Vec::with_capacity(n),
                c_eq: Vec::with_capacity(n),
                k_eq: Vec::with_capacity(n),
            })
            .collect(),
        converged: Vec::with_capacity(n),
        iterations: Vec::with_capacity(n),
        error: Vec::with_capacity(n),
    };
    let mut previous: Option<Vec<f64>> = None;
    for (j, &f) in grid.f.iter().enumerate() {
        let omega = std::f64::consts::TAU * f;
        let (f_a, f_b) = if options.band_octaves > 0.0 {
            let half = 2f64.powf(0.5 * options.band_octaves);
            (f / half, f * half)
        } else {
            (grid.edges[j], grid.edges[j + 1])
        };
        let X = options.psi * road.band_variance(f_a, f_b).sqrt(); // (5.29)
        let at_road = || problem.from_amplitudes(&vec![X; problem.sites.len()], omega);
        let p0 = match options.initial {
            InitialGuess::Continuation => match previous.take() {
                Some(p) => p,
                None => at_road()?,
            },
            InitialGuess::RoadAmplitude => at_road()?,
            InitialGuess::Given => problem
                .unknowns
                .iter()
                .map(|u| {
                    if u.damping {
                        options.initial_c
                    } else {
                        options.initial_k
                    }
                })
                .collect(),
        };
        let solved = solve(&problem, p0, f, X, options.tol, options.max_iter as u32)?;
        let coefficients = problem.coefficients(&solved.p);
        let Z = problem.amplitudes(&solved.p, f, X)?;
        let H = problem.model.response(&coefficients, f)?;
        let s = road.psd(f);
        let S = match problem.model.n_roads() {
            1 => DMatrix::from_element(1, 1, C64::new(s, 0.0)),
            _ => {
                let m = crate::physics::road::road_spectral_matrix(s, f, road.tau);
                DMatrix::from_fn(2, 2, |a, b| m[a][b])
            }
        };
        for (k, o) in out.outputs.iter_mut().enumerate() {
            let h = H.row(k);
            let psd = (h.map(|c| c.conj()) * &S * h.transpose())[(0, 0)].re; // (5.32)
            o.psd.push(psd.max(0.0));
        }
        for (i, rec) in out.sites.iter_mut().enumerate() {
            rec.Z.push(Z[i]);
            rec.c_eq.push(coefficients[i].c_eq);
            rec.k_eq.push(coefficients[i].k_eq);
        }
        out.X_1.push(X);
        out.road_psd.push(s);
        out.converged.push(solved.converged);
        out.iterations.push(solved.iterations);
        out.error.push(solved.error);
        if solved.converged {
            previous = Some(solved.p);
        }
    }
    Ok(out)
}

fn validate_options(o: &LinearizationOptions) -> PResult<()> {
    require_non_negative("psi", o.psi)?;
    require_non_negative("band_octaves", o.band_octaves)?;
    require_positive("tol", o.tol)?;
    require_non_negative("initial_c", o.initial_c)?;
    require_non_negative("initial_k", o.initial_k)?;
    if o.max_iter < 1 {
        return Err(PhysicsError::new(format!(
            "max_iter = {}: must be at least 1",
            o.max_iter
        )));
    }
    Ok(())
}
