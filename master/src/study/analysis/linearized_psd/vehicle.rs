//! The study's system as the linear equivalent vehicle of the linearization ([`Linear`]):
//! the body, per axle a damper site and a tire on the random road, from the system file's
//! components and connections, each component's parameters from its physics block's
//! `Default` (the FMU's start values), the system file's `parameters` and the run's `set`,
//! through the blocks' own setters by name ([`set_named`]). What the linearization cannot
//! represent is an error naming the component or connection.

use suspension::params::{Kind as PKind, ParamBlock, Value as PValue};
use suspension::physics::bodies::{PitchPlaneParams, QuarterCarParams};
use suspension::physics::damper::DamperParams;
use suspension::physics::linearization::{DamperLaw, DamperSite, RoadInput, Vehicle};
use suspension::physics::relief_damper::TunableDamperParams;
use suspension::physics::road::{RoadKind, RoadParams};
use suspension::physics::tire::TireParams;

use crate::Error;
use crate::study::Study;
use crate::system::{ConnectionSpec, Sources, split_name};

/// Store `text` in the parameter `name` of `block` through the block's own setter (the
/// `params!` table: its metadata gives the index and type); `Ok(false)` if the block has no
/// parameter of that name. Text as `--set` takes it: numbers, `true`/`false`/`1`/`0`,
/// enumeration items by number or name.
pub(crate) fn set_named<B: ParamBlock>(
    block: &mut B,
    name: &str,
    text: &str,
) -> Result<bool, String> {
    let Some(i) = B::params().iter().position(|m| m.name == name) else {
        return Ok(false);
    };
    let t = text.trim();
    let bad = |what: String| format!("{name} = \"{text}\": {what}");
    let v = match B::params()[i].kind {
        PKind::Real => PValue::Real(
            t.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad("not a finite number".into()))?,
        ),
        PKind::Integer => PValue::Integer(t.parse().map_err(|_| bad("not an integer".into()))?),
        PKind::Boolean => PValue::Boolean(match t {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(bad("expected true, false, 1 or 0".into())),
        }),
        PKind::Enumeration(e) => PValue::Integer(match t.parse::<i32>() {
            Ok(k) => k,
            Err(_) => e
                .items
                .iter()
                .position(|(n, _)| *n == t)
                .map(|k| k as i32 + 1)
                .ok_or_else(|| bad(format!("not an item of {}", e.name)))?,
        }),
    };
    block.set(i, v)?;
    Ok(true)
}

/// Why the system cannot be linearized, naming the component.
fn unsupported(component: &str, m: impl std::fmt::Display) -> Error {
    Error::new(component, "linearize", m.to_string())
}

/// The parameters of component `c` as the physics reads them: `set` is called with every
/// `(variable, value)` of the system file's `parameters`, then of the run's settings that
/// name the component, in that order (the block's `Default`, the FMU's start values, is
/// the starting point); it returns `Ok(false)` for a name that is not a parameter.
fn apply(
    study: &Study,
    c: usize,
    run_set: &[(String, String)],
    mut set: impl FnMut(&str, &str) -> Result<bool, String>,
) -> Result<(), Error> {
    let spec = &study.system.file.components[c];
    let id = &study.system.fmus[c].info.model_identifier;
    let from_system = spec.parameters.iter().map(|(k, v)| (k.clone(), v.text()));
    let from_run = run_set.iter().filter_map(|(k, v)| {
        let (inst, var) = split_name(k)?;
        (inst == spec.name).then(|| (var.to_owned(), v.clone()))
    });
    for (var, text) in from_system.chain(from_run) {
        match set(&var, &text) {
            Ok(true) => {}
            Ok(false) => {
                return Err(unsupported(
                    &spec.name,
                    format!(
                        "{var} is not a parameter of {id}: the linearization reads parameters only"
                    ),
                ));
            }
            Err(e) => return Err(unsupported(&spec.name, e)),
        }
    }
    Ok(())
}

