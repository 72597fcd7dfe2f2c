//! The monolithic reference: a system made only of this project's components, assembled
//! in-process into one ODE and solved at a tight tolerance, as the truth against which a
//! co-simulation's coupling error is measured (`cosim compare`).
//!
//! It uses exactly the physics behind the FMUs: each component is instantiated through its
//! [`Model`] implementation, parameterized and initialized as the FMI layer does, and seen
//! through its [`Continuous`] view (states, derivatives). One evaluation of the assembled
//! right-hand side at `(t, y)`:
//!
//! 1. writes each component's slice of `y` into it;
//! 2. walks a fixed schedule, computed once from the direct-feedthrough graph (the `depends`
//!    lists of [`variables!`](crate::variables)): update a component's outputs
//!    ([`Model::update_outputs`]) once its feedthrough inputs are current, and set each
//!    connected input to `sum(factor * source + offset)` over the connections into it;
//! 3. asks every component for its state derivatives.
//!
//! An algebraic loop (a cycle through direct feedthrough) is an error naming the cycle.
//! The stacked states are integrated by [`crate::physics::stiff`] with a central
//! finite-difference Jacobian, `atol = rtol` per state (SI units), stopping exactly at every
//! output point. The size of the system is known only at run time, so the integrator runs on
//! nalgebra's dynamic vectors (`Dyn`; the work vectors are allocated once), with the
//! fourth-order RODAS4 tableau: the reference runs at tolerances of 1e-8..1e-10, where a
//! higher order takes far fewer steps than the FMUs' third-order ROS34PW2. Non-smooth element laws (on-off switching, pressure limiting, the
//! bump's fillets) are stepped through without event location: the error control shortens
//! the steps around them, which at a tight tolerance costs steps, not accuracy to speak of.

use std::cell::RefCell;
use std::collections::{HashMap, VecDeque};
use std::rc::Rc;

use crate::components::{
    EmActuator, PitchPlaneBody, QuarterCarBody, RollPlaneBody, SdofBody, TireRoad, TunableDamper,
};
use crate::model::{
    Causality, Context, Continuous, Kind, Model, ModelError, Severity, Value, Var, VarStore,
};
use crate::physics::error::{PResult, PhysicsError};
use crate::physics::stiff::{
    StiffIntegrator, StiffMethod, StiffOptions, StiffSystem, finite_difference_jacobian,
};

/// One component instance of the system.
#[derive(Debug, Clone, PartialEq)]
pub struct RefComponent {
    /// Instance name.
    pub name: String,
    /// Model identifier, e.g. `"QuarterCarBody"` (see [`models`]).
    pub model: String,
    /// Parameter (or unconnected input) values by variable name; Integer, Enumeration and
    /// Boolean values as `f64`.
    pub parameters: Vec<(String, f64)>,
}

/// A connection `to = factor * from + offset`; several connections into one input are summed.
#[derive(Debug, Clone, PartialEq)]
pub struct RefConnection {
    /// `(instance, output)`.
    pub from: (String, String),
    /// `(instance, input)`.
    pub to: (String, String),
    pub factor: f64,
    pub offset: f64,
}

/// The recorded trajectories.
#[derive(Debug, Clone, PartialEq)]
pub struct RefResult {
    pub time: Vec<f64>,
    /// `"<instance>.<name>"`.
    pub columns: Vec<String>,
    /// One vector per column, aligned with `time`.
    pub values: Vec<Vec<f64>>,
}

/// Object-safe view of a component: its [`Model`] and [`Continuous`] behaviour.
trait Unit {
    fn table(&self) -> &'static [Var];
    fn get(&self, vr: u32) -> Option<Value>;
    fn set(&mut self, vr: u32, v: Value) -> bool;
    fn init(&mut self, ctx: &mut Context) -> Result<(), ModelError>;
    fn outputs(&mut self, t: f64) -> Result<(), ModelError>;
    fn len(&self) -> usize;
    fn read(&self, x: &mut [f64]);
    fn write(&mut self, x: &[f64]);
    fn rates(&mut self, t: f64, dx: &mut [f64]) -> Result<(), ModelError>;
}

