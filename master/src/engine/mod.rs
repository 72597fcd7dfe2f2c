//! The stepping engine: one loop for every run of the master, a coupled [`crate::System`]
//! ([`crate::coupled`]) as well as the FMUs of `cosim run` driven by an input table
//! ([`crate::Simulation`]).
//!
//! Inputs come from two sources: connections (links from other components' outputs) and
//! an input table ([`table`]). Per communication step `[t, t + h]` (base step `h`; a
//! component with step multiple `m` steps `[t, t + m h]` at every `m`-th point):
//! - the table inputs of the components that step are set to their values at `t` (with
//!   their slopes over the step for FMUs that interpolate inputs, when asked), then the row
//!   at `t` is recorded, then the link inputs are set and the components step:
//! - **Jacobi**: all active components get their inputs from the outputs known at `t`,
//!   then all step.
//! - **Gauss-Seidel**: components step one after another in the given order; a
//!   component whose source has already stepped uses the source's new outputs.
//! - **Extrapolation order 0** holds each source output constant over the step (the
//!   newest value known). **Order 1** extends the line through the source's last two
//!   communication points (so it interpolates a source that has already stepped): an FMU
//!   with `canInterpolateInputs` gets the value at `t` and the slope through
//!   `fmi2SetRealInputDerivatives`; any other gets the line's mean over the step, the
//!   value at `t + H/2`, as a constant (second order for the integral of the input).
//! - **Algebraic loops** (inputs on a cycle of direct feedthrough) are solved at each
//!   communication point, after the steps, by relaxed fixed-point iteration or Newton's
//!   method ([`loops`]); failure to converge within the iteration limit stops the run with
//!   an error naming the loop's inputs. **Iterative coupling** repeats each Jacobi step
//!   from saved states until the linked outputs agree.
//!
//! The link inputs recorded are the values the component was last given. Every error
//! names the component (or the loop) and the time; the rows recorded before it stay in the
//! recorder. A component that asks to end the simulation (FMI 2.0 `fmi2Terminated`, 3.0
//! `terminateSimulation`) is no error: the others finish the step, and the run ends with a
//! last row at its last successful time ([`crate::Ended`], in [`Recorder::ended`]). The loop allocates nothing: value references and buffers are resolved when
//! the engine is built. It does nothing for what a run lacks: a component without link
//! inputs is not given any, one whose outputs nobody reads is not read, and with every
//! step multiple 1 no component is checked for being due (so the one-FMU run of `cosim
//! run` costs what a loop written for it alone would).

use crate::model::{Causality, Kind};
use crate::system::{Algorithm, CouplingSpec, LoopSpec};
use crate::{Ended, Error, InputTable, Recorder, Slave};

mod loops;
mod table;

use table::TableInputs;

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
    /// Index of the connection in the system file, and the input it drives (for messages).
    conn: usize,
    to: String,
    dst: usize,
    slot: usize,
    terms: Vec<(usize, usize)>,
    factor: f64,
    offset: f64,
}

/// A Real link input as the step loop reads it: the flat plan of the run, built once by
/// [`Engine::finish`]. The links of a node are one contiguous run of [`Engine::plan`]; the
/// first source is in the link, any further ones (a sum of outputs) one contiguous run of
/// [`Engine::terms`], so setting the inputs walks one array instead of a list of link
/// indices and a vector per link.
#[derive(Clone, Copy)]
struct PlanLink {
    /// Slot in the destination's `b.u` / `b.du`.
    slot: usize,
    /// The first source: `(node, slot in its b.y)`.
    src: (usize, usize),
    /// The other sources: `terms[t0..t1]`.
    t0: usize,
    t1: usize,
    factor: f64,
    offset: f64,
}

