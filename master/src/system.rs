//! System descriptions: several FMUs, their connections, the experiment and the recording,
//! read from JSON (format and JSON Schema: `docs/system-format.md`).
//!
//! [`SystemFile`] is the file as serde reads it; [`SystemFile::parse`] rejects unknown
//! fields, wrong types and out-of-range values with the JSON path of the offending value
//! (`$.connections[2].to`), before any FMU is touched. [`System::load`] then reads each
//! FMU's model description (unzipping only: no library is loaded, no instance made) and
//! checks every name, causality and type against it, and the graph of direct feedthrough
//! for algebraic loops. A [`System`] is built once and run any number of times
//! ([`System::run`]), each run with its own FMU instances and optional overrides.
//!
//! Why serde plus explicit checks rather than a JSON Schema crate: `jsonschema` brings
//! in a regex engine, an HTTP stack for remote `$ref`s and a few dozen crates (minutes of
//! build on the 2-core machine) for a schema of a dozen objects, and its errors still
//! could not say "no variable named x_q in QuarterCarBody". The schema in the docs is the
//! specification; `tests/system.rs` checks it against the same files with Python's
//! `jsonschema` so that the two cannot drift apart.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::model::{Causality, FmiVersion, Kind, ModelInfo};
use crate::{Error, Fmu};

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

fn invalid(path: &str, message: impl std::fmt::Display) -> Error {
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

/// One end of a connection, resolved: component index and variable index in its FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Port {
    pub component: usize,
    pub variable: usize,
}

/// A connection resolved against the model descriptions.
#[derive(Debug, Clone)]
pub struct Link {
    pub from: Vec<Port>,
    pub to: Port,
    pub kind: Kind,
    pub factor: f64,
    pub offset: f64,
}

/// A validated system with its FMUs opened (model descriptions read), ready to run.
pub struct System {
    pub file: SystemFile,
    /// Directory of the JSON file (relative paths start there).
    pub base: PathBuf,
    /// One per component (components with the same FMU share it).
    pub fmus: Vec<std::sync::Arc<Fmu>>,
    /// The `.fmu` file of each component, as resolved.
    fmu_paths: Vec<PathBuf>,
    pub links: Vec<Link>,
    /// Gauss-Seidel stepping order (component indices).
    pub order: Vec<usize>,
    /// Links whose input lies on a cycle of direct feedthrough (solved by iteration).
    pub loop_links: Vec<usize>,
    /// The SSP archive the system was read from, whose extracted FMUs it runs.
    pub archive: Option<std::sync::Arc<crate::ssp::Archive>>,
}

