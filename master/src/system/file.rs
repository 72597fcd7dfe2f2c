//! The system file as serde reads it ([`SystemFile`]) and its checks that need no FMU.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::Error;
use crate::model::FmiVersion;

fn one() -> f64 {
    1.0
}
fn one_u() -> u32 {
    1
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemFile {
    pub components: Vec<ComponentSpec>,
    #[serde(default)]
    pub connections: Vec<ConnectionSpec>,
    pub experiment: ExperimentSpec,
    #[serde(default)]
    pub recording: RecordingSpec,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentSpec {
    /// Instance name (letters, digits, `_`; no `.`).
    pub name: String,
    /// A path ending in `.fmu`, relative to the JSON file, or a model identifier found as
    /// `<Id>.fmu` in the workspace's FMU directory (see `fmu_dirs`; `fmi3/<Id>.fmu` there
    /// with `"fmi": "3.0"`).
    pub fmu: String,
    /// The FMI version: picks the FMU of a model identifier (2.0 when absent); for a path,
    /// the version the file must be (any when absent).
    #[serde(default)]
    pub fmi: Option<FmiVersion>,
    /// Start values by variable name, set before initialization.
    #[serde(default)]
    pub parameters: BTreeMap<String, Value>,
    /// This component steps every `step_multiple` communication steps (multi-rate).
    #[serde(default = "one_u")]
    pub step_multiple: u32,
}

/// A parameter value: a number, a Boolean, or an enumeration item name.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum Value {
    Number(f64),
    Bool(bool),
    Text(String),
}

impl Value {
    pub fn text(&self) -> String {
        match self {
            Value::Number(x) => x.to_string(),
            Value::Bool(b) => b.to_string(),
            Value::Text(s) => s.clone(),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum Sources {
    One(String),
    Sum(Vec<String>),
}

/// `to = factor * (sum of from) + offset` (the SSP linear transformation).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSpec {
    pub from: Sources,
    pub to: String,
    #[serde(default = "one")]
    pub factor: f64,
    #[serde(default)]
    pub offset: f64,
}

impl ConnectionSpec {
    pub fn sources(&self) -> Vec<&str> {
        match &self.from {
            Sources::One(s) => vec![s.as_str()],
            Sources::Sum(v) => v.iter().map(String::as_str).collect(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    #[default]
    Jacobi,
    GaussSeidel,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LoopMethod {
    #[default]
    Off,
    FixedPoint,
    Newton,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopSpec {
    #[serde(default)]
    pub method: LoopMethod,
    /// Relaxation factor of the fixed-point iteration, in (0, 1].
    #[serde(default = "one")]
    pub relaxation: f64,
    /// Converged when every residual is at most `tolerance * (1 + |value|)`.
    #[serde(default = "loop_tol")]
    pub tolerance: f64,
    #[serde(default = "loop_iter")]
    pub max_iterations: u32,
}

fn loop_tol() -> f64 {
    1e-10
}
fn loop_iter() -> u32 {
    50
}

impl Default for LoopSpec {
    fn default() -> Self {
        LoopSpec {
            method: LoopMethod::Off,
            relaxation: 1.0,
            tolerance: loop_tol(),
            max_iterations: loop_iter(),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentSpec {
    #[serde(default)]
    pub start: f64,
    pub stop: f64,
    /// Communication step.
    pub step: f64,
    #[serde(default)]
    pub algorithm: Algorithm,
    /// Gauss-Seidel order (instance names); derived from the connections when absent.
    #[serde(default)]
    pub order: Option<Vec<String>>,
    /// Input extrapolation order, 0 or 1.
    #[serde(default)]
    pub extrapolation: u8,
    /// Passed to `fmi2SetupExperiment`.
    #[serde(default)]
    pub tolerance: Option<f64>,
    #[serde(default)]
    pub algebraic_loops: LoopSpec,
    /// Iterative (strong) coupling with rollback (Jacobi, single rate, FMUs that can get
    /// and set their state).
    #[serde(default)]
    pub coupling: Option<CouplingSpec>,
}

/// Each step is repeated from the saved states with the inputs interpolated between the
/// sources' outputs at both ends of the step, until no linked output changes by more than
/// `tolerance * (1 + |value|)`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingSpec {
    #[serde(default = "coupling_tol")]
    pub tolerance: f64,
    #[serde(default = "coupling_iter")]
    pub max_iterations: u32,
}

fn coupling_tol() -> f64 {
    1e-8
}
fn coupling_iter() -> u32 {
    20
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordingSpec {
    /// `instance.variable` names; default: every output of every component.
    #[serde(default)]
    pub variables: Option<Vec<String>>,
    /// Output interval (a multiple of the step); excludes `decimation`.
    #[serde(default)]
    pub interval: Option<f64>,
    /// Record every `decimation`-th communication point.
    #[serde(default)]
    pub decimation: Option<u32>,
    /// CSV path, relative to the JSON file (the CLI's `--out` overrides it).
    #[serde(default)]
    pub csv: Option<String>,
}

pub(super) fn invalid(path: &str, message: impl std::fmt::Display) -> Error {
    Error::new("system", "validate", format!("{path}: {message}"))
}

/// `"inst.var"` split at the first `.` (variable names may contain dots).
pub fn split_name(s: &str) -> Option<(&str, &str)> {
    s.split_once('.')
        .filter(|(a, b)| !a.is_empty() && !b.is_empty())
}

impl SystemFile {
    /// Parse and validate JSON text. Every error names the JSON path it concerns.
    pub fn parse(text: &str) -> Result<SystemFile, Error> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let file: SystemFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            invalid(&format!("$.{path}").replace("$..", "$."), e.inner())
        })?;
        file.check()?;
        Ok(file)
    }

    pub fn index(&self, name: &str) -> Option<usize> {
        self.components.iter().position(|c| c.name == name)
    }

    /// Take the FMUs of version `v` for every component named by model identifier (the
    /// `--fmi` option: a whole system with the 3.0 FMUs); paths to `.fmu` files stay.
    pub fn use_fmi(&mut self, v: FmiVersion) {
        for c in &mut self.components {
            if !c.fmu.ends_with(".fmu") {
                c.fmi = Some(v);
            }
        }
    }

    /// The checks that need no FMU.
    pub fn check(&self) -> Result<(), Error> {
        if self.components.is_empty() {
            return Err(invalid("$.components", "at least one component is needed"));
        }
        for (i, c) in self.components.iter().enumerate() {
            let p = format!("$.components[{i}]");
            if c.name.is_empty()
                || !c
                    .name
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
            {
                return Err(invalid(
                    &format!("{p}.name"),
                    format!("\"{}\": use letters, digits and _", c.name),
                ));
            }
            if self.index(&c.name) != Some(i) {
                return Err(invalid(
                    &format!("{p}.name"),
                    format!("component \"{}\" is declared twice", c.name),
                ));
            }
            if c.step_multiple == 0 {
                return Err(invalid(&format!("{p}.step_multiple"), "must be at least 1"));
            }
            for (k, v) in &c.parameters {
                if matches!(v, Value::Number(x) if !x.is_finite()) {
                    return Err(invalid(&format!("{p}.parameters.{k}"), "not finite"));
                }
            }
        }
        let endpoint = |path: String, s: &str| -> Result<(), Error> {
            let (inst, _) = split_name(s)
                .ok_or_else(|| invalid(&path, format!("\"{s}\": expected instance.variable")))?;
            if self.index(inst).is_none() {
                return Err(invalid(
                    &path,
                    format!("\"{s}\": unknown component \"{inst}\""),
                ));
            }
            Ok(())
        };
        for (i, c) in self.connections.iter().enumerate() {
            let p = format!("$.connections[{i}]");
            let sources = c.sources();
            if sources.is_empty() {
                return Err(invalid(&format!("{p}.from"), "empty sum"));
            }
            for (j, s) in sources.iter().enumerate() {
                let q = match c.from {
                    Sources::One(_) => format!("{p}.from"),
                    Sources::Sum(_) => format!("{p}.from[{j}]"),
                };
                endpoint(q, s)?;
            }
            endpoint(format!("{p}.to"), &c.to)?;
            for (k, x) in [("factor", c.factor), ("offset", c.offset)] {
                if !x.is_finite() {
                    return Err(invalid(&format!("{p}.{k}"), "not finite"));
                }
            }
            if let Some(j) = self.connections[..i].iter().position(|d| d.to == c.to) {
                return Err(invalid(
                    &format!("{p}.to"),
                    format!(
                        "{} is already driven by $.connections[{j}]; to add several outputs, \
                         list them in one connection's \"from\"",
                        c.to
                    ),
                ));
            }
        }
        let e = &self.experiment;
        let p = "$.experiment";
        if !e.start.is_finite() {
            return Err(invalid(&format!("{p}.start"), "not finite"));
        }
        if !(e.stop.is_finite() && e.stop > e.start) {
            return Err(invalid(
                &format!("{p}.stop"),
                format!(
                    "{}: must be finite and greater than start {}",
                    e.stop, e.start
                ),
            ));
        }
        if !(e.step.is_finite() && e.step > 0.0) {
            return Err(invalid(
                &format!("{p}.step"),
                format!("{}: must be positive", e.step),
            ));
        }
        if e.extrapolation > 1 {
            return Err(invalid(
                &format!("{p}.extrapolation"),
                format!("{}: must be 0 or 1", e.extrapolation),
            ));
        }
        if let Some(t) = e.tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return Err(invalid(&format!("{p}.tolerance"), "must be positive"));
        }
        if let Some(order) = &e.order {
            for (i, n) in order.iter().enumerate() {
                if self.index(n).is_none() {
                    return Err(invalid(
                        &format!("{p}.order[{i}]"),
                        format!("unknown component \"{n}\""),
                    ));
                }
                if order[..i].contains(n) {
                    return Err(invalid(
                        &format!("{p}.order[{i}]"),
                        format!("\"{n}\" twice"),
                    ));
                }
            }
            if let Some(c) = self.components.iter().find(|c| !order.contains(&c.name)) {
                return Err(invalid(
                    &format!("{p}.order"),
                    format!("component \"{}\" is missing", c.name),
                ));
            }
        }
        let l = &e.algebraic_loops;
        if !(l.relaxation > 0.0 && l.relaxation <= 1.0) {
            return Err(invalid(
                &format!("{p}.algebraic_loops.relaxation"),
                "must be in (0, 1]",
            ));
        }
        if !(l.tolerance.is_finite() && l.tolerance > 0.0) {
            return Err(invalid(
                &format!("{p}.algebraic_loops.tolerance"),
                "must be positive",
            ));
        }
        if l.max_iterations == 0 {
            return Err(invalid(
                &format!("{p}.algebraic_loops.max_iterations"),
                "must be at least 1",
            ));
        }
        if let Some(c) = &e.coupling {
            let q = "$.experiment.coupling";
            if !(c.tolerance.is_finite() && c.tolerance > 0.0) {
                return Err(invalid(&format!("{q}.tolerance"), "must be positive"));
            }
            if c.max_iterations == 0 {
                return Err(invalid(
                    &format!("{q}.max_iterations"),
                    "must be at least 1",
                ));
            }
            if e.algorithm != Algorithm::Jacobi {
                return Err(invalid(q, "iterative coupling needs algorithm \"jacobi\""));
            }
            if let Some((i, _)) = self
                .components
                .iter()
                .enumerate()
                .find(|(_, c)| c.step_multiple != 1)
            {
                return Err(invalid(
                    &format!("$.components[{i}].step_multiple"),
                    "iterative coupling needs a single rate (step_multiple 1)",
                ));
            }
        }
        let r = &self.recording;
        if let Some(vars) = &r.variables {
            for (i, v) in vars.iter().enumerate() {
                endpoint(format!("$.recording.variables[{i}]"), v)?;
            }
        }
        if r.interval.is_some() && r.decimation.is_some() {
            return Err(invalid(
                "$.recording",
                "give either interval or decimation, not both",
            ));
        }
        if r.decimation == Some(0) {
            return Err(invalid("$.recording.decimation", "must be at least 1"));
        }
        Ok(())
    }
}