/// A link of discrete values: Integer (or Enumeration, with a linear transformation that
/// must give an integer), Boolean, or text (String or Binary, copied as bytes).
struct DLink {
    dst: usize,
    slot: usize,
    kind: DKind,
    src: (usize, usize),
    factor: f64,
    offset: f64,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum DKind {
    Integer,
    Boolean,
    Text,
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
    /// String and Binary outputs read for links, and the inputs they set.
    yt_vars: Vec<crate::Variable>,
    yt: Vec<Vec<u8>>,
    ut_vars: Vec<crate::Variable>,
    ut: Vec<Vec<u8>>,
}

struct Node {
    slave: Slave,
    /// Slots in `b.y` of the recorded variables, when they are read with the linked
    /// outputs (see [`Engine::bind_recorder`]).
    rec_slots: Vec<usize>,
    mult: usize,
    /// It has link inputs (Real or discrete), set before each of its steps.
    linked_in: bool,
    /// Some of its outputs are read after each of its steps (linked, or recorded from them).
    read_out: bool,
    /// Some of those are Integer, Boolean, String or Binary (read after the Real ones).
    read_discrete: bool,
    /// Link inputs get their slopes through `fmi2SetRealInputDerivatives`.
    interpolate: bool,
    /// The inputs an input table drives.
    table: TableInputs,
    /// Its Real link inputs: `Engine::plan[plan.0..plan.1]`.
    plan: (usize, usize),
    /// Time of `b.y` and the step from `b.y_prev` to it (0: no slope yet).
    t_y: f64,
    h_y: f64,
    b: Buffers,
}

/// Output `(node, slot)` of `nodes` at `t` and its slope: with `order1`, on the line through
/// the node's last two communication points; held (slope 0) otherwise or before the node has
/// two.
///
/// Unchecked: every source of [`Engine::plan`] and [`Engine::terms`] was checked in range
/// once, by [`Engine::check_plan`], when the plan was built; the buffers it indexes never
/// shrink afterwards (they are sized by [`Engine::finish`], only grown by
/// [`Engine::bind_recorder`], and `b.y` / `b.y_prev` are swapped or copied, always of one
/// length). The checks cost about a third of the work per link (callgrind).
#[inline(always)]
fn source(nodes: &[Node], order1: bool, (s, j): (usize, usize), t: f64) -> (f64, f64) {
    debug_assert!(s < nodes.len() && j < nodes[s].b.y.len() && j < nodes[s].b.y_prev.len());
    // SAFETY: `(s, j)` is a source of the plan, in range by `Engine::check_plan`, and the
    // buffers have not shrunk since (see above).
    let n = unsafe { nodes.get_unchecked(s) };
    let y = unsafe { *n.b.y.get_unchecked(j) };
    if order1 && n.h_y > 0.0 {
        // SAFETY: as above; `b.y_prev` is as long as `b.y`.
        let slope = (y - unsafe { *n.b.y_prev.get_unchecked(j) }) / n.h_y;
        (y + slope * (t - n.t_y), slope)
    } else {
        (y, 0.0)
    }
}

fn push_slot(vrs: &mut Vec<u32>, vr: u32) -> usize {
    vrs.iter().position(|&v| v == vr).unwrap_or_else(|| {
        vrs.push(vr);
        vrs.len() - 1
    })
}

/// How the engine steps, besides its components and links.
pub(crate) struct Settings {
    pub algorithm: Algorithm,
    /// The order components step in (Gauss-Seidel; any order for Jacobi).
    pub order: Vec<usize>,
    /// Input extrapolation of order 1 (else 0).
    pub order1: bool,
    pub coupling: Option<CouplingSpec>,
    pub loops: LoopSpec,
    /// The connections (indices given to [`Engine::link_real`]) on algebraic loops.
    pub loop_connections: Vec<usize>,
}

impl Settings {
    /// Jacobi, order 0, no loops, no iteration: `n` components that do not feed each other.
    pub fn uncoupled(n: usize) -> Settings {
        Settings {
            algorithm: Algorithm::Jacobi,
            order: (0..n).collect(),
            order1: false,
            coupling: None,
            loops: LoopSpec::default(),
            loop_connections: Vec::new(),
        }
    }
}

/// The communication points `t0 + i h` of a run, `i < steps`, then `stop` (the last step
/// shortened to end there): computed from the index, so they do not drift.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Clock {
    t0: f64,
    h: f64,
    stop: f64,
    pub steps: usize,
}

impl Clock {
    pub fn new(t0: f64, stop: f64, h: f64) -> Clock {
        let steps = ((stop - t0) / h - 1e-9).ceil().max(1.0) as usize;
        Clock { t0, h, stop, steps }
    }

