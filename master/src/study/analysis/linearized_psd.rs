//! `"type": "linearized_psd"`: response PSDs by the generalized discrete harmonic
//! linearization of section 5.4 (the thesis's own method for Figs. 5.15-5.22), computed
//! from the physics of the `suspension` crate ([`suspension::physics::linearization`])
//! on the SAME system file the time-domain [`psd`](super::psd) studies simulate.
//!
//! Nothing is simulated: each run maps the system's components to the physics parameter
//! structs ([`Vehicle::from_study`]), starting from the structs' `Default` (which are the
//! FMUs' start values: the `params!` blocks are the FMUs' parameter tables), then the
//! system file's `parameters`, then the run's `set` (the study's `set` and grid values), each
//! through the blocks' own setters looked up by name. A component the linearization cannot
//! represent (another FMU, a damper variant that is not the fixed orifice or the ideal
//! pressure-limited one, a tire that can lift off, a non-random road, a connection with a
//! factor) is an error naming it.
//!
//! The results CSV has the layout of the `psd` analysis (`<variable> rms <lo>-<hi> Hz`), then
//! the convergence of the iteration (5.29)-(5.31): `unconverged` (number of frequencies whose
//! coefficients did not converge) and `max_iterations`. The spectra go to
//! `<csv stem>_psd.csv` (`frequency`, then `<variable> @ <run>`), followed per run by the
//! columns `iterations` and `residual` (the final relative change of the coefficients
//! (5.31)) of every frequency. With `welch`, the frequencies are those of a time-domain
//! psd study's `_psd.csv` (the same bins, so both share one axis), its spectra of the same
//! runs are added as `<variable> welch` series, and the CSV gets the Welch RMS and the
//! relative error of the linearization per band.

use std::any::Any;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

use serde::Deserialize;
use suspension::params::{Kind as PKind, ParamBlock, Value as PValue};
use suspension::physics::bodies::{PitchPlaneParams, QuarterCarParams};
use suspension::physics::damper::DamperParams;
use suspension::physics::error::PhysicsError;
use suspension::physics::linearization::{
    DamperLaw, DamperSite, FrequencyGrid, LinearizationOptions, RoadInput, Vehicle, linearized_psd,
};
use suspension::physics::relief_damper::TunableDamperParams;
use suspension::physics::road::{RoadKind, RoadParams, band_variance};
use suspension::physics::tire::TireParams;

use super::{Analysis, SeriesFile, Sweep, invalid};
use crate::study::{RunResult, RunSpec, Study};
use crate::system::{ConnectionSpec, Sources, Value, split_name};
use crate::{Error, RunOptions};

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
enum Quantity {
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
    fn quantity(&self, name: &str) -> Result<&Quantity, String> {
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

/// `n` frequency bands of equal logarithmic width from `from` to `to` (Hz).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogBands {
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearizedPsd {
    /// Variables whose PSDs are computed: outputs of the body FMU (`body.xddot_s`), the
    /// element forces and travels connected to it (`damper_f.f` is the body's `f_s1`,
    /// `damper_f.z` its `z_1`, `tire_f.f` its `f_t1`), the road under a tire (`tire_f.x_r`).
    pub variables: Vec<String>,
    /// Frequency bands `[lo, hi]` (Hz) whose RMS values are the CSV columns
    /// `<variable> rms <lo>-<hi> Hz`.
    #[serde(default)]
    pub bands: Vec<[f64; 2]>,
    /// The discrete frequencies: default the bands of the front tire's random road (its
    /// `f_min`, `f_max`, `n_freq`: the sinusoids the `TireRoad` FMU sums).
    #[serde(default)]
    pub frequencies: Option<LogBands>,
    /// Options of the iteration by name (`psi`, `band_octaves`, `tol`, `max_iter`,
    /// `initial`, `initial_c`, `initial_k`; [`LinearizationOptions`]), over its defaults.
    #[serde(default)]
    pub options: BTreeMap<String, Value>,
    /// The `_psd.csv` of a time-domain `psd` study of the same system and grid (path
    /// relative to the study file): its spectra of the same runs are drawn beside the
    /// linearized ones and compared band by band.
    #[serde(default)]
    pub welch: Option<String>,
    /// Names of the series, set by [`Analysis::check`] (they depend on the damper sites).
    #[serde(skip)]
    series: OnceLock<Vec<String>>,
    /// The `welch` file, read by [`Analysis::check`].
    #[serde(skip)]
    welch_data: OnceLock<Welch>,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Welch({} frequencies, {} columns)",
            self.f.len(),
            self.columns.len()
        )
    }
}

/// The spectra of a time-domain psd study (`<csv stem>_psd.csv`).
struct Welch {
    f: Vec<f64>,
    columns: Vec<(String, Vec<f64>)>,
}

