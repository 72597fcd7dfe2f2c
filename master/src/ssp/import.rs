//! `cosim run SYSTEM.ssp`: an SSP 1.0 archive (ours or another tool's) as a
//! [`SystemFile`] on the master's own engine.
//!
//! Read: one flat `ssd:System` of FMU components; their connectors (checked against the
//! FMUs: the variable exists, the type agrees); parameter bindings of components and of
//! the system (inline `ssv:ParameterSet` or an external `.ssv` file in the archive, with
//! `prefix`); connections with an optional `ssc:LinearTransformation`;
//! `ssd:DefaultExperiment`; the step from `cosim`'s annotation, else libcosim's
//! `osp:FixedStepAlgorithm`, else OMSimulator's `FixedStepMaster`; `cosim`'s annotation
//! for everything else of the master (absent in other tools' archives: Jacobi, inputs held,
//! every output recorded). Annotations of other vendors are skipped.
//!
//! Refused, each naming the element and its line: nested systems, connections to the
//! system's own connectors, signal dictionaries, parameter mappings, transformations other
//! than linear, components that are not FMUs, `ssv:String` values, an archive entry whose
//! path leaves the archive (`../`, absolute), a missing FMU. Only the FMUs are written to
//! disk, into a temporary directory that lives as long as the [`Archive`].

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

use super::xml::{self, Node};
use super::{FMU_TYPE, OMS_TYPE, OSP_TYPE, SSD, VENDOR_TYPE};
use crate::model::Kind;
use crate::system::{
    Algorithm, ComponentSpec, ConnectionSpec, CouplingSpec, ExperimentSpec, LoopMethod, LoopSpec,
    RecordingSpec, Sources, SystemFile, Value,
};
use crate::{Error, Fmu};

/// An imported archive: the system, and the directory its FMUs were extracted to.
pub struct Archive {
    pub file: SystemFile,
    /// Parameters the archive sets on variables the FMU does not have (SSP: "ignored if no
    /// matching variable is found"), and other things skipped, for the user.
    pub warnings: Vec<String>,
    /// JSON path of each part of `file` -> where it came from in the archive.
    locations: Vec<(String, String)>,
    /// Per connection: `suppressUnitConversion="true"` (the master runs no unit conversion,
    /// so a connection between different units without it is refused).
    suppress_unit_conversion: Vec<bool>,
    dir: tempfile::TempDir,
}

fn fail(path: &Path, m: impl std::fmt::Display) -> Error {
    Error::new("ssp", "import", format!("{}: {m}", path.display()))
}

/// `SystemStructure.ssd line 12, ssd:Connection`: where an element is.
fn at(file: &str, n: &Node) -> String {
    format!("{file} line {}, {}", n.line, n.name)
}

impl Archive {
    /// An error of the system's validation (which names JSON paths such as
    /// `$.connections[2].to`) with the paths replaced by the archive's elements.
    pub fn locate(&self, mut e: Error) -> Error {
        // Longest first, so that `$.components[1].parameters.k` wins over `$.components[1]`.
        for (json, loc) in self.locations.iter().rev() {
            if e.message.contains(json.as_str()) {
                e.message = e.message.replacen(json.as_str(), loc, 1);
                break;
            }
        }
        e
    }

    /// Refuse a connection between variables of different units unless the archive says
    /// `suppressUnitConversion="true"`: SSP asks the master to convert, and `cosim` does not.
    pub fn check_units(&self, sys: &crate::System) -> Result<(), Error> {
        for (i, l) in sys.links.iter().enumerate() {
            let unit = |p: crate::system::Port| {
                sys.fmus[p.component].info.variables[p.variable]
                    .unit
                    .clone()
            };
            if let (Some(a), Some(b)) = (unit(l.from[0]), unit(l.to))
                && a != b
                && !self
                    .suppress_unit_conversion
                    .get(i)
                    .copied()
                    .unwrap_or(false)
            {
                return Err(self.locate(Error::new(
                    "ssp",
                    "import",
                    format!(
                        "$.connections[{i}]: from unit {a} to unit {b}: cosim converts no \
                         units; set suppressUnitConversion=\"true\" to pass the value unchanged"
                    ),
                )));
            }
        }
        Ok(())
    }

    /// The directory the FMUs were extracted to (removed when the archive is dropped).
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }
}