    /// Steps `h` from `t0` with no end (one step at a time, [`crate::Simulation::advance`]).
    pub fn open(t0: f64, h: f64) -> Clock {
        Clock {
            t0,
            h,
            stop: f64::INFINITY,
            steps: usize::MAX,
        }
    }

    #[inline]
    pub fn time(&self, i: usize) -> f64 {
        if i >= self.steps {
            self.stop
        } else {
            self.t0 + i as f64 * self.h
        }
    }

    /// The step of a component with step multiple `m` from point `i`: `m h` exactly, not
    /// `time(i + m) - time(i)`: the difference of two rounded times wobbles by an ulp from
    /// step to step, and FMUs that cache their discretization per step size (the bodies'
    /// matrix exponentials) would rebuild it at every wobble.
    #[inline]
    pub fn span(&self, i: usize, m: usize) -> f64 {
        if i.saturating_add(m) < self.steps {
            m as f64 * self.h
        } else {
            self.stop - self.time(i)
        }
    }
}

/// Whether a component with step multiple `mult` steps from point `i` (every `mult`-th
/// point; with `uniform`, every multiple is 1).
#[inline(always)]
fn due(uniform: bool, mult: usize, i: usize) -> bool {
    uniform || i % mult == 0
}

/// Record every `k`-th point for a recording interval `dt` with steps `h`: `dt` must be a
/// positive multiple of `h`.
pub(crate) fn points_per_interval(dt: f64, h: f64) -> Result<usize, String> {
    let k = (dt / h).round();
    if !(k >= 1.0 && (k * h - dt).abs() <= 1e-9 * dt) {
        return Err(format!(
            "interval = {dt}: must be a positive multiple of the step {h}"
        ));
    }
    Ok(k as usize)
}

pub(crate) struct Engine {
    nodes: Vec<Node>,
    rlinks: Vec<RLink>,
    dlinks: Vec<DLink>,
    /// The Real link inputs of every node, node by node ([`PlanLink`]), and their sources.
    plan: Vec<PlanLink>,
    terms: Vec<(usize, usize)>,
    order1: bool,
    settings: Settings,
    /// The rlinks on algebraic loops.
    loop_links: Vec<usize>,
    table: Option<InputTable>,
    /// Every step multiple is 1: every component steps at every point.
    uniform: bool,
    /// The nodes with link inputs, in stepping order.
    linked: Vec<usize>,
    pub stats: Stats,
    states: Vec<Option<crate::FmuState>>,
    /// The component that asked to end the simulation, and its last successful time.
    ended: Option<Ended>,
}

impl Engine {
    /// An engine of `nodes`: `(slave, step multiple, interpolate link inputs)` each, in the
    /// state after `fmi2Instantiate` (or with start values set). Add links and a table,
    /// then [`Engine::finish`].
    pub fn new(nodes: Vec<(Slave, usize, bool)>, settings: Settings) -> Engine {
        let n = nodes.len();
        Engine {
            nodes: nodes
                .into_iter()
                .map(|(slave, mult, interpolate)| Node {
                    slave,
                    rec_slots: Vec::new(),
                    mult,
                    linked_in: false,
                    read_out: false,
                    read_discrete: false,
                    interpolate,
                    table: TableInputs::default(),
                    plan: (0, 0),
                    t_y: 0.0,
                    h_y: 0.0,
                    b: Buffers::default(),
                })
                .collect(),
            rlinks: Vec::new(),
            dlinks: Vec::new(),
            plan: Vec::new(),
            terms: Vec::new(),
            order1: settings.order1,
            settings,
            loop_links: Vec::new(),
            table: None,
            uniform: false,
            linked: Vec::new(),
            stats: Stats::default(),
            states: vec![None; n],
            ended: None,
        }
    }

