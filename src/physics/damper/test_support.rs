//! Helpers shared by the test modules of this folder.
#![allow(non_snake_case)]

use super::*;

pub(super) const ALL: [DamperModel; 4] = [
    DamperModel::FixedOrifice,
    DamperModel::PressureLimited,
    DamperModel::OnOffI,
    DamperModel::OnOffII,
];

pub(super) fn setup() -> (DamperParams, StaticEquilibrium) {
    let p = DamperParams::default();
    let eq = static_equilibrium(&p).unwrap();
    (p, eq)
}

pub(super) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Trapezoid rule on `n` equal panels of [0, t_end].
pub(super) fn trapezoid(t_end: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let h = t_end / n as f64;
    let inner: f64 = (1..n).map(|i| f(i as f64 * h)).sum();
    h * (0.5 * f(0.0) + inner + 0.5 * f(t_end))
}