impl<M: Continuous> Unit for M {
    fn table(&self) -> &'static [Var] {
        M::Vars::vars()
    }
    fn get(&self, vr: u32) -> Option<Value> {
        self.vars().get(vr)
    }
    fn set(&mut self, vr: u32, v: Value) -> bool {
        self.vars_mut().set(vr, v)
    }
    fn init(&mut self, ctx: &mut Context) -> Result<(), ModelError> {
        self.initialize(ctx)
    }
    fn outputs(&mut self, t: f64) -> Result<(), ModelError> {
        self.update_outputs(t)
    }
    fn len(&self) -> usize {
        Continuous::n_states(self)
    }
    fn read(&self, x: &mut [f64]) {
        self.get_states(x)
    }
    fn write(&mut self, x: &[f64]) {
        self.set_states(x)
    }
    fn rates(&mut self, t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        self.derivatives(t, dx)
    }
}

type Constructor = fn() -> Box<dyn Unit>;

fn unit<M: Continuous>() -> Box<dyn Unit> {
    Box::new(M::new())
}

/// Every component the monolithic reference can assemble.
const REGISTRY: &[(&str, Constructor)] = &[
    (TireRoad::INFO.identifier, unit::<TireRoad>),
    (TunableDamper::INFO.identifier, unit::<TunableDamper>),
    (EmActuator::INFO.identifier, unit::<EmActuator>),
    (SdofBody::INFO.identifier, unit::<SdofBody>),
    (QuarterCarBody::INFO.identifier, unit::<QuarterCarBody>),
    (PitchPlaneBody::INFO.identifier, unit::<PitchPlaneBody>),
    (RollPlaneBody::INFO.identifier, unit::<RollPlaneBody>),
];

/// The model identifiers [`simulate`] accepts.
pub fn models() -> Vec<&'static str> {
    REGISTRY.iter().map(|(id, _)| *id).collect()
}

/// A connected input: its value is the sum over its sources of `factor * value + offset`.
struct SummedInput {
    unit: usize,
    vr: u32,
    sources: Vec<(usize, u32, f64, f64)>,
}

/// One step of the evaluation schedule.
#[derive(Debug, Clone, Copy)]
enum Action {
    /// Recompute the outputs of a unit.
    Update(usize),
    /// Set a connected input (index into `Assembly::inputs`).
    Propagate(usize),
}

/// The instantiated system.
struct Assembly {
    units: Vec<Box<dyn Unit>>,
    names: Vec<String>,
    /// State offsets: unit `u` owns `y[offsets[u]..offsets[u + 1]]`.
    offsets: Vec<usize>,
    inputs: Vec<SummedInput>,
    schedule: Vec<Action>,
    /// The first evaluation error; it stops the integration at the next accepted step.
    error: Option<String>,
}

fn real(v: Option<Value>) -> f64 {
    match v {
        Some(Value::Real(x)) => x,
        Some(Value::Integer(i)) => i as f64,
        Some(Value::Boolean(b)) => f64::from(u8::from(b)),
        None => f64::NAN,
    }
}

impl Assembly {
    /// Evaluate every output and connected input at `(t, y)`.
    fn evaluate(&mut self, t: f64, y: &[f64]) -> Result<(), String> {
        for (u, unit) in self.units.iter_mut().enumerate() {
            unit.write(&y[self.offsets[u]..self.offsets[u + 1]]);
        }
        for &action in &self.schedule {
            match action {
                Action::Update(u) => self.units[u]
                    .outputs(t)
                    .map_err(|e| format!("t = {t} s: component '{}': {}", self.names[u], e.0))?,
                Action::Propagate(i) => {
                    let input = &self.inputs[i];
                    let value = input
                        .sources
                        .iter()
                        .map(|&(s, vr, factor, offset)| {
                            factor * real(self.units[s].get(vr)) + offset
                        })
                        .sum::<f64>();
                    if !value.is_finite() {
                        let var = &self.units[input.unit].table()[input.vr as usize];
                        return Err(format!(
                            "t = {t} s: input '{}.{}' = {value}: not finite",
                            self.names[input.unit], var.name
                        ));
                    }
                    self.units[input.unit].set(input.vr, Value::Real(value));
                }
            }
        }
        Ok(())
    }

    /// The stacked state derivatives at `(t, y)`.
    fn derivatives(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
        self.evaluate(t, y)?;
        for (u, unit) in self.units.iter_mut().enumerate() {
            let slice = &mut dy[self.offsets[u]..self.offsets[u + 1]];
            unit.rates(t, slice)
                .map_err(|e| format!("t = {t} s: component '{}': {}", self.names[u], e.0))?;
            if let Some(k) = slice.iter().position(|d| !d.is_finite()) {
                return Err(format!(
                    "t = {t} s: component '{}': derivative of state {k} = {}: not finite",
                    self.names[u], slice[k]
                ));
            }
        }
        Ok(())
    }
}