/// The archive-relative path `source`, refused when it leaves the archive.
fn inside(source: &str) -> Option<PathBuf> {
    let p = Path::new(source);
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::Normal(x) => out.push(x),
            Component::CurDir => {}
            _ => return None,
        }
    }
    (!out.as_os_str().is_empty()).then_some(out)
}

struct Zip {
    path: PathBuf,
    zip: zip::ZipArchive<std::fs::File>,
}

impl Zip {
    fn open(path: &Path) -> Result<Zip, Error> {
        let file = std::fs::File::open(path).map_err(|e| fail(path, e))?;
        let zip = zip::ZipArchive::new(file)
            .map_err(|e| fail(path, format!("not an SSP archive (a zip file): {e}")))?;
        for i in 0..zip.len() {
            let name = zip.name_for_index(i).unwrap_or_default();
            if inside(name).is_none() || name.contains('\\') {
                return Err(fail(
                    path,
                    format!("archive entry \"{name}\" leaves the archive's directory; refused"),
                ));
            }
        }
        Ok(Zip {
            path: path.to_owned(),
            zip,
        })
    }

    /// The entry at archive path `name` (normalized), if any.
    fn entry_name(&self, name: &Path) -> Option<String> {
        self.zip
            .file_names()
            .find(|n| inside(n).as_deref() == Some(name))
            .map(str::to_owned)
    }

    fn read_text(&mut self, name: &Path, what: &str) -> Result<String, Error> {
        let entry = self.entry_name(name).ok_or_else(|| {
            fail(
                &self.path,
                format!("{what}: no {} in the archive", name.display()),
            )
        })?;
        let mut text = String::new();
        self.zip
            .by_name(&entry)
            .map_err(|e| fail(&self.path, e))?
            .read_to_string(&mut text)
            .map_err(|e| fail(&self.path, format!("{}: {e}", name.display())))?;
        Ok(text)
    }

    fn extract(&mut self, name: &Path, to: &Path) -> Result<(), Error> {
        let entry = self
            .entry_name(name)
            .ok_or_else(|| fail(&self.path, format!("no {} in the archive", name.display())))?;
        let mut r = self.zip.by_name(&entry).map_err(|e| fail(&self.path, e))?;
        let mut w = std::fs::File::create(to).map_err(|e| fail(to, e))?;
        std::io::copy(&mut r, &mut w).map_err(|e| fail(to, e))?;
        Ok(())
    }
}

fn number(n: &Node, key: &str, file: &str) -> Result<Option<f64>, String> {
    match n.attr(key) {
        None => Ok(None),
        Some(s) => s
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .map(Some)
            .ok_or_else(|| format!("{}: {key}=\"{s}\" is not a finite number", at(file, n))),
    }
}

fn integer(n: &Node, key: &str, file: &str) -> Result<Option<u32>, String> {
    match n.attr(key) {
        None => Ok(None),
        Some(s) => s
            .trim()
            .parse::<u32>()
            .map(Some)
            .map_err(|_| format!("{}: {key}=\"{s}\" is not a count", at(file, n))),
    }
}

/// The parameters of one `ssv:ParameterSet` (element `set` of `file`): name -> value.
fn parameter_set(set: &Node, file: &str) -> Result<Vec<(String, Value, String)>, String> {
    let mut out = Vec::new();
    let Some(params) = set.child("Parameters") else {
        return Ok(out);
    };
    for p in params.all("Parameter") {
        let name = p
            .attr("name")
            .ok_or_else(|| format!("{}: no name", at(file, p)))?;
        let v = p
            .children
            .iter()
            .find(|c| c.name != "Annotations")
            .ok_or_else(|| format!("{}: parameter {name} has no value", at(file, p)))?;
        let text = v
            .attr("value")
            .ok_or_else(|| format!("{}: parameter {name}: no value attribute", at(file, v)))?;
        let bad = |ty: &str| format!("{}: parameter {name}: \"{text}\" is not {ty}", at(file, v));
        let value = match v.name.as_str() {
            "Real" => Value::Number(
                text.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| bad("a finite number"))?,
            ),
            "Integer" => {
                Value::Number(text.trim().parse::<i32>().map_err(|_| bad("an integer"))? as f64)
            }
            "Boolean" => Value::Bool(match text.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad("a Boolean")),
            }),
            "Enumeration" => Value::Text(text.to_owned()),
            other => {
                return Err(format!(
                    "{}: parameter {name}: ssv:{other} values are not supported",
                    at(file, v)
                ));
            }
        };
        out.push((name.to_owned(), value, at(file, p)));
    }
    Ok(out)
}

