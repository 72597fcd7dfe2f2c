//! `cosim export-ssp`: a [`System`] as an SSP 1.0 archive that OMSimulator, libcosim and
//! FMPy run unchanged, and that `cosim run` runs to the same CSV, byte for byte, as the
//! JSON it came from (`docs/ssp.md`).
//!
//! What is written, in the subset the three masters accept:
//! - `version="1.0"`, the literal prefixes `ssd:`, `ssc:`, `ssv:`, one flat `ssd:System`;
//! - every component `type="application/x-fmu-sharedlibrary"`,
//!   `source="resources/<Id>.fmu"` (components sharing an FMU share the file);
//! - connectors, each typed (`ssc:Real` with its unit, `ssc:Integer`, `ssc:Boolean`;
//!   enumerations as `ssc:Integer`, since libcosim aborts on `ssc:Enumeration`): every
//!   output, every connected input, every parameter the system sets. Unconnected inputs
//!   get none: FMPy drives every input connector (with 0 where unconnected);
//! - the parameters as one inline `ssv:ParameterSet` per component (libcosim ignores
//!   system-level bindings), values written so that they parse back to the same double;
//! - `ssd:DefaultExperiment` with libcosim's `osp:FixedStepAlgorithm` step, OMSimulator's
//!   `FixedStepMaster` as the first annotation of the system (it reads only the first),
//!   then `cosim`'s own settings; `ssd:Units` from the FMUs' unit definitions.
//!
//! Refused, with the JSON path: a sum of outputs into one input (SSP 1.0 allows one
//! connection per input) and `factor`/`offset` (`ssc:LinearTransformation`, which
//! OMSimulator and FMPy ignore, so the archive would run differently there), names SSP
//! does not allow. The archive is written to a temporary file beside the output and renamed
//! into place: on an error nothing is left behind.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use quick_xml::escape::escape;

use super::xml;
use super::{
    FMU_TYPE, NAMESPACES, OMS_NS, OMS_TYPE, OSP_NS, OSP_TYPE, SSD, VENDOR_NS, VENDOR_TYPE,
    valid_name,
};
use crate::model::{Causality, Kind, ModelInfo, Variable};
use crate::system::{Algorithm, LoopMethod, Sources, Value};
use crate::{Error, System};

fn refuse(path: &str, m: impl std::fmt::Display) -> Error {
    Error::new("export-ssp", "export", format!("{path}: {m}"))
}

/// An SSD element being written: `<name a="v" ...>` and its children, or `/>` when it has
/// none. Attribute values are escaped.
struct El {
    text: String,
    depth: usize,
}

impl El {
    fn open(&mut self, name: &str, attrs: &[(&str, String)], empty: bool) {
        let pad = "  ".repeat(self.depth);
        let _ = write!(self.text, "{pad}<{name}");
        for (k, v) in attrs {
            let _ = write!(self.text, " {k}=\"{}\"", escape(v.as_str()));
        }
        if empty {
            self.text.push_str("/>\n");
        } else {
            self.text.push_str(">\n");
            self.depth += 1;
        }
    }

    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.open(name, attrs, true);
    }

    fn start(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.open(name, attrs, false);
    }

    fn end(&mut self, name: &str) {
        self.depth -= 1;
        let pad = "  ".repeat(self.depth);
        let _ = writeln!(self.text, "{pad}</{name}>");
    }
}

/// A double written so that it parses back to the same value (Rust's shortest
/// round-trip form, with an exponent for very large and small magnitudes), valid as
/// `xs:double`.
pub(crate) fn real_text(x: f64) -> String {
    format!("{x:?}")
}

/// The SSC type element of a variable (`ssc:Real` with its unit, ...).
fn type_element(
    v: &Variable,
    units: &BTreeMap<String, Vec<(String, String)>>,
) -> (&'static str, Vec<(&'static str, String)>) {
    match v.kind {
        Kind::Real => {
            let attrs = v
                .unit
                .iter()
                .filter(|u| units.contains_key(*u))
                .map(|u| ("unit", u.clone()))
                .collect();
            ("ssc:Real", attrs)
        }
        Kind::Integer | Kind::Enumeration => ("ssc:Integer", Vec::new()),
        Kind::Boolean => ("ssc:Boolean", Vec::new()),
        Kind::String => ("ssc:String", Vec::new()),
        // SSP 1.0 has no clock type: clocks are left out of the connectors.
        Kind::Binary | Kind::Clock => ("ssc:Binary", Vec::new()),
    }
}