    /// Connection `conn`: the Real input `to_vr` (named `to`) of node `dst` is `factor`
    /// times the sum of the outputs `sources` (`(node, value reference)`, at least one)
    /// plus `offset`.
    #[allow(clippy::too_many_arguments)]
    pub fn link_real(
        &mut self,
        conn: usize,
        to: &str,
        dst: usize,
        to_vr: u32,
        sources: &[(usize, u32)],
        factor: f64,
        offset: f64,
    ) {
        assert!(!sources.is_empty(), "a Real link without a source");
        let slot = push_slot(&mut self.nodes[dst].b.u_vrs, to_vr);
        let terms = sources
            .iter()
            .map(|&(s, vr)| (s, push_slot(&mut self.nodes[s].b.y_vrs, vr)))
            .collect();
        self.rlinks.push(RLink {
            conn,
            to: to.to_owned(),
            dst,
            slot,
            terms,
            factor,
            offset,
        });
    }

    /// An Integer (or Enumeration) input `to_vr` of node `dst` set to `factor` times the
    /// output `src` (`(node, value reference)`) plus `offset` (which must be an integer
    /// for 32 bits: else the step fails naming the connection's input), or with `boolean`,
    /// a Boolean input set from a Boolean output.
    pub fn link_discrete(
        &mut self,
        boolean: bool,
        dst: usize,
        to_vr: u32,
        src: (usize, u32),
        factor: f64,
        offset: f64,
    ) {
        let (n, vr) = src;
        let (j, slot) = if boolean {
            (
                push_slot(&mut self.nodes[n].b.yb_vrs, vr),
                push_slot(&mut self.nodes[dst].b.ub_vrs, to_vr),
            )
        } else {
            (
                push_slot(&mut self.nodes[n].b.yi_vrs, vr),
                push_slot(&mut self.nodes[dst].b.ui_vrs, to_vr),
            )
        };
        self.dlinks.push(DLink {
            dst,
            slot,
            kind: if boolean {
                DKind::Boolean
            } else {
                DKind::Integer
            },
            src: (n, j),
            factor,
            offset,
        });
    }

    /// A String or Binary input `to` of node `dst` set from the output `from` of node
    /// `src` (of the same type).
    pub fn link_text(
        &mut self,
        dst: usize,
        to: &crate::Variable,
        src: usize,
        from: &crate::Variable,
    ) {
        let slot_of = |vars: &mut Vec<crate::Variable>, v: &crate::Variable| {
            vars.iter().position(|x| x.vr == v.vr).unwrap_or_else(|| {
                vars.push(v.clone());
                vars.len() - 1
            })
        };
        let j = slot_of(&mut self.nodes[src].b.yt_vars, from);
        let slot = slot_of(&mut self.nodes[dst].b.ut_vars, to);
        self.dlinks.push(DLink {
            dst,
            slot,
            kind: DKind::Text,
            src: (src, j),
            factor: 1.0,
            offset: 0.0,
        });
    }

    /// Let the columns of `table` drive Real inputs ([`table::bind`]).
    pub fn set_table(&mut self, table: InputTable, interpolate: bool) -> Result<(), Error> {
        let slaves: Vec<&Slave> = self.nodes.iter().map(|n| &n.slave).collect();
        let bound = table::bind(&table, &slaves, interpolate)?;
        for (n, t) in self.nodes.iter_mut().zip(bound) {
            n.table = t;
        }
        self.table = Some(table);
        Ok(())
    }