/// The parameters of the `ssd:ParameterBindings` of `element`: inline sets and external
/// `.ssv` files, names with the binding's `prefix` removed.
fn bindings(element: &Node, zip: &mut Zip) -> Result<Vec<(String, Value, String)>, Error> {
    let zpath = zip.path.clone();
    let err = |m: String| fail(&zpath, m);
    let mut out = Vec::new();
    let Some(bs) = element.child("ParameterBindings") else {
        return Ok(out);
    };
    for b in bs.all("ParameterBinding") {
        if b.child("ParameterMapping").is_some() {
            return Err(err(format!(
                "{}: ssd:ParameterMapping is not supported (name the FMU variables in the parameter set)",
                at(SSD, b)
            )));
        }
        let mut sets = Vec::new();
        if let Some(src) = b.attr("source") {
            let p = inside(src).ok_or_else(|| {
                err(format!(
                    "{}: source \"{src}\" leaves the archive",
                    at(SSD, b)
                ))
            })?;
            let file = p.display().to_string();
            let text = zip.read_text(&p, &at(SSD, b))?;
            let root = xml::parse(&text).map_err(|m| err(format!("{file}: {m}")))?;
            if root.name != "ParameterSet" {
                return Err(err(format!(
                    "{file}: the root is {}, not ssv:ParameterSet",
                    root.name
                )));
            }
            sets.extend(parameter_set(&root, &file).map_err(err)?);
        }
        if let Some(v) = b.child("ParameterValues") {
            for s in v.all("ParameterSet") {
                sets.extend(parameter_set(s, SSD).map_err(err)?);
            }
        }
        let prefix = b.attr("prefix").unwrap_or("");
        for (name, value, loc) in sets {
            let name = name.strip_prefix(prefix).unwrap_or(&name).to_owned();
            out.push((name, value, loc));
        }
    }
    Ok(out)
}

