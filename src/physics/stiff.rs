//! A fixed-size, allocation-free Rosenbrock-Wanner integrator for small stiff systems
//! (5-20 states) advanced one FMI communication step at a time.
//!
//! # Method: ROS34PW2 (Rang & Angermann 2005), chosen by measurement
//! A Rosenbrock-Wanner method replaces the Newton iteration of an implicit Runge-Kutta method by
//! `s` linear solves with one matrix `W = I/(h gamma) - J` per step: one Jacobian, one LU and
//! `s` right-hand sides per step, nothing iterative, so the cost of a step is fixed and
//! predictable. The stages, in the transformed form of Hairer & Wanner (IV.7.25),
//!
//! ```text
//! W u_i = f(t + alpha_i h, y + sum_j a_ij u_j) + sum_j (c_ij / h) u_j + gamma_i h df/dt
//! y_new = y + sum_i m_i u_i,   error = sum_i (m_i - mhat_i) u_i
//! ```
//!
//! Two tableaus are implemented ([`StiffMethod`]):
//! * **ROS34PW2** (default): 4 stages, order 3, embedded order 2, L-stable and stiffly
//!   accurate (`R(inf) = 0`), a W-method (it keeps its order with an approximate Jacobian).
//!   4 right-hand sides, 1 Jacobian, 1 LU per step.
//! * **RODAS4** (Hairer & Wanner, `rodas.f`): 6 stages, order 4, embedded order 3, L-stable,
//!   stiffly accurate. 6 right-hand sides, 1 Jacobian, 1 LU per step.
//!
//! Measured on the benchmark runs (10 s, 1 ms communication steps, rtol 1e-4; the first
//! second of them in the accuracy tests of `relief_damper` and `components::hydropneumatic`,
//! which print these counts), per communication step (steps + rejected = LUs):
//!
//! | run | method | steps | rejected | RHS | peak-force error vs 1e-10 |
//! |---|---|---|---|---|---|
//! | damper v5, input derivatives | ROS34PW2 | 2.9 | 0.47 | 13.1 | 2.3e-5 |
//! | damper v5, input derivatives | RODAS4 | 2.0 | 0.42 | 14.3 | 1.0e-5 |
//! | damper v5, inputs held | ROS34PW2 | 7.3 | 3.4 | 39.4 | 2.3e-5 |
//! | damper v5, inputs held | RODAS4 | 4.7 | 3.4 | 44.9 | 1.0e-5 |
//! | strut v4, input derivatives | ROS34PW2 | 1.5 | 0.12 | 7.8 | 1.1e-7 |
//! | strut v4, input derivatives | RODAS4 | 1.2 | 0.07 | 9.0 | 7e-8 |
//!
//! The cost of a step is dominated by its right-hand sides (4 for ROS34PW2, 6 for RODAS4),
//! so ROS34PW2 does the same work in fewer right-hand sides at this tolerance, and is the
//! default. Starting each interval near the first accepted step of the last one (see below)
//! cut the rejected steps of the held damper from 3.4 to 1.2 per communication step
//! (10 s run: 7.3 steps, 1.2 rejected, 32.7 RHS; with derivatives 3.2, 0.4, 14.2).
//!
//! (That table and those counts predate the filtered error estimate below; the 10 s runs
//! with it are in the cost section.)
//!
//! The other candidate, an ESDIRK with a simplified Newton iteration that reuses `J` and its
//! LU across steps while convergence holds (Kvaerno's ESDIRK3(2)4L, same `gamma`, RADAU5's
//! rate test and refactorization band), was built and measured on the same runs
//! (`benches/support/esdirk.rs`, verified in `tests/esdirk_candidate.rs`, compared by
//! `cargo bench --bench stiff_methods`; the full table is in `docs/stiff-integrator-choice.md`).
//! Instructions per communication step (callgrind, before the structured solve and the
//! filtered estimate below, which only the Rosenbrock has), ROS34PW2 / ESDIRK: damper v5
//! 25.5 k / 30.8 k with input derivatives and 58.1 k / 67.1 k held, strut v4 31.5 k / 27.6 k
//! and 55.4 k / 63.1 k, strut v5 16.9 k / 14.2 k and 15.5 k / 17.4 k; both meet the accuracy
//! rule. Reuse saves Jacobians and LUs (0.2-0.6 Jacobians per communication step against
//! 1.4-3.2), but the ESDIRK pays for it with about 1.6 Newton iterations per implicit stage
//! (4.7 right-hand sides and solves per step against 4 and 4), 15-30 % more steps, and about
//! 2 iterations per stage after every held-input jump. It wins only on the struts with input
//! derivatives, where ROS34PW2 pays a finite-difference `df/dt`; a looser Newton tolerance
//! that would widen that lead broke the peak-force rule (1.3-2.4e-3). ROS34PW2 stays.