    /// Size the buffers; the FMUs' input start values are the first guess of the loops.
    pub fn finish(&mut self, t0: f64) {
        for n in &mut self.nodes {
            n.t_y = t0;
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
            b.yt = vec![Vec::new(); b.yt_vars.len()];
            b.ut = vec![Vec::new(); b.ut_vars.len()];
            n.linked_in = !(b.u_vrs.is_empty()
                && b.ui_vrs.is_empty()
                && b.ub_vrs.is_empty()
                && b.ut_vars.is_empty());
            n.read_discrete = !(b.yi_vrs.is_empty() && b.yb_vrs.is_empty() && b.yt_vars.is_empty());
            n.read_out = !b.y_vrs.is_empty() || n.read_discrete;
        }
        self.uniform = self.nodes.iter().all(|n| n.mult == 1);
        let order = &self.settings.order;
        self.linked = order
            .iter()
            .copied()
            .filter(|&d| self.nodes[d].linked_in)
            .collect();
        self.plan.clear();
        self.terms.clear();
        for (d, n) in self.nodes.iter_mut().enumerate() {
            let lo = self.plan.len();
            for l in self.rlinks.iter().filter(|l| l.dst == d) {
                let t0 = self.terms.len();
                self.terms.extend_from_slice(&l.terms[1..]);
                self.plan.push(PlanLink {
                    slot: l.slot,
                    src: l.terms[0],
                    t0,
                    t1: self.terms.len(),
                    factor: l.factor,
                    offset: l.offset,
                });
                let vr = n.b.u_vrs[l.slot];
                if let Some(v) =
                    n.slave.info.variables.iter().find(|v| {
                        v.vr == vr && v.causality == Causality::Input && v.kind == Kind::Real
                    })
                {
                    n.b.u[l.slot] = v
                        .start
                        .as_deref()
                        .and_then(|s| s.parse().ok())
                        .unwrap_or(0.0);
                }
            }
            n.plan = (lo, self.plan.len());
        }
        self.check_plan();
        let conns = &self.settings.loop_connections;
        self.loop_links = conns
            .iter()
            .filter_map(|&k| self.rlinks.iter().position(|l| l.conn == k))
            .collect();
    }

    /// Check once that every index of the plan is in range, so that the step loop indexes it
    /// unchecked ([`source`], [`Engine::set_inputs`]): each node's run of the plan, each
    /// link's run of the terms, each source node and slot, each destination slot in `b.u`
    /// and `b.du` (of one length). The plan is the engine's own: a failure is a defect of
    /// the engine, not of the input, so it panics.
    fn check_plan(&self) {
        let src_ok = |(s, j): (usize, usize)| {
            self.nodes
                .get(s)
                .is_some_and(|n| j < n.b.y.len() && n.b.y.len() == n.b.y_prev.len())
        };
        for n in &self.nodes {
            let (lo, hi) = n.plan;
            assert!(lo <= hi && hi <= self.plan.len(), "plan run out of range");
            assert_eq!(n.b.u.len(), n.b.du.len(), "input buffers of unequal length");
            for l in &self.plan[lo..hi] {
                assert!(l.slot < n.b.u.len(), "input slot out of range");
                assert!(
                    l.t0 <= l.t1 && l.t1 <= self.terms.len(),
                    "terms run out of range"
                );
                assert!(src_ok(l.src), "link source out of range");
                assert!(
                    self.terms[l.t0..l.t1].iter().all(|&t| src_ok(t)),
                    "link source out of range"
                );
            }
        }
    }

    /// Whether anything changes outputs between the steps and the next row: algebraic
    /// loops, iterative coupling or an input table (see [`Engine::bind_recorder`]).
    pub fn changes_outputs_between_steps(&self) -> bool {
        !self.loop_links.is_empty() || self.settings.coupling.is_some() || self.table.is_some()
    }

    pub fn slaves(&self) -> impl Iterator<Item = &Slave> {
        self.nodes.iter().map(|n| &n.slave)
    }

    pub fn slave_mut(&mut self, k: usize) -> &mut Slave {
        &mut self.nodes[k].slave
    }

    /// The slaves, for the instance pool.
    pub fn into_slaves(self) -> Vec<Slave> {
        self.nodes.into_iter().map(|n| n.slave).collect()
    }

    /// `fmi2SetupExperiment`, initialization mode with the table inputs at `t0`, the link
    /// inputs propagated once per component (enough for any acyclic chain of feedthrough)
    /// and the loops solved, exit, then the loops solved again.
    pub fn initialize(
        &mut self,
        tolerance: Option<f64>,
        t0: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        for node in &mut self.nodes {
            node.slave
                .setup_experiment(tolerance, t0, stop)
                .map_err(|x| x.at(t0))?;
            node.slave
                .enter_initialization_mode()
                .map_err(|x| x.at(t0))?;
        }
        self.apply_table(t0, None)?;
        let n = self.nodes.len();
        for _ in 0..n {
            for d in 0..n {
                self.read_outputs(d, None).map_err(|x| x.at(t0))?;
            }
            for d in 0..n {
                self.set_inputs(d, t0, 0.0).map_err(|x| x.at(t0))?;
            }
        }
        self.loops_at(t0)?;
        for d in 0..n {
            self.nodes[d]
                .slave
                .exit_initialization_mode()
                .map_err(|x| x.at(t0))?;
            self.read_outputs(d, None).map_err(|x| x.at(t0))?;
            let b = &mut self.nodes[d].b;
            b.y_prev.clone_from(&b.y);
        }
        self.loops_at(t0)
    }