impl Welch {
    fn read(path: &Path) -> Result<Welch, String> {
        let mut r = csv::Reader::from_path(path).map_err(|e| {
            format!(
                "{}: {e} (run the time-domain psd study first)",
                path.display()
            )
        })?;
        let head: Vec<String> = r
            .headers()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .iter()
            .map(String::from)
            .collect();
        if head.first().map(String::as_str) != Some("frequency") {
            return Err(format!(
                "{}: not a psd series file (no frequency column)",
                path.display()
            ));
        }
        let mut cols = vec![Vec::new(); head.len()];
        for (i, row) in r.records().enumerate() {
            let row = row.map_err(|e| format!("{}: {e}", path.display()))?;
            for (k, cell) in row.iter().enumerate().take(head.len()) {
                let x = if cell.is_empty() {
                    f64::NAN
                } else {
                    cell.parse().map_err(|_| {
                        format!(
                            "{}: row {}: \"{cell}\" is not a number",
                            path.display(),
                            i + 2
                        )
                    })?
                };
                cols[k].push(x);
            }
        }
        let f = cols.remove(0);
        Ok(Welch {
            f,
            columns: head.into_iter().skip(1).zip(cols).collect(),
        })
    }

    fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, c)| c.as_slice())
    }
}

/// Linear interpolation of `(x, y)` (x increasing) at `at`; NaN outside.
fn interpolate(x: &[f64], y: &[f64], at: f64) -> f64 {
    let k = x.partition_point(|&v| v < at);
    if k == 0 {
        return if x.first() == Some(&at) {
            y[0]
        } else {
            f64::NAN
        };
    }
    if k == x.len() {
        return f64::NAN;
    }
    let s = (at - x[k - 1]) / (x[k] - x[k - 1]);
    y[k - 1] + s * (y[k] - y[k - 1])
}

impl LinearizedPsd {
    fn column_names(&self, what: &str) -> Vec<String> {
        self.variables
            .iter()
            .flat_map(|v| {
                self.bands
                    .iter()
                    .map(move |b| format!("{v} {what} {}-{} Hz", b[0], b[1]))
            })
            .collect()
    }

    fn options(&self) -> Result<LinearizationOptions, Error> {
        let mut o = LinearizationOptions::default();
        for (k, v) in &self.options {
            match set_named(&mut o, k, &v.text()) {
                Ok(true) => {}
                Ok(false) => {
                    let known: Vec<&str> = LinearizationOptions::params()
                        .iter()
                        .map(|m| m.name)
                        .collect();
                    return Err(invalid(format!(
                        "analysis.options.{k}: not an option (one of {})",
                        known.join(", ")
                    )));
                }
                Err(e) => return Err(invalid(format!("analysis.options: {e}"))),
            }
        }
        Ok(o)
    }