//! # Filtered error estimate
//! The embedded solution of ROS34PW2 is not L-stable, so after an input jump its error
//! estimate carries the fast pressure transient that the L-stable main solution damps, and
//! the controller resolves the transient it need not. As RADAU5 does (Hairer & Wanner IV.8,
//! (8.19)), the estimate is filtered, `err <- (I - h gamma J)^-1 err = g W^-1 err`: stiff
//! components are divided by `1 + h gamma |lambda|`, non-stiff ones are left as they are.
//! One solve more per step. Measured (10 s runs, callgrind): held damper v5 7.3 -> 6.4
//! steps and 41.9 k -> 38.3 k instructions per communication step, held strut v4 2.4 -> 1.5
//! steps and 60.4 k -> 36.0 k; with input derivatives unchanged (damper 19.2 k, strut
//! 36.7 k -> 36.4 k). The accuracy rule still holds: peak force / energy per cycle at rtol
//! 1e-4 against 1e-10, damper 3.7e-5 / 2.6e-5 with derivatives and 3.8e-5 / 3.3e-5 held
//! (2.3e-5 before), strut 1.1e-7 / 2.0e-6 with derivatives and 3.7e-4 / 2.1e-5 held
//! (tests `default_tolerance_keeps_peak_force_and_energy_within_1e_3_of_a_tight_run`).
//!
//! # Cost per communication step, and the floor
//! Instructions per communication step (callgrind, deterministic; `examples/stiff_profile.rs`
//! through the FMI API: `cargo build --release --example stiff_profile`, then
//! `valgrind --tool=callgrind --toggle-collect='*run_steps*'
//! target/release/examples/stiff_profile damper deriv` (`held`, `strut`), collected
//! instructions / 9900), each change on top of the last:
//!
//! | change | damper v5 derivatives | damper v5 held | strut v4 derivatives | strut v4 held |
//! |---|---|---|---|---|
//! | before (commit 5fc7c22) | 26.4 k | 59.0 k | 37.0 k | 61.0 k |
//! | structured solve of `W` ([`StiffSystem::factor_structured`]; damper only) | 20.1 k | 44.6 k | | |
//! | stage sums as slice axpys, `1/h` hoisted, stages solved in place | 19.4 k | 42.2 k | 36.7 k | 60.4 k |
//! | damper RHS constants once per parameter set | 19.2 k | 41.9 k | | |
//! | filtered error estimate (above) | 19.2 k | 38.3 k | 36.4 k | 36.0 k |
//!
//! Tried and not kept: one fused pass per element over all stage coefficients (+1.6 k on
//! the damper with derivatives: the coefficient loop inside defeats vectorization), `1/cbrt`
//! instead of `powf` in the step-size controller (+0.1 k: glibc's `cbrt` costs more than its
//! `pow`).
//!
//! Where the 19.2 k of the damper with derivatives go (3.2 steps, 0.41 rejected, 14 RHS,
//! 3.6 factorizations, 18 solves per communication step): 640 instructions per right-hand
//! side (its Jacobian shares the evaluation; 155 of them are the `powf` of the gas law
//! (4.43), 45 the port areas) = 9.0 k; 485 per structured factorization = 1.7 k; 115 per
//! structured solve = 2.1 k; the integrator's bookkeeping (stage sums, error norm, state
//! checks, `df/dt`, the damper's own transaction) 1.5 k per step attempt = 5.3 k; the FMI
//! layer and the driver 1 k. Against the dense path the structured solve saves 1.0 k per
//! factorization (nalgebra's 7x7 LU: 1.5 k) and 0.15 k per solve (0.26 k). The strut keeps
//! the dense LU: 3.3 k per 10x10 factorization, 0.5 k per solve, 25 % of its 36.4 k.
//!
//! The floor: this method needs 4 right-hand sides per step and, on this input, 3.2 steps per
//! millisecond at rtol 1e-4 (the accuracy rule); at 640 instructions per right-hand side
//! that is 9 k instructions before any linear algebra or bookkeeping, i.e. about 3 us per
//! communication step at 3 instructions per ns. The 1 us target (1000 x real time) is out
//! of reach for a 4-stage Rosenbrock method on this model; the held 500 x (2 us) likewise
//! (6.4 steps, 29 RHS: 18.6 k in right-hand sides alone).
//!
//! # Fixed size
//! The integrator is generic over the nalgebra dimension `D`: [`Const<N>`] for the FMUs (all
//! vectors and the matrix on the stack, no heap allocation per step: `SVector`, `SMatrix` and
//! nalgebra's LU with partial pivoting), [`Dyn`] for systems whose size is known only at run
//! time (the monolithic reference), which then allocate their work vectors once, at
//! construction, and the LU permutation per step.
//!
//! # Inputs held over a step, restarts
//! Inputs are held in the system itself ([`StiffIntegrator::system_mut`]) and may change (and
//! jump) between calls of [`StiffIntegrator::advance`]; within one call the system must be a
//! smooth function of `(t, y)`. A one-step method needs nothing but `(t, y, h)` to go on, so an
//! input jump costs nothing but the steps its transient needs: the next interval starts with
//! the last step size the controller proposed (not truncated to hit the communication point),
//! but at most 1.25 times the first accepted step of the last interval (an input jump excites
//! the same fast transient at the start of every interval), and a rejection shrinks it by the
//! error estimate. Only the very first step (`h = 0` in the
//! state) uses the initial-step heuristic of Hairer, Norsett & Wanner (II.4) from `||f||`.
//!
//! # Determinism and state (save/restore)
//! The persistent state is [`IntegratorState`] `{t, y, h, after_reject, h_first}` and statistics, plain
//! `f64`s and integers that serialize bit-exactly; nothing else survives a call of
//! [`StiffIntegrator::advance`] (the work vectors are overwritten before they are read), so a
//! restored run repeats the original to the last bit.
//!
//! # Failures
//! Step-size underflow, too many steps, a singular iteration matrix and any state that
//! [`StiffSystem::check_state`] rejects are returned as [`PhysicsError`] naming the time and
//! the state values.
#![allow(non_snake_case)]

use super::error::{PResult, PhysicsError, require_positive};
use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, DimMin, Dyn, OMatrix, OVector, U1};
use serde::{Deserialize, Serialize};

/// A stiff ODE `dy/dt = f(t, y)` with an analytic Jacobian.
pub trait StiffSystem: Clone {
    /// Number of states.
    fn n_states(&self) -> usize;
    /// `dy = f(t, y)`. Must be finite for every state the solver may try; report physically
    /// impossible states through [`Self::check_state`] rather than by returning NaN.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// The Jacobian `df/dy`, written column-major into `jac` (`jac[i + n * j] = df_i/dy_j`),
    /// which arrives zero-filled.
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]);
    /// `dy = f(t, y)` and the Jacobian in one call, as the integrator needs them at the start
    /// of every step; `jac` arrives in any state (the default zero-fills it before
    /// [`Self::jacobian`]). A system whose Jacobian is computed alongside its right-hand side
    /// overrides this to evaluate the shared terms once (measured on the higher-order damper:
    /// one right-hand side and one `powf` fewer per Jacobian).
    fn rhs_and_jacobian(&self, t: f64, y: &[f64], dy: &mut [f64], jac: &mut [f64]) {
        self.rhs(t, y, dy);
        jac.fill(0.0);
        self.jacobian(t, y, jac);
    }
    /// `df/dt` at `(t, y)`, given `f = f(t, y)`. Default: a forward difference (one
    /// right-hand side); a system that knows it is autonomous over the current interval
    /// (e.g. inputs held) should write zeros, one that knows the derivative analytically
    /// should write it. Returns the number of right-hand sides spent (statistics).
    fn time_derivative(&self, t: f64, y: &[f64], f: &[f64], dfdt: &mut [f64]) -> u64 {
        forward_difference_in_time(self, t, y, f, dfdt);
        1
    }
    /// Factor the iteration matrix `W = g I - J` (`g = 1/(h gamma)`, `jac` as written by
    /// [`Self::rhs_and_jacobian`], column-major) using the sparsity of `J`, into `factor`
    /// (`n * n` values, any content on entry), for [`Self::solve_structured`]. Returns `None`
    /// (the default) for a system with no structure to exploit: the integrator then factors
    /// `W` densely (nalgebra's LU with partial pivoting); `Some(false)` if `W` is singular.
    /// A system that overrides this must override [`Self::solve_structured`] too.
    fn factor_structured(&self, _g: f64, _jac: &[f64], _factor: &mut [f64]) -> Option<bool> {
        None
    }
    /// Solve `W x = b` in place with the factorization written by
    /// [`Self::factor_structured`]. Returns `false` if the system has none (the default: the
    /// integrator then reports a failed step rather than use an unsolved vector).
    fn solve_structured(&self, _factor: &[f64], _b: &mut [f64]) -> bool {
        false
    }
    /// Called after every accepted internal step: an error stops the integration and is
    /// returned by [`StiffIntegrator::advance`] (e.g. a collapsed gas volume).
    fn check_state(&self, _t: f64, _y: &[f64]) -> PResult<()> {
        Ok(())
    }
}

/// `dfdt = (f(t + dt, y) - f) / dt` with `dt = sqrt(eps) max(|t|, 1 s)`: the default of
/// [`StiffSystem::time_derivative`].
pub fn forward_difference_in_time<S: StiffSystem + ?Sized>(
    sys: &S,
    t: f64,
    y: &[f64],
    f: &[f64],
    dfdt: &mut [f64],
) {
    let dt = f64::EPSILON.sqrt() * t.abs().max(1.0);
    let t1 = t + dt;
    let dt = t1 - t; // the representable increment
    sys.rhs(t1, y, dfdt);
    for (d, &f0) in dfdt.iter_mut().zip(f) {
        *d = (*d - f0) / dt;
    }
}

