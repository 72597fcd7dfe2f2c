//! Running a [`System`]: coupled co-simulation of several FMUs.
//!
//! Every run instantiates its own slaves, so one `System` serves many runs (studies).
//! Per communication step `[t, t + h]` (base step `h`; a component with step multiple
//! `m` steps `[t, t + m h]` at every `m`-th point):
//! - **Jacobi**: all active components get their inputs from the outputs known at `t`,
//!   then all step.
//! - **Gauss-Seidel**: components step one after another in the system's order; a
//!   component whose source has already stepped uses the source's new outputs.
//! - **Extrapolation order 0** holds each source output constant over the step (the
//!   newest value known). **Order 1** extends the line through the source's last two
//!   communication points (so it interpolates a source that has already stepped): an FMU
//!   with `canInterpolateInputs` gets the value at `t` and the slope through
//!   `fmi2SetRealInputDerivatives`; any other gets the line's mean over the step, the
//!   value at `t + H/2`, as a constant (second order for the integral of the input).
//! - **Algebraic loops** (inputs on a cycle of direct feedthrough) are solved at each
//!   communication point, after the steps, by relaxed fixed-point iteration or Newton's
//!   method with a forward-difference Jacobian; failure to converge within the iteration
//!   limit stops the run with an error naming the loop.
//!
//! Recording happens at communication points before the step from them; the inputs
//! recorded are the values the component was last given.

use std::sync::Mutex;

use crate::model::{Causality, Kind};
use crate::system::{Algorithm, LoopMethod, split_name};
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
}

/// How the run went besides the recorded rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    pub steps: usize,
    /// Total algebraic-loop iterations and the largest number at one point.
    pub loop_iterations: usize,
    pub max_loop_iterations: usize,
    /// Total repeated steps of iterative coupling.
    pub coupling_iterations: usize,
}

struct RLink {
    /// Index of the connection in the system file.
    conn: usize,
    dst: usize,
    slot: usize,
    terms: Vec<(usize, usize)>,
    factor: f64,
    offset: f64,
}

struct DLink {
    dst: usize,
    slot: usize,
    boolean: bool,
    src: (usize, usize),
}

#[derive(Default)]
struct Buffers {
    y_vrs: Vec<u32>,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    /// Outputs of the previous coupling iteration.
    y_iter: Vec<f64>,
    u_vrs: Vec<u32>,
    u: Vec<f64>,
    du: Vec<f64>,
    orders: Vec<i32>,
    yi_vrs: Vec<u32>,
    yi: Vec<i32>,
    yb_vrs: Vec<u32>,
    yb: Vec<i32>,
    ui_vrs: Vec<u32>,
    ui: Vec<i32>,
    ub_vrs: Vec<u32>,
    ub: Vec<bool>,
}

struct Node {
    slave: Slave,
    /// Slots in `b.y` of the recorded variables, when they are read with the linked
    /// outputs (see [`Engine::bind_recorder`]).
    rec_slots: Vec<usize>,
    mult: usize,
    interpolate: bool,
    /// Time of `b.y` and the step from `b.y_prev` to it (0: no slope yet).
    t_y: f64,
    h_y: f64,
    b: Buffers,
}

fn push_slot(vrs: &mut Vec<u32>, vr: u32) -> usize {
    vrs.iter().position(|&v| v == vr).unwrap_or_else(|| {
        vrs.push(vr);
        vrs.len() - 1
    })
}

struct Engine<'a> {
    sys: &'a System,
    nodes: Vec<Node>,
    rlinks: Vec<RLink>,
    dlinks: Vec<DLink>,
    /// Per node, its rlinks (indices).
    inputs_of: Vec<Vec<usize>>,
    order1: bool,
    stats: Stats,
    states: Vec<Option<crate::FmuState>>,
}