/// A `TunableDamper` component with the run's settings: its parameters and its site of the
/// linearization ([`DamperSite::from_tunable`] refuses the variants it cannot represent).
pub(crate) struct Damper {
    pub name: String,
    pub site: DamperSite,
}

impl Damper {
    /// The `TunableDamper` component `c` with the run's settings `run_set`.
    pub(crate) fn from_study(
        study: &Study,
        c: usize,
        run_set: &[(String, String)],
    ) -> Result<Damper, Error> {
        let name = study.system.file.components[c].name.clone();
        let id = &study.system.fmus[c].info.model_identifier;
        if id != "TunableDamper" {
            return Err(unsupported(&name, format!("{id} is not a TunableDamper")));
        }
        let mut params = TunableDamperParams::default();
        apply(study, c, run_set, |n, t| set_named(&mut params, n, t))?;
        let site = DamperSite::from_tunable(&params).map_err(|e| unsupported(&name, e.0))?;
        Ok(Damper { name, site })
    }
}

/// What a variable of the study is, for the linearization.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Quantity {
    /// An output of [`Vehicle::output_names`] (a body output, or a body input: an element force).
    Vehicle(String),
    /// The road displacement under a tire (every tire has the same auto-spectrum).
    Road,
}

/// The system as the linearization sees it.
pub(crate) struct Linear {
    pub vehicle: Vehicle,
    pub road: RoadInput,
    /// The front tire's road parameters (its sinusoids are the default frequency grid).
    pub front_road: RoadParams,
    /// `instance.variable` of the system -> the quantity it is.
    names: Vec<(String, Quantity)>,
}

/// The body's ports of one axle: the suspension force input, the tire force input, the
/// travel and its rate, the axle displacement and velocity (the tire's inputs).
struct AxlePorts {
    f_s: &'static str,
    f_t: &'static str,
    z: &'static str,
    zdot: &'static str,
    x_u: &'static str,
    xdot_u: &'static str,
}

const PITCH_PLANE_AXLES: [AxlePorts; 2] = [
    AxlePorts {
        f_s: "f_s1",
        f_t: "f_t1",
        z: "z_1",
        zdot: "zdot_1",
        x_u: "x_1",
        xdot_u: "xdot_1",
    },
    AxlePorts {
        f_s: "f_s2",
        f_t: "f_t2",
        z: "z_2",
        zdot: "zdot_2",
        x_u: "x_2",
        xdot_u: "xdot_2",
    },
];
const QUARTER_CAR_AXLE: [AxlePorts; 1] = [AxlePorts {
    f_s: "f_s",
    f_t: "f_t",
    z: "z",
    zdot: "zdot",
    x_u: "x_u",
    xdot_u: "xdot_u",
}];