/// Coefficients of a Rosenbrock-Wanner method with `S` stages in the transformed form of
/// the module doc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau<const S: usize> {
    /// Name (for messages and benchmarks).
    pub name: &'static str,
    /// Diagonal `gamma` of the iteration matrix `I/(h gamma) - J`.
    pub gamma: f64,
    /// Stage positions `a_ij` (strictly lower).
    pub a: [[f64; S]; S],
    /// Stage couplings `c_ij` (strictly lower).
    pub c: [[f64; S]; S],
    /// Stage times `alpha_i` (row sums of the original `alpha_ij`).
    pub alpha: [f64; S],
    /// `gamma_i` (row sums of the original `gamma_ij`, diagonal included): weight of `df/dt`.
    pub gamma_i: [f64; S],
    /// Solution weights `m_i`.
    pub m: [f64; S],
    /// Error weights `m_i - mhat_i`.
    pub e: [f64; S],
    /// Exponent of the step-size controller: `1 / (embedded order + 1)`.
    pub exponent: f64,
}

impl<const S: usize> Tableau<S> {
    /// The transformed coefficients from the original ones (Hairer & Wanner IV.7):
    /// `alpha` and `gamma_off` strictly lower, `b`, `bhat` the weights; with `Gamma` the
    /// lower triangular matrix with `gamma` on its diagonal, `a = alpha Gamma^-1`,
    /// `c = diag(1/gamma) - Gamma^-1`, `m = b Gamma^-1`, `mhat = bhat Gamma^-1`.
    pub const fn from_original(
        name: &'static str,
        gamma: f64,
        alpha: [[f64; S]; S],
        gamma_off: [[f64; S]; S],
        b: [f64; S],
        bhat: [f64; S],
        embedded_order: u32,
    ) -> Self {
        // Gamma^-1 of the lower triangular Gamma, column by column (forward substitution).
        let mut inv = [[0.0; S]; S];
        let mut j = 0;
        while j < S {
            inv[j][j] = 1.0 / gamma;
            let mut i = j + 1;
            while i < S {
                let mut s = 0.0;
                let mut k = j;
                while k < i {
                    s += gamma_off[i][k] * inv[k][j];
                    k += 1;
                }
                inv[i][j] = -s / gamma;
                i += 1;
            }
            j += 1;
        }
        let mut a = [[0.0; S]; S];
        let mut c = [[0.0; S]; S];
        let mut alpha_i = [0.0; S];
        let mut gamma_i = [0.0; S];
        let mut m = [0.0; S];
        let mut e = [0.0; S];
        let mut i = 0;
        while i < S {
            let mut j = 0;
            while j < S {
                let mut s = 0.0;
                let mut k = 0;
                while k < S {
                    s += alpha[i][k] * inv[k][j];
                    k += 1;
                }
                a[i][j] = s;
                if j < i {
                    c[i][j] = -inv[i][j];
                }
                alpha_i[i] += alpha[i][j];
                gamma_i[i] += gamma_off[i][j];
                m[i] += b[j] * inv[j][i];
                e[i] += (b[j] - bhat[j]) * inv[j][i];
                j += 1;
            }
            gamma_i[i] += gamma;
            i += 1;
        }
        Tableau {
            name,
            gamma,
            a,
            c,
            alpha: alpha_i,
            gamma_i,
            m,
            e,
            exponent: 1.0 / (embedded_order as f64 + 1.0),
        }
    }
}

/// ROS34PW2 of J. Rang and L. Angermann, BIT 45 (2005) 761-787: order 3 (embedded 2),
/// L-stable, stiffly accurate W-method. Original coefficients of the paper.
#[allow(clippy::excessive_precision)]
pub const ROS34PW2: Tableau<4> = Tableau::from_original(
    "ROS34PW2",
    4.3586652150845900e-1,
    [
        [0.0; 4],
        [8.7173304301691801e-1, 0.0, 0.0, 0.0],
        [8.4457060015369423e-1, -1.1299064236484185e-1, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    [
        [0.0; 4],
        [-8.7173304301691801e-1, 0.0, 0.0, 0.0],
        [-9.0338057013044082e-1, 5.4180672388095326e-2, 0.0, 0.0],
        [
            2.4212380706095346e-1,
            -1.2232505839045147,
            5.4526025533510214e-1,
            0.0,
        ],
    ],
    [
        2.4212380706095346e-1,
        -1.2232505839045147,
        1.5452602553351020,
        4.3586652150845900e-1,
    ],
    [
        3.7810903145819369e-1,
        -9.6042292212423178e-2,
        0.5,
        2.1793326075422950e-1,
    ],
    2,
);

/// RODAS4 of Hairer & Wanner (`rodas.f`, `METH = 1`): order 4 (embedded 3), L-stable,
/// stiffly accurate. Transformed coefficients as published; the last stage is the solution,
/// the error estimate is the last stage increment.
#[allow(clippy::excessive_precision)]
pub const RODAS4: Tableau<6> = {
    let (a51, a52, a53, a54) = (
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.6878860361058950,
    );
    Tableau {
        name: "RODAS4",
        gamma: 0.25,
        a: [
            [0.0; 6],
            [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0, 0.0],
            [
                3.314825187068521,
                2.896124015972201,
                0.9986419139977817,
                0.0,
                0.0,
                0.0,
            ],
            [a51, a52, a53, a54, 0.0, 0.0],
            [a51, a52, a53, a54, 1.0, 0.0],
        ],
        c: [
            [0.0; 6],
            [-5.6688, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0, 0.0],
            [
                -0.1073529058151375,
                -9.594562251023355,
                -20.47028614809616,
                0.0,
                0.0,
                0.0,
            ],
            [
                7.496443313967647,
                -10.24680431464352,
                -33.99990352819905,
                11.70890893206160,
                0.0,
                0.0,
            ],
            [
                8.083246795921522,
                -7.981132988064893,
                -31.52159432874371,
                16.31930543123136,
                -6.058818238834054,
                0.0,
            ],
        ],
        alpha: [0.0, 0.386, 0.21, 0.63, 1.0, 1.0],
        gamma_i: [0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0],
        m: [a51, a52, a53, a54, 1.0, 1.0],
        e: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        exponent: 0.25,
    }
};

/// Which Rosenbrock tableau to use (see the module doc for the choice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StiffMethod {
    /// ROS34PW2 (order 3, 4 stages): the default.
    Ros34Pw2,
    /// RODAS4 (order 4, 6 stages).
    Rodas4,
}

/// Tolerances and limits of the integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffOptions {
    /// Relative tolerance (the FMI `tolerance`).
    pub rtol: f64,
    /// Nominal magnitude of each state: the absolute tolerance is `rtol * nominal[i]`.
    pub nominal: Vec<f64>,
    /// Smallest admissible step size (s); below it the integration fails.
    pub h_min: f64,
    /// Largest number of internal steps (accepted and rejected) per call of `advance`.
    pub max_steps_per_advance: usize,
    /// Tableau.
    pub method: StiffMethod,
}

impl StiffOptions {
    /// `rtol` with per-state nominal scales, ROS34PW2, `h_min = 1e-14 s`.
    pub fn new(rtol: f64, nominal: Vec<f64>) -> Self {
        StiffOptions {
            rtol,
            nominal,
            h_min: 1e-14,
            max_steps_per_advance: 100_000,
            method: StiffMethod::Ros34Pw2,
        }
    }

