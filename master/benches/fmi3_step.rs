//! Cost of one doStep through the FMI 3.0 C API (`fmi3DoStep` of `target/fmus/fmi3/<Id>.fmu`)
//! against the FMI 2.0 one (`fmi2DoStep` of `target/fmus/<Id>.fmu`), per component: the
//! packaged libraries loaded with `dlopen` and called through the master's [`Slave`], the
//! same wrapper for both versions (one `match` on the version per call), so the difference
//! is the difference of the exported C layers. Target: 3.0 within 10 % of 2.0.
//!
//! Every Real input is set once to a small value (1e-3 in its unit) and held: FMI 3.0 has
//! no input derivatives, so the 2.0 instance gets none either and both step the same model
//! on the same inputs (the FMU's held-input path). Each benchmark starts a fresh instance
//! every [`RUN`] steps, so a held force never drives a free body to overflow however many
//! iterations criterion takes.
//!
//! Wall time: `cargo bench -p cosim --bench fmi3_step -- --warm-up-time 1 --measurement-time 3`
//! (rows `doStep/<Id>/fmi2`, `doStep/<Id>/fmi3`). Instruction counts, deterministic where the
//! loaded machine's nanoseconds are not: `master/benches/fmi3_step_instructions.sh`, which
//! runs this binary with `FMI3_STEP_COUNT=<Id>:<2.0|3.0>:<steps>` (N steps of one instance,
//! no criterion) under callgrind at two step counts and prints the instructions per step
//! (the difference, so loading and instantiation cancel) of both versions and their ratio.
//! Both need the FMUs of `cargo xtask fmus`.

use std::hint::black_box;
use std::time::Duration;

use cosim::{FmiVersion, Fmu, Kind, Slave};
use criterion::{Criterion, criterion_group};

/// The model identifiers of the product, in name order: the checked-in FMI 3.0 model
/// descriptions (`modelDescription/fmi3/<Id>.xml`, one per FMU of the list in
/// `src/components/mod.rs`).
fn ids() -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/fmi3");
    let mut ids: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "xml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    ids.sort();
    ids
}

/// Communication step.
const H: f64 = 1e-3;
/// Steps of one instance before a fresh one (20 s of simulated time).
const RUN: u64 = 20_000;

fn open(id: &str, v: FmiVersion) -> Fmu {
    let path = cosim::system::workspace_fmu(v, id);
    assert!(
        path.exists(),
        "{} is missing: run `cargo xtask fmus` first",
        path.display()
    );
    let fmu = Fmu::open(&path).unwrap();
    assert_eq!(fmu.version(), v, "{}", path.display());
    fmu
}

/// An initialized instance with every Real input at 1e-3, held.
fn instance(fmu: &Fmu) -> Slave {
    let mut s = fmu.instantiate("bench", false).unwrap();
    s.setup_experiment(None, 0.0, None).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let inputs: Vec<u32> = fmu
        .info
        .variables
        .iter()
        .filter(|v| v.causality == cosim::model::Causality::Input && v.kind == Kind::Real)
        .map(|v| v.vr)
        .collect();
    s.set_real(&inputs, &vec![1e-3; inputs.len()]).unwrap();
    s
}

/// doStep alone, stepping on from t = 0 (a fresh instance every [`RUN`] steps); asserts
/// every step succeeds.
fn bench_one(c: &mut Criterion, id: &str, v: FmiVersion) {
    let fmu = open(id, v);
    let (mut s, mut k) = (instance(&fmu), 0u64);
    let tag = match v {
        FmiVersion::V2 => "fmi2",
        FmiVersion::V3 => "fmi3",
    };
    c.bench_function(&format!("doStep/{id}/{tag}"), |b| {
        b.iter(|| {
            if k == RUN {
                (s, k) = (instance(&fmu), 0);
            }
            s.do_step(black_box(k as f64 * H), H).unwrap();
            k += 1;
        })
    });
}

fn bench(c: &mut Criterion) {
    for id in ids() {
        for v in [FmiVersion::V2, FmiVersion::V3] {
            bench_one(c, &id, v);
        }
    }
}

/// `FMI3_STEP_COUNT=<Id>:<version>:<steps>`: that many doSteps of one instance (fresh
/// instances every [`RUN`]), for an instruction count under callgrind.
fn count(spec: &str) {
    let parts: Vec<&str> = spec.split(':').collect();
    let [id, v, n] = parts[..] else {
        panic!("FMI3_STEP_COUNT={spec}: expected <Id>:<2.0|3.0>:<steps>");
    };
    let v: FmiVersion = v.parse().unwrap();
    let n: u64 = n.parse().unwrap();
    let fmu = open(id, v);
    let mut s = instance(&fmu);
    for i in 0..n {
        if i > 0 && i % RUN == 0 {
            s = instance(&fmu);
        }
        s.do_step(black_box((i % RUN) as f64 * H), H).unwrap();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    targets = bench
}

fn main() {
    if let Ok(spec) = std::env::var("FMI3_STEP_COUNT") {
        count(&spec);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