    fn loops_at(&mut self, t: f64) -> Result<(), Error> {
        if self.loop_links.is_empty() {
            return Ok(());
        }
        let links = std::mem::take(&mut self.loop_links);
        let r = self.solve_loops(t, &links);
        self.loop_links = links;
        r
    }

    /// Every step of `clock`, recording every `every`-th communication point and the last
    /// one into `rec` (`fast`: from the outputs read after the steps, see
    /// [`Engine::bind_recorder`]). Never inlined: it is the entry point of the instruction
    /// benchmark (`benches/engine_instructions.rs`) and of profiles.
    #[inline(never)]
    pub fn run(
        &mut self,
        rec: &mut Recorder,
        clock: Clock,
        every: usize,
        fast: bool,
    ) -> Result<(), Error> {
        let every = every.max(1);
        rec.reserve(clock.steps / every + 2);
        let mut next_row = 0;
        for i in 0..clock.steps {
            let t = clock.time(i);
            if self.table.is_some() {
                self.apply_table(t, Some((i, &clock)))?;
            }
            if i == next_row {
                self.record(rec, t, fast)?;
                next_row += every;
            }
            self.step(i, &clock)?;
            if self.ended.is_some() {
                return self.end_run(rec, fast);
            }
        }
        self.apply_table(clock.stop, None)?;
        self.record(rec, clock.stop, fast)
    }

    /// A component asked to end the simulation: the last row is at its last successful
    /// time, and the run ends normally.
    #[cold]
    fn end_run(&mut self, rec: &mut Recorder, fast: bool) -> Result<(), Error> {
        let end = self.ended.clone().expect("a component ended the run");
        self.apply_table(end.time, None)?;
        rec.ended = Some(end.clone());
        self.record(rec, end.time, fast)
    }

    /// The component that ended the run by asking to terminate, if one did.
    pub fn ended(&self) -> Option<&Ended> {
        self.ended.as_ref()
    }

    /// The table inputs at point `i` of `clock` and, with `rec`, the row there; then the
    /// step from it (what [`Engine::run`] does at each point).
    #[inline]
    pub fn advance(
        &mut self,
        i: usize,
        clock: &Clock,
        rec: Option<&mut Recorder>,
    ) -> Result<(), Error> {
        let t = clock.time(i);
        if self.table.is_some() {
            self.apply_table(t, Some((i, clock)))?;
        }
        if let Some(rec) = rec {
            self.record(rec, t, false)?;
        }
        self.step(i, clock)
    }