    /// Check the options for a system of `n` states.
    pub fn validate(&self, n: usize) -> PResult<()> {
        require_positive("rtol", self.rtol)?;
        if self.rtol >= 1.0 {
            return Err(PhysicsError(format!("rtol = {}: must be < 1", self.rtol)));
        }
        if self.nominal.len() != n {
            return Err(PhysicsError(format!(
                "nominal: {} scales given for {n} states",
                self.nominal.len()
            )));
        }
        for (i, &s) in self.nominal.iter().enumerate() {
            require_positive(&format!("nominal[{i}]"), s)?;
        }
        require_positive("h_min", self.h_min)?;
        if self.max_steps_per_advance == 0 {
            return Err(PhysicsError(
                "max_steps_per_advance = 0: must be >= 1".into(),
            ));
        }
        Ok(())
    }
}

/// Work counts since the start (statistics only: they never influence the integration).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StiffStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand side evaluations (stages and time derivatives).
    pub rhs: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
    /// LU factorizations.
    pub lus: u64,
}

/// Everything needed to continue an integration bit-identically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IntegratorState {
    /// Time (s).
    pub t: f64,
    /// State vector.
    pub y: Vec<f64>,
    /// Step size to try first in the next call (s); 0 means the initial-step heuristic.
    pub h: f64,
    /// The last step was rejected: the next may not grow.
    pub after_reject: bool,
    /// The first accepted step of the last call of `advance` (s; 0: none yet).
    pub h_first: f64,
    /// Work counts (statistics only).
    pub stats: StiffStats,
}

/// What persists between the steps of a [`StiffIntegrator`]; [`StiffIntegrator::checkpoint`]
/// copies it, [`StiffIntegrator::rollback`] puts it back.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    t: f64,
    y: OVector<f64, D>,
    h: f64,
    after_reject: bool,
    h_first: f64,
    stats: StiffStats,
}

/// Work vectors of one step (overwritten before being read: not part of the state).
#[derive(Clone)]
struct Work<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    f0: OVector<f64, D>,
    dfdt: OVector<f64, D>,
    stage: OVector<f64, D>,
    y_new: OVector<f64, D>,
    err: OVector<f64, D>,
    u: [OVector<f64, D>; 6],
    jac: OMatrix<f64, D, D>,
    /// Storage of [`StiffSystem::factor_structured`].
    factor: OMatrix<f64, D, D>,
}

/// A stiff integrator of a system of dimension `D` ([`Const<N>`] or [`Dyn`]) that owns its
/// system and advances it interval by interval.
#[derive(Clone)]
pub struct StiffIntegrator<S: StiffSystem, D: Dim = Dyn>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    system: S,
    options: StiffOptions,
    atol: OVector<f64, D>,
    /// Everything that persists between steps (a checkpoint is a copy of it).
    cur: Checkpoint<D>,
    work: Work<D>,
}

/// The integrator of a system of `N` states, everything on the stack.
pub type FixedStiffIntegrator<S, const N: usize> = StiffIntegrator<S, Const<N>>;

fn format_state(y: &[f64]) -> String {
    let items: Vec<String> = y.iter().map(|v| format!("{v:.6e}")).collect();
    format!("[{}]", items.join(", "))
}

/// Filter the error estimate through `(I - h gamma J)^-1` (one solve more per step, see the
/// module doc): on for the measured fewer steps with the inputs held.
const FILTER_ERROR: bool = true;
/// Step-size factor bounds of the controller.
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;
const SAFETY: f64 = 0.9;
/// The first step of an interval may exceed the first accepted step of the last one by this.
const FIRST_STEP_GROWTH: f64 = 1.25;

impl<S: StiffSystem, D: Dim> StiffIntegrator<S, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// An integrator at time `t0` and state `y0`. For `D = Const<N>` the system must have
    /// `N` states.
    pub fn new(system: S, t0: f64, y0: &[f64], options: StiffOptions) -> PResult<Self> {
        let n = system.n_states();
        let d = D::try_to_usize().map_or_else(
            || Ok(D::from_usize(n)),
            |m| {
                if m == n {
                    Ok(D::from_usize(n))
                } else {
                    Err(PhysicsError(format!(
                        "the system has {n} states, the integrator is built for {m}"
                    )))
                }
            },
        )?;
        options.validate(n)?;
        if y0.len() != n {
            return Err(PhysicsError(format!(
                "y0: {} values given for {n} states",
                y0.len()
            )));
        }
        if !t0.is_finite() || y0.iter().any(|v| !v.is_finite()) {
            return Err(PhysicsError(format!(
                "t0 = {t0}, y0 = {}: must be finite",
                format_state(y0)
            )));
        }
        let zeros = || OVector::<f64, D>::zeros_generic(d, U1);
        let atol = OVector::<f64, D>::from_iterator_generic(
            d,
            U1,
            options.nominal.iter().map(|s| s * options.rtol),
        );
        Ok(StiffIntegrator {
            system,
            atol,
            cur: Checkpoint {
                t: t0,
                y: OVector::<f64, D>::from_column_slice_generic(d, U1, y0),
                h: 0.0,
                after_reject: false,
                h_first: 0.0,
                stats: StiffStats::default(),
            },
            work: Work {
                f0: zeros(),
                dfdt: zeros(),
                stage: zeros(),
                y_new: zeros(),
                err: zeros(),
                u: std::array::from_fn(|_| zeros()),
                jac: OMatrix::<f64, D, D>::zeros_generic(d, d),
                factor: OMatrix::<f64, D, D>::zeros_generic(d, d),
            },
            options,
        })
    }

    /// The system (read access, e.g. to evaluate outputs at the current state).
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Mutable access to the system, e.g. to set the inputs of the next interval.
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.cur.t
    }

    /// Current state vector.
    pub fn y(&self) -> &[f64] {
        self.cur.y.as_slice()
    }

    /// The options the integrator was built with.
    pub fn options(&self) -> &StiffOptions {
        &self.options
    }

    /// Work counts since the start.
    pub fn stats(&self) -> StiffStats {
        self.cur.stats
    }

    /// Snapshot for save/restore (serializable, bit-exact).
    pub fn state(&self) -> IntegratorState {
        IntegratorState {
            t: self.cur.t,
            y: self.cur.y.as_slice().to_vec(),
            h: self.cur.h,
            after_reject: self.cur.after_reject,
            h_first: self.cur.h_first,
            stats: self.cur.stats,
        }
    }

    /// Restore a snapshot taken with [`Self::state`]; the integration continues exactly as
    /// from the moment the snapshot was taken.
    pub fn set_state(&mut self, state: &IntegratorState) -> PResult<()> {
        let n = self.cur.y.len();
        if state.y.len() != n {
            return Err(PhysicsError(format!(
                "IntegratorState.y: {} values for {n} states",
                state.y.len()
            )));
        }
        if !state.t.is_finite()
            || !state.h.is_finite()
            || state.h < 0.0
            || !(state.h_first.is_finite() && state.h_first >= 0.0)
            || state.y.iter().any(|v| !v.is_finite())
        {
            return Err(PhysicsError(format!(
                "IntegratorState t = {}, h = {}, y = {}: must be finite (h >= 0)",
                state.t,
                state.h,
                format_state(&state.y)
            )));
        }
        self.cur.t = state.t;
        self.cur.y.as_mut_slice().copy_from_slice(&state.y);
        self.cur.h = state.h;
        self.cur.after_reject = state.after_reject;
        self.cur.h_first = state.h_first;
        self.cur.stats = state.stats;
        Ok(())
    }

    /// Move the current time to `t` without changing the state: for a caller whose clock
    /// differs from the sum of the integrated intervals by rounding only.
    pub fn sync_time(&mut self, t: f64) {
        self.cur.t = t;
    }

    /// Overwrite the state vector at the current time (e.g. re-initialization); the next
    /// step starts from the initial-step heuristic.
    pub fn reset_y(&mut self, y: &[f64]) -> PResult<()> {
        let st = IntegratorState {
            t: self.cur.t,
            y: y.to_vec(),
            h: 0.0,
            after_reject: false,
            h_first: 0.0,
            stats: self.cur.stats,
        };
        self.set_state(&st)
    }

    /// Weighted RMS norm `sqrt(mean((v_i / (atol_i + rtol max(|y_i|, |w_i|)))^2))`.
    fn norm(&self, v: &OVector<f64, D>, y: &OVector<f64, D>, w: &OVector<f64, D>) -> f64 {
        let rtol = self.options.rtol;
        let mut s = 0.0;
        for i in 0..v.len() {
            let sc = self.atol[i] + rtol * y[i].abs().max(w[i].abs());
            let r = v[i] / sc;
            s += r * r;
        }
        (s / v.len() as f64).sqrt()
    }

    /// The state, on the stack for `D = Const<N>`: for a caller that
    /// must undo a successful [`Self::advance`] (see [`Self::rollback`]).
    pub fn checkpoint(&self) -> Checkpoint<D> {
        self.cur.clone()
    }

    /// Return to a [`Self::checkpoint`] of this integrator.
    pub fn rollback(&mut self, c: Checkpoint<D>) {
        self.cur = c;
    }
}

