//! A 100-frequency sweep of the quarter car (`examples/studies/fig5_3_...json` with the
//! tunable damper, 100 log-spaced frequencies 0.5-20 Hz, 10 settling periods each) on one
//! thread and on two: prints both wall times and the speed-up. Target: at least
//! 1.7 on 2 cores. Not a criterion bench: one sweep takes seconds, so it is timed as the
//! best of three runs each. Needs `cargo xtask fmus`. Run: `cargo bench -p cosim --bench
//! sweep_threads`.

use std::path::PathBuf;
use std::time::Instant;

use cosim::Study;
use cosim::study::{Frequency, RangeSpec, Settle, Values};

fn main() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/studies/fig5_3_quarter_car_transmissibility.json");
    let mut study = Study::load(&path).unwrap_or_else(|e| panic!("{e}"));
    study.file.grid.clear();
    study.file.set.insert(
        "damper.damper_model".into(),
        cosim::system::Value::Number(2.0),
    );
    {
        let sweep = study
            .file
            .analysis_mut::<Frequency>()
            .expect("a frequency study");
        let (frequencies, settle) = (&mut sweep.frequencies, &mut sweep.settle);
        *frequencies = Values::Range(RangeSpec {
            from: 0.5,
            to: 20.0,
            n: 100,
            log: true,
        });
        *settle = Settle {
            periods: Some(10),
            ..Settle::default()
        };
    }
    let time = |threads: usize| {
        (0..3)
            .map(|_| {
                let t = Instant::now();
                let r = study.run(Some(threads), true).unwrap();
                assert_eq!(r.failures(), 0);
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let one = time(1);
    let two = time(2);
    println!(
        "quarter-car sweep, 100 frequencies: 1 thread {one:.3} s, 2 threads {two:.3} s, \
         speed-up {:.2} (target >= 1.7, {} cores available)",
        one / two,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
}
