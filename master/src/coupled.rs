//! Running a [`System`]: coupled co-simulation of several FMUs on the stepping engine
//! ([`crate::engine`], which says how a step goes).
//!
//! Every run instantiates its own slaves (or takes them from an [`InstancePool`]), so one
//! `System` serves many runs (studies).
//!
//! Recording happens at communication points before the step from them; the inputs
//! recorded are the values the component was last given.

use std::sync::{Arc, Mutex};

pub use crate::engine::Stats;
use crate::engine::{Clock, Engine, Settings, points_per_interval};
use crate::model::Kind;
use crate::recorder::Folds;
use crate::system::{Algorithm, split_name};
use crate::{Error, Recorder, Slave, System};

/// Instances of a system's components kept between runs (one set per concurrent run), so
/// that a study instantiates each FMU once per thread instead of once per run: after a run
/// every instance is put back through `fmi2Reset` (which the FMI 2.0 standard defines as
/// the state after `fmi2Instantiate`), its captured log cleared, and the next run sets its
/// parameters again. A set whose reset fails (e.g. an instance in the fatal state) is
/// dropped and the next run instantiates afresh. `tests/study.rs` checks that a study on
/// reused instances is bit-identical to one with fresh instances.
#[derive(Default)]
pub struct InstancePool {
    sets: Mutex<Vec<Vec<Slave>>>,
}

impl InstancePool {
    fn take(&self) -> Option<Vec<Slave>> {
        self.sets.lock().ok()?.pop()
    }

    fn put_back(&self, mut slaves: Vec<Slave>) {
        for s in &mut slaves {
            if s.reset().is_err() {
                return;
            }
            s.clear_log();
        }
        if let Ok(mut sets) = self.sets.lock() {
            sets.push(slaves);
        }
    }
}

/// What may change from one run of a system to the next.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// `("inst.var", value text)`: start values set after the file's parameters.
    pub set: Vec<(String, String)>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    /// `loggingOn` at instantiation.
    pub logging: bool,
    /// `instance.variable` names to record instead of the file's `recording.variables`.
    pub record: Option<Vec<String>>,
    /// Record every `k`-th communication point instead of the file's interval/decimation.
    pub decimation: Option<usize>,
    /// Pass no input derivatives (`fmi2SetRealInputDerivatives`), also to FMUs that could
    /// take them: every input is held over the step, as for an FMI 3.0 FMU (with
    /// extrapolation 1, at the line's mean over the step).
    pub hold_inputs: bool,
    /// Reduce as the rows are recorded and store only some columns
    /// ([`Recorder::fold`]); `None` stores every row.
    pub fold: Option<Arc<Folds>>,
}

impl System {
    /// Run once with fresh instances. The recorder (if it could be made) holds every row
    /// recorded, also when the run failed: write it whatever the result.
    pub fn run(&self, opts: &RunOptions) -> (Option<Recorder>, Result<Stats, Error>) {
        self.run_pooled(opts, None)
    }

    /// [`System::run`], taking the instances from `pool` (and returning them to it, reset)
    /// when given. The pool must only ever serve this system.
    pub fn run_pooled(
        &self,
        opts: &RunOptions,
        pool: Option<&InstancePool>,
    ) -> (Option<Recorder>, Result<Stats, Error>) {
        let reused = pool.and_then(InstancePool::take);
        let mut engine = match self.engine(opts, reused) {
            Ok(e) => e,
            Err(e) => return (None, Err(e)),
        };
        let record = |e: &Engine| -> Result<Recorder, Error> {
            let names = match opts
                .record
                .as_ref()
                .or(self.file.recording.variables.as_ref())
            {
                Some(v) => v.clone(),
                None => self
                    .file
                    .components
                    .iter()
                    .zip(&self.fmus)
                    .flat_map(|(c, f)| {
                        f.info
                            .recordable_outputs()
                            .map(move |v| format!("{}.{}", c.name, v.name))
                    })
                    .collect(),
            };
            let mut per: Vec<Vec<String>> = vec![Vec::new(); self.fmus.len()];
            for n in &names {
                let bad = |m: &str| Error::new("system", "record", format!("{n}: {m}"));
                let (inst, var) = split_name(n).ok_or_else(|| bad("expected inst.var"))?;
                let c = self
                    .file
                    .index(inst)
                    .ok_or_else(|| bad("unknown component"))?;
                per[c].push(var.to_owned());
            }
            let pairs: Vec<(&Slave, Vec<String>)> = e.slaves().zip(per).collect();
            let mut rec = Recorder::new(&pairs)?;
            if let Some(f) = &opts.fold {
                rec.fold(f);
            }
            Ok(rec)
        };
        let mut recorder = match record(&engine) {
            Ok(r) => r,
            Err(e) => return (None, Err(e)),
        };
        let result = self.simulate(&mut engine, &mut recorder, opts);
        let stats = engine.stats.clone();
        if let Some(pool) = pool {
            pool.put_back(engine.into_slaves());
        }
        (Some(recorder), result.map(|()| stats))
    }