/// The dimension bound of nalgebra's LU (`min(D, D) = D`); holds for every concrete
/// `Const<N>` and for `Dyn`, and must be repeated by code generic over `N`.
impl<S: StiffSystem, D: Dim + DimMin<D, Output = D>> StiffIntegrator<S, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Advance from the current time to `t_end` (> current time), stopping exactly there.
    /// On error the integrator keeps the state of the start of the call.
    pub fn advance(&mut self, t_end: f64) -> PResult<()> {
        match self.options.method {
            StiffMethod::Ros34Pw2 => self.advance_with(&ROS34PW2, t_end),
            StiffMethod::Rodas4 => self.advance_with(&RODAS4, t_end),
        }
    }

    fn advance_with<const NS: usize>(&mut self, tab: &Tableau<NS>, t_end: f64) -> PResult<()> {
        let t0 = self.cur.t;
        if !(t_end.is_finite() && t_end > t0) {
            return Err(PhysicsError(format!(
                "t_end = {t_end}: must be finite and > t = {t0}"
            )));
        }
        let start = self.checkpoint();
        let result = self.run(tab, t0, t_end);
        if result.is_err() {
            // Transactional: the state (statistics included) goes back.
            self.rollback(start);
        }
        result
    }

    fn run<const NS: usize>(&mut self, tab: &Tableau<NS>, t0: f64, t_end: f64) -> PResult<()> {
        let fail = |what: String, t: f64, y: &[f64]| {
            PhysicsError(format!(
                "stiff integration failed at t = {t} s (interval {t0} -> {t_end}): {what}; y = {}",
                format_state(y)
            ))
        };
        let t_tol = 16.0 * f64::EPSILON * t_end.abs().max(t_end - t0);
        let mut attempts = 0usize;
        // The step the controller wants, before truncation to the communication point. The
        // first step of a call starts at most a little above the first accepted step of the
        // last call: inputs that jump at communication points excite the same fast transient
        // at the start of every interval, which the last step of an interval knows nothing of.
        let mut h_wanted = if self.cur.h_first > 0.0 {
            self.cur.h.min(FIRST_STEP_GROWTH * self.cur.h_first)
        } else {
            self.cur.h
        };
        let mut first = true;
        let mut need_f0 = true;
        loop {
            let remaining = t_end - self.cur.t;
            if remaining <= t_tol {
                break;
            }
            let t = self.cur.t;
            let w = &mut self.work;
            if need_f0 {
                // f, df/dt and J at the start of the step (kept across a rejection).
                // Through slices: nalgebra's generic matrix iterators cost ~15 instructions
                // per element here (callgrind), a plain slice loop one or two.
                self.system.rhs_and_jacobian(
                    t,
                    self.cur.y.as_slice(),
                    w.f0.as_mut_slice(),
                    w.jac.as_mut_slice(),
                );
                if !w.f0.as_slice().iter().all(|v| v.is_finite()) {
                    return Err(fail(
                        "the right-hand side is not finite".into(),
                        t,
                        self.cur.y.as_slice(),
                    ));
                }
                let extra = if tab.gamma_i.iter().any(|&g| g != 0.0) {
                    self.system.time_derivative(
                        t,
                        self.cur.y.as_slice(),
                        w.f0.as_slice(),
                        w.dfdt.as_mut_slice(),
                    )
                } else {
                    0
                };
                self.cur.stats.rhs += 1 + extra;
                self.cur.stats.jacobians += 1;
                need_f0 = false;
                if h_wanted <= 0.0 {
                    // Initial step (Hairer, Norsett & Wanner II.4): 1 % of |y| / |f|.
                    let d0 = self.norm(&self.cur.y, &self.cur.y, &self.cur.y);
                    let d1 = self.norm(&self.work.f0, &self.cur.y, &self.cur.y);
                    h_wanted = if d0 < 1e-5 || d1 < 1e-5 {
                        1e-6
                    } else {
                        0.01 * d0 / d1
                    }
                    .min(remaining);
                }
            }
            let truncated = h_wanted * 1.1 >= remaining;
            let h = if truncated { remaining } else { h_wanted };
            if h < self.options.h_min {
                return Err(fail(
                    format!("step size {h:e} s below h_min = {:e} s", self.options.h_min),
                    t,
                    self.cur.y.as_slice(),
                ));
            }
            attempts += 1;
            if attempts > self.options.max_steps_per_advance {
                return Err(fail(
                    format!("more than {} steps", self.options.max_steps_per_advance),
                    t,
                    self.cur.y.as_slice(),
                ));
            }
            let err = self.attempt(tab, t, h)?;
            self.cur.stats.lus += 1;
            let accepted = err <= 1.0;
            let mut fac = if err.is_finite() && err > 0.0 {
                // `powf`: `1 / cbrt` measured 0.1 k instructions more per communication step.
                (SAFETY * err.powf(-tab.exponent)).clamp(FAC_MIN, FAC_MAX)
            } else if err == 0.0 {
                FAC_MAX
            } else {
                FAC_MIN
            };
            if accepted {
                if self.cur.after_reject {
                    fac = fac.min(1.0);
                }
                let t_new = if truncated { t_end } else { t + h };
                std::mem::swap(&mut self.cur.y, &mut self.work.y_new);
                self.cur.t = t_new;
                self.cur.stats.steps += 1;
                self.cur.after_reject = false;
                if first {
                    self.cur.h_first = h;
                    first = false;
                }
                self.system.check_state(t_new, self.cur.y.as_slice())?;
                // A truncated step says little about the step wanted next: keep the larger.
                h_wanted = if truncated {
                    (h * fac).max(h_wanted)
                } else {
                    h * fac
                };
                need_f0 = true;
            } else {
                self.cur.stats.rejected += 1;
                self.cur.after_reject = true;
                h_wanted = h * fac;
            }
        }
        self.cur.h = h_wanted;
        Ok(())
    }

    /// One attempted step of size `h` from `(t, y)` with `f0`, `dfdt`, `jac` in the work;
    /// writes the candidate into `work.y_new` and returns the error norm (infinite when a
    /// stage is not finite).
    fn attempt<const NS: usize>(&mut self, tab: &Tableau<NS>, t: f64, h: f64) -> PResult<f64> {
        let w = &mut self.work;
        let n = self.cur.y.len();
        let singular = |y: &OVector<f64, D>| {
            PhysicsError(format!(
                "stiff integration failed at t = {t} s: the iteration matrix I/(h gamma) - J is singular (h = {h:e} s); y = {}",
                format_state(y.as_slice())
            ))
        };
        let fac = 1.0 / (h * tab.gamma);
        // The system's structured factorization if it has one, else a dense LU.
        let dense =
            match self
                .system
                .factor_structured(fac, w.jac.as_slice(), w.factor.as_mut_slice())
            {
                Some(true) => None,
                Some(false) => return Err(singular(&self.cur.y)),
                None => {
                    let mut m = w.jac.clone();
                    for x in m.as_mut_slice() {
                        *x = -*x;
                    }
                    for i in 0..n {
                        m[(i, i)] += fac;
                    }
                    Some(m.lu())
                }
            };
        // Slice axpys, one per non-zero coefficient (a fused pass per element with the
        // coefficient loop inside measured 8 % more instructions per communication step).
        let y = self.cur.y.as_slice();
        let inv_h = 1.0 / h;
        for i in 0..NS {
            let (done, rest) = w.u.split_at_mut(i);
            let ui = &mut rest[0];
            if i == 0 {
                ui.copy_from(&w.f0);
            } else {
                let stage = w.stage.as_mut_slice();
                stage.copy_from_slice(y);
                for (j, uj) in done.iter().enumerate() {
                    if tab.a[i][j] != 0.0 {
                        axpy(tab.a[i][j], uj.as_slice(), stage);
                    }
                }
                self.system
                    .rhs(t + tab.alpha[i] * h, stage, ui.as_mut_slice());
                self.cur.stats.rhs += 1;
            }
            let ui_s = ui.as_mut_slice();
            for (j, uj) in done.iter().enumerate() {
                if tab.c[i][j] != 0.0 {
                    axpy(tab.c[i][j] * inv_h, uj.as_slice(), ui_s);
                }
            }
            if tab.gamma_i[i] != 0.0 {
                axpy(tab.gamma_i[i] * h, w.dfdt.as_slice(), ui_s);
            }
            let solved = match &dense {
                Some(lu) => lu.solve_mut(ui),
                None => self
                    .system
                    .solve_structured(w.factor.as_slice(), ui.as_mut_slice()),
            };
            if !solved {
                return Err(singular(&self.cur.y));
            }
            if !ui.as_slice().iter().all(|v| v.is_finite()) {
                return Ok(f64::INFINITY);
            }
        }
        let (y_new, err) = (w.y_new.as_mut_slice(), w.err.as_mut_slice());
        y_new.copy_from_slice(y);
        err.fill(0.0);
        for (i, ui) in w.u[..NS].iter().enumerate() {
            if tab.m[i] != 0.0 {
                axpy(tab.m[i], ui.as_slice(), y_new);
            }
            if tab.e[i] != 0.0 {
                axpy(tab.e[i], ui.as_slice(), err);
            }
        }
        if FILTER_ERROR {
            // RADAU5-style filter (Hairer & Wanner IV.8): (I - h gamma J)^-1 err = g W^-1 err.
            for x in err.iter_mut() {
                *x *= fac;
            }
            let solved = match &dense {
                Some(lu) => lu.solve_mut(&mut w.err),
                None => self
                    .system
                    .solve_structured(w.factor.as_slice(), w.err.as_mut_slice()),
            };
            if !solved {
                return Err(singular(&self.cur.y));
            }
        }
        let (err, y_new) = (&self.work.err, &self.work.y_new);
        Ok(self.norm(err, &self.cur.y, y_new))
    }
}