impl Engine<'_> {
    /// Repeat the Jacobi step `[t, t + h]` from the saved states, with the inputs
    /// interpolated between the sources' outputs at `t` and `t + h`, until the linked
    /// outputs agree with those of the previous iteration.
    fn iterate_step(
        &mut self,
        t: f64,
        h: f64,
        spec: &crate::system::CouplingSpec,
    ) -> Result<(), Error> {
        let order1 = std::mem::replace(&mut self.order1, true);
        let mut change = f64::INFINITY;
        for _ in 0..spec.max_iterations {
            for n in &mut self.nodes {
                n.b.y_iter.clone_from(&n.b.y);
            }
            for d in 0..self.nodes.len() {
                let s = self.states[d].expect("saved");
                self.nodes[d].slave.set_state(s)?;
                self.set_inputs(d, t, h)?;
            }
            for d in 0..self.nodes.len() {
                self.nodes[d].slave.do_step(t, h)?;
                self.read_outputs(d, None)?;
            }
            self.stats.coupling_iterations += 1;
            change = self
                .nodes
                .iter()
                .flat_map(|n| n.b.y.iter().zip(&n.b.y_iter))
                .map(|(a, b)| (a - b).abs() / (1.0 + a.abs()))
                .fold(0.0, f64::max);
            if change <= spec.tolerance {
                self.order1 = order1;
                return Ok(());
            }
        }
        self.order1 = order1;
        Err(Error::new(
            "system",
            "iterative coupling",
            format!(
                "no convergence after {} iterations (largest relative change {change:e}, \
                 tolerance {:e})",
                spec.max_iterations, spec.tolerance
            ),
        )
        .at(t))
    }
}