/// The FMU directory of the workspace the master was built in ([`crate::fmu_dir`]: it
/// honours `$CARGO_TARGET_DIR`, as `cargo xtask fmus` does).
pub fn workspace_fmu_dir() -> PathBuf {
    crate::fmu_dir::fmu_dir(&Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
}

/// The FMI 3.0 FMUs of the workspace the master was built in (`fmi3/` in
/// [`workspace_fmu_dir`]).
pub fn workspace_fmu3_dir() -> PathBuf {
    crate::fmu_dir::fmu3_dir(&Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
}

/// The workspace's `<id>.fmu` of FMI version `v` ([`workspace_fmu_dir`] or
/// [`workspace_fmu3_dir`]), for the tests and benchmarks that open one FMU.
pub fn workspace_fmu(v: FmiVersion, id: &str) -> PathBuf {
    match v {
        FmiVersion::V2 => workspace_fmu_dir(),
        FmiVersion::V3 => workspace_fmu3_dir(),
    }
    .join(format!("{id}.fmu"))
}

/// Where `<Id>.fmu` is looked for: the workspace's FMU directory first when
/// `$CARGO_TARGET_DIR` names it, then `target/fmus` beside the JSON file's ancestors, then
/// the workspace's.
fn fmu_dirs(base: &Path) -> Vec<PathBuf> {
    let workspace = workspace_fmu_dir();
    let explicit = std::env::var_os("CARGO_TARGET_DIR").map(|_| workspace.clone());
    let mut dirs: Vec<PathBuf> = explicit.into_iter().collect();
    dirs.extend(
        base.ancestors()
            .map(|a| a.join("target/fmus"))
            .filter(|d| d.is_dir()),
    );
    dirs.push(workspace);
    dirs
}

impl System {
    /// Read, validate and resolve `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<System, Error> {
        System::load_with(path, None)
    }

    /// [`System::load`], with the FMUs of version `fmi` for the components named by model
    /// identifier ([`SystemFile::use_fmi`]) when given.
    pub fn load_with(path: impl AsRef<Path>, fmi: Option<FmiVersion>) -> Result<System, Error> {
        let path = path.as_ref();
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp"))
        {
            return System::load_ssp(path, fmi);
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::new("system", "read", format!("{}: {e}", path.display())))?;
        let mut file = SystemFile::parse(&text).map_err(|mut e| {
            e.message = format!("{}: {}", path.display(), e.message);
            e
        })?;
        if let Some(v) = fmi {
            file.use_fmi(v);
        }
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        System::new(file, base)
    }

    /// An SSP archive ([`crate::ssp::import`]): its FMUs are extracted to a temporary
    /// directory that lives as long as the system; errors name the archive's elements.
    fn load_ssp(path: &Path, fmi: Option<FmiVersion>) -> Result<System, Error> {
        if let Some(v) = fmi {
            return Err(Error::new(
                "system",
                "--fmi",
                format!(
                    "{}: an SSP archive carries its FMUs; --fmi {v} picks FMUs by model \
                     identifier in a JSON system",
                    path.display()
                ),
            ));
        }
        let archive = crate::ssp::import(path)?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let mut sys = System::new(archive.file.clone(), base).map_err(|e| {
            let mut e = archive.locate(e);
            e.message = format!("{}: {}", path.display(), e.message);
            e
        })?;
        archive.check_units(&sys).map_err(|mut e| {
            e.message = format!("{}: {}", path.display(), e.message);
            e
        })?;
        sys.archive = Some(std::sync::Arc::new(archive));
        Ok(sys)
    }

    pub fn new(file: SystemFile, base: PathBuf) -> Result<System, Error> {
        file.check()?;
        let dirs = fmu_dirs(&base);
        let mut opened: HashMap<PathBuf, std::sync::Arc<Fmu>> = HashMap::new();
        let mut fmus = Vec::new();
        let mut fmu_paths = Vec::new();
        for (i, c) in file.components.iter().enumerate() {
            // The FMI 3.0 FMUs are packaged beside the 2.0 ones, in `fmi3/`.
            let sub = match c.fmi {
                Some(FmiVersion::V3) => "fmi3",
                _ => "",
            };
            let p = if c.fmu.ends_with(".fmu") {
                base.join(&c.fmu)
            } else {
                dirs.iter()
                    .map(|d| d.join(sub).join(format!("{}.fmu", c.fmu)))
                    .find(|p| p.exists())
                    .ok_or_else(|| {
                        invalid(
                            &format!("$.components[{i}].fmu"),
                            format!(
                                "no {}.fmu in {} (run `cargo xtask fmus`)",
                                c.fmu,
                                dirs.iter()
                                    .map(|d| d.join(sub).display().to_string())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        )
                    })?
            };
            fmu_paths.push(p.clone());
            let fmu = match opened.get(&p) {
                Some(f) => f.clone(),
                None => {
                    if !p.exists() {
                        return Err(invalid(
                            &format!("$.components[{i}].fmu"),
                            format!("{}: no such file", p.display()),
                        ));
                    }
                    let f = std::sync::Arc::new(Fmu::open(&p)?);
                    opened.insert(p, f.clone());
                    f
                }
            };
            if let Some(v) = c.fmi
                && v != fmu.version()
            {
                return Err(invalid(
                    &format!("$.components[{i}].fmi"),
                    format!(
                        "\"{v}\", but {} is an FMI {} FMU",
                        fmu_paths[i].display(),
                        fmu.version()
                    ),
                ));
            }
            for k in c.parameters.keys() {
                if fmu.info.variable(k).is_none() {
                    return Err(invalid(
                        &format!("$.components[{i}].parameters.{k}"),
                        format!("{} ({}) has no variable named \"{k}\"", c.name, c.fmu),
                    ));
                }
            }
            if file.experiment.coupling.is_some() && !fmu.info.can_get_and_set_fmu_state {
                return Err(invalid(
                    &format!("$.components[{i}].fmu"),
                    format!("{}: iterative coupling needs canGetAndSetFMUstate", c.fmu),
                ));
            }
            fmus.push(fmu);
        }
        let info = |c: usize| -> &ModelInfo { &fmus[c].info };
        let resolve = |path: String, s: &str| -> Result<Port, Error> {
            let (inst, var) = split_name(s).expect("checked");
            let component = file.index(inst).expect("checked");
            let variable = info(component)
                .variables
                .iter()
                .position(|v| v.name == var)
                .ok_or_else(|| {
                    invalid(
                        &path,
                        format!(
                            "\"{s}\": {inst} ({}) has no variable named \"{var}\"",
                            file.components[component].fmu
                        ),
                    )
                })?;
            Ok(Port {
                component,
                variable,
            })
        };
        let mut links = Vec::new();
        for (i, c) in file.connections.iter().enumerate() {
            let p = format!("$.connections[{i}]");
            let to = resolve(format!("{p}.to"), &c.to)?;
            let tv = &info(to.component).variables[to.variable];
            if tv.causality != Causality::Input {
                return Err(invalid(
                    &format!("{p}.to"),
                    format!("{} is not an input (causality {})", c.to, tv.causality),
                ));
            }
            let mut from = Vec::new();
            let sources = c.sources();
            for (j, s) in sources.iter().enumerate() {
                let q = match c.from {
                    Sources::One(_) => format!("{p}.from"),
                    Sources::Sum(_) => format!("{p}.from[{j}]"),
                };
                let port = resolve(q.clone(), s)?;
                let v = &info(port.component).variables[port.variable];
                if v.causality != Causality::Output {
                    return Err(invalid(
                        &q,
                        format!("{s} is not an output (causality {})", v.causality),
                    ));
                }
                let int = |k: Kind| {
                    if k == Kind::Enumeration {
                        Kind::Integer
                    } else {
                        k
                    }
                };
                if int(v.kind) != int(tv.kind) {
                    return Err(invalid(
                        &q,
                        format!(
                            "type mismatch: {s} is {}, {} is {}",
                            v.kind.as_str(),
                            c.to,
                            tv.kind.as_str()
                        ),
                    ));
                }
                from.push(port);
            }
            if tv.kind == Kind::String {
                return Err(invalid(&p, "String connections are not supported"));
            }
            if tv.kind != Kind::Real && (sources.len() > 1 || c.factor != 1.0 || c.offset != 0.0) {
                return Err(invalid(
                    &p,
                    format!(
                        "{} is {}: sums, factor and offset need Real variables",
                        c.to,
                        tv.kind.as_str()
                    ),
                ));
            }
            links.push(Link {
                from,
                to,
                kind: tv.kind,
                factor: c.factor,
                offset: c.offset,
            });
        }
        if let Some(vars) = &file.recording.variables {
            for (i, v) in vars.iter().enumerate() {
                resolve(format!("$.recording.variables[{i}]"), v)?;
            }
        }
        let n = file.components.len();
        let order = match &file.experiment.order {
            Some(o) => o.iter().map(|s| file.index(s).expect("checked")).collect(),
            None => derive_order(n, &links),
        };
        let mut sys = System {
            file,
            base,
            fmus,
            fmu_paths,
            links,
            order,
            loop_links: Vec::new(),
            archive: None,
        };
        let (loop_links, cycle) = sys.feedthrough_loops();
        if let Some(cycle) = cycle
            && sys.file.experiment.algebraic_loops.method == LoopMethod::Off
        {
            return Err(invalid(
                "$.connections",
                format!(
                    "algebraic loop (a cycle of direct feedthrough): {cycle}; set \
                     experiment.algebraic_loops.method to \"fixed-point\" or \"newton\""
                ),
            ));
        }
        sys.loop_links = loop_links;
        Ok(sys)
    }

    /// The `.fmu` file of each component (a worker running this system needs them).
    pub fn fmu_paths(&self) -> &[PathBuf] {
        &self.fmu_paths
    }

    pub fn port_name(&self, p: Port) -> String {
        format!(
            "{}.{}",
            self.file.components[p.component].name,
            self.fmus[p.component].info.variables[p.variable].name
        )
    }

    /// The links whose input is on a cycle of direct feedthrough, and one such cycle named
    /// `a.y -> b.u -> b.y -> a.u -> a.y`. Nodes are ports; edges go from each source
    /// output to the input it drives, and from an input to every output of the same
    /// component that depends on it directly (`ModelStructure/Outputs`).
    fn feedthrough_loops(&self) -> (Vec<usize>, Option<String>) {
        let mut ids: BTreeMap<Port, usize> = BTreeMap::new();
        let mut ports = Vec::new();
        let mut id = |p: Port, ports: &mut Vec<Port>| {
            *ids.entry(p).or_insert_with(|| {
                ports.push(p);
                ports.len() - 1
            })
        };
        let mut edges: Vec<(usize, usize)> = Vec::new();
        for l in &self.links {
            let t = id(l.to, &mut ports);
            for &f in &l.from {
                let s = id(f, &mut ports);
                edges.push((s, t));
            }
        }
        // input -> outputs that feed through (only outputs used by some link matter).
        let snapshot = ports.clone();
        for &u in &snapshot {
            let info = &self.fmus[u.component].info;
            if info.variables[u.variable].causality != Causality::Input {
                continue;
            }
            for &y in &snapshot {
                let v = &info.variables[y.variable];
                if y.component == u.component
                    && v.causality == Causality::Output
                    && v.dependencies
                        .as_ref()
                        .is_none_or(|d| d.contains(&u.variable))
                {
                    edges.push((ids[&u], ids[&y]));
                }
            }
        }
        let n = ports.len();
        let mut adj = vec![Vec::new(); n];
        for &(a, b) in &edges {
            adj[a].push(b);
        }
        let scc = tarjan(&adj);
        let mut size = vec![0usize; n];
        for &c in &scc {
            size[c] += 1;
        }
        let on_cycle = |v: usize| size[scc[v]] > 1 || adj[v].contains(&v);
        let loop_links = self
            .links
            .iter()
            .enumerate()
            .filter(|(_, l)| on_cycle(ids[&l.to]))
            .map(|(i, _)| i)
            .collect();
        let cycle = (0..n).find(|&v| on_cycle(v)).map(|start| {
            // Breadth-first within the component back to `start`.
            let mut prev = vec![usize::MAX; n];
            let mut queue = std::collections::VecDeque::from([start]);
            let mut end = start;
            'bfs: while let Some(v) = queue.pop_front() {
                for &w in &adj[v] {
                    if scc[w] != scc[start] {
                        continue;
                    }
                    if w == start {
                        end = v;
                        break 'bfs;
                    }
                    if prev[w] == usize::MAX {
                        prev[w] = v;
                        queue.push_back(w);
                    }
                }
            }
            let mut path = vec![start];
            let mut v = end;
            while v != start {
                path.push(v);
                v = prev[v];
            }
            path[1..].reverse();
            path.push(start);
            path.iter()
                .map(|&v| self.port_name(ports[v]))
                .collect::<Vec<_>>()
                .join(" -> ")
        });
        (loop_links, cycle)
    }
}

/// The strongly connected component of each vertex: `comp[v]`, by petgraph's Tarjan.
fn tarjan(adj: &[Vec<usize>]) -> Vec<usize> {
    let mut g = petgraph::Graph::<(), ()>::with_capacity(adj.len(), 0);
    let nodes: Vec<_> = (0..adj.len()).map(|_| g.add_node(())).collect();
    for (v, out) in adj.iter().enumerate() {
        for &w in out {
            g.add_edge(nodes[v], nodes[w], ());
        }
    }
    let mut comp = vec![0; adj.len()];
    for (c, members) in petgraph::algo::tarjan_scc(&g).iter().enumerate() {
        for m in members {
            comp[m.index()] = c;
        }
    }
    comp
}

/// A Gauss-Seidel order from the connections: repeatedly take the first (in declaration
/// order) component all of whose sources are already placed; when every remaining one
/// waits on another (a cycle), take the one with the fewest unplaced sources. Written here
/// rather than petgraph's `toposort`: that one fails on a cycle, where this order must still
/// exist (the loop is iterated), and its order does not follow the file's declaration order.
fn derive_order(n: usize, links: &[Link]) -> Vec<usize> {
    let mut placed = vec![false; n];
    let mut order = Vec::new();
    while order.len() < n {
        let waiting = |c: usize| {
            let mut srcs: Vec<usize> = links
                .iter()
                .filter(|l| l.to.component == c)
                .flat_map(|l| l.from.iter().map(|p| p.component))
                .filter(|&s| s != c && !placed[s])
                .collect();
            srcs.sort_unstable();
            srcs.dedup();
            srcs.len()
        };
        let next = (0..n)
            .filter(|&c| !placed[c])
            .min_by_key(|&c| (waiting(c), c))
            .expect("some left");
        placed[next] = true;
        order.push(next);
    }
    order
}