/// `y += a x` on slices.
#[inline(always)]
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// Fill `jac` (column-major, `n x n`) by central differences of `rhs`: for tests of analytic
/// Jacobians and for systems without one. `rel_step` is the relative perturbation,
/// `scale[j]` the minimum perturbation.
pub fn finite_difference_jacobian<S: StiffSystem>(
    sys: &S,
    t: f64,
    y: &[f64],
    scale: &[f64],
    rel_step: f64,
) -> Vec<f64> {
    let n = y.len();
    let mut jac = vec![0.0; n * n];
    let mut f_plus = vec![0.0; n];
    let mut f_minus = vec![0.0; n];
    let mut yp = y.to_vec();
    for j in 0..n {
        let dh = rel_step * y[j].abs().max(scale[j]);
        yp[j] = y[j] + dh;
        sys.rhs(t, &yp, &mut f_plus);
        yp[j] = y[j] - dh;
        sys.rhs(t, &yp, &mut f_minus);
        yp[j] = y[j];
        for i in 0..n {
            jac[i + n * j] = (f_plus[i] - f_minus[i]) / (2.0 * dh);
        }
    }
    jac
}

/// The independent reference of the integrator tests: diffsol's BDF (variable order 1-5, a
/// persistent solver stopping exactly at each output time) on a [`StiffSystem`].
#[cfg(test)]
pub(crate) mod reference {
    use super::StiffSystem;
    use diffsol::{
        NalgebraLU, NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, VectorCommon,
    };

