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
//! Four tableaus are implemented ([`StiffMethod`]); the two cheaper ones, ROS3 and ROS2,
//! are candidates of the work-precision study in `docs/stiff-integrator-choice.md`:
//! * **ROS34PW2** ([`StiffOptions::new`]'s default): 4 stages, order 3, embedded order 2, L-stable and stiffly
//!   accurate (`R(inf) = 0`), a W-method (it keeps its order with an approximate Jacobian).
//!   4 right-hand sides, 1 Jacobian, 1 LU per step.
//! * **RODAS4** (Hairer & Wanner, `rodas.f`): 6 stages, order 4, embedded order 3, L-stable,
//!   stiffly accurate. 6 right-hand sides, 1 Jacobian, 1 LU per step.
//! * **ROS3** (Sandu et al. 1997): 3 stages, order 3, embedded order 2, L-stable, not stiffly
//!   accurate; its third stage reuses the second's right-hand side: 2 right-hand sides per
//!   step ([`Tableau::new_f`]).
//! * **ROS2** (Verwer et al. 1999): 2 stages, order 2, embedded order 1, L-stable; 2
//!   right-hand sides per step.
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

//! # The components' defaults: work-precision
//! Each stiff component picks its own method and default tolerance, the cheapest point of the
//! work-precision study (`cargo bench --bench stiff_methods -- --work-precision`,
//! `docs/stiff-integrator-choice.md`) that keeps the peak force and the energy per cycle within
//! 5e-4 of an rtol 1e-10 run (the 1e-3 rule with a margin of 2), and the 1e-3 rule on the
//! studies that use them: the damper RODAS4 at rtol 3e-4 with the absolute tolerance capped
//! at 1e-4 of the nominal scales (`relief_damper::{DEFAULT_METHOD, DEFAULT_RTOL, ATOL_CAP}`:
//! Fig. 4.15's acceleration transmissibility needs it), the struts ROS3 at 1e-3
//! (`components::hydropneumatic::DEFAULT_METHOD`). The tables above and below were measured
//! at the former default, ROS34PW2 at rtol 1e-4.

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
//! | main ed9596d, re-measured | 18.9 k | 38.0 k | 35.7 k | 35.5 k |
//! | gas law as `exp(-gamma ln_1p(dV / V_0))` ([`polytropic_pressure_at_change`](crate::physics::elements::polytropic_pressure_at_change)); strut orifice law `s^(1/4)` by two `sqrt` | 18.4 k | 36.9 k | | |
//! | strut: one evaluation for `f` and `J`, analytic `df/dt`, `W` as two 5x5 circuit blocks ([`blocks`]) | | | 23.5 k | 25.0 k |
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
//! factorization (nalgebra's 7x7 LU: 1.5 k) and 0.15 k per solve (0.26 k). The strut's
//! dense 10x10 LU (3.3 k per factorization, 0.5 k per solve, 25 % of its 36.4 k) is now two
//! 5x5 blocks, one per hydraulic circuit (its Jacobian couples no state of one circuit to
//! the other, [`HydroStruts::circuits`](crate::physics::hydropneumatic::HydroStruts::circuits)).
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
//! # Inputs over a step, restarts
//! Inputs are held in the system itself ([`StiffIntegrator::system_mut`]) and may change (and
//! jump) between calls of [`StiffIntegrator::advance`]; within one call the system must be a
//! smooth function of `(t, y)`. The stiff components go through [`Stepped`], which holds the
//! inputs of each communication step as values and derivatives ([`Driven`]: linear in time,
//! constant when the master holds them), advances to the communication point and undoes a
//! failed step; its serialized form is the components' saved FMU state. A one-step method needs nothing but `(t, y, h)` to go on, so an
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
//! restored run repeats the original to the last bit. [`Stepped`] serializes it with the
//! model, its inputs and the options: `(model and inputs, options, state)`.
//!
//! # Failures
//! Step-size underflow, too many steps, a singular iteration matrix and any state that
//! [`StiffSystem::check_state`] rejects are returned as [`PhysicsError`] naming the time and
//! the state values.
#![allow(non_snake_case)]

pub mod blocks;
mod controller;
mod integrator;
mod options;
#[cfg(test)]
pub(crate) mod reference;
mod step;
mod stepped;
mod system;
mod tableau;
#[cfg(test)]
mod tests;

pub use integrator::{FixedStiffIntegrator, IntegratorState, StiffIntegrator, check_start};
pub use options::{StiffOptions, StiffStats};
pub use stepped::{Driven, DrivenSystem, InputSignals, Stepped};
pub use system::{StiffSystem, finite_difference_jacobian, forward_difference_in_time};
pub use tableau::{RODAS4, ROS2, ROS3, ROS34PW2, StiffMethod, Tableau};

/// A state vector for an error message: `[y_0, y_1, ...]` in `%.6e`.
pub fn format_state(y: &[f64]) -> String {
    let items: Vec<String> = y.iter().map(|v| format!("{v:.6e}")).collect();
    format!("[{}]", items.join(", "))
}
