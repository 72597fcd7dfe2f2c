//! `modelDescription.xml` and `documentation/index.html`, generated from a component's
//! variable table, the single source of truth.
//!
//! Written with `quick-xml` rather than `fmi-schema`: fmi-schema 0.8's FMI 2.0 types have
//! no `unit` or `min`/`max` attributes on `<Real>`/`<Integer>` and cannot tell an
//! empty `dependencies` list (no direct feedthrough) from an absent one (depends on all),
//! and all three matter here. The result is parsed back by `fmi-schema` in the tests.

use quick_xml::Writer;
use quick_xml::escape::escape;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

use crate::fmi2::instance_log_categories;
use crate::model::{Causality, Kind, Model, Var, VarStore, Variability};

/// SI base-unit exponents (kg, m, s, A, K, mol, cd, rad) and factor of a unit symbol used
/// in this project, or `None` for an unknown symbol (a test then fails).
pub fn base_unit(symbol: &str) -> Option<([i32; 8], f64)> {
    let e = |kg, m, s, a, rad| ([kg, m, s, a, 0, 0, 0, rad], 1.0);
    Some(match symbol {
        "m" => e(0, 1, 0, 0, 0),
        "m/s" => e(0, 1, -1, 0, 0),
        "m/s2" => e(0, 1, -2, 0, 0),
        "m/s3" => e(0, 1, -3, 0, 0),
        "m2" => e(0, 2, 0, 0, 0),
        "m3" => e(0, 3, 0, 0, 0),
        "m3/s" => e(0, 3, -1, 0, 0),
        // spatial PSD of road elevation: m^2 per (cycle/m); the cycle is dimensionless
        "m3/cycle" => e(0, 3, 0, 0, 0),
        "kg" => e(1, 0, 0, 0, 0),
        "kg/m3" => e(1, -3, 0, 0, 0),
        "kg.m2" => e(1, 2, 0, 0, 0),
        "s" => e(0, 0, 1, 0, 0),
        "Hz" => e(0, 0, -1, 0, 0),
        "rad" => e(0, 0, 0, 0, 1),
        "rad/s" => e(0, 0, -1, 0, 1),
        "rad/s2" => e(0, 0, -2, 0, 1),
        "N" => e(1, 1, -2, 0, 0),
        "N/m" => e(1, 0, -2, 0, 0),
        "N.s/m" => e(1, 0, -1, 0, 0),
        "N.s2/m2" => e(1, -1, 0, 0, 0),
        "N.m" => e(1, 2, -2, 0, 0),
        "N.m/rad" => e(1, 2, -2, 0, -1),
        "Pa" => e(1, -1, -2, 0, 0),
        "Pa.s" => e(1, -1, -1, 0, 0),
        "J" => e(1, 2, -2, 0, 0),
        "W" => e(1, 2, -3, 0, 0),
        "A" => e(0, 0, 0, 1, 0),
        "V" => e(1, 2, -3, -1, 0),
        "Ohm" => e(1, 2, -3, -2, 0),
        "H" => e(1, 2, -2, -2, 0),
        "N/A" => e(1, 1, -2, -1, 0),
        "V.s/m" => e(1, 1, -2, -1, 0),
        "V/m" => e(1, 1, -3, -1, 0),
        "V.s2/m" => e(1, 1, -1, -1, 0),
        _ => return None,
    })
}

/// A number as xs:double: shortest round-trip form, exponent for very large or small.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn causality_str(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability_str(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn start_text(v: &Var) -> String {
    match v.kind {
        Kind::Boolean => (v.start != 0.0).to_string(),
        Kind::Integer | Kind::Enumeration(_) => (v.start as i64).to_string(),
        Kind::Real => num(v.start),
    }
}

/// The description of a variable in modelDescription.xml and the HTML table: for an
/// enumeration, followed by its items.
fn var_description(v: &Var) -> String {
    match v.kind {
        Kind::Enumeration(e) => format!("{} [{}]", v.description, enum_items(e)),
        _ => v.description.to_string(),
    }
}