/// The `UnitDefinitions` of an FMU's `modelDescription.xml`: unit name to the attributes
/// of its `BaseUnit` (the same names, `kg m s A K mol cd rad factor offset`, in FMI and
/// SSC).
fn unit_definitions(fmu: &Path) -> Result<BTreeMap<String, Vec<(String, String)>>, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut text = String::new();
    std::io::Read::read_to_string(
        &mut zip
            .by_name("modelDescription.xml")
            .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?,
        &mut text,
    )
    .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
    let root =
        xml::parse(&text).map_err(|e| format!("{}: modelDescription.xml {e}", fmu.display()))?;
    let mut out = BTreeMap::new();
    if let Some(defs) = root.child("UnitDefinitions") {
        for u in defs.all("Unit") {
            if let (Some(name), Some(base)) = (u.attr("name"), u.child("BaseUnit")) {
                out.insert(name.to_owned(), base.attrs.clone());
            }
        }
    }
    Ok(out)
}

/// The name of the system in the SSD: the file stem with every character SSP does not
/// allow replaced by `_` (and `S` before a leading non-letter).
pub fn system_name(json: &Path) -> String {
    let stem = json
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut s: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !s.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
        s.insert(0, 'S');
    }
    s
}

/// A parameter of `c` as the SSV element that carries it: `("ssv:Real", "0.00251")`.
fn parameter_value(
    info: &ModelInfo,
    var: &Variable,
    v: &Value,
    path: &str,
) -> Result<(&'static str, String), Error> {
    let bad = |m: String| refuse(path, m);
    Ok(match (var.kind, v) {
        (Kind::Real, Value::Number(x)) => ("ssv:Real", real_text(*x)),
        (Kind::Integer | Kind::Enumeration, Value::Number(x)) => {
            if x.fract() != 0.0 || x.abs() > i32::MAX as f64 {
                return Err(bad(format!("{x} is not an integer")));
            }
            ("ssv:Integer", format!("{}", *x as i32))
        }
        (Kind::Enumeration, Value::Text(item)) => {
            let items = var
                .declared_type
                .as_ref()
                .and_then(|d| info.enumerations.get(d));
            let n = items
                .and_then(|items| items.iter().find(|(n, _)| n == item))
                .map(|(_, n)| *n)
                .ok_or_else(|| bad(format!("\"{item}\" is not an item of the enumeration")))?;
            ("ssv:Integer", n.to_string())
        }
        (Kind::Boolean, Value::Bool(b)) => ("ssv:Boolean", b.to_string()),
        (Kind::Boolean, Value::Number(x)) if *x == 0.0 || *x == 1.0 => {
            ("ssv:Boolean", (*x == 1.0).to_string())
        }
        (k, v) => {
            return Err(bad(format!(
                "{} is {}, the value {v:?} is not one",
                var.name,
                k.as_str()
            )));
        }
    })
}