    /// The engine of one run, on `reused` instances (one per component, in order, in the
    /// state after `fmi2Instantiate`) or fresh ones.
    fn engine(&self, opts: &RunOptions, reused: Option<Vec<Slave>>) -> Result<Engine, Error> {
        let exp = &self.file.experiment;
        let mut sets: Vec<Vec<(String, String)>> = self
            .file
            .components
            .iter()
            .map(|c| {
                c.parameters
                    .iter()
                    .map(|(k, v)| (k.clone(), v.text()))
                    .collect()
            })
            .collect();
        for (name, value) in &opts.set {
            let bad = |m: String| Error::new("system", "--set", format!("{name}: {m}"));
            let (inst, var) = split_name(name).ok_or_else(|| bad("expected inst.var".into()))?;
            let c = self
                .file
                .index(inst)
                .ok_or_else(|| bad(format!("unknown component \"{inst}\"")))?;
            if self.fmus[c].info.variable(var).is_none() {
                return Err(bad(format!("{inst} has no variable named \"{var}\"")));
            }
            sets[c].push((var.to_owned(), value.clone()));
        }
        let order1 = exp.extrapolation == 1;
        let mut nodes = Vec::new();
        let mut reused = reused
            .filter(|s| s.len() == self.fmus.len())
            .map(Vec::into_iter);
        for ((c, fmu), set) in self.file.components.iter().zip(&self.fmus).zip(sets) {
            let mut slave = match reused.as_mut().and_then(Iterator::next) {
                Some(s) => s,
                None => fmu.instantiate(&c.name, opts.logging)?,
            };
            for (k, v) in &set {
                slave.set_by_name(k, v).map_err(|e| e.at(exp.start))?;
            }
            let interpolate = order1 && fmu.info.can_interpolate_inputs && !opts.hold_inputs;
            nodes.push((slave, c.step_multiple as usize, interpolate));
        }
        let n = nodes.len();
        let mut engine = Engine::new(
            nodes,
            Settings {
                algorithm: exp.algorithm,
                order: match exp.algorithm {
                    Algorithm::Jacobi => (0..n).collect(),
                    Algorithm::GaussSeidel => self.order.clone(),
                },
                order1,
                coupling: exp.coupling.clone(),
                loops: exp.algebraic_loops.clone(),
                loop_connections: self.loop_links.clone(),
            },
        );
        let vr = |p: crate::system::Port| self.fmus[p.component].info.variables[p.variable].vr;
        for (conn, l) in self.links.iter().enumerate() {
            let (d, to_vr) = (l.to.component, vr(l.to));
            let src = (l.from[0].component, vr(l.from[0]));
            match l.kind {
                Kind::Real => {
                    let sources: Vec<(usize, u32)> =
                        l.from.iter().map(|&p| (p.component, vr(p))).collect();
                    let to = &self.file.connections[conn].to;
                    engine.link_real(conn, to, d, to_vr, &sources, l.factor, l.offset);
                }
                Kind::Boolean => engine.link_discrete(true, d, to_vr, src, 1.0, 0.0),
                Kind::String | Kind::Binary => {
                    let var =
                        |p: crate::system::Port| &self.fmus[p.component].info.variables[p.variable];
                    engine.link_text(d, var(l.to), src.0, var(l.from[0]));
                }
                _ => engine.link_discrete(false, d, to_vr, src, l.factor, l.offset),
            }
        }
        engine.finish(exp.start);
        Ok(engine)
    }

    fn simulate(&self, e: &mut Engine, rec: &mut Recorder, opts: &RunOptions) -> Result<(), Error> {
        let exp = &self.file.experiment;
        let t0 = exp.start;
        let stop = opts.stop.unwrap_or(exp.stop);
        let h = opts.step.unwrap_or(exp.step);
        if !(stop.is_finite() && stop > t0) {
            return Err(Error::new(
                "system",
                "--stop",
                format!("{stop}: must exceed start {t0}"),
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::new(
                "system",
                "--step",
                format!("{h}: must be positive"),
            ));
        }
        let r = &self.file.recording;
        let every = match (opts.decimation, r.interval, r.decimation) {
            (Some(k), _, _) => k.max(1),
            (None, Some(dt), _) => {
                points_per_interval(dt, h).map_err(|m| Error::new("system", "recording", m))?
            }
            (None, None, Some(k)) => k as usize,
            (None, None, None) => 1,
        };
        let fast = !e.changes_outputs_between_steps() && e.bind_recorder(rec);
        e.initialize(exp.tolerance, t0, Some(stop))?;
        e.run(rec, Clock::new(t0, stop, h), every, fast)?;
        e.terminate().map_err(|x| x.at(stop))
    }
}