    /// The states at each of `times` (> `t0`, increasing), integrated from `(t0, y0)` at
    /// `rtol` with absolute tolerances `atol`.
    pub fn diffsol_bdf<S: StiffSystem + 'static>(
        sys: &S,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: Vec<f64>,
        times: &[f64],
    ) -> Vec<Vec<f64>> {
        let n = y0.len();
        let (s_rhs, s_jac, y_init) = (sys.clone(), sys.clone(), y0.to_vec());
        let mut problem = OdeBuilder::<NalgebraMat<f64>>::new()
            .t0(t0)
            .rtol(rtol)
            .atol(atol)
            .h0(1e-7)
            .rhs_implicit(
                move |y: &[f64], _p: &[f64], t: f64, dy: &mut [f64]| s_rhs.rhs(t, y, dy),
                move |y: &[f64], _p: &[f64], t: f64, v: &[f64], jv: &mut [f64]| {
                    let mut jac = vec![0.0; n * n];
                    s_jac.jacobian(t, y, &mut jac);
                    for i in 0..n {
                        jv[i] = (0..n).map(|j| jac[i + n * j] * v[j]).sum();
                    }
                },
            )
            .init(
                move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&y_init),
                n,
            )
            .build()
            .unwrap();
        problem.ode_options.max_number_timesteps = usize::MAX;
        let mut solver = problem.bdf::<NalgebraLU<f64>>().unwrap();
        let mut out = Vec::with_capacity(times.len());
        for &t in times {
            solver.set_stop_time(t).unwrap();
            while !matches!(solver.step().unwrap(), OdeSolverStopReason::TstopReached) {}
            out.push(solver.state().y.inner().as_slice().to_vec());
        }
        out
    }

    /// ROS34PW2 (`N` states) and [`diffsol_bdf`], both at `rtol` (absolute `rtol * nominal`),
    /// from `(0, y0)` to each of `times`: asserts that every state moves (range above 1e-3
    /// of its nominal) and that the two agree within 1e-6 of its range at every time.
    pub fn assert_matches_diffsol<S: StiffSystem + 'static, const N: usize>(
        sys: S,
        y0: &[f64],
        nominal: &[f64],
        rtol: f64,
        times: &[f64],
    ) where
        nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
    {
        let atol = nominal.iter().map(|s| s * rtol).collect();
        let truth = diffsol_bdf(&sys, 0.0, y0, rtol, atol, times);
        let opts = super::StiffOptions::new(rtol, nominal.to_vec());
        let mut ours = super::FixedStiffIntegrator::<S, N>::new(sys, 0.0, y0, opts).unwrap();
        let mut worst = [0.0f64; N];
        for (t, r) in times.iter().zip(&truth) {
            ours.advance(*t).unwrap();
            for i in 0..N {
                worst[i] = worst[i].max((ours.y()[i] - r[i]).abs());
            }
        }
        for i in 0..N {
            let (lo, hi) = truth
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
                    (l.min(r[i]), h.max(r[i]))
                });
            let range = hi - lo;
            eprintln!(
                "state {i}: max deviation {:.2e} of range {range:.3e}",
                worst[i] / range
            );
            assert!(range > 1e-3 * nominal[i], "state {i} moves: range {range}");
            assert!(
                worst[i] <= 1e-6 * range,
                "state {i}: deviation {}, range {range}",
                worst[i]
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Prothero-Robinson: y' = lambda (y - g(t)) + g'(t), exact solution y = g(t) for
    /// y(0) = g(0), stiff for lambda << 0. Two uncoupled components with different lambdas.
    #[derive(Clone)]
    struct ProtheroRobinson {
        lambda: [f64; 2],
    }
    impl StiffSystem for ProtheroRobinson {
        fn n_states(&self) -> usize {
            2
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            for i in 0..2 {
                dy[i] = self.lambda[i] * (y[i] - t.sin()) + t.cos();
            }
        }
        fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
            jac[0] = self.lambda[0];
            jac[3] = self.lambda[1];
        }
    }

    type Pr = FixedStiffIntegrator<ProtheroRobinson, 2>;

    fn run_pr(rtol: f64, method: StiffMethod) -> (f64, IntegratorState) {
        let sys = ProtheroRobinson {
            lambda: [-1e6, -10.0],
        };
        let mut opts = StiffOptions::new(rtol, vec![1.0, 1.0]);
        opts.method = method;
        let mut integ = Pr::new(sys, 0.0, &[0.0, 0.0], opts).unwrap();
        let mut err: f64 = 0.0;
        for k in 1..=20 {
            let t = k as f64 * 0.1;
            integ.advance(t).unwrap();
            err = err
                .max((integ.y()[0] - t.sin()).abs())
                .max((integ.y()[1] - t.sin()).abs());
        }
        (err, integ.state())
    }

    #[test]
    fn stiff_linear_problem_is_accurate_and_error_falls_with_tolerance() {
        for method in [StiffMethod::Ros34Pw2, StiffMethod::Rodas4] {
            let (e4, st) = run_pr(1e-4, method);
            let (e8, _) = run_pr(1e-8, method);
            assert!(
                (st.t - 2.0).abs() < 1e-15,
                "stops exactly at the communication point: {}",
                st.t
            );
            assert!(e4 < 1e-4, "{method:?}: error at rtol 1e-4: {e4}");
            assert!(e8 < 1e-7, "{method:?}: error at rtol 1e-8: {e8}");
            assert!(
                e8 < e4 / 20.0,
                "{method:?}: error falls with tolerance: {e4} -> {e8}"
            );
        }
    }

    /// y' = A y with a non-normal 3x3 A (eigenvalues -1, -50, -2000), exact solution by the
    /// matrix exponential; fixed steps (rtol huge, so every step is accepted and the step
    /// stays at the interval length): the global error falls like h^p, p = 3 for ROS34PW2,
    /// 4 for RODAS4.
    #[derive(Clone)]
    struct Linear;
    const A: [[f64; 3]; 3] = [[-1.0, 10.0, 0.0], [0.0, -50.0, 40.0], [0.0, 0.0, -2000.0]];
    impl StiffSystem for Linear {
        fn n_states(&self) -> usize {
            3
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            for i in 0..3 {
                dy[i] = (0..3).map(|j| A[i][j] * y[j]).sum();
            }
        }
        fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
            for i in 0..3 {
                for j in 0..3 {
                    jac[i + 3 * j] = A[i][j];
                }
            }
        }
        fn time_derivative(&self, _t: f64, _y: &[f64], _f: &[f64], dfdt: &mut [f64]) -> u64 {
            dfdt.fill(0.0);
            0
        }
    }

    /// Prothero-Robinson with lambda = -1 (non-stiff, non-autonomous: exercises df/dt).
    #[derive(Clone)]
    struct Pr1;
    impl StiffSystem for Pr1 {
        fn n_states(&self) -> usize {
            1
        }
        fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -(y[0] - t.sin()) + t.cos() + (y[0] - t.sin()).powi(2);
        }
        fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
            jac[0] = -1.0 + 2.0 * (y[0] - t.sin());
        }
    }

    fn fixed_step_error<S: StiffSystem>(
        sys: S,
        y0: &[f64],
        exact: &[f64],
        t_end: f64,
        steps: usize,
        method: StiffMethod,
    ) -> f64 {
        let mut opts = StiffOptions::new(0.5, vec![1e12; y0.len()]);
        opts.method = method;
        let mut integ = StiffIntegrator::<S, Dyn>::new(sys, 0.0, y0, opts).unwrap();
        let h = t_end / steps as f64;
        integ
            .set_state(&IntegratorState { h, ..integ.state() })
            .unwrap();
        for k in 1..=steps {
            integ.advance(k as f64 * h).unwrap();
        }
        assert_eq!(integ.stats().steps, steps as u64, "one step per interval");
        integ
            .y()
            .iter()
            .zip(exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn order_of_convergence_matches_the_method() {
        let y0 = [1.0, 1.0, 1.0];
        let t_end = 1.0;
        // exp(A t) y0 for upper triangular A: eigen-decomposition by back substitution.
        let lam = [A[0][0], A[1][1], A[2][2]];
        let exact = {
            // Solve the triangular system exactly, component by component.
            let (l0, l1, l2) = (lam[0], lam[1], lam[2]);
            let y2 = |t: f64| (l2 * t).exp();
            let c1 = A[1][2] / (l2 - l1);
            let y1 = |t: f64| (1.0 - c1) * (l1 * t).exp() + c1 * (l2 * t).exp();
            // y0' = l0 y0 + 10 y1
            let (a1, a2) = (10.0 * (1.0 - c1) / (l1 - l0), 10.0 * c1 / (l2 - l0));
            let y0f = |t: f64| {
                (1.0 - a1 - a2) * (l0 * t).exp() + a1 * (l1 * t).exp() + a2 * (l2 * t).exp()
            };
            [y0f(t_end), y1(t_end), y2(t_end)]
        };
        for (method, p) in [(StiffMethod::Ros34Pw2, 3.0), (StiffMethod::Rodas4, 4.0)] {
            // Step sizes where the stiff mode (-2000) is resolved or damped and the non-stiff
            // ones dominate the error.
            let e: Vec<f64> = [40, 80, 160]
                .iter()
                .map(|&n| fixed_step_error(Linear, &y0, &exact, t_end, n, method))
                .collect();
            let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
            eprintln!("{method:?} linear: errors {e:?}, observed orders {orders:?}");
            for o in orders {
                assert!((o - p).abs() < 0.3, "{method:?}: order {o} vs {p} ({e:?})");
            }
            // Non-autonomous, nonlinear: exact solution sin t.
            let e: Vec<f64> = [10, 20, 40]
                .iter()
                .map(|&n| fixed_step_error(Pr1, &[0.0], &[2f64.sin()], 2.0, n, method))
                .collect();
            let orders = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
            eprintln!("{method:?} Prothero-Robinson: errors {e:?}, observed orders {orders:?}");
            for o in orders {
                assert!((o - p).abs() < 0.3, "{method:?}: order {o} vs {p} ({e:?})");
            }
        }
    }

    /// L-stability: eigenvalues -1e8 (and -2e8, coupled to a slow mode of -1 /s) with 1 ms
    /// steps (h lambda = -1e5): the fast modes are damped to their slow manifold in one step
    /// and nothing oscillates or grows.
    #[derive(Clone)]
    struct FastSlow;
    impl StiffSystem for FastSlow {
        fn n_states(&self) -> usize {
            3
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -y[0];
            dy[1] = -1e8 * (y[1] - y[0]);
            dy[2] = -2e8 * (y[2] + y[0]);
        }
        fn jacobian(&self, _t: f64, _y: &[f64], jac: &mut [f64]) {
            jac[0] = -1.0;
            jac[1] = 1e8;
            jac[2] = -2e8;
            jac[4] = -1e8;
            jac[8] = -2e8;
        }
        fn time_derivative(&self, _t: f64, _y: &[f64], _f: &[f64], dfdt: &mut [f64]) -> u64 {
            dfdt.fill(0.0);
            0
        }
    }

    #[test]
    fn stiff_decay_is_damped_in_one_step() {
        for method in [StiffMethod::Ros34Pw2, StiffMethod::Rodas4] {
            // Fixed 1 ms steps: tolerance so loose that the controller never rejects.
            let mut opts = StiffOptions::new(0.5, vec![1e12; 3]);
            opts.method = method;
            let mut integ =
                FixedStiffIntegrator::<FastSlow, 3>::new(FastSlow, 0.0, &[1.0, 0.0, 5.0], opts)
                    .unwrap();
            integ
                .set_state(&IntegratorState {
                    h: 1e-3,
                    ..integ.state()
                })
                .unwrap();
            for k in 1..=1000 {
                integ.advance(k as f64 * 1e-3).unwrap();
                let y = integ.y();
                let t = integ.t();
                // Slow mode: third-order accurate. Fast modes: the initial offsets (1, 6) fall
                // by R(h lambda) = O(1 / (h lambda)) = O(1e-5) per step onto the manifold
                // y1 = y0, y2 = -y0 (on which they lag by y0' / lambda ~ 1e-8).
                let tol = if k == 1 { 1e-3 } else { 1e-7 };
                assert!(
                    (y[0] - (-t).exp()).abs() < 1e-9,
                    "{method:?} t = {t}: {y:?}"
                );
                assert!((y[1] - y[0]).abs() < tol, "{method:?} t = {t}: {y:?}");
                assert!((y[2] + y[0]).abs() < tol, "{method:?} t = {t}: {y:?}");
            }
            assert_eq!(integ.stats().rejected, 0);
        }
    }

    #[test]
    fn restored_run_is_bit_identical_to_fresh_run() {
        let sys = ProtheroRobinson {
            lambda: [-1e5, -3.0],
        };
        let opts = StiffOptions::new(1e-5, vec![1.0, 1.0]);
        let mut a = Pr::new(sys.clone(), 0.0, &[0.0, 0.0], opts.clone()).unwrap();
        for k in 1..=50 {
            a.advance(k as f64 * 1e-3).unwrap();
        }
        let saved = a.state();
        let bytes = postcard::to_stdvec(&saved).unwrap();
        let mut b = Pr::new(sys, 0.0, &[0.0, 0.0], opts).unwrap();
        b.set_state(&postcard::from_bytes(&bytes).unwrap()).unwrap();
        let mut c = a.clone();
        for k in 51..=100 {
            let t = k as f64 * 1e-3;
            a.advance(t).unwrap();
            b.advance(t).unwrap();
            c.advance(t).unwrap();
        }
        assert_eq!(a.state(), b.state());
        assert_eq!(a.state(), c.state());
    }

    /// y' = y^2, y(0) = 1 blows up at t = 1: the integrator must return an error naming the
    /// time, not panic or return NaN.
    #[derive(Clone)]
    struct BlowUp;
    impl StiffSystem for BlowUp {
        fn n_states(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[0] * y[0];
        }
        fn jacobian(&self, _t: f64, y: &[f64], jac: &mut [f64]) {
            jac[0] = 2.0 * y[0];
        }
        fn check_state(&self, t: f64, y: &[f64]) -> PResult<()> {
            if y[0] > 1e8 {
                Err(PhysicsError(format!(
                    "y = {} at t = {t}: exceeds 1e8",
                    y[0]
                )))
            } else {
                Ok(())
            }
        }
    }

    #[test]
    fn failure_returns_error_naming_time_and_values_and_keeps_the_state() {
        let mut integ = FixedStiffIntegrator::<BlowUp, 1>::new(
            BlowUp,
            0.0,
            &[1.0],
            StiffOptions::new(1e-6, vec![1.0]),
        )
        .unwrap();
        let err = integ.advance(2.0).unwrap_err();
        assert!(
            err.0.contains("t = 0.99") || err.0.contains("t = 1"),
            "{err}"
        );
        assert!(err.0.contains("y = "), "{err}");
        assert_eq!((integ.t(), integ.y()), (0.0, &[1.0][..]));
    }

    #[test]
    fn bad_options_are_rejected_with_names() {
        type B = FixedStiffIntegrator<BlowUp, 1>;
        let e = B::new(BlowUp, 0.0, &[1.0], StiffOptions::new(0.0, vec![1.0]))
            .err()
            .unwrap();
        assert!(e.0.contains("rtol"), "{e}");
        let e = B::new(BlowUp, 0.0, &[1.0], StiffOptions::new(1e-4, vec![-1.0]))
            .err()
            .unwrap();
        assert!(e.0.contains("nominal[0]"), "{e}");
        let e = FixedStiffIntegrator::<BlowUp, 2>::new(
            BlowUp,
            0.0,
            &[1.0],
            StiffOptions::new(1e-4, vec![1.0]),
        )
        .err()
        .unwrap();
        assert!(e.0.contains("built for 2"), "{e}");
        let mut ok = B::new(BlowUp, 0.0, &[1.0], StiffOptions::new(1e-4, vec![1.0])).unwrap();
        assert!(ok.advance(0.0).unwrap_err().0.contains("t_end"));
    }
}