/// The assembled ODE for [`StiffIntegrator`] (shared, because the solver's callbacks take
/// `&self` while the components update their variables).
#[derive(Clone)]
struct System {
    assembly: Rc<RefCell<Assembly>>,
    n: usize,
    scale: Vec<f64>,
}

impl StiffSystem for System {
    fn n_states(&self) -> usize {
        self.n
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let mut a = self.assembly.borrow_mut();
        if let Err(e) = a.derivatives(t, y, dy) {
            a.error.get_or_insert(e);
            dy.fill(0.0);
        }
    }
    fn jacobian(&self, t: f64, y: &[f64], jac: &mut [f64]) {
        // Central differences, perturbation 1e-6 * max(|y_j|, 1) (SI units).
        jac.copy_from_slice(&finite_difference_jacobian(self, t, y, &self.scale, 1e-6));
    }
    fn check_state(&self, _t: f64, _y: &[f64]) -> PResult<()> {
        match &self.assembly.borrow().error {
            Some(e) => Err(PhysicsError(e.clone())),
            None => Ok(()),
        }
    }
}

/// Convert a parameter value to the variable's kind; the error names the variable.
fn parameter_value(var: &Var, x: f64, what: &str) -> Result<Value, String> {
    match var.kind {
        Kind::Real => Ok(Value::Real(x)),
        Kind::Integer | Kind::Enumeration(_) => {
            if x.fract() == 0.0 && x.abs() <= i32::MAX as f64 {
                Ok(Value::Integer(x as i32))
            } else {
                Err(format!("{what} = {x}: must be an integer"))
            }
        }
        Kind::Boolean if x == 0.0 || x == 1.0 => Ok(Value::Boolean(x == 1.0)),
        Kind::Boolean => Err(format!("{what} = {x}: a Boolean must be 0 or 1")),
    }
}

/// Instantiate, parameterize and initialize the components, resolve the connections and build
/// the evaluation schedule.
fn assemble(
    components: &[RefComponent],
    connections: &[RefConnection],
    start: f64,
    rtol: f64,
) -> Result<Assembly, String> {
    let mut units: Vec<Box<dyn Unit>> = Vec::new();
    let mut index = HashMap::new();
    for c in components {
        let Some((_, make)) = REGISTRY.iter().find(|(id, _)| *id == c.model) else {
            return Err(format!(
                "component '{}': unknown model '{}' (known: {})",
                c.name,
                c.model,
                models().join(", ")
            ));
        };
        if index.insert(c.name.clone(), units.len()).is_some() {
            return Err(format!("component '{}': instance name used twice", c.name));
        }
        let mut unit = make();
        for (name, x) in &c.parameters {
            let what = format!("parameter '{}.{name}'", c.name);
            let var = unit
                .table()
                .iter()
                .find(|v| v.name == name)
                .ok_or_else(|| format!("{what}: {} has no variable '{name}'", c.model))?;
            if !matches!(var.causality, Causality::Parameter | Causality::Input) {
                return Err(format!(
                    "{what}: is {:?}, only parameters and inputs can be set",
                    var.causality
                ));
            }
            let value = parameter_value(var, *x, &what)?;
            unit.set(var.vr, value);
        }
        let mut log = |s: Severity, msg: &str| {
            if s != Severity::Info {
                eprintln!("monolithic reference: component '{}': {msg}", c.name);
            }
        };
        let mut ctx = Context::new(start, 0.0, rtol, &[], &mut log);
        unit.init(&mut ctx)
            .map_err(|e| format!("component '{}': initialization failed: {}", c.name, e.0))?;
        units.push(unit);
    }
    let names: Vec<String> = components.iter().map(|c| c.name.clone()).collect();
    let lookup = |(inst, var): &(String, String), causality: Causality, role: &str| {
        let &u = index
            .get(inst)
            .ok_or_else(|| format!("connection {role} '{inst}.{var}': no component '{inst}'"))?;
        let v = units[u]
            .table()
            .iter()
            .find(|v| v.name == var)
            .ok_or_else(|| {
                format!(
                    "connection {role} '{inst}.{var}': {} has no variable '{var}'",
                    components[u].model
                )
            })?;
        if v.causality != causality || v.kind != Kind::Real {
            return Err(format!(
                "connection {role} '{inst}.{var}': must be a Real {causality:?}, is a {:?} {:?}",
                v.kind, v.causality
            ));
        }
        Ok((u, v.vr))
    };
    let mut inputs: Vec<SummedInput> = Vec::new();
    for c in connections {
        let (su, svr) = lookup(&c.from, Causality::Output, "from")?;
        let (tu, tvr) = lookup(&c.to, Causality::Input, "to")?;
        if !(c.factor.is_finite() && c.offset.is_finite()) {
            return Err(format!(
                "connection '{}.{}' -> '{}.{}': factor = {}, offset = {}: must be finite",
                c.from.0, c.from.1, c.to.0, c.to.1, c.factor, c.offset
            ));
        }
        let source = (su, svr, c.factor, c.offset);
        match inputs.iter_mut().find(|i| i.unit == tu && i.vr == tvr) {
            Some(i) => i.sources.push(source),
            None => inputs.push(SummedInput {
                unit: tu,
                vr: tvr,
                sources: vec![source],
            }),
        }
    }
    let schedule = schedule(&units, &names, &inputs)?;
    let mut offsets = vec![0];
    for u in &units {
        offsets.push(offsets.last().copied().unwrap_or(0) + u.len());
    }
    Ok(Assembly {
        units,
        names,
        offsets,
        inputs,
        schedule,
        error: None,
    })
}