/// `1 = flat, 2 = harmonic, ...`
fn enum_items(e: &crate::model::EnumType) -> String {
    let items: Vec<String> = e
        .items
        .iter()
        .enumerate()
        .map(|(i, (n, _))| format!("{} = {n}", i + 1))
        .collect();
    items.join(", ")
}

/// `<Unknown index=".." dependencies=".." dependenciesKind="..">` of `v` depending on the
/// value references `deps` (sorted): an empty list is written (no dependency), never left
/// out (which would mean "depends on every known"). Every kind is `dependent`: no known
/// enters as a constant factor c*v with c fixed before initialization.
fn unknown<'a>(v: &Var, deps: &[u32]) -> BytesStart<'a> {
    let mut u = BytesStart::new("Unknown");
    u.push_attribute(("index", (v.vr + 1).to_string().as_str()));
    let list: Vec<String> = deps.iter().map(|d| (d + 1).to_string()).collect();
    u.push_attribute(("dependencies", list.join(" ").as_str()));
    if !deps.is_empty() {
        let kinds = vec!["dependent"; deps.len()].join(" ");
        u.push_attribute(("dependenciesKind", kinds.as_str()));
    }
    u
}

/// The value references of the direct-feedthrough inputs of output `v`, sorted.
fn deps_of<M: Model>(v: &Var) -> Result<Vec<u32>, String> {
    let vars = M::Vars::vars();
    let mut idx = Vec::new();
    for d in v.depends {
        let k = vars
            .iter()
            .find(|w| w.name == *d)
            .ok_or_else(|| format!("{}: dependency {d} is not a variable", v.name))?;
        if k.causality != Causality::Input {
            return Err(format!("{}: dependency {d} is not an input", v.name));
        }
        idx.push(k.vr);
    }
    idx.sort_unstable();
    Ok(idx)
}

