//! Stepping FMUs with an input table, on the stepping engine ([`crate::engine`]), and the
//! one-FMU run of `cosim run`.
//!
//! A [`Simulation`] holds any number of components that do not feed each other, an
//! optional [`InputTable`] and a [`Recorder`]. At every communication point `t` each
//! component gets its table inputs at `t` (and, for FMUs that interpolate inputs, their
//! slopes over the step via `fmi2SetRealInputDerivatives`), a row is recorded, and every
//! component does `fmi2DoStep(t, h)`. Coupled components are a [`crate::System`], run by
//! the same engine.

use std::io::Write;
use std::path::PathBuf;

use crate::engine::{Clock, Engine, Settings, points_per_interval};
use crate::{Ended, Error, Fmu, InputTable, Recorder, Slave};

pub struct Simulation {
    engine: Engine,
    pub recorder: Recorder,
}

impl Simulation {
    /// `record[k]`: the variables of `slaves[k]` to record. Each table column must name a
    /// Real input, as `<name>` (with one component) or `<instance>.<name>`. With
    /// `interpolate_inputs`, components whose FMU can interpolate inputs also get the
    /// input slopes (an FMU that cannot is an error).
    pub fn new(
        slaves: Vec<Slave>,
        inputs: Option<InputTable>,
        interpolate_inputs: bool,
        record: Vec<Vec<String>>,
    ) -> Result<Simulation, Error> {
        let pairs: Vec<(&Slave, Vec<String>)> = slaves.iter().zip(record).collect();
        let recorder = Recorder::new(&pairs)?;
        let n = slaves.len();
        let nodes = slaves.into_iter().map(|s| (s, 1, false)).collect();
        let mut engine = Engine::new(nodes, Settings::uncoupled(n));
        if let Some(table) = inputs {
            engine.set_table(table, interpolate_inputs)?;
        }
        engine.finish(0.0);
        Ok(Simulation { engine, recorder })
    }

    /// Component `k`.
    pub fn slave_mut(&mut self, k: usize) -> &mut Slave {
        self.engine.slave_mut(k)
    }

    /// `fmi2SetupExperiment`, initialization mode with the inputs at `t0`, exit.
    pub fn initialize(
        &mut self,
        tolerance: Option<f64>,
        t0: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        self.engine.initialize(tolerance, t0, stop)
    }

    /// One communication step from `t` to `t + h`: inputs, a row if `record`, `fmi2DoStep`.
    /// A component that asks to end the simulation does not make it fail: see
    /// [`Simulation::ended`] after each step.
    #[inline]
    pub fn advance(&mut self, t: f64, h: f64, record: bool) -> Result<(), Error> {
        let rec = record.then_some(&mut self.recorder);
        self.engine.advance(0, &Clock::open(t, h), rec)
    }

    /// Step from `t0` to `stop` with steps `h` (the last one shortened to end at `stop`),
    /// recording every `every`-th communication point and the final one. Times are
    /// `t0 + i h`, so they do not drift.
    pub fn run(&mut self, t0: f64, stop: f64, h: f64, every: usize) -> Result<(), Error> {
        self.engine
            .run(&mut self.recorder, Clock::new(t0, stop, h), every, false)
    }

    /// The component that ended the run by asking to terminate, and when.
    pub fn ended(&self) -> Option<&Ended> {
        self.engine.ended()
    }

    /// `fmi2Terminate` every component.
    pub fn terminate(&mut self) -> Result<(), Error> {
        self.engine.terminate()
    }
}

/// What `cosim run` does, for one FMU.
#[derive(Debug, Clone, Default)]
pub struct RunConfig {
    pub fmu: PathBuf,
    /// Instance name (default: the model identifier).
    pub instance: Option<String>,
    /// `(variable, value text)`, set before initialization.
    pub set: Vec<(String, String)>,
    /// Defaults: the FMU's DefaultExperiment, else 0, start + 1, (stop - start) / 500.
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub tolerance: Option<f64>,
    pub input: Option<PathBuf>,
    pub interpolate_inputs: bool,
    /// Variables to record (default: every output).
    pub record: Option<Vec<String>>,
    /// Recording interval, a multiple of the step (default: every step).
    pub interval: Option<f64>,
    /// `loggingOn` at instantiation.
    pub logging: bool,
}

/// How a successful [`run_single`] went.
#[derive(Debug, Clone, PartialEq)]
pub struct Finished {
    /// Rows written.
    pub rows: usize,
    /// Set when the FMU ended the run before the stop time by asking to terminate.
    pub ended: Option<Ended>,
}

/// Run one FMU as `cfg` says and write the recorded CSV to `out`. On failure the rows
/// recorded up to it are still written (only the header if it failed before the first row)
/// and the error names the component, the time and carries its FMU log. An FMU that asks
/// to end the simulation ends the run normally, with its last row at its last successful
/// time ([`Finished::ended`]).
pub fn run_single(cfg: &RunConfig, out: &mut impl Write) -> Result<Finished, Error> {
    let fmu = Fmu::open(&cfg.fmu)?;
    let info = fmu.info.clone();
    let name = cfg
        .instance
        .clone()
        .unwrap_or_else(|| info.model_identifier.clone());
    let usage = |m: String| Error::new(&name, "run", m);
    let (de_start, de_stop, de_tol, de_step) = info.default_experiment;
    let t0 = cfg.start.or(de_start).unwrap_or(0.0);
    let stop = cfg.stop.or(de_stop).unwrap_or(t0 + 1.0);
    let h = cfg.step.or(de_step).unwrap_or((stop - t0) / 500.0);
    let tolerance = cfg.tolerance.or(de_tol);
    if !(t0.is_finite() && stop.is_finite() && stop > t0) {
        return Err(usage(format!(
            "start = {t0}, stop = {stop}: need finite start < stop"
        )));
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(usage(format!("step = {h}: must be positive")));
    }
    let every = match cfg.interval {
        None => 1,
        Some(dt) => points_per_interval(dt, h).map_err(usage)?,
    };
    let table = cfg
        .input
        .as_ref()
        .map(InputTable::read)
        .transpose()
        .map_err(|e| Error::new(&name, "input table", e))?;
    let record = match &cfg.record {
        Some(r) => r.clone(),
        None => info.recordable_outputs().map(|v| v.name.clone()).collect(),
    };
    let slave = fmu.instantiate(&name, cfg.logging)?;
    let mut sim = Simulation::new(vec![slave], table, cfg.interpolate_inputs, vec![record])?;
    let result = (|| {
        for (var, value) in &cfg.set {
            sim.slave_mut(0)
                .set_by_name(var, value)
                .map_err(|e| e.at(t0))?;
        }
        sim.initialize(tolerance, t0, Some(stop))?;
        sim.run(t0, stop, h, every)?;
        sim.terminate()
    })();
    let written = sim
        .recorder
        .write_csv(out)
        .map_err(|e| Error::new(&name, "write CSV", e.to_string()));
    result.and(written).map(|()| Finished {
        rows: sim.recorder.rows(),
        ended: sim.recorder.ended.clone(),
    })
}