    /// The step from point `i`: link inputs, `fmi2DoStep` of every component due, the
    /// coupling iteration and the loops.
    #[inline(always)]
    fn step(&mut self, i: usize, clock: &Clock) -> Result<(), Error> {
        let t = clock.time(i);
        // The step of multiple 1 and its end, once per point (every node's, with uniform
        // multiples); the others' per node.
        let (h1, t1) = (clock.span(i, 1), clock.time(i + 1));
        let span = |m: usize| if m == 1 { h1 } else { clock.span(i, m) };
        let end = |m: usize| {
            if m == 1 {
                (h1, t1)
            } else {
                (clock.span(i, m), clock.time(i + m))
            }
        };
        let n = self.nodes.len();
        let uniform = self.uniform;
        match self.settings.algorithm {
            Algorithm::Jacobi => {
                if self.settings.coupling.is_some() {
                    for d in 0..n {
                        let node = &mut self.nodes[d];
                        match self.states[d] {
                            Some(s) => node.slave.update_state(s).map(|_| ()),
                            None => node.slave.get_state().map(|s| self.states[d] = Some(s)),
                        }
                        .map_err(|x| x.at(t))?;
                    }
                }
                for k in 0..self.linked.len() {
                    let d = self.linked[k];
                    if due(uniform, self.nodes[d].mult, i) {
                        let m = self.nodes[d].mult;
                        self.set_inputs(d, t, span(m)).map_err(|x| x.at(t))?;
                    }
                }
                for k in 0..n {
                    let d = self.settings.order[k];
                    if due(uniform, self.nodes[d].mult, i) {
                        let (h, t_next) = end(self.nodes[d].mult);
                        self.step_node(d, t, h, t_next)?;
                    }
                }
            }
            Algorithm::GaussSeidel => {
                for k in 0..n {
                    let d = self.settings.order[k];
                    if due(uniform, self.nodes[d].mult, i) {
                        let (h, t_next) = end(self.nodes[d].mult);
                        if self.nodes[d].linked_in {
                            self.set_inputs(d, t, h).map_err(|x| x.at(t))?;
                        }
                        self.step_node(d, t, h, t_next)?;
                    }
                }
            }
        }
        if self.ended.is_some() {
            // Every other component has finished the step; nothing is iterated or solved
            // after the end.
            self.stats.steps += 1;
            return Ok(());
        }
        if let Some(spec) = self.settings.coupling.clone() {
            self.iterate_step(t, h1, &spec).map_err(|x| x.at(t))?;
        }
        if !self.loop_links.is_empty() {
            self.loops_at(t1)?;
        }
        self.stats.steps += 1;
        Ok(())
    }

    /// `fmi2DoStep` of node `d` over `[t, t + h]`, then its outputs at the new point `t_next`
    /// (the clock's, not `t + h`: the times are computed from the index). Always
    /// inlined: it is the innermost call of the loop (out of line it costs about 90
    /// instructions per component step, measured with cachegrind).
    #[inline(always)]
    fn step_node(&mut self, d: usize, t: f64, h: f64, t_next: f64) -> Result<(), Error> {
        if let Err(e) = self.nodes[d].slave.do_step(t, h) {
            return self.end_or_fail(d, e.at(t));
        }
        if !self.nodes[d].read_out {
            return Ok(());
        }
        self.read_outputs(d, Some((t_next, h))).map_err(|x| x.at(t))
    }

    /// A failed step of node `d`, or its request to end the simulation ([`Error::end`]):
    /// then the run ends after this step, with the node's outputs at its last successful
    /// time (the first component to ask names the end).
    #[cold]
    fn end_or_fail(&mut self, d: usize, e: Error) -> Result<(), Error> {
        let Some(time) = e.end else {
            return Err(e);
        };
        let n = &self.nodes[d];
        self.ended.get_or_insert_with(|| Ended {
            component: n.slave.name().to_owned(),
            time,
        });
        if n.read_out {
            let h = time - n.t_y;
            self.read_outputs(d, Some((time, h)))
                .map_err(|x| x.at(time))?;
        }
        Ok(())
    }

    /// `fmi2Terminate` every component.
    pub fn terminate(&mut self) -> Result<(), Error> {
        for node in &mut self.nodes {
            node.slave.terminate()?;
        }
        Ok(())
    }