impl Linear {
    /// The linear equivalent of `study`'s system with the run's settings `run_set`: one
    /// `PitchPlaneBody` or `QuarterCarBody`, per axle a `TunableDamper` (or none: the body's
    /// own `k_s`, `c_s` only) and a `TireRoad` on the random road, connected as in
    /// `examples/pitch_plane_random_road.json`. An error names the first component or
    /// connection the linearization cannot represent.
    pub(crate) fn from_study(study: &Study, run_set: &[(String, String)]) -> Result<Linear, Error> {
        let sys = &study.system;
        let comps = &sys.file.components;
        let id = |c: usize| sys.fmus[c].info.model_identifier.as_str();
        let bodies: Vec<usize> = (0..comps.len())
            .filter(|&c| matches!(id(c), "PitchPlaneBody" | "QuarterCarBody"))
            .collect();
        let &[b] = bodies.as_slice() else {
            return Err(unsupported(
                "system",
                format!(
                    "the linearization needs exactly one PitchPlaneBody or QuarterCarBody, found {}",
                    bodies.len()
                ),
            ));
        };
        let body_name = comps[b].name.clone();
        let pitch = id(b) == "PitchPlaneBody";
        let axles: &[AxlePorts] = if pitch {
            &PITCH_PLANE_AXLES
        } else {
            &QUARTER_CAR_AXLE
        };
        let port = |v: &str| format!("{body_name}.{v}");
        let conns = &sys.file.connections;
        let mut used = vec![b];
        let mut names = Vec::new();
        let mut sites = Vec::new();
        let mut tires = Vec::new();
        for a in axles {
            // The damper: its force drives f_s, and it reads this axle's travel.
            let site = match conns.iter().find(|c| c.to == port(a.f_s)) {
                None => DamperSite {
                    law: DamperLaw::Viscous { c: 0.0 },
                    params: DamperParams::default(),
                    gas_spring: false,
                },
                Some(conn) => {
                    let (inst, var) = plain(conn)?;
                    let c = index_of(study, &inst, "TunableDamper", &conn.to)?;
                    expect_var(&inst, &var, "f", &conn.to)?;
                    for (input, from) in [("z", a.z), ("zdot", a.zdot)] {
                        expect_source(study, &format!("{inst}.{input}"), &port(from))?;
                    }
                    used.push(c);
                    Damper::from_study(study, c, run_set)?.site
                }
            };
            sites.push(site);
            // The tire: its force drives f_t, and it reads this axle's motion.
            let Some(conn) = conns.iter().find(|c| c.to == port(a.f_t)) else {
                return Err(unsupported(
                    &body_name,
                    format!(
                        "{} is not connected: the linearization needs a TireRoad under every axle",
                        a.f_t
                    ),
                ));
            };
            let (inst, var) = plain(conn)?;
            let c = index_of(study, &inst, "TireRoad", &conn.to)?;
            expect_var(&inst, &var, "f", &conn.to)?;
            for (input, from) in [("x_u", a.x_u), ("xdot_u", a.xdot_u)] {
                expect_source(study, &format!("{inst}.{input}"), &port(from))?;
            }
            let (mut tire, mut road) = (TireParams::default(), RoadParams::default());
            apply(study, c, run_set, |n, t| {
                Ok(set_named(&mut tire, n, t)? || set_named(&mut road, n, t)?)
            })?;
            tire.validate().map_err(|e| unsupported(&inst, e.0))?;
            road.validate().map_err(|e| unsupported(&inst, e.0))?;
            if tire.lift_off {
                return Err(unsupported(
                    &inst,
                    "lift_off = true: a tire that can leave the road is not linear",
                ));
            }
            if road.road != RoadKind::Random {
                return Err(unsupported(
                    &inst,
                    format!(
                        "road = {:?}: the linearization needs the random road (5.33)-(5.38)",
                        road.road
                    ),
                ));
            }
            names.push((format!("{inst}.x_r"), Quantity::Road));
            used.push(c);
            tires.push((inst, tire, road));
        }
        if let Some(c) = (0..comps.len()).find(|c| !used.contains(c)) {
            return Err(unsupported(
                &comps[c].name,
                format!(
                    "{} is not part of the vehicle the linearization represents (body, dampers, tires)",
                    id(c)
                ),
            ));
        }
        // Every connection touching the body names a body variable: the other end is that
        // quantity too (e.g. damper_f.f is f_s1, damper_f.z is z_1).
        for conn in conns {
            let (from_inst, from_var) = plain(conn)?;
            let (to_inst, to_var) = split_name(&conn.to).unwrap_or_default();
            if to_inst == body_name {
                names.push((
                    format!("{from_inst}.{from_var}"),
                    Quantity::Vehicle(to_var.to_owned()),
                ));
            } else if from_inst == body_name {
                names.push((conn.to.clone(), Quantity::Vehicle(from_var)));
            }
        }
        let front_road = tires[0].2.clone();
        let rear_road = tires.get(1).map(|t| &t.2);
        let road = RoadInput::from_road_params(&front_road, rear_road)
            .map_err(|e| unsupported(tires.last().map_or("system", |t| t.0.as_str()), e.0))?;
        if let Some((name, _, r)) = tires.get(1)
            && r.seed != front_road.seed
        {
            return Err(unsupported(
                name,
                format!(
                    "seed = {} differs from {}'s {}: the cross-spectrum (5.35) assumes the rear wheel follows the front wheel's profile",
                    r.seed, tires[0].0, front_road.seed
                ),
            ));
        }
        let mut tires = tires.into_iter().map(|t| t.1);
        let mut sites = sites.into_iter();
        let vehicle = if pitch {
            let mut body = PitchPlaneParams::default();
            apply(study, b, run_set, |n, t| set_named(&mut body, n, t))?;
            Vehicle::PitchPlane {
                body,
                front: sites.next().expect("two axles"),
                rear: sites.next().expect("two axles"),
                tire_f: tires.next().expect("two axles"),
                tire_r: tires.next().expect("two axles"),
            }
        } else {
            let mut body = QuarterCarParams::default();
            apply(study, b, run_set, |n, t| set_named(&mut body, n, t))?;
            Vehicle::QuarterCar {
                body,
                damper: sites.next().expect("one axle"),
                tire: tires.next().expect("one axle"),
            }
        };
        for n in vehicle.output_names() {
            names.push((format!("{body_name}.{n}"), Quantity::Vehicle(n.to_owned())));
        }
        Ok(Linear {
            vehicle,
            road,
            front_road,
            names,
        })
    }

