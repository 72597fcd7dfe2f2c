//! Stepping components with their input sources, and the one-FMU run of `cosim run`.
//!
//! A [`Simulation`] holds any number of [`Component`]s, an optional [`InputTable`] and a
//! [`Recorder`]. At every communication point `t` it gives each component its table
//! inputs at `t` (and, for FMUs that interpolate inputs, their slopes over the step via
//! `fmi2SetRealInputDerivatives`), records a row, and calls `fmi2DoStep(t, h)`. The
//! components are not coupled yet: connections, Jacobi / Gauss-Seidel ordering and output
//! extrapolation will be further input sources of the same loop. The loop allocates
//! nothing: value references and buffers are resolved in [`Simulation::new`].

use std::io::Write;
use std::path::PathBuf;

use crate::model::{Causality, Kind};
use crate::{Error, Fmu, InputTable, Recorder, Slave};

/// A slave and the table columns that drive its Real inputs.
pub struct Component {
    pub slave: Slave,
    vrs: Vec<u32>,
    cols: Vec<usize>,
    values: Vec<f64>,
    slopes: Vec<f64>,
    orders: Vec<i32>,
    interpolate: bool,
}

pub struct Simulation {
    pub components: Vec<Component>,
    pub inputs: Option<InputTable>,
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
        let single = slaves.len() == 1;
        let mut bound = vec![false; inputs.as_ref().map_or(0, |t| t.names.len())];
        let mut components = Vec::new();
        for slave in slaves {
            let (mut vrs, mut cols) = (Vec::new(), Vec::new());
            if let Some(table) = &inputs {
                let prefix = format!("{}.", slave.name());
                for (j, col) in table.names.iter().enumerate() {
                    let name = match col.strip_prefix(&prefix) {
                        Some(n) => n,
                        None if single => col.as_str(),
                        None => continue,
                    };
                    let var = slave.variable(name).map_err(|e| {
                        Error::new(
                            slave.name(),
                            "input table",
                            format!("column \"{col}\": {}", e.message),
                        )
                    })?;
                    if var.causality != Causality::Input || var.kind != Kind::Real {
                        return Err(Error::new(
                            slave.name(),
                            "input table",
                            format!("column \"{col}\": {name} is not a Real input"),
                        ));
                    }
                    vrs.push(var.vr);
                    cols.push(j);
                    bound[j] = true;
                }
            }
            if interpolate_inputs && !vrs.is_empty() && !slave.info.can_interpolate_inputs {
                return Err(Error::new(
                    slave.name(),
                    "input table",
                    "input derivatives requested but the FMU has canInterpolateInputs=false",
                ));
            }
            let n = vrs.len();
            components.push(Component {
                slave,
                vrs,
                cols,
                values: vec![0.0; n],
                slopes: vec![0.0; n],
                orders: vec![1; n],
                interpolate: interpolate_inputs,
            });
        }
        if let (Some(table), Some(j)) = (&inputs, bound.iter().position(|b| !b)) {
            let name = components.first().map_or("", |c| c.slave.name());
            return Err(Error::new(
                name,
                "input table",
                format!("column \"{}\" matches no component input", table.names[j]),
            ));
        }
        Ok(Simulation {
            components,
            inputs,
            recorder,
        })
    }

    /// Give every component its table inputs at `t`; with `h > 0` and interpolation, also
    /// their slopes over `[t, t + h]`.
    #[inline]
    fn apply_inputs(&mut self, t: f64, h: f64) -> Result<(), Error> {
        let Some(table) = &mut self.inputs else {
            return Ok(());
        };
        for c in &mut self.components {
            if c.vrs.is_empty() {
                continue;
            }
            let with_slopes = c.interpolate && h > 0.0;
            table.sample(
                t,
                h,
                &c.cols,
                &mut c.values,
                with_slopes.then_some(&mut c.slopes[..]),
            );
            c.slave.set_real(&c.vrs, &c.values).map_err(|e| e.at(t))?;
            if with_slopes {
                c.slave
                    .set_real_input_derivatives(&c.vrs, &c.orders, &c.slopes)
                    .map_err(|e| e.at(t))?;
            }
        }
        Ok(())
    }

    /// `fmi2SetupExperiment`, initialization mode with the inputs at `t0`, exit.
    pub fn initialize(
        &mut self,
        tolerance: Option<f64>,
        t0: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        for c in &mut self.components {
            c.slave
                .setup_experiment(tolerance, t0, stop)
                .map_err(|e| e.at(t0))?;
            c.slave.enter_initialization_mode().map_err(|e| e.at(t0))?;
        }
        self.apply_inputs(t0, 0.0)?;
        for c in &mut self.components {
            c.slave.exit_initialization_mode().map_err(|e| e.at(t0))?;
        }
        Ok(())
    }

    /// One communication step from `t` to `t + h`: inputs, a row if `record`, `fmi2DoStep`.
    #[inline]
    pub fn advance(&mut self, t: f64, h: f64, record: bool) -> Result<(), Error> {
        self.apply_inputs(t, h)?;
        if record {
            self.recorder
                .record(t, self.components.iter().map(|c| &c.slave))?;
        }
        for c in &mut self.components {
            c.slave.do_step(t, h).map_err(|e| e.at(t))?;
        }
        Ok(())
    }

    /// Step from `t0` to `stop` with steps `h` (the last one shortened to end at `stop`),
    /// recording every `every`-th communication point and the final one. Times are
    /// `t0 + i h`, so they do not drift.
    pub fn run(&mut self, t0: f64, stop: f64, h: f64, every: usize) -> Result<(), Error> {
        let n = ((stop - t0) / h - 1e-9).ceil().max(1.0) as usize;
        self.recorder.reserve(n / every.max(1) + 2);
        for i in 0..n {
            let t = t0 + i as f64 * h;
            let h_i = if i + 1 == n { stop - t } else { h };
            self.advance(t, h_i, i % every.max(1) == 0)?;
        }
        self.apply_inputs(stop, 0.0)?;
        self.recorder
            .record(stop, self.components.iter().map(|c| &c.slave))
    }

    /// `fmi2Terminate` every component.
    pub fn terminate(&mut self) -> Result<(), Error> {
        for c in &mut self.components {
            c.slave.terminate()?;
        }
        Ok(())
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

/// Run one FMU as `cfg` says and write the recorded CSV to `out`. On failure the rows
/// recorded up to it are still written (only the header if it failed before the first row)
/// and the error names the component, the time and carries its FMU log.
pub fn run_single(cfg: &RunConfig, out: &mut impl Write) -> Result<usize, Error> {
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
        Some(dt) => {
            let k = (dt / h).round();
            if !(k >= 1.0 && (k * h - dt).abs() <= 1e-9 * dt) {
                return Err(usage(format!(
                    "interval = {dt}: must be a positive multiple of the step {h}"
                )));
            }
            k as usize
        }
    };
    let table = cfg
        .input
        .as_ref()
        .map(InputTable::read)
        .transpose()
        .map_err(|e| Error::new(&name, "input table", e))?;
    let record = match &cfg.record {
        Some(r) => r.clone(),
        None => info.outputs().map(|v| v.name.clone()).collect(),
    };
    let slave = fmu.instantiate(&name, cfg.logging)?;
    let mut sim = Simulation::new(vec![slave], table, cfg.interpolate_inputs, vec![record])?;
    let result = (|| {
        for (var, value) in &cfg.set {
            sim.components[0]
                .slave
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
    result.and(written).map(|()| sim.recorder.rows())
}