/// Export `sys` (read from `json`) to the archive `out`. Returns notes for the user: the
/// settings kept only in `cosim`'s annotation, which the other masters do not apply.
pub fn export(sys: &System, json: &Path, out: &Path) -> Result<Vec<String>, Error> {
    let f = &sys.file;
    let mut notes = Vec::new();
    for (i, c) in f.components.iter().enumerate() {
        if !valid_name(&c.name) {
            return Err(refuse(
                &format!("$.components[{i}].name"),
                format!(
                    "\"{}\": SSP names must match [A-Za-z][A-Za-z0-9_]* (OMSimulator rejects others)",
                    c.name
                ),
            ));
        }
    }
    // Connections: one source each, no transformation.
    let mut connected: Vec<Vec<usize>> = vec![Vec::new(); f.components.len()];
    for (i, (c, l)) in f.connections.iter().zip(&sys.links).enumerate() {
        let p = format!("$.connections[{i}]");
        if let Sources::Sum(v) = &c.from
            && v.len() > 1
        {
            return Err(refuse(
                &format!("{p}.from"),
                format!(
                    "a sum of {} outputs into {}: SSP 1.0 allows one connection per input; \
                     add the outputs in a component of the system",
                    v.len(),
                    c.to
                ),
            ));
        }
        for (k, x, neutral) in [("factor", c.factor, 1.0), ("offset", c.offset, 0.0)] {
            if x != neutral {
                return Err(refuse(
                    &format!("{p}.{k}"),
                    format!(
                        "{k} {x}: SSP's ssc:LinearTransformation carries it, but OMSimulator \
                         and FMPy ignore it, so the archive would run differently there; \
                         scale the variable inside a component"
                    ),
                ));
            }
        }
        connected[l.to.component].push(l.to.variable);
    }
    let e = &f.experiment;
    if e.algorithm == Algorithm::GaussSeidel {
        notes.push("$.experiment.algorithm \"gauss-seidel\"".into());
    }
    if e.extrapolation != 0 {
        notes.push(format!("$.experiment.extrapolation {}", e.extrapolation));
    }
    if e.algebraic_loops.method != LoopMethod::Off {
        notes.push("$.experiment.algebraic_loops".into());
    }
    if e.coupling.is_some() {
        notes.push("$.experiment.coupling".into());
    }
    for (i, c) in f.components.iter().enumerate() {
        if c.step_multiple != 1 {
            notes.push(format!(
                "$.components[{i}].step_multiple {}",
                c.step_multiple
            ));
        }
    }

    // resources/<Id>.fmu, one per FMU file; a second FMU with the same identifier (the
    // 3.0 build beside the 2.0 one) gets a suffix.
    let mut resources: Vec<(PathBuf, String)> = Vec::new();
    let mut source_of = Vec::new();
    for (p, fmu) in sys.fmu_paths().iter().zip(&sys.fmus) {
        let name = match resources.iter().find(|(q, _)| q == p) {
            Some((_, n)) => n.clone(),
            None => {
                let id = &fmu.info.model_identifier;
                let mut n = format!("resources/{id}.fmu");
                let mut k = 2;
                while resources.iter().any(|(_, m)| *m == n) {
                    n = format!("resources/{id}_{k}.fmu");
                    k += 1;
                }
                resources.push((p.clone(), n.clone()));
                n
            }
        };
        source_of.push(name);
    }
    let mut units: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
    for (p, _) in &resources {
        for (k, v) in unit_definitions(p).map_err(|m| Error::new("export-ssp", "read units", m))? {
            units.entry(k).or_insert(v);
        }
    }

    let mut w = El {
        text: String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"),
        depth: 0,
    };
    let mut root_attrs: Vec<(&str, String)> = NAMESPACES
        .iter()
        .chain([&OMS_NS, &OSP_NS, &VENDOR_NS])
        .map(|(k, v)| (*k, (*v).to_owned()))
        .collect();
    let name = system_name(json);
    root_attrs.push(("name", name.clone()));
    root_attrs.push(("version", "1.0".into()));
    w.start("ssd:SystemStructureDescription", &root_attrs);
    w.start("ssd:System", &[("name", name)]);
    w.start("ssd:Elements", &[]);
    let mut used_units = std::collections::BTreeSet::new();
    for (i, (c, fmu)) in f.components.iter().zip(&sys.fmus).enumerate() {
        let info = &fmu.info;
        w.start(
            "ssd:Component",
            &[
                ("name", c.name.clone()),
                ("type", FMU_TYPE.into()),
                ("source", source_of[i].clone()),
            ],
        );
        let connectors: Vec<&Variable> = info
            .variables
            .iter()
            .enumerate()
            .filter(|(j, v)| match v.causality {
                Causality::Output => true,
                Causality::Input => connected[i].contains(j),
                Causality::Parameter | Causality::CalculatedParameter => {
                    c.parameters.contains_key(&v.name)
                }
                _ => false,
            } && v.kind != Kind::Clock)
            .map(|(_, v)| v)
            .collect();
        if !connectors.is_empty() {
            w.start("ssd:Connectors", &[]);
            for v in connectors {
                let kind = match v.causality {
                    Causality::Output => "output",
                    Causality::Input => "input",
                    Causality::CalculatedParameter => "calculatedParameter",
                    _ => "parameter",
                };
                w.start(
                    "ssd:Connector",
                    &[("name", v.name.clone()), ("kind", kind.into())],
                );
                let (ty, attrs) = type_element(v, &units);
                if let Some((_, u)) = attrs.first() {
                    used_units.insert(u.clone());
                }
                w.empty(ty, &attrs);
                w.end("ssd:Connector");
            }
            w.end("ssd:Connectors");
        }
        if !c.parameters.is_empty() {
            w.start("ssd:ParameterBindings", &[]);
            w.start("ssd:ParameterBinding", &[]);
            w.start("ssd:ParameterValues", &[]);
            w.start(
                "ssv:ParameterSet",
                &[("version", "1.0".into()), ("name", c.name.clone())],
            );
            w.start("ssv:Parameters", &[]);
            for (k, v) in &c.parameters {
                let path = format!("$.components[{i}].parameters.{k}");
                let var = info
                    .variable(k)
                    .ok_or_else(|| refuse(&path, "no such variable"))?;
                let (ty, text) = parameter_value(info, var, v, &path)?;
                w.start("ssv:Parameter", &[("name", k.clone())]);
                w.empty(ty, &[("value", text)]);
                w.end("ssv:Parameter");
            }
            w.end("ssv:Parameters");
            w.end("ssv:ParameterSet");
            w.end("ssd:ParameterValues");
            w.end("ssd:ParameterBinding");
            w.end("ssd:ParameterBindings");
        }
        w.end("ssd:Component");
    }
    w.end("ssd:Elements");
    if !sys.links.is_empty() {
        w.start("ssd:Connections", &[]);
        for l in &sys.links {
            let end = |p: crate::system::Port| {
                (
                    f.components[p.component].name.clone(),
                    sys.fmus[p.component].info.variables[p.variable]
                        .name
                        .clone(),
                )
            };
            let (se, sc) = end(l.from[0]);
            let (ee, ec) = end(l.to);
            let mut attrs = vec![
                ("startElement", se),
                ("startConnector", sc),
                ("endElement", ee),
                ("endConnector", ec),
            ];
            // The JSON passes values unchanged between variables of different units; SSP
            // asks the master to convert unless told not to.
            let unit =
                |p: crate::system::Port| &sys.fmus[p.component].info.variables[p.variable].unit;
            if let (Some(a), Some(b)) = (unit(l.from[0]), unit(l.to))
                && a != b
            {
                attrs.push(("suppressUnitConversion", "true".into()));
            }
            w.empty("ssd:Connection", &attrs);
        }
        w.end("ssd:Connections");
    }
    // OMSimulator reads only the first annotation of the block: its own comes first. Its
    // FMUs get `relativeTolerance` whether or not the system gives one, and ours reject a
    // tolerance of 0; without one, the smallest default tolerance of the components.
    let tolerance = e.tolerance.unwrap_or_else(|| {
        sys.fmus
            .iter()
            .filter_map(|f| f.info.default_experiment.2)
            .fold(f64::INFINITY, f64::min)
    });
    let tolerance = if tolerance.is_finite() {
        tolerance
    } else {
        1e-6
    };
    w.start("ssd:Annotations", &[]);
    w.start("ssc:Annotation", &[("type", OMS_TYPE.into())]);
    w.start("oms:Annotations", &[]);
    w.start("oms:SimulationInformation", &[]);
    w.empty(
        "oms:FixedStepMaster",
        &[
            ("description", "oms-ma".into()),
            ("stepSize", real_text(e.step)),
            ("relativeTolerance", real_text(tolerance)),
        ],
    );
    w.end("oms:SimulationInformation");
    w.end("oms:Annotations");
    w.end("ssc:Annotation");
    write_vendor(&mut w, sys);
    w.end("ssd:Annotations");
    w.end("ssd:System");
    let used: Vec<_> = used_units.iter().collect();
    if !used.is_empty() {
        w.start("ssd:Units", &[]);
        for u in used {
            w.start("ssc:Unit", &[("name", u.clone())]);
            let attrs: Vec<(&str, String)> = units[u]
                .iter()
                .map(|(k, v)| (k.as_str(), v.clone()))
                .collect();
            w.empty("ssc:BaseUnit", &attrs);
            w.end("ssc:Unit");
        }
        w.end("ssd:Units");
    }
    w.start(
        "ssd:DefaultExperiment",
        &[
            ("startTime", real_text(e.start)),
            ("stopTime", real_text(e.stop)),
        ],
    );
    w.start("ssd:Annotations", &[]);
    w.start("ssc:Annotation", &[("type", OSP_TYPE.into())]);
    w.start("osp:Algorithm", &[]);
    w.empty(
        "osp:FixedStepAlgorithm",
        &[("baseStepSize", real_text(e.step))],
    );
    w.end("osp:Algorithm");
    w.end("ssc:Annotation");
    w.end("ssd:Annotations");
    w.end("ssd:DefaultExperiment");
    w.end("ssd:SystemStructureDescription");

    write_archive(out, &w.text, &resources)?;
    Ok(notes)
}