impl Engine<'_> {
    /// Read the recorded variables with the linked outputs (one `fmi2GetReal` per component
    /// after each of its steps, instead of a second call per recorded row), when every
    /// recorded variable is Real. Valid while nothing changes a component's outputs between
    /// the end of its step and the next row: no algebraic loop is solved after the steps
    /// and no step is iterated (the caller checks). Returns whether it could.
    fn bind_recorder(&mut self, rec: &Recorder) -> bool {
        let vrs: Option<Vec<Vec<u32>>> = (0..self.nodes.len())
            .map(|k| rec.real_only_vrs(k).map(<[u32]>::to_vec))
            .collect();
        let Some(vrs) = vrs else {
            return false;
        };
        for (n, vrs) in self.nodes.iter_mut().zip(vrs) {
            n.rec_slots = vrs
                .iter()
                .map(|&vr| push_slot(&mut n.b.y_vrs, vr))
                .collect();
            let m = n.b.y_vrs.len();
            for y in [&mut n.b.y, &mut n.b.y_prev, &mut n.b.y_iter] {
                y.resize(m, 0.0);
            }
        }
        true
    }

    /// A row of `rec` at `t`: from the outputs read after the steps (`fast`), or read now.
    #[inline]
    fn record(&self, rec: &mut Recorder, t: f64, fast: bool) -> Result<(), Error> {
        if fast {
            rec.record_with(t, |k, i| {
                let n = &self.nodes[k];
                n.b.y[n.rec_slots[i]]
            });
            Ok(())
        } else {
            rec.record(t, self.nodes.iter().map(|n| &n.slave))
        }
    }

    #[inline]
    fn source(&self, (s, j): (usize, usize), tau: f64) -> (f64, f64) {
        let n = &self.nodes[s];
        if self.order1 && n.h_y > 0.0 {
            let slope = (n.b.y[j] - n.b.y_prev[j]) / n.h_y;
            (n.b.y[j] + slope * (tau - n.t_y), slope)
        } else {
            (n.b.y[j], 0.0)
        }
    }

    /// Set the inputs of node `d` for the step `[t, t + h]` (`h = 0`: values only).
    #[inline]
    fn set_inputs(&mut self, d: usize, t: f64, h: f64) -> Result<(), Error> {
        // Written into the node's buffers link by link (the sources are other nodes, read
        // between the writes), without moving the buffers out and back.
        for &k in &self.inputs_of[d] {
            let l = &self.rlinks[k];
            let (mut v, mut s) = (0.0, 0.0);
            for &term in &l.terms {
                let (a, b) = self.source(term, t);
                v += a;
                s += b;
            }
            let b = &mut self.nodes[d].b;
            b.u[l.slot] = l.factor * v + l.offset;
            b.du[l.slot] = l.factor * s;
        }
        let n = &mut self.nodes[d];
        let b = &mut n.b;
        if b.u.is_empty() {
        } else if n.interpolate && h > 0.0 {
            n.slave.set_real(&b.u_vrs, &b.u)?;
            n.slave
                .set_real_input_derivatives(&b.u_vrs, &b.orders, &b.du)?;
        } else if self.order1 && h > 0.0 {
            for (x, d) in b.u.iter_mut().zip(&b.du) {
                *x += 0.5 * h * d;
            }
            n.slave.set_real(&b.u_vrs, &b.u)?;
        } else {
            n.slave.set_real(&b.u_vrs, &b.u)?;
        }
        if !self.dlinks.is_empty() {
            self.set_discrete(d)?;
        }
        Ok(())
    }

    fn set_discrete(&mut self, d: usize) -> Result<(), Error> {
        for l in self.dlinks.iter().filter(|l| l.dst == d) {
            let src = &self.nodes[l.src.0].b;
            let (x, dst) = if l.boolean {
                (src.yb[l.src.1], &mut self.nodes[d].b)
            } else {
                (src.yi[l.src.1], &mut self.nodes[d].b)
            };
            if l.boolean {
                dst.ub[l.slot] = x != 0;
            } else {
                dst.ui[l.slot] = x;
            }
        }
        let n = &mut self.nodes[d];
        if !n.b.ui_vrs.is_empty() {
            n.slave.set_integer(&n.b.ui_vrs, &n.b.ui)?;
        }
        if !n.b.ub_vrs.is_empty() {
            n.slave.set_boolean(&n.b.ub_vrs, &n.b.ub)?;
        }
        Ok(())
    }

    /// Read the linked outputs of node `d`; with `shift`, as a new communication point
    /// at `t` reached by a step `h`.
    #[inline]
    fn read_outputs(&mut self, d: usize, shift: Option<(f64, f64)>) -> Result<(), Error> {
        let n = &mut self.nodes[d];
        if let Some((t, h)) = shift {
            std::mem::swap(&mut n.b.y, &mut n.b.y_prev);
            n.t_y = t;
            n.h_y = h;
        }
        if !n.b.y_vrs.is_empty() {
            n.slave.get_real(&n.b.y_vrs, &mut n.b.y)?;
        }
        if !n.b.yi_vrs.is_empty() {
            n.slave.get_integer(&n.b.yi_vrs, &mut n.b.yi)?;
        }
        if !n.b.yb_vrs.is_empty() {
            n.slave.get_boolean(&n.b.yb_vrs, &mut n.b.yb)?;
        }
        Ok(())
    }

    /// The loop links' values from the current outputs (order 0): `g(x)`.
    fn loop_targets(&mut self, links: &[usize], x: &[f64], g: &mut [f64]) -> Result<(), Error> {
        for (&k, &v) in links.iter().zip(x) {
            let l = &self.rlinks[k];
            let n = &mut self.nodes[l.dst];
            n.b.u[l.slot] = v;
            n.slave.set_real(&n.b.u_vrs[l.slot..=l.slot], &[v])?;
        }
        for d in 0..self.nodes.len() {
            if links
                .iter()
                .any(|&k| self.rlinks[k].terms.iter().any(|t| t.0 == d))
            {
                self.read_outputs(d, None)?;
            }
        }
        for (gi, &k) in g.iter_mut().zip(links) {
            let l = &self.rlinks[k];
            let s: f64 = l.terms.iter().map(|&(s, j)| self.nodes[s].b.y[j]).sum();
            *gi = l.factor * s + l.offset;
        }
        Ok(())
    }

    /// Solve the algebraic loops at time `t`.
    fn solve_loops(&mut self, t: f64, links: &[usize]) -> Result<(), Error> {
        let spec = &self.sys.file.experiment.algebraic_loops;
        let n = links.len();
        let mut x: Vec<f64> = links
            .iter()
            .map(|&k| self.nodes[self.rlinks[k].dst].b.u[self.rlinks[k].slot])
            .collect();
        let (mut g, mut gp) = (vec![0.0; n], vec![0.0; n]);
        let mut jac = vec![0.0; n * n];
        let mut worst = f64::INFINITY;
        for it in 1..=spec.max_iterations as usize {
            self.loop_targets(links, &x, &mut g)?;
            let r: Vec<f64> = g.iter().zip(&x).map(|(g, x)| g - x).collect();
            worst = r
                .iter()
                .zip(&x)
                .map(|(r, x)| r.abs() / (1.0 + x.abs()))
                .fold(0.0, f64::max);
            if !worst.is_finite() {
                break;
            }
            if worst <= spec.tolerance {
                self.stats.loop_iterations += it;
                self.stats.max_loop_iterations = self.stats.max_loop_iterations.max(it);
                return Ok(());
            }
            match spec.method {
                LoopMethod::Newton => {
                    // J = I - dg/dx by forward differences; solve J dx = r.
                    for j in 0..n {
                        let dx = 1e-7 * (1.0 + x[j].abs());
                        let mut xp = x.clone();
                        xp[j] += dx;
                        self.loop_targets(links, &xp, &mut gp)?;
                        for i in 0..n {
                            jac[i * n + j] = (i == j) as i32 as f64 - (gp[i] - g[i]) / dx;
                        }
                    }
                    let step = solve_dense(&jac, r.clone(), n)
                        .ok_or_else(|| self.loop_error(t, links, "singular Jacobian".into()))?;
                    x.iter_mut().zip(step).for_each(|(x, s)| *x += s);
                }
                _ => {
                    let w = spec.relaxation;
                    x.iter_mut().zip(&r).for_each(|(x, r)| *x += w * r);
                }
            }
        }
        Err(self.loop_error(
            t,
            links,
            format!(
                "no convergence after {} iterations (largest relative residual {worst:e}, \
                 tolerance {:e})",
                spec.max_iterations, spec.tolerance
            ),
        ))
    }

    fn loop_error(&self, t: f64, links: &[usize], msg: String) -> Error {
        let names: Vec<String> = links
            .iter()
            .map(|&k| self.sys.file.connections[self.rlinks[k].conn].to.clone())
            .collect();
        Error::new(
            "system",
            "algebraic loop",
            format!("inputs {}: {msg}", names.join(", ")),
        )
        .at(t)
    }
}

