//! The monolithic reference on the thesis's quarter car (Table 5.1: QuarterCarBody, the
//! pressure-limited TunableDamper, TireRoad's half-round bump), 2 s at rtol 1e-9 with 1 ms
//! output. Target: well under 1 s per run in release.
//! `cargo bench --bench monolithic`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use suspension::monolithic::{RefComponent, RefConnection, simulate};

fn system() -> (Vec<RefComponent>, Vec<RefConnection>) {
    let comp = |name: &str, model: &str, p: &[(&str, f64)]| RefComponent {
        name: name.into(),
        model: model.into(),
        parameters: p.iter().map(|(n, x)| (n.to_string(), *x)).collect(),
    };
    let conn = |a: (&str, &str), b: (&str, &str)| RefConnection {
        from: (a.0.into(), a.1.into()),
        to: (b.0.into(), b.1.into()),
        factor: 1.0,
        offset: 0.0,
    };
    let damper = [
        ("damper_model", 2.0),
        ("m", 240.0),
        ("k", 16000.0),
        ("A_p", 2.51e-3),
        ("A_r", 3.14e-4),
        ("a_1", 3.14e-5),
        ("a_2", 3.14e-5),
        ("p_a", 14e5),
        ("V_a", 1.9e-4),
        ("n", 2.0),
    ];
    let components = vec![
        comp("road", "TireRoad", &[("road", 4.0)]),
        comp("car", "QuarterCarBody", &[]),
        comp("damper", "TunableDamper", &damper),
    ];
    let connections = vec![
        conn(("car", "x_u"), ("road", "x_u")),
        conn(("car", "xdot_u"), ("road", "xdot_u")),
        conn(("road", "f"), ("car", "f_t")),
        conn(("car", "z"), ("damper", "z")),
        conn(("car", "zdot"), ("damper", "zdot")),
        conn(("car", "xdot_s"), ("damper", "xdot")),
        conn(("damper", "f"), ("car", "f_s")),
    ];
    (components, connections)
}

fn bench(c: &mut Criterion) {
    let (components, connections) = system();
    let record = [("car".to_string(), "x_s".to_string())];
    let mut group = c.benchmark_group("monolithic");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    group.bench_function("quarter_car_bump_2s_rtol1e-9", |b| {
        b.iter(|| {
            black_box(simulate(&components, &connections, 0.0, 2.0, 1e-3, 1e-9, &record).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