/// Order the evaluation by the direct-feedthrough graph: nodes are the outputs and the
/// connected inputs; edges run from a source output to the input it feeds and from an input
/// to each output of its component that depends on it directly. A cycle is an algebraic loop.
fn schedule(
    units: &[Box<dyn Unit>],
    names: &[String],
    inputs: &[SummedInput],
) -> Result<Vec<Action>, String> {
    #[derive(Clone, Copy, PartialEq)]
    enum Node {
        Output(usize, u32),
        Input(usize),
    }
    let mut nodes = Vec::new();
    let mut output_node = HashMap::new();
    for (u, unit) in units.iter().enumerate() {
        for v in unit
            .table()
            .iter()
            .filter(|v| v.causality == Causality::Output)
        {
            output_node.insert((u, v.vr), nodes.len());
            nodes.push(Node::Output(u, v.vr));
        }
    }
    let mut succ = vec![Vec::new(); nodes.len() + inputs.len()];
    for (i, input) in inputs.iter().enumerate() {
        let me = nodes.len();
        nodes.push(Node::Input(i));
        for &(s, svr, _, _) in &input.sources {
            succ[output_node[&(s, svr)]].push(me);
        }
        let name = units[input.unit].table()[input.vr as usize].name;
        for v in units[input.unit].table() {
            if v.causality == Causality::Output && v.depends.contains(&name) {
                succ[me].push(output_node[&(input.unit, v.vr)]);
            }
        }
    }
    let mut indegree = vec![0usize; nodes.len()];
    for s in succ.iter().flatten() {
        indegree[*s] += 1;
    }
    let mut queue: VecDeque<usize> = (0..nodes.len()).filter(|&k| indegree[k] == 0).collect();
    let mut order = Vec::with_capacity(nodes.len());
    while let Some(k) = queue.pop_front() {
        order.push(k);
        for &s in &succ[k] {
            indegree[s] -= 1;
            if indegree[s] == 0 {
                queue.push_back(s);
            }
        }
    }
    let label = |k: usize| match nodes[k] {
        Node::Output(u, vr) => format!("{}.{}", names[u], units[u].table()[vr as usize].name),
        Node::Input(i) => {
            let input = &inputs[i];
            let var = units[input.unit].table()[input.vr as usize].name;
            format!("{}.{var}", names[input.unit])
        }
    };
    if order.len() < nodes.len() {
        // Every node left has a predecessor that is left too: walk back until one repeats.
        let mut pred = vec![None; nodes.len()];
        for (k, ss) in succ.iter().enumerate() {
            for &s in ss {
                if indegree[k] > 0 && indegree[s] > 0 {
                    pred[s] = Some(k);
                }
            }
        }
        let mut path = vec![(0..nodes.len()).find(|&k| indegree[k] > 0).unwrap_or(0)];
        while let Some(p) = pred[*path.last().unwrap_or(&0)] {
            if let Some(at) = path.iter().position(|&k| k == p) {
                let mut cycle: Vec<String> = path[at..].iter().rev().map(|&k| label(k)).collect();
                cycle.push(cycle[0].clone());
                return Err(format!(
                    "algebraic loop (not supported by the monolithic reference): {}",
                    cycle.join(" -> ")
                ));
            }
            path.push(p);
        }
        return Err("algebraic loop (internal: cycle not found)".into());
    }
    let mut dirty = vec![true; units.len()];
    let mut actions = Vec::new();
    for k in order {
        match nodes[k] {
            Node::Input(i) => {
                actions.push(Action::Propagate(i));
                dirty[inputs[i].unit] = true;
            }
            Node::Output(u, _) if dirty[u] => {
                actions.push(Action::Update(u));
                dirty[u] = false;
            }
            Node::Output(..) => {}
        }
    }
    // Components whose last inputs arrived after their last output update (or without
    // outputs): update once more so that every variable is current when recorded.
    actions.extend((0..units.len()).filter(|&u| dirty[u]).map(Action::Update));
    Ok(actions)
}