    /// The quantity the variable `name` (`instance.variable`) is.
    pub(super) fn quantity(&self, name: &str) -> Result<&Quantity, String> {
        self.names
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, q)| q)
            .ok_or_else(|| {
                let known: Vec<&str> = self.names.iter().map(|(n, _)| n.as_str()).collect();
                format!(
                    "{name} is not a quantity of the linear equivalent vehicle (one of {})",
                    known.join(", ")
                )
            })
    }
}

/// `(instance, variable)` of a connection with one source, factor 1 and offset 0.
fn plain(c: &ConnectionSpec) -> Result<(String, String), Error> {
    let what = || format!("connection to {}", c.to);
    let Sources::One(from) = &c.from else {
        return Err(unsupported(
            "system",
            format!("{}: a sum of sources is not represented", what()),
        ));
    };
    if c.factor != 1.0 || c.offset != 0.0 {
        return Err(unsupported(
            "system",
            format!(
                "{}: factor {} and offset {} are not represented",
                what(),
                c.factor,
                c.offset
            ),
        ));
    }
    let (i, v) = split_name(from)
        .ok_or_else(|| unsupported("system", format!("{}: bad source {from}", what())))?;
    Ok((i.to_owned(), v.to_owned()))
}

/// The component `inst`, which must be an instance of `fmu` (it feeds `to`).
fn index_of(study: &Study, inst: &str, fmu: &str, to: &str) -> Result<usize, Error> {
    let c =
        study.system.file.index(inst).ok_or_else(|| {
            unsupported("system", format!("{to} reads the unknown component {inst}"))
        })?;
    let id = &study.system.fmus[c].info.model_identifier;
    if id != fmu {
        return Err(unsupported(
            inst,
            format!("{id} drives {to}: the linearization expects a {fmu} there"),
        ));
    }
    Ok(c)
}

fn expect_var(inst: &str, var: &str, want: &str, to: &str) -> Result<(), Error> {
    if var != want {
        return Err(unsupported(
            inst,
            format!("{inst}.{var} drives {to}: expected {inst}.{want}"),
        ));
    }
    Ok(())
}

/// The input `to` must be connected plainly to `from`.
fn expect_source(study: &Study, to: &str, from: &str) -> Result<(), Error> {
    let conn = study.system.file.connections.iter().find(|c| c.to == to);
    let ok = match conn {
        Some(c) => {
            let (i, v) = plain(c)?;
            format!("{i}.{v}") == from
        }
        None => false,
    };
    if !ok {
        let inst = split_name(to).map_or(to, |(i, _)| i);
        return Err(unsupported(
            inst,
            format!("{to} must be connected to {from} (the axle it sits on)"),
        ));
    }
    Ok(())
}