    /// Read the recorded variables with the linked outputs (one `fmi2GetReal` per component
    /// after each of its steps, instead of a second call per recorded row), when every
    /// recorded variable is Real. Valid while nothing changes a component's outputs between
    /// the end of its step and the next row: no algebraic loop is solved after the steps
    /// and no step is iterated (the caller checks). Returns whether it could.
    pub fn bind_recorder(&mut self, rec: &Recorder) -> bool {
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
            n.read_out |= m > 0;
        }
        true
    }

    /// A row of `rec` at `t`: from the outputs read after the steps (`fast`), or read now.
    /// Always inlined: a call of its own per row costs about 20 instructions (callgrind).
    #[inline(always)]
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

    /// Set the inputs of node `d` for the step `[t, t + h]` (`h = 0`: values only). Always
    /// inlined, as [`Engine::step_node`].
    #[inline(always)]
    fn set_inputs(&mut self, d: usize, t: f64, h: f64) -> Result<(), Error> {
        // Written into the node's buffers link by link (the sources are other nodes, read
        // between the writes), without moving the buffers out and back. Order 1: the line
        // through a source's last two points, at `t`; a source without
        // a slope yet (`h_y = 0`) is held.
        //
        // Unchecked indexing: the node's run of the plan, each link's run of the terms, the
        // sources and the slots were checked in range by `Engine::check_plan` when the plan
        // was built, and the buffers never shrink afterwards (see `source`).
        let (lo, hi) = self.nodes[d].plan;
        let order1 = self.order1;
        debug_assert!(lo <= hi && hi <= self.plan.len());
        // SAFETY: `lo..hi` is node `d`'s run of the plan, in range by `Engine::check_plan`.
        for l in unsafe { self.plan.get_unchecked(lo..hi) } {
            let (a, b) = source(&self.nodes, order1, l.src, t);
            let (mut v, mut s) = (0.0 + a, 0.0 + b);
            if l.t1 > l.t0 {
                debug_assert!(l.t1 <= self.terms.len());
                // SAFETY: `t0..t1` is the link's run of the terms, in range as above.
                for &term in unsafe { self.terms.get_unchecked(l.t0..l.t1) } {
                    let (a, b) = source(&self.nodes, order1, term, t);
                    v += a;
                    s += b;
                }
            }
            let b = &mut self.nodes[d].b;
            debug_assert!(l.slot < b.u.len() && l.slot < b.du.len());
            // SAFETY: the slot is in range of `b.u` and `b.du` (one length) as above.
            unsafe {
                *b.u.get_unchecked_mut(l.slot) = l.factor * v + l.offset;
                *b.du.get_unchecked_mut(l.slot) = l.factor * s;
            }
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
            match l.kind {
                DKind::Boolean => {
                    let x = src.yb[l.src.1];
                    self.nodes[d].b.ub[l.slot] = x != 0;
                }
                DKind::Integer => {
                    let x = src.yi[l.src.1];
                    let y = if l.factor == 1.0 && l.offset == 0.0 {
                        x
                    } else {
                        let y = l.factor * f64::from(x) + l.offset;
                        crate::slave::int32(y).ok_or_else(|| {
                            let n = &self.nodes[d];
                            let vr = n.b.ui_vrs[l.slot];
                            let name = n.slave.info.variable_of_vr(vr).map_or("?", |v| &v.name);
                            Error::new(
                                n.slave.name(),
                                "link",
                                format!("{name} = {y}: not an integer of 32 bits (factor and offset of its connection)"),
                            )
                        })?
                    };
                    self.nodes[d].b.ui[l.slot] = y;
                }
                DKind::Text => {
                    let x = src.yt[l.src.1].clone();
                    self.nodes[d].b.ut[l.slot] = x;
                }
            }
        }
        let n = &mut self.nodes[d];
        if !n.b.ui_vrs.is_empty() {
            n.slave.set_integer(&n.b.ui_vrs, &n.b.ui)?;
        }
        if !n.b.ub_vrs.is_empty() {
            n.slave.set_boolean(&n.b.ub_vrs, &n.b.ub)?;
        }
        for (v, x) in n.b.ut_vars.iter().zip(&n.b.ut) {
            n.slave.set_bytes(v, x)?;
        }
        Ok(())
    }

    /// Read the linked outputs of node `d`; with `shift`, as a new communication point
    /// at `t` reached by a step `h`. Always inlined, as [`Engine::step_node`].
    #[inline(always)]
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
        if n.read_discrete {
            self.read_discrete(d)?;
        }
        Ok(())
    }

    /// The Integer, Boolean, String and Binary outputs of node `d` that links read.
    fn read_discrete(&mut self, d: usize) -> Result<(), Error> {
        let n = &mut self.nodes[d];
        if !n.b.yi_vrs.is_empty() {
            n.slave.get_integer(&n.b.yi_vrs, &mut n.b.yi)?;
        }
        if !n.b.yb_vrs.is_empty() {
            n.slave.get_boolean(&n.b.yb_vrs, &mut n.b.yb)?;
        }
        if !n.b.yt_vars.is_empty() {
            for (v, y) in n.b.yt_vars.iter().zip(&mut n.b.yt) {
                *y = n.slave.get_bytes(v)?;
            }
        }
        Ok(())
    }
}
