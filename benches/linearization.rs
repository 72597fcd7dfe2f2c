//! Cost of the harmonic linearization (section 5.4) of one Fig. 5.15-5.20 case: the in-plane
//! vehicle of Table 5.2 on the Table 5.3 road, 800 frequencies, under each amplitude rule
//! (`band` with 0, 1/3 and 1 octave, `total_rms`), for the fixed-orifice damper and the
//! ideal pressure-limited one at nu = 0.7, 1.0, 1.3. Before timing, one line per case: the
//! iterations, the frequencies that did not converge, and the band RMS values of the body
//! accelerations (the numbers of `docs/validation.md`).
//!
//! Wall time: `cargo bench --bench linearization` (`CASES=all` for every damper; the fixed
//! orifice alone otherwise; `-- 'FixedOrifice nu 1/Band1.00'` selects one rule).
//! Instructions, deterministic where the loaded machine's nanoseconds are not: one
//! evaluation per case without criterion, `LINEARIZATION_ONCE=1`, under callgrind:
//! `LINEARIZATION_ONCE=1 valgrind --tool=callgrind --toggle-collect='*linearized_psd*'
//! target/release/deps/linearization-<hash>` (150 M instructions for the fixed orifice,
//! rule `band`, 2026-12-17).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group};
use suspension::physics::linearization::cases::{table_5_2, table_5_3};
use suspension::physics::linearization::{AmplitudeRule, LinearizationOptions, linearized_psd};
use suspension::physics::relief_damper::DamperVariant;

/// The dampers: `(variant, nu)`; every one with `CASES=all`.
fn cases() -> Vec<(DamperVariant, f64)> {
    let mut c = vec![(DamperVariant::FixedOrifice, 1.0)];
    if std::env::var("CASES").as_deref() == Ok("all") {
        c.extend([0.7, 1.0, 1.3].map(|nu| (DamperVariant::IdealPressureLimited, nu)));
    }
    c
}

/// The amplitude rules, named as the benchmarks are (`Band0.33`).
fn rules() -> Vec<(String, LinearizationOptions)> {
    [
        (AmplitudeRule::Band, 0.0),
        (AmplitudeRule::Band, 1.0 / 3.0),
        (AmplitudeRule::Band, 1.0),
        (AmplitudeRule::TotalRms, 1.0),
    ]
    .into_iter()
    .map(|(amplitude, band_octaves)| {
        (
            format!("{amplitude:?}{band_octaves:.2}"),
            LinearizationOptions {
                amplitude,
                band_octaves,
                ..Default::default()
            },
        )
    })
    .collect()
}

/// Every case once, with its iterations and band RMS values.
fn report() {
    let (road, grid) = table_5_3();
    for (model, nu) in cases() {
        let vehicle = table_5_2(model, nu, nu);
        for (rule, o) in rules() {
            let r = linearized_psd(&vehicle, &road, &grid, &o).unwrap();
            let it: u32 = r.iterations.iter().sum();
            println!(
                "{model:?} nu {nu} {rule}: iterations {it}, non-converged {}",
                r.non_converged().len()
            );
            for (a, b) in [(0.5, 1.5), (1.5, 10.0), (10.0, 25.0)] {
                println!(
                    "  {a}-{b} Hz RMS: xddot_s {:.3} thetaddot_p {:.3} xddot_1 {:.2} xddot_2 {:.2}",
                    r.band_rms("xddot_s", a, b).unwrap(),
                    r.band_rms("thetaddot_p", a, b).unwrap(),
                    r.band_rms("xddot_1", a, b).unwrap(),
                    r.band_rms("xddot_2", a, b).unwrap()
                );
            }
        }
    }
}

fn bench(c: &mut Criterion) {
    let (road, grid) = table_5_3();
    for (model, nu) in cases() {
        let vehicle = table_5_2(model, nu, nu);
        let mut g = c.benchmark_group(format!("{model:?} nu {nu}"));
        for (rule, o) in rules() {
            g.bench_function(&rule, |b| {
                b.iter(|| linearized_psd(black_box(&vehicle), &road, &grid, &o).unwrap())
            });
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    targets = bench
}

fn main() {
    report();
    if std::env::var_os("LINEARIZATION_ONCE").is_some() {
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