/// Read the archive at `path`.
pub fn import(path: &Path) -> Result<Archive, Error> {
    let mut zip = Zip::open(path)?;
    let err = |m: String| fail(path, m);
    let text = zip.read_text(Path::new(SSD), "the system")?;
    let root = xml::parse(&text).map_err(|m| err(format!("{SSD}: {m}")))?;
    if root.name != "SystemStructureDescription" {
        return Err(err(format!(
            "{SSD}: the root element is {}, not ssd:SystemStructureDescription",
            root.name
        )));
    }
    match root.attr("version") {
        Some(v) if v.starts_with("1.") || v.starts_with("2.") => {}
        v => {
            return Err(err(format!(
                "{}: version {v:?}: cosim reads SSP 1.0 (and the same subset of 2.0)",
                at(SSD, &root)
            )));
        }
    }
    let system = root
        .child("System")
        .ok_or_else(|| err(format!("{SSD}: no ssd:System")))?;
    let mut locations = vec![("$.components".to_owned(), at(SSD, system))];
    let mut warnings = Vec::new();
    let dir = tempfile::Builder::new()
        .prefix("cosim-ssp-")
        .tempdir()
        .map_err(|e| err(format!("temporary directory: {e}")))?;

    // Components.
    let mut components = Vec::new();
    let mut fmus = Vec::new();
    let mut declared: Vec<Vec<String>> = Vec::new();
    let mut extracted: BTreeMap<PathBuf, PathBuf> = BTreeMap::new();
    let empty = Node {
        name: String::new(),
        attrs: Vec::new(),
        children: Vec::new(),
        line: 0,
    };
    for el in system.child("Elements").unwrap_or(&empty).children.iter() {
        match el.name.as_str() {
            "Component" => {}
            "System" => {
                return Err(err(format!(
                    "{}: nested systems are not supported (cosim runs one flat system)",
                    at(SSD, el)
                )));
            }
            other => {
                return Err(err(format!(
                    "{}: ssd:{other} is not supported",
                    at(SSD, el)
                )));
            }
        }
        let i = components.len();
        let name = el
            .attr("name")
            .ok_or_else(|| err(format!("{}: no name", at(SSD, el))))?;
        let source = el
            .attr("source")
            .ok_or_else(|| err(format!("{}: component {name}: no source", at(SSD, el))))?;
        let ty = el.attr("type").unwrap_or(FMU_TYPE);
        if ty != FMU_TYPE {
            return Err(err(format!(
                "{}: component {name}: type \"{ty}\": cosim runs FMUs ({FMU_TYPE})",
                at(SSD, el)
            )));
        }
        let rel = inside(source).ok_or_else(|| {
            err(format!(
                "{}: component {name}: source \"{source}\" leaves the archive",
                at(SSD, el)
            ))
        })?;
        let file = match extracted.get(&rel) {
            Some(f) => f.clone(),
            None => {
                if zip.entry_name(&rel).is_none() {
                    return Err(err(format!(
                        "{}: component {name}: {source}: no such file in the archive",
                        at(SSD, el)
                    )));
                }
                let f = dir.path().join(format!(
                    "{}-{}",
                    extracted.len(),
                    rel.file_name().unwrap_or_default().to_string_lossy()
                ));
                zip.extract(&rel, &f)?;
                extracted.insert(rel.clone(), f.clone());
                f
            }
        };
        let fmu = Fmu::open(&file).map_err(|mut e| {
            e.message = format!(
                "{}: component {name} ({source}): {}",
                at(SSD, el),
                e.message
            );
            e
        })?;
        // Declared connectors, checked against the FMU below.
        let mut conns = Vec::new();
        if let Some(cs) = el.child("Connectors") {
            for c in cs.all("Connector") {
                let cname = c
                    .attr("name")
                    .ok_or_else(|| err(format!("{}: no name", at(SSD, c))))?;
                let ty = c
                    .children
                    .iter()
                    .find(|t| {
                        matches!(
                            t.name.as_str(),
                            "Real" | "Integer" | "Boolean" | "String" | "Enumeration" | "Binary"
                        )
                    })
                    .map(|t| t.name.as_str());
                conns.push((cname.to_owned(), ty, at(SSD, c)));
            }
        }
        for (cname, ty, loc) in &conns {
            let v = fmu.info.variable(cname).ok_or_else(|| {
                err(format!(
                    "{loc}: connector \"{cname}\" of {name}: {} has no variable named \"{cname}\"",
                    fmu.info.model_identifier
                ))
            })?;
            let agrees = matches!(
                (*ty, v.kind),
                (None, _)
                    | (Some("Real"), Kind::Real)
                    | (Some("Integer"), Kind::Integer | Kind::Enumeration)
                    | (Some("Enumeration"), Kind::Enumeration)
                    | (Some("Boolean"), Kind::Boolean)
                    | (Some("String"), Kind::String)
            );
            if !agrees {
                return Err(err(format!(
                    "{loc}: connector \"{cname}\" of {name} is ssc:{}, but {} is {} in {}",
                    ty.unwrap_or(""),
                    cname,
                    v.kind.as_str(),
                    fmu.info.model_identifier
                )));
            }
        }
        let mut parameters = BTreeMap::new();
        for (k, v, loc) in bindings(el, &mut zip)? {
            if fmu.info.variable(&k).is_none() {
                warnings.push(format!(
                    "{loc}: {name} ({}) has no variable \"{k}\"; the parameter is ignored (SSP 1.0, 5.3.3)",
                    fmu.info.model_identifier
                ));
                continue;
            }
            locations.push((
                format!("$.components[{i}].parameters.{k}"),
                format!("{loc} ({k})"),
            ));
            parameters.insert(k, v);
        }
        locations.push((
            format!("$.components[{i}]"),
            format!("{}, component {name}", at(SSD, el)),
        ));
        declared.push(conns.into_iter().map(|(n, _, _)| n).collect());
        components.push(ComponentSpec {
            name: name.to_owned(),
            fmu: file.display().to_string(),
            fmi: None,
            parameters,
            step_multiple: 1,
        });
        fmus.push(fmu);
    }
    // System-level bindings: `component.variable` names.
    for (k, v, loc) in bindings(system, &mut zip)? {
        let hit = k.split_once('.').and_then(|(c, var)| {
            let i = components.iter().position(|s| s.name == c)?;
            fmus[i].info.variable(var).map(|_| (i, var.to_owned()))
        });
        match hit {
            Some((i, var)) => {
                locations.push((
                    format!("$.components[{i}].parameters.{var}"),
                    format!("{loc} ({k})"),
                ));
                components[i].parameters.insert(var, v);
            }
            None => warnings.push(format!(
                "{loc}: \"{k}\" names no variable of a component; the parameter is ignored"
            )),
        }
    }

    // Connections.
    let mut connections = Vec::new();
    let mut suppress_unit_conversion = Vec::new();
    if let Some(cs) = system.child("Connections") {
        for c in cs.all("Connection") {
            let i = connections.len();
            let loc = at(SSD, c);
            let get = |k: &str| c.attr(k).filter(|s| !s.is_empty());
            let (Some(se), Some(ee)) = (get("startElement"), get("endElement")) else {
                return Err(err(format!(
                    "{loc}: a connection to the system's own connectors: cosim runs one flat \
                     system of components"
                )));
            };
            let (sc, ec) = match (get("startConnector"), get("endConnector")) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(err(format!(
                        "{loc}: startConnector and endConnector are needed"
                    )));
                }
            };
            for (e, k) in [(se, sc), (ee, ec)] {
                let Some(ci) = components.iter().position(|s| s.name == e) else {
                    return Err(err(format!("{loc}: no component named \"{e}\"")));
                };
                if !declared[ci].is_empty() && !declared[ci].iter().any(|n| n == k) {
                    return Err(err(format!(
                        "{loc}: component {e} declares no connector \"{k}\""
                    )));
                }
            }
            let (mut factor, mut offset) = (1.0, 0.0);
            for t in &c.children {
                match t.name.as_str() {
                    "LinearTransformation" => {
                        factor = number(t, "factor", SSD).map_err(err)?.unwrap_or(1.0);
                        offset = number(t, "offset", SSD).map_err(err)?.unwrap_or(0.0);
                    }
                    "BooleanMappingTransformation"
                    | "IntegerMappingTransformation"
                    | "EnumerationMappingTransformation" => {
                        return Err(err(format!(
                            "{}: ssc:{} is not supported (only ssc:LinearTransformation)",
                            at(SSD, t),
                            t.name
                        )));
                    }
                    _ => {}
                }
            }
            locations.push((
                format!("$.connections[{i}]"),
                format!("{loc} {se}.{sc} -> {ee}.{ec}"),
            ));
            suppress_unit_conversion.push(c.attr("suppressUnitConversion") == Some("true"));
            connections.push(ConnectionSpec {
                from: Sources::One(format!("{se}.{sc}")),
                to: format!("{ee}.{ec}"),
                factor,
                offset,
            });
        }
    }

    // The experiment.
    let de = root.child("DefaultExperiment");
    let de_loc = de.map(|d| at(SSD, d)).unwrap_or_else(|| SSD.to_owned());
    locations.push(("$.experiment".into(), de_loc.clone()));
    let start = match de {
        Some(d) => number(d, "startTime", SSD).map_err(err)?.unwrap_or(0.0),
        None => 0.0,
    };
    let stop = match de {
        Some(d) => number(d, "stopTime", SSD).map_err(err)?,
        None => None,
    }
    .ok_or_else(|| err(format!("{de_loc}: no stopTime (ssd:DefaultExperiment)")))?;
    let annotations = |n: Option<&'_ Node>, ty: &str| -> Option<Node> {
        n?.child("Annotations")?
            .all("Annotation")
            .find(|a| a.attr("type") == Some(ty))
            .and_then(|a| a.children.first().cloned())
    };
    let vendor = annotations(Some(system), VENDOR_TYPE);
    let osp_step = annotations(de, OSP_TYPE)
        .and_then(|a| a.child("FixedStepAlgorithm").cloned())
        .map(|n| number(&n, "baseStepSize", SSD))
        .transpose()
        .map_err(err)?
        .flatten();
    let oms = annotations(Some(system), OMS_TYPE).and_then(|a| {
        a.child("SimulationInformation")
            .or(Some(&a).filter(|a| a.name == "SimulationInformation"))
            .and_then(|s| s.child("FixedStepMaster"))
            .cloned()
    });
    let oms_step = oms
        .as_ref()
        .map(|n| number(n, "stepSize", SSD))
        .transpose()
        .map_err(err)?
        .flatten();
    let oms_tol = oms
        .as_ref()
        .map(|n| number(n, "relativeTolerance", SSD))
        .transpose()
        .map_err(err)?
        .flatten()
        .filter(|t| *t > 0.0);
    let mut experiment = ExperimentSpec {
        start,
        stop,
        step: 0.0,
        algorithm: Algorithm::Jacobi,
        order: None,
        extrapolation: 0,
        tolerance: oms_tol,
        algebraic_loops: LoopSpec::default(),
        coupling: None,
    };
    let mut recording = RecordingSpec::default();
    let mut step = osp_step.or(oms_step);
    if let Some(m) = &vendor {
        let f = |m: String| err(m);
        let loc = at(SSD, m);
        locations.push(("$.experiment".into(), loc.clone()));
        locations.push(("$.recording".into(), loc.clone()));
        step = number(m, "step", SSD).map_err(f)?.or(step);
        experiment.algorithm = match m.attr("algorithm") {
            None | Some("jacobi") => Algorithm::Jacobi,
            Some("gauss-seidel") => Algorithm::GaussSeidel,
            Some(a) => {
                return Err(err(format!(
                    "{loc}: algorithm \"{a}\": jacobi or gauss-seidel"
                )));
            }
        };
        experiment.extrapolation = integer(m, "extrapolation", SSD).map_err(f)?.unwrap_or(0) as u8;
        experiment.order = m
            .attr("order")
            .map(|o| o.split_whitespace().map(str::to_owned).collect());
        experiment.tolerance = number(m, "tolerance", SSD).map_err(f)?;
        if let Some(l) = m.child("AlgebraicLoops") {
            let d = LoopSpec::default();
            experiment.algebraic_loops = LoopSpec {
                method: match l.attr("method") {
                    None | Some("off") => LoopMethod::Off,
                    Some("fixed-point") => LoopMethod::FixedPoint,
                    Some("newton") => LoopMethod::Newton,
                    Some(x) => return Err(err(format!("{}: method \"{x}\"", at(SSD, l)))),
                },
                relaxation: number(l, "relaxation", SSD)
                    .map_err(f)?
                    .unwrap_or(d.relaxation),
                tolerance: number(l, "tolerance", SSD)
                    .map_err(f)?
                    .unwrap_or(d.tolerance),
                max_iterations: integer(l, "max_iterations", SSD)
                    .map_err(f)?
                    .unwrap_or(d.max_iterations),
            };
        }
        if let Some(c) = m.child("Coupling") {
            experiment.coupling = Some(CouplingSpec {
                tolerance: number(c, "tolerance", SSD).map_err(f)?.unwrap_or(1e-8),
                max_iterations: integer(c, "max_iterations", SSD).map_err(f)?.unwrap_or(20),
            });
        }
        for c in m.all("Component") {
            let name = c.attr("name").unwrap_or("");
            let comp = components
                .iter_mut()
                .find(|s| s.name == name)
                .ok_or_else(|| err(format!("{}: no component named \"{name}\"", at(SSD, c))))?;
            comp.step_multiple = integer(c, "step_multiple", SSD).map_err(f)?.unwrap_or(1);
        }
        if let Some(r) = m.child("Recording") {
            recording = RecordingSpec {
                variables: r
                    .attr("variables")
                    .map(|v| v.split_whitespace().map(str::to_owned).collect()),
                interval: number(r, "interval", SSD).map_err(f)?,
                decimation: integer(r, "decimation", SSD).map_err(f)?,
                csv: r.attr("csv").map(str::to_owned),
            };
        }
    }
    experiment.step = step.ok_or_else(|| {
        err(format!(
            "{de_loc}: no step size: give osp:FixedStepAlgorithm baseStepSize (libcosim's \
             annotation of ssd:DefaultExperiment) or OMSimulator's FixedStepMaster stepSize"
        ))
    })?;
    locations.sort_by_key(|(j, _)| j.len());
    let archive = Archive {
        file: SystemFile {
            components,
            connections,
            experiment,
            recording,
        },
        warnings,
        locations,
        suppress_unit_conversion,
        dir,
    };
    // The checks of the JSON format that need no FMU, located in the archive.
    archive.file.check().map_err(|e| archive.locate(e))?;
    Ok(archive)
}