/// `a x = b` for the row-major `n x n` matrix `a` by nalgebra's LU with partial pivoting;
/// `None` if singular.
fn solve_dense(a: &[f64], b: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    let lu = nalgebra::DMatrix::from_row_slice(n, n, a).lu();
    lu.solve(&nalgebra::DVector::from_vec(b))
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .map(|x| x.data.into())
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
                            .outputs()
                            .map(move |v| format!("{}.{}", c.name, v.name))
                    })
                    .collect(),
            };
            let mut per: Vec<Vec<String>> = vec![Vec::new(); e.nodes.len()];
            for n in &names {
                let bad = |m: &str| Error::new("system", "record", format!("{n}: {m}"));
                let (inst, var) = split_name(n).ok_or_else(|| bad("expected inst.var"))?;
                let c = self
                    .file
                    .index(inst)
                    .ok_or_else(|| bad("unknown component"))?;
                per[c].push(var.to_owned());
            }
            let pairs: Vec<(&Slave, Vec<String>)> =
                e.nodes.iter().map(|n| &n.slave).zip(per).collect();
            Recorder::new(&pairs)
        };
        let mut recorder = match record(&engine) {
            Ok(r) => r,
            Err(e) => return (None, Err(e)),
        };
        let result = self.simulate(&mut engine, &mut recorder, opts);
        let stats = engine.stats.clone();
        if let Some(pool) = pool {
            pool.put_back(engine.nodes.into_iter().map(|n| n.slave).collect());
        }
        (Some(recorder), result.map(|()| stats))
    }

    /// The engine of one run, on `reused` instances (one per component, in order, in the
    /// state after `fmi2Instantiate`) or fresh ones.
    fn engine(&self, opts: &RunOptions, reused: Option<Vec<Slave>>) -> Result<Engine<'_>, Error> {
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
            nodes.push(Node {
                slave,
                rec_slots: Vec::new(),
                mult: c.step_multiple as usize,
                interpolate: order1 && fmu.info.can_interpolate_inputs,
                t_y: exp.start,
                h_y: 0.0,
                b: Buffers::default(),
            });
        }
        let (mut rlinks, mut dlinks) = (Vec::new(), Vec::new());
        let mut inputs_of = vec![Vec::new(); nodes.len()];
        for (conn, l) in self.links.iter().enumerate() {
            let d = l.to.component;
            let to_vr = self.fmus[d].info.variables[l.to.variable].vr;
            let src_vr =
                |p: crate::system::Port| self.fmus[p.component].info.variables[p.variable].vr;
            match l.kind {
                Kind::Real => {
                    let b = &mut nodes[d].b;
                    let slot = push_slot(&mut b.u_vrs, to_vr);
                    let terms = l
                        .from
                        .iter()
                        .map(|&p| {
                            (
                                p.component,
                                push_slot(&mut nodes[p.component].b.y_vrs, src_vr(p)),
                            )
                        })
                        .collect();
                    inputs_of[d].push(rlinks.len());
                    rlinks.push(RLink {
                        conn,
                        dst: d,
                        slot,
                        terms,
                        factor: l.factor,
                        offset: l.offset,
                    });
                }
                Kind::Boolean => {
                    let p = l.from[0];
                    let j = push_slot(&mut nodes[p.component].b.yb_vrs, src_vr(p));
                    let slot = push_slot(&mut nodes[d].b.ub_vrs, to_vr);
                    dlinks.push(DLink {
                        dst: d,
                        slot,
                        boolean: true,
                        src: (p.component, j),
                    });
                }
                _ => {
                    let p = l.from[0];
                    let j = push_slot(&mut nodes[p.component].b.yi_vrs, src_vr(p));
                    let slot = push_slot(&mut nodes[d].b.ui_vrs, to_vr);
                    dlinks.push(DLink {
                        dst: d,
                        slot,
                        boolean: false,
                        src: (p.component, j),
                    });
                }
            }
        }
        for n in &mut nodes {
            let b = &mut n.b;
            b.y = vec![0.0; b.y_vrs.len()];
            b.y_prev = b.y.clone();
            b.y_iter = b.y.clone();
            b.u = vec![0.0; b.u_vrs.len()];
            b.du = b.u.clone();
            b.orders = vec![1; b.u_vrs.len()];
            b.yi = vec![0; b.yi_vrs.len()];
            b.yb = vec![0; b.yb_vrs.len()];
            b.ui = vec![0; b.ui_vrs.len()];
            b.ub = vec![false; b.ub_vrs.len()];
        }
        // Input start values of the FMU are the loop's first guess.
        for (d, n) in nodes.iter_mut().enumerate() {
            for &k in &inputs_of[d] {
                let l: &RLink = &rlinks[k];
                let info = &self.fmus[d].info;
                let vr = n.b.u_vrs[l.slot];
                if let Some(v) = info
                    .variables
                    .iter()
                    .find(|v| v.vr == vr && v.causality == Causality::Input && v.kind == Kind::Real)
                {
                    n.b.u[l.slot] = v
                        .start
                        .as_deref()
                        .and_then(|s| s.parse().ok())
                        .unwrap_or(0.0);
                }
            }
        }
        Ok(Engine {
            sys: self,
            nodes,
            rlinks,
            dlinks,
            inputs_of,
            order1,
            stats: Stats::default(),
            states: vec![None; self.fmus.len()],
        })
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
                let k = (dt / h).round();
                if !(k >= 1.0 && (k * h - dt).abs() <= 1e-9 * dt) {
                    return Err(Error::new(
                        "system",
                        "recording",
                        format!("interval = {dt}: must be a positive multiple of the step {h}"),
                    ));
                }
                k as usize
            }
            (None, None, Some(k)) => k as usize,
            (None, None, None) => 1,
        };
        let loop_links: Vec<usize> = self
            .loop_links
            .iter()
            .filter_map(|&k| e.rlinks.iter().position(|l| l.conn == k))
            .collect();
        let n = e.nodes.len();
        let fast = loop_links.is_empty() && exp.coupling.is_none() && e.bind_recorder(rec);
        // Initialization: propagate outputs to inputs once per component (enough for any
        // acyclic chain of feedthrough), then solve the loops.
        for node in &mut e.nodes {
            node.slave
                .setup_experiment(exp.tolerance, t0, Some(stop))
                .map_err(|x| x.at(t0))?;
            node.slave
                .enter_initialization_mode()
                .map_err(|x| x.at(t0))?;
        }
        for _ in 0..n {
            for d in 0..n {
                e.read_outputs(d, None).map_err(|x| x.at(t0))?;
            }
            for d in 0..n {
                e.set_inputs(d, t0, 0.0).map_err(|x| x.at(t0))?;
            }
        }
        if !loop_links.is_empty() {
            e.solve_loops(t0, &loop_links)?;
        }
        for d in 0..n {
            e.nodes[d]
                .slave
                .exit_initialization_mode()
                .map_err(|x| x.at(t0))?;
            e.read_outputs(d, None).map_err(|x| x.at(t0))?;
            let b = &mut e.nodes[d].b;
            b.y_prev.clone_from(&b.y);
        }
        if !loop_links.is_empty() {
            e.solve_loops(t0, &loop_links)?;
        }
        let steps = ((stop - t0) / h - 1e-9).ceil().max(1.0) as usize;
        rec.reserve(steps / every + 2);
        let time = |i: usize| if i >= steps { stop } else { t0 + i as f64 * h };
        let order: Vec<usize> = match exp.algorithm {
            Algorithm::Jacobi => (0..n).collect(),
            Algorithm::GaussSeidel => self.order.clone(),
        };
        for i in 0..steps {
            let t = time(i);
            if i % every == 0 {
                e.record(rec, t, fast)?;
            }
            // m h exactly, not time(i + m) - t: the difference of two rounded times wobbles
            // by an ulp from step to step, and FMUs that cache their discretization per step
            // size (the bodies' matrix exponentials) would rebuild it at every wobble.
            let span = |m: usize| {
                if i + m < steps {
                    m as f64 * h
                } else {
                    stop - t
                }
            };
            match exp.algorithm {
                Algorithm::Jacobi => {
                    if exp.coupling.is_some() {
                        for d in 0..n {
                            let node = &mut e.nodes[d];
                            match e.states[d] {
                                Some(s) => node.slave.update_state(s).map(|_| ()),
                                None => node.slave.get_state().map(|s| e.states[d] = Some(s)),
                            }
                            .map_err(|x| x.at(t))?;
                        }
                    }
                    for &d in &order {
                        let m = e.nodes[d].mult;
                        if i % m == 0 {
                            e.set_inputs(d, t, span(m)).map_err(|x| x.at(t))?;
                        }
                    }
                    for &d in &order {
                        let m = e.nodes[d].mult;
                        if i % m == 0 {
                            e.nodes[d].slave.do_step(t, span(m)).map_err(|x| x.at(t))?;
                            e.read_outputs(d, Some((time(i + m), span(m))))
                                .map_err(|x| x.at(t))?;
                        }
                    }
                }
                Algorithm::GaussSeidel => {
                    for &d in &order {
                        let m = e.nodes[d].mult;
                        if i % m == 0 {
                            e.set_inputs(d, t, span(m)).map_err(|x| x.at(t))?;
                            e.nodes[d].slave.do_step(t, span(m)).map_err(|x| x.at(t))?;
                            e.read_outputs(d, Some((time(i + m), span(m))))
                                .map_err(|x| x.at(t))?;
                        }
                    }
                }
            }
            if let Some(spec) = &exp.coupling {
                e.iterate_step(t, span(1), spec).map_err(|x| x.at(t))?;
            }
            if !loop_links.is_empty() {
                e.solve_loops(time(i + 1), &loop_links)?;
            }
            e.stats.steps += 1;
        }
        e.record(rec, stop, fast)?;
        for node in &mut e.nodes {
            node.slave.terminate().map_err(|x| x.at(stop))?;
        }
        Ok(())
    }
}