/// The complete `modelDescription.xml` of model `M`.
pub fn model_description<M: Model>() -> Result<String, String> {
    let vars = M::Vars::vars();
    for (i, v) in vars.iter().enumerate() {
        if v.vr as usize != i {
            return Err(format!(
                "{}: value reference {} is not its index {i}",
                v.name, v.vr
            ));
        }
    }
    for v in vars {
        let initial_unknown = matches!(
            v.causality,
            Causality::Output | Causality::CalculatedParameter
        );
        if !v.initial_depends.is_empty() && !initial_unknown {
            return Err(format!(
                "{}: init(...) is for outputs and calculated parameters only",
                v.name
            ));
        }
    }
    let info = M::INFO;
    let guid = crate::model::guid::<M>();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let io = |e: std::io::Error| e.to_string();
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .map_err(io)?;
    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", "2.0"));
    root.push_attribute(("modelName", info.identifier));
    root.push_attribute(("guid", guid.as_str()));
    root.push_attribute(("description", info.description));
    root.push_attribute((
        "author",
        "suspension project (after H. Su, Concordia University, 1990)",
    ));
    root.push_attribute(("version", info.version));
    root.push_attribute(("license", "MIT OR Apache-2.0"));
    root.push_attribute(("generationTool", "suspension xtask"));
    root.push_attribute(("variableNamingConvention", "flat"));
    root.push_attribute(("numberOfEventIndicators", "0"));
    w.write_event(Event::Start(root)).map_err(io)?;

    let mut cs = BytesStart::new("CoSimulation");
    for (k, v) in [
        ("modelIdentifier", info.identifier),
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "true"),
        ("maxOutputDerivativeOrder", "1"),
        ("canRunAsynchronuously", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ] {
        cs.push_attribute((k, v));
    }
    w.write_event(Event::Empty(cs)).map_err(io)?;

    // Units, in order of first use.
    let mut units: Vec<&str> = Vec::new();
    for v in vars {
        if !v.unit.is_empty() && !units.contains(&v.unit) {
            units.push(v.unit);
        }
    }
    if !units.is_empty() {
        w.write_event(Event::Start(BytesStart::new("UnitDefinitions")))
            .map_err(io)?;
        for u in &units {
            let (exp, factor) = base_unit(u).ok_or_else(|| format!("unknown unit {u:?}"))?;
            let mut unit = BytesStart::new("Unit");
            unit.push_attribute(("name", *u));
            w.write_event(Event::Start(unit)).map_err(io)?;
            let mut base = BytesStart::new("BaseUnit");
            let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
            for (n, e) in names.iter().zip(exp) {
                if e != 0 {
                    base.push_attribute((*n, e.to_string().as_str()));
                }
            }
            if factor != 1.0 {
                base.push_attribute(("factor", num(factor).as_str()));
            }
            w.write_event(Event::Empty(base)).map_err(io)?;
            w.write_event(Event::End(BytesEnd::new("Unit")))
                .map_err(io)?;
        }
        w.write_event(Event::End(BytesEnd::new("UnitDefinitions")))
            .map_err(io)?;
    }

    // Enumerations are written as Integer variables with min/max and the items listed in
    // the description: libcosim (one of the masters we support) ignores FMI 2.0
    // Enumeration variables, so it could not select a road or damper variant otherwise.

    w.write_event(Event::Start(BytesStart::new("LogCategories")))
        .map_err(io)?;
    for (name, desc) in instance_log_categories() {
        let mut c = BytesStart::new("Category");
        c.push_attribute(("name", *name));
        c.push_attribute(("description", *desc));
        w.write_event(Event::Empty(c)).map_err(io)?;
    }
    w.write_event(Event::End(BytesEnd::new("LogCategories")))
        .map_err(io)?;

    let (start, stop, step, tol) = info.default_experiment;
    let mut de = BytesStart::new("DefaultExperiment");
    de.push_attribute(("startTime", num(start).as_str()));
    de.push_attribute(("stopTime", num(stop).as_str()));
    de.push_attribute(("tolerance", num(tol).as_str()));
    de.push_attribute(("stepSize", num(step).as_str()));
    w.write_event(Event::Empty(de)).map_err(io)?;

    w.write_event(Event::Start(BytesStart::new("ModelVariables")))
        .map_err(io)?;
    for v in vars {
        w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            v.vr + 1
        ))))
        .map_err(io)?;
        let mut sv = BytesStart::new("ScalarVariable");
        sv.push_attribute(("name", v.name));
        sv.push_attribute(("valueReference", v.vr.to_string().as_str()));
        sv.push_attribute(("description", var_description(v).as_str()));
        sv.push_attribute(("causality", causality_str(v.causality)));
        sv.push_attribute(("variability", variability_str(v.variability)));
        if let Some(init) = v.initial()
            && v.causality != Causality::Input
        {
            let s = match init {
                crate::model::Initial::Exact => "exact",
                crate::model::Initial::Approx => "approx",
                crate::model::Initial::Calculated => "calculated",
            };
            sv.push_attribute(("initial", s));
        }
        w.write_event(Event::Start(sv)).map_err(io)?;
        let tag = match v.kind {
            Kind::Real => "Real",
            Kind::Integer | Kind::Enumeration(_) => "Integer",
            Kind::Boolean => "Boolean",
        };
        let mut ty = BytesStart::new(tag);
        if let Kind::Enumeration(e) = v.kind {
            ty.push_attribute(("min", "1"));
            ty.push_attribute(("max", e.items.len().to_string().as_str()));
        }
        // Bounds of the physics where declared (parameter blocks, `crate::params`).
        let bound = |x: f64| match v.kind {
            Kind::Real => num(x),
            _ => (x as i64).to_string(),
        };
        for (attr, b) in [("min", v.min), ("max", v.max)] {
            if let Some(x) = b {
                ty.push_attribute((attr, bound(x).as_str()));
            }
        }
        if !v.unit.is_empty() {
            ty.push_attribute(("unit", v.unit));
        }
        if v.has_start() {
            ty.push_attribute(("start", start_text(v).as_str()));
        }
        w.write_event(Event::Empty(ty)).map_err(io)?;
        w.write_event(Event::End(BytesEnd::new("ScalarVariable")))
            .map_err(io)?;
    }
    w.write_event(Event::End(BytesEnd::new("ModelVariables")))
        .map_err(io)?;

    w.write_event(Event::Start(BytesStart::new("ModelStructure")))
        .map_err(io)?;
    let outputs: Vec<&Var> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        w.write_event(Event::Start(BytesStart::new("Outputs")))
            .map_err(io)?;
        for v in &outputs {
            let deps = deps_of::<M>(v)?;
            w.write_event(Event::Empty(unknown(v, &deps))).map_err(io)?;
        }
        w.write_event(Event::End(BytesEnd::new("Outputs")))
            .map_err(io)?;
    }
    let initial: Vec<&Var> = vars
        .iter()
        .filter(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .collect();
    if !initial.is_empty() {
        w.write_event(Event::Start(BytesStart::new("InitialUnknowns")))
            .map_err(io)?;
        for v in &initial {
            // Knowns at initialization: inputs and parameters (initial="exact"); the start
            // time is a known too but has no ScalarVariable here.
            let deps = M::Vars::initial_dependencies(v)?;
            w.write_event(Event::Empty(unknown(v, &deps))).map_err(io)?;
        }
        w.write_event(Event::End(BytesEnd::new("InitialUnknowns")))
            .map_err(io)?;
    }
    w.write_event(Event::End(BytesEnd::new("ModelStructure")))
        .map_err(io)?;
    w.write_event(Event::End(BytesEnd::new("fmiModelDescription")))
        .map_err(io)?;
    let mut xml = String::from_utf8(w.into_inner()).map_err(|e| e.to_string())?;
    xml.push('\n');
    Ok(xml)
}