/// `cosim`'s annotation: everything of `experiment`, the multi-rate `step_multiple`s and
/// `recording` that SSP has no element for, read back by [`super::import`].
fn write_vendor(w: &mut El, sys: &System) {
    let f = &sys.file;
    let e = &f.experiment;
    w.start("ssc:Annotation", &[("type", VENDOR_TYPE.into())]);
    let mut attrs = vec![
        ("step", real_text(e.step)),
        (
            "algorithm",
            match e.algorithm {
                Algorithm::Jacobi => "jacobi",
                Algorithm::GaussSeidel => "gauss-seidel",
            }
            .into(),
        ),
        ("extrapolation", e.extrapolation.to_string()),
    ];
    if let Some(o) = &e.order {
        attrs.push(("order", o.join(" ")));
    }
    if let Some(t) = e.tolerance {
        attrs.push(("tolerance", real_text(t)));
    }
    w.start("cosim:Master", &attrs);
    let l = &e.algebraic_loops;
    w.empty(
        "cosim:AlgebraicLoops",
        &[
            (
                "method",
                match l.method {
                    LoopMethod::Off => "off",
                    LoopMethod::FixedPoint => "fixed-point",
                    LoopMethod::Newton => "newton",
                }
                .into(),
            ),
            ("relaxation", real_text(l.relaxation)),
            ("tolerance", real_text(l.tolerance)),
            ("max_iterations", l.max_iterations.to_string()),
        ],
    );
    if let Some(c) = &e.coupling {
        w.empty(
            "cosim:Coupling",
            &[
                ("tolerance", real_text(c.tolerance)),
                ("max_iterations", c.max_iterations.to_string()),
            ],
        );
    }
    for c in &f.components {
        if c.step_multiple != 1 {
            w.empty(
                "cosim:Component",
                &[
                    ("name", c.name.clone()),
                    ("step_multiple", c.step_multiple.to_string()),
                ],
            );
        }
    }
    let r = &f.recording;
    let mut attrs = Vec::new();
    if let Some(v) = &r.variables {
        attrs.push(("variables", v.join(" ")));
    }
    if let Some(x) = r.interval {
        attrs.push(("interval", real_text(x)));
    }
    if let Some(k) = r.decimation {
        attrs.push(("decimation", k.to_string()));
    }
    if let Some(c) = &r.csv {
        attrs.push(("csv", c.clone()));
    }
    w.empty("cosim:Recording", &attrs);
    w.end("cosim:Master");
    w.end("ssc:Annotation");
}

