//! The thesis's random-road cases of Figs. 5.15-5.20: the in-plane vehicle of Table 5.2 with
//! the dampers of `examples/pitch_plane_random_road.json`, on the Table 5.3 road at 20 m/s.
//! The inputs of the linearization's tests and of its benchmark (`benches/linearization.rs`).

use super::{DamperSite, FrequencyGrid, RoadInput, Vehicle};
use crate::params::{ParamBlock, ParamEnum, Value};
use crate::physics::bodies::PitchPlaneParams;
use crate::physics::relief_damper::{DamperVariant, TunableDamperParams};
use crate::physics::road::{RoadKind, RoadParams};
use crate::physics::tire::TireParams;

/// The `TunableDamper` parameters of `examples/pitch_plane_random_road.json` (front with
/// `front = true`), set by name on the FMU's defaults like the master does.
pub fn tunable(front: bool, model: DamperVariant, nu: f64) -> TunableDamperParams {
    let mut p = TunableDamperParams::default();
    let (m, k) = if front {
        (935.8, 39920.0)
    } else {
        (524.2, 35500.0)
    };
    let set = |p: &mut TunableDamperParams, name: &str, v: Value| {
        let i = TunableDamperParams::params()
            .iter()
            .position(|m| m.name == name)
            .unwrap();
        p.set(i, v).unwrap();
    };
    set(&mut p, "damper_model", Value::Integer(model.index()));
    for (name, v) in [
        ("m", m),
        ("k", k),
        ("A_p", 2.51e-3),
        ("A_r", 3.14e-4),
        ("a_1", 3.14e-5),
        ("a_2", 3.14e-5),
        ("p_a", 14e5),
        ("V_a", 1.9e-4),
        ("X_1", 0.0186),
        ("nu", nu),
    ] {
        set(&mut p, name, Value::Real(v));
    }
    set(&mut p, "n", Value::Integer(2));
    p
}

/// The in-plane vehicle of Table 5.2 with the given damper sites.
pub fn pitch_plane(front: DamperSite, rear: DamperSite) -> Vehicle {
    Vehicle::PitchPlane {
        body: PitchPlaneParams::default(),
        front,
        rear,
        tire_f: TireParams::in_plane_table_5_2(),
        tire_r: TireParams::in_plane_table_5_2(),
    }
}

pub fn table_5_2(model: DamperVariant, nu_f: f64, nu_r: f64) -> Vehicle {
    pitch_plane(
        DamperSite::from_tunable(&tunable(true, model, nu_f)).unwrap(),
        DamperSite::from_tunable(&tunable(false, model, nu_r)).unwrap(),
    )
}

/// Table 5.3 road at 20 m/s, rear delayed by l_fr / v (the example system's tires).
pub fn table_5_3() -> (RoadInput, FrequencyGrid) {
    let front = RoadParams {
        road: RoadKind::Random,
        n_freq: 800,
        ..Default::default()
    };
    let rear = RoadParams {
        delay: 0.14065,
        ..front.clone()
    };
    (
        RoadInput::from_road_params(&front, Some(&rear)).unwrap(),
        FrequencyGrid::of_random_road(&front).unwrap(),
    )
}