/// The FMU's `documentation/index.html`: what the model is, its equations with thesis
/// references, and a table of all variables.
pub fn documentation_html<M: Model>() -> String {
    let info = M::INFO;
    let mut rows = String::new();
    for v in M::Vars::vars() {
        let kind = match v.kind {
            Kind::Real => "Real".to_string(),
            Kind::Integer => "Integer".to_string(),
            Kind::Boolean => "Boolean".to_string(),
            Kind::Enumeration(e) => format!("Enumeration {} ({})", e.name, enum_items(e)),
        };
        let start = if v.has_start() {
            start_text(v)
        } else {
            String::new()
        };
        let deps = v.depends.join(", ");
        let initial = match v.causality {
            Causality::Output | Causality::CalculatedParameter => {
                match M::Vars::initial_dependencies(v) {
                    Ok(d) if d.is_empty() => "(none)".to_string(),
                    Ok(d) => d
                        .iter()
                        .map(|&k| M::Vars::vars()[k as usize].name)
                        .collect::<Vec<_>>()
                        .join(", "),
                    Err(e) => e,
                }
            }
            _ => String::new(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            causality_str(v.causality),
            variability_str(v.variability),
            escape(&kind),
            escape(v.unit),
            escape(&start),
            escape(&deps),
            escape(&initial),
            escape(&var_description(v))
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{id}</title>\n\
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}\
table{{border-collapse:collapse}}td,th{{border:1px solid #aaa;padding:.2em .5em;vertical-align:top}}\
code{{background:#f3f3f3}}</style>\n</head>\n<body>\n<h1>{id}</h1>\n<p>{desc}</p>\n\
<p>FMI 2.0 Co-Simulation FMU, version {ver}, GUID <code>{guid}</code>. Equation numbers refer to \
H. Su, <i>An Investigation of Vibration Isolation Systems Using Active, Semi-active and Tunable \
Passive Mechanisms with Applications to Vehicle Suspensions</i>, PhD thesis, Concordia University, 1990.</p>\n\
{doc}\n<h2>Conventions</h2>\n<p>All motions are measured from static equilibrium, vertical up positive. Element \
forces are dynamic forces (from static equilibrium), positive in tension. Inputs follow their derivatives \
given by <code>fmi2SetRealInputDerivatives</code> over a step (first order); setting an input with \
<code>fmi2SetReal</code> resets its derivative to zero. Parameters are checked at \
<code>fmi2ExitInitializationMode</code>: an impossible value gives <code>fmi2Error</code> with a message naming it.</p>\n\
<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th>\
<th>start</th><th>direct feedthrough from</th><th>initial value from</th><th>description</th></tr>\n{rows}</table>\n</body>\n</html>\n",
        id = escape(info.identifier),
        desc = escape(info.description),
        ver = escape(info.version),
        guid = crate::model::guid::<M>(),
        doc = info.documentation_html,
        rows = rows
    )
}