/// The archive: `SystemStructure.ssd` deflated, the FMUs stored (they are zip files
/// already), fixed timestamps so that the same system gives the same bytes. Written to a
/// temporary file in the output's directory and renamed into place.
fn write_archive(out: &Path, ssd: &str, resources: &[(PathBuf, String)]) -> Result<(), Error> {
    let fail = |m: String| Error::new("export-ssp", "write", format!("{}: {m}", out.display()));
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| fail(e.to_string()))?;
    let mut zip = zip::ZipWriter::new(tmp);
    let opts =
        zip::write::SimpleFileOptions::default().last_modified_time(zip::DateTime::default());
    zip.start_file(
        SSD,
        opts.compression_method(zip::CompressionMethod::Deflated),
    )
    .map_err(|e| fail(e.to_string()))?;
    zip.write_all(ssd.as_bytes())
        .map_err(|e| fail(e.to_string()))?;
    for (p, name) in resources {
        let bytes = std::fs::read(p).map_err(|e| fail(format!("{}: {e}", p.display())))?;
        zip.start_file(
            name.as_str(),
            opts.compression_method(zip::CompressionMethod::Stored),
        )
        .map_err(|e| fail(e.to_string()))?;
        zip.write_all(&bytes).map_err(|e| fail(e.to_string()))?;
    }
    let tmp = zip.finish().map_err(|e| fail(e.to_string()))?;
    // A temporary file is private (0600); the archive is a document like any other.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))
            .map_err(|e| fail(e.to_string()))?;
    }
    tmp.persist(out).map_err(|e| fail(e.error.to_string()))?;
    Ok(())
}