/// Simulate the system from `start` to `stop` at relative tolerance `rtol` (absolute
/// tolerance `rtol` per state, in SI units), recording the variables `record` (`(instance,
/// name)`; empty: every output of every component) every `output_interval` and at `stop`.
pub fn simulate(
    components: &[RefComponent],
    connections: &[RefConnection],
    start: f64,
    stop: f64,
    output_interval: f64,
    rtol: f64,
    record: &[(String, String)],
) -> Result<RefResult, String> {
    if !(start.is_finite() && stop.is_finite() && stop > start) {
        return Err(format!(
            "start = {start}, stop = {stop}: need finite start < stop"
        ));
    }
    if !(output_interval.is_finite() && output_interval > 0.0) {
        return Err(format!("output_interval = {output_interval}: must be > 0"));
    }
    if !(rtol > 0.0 && rtol < 1.0) {
        return Err(format!("rtol = {rtol}: must be in (0, 1)"));
    }
    let assembly = assemble(components, connections, start, rtol)?;
    let mut columns = Vec::new();
    let mut probes = Vec::new();
    let all: Vec<(String, String)>;
    let record = if record.is_empty() {
        all = (assembly.units.iter().zip(&assembly.names))
            .flat_map(|(u, n)| {
                u.table()
                    .iter()
                    .filter(|v| v.causality == Causality::Output)
                    .map(|v| (n.clone(), v.name.to_string()))
            })
            .collect();
        &all
    } else {
        record
    };
    for (inst, name) in record {
        let u = assembly
            .names
            .iter()
            .position(|n| n == inst)
            .ok_or_else(|| format!("record '{inst}.{name}': no component '{inst}'"))?;
        let v = assembly.units[u]
            .table()
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| {
                format!(
                    "record '{inst}.{name}': {} has no variable '{name}'",
                    components[u].model
                )
            })?;
        probes.push((u, v.vr));
        columns.push(format!("{inst}.{name}"));
    }
    let n = *assembly.offsets.last().unwrap_or(&0);
    let mut y0 = vec![0.0; n];
    for (u, unit) in assembly.units.iter().enumerate() {
        unit.read(&mut y0[assembly.offsets[u]..assembly.offsets[u + 1]]);
    }
    let shared = Rc::new(RefCell::new(assembly));
    let mut integrator = match n {
        0 => None,
        _ => {
            let system = System {
                assembly: shared.clone(),
                n,
                scale: vec![1.0; n],
            };
            let options = StiffOptions {
                method: StiffMethod::Rodas4,
                ..StiffOptions::new(rtol, vec![1.0; n])
            };
            Some(StiffIntegrator::<System>::new(system, start, &y0, options).map_err(|e| e.0)?)
        }
    };
    let mut result = RefResult {
        time: Vec::new(),
        columns,
        values: vec![Vec::new(); probes.len()],
    };
    let steps = ((stop - start) / output_interval * (1.0 + 1e-12)).floor() as usize;
    let mut times: Vec<f64> = (0..=steps)
        .map(|k| start + k as f64 * output_interval)
        .collect();
    if stop - times[steps] > 1e-9 * output_interval {
        times.push(stop);
    }
    for &t in &times {
        let y = match &mut integrator {
            Some(integ) if t > integ.t() => {
                integ.advance(t).map_err(|e| e.0)?;
                integ.y().to_vec()
            }
            Some(integ) => integ.y().to_vec(),
            None => Vec::new(),
        };
        let mut a = shared.borrow_mut();
        a.evaluate(t, &y)?;
        result.time.push(t);
        for (column, &(u, vr)) in result.values.iter_mut().zip(&probes) {
            column.push(real(a.units[u].get(vr)));
        }
    }
    Ok(result)
}