    /// The label of a run in the series files: `param=value, ...` of its grid values (as
    /// [`crate::study::StudyResult::label`] writes it).
    fn run_label(study: &Study, spec: &RunSpec) -> String {
        study
            .file
            .grid
            .iter()
            .zip(&spec.values)
            .map(|(a, v)| format!("{}={v}", a.parameter))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Analysis for LinearizedPsd {
    fn columns(&self) -> Vec<String> {
        let mut c = self.column_names("rms");
        if self.welch.is_some() {
            c.extend(self.column_names("welch rms"));
            c.extend(self.column_names("error"));
        }
        c.push("unconverged".into());
        c.push("max_iterations".into());
        c
    }

    fn recorded(&self) -> Vec<String> {
        Vec::new()
    }

    fn check(&self, study: &Study) -> Result<Option<Sweep>, Error> {
        if let Some(b) = self.bands.iter().find(|b| !(b[0] >= 0.0 && b[1] > b[0])) {
            return Err(invalid(format!(
                "analysis.bands: {b:?} is not 0 <= lo < hi"
            )));
        }
        if let Some(g) = &self.frequencies
            && !(g.from > 0.0 && g.to > g.from && g.n >= 1)
        {
            return Err(invalid(
                "analysis.frequencies: need 0 < from < to and n >= 1",
            ));
        }
        self.options()?;
        // The system with the study's fixed settings: names checked before anything runs.
        let base: Vec<(String, String)> = study
            .file
            .set
            .iter()
            .map(|(k, v)| (k.clone(), v.text()))
            .collect();
        let lin = Linear::from_study(study, &base)?;
        for v in &self.variables {
            lin.quantity(v)
                .map_err(|e| invalid(format!("analysis.variables: {e}")))?;
        }
        let mut series = self.variables.clone();
        if let Some(w) = &self.welch {
            // Read once: the study checks its analysis more than once.
            if self.welch_data.get().is_none() {
                let data = Welch::read(&study.base.join(w))
                    .map_err(|e| invalid(format!("analysis.welch: {e}")))?;
                let _ = self.welch_data.set(data);
            }
            series.extend(self.variables.iter().map(|v| format!("{v} welch")));
        }
        series.extend(["converged", "iterations", "error"].map(String::from));
        for (site, _) in lin.vehicle.sites() {
            series.extend(["Z", "c_eq", "k_eq"].map(|q| format!("{site} {q}")));
        }
        let _ = self.series.set(series);
        Ok(None)
    }

    fn run(
        &self,
        study: &Study,
        _: RunOptions,
        spec: &RunSpec,
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let lin = Linear::from_study(study, &spec.set)?;
        let fail = |e: PhysicsError| Error::new("study", "linearized_psd", e.0);
        let grid = match &self.frequencies {
            Some(g) => FrequencyGrid::log_bands(g.from, g.to, g.n),
            None => FrequencyGrid::of_random_road(&lin.front_road),
        }
        .map_err(fail)?;
        let res = linearized_psd(&lin.vehicle, &lin.road, &grid, &self.options()?).map_err(fail)?;
        let (nv, nb) = (self.variables.len(), self.bands.len());
        let mut cols = Vec::new();
        for (j, v) in self.variables.iter().enumerate() {
            let q = lin
                .quantity(v)
                .map_err(|e| Error::new("study", "linearized_psd", e))?;
            let (psd, rms): (Vec<f64>, Vec<f64>) = match q {
                Quantity::Vehicle(name) => {
                    let missing =
                        || Error::new("study", "linearized_psd", format!("no PSD of {name}"));
                    let psd = res.psd(name).ok_or_else(missing)?.to_vec();
                    let rms = self
                        .bands
                        .iter()
                        .map(|b| res.band_rms(name, b[0], b[1]).ok_or_else(missing))
                        .collect::<Result<_, _>>()?;
                    (psd, rms)
                }
                // The road's own spectrum, its band RMS in closed form (the bracket of (5.29)).
                Quantity::Road => {
                    let r = &lin.road;
                    let rms = self
                        .bands
                        .iter()
                        .map(|b| {
                            let (lo, hi) = (
                                b[0].max(lin.front_road.f_min),
                                b[1].min(lin.front_road.f_max),
                            );
                            if hi > lo {
                                band_variance(r.S_0, r.w_1, r.w_2, r.v, lo, hi).sqrt()
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    (res.road_psd.clone(), rms)
                }
            };
            out.numbers[j * nb..(j + 1) * nb].copy_from_slice(&rms);
            cols.push(psd);
        }
        if let Some(w) = self.welch_data.get() {
            let label = Self::run_label(study, spec);
            for (j, v) in self.variables.iter().enumerate() {
                let name = format!("{v} @ {label}");
                let p = w.column(&name).ok_or_else(|| {
                    Error::new(
                        "study",
                        "linearized_psd",
                        format!(
                            "{}: no column \"{name}\" (the welch study must have the same grid)",
                            self.welch.as_deref().unwrap_or("")
                        ),
                    )
                })?;
                cols.push(grid.f.iter().map(|&f| interpolate(&w.f, p, f)).collect());
                for (k, b) in self.bands.iter().enumerate() {
                    let welch = crate::spectrum::band_rms(&w.f, p, b[0], b[1]);
                    out.numbers[nv * nb + j * nb + k] = welch;
                    out.numbers[2 * nv * nb + j * nb + k] = out.numbers[j * nb + k] / welch - 1.0;
                }
            }
        }
        let n = out.numbers.len();
        out.numbers[n - 2] = res.converged.iter().filter(|c| !**c).count() as f64;
        out.numbers[n - 1] = res.iterations.iter().copied().max().unwrap_or(0) as f64;
        let unconverged = res.non_converged();
        if !unconverged.is_empty() {
            let shown: Vec<String> = unconverged
                .iter()
                .take(8)
                .map(|f| format!("{f:.3}"))
                .collect();
            eprintln!(
                "linearized_psd {}: the iteration (5.31) did not converge at {} of {} frequencies: {} Hz{}",
                Self::run_label(study, spec),
                unconverged.len(),
                grid.f.len(),
                shown.join(", "),
                if unconverged.len() > shown.len() {
                    ", ..."
                } else {
                    ""
                }
            );
        }
        cols.push(res.converged.iter().map(|&c| c as i32 as f64).collect());
        cols.push(res.iterations.iter().map(|&i| i as f64).collect());
        cols.push(res.error.clone());
        for s in &res.sites {
            cols.extend([s.Z.clone(), s.c_eq.clone(), s.k_eq.clone()]);
        }
        out.histories = Some((grid.f.clone(), cols));
        Ok(())
    }

    fn series(&self) -> Option<SeriesFile<'_>> {
        Some(SeriesFile {
            variables: self.series.get().unwrap_or(&self.variables),
            suffix: "psd",
            axis: "frequency",
        })
    }

    fn shardable(&self) -> Result<(), String> {
        Err("a linearized_psd study writes spectra, which shards do not carry: run it whole".into())
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}
