//! `modelDescription.xml` and `documentation/index.html`, generated from a component's
//! variable table, the single source of truth, for FMI 2.0 and FMI 3.0 by one writer
//! ([`Fmi`] selects what differs: element and attribute names, the 3.0 `time` variable and
//! enumeration types); `tests/python` validates both with FMPy and fmutool.
//!
//! Written with `quick-xml` rather than `fmi-schema`: fmi-schema 0.8's FMI 2.0 types have
//! no `unit` or `min`/`max` attributes on `<Real>`/`<Integer>` and cannot tell an
//! empty `dependencies` list (no direct feedthrough) from an absent one (depends on all),
//! and all three matter here. The result is parsed back by `fmi-schema` in the tests.

use quick_xml::Writer;
use quick_xml::escape::escape;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};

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

/// The FMI version a description or documentation is written for: 2.0 (the `fmus/*`
/// crates, `target/fmus/<Id>.fmu`) or 3.0 (the `fmus3/*` crates, `target/fmus/fmi3/<Id>.fmu`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi {
    V2,
    V3,
}

impl Fmi {
    /// `fmiVersion` of the description.
    pub fn version(self) -> &'static str {
        match self {
            Fmi::V2 => "2.0",
            Fmi::V3 => "3.0",
        }
    }
}

/// Capabilities both versions declare alike: `fmi2/3GetOutputDerivatives` up to order 1
/// (exact or a backward difference, see `docs/architecture.md`); no directional
/// derivatives.
const MAX_OUTPUT_DERIVATIVE_ORDER: &str = "1";
const PROVIDES_DIRECTIONAL_DERIVATIVES: &str = "false";

/// The value reference of FMI 3.0's independent variable `time` (the FMI 3.0 layer's).
fn time_vr<M: Model>() -> u32 {
    crate::fmi3::time_value_reference(M::Vars::vars())
}

/// Name and description of the log categories of each version's layer (the descriptions
/// name its status values, `fmi2Warning` / `fmi3Warning`).
fn log_categories(fmi: Fmi) -> &'static [(&'static str, &'static str)] {
    match fmi {
        Fmi::V2 => crate::fmi2::instance_log_categories(),
        Fmi::V3 => crate::fmi3::log_categories(),
    }
}

/// `<Unknown index=".." dependencies=".." dependenciesKind="..">` (2.0, indices: value
/// reference + 1) or `<Output|InitialUnknown valueReference=".." ..>` (3.0, value
/// references: the same numbers) of `v`
/// depending on the value references `deps` (sorted): an empty list is written (no
/// dependency), never left out (which would mean "depends on every known"). Every kind is
/// `dependent`: no known enters as a constant factor c*v with c fixed before initialization.
fn unknown<'a>(fmi: Fmi, element: &'a str, v: &Var, deps: &[u32]) -> BytesStart<'a> {
    let mut u = BytesStart::new(element);
    // 2.0: the 1-based index in ModelVariables; 3.0: the value reference, which is that
    // same position (`fmi3::value_reference`), so both readings of the list agree.
    let (attr, offset) = match fmi {
        Fmi::V2 => ("index", 1),
        Fmi::V3 => ("valueReference", crate::fmi3::value_reference(0)),
    };
    u.push_attribute((attr, (v.vr + offset).to_string().as_str()));
    let list: Vec<String> = deps.iter().map(|d| (d + offset).to_string()).collect();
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

/// The enumeration types of the table, in order of first use; two types of one name are an
/// error (FMI 3.0 `declaredType` names them).
fn enum_types(vars: &[Var]) -> Result<Vec<&'static crate::model::EnumType>, String> {
    let mut types: Vec<&'static crate::model::EnumType> = Vec::new();
    for v in vars {
        if let Kind::Enumeration(e) = v.kind {
            match types.iter().find(|t| t.name == e.name) {
                Some(t) if *t != e => {
                    return Err(format!("two enumeration types named {}", e.name));
                }
                Some(_) => {}
                None => types.push(e),
            }
        }
    }
    Ok(types)
}

/// An XML writer whose errors are strings.
struct Xml(Writer<Vec<u8>>);

impl Xml {
    fn event(&mut self, e: Event) -> Result<(), String> {
        self.0.write_event(e).map_err(|e| e.to_string())
    }
    fn start(&mut self, e: BytesStart) -> Result<(), String> {
        self.event(Event::Start(e))
    }
    fn empty(&mut self, e: BytesStart) -> Result<(), String> {
        self.event(Event::Empty(e))
    }
    fn end(&mut self, name: &str) -> Result<(), String> {
        self.event(Event::End(BytesEnd::new(name)))
    }
}

/// The element of a variable: `<ScalarVariable ..>` with its type element inside (2.0) or
/// one `<Float64|Int32|Boolean|Enumeration ..>` (3.0).
fn write_variable(x: &mut Xml, fmi: Fmi, v: &Var) -> Result<(), String> {
    let tag = match (fmi, v.kind) {
        (Fmi::V2, Kind::Real) => "Real",
        (Fmi::V2, Kind::Integer | Kind::Enumeration(_)) => "Integer",
        (Fmi::V3, Kind::Real) => "Float64",
        (Fmi::V3, Kind::Integer) => "Int32",
        (Fmi::V3, Kind::Enumeration(_)) => "Enumeration",
        (_, Kind::Boolean) => "Boolean",
    };
    let mut sv = BytesStart::new(match fmi {
        Fmi::V2 => "ScalarVariable",
        Fmi::V3 => tag,
    });
    sv.push_attribute(("name", v.name));
    let vr = match fmi {
        Fmi::V2 => v.vr,
        Fmi::V3 => crate::fmi3::value_reference(v.vr),
    };
    sv.push_attribute(("valueReference", vr.to_string().as_str()));
    // 3.0 names the items in the type definition; 2.0's Integer encoding lists them here.
    let description = match fmi {
        Fmi::V2 => var_description(v),
        Fmi::V3 => v.description.to_string(),
    };
    sv.push_attribute(("description", description.as_str()));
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
    let mut ty = match fmi {
        Fmi::V2 => {
            x.start(sv)?;
            BytesStart::new(tag)
        }
        Fmi::V3 => sv,
    };
    if let Kind::Enumeration(e) = v.kind {
        match fmi {
            Fmi::V2 => {
                ty.push_attribute(("min", "1"));
                ty.push_attribute(("max", e.items.len().to_string().as_str()));
            }
            Fmi::V3 => ty.push_attribute(("declaredType", e.name)),
        }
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
    x.empty(ty)?;
    if fmi == Fmi::V2 {
        x.end("ScalarVariable")?;
    }
    Ok(())
}

/// The complete `modelDescription.xml` of model `M` for FMI version `fmi`. Both versions
/// carry the same variables (same order, units, bounds, starts; 3.0's value references are
/// the positions, 2.0's + 1: `fmi3::value_reference`) and the same dependency sets; 3.0 adds the independent variable `time` and declares enumerations as
/// `Enumeration` variables of an `EnumerationType`.
pub fn model_description<M: Model>(fmi: Fmi) -> Result<String, String> {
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
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", fmi.version()));
    root.push_attribute(("modelName", info.identifier));
    root.push_attribute((
        match fmi {
            Fmi::V2 => "guid",
            Fmi::V3 => "instantiationToken",
        },
        guid.as_str(),
    ));
    root.push_attribute(("description", info.description));
    root.push_attribute((
        "author",
        "suspension project (after H. Su, Concordia University, 1990)",
    ));
    root.push_attribute(("version", info.version));
    root.push_attribute(("license", "MIT OR Apache-2.0"));
    root.push_attribute(("generationTool", "suspension xtask"));
    root.push_attribute(("variableNamingConvention", "flat"));
    if fmi == Fmi::V2 {
        root.push_attribute(("numberOfEventIndicators", "0"));
    }
    x.start(root)?;

    let mut cs = BytesStart::new("CoSimulation");
    let capabilities: &[(&str, &str)] = match fmi {
        Fmi::V2 => &[
            ("modelIdentifier", info.identifier),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "true"),
            ("maxOutputDerivativeOrder", MAX_OUTPUT_DERIVATIVE_ORDER),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            (
                "providesDirectionalDerivative",
                PROVIDES_DIRECTIONAL_DERIVATIVES,
            ),
        ],
        // The inputs are held over a step (no input derivatives in 3.0 Co-Simulation, no
        // intermediate update), a step always reaches its end, no event mode.
        Fmi::V3 => &[
            ("modelIdentifier", info.identifier),
            ("needsExecutionTool", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canGetAndSetFMUState", "true"),
            ("canSerializeFMUState", "true"),
            (
                "providesDirectionalDerivatives",
                PROVIDES_DIRECTIONAL_DERIVATIVES,
            ),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", MAX_OUTPUT_DERIVATIVE_ORDER),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("hasEventMode", "false"),
            ("providesEvaluateDiscreteStates", "false"),
        ],
    };
    for (k, v) in capabilities {
        cs.push_attribute((*k, *v));
    }
    x.empty(cs)?;

    // Units, in order of first use (3.0: the unit of `time` last).
    let mut units: Vec<&str> = Vec::new();
    for v in vars {
        if !v.unit.is_empty() && !units.contains(&v.unit) {
            units.push(v.unit);
        }
    }
    if fmi == Fmi::V3 && !units.contains(&"s") {
        units.push("s");
    }
    if !units.is_empty() {
        x.start(BytesStart::new("UnitDefinitions"))?;
        for u in &units {
            let (exp, factor) = base_unit(u).ok_or_else(|| format!("unknown unit {u:?}"))?;
            let mut unit = BytesStart::new("Unit");
            unit.push_attribute(("name", *u));
            x.start(unit)?;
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
            x.empty(base)?;
            x.end("Unit")?;
        }
        x.end("UnitDefinitions")?;
    }

    // FMI 2.0: enumerations are written as Integer variables with min/max and the items
    // listed in the description: libcosim (one of the masters we support) ignores FMI 2.0
    // Enumeration variables, so it could not select a road or damper variant otherwise.
    // FMI 3.0: `Enumeration` variables of the types declared here, items numbered from 1.
    let types = enum_types(vars)?;
    if fmi == Fmi::V3 && !types.is_empty() {
        x.start(BytesStart::new("TypeDefinitions"))?;
        for e in types {
            let mut t = BytesStart::new("EnumerationType");
            t.push_attribute(("name", e.name));
            t.push_attribute(("description", e.description));
            x.start(t)?;
            for (i, (name, desc)) in e.items.iter().enumerate() {
                let mut item = BytesStart::new("Item");
                item.push_attribute(("name", *name));
                item.push_attribute(("value", (i + 1).to_string().as_str()));
                item.push_attribute(("description", *desc));
                x.empty(item)?;
            }
            x.end("EnumerationType")?;
        }
        x.end("TypeDefinitions")?;
    }

    x.start(BytesStart::new("LogCategories"))?;
    for (name, desc) in log_categories(fmi) {
        let mut c = BytesStart::new("Category");
        c.push_attribute(("name", *name));
        c.push_attribute(("description", *desc));
        x.empty(c)?;
    }
    x.end("LogCategories")?;

    let (start, stop, step, tol) = info.default_experiment;
    let mut de = BytesStart::new("DefaultExperiment");
    de.push_attribute(("startTime", num(start).as_str()));
    de.push_attribute(("stopTime", num(stop).as_str()));
    de.push_attribute(("tolerance", num(tol).as_str()));
    de.push_attribute(("stepSize", num(step).as_str()));
    x.empty(de)?;

    x.start(BytesStart::new("ModelVariables"))?;
    for v in vars {
        if fmi == Fmi::V2 {
            let index = format!(" index {} ", v.vr + 1);
            x.event(Event::Comment(quick_xml::events::BytesText::new(&index)))?;
        }
        write_variable(&mut x, fmi, v)?;
    }
    if fmi == Fmi::V3 {
        let mut t = BytesStart::new("Float64");
        t.push_attribute(("name", "time"));
        t.push_attribute(("valueReference", time_vr::<M>().to_string().as_str()));
        t.push_attribute(("description", "Simulation time"));
        t.push_attribute(("causality", "independent"));
        t.push_attribute(("variability", "continuous"));
        t.push_attribute(("unit", "s"));
        x.empty(t)?;
    }
    x.end("ModelVariables")?;

    x.start(BytesStart::new("ModelStructure"))?;
    // 2.0 groups the unknowns in <Outputs> and <InitialUnknowns>; 3.0 lists <Output> and
    // <InitialUnknown> elements. No continuous-state derivatives: Co-Simulation FMUs whose
    // states are internal.
    let outputs: Vec<&Var> = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let initial: Vec<&Var> = vars
        .iter()
        .filter(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .collect();
    for (group, element, list) in [
        ("Outputs", "Output", &outputs),
        ("InitialUnknowns", "InitialUnknown", &initial),
    ] {
        if list.is_empty() {
            continue;
        }
        let element = match fmi {
            Fmi::V2 => {
                x.start(BytesStart::new(group))?;
                "Unknown"
            }
            Fmi::V3 => element,
        };
        for v in list {
            // Outputs: the direct-feedthrough inputs. Initial unknowns: the knowns at
            // initialization they come from (inputs and parameters with initial="exact";
            // the start time is a known too, not listed).
            let deps = match group {
                "Outputs" => deps_of::<M>(v)?,
                _ => M::Vars::initial_dependencies(v)?,
            };
            x.empty(unknown(fmi, element, v, &deps))?;
        }
        if fmi == Fmi::V2 {
            x.end(group)?;
        }
    }
    x.end("ModelStructure")?;
    x.end("fmiModelDescription")?;
    let mut xml = String::from_utf8(x.0.into_inner()).map_err(|e| e.to_string())?;
    xml.push('\n');
    Ok(xml)
}

/// The 2.0 function names the component documentation (`components/doc/*.html`) uses, and
/// their FMI 3.0 counterparts: the tolerance is an argument of `fmi3EnterInitializationMode`
/// (there is no `SetupExperiment`), and 3.0 spells `FMUState` with a capital S.
const FMI3_NAMES: [(&str, &str); 6] = [
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2ExitInitializationMode", "fmi3ExitInitializationMode"),
    ("fmi2DoStep", "fmi3DoStep"),
    ("fmi2Error", "fmi3Error"),
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
];

/// A component's documentation for one FMI version. The files are written for FMI 2.0; text
/// that differs in 3.0 beyond a function name (input derivatives, which 3.0 Co-Simulation
/// does not have) is marked `<!--fmi2-->2.0 text<!--fmi3-->3.0 text<!--/fmi-->`, and the
/// version keeps its own half; for 3.0 the function names of [`FMI3_NAMES`] are renamed.
/// (A test checks that no mark and no name of the other version is left.)
pub fn component_doc(html: &str, fmi: Fmi) -> String {
    let mut out = String::with_capacity(html.len());
    let mut rest = html;
    while let Some(a) = rest.find("<!--fmi2-->") {
        let after = &rest[a + "<!--fmi2-->".len()..];
        let (Some(b), Some(c)) = (after.find("<!--fmi3-->"), after.find("<!--/fmi-->")) else {
            break;
        };
        if b > c {
            break;
        }
        out.push_str(&rest[..a]);
        out.push_str(match fmi {
            Fmi::V2 => &after[..b],
            Fmi::V3 => &after[b + "<!--fmi3-->".len()..c],
        });
        rest = &after[c + "<!--/fmi-->".len()..];
    }
    out.push_str(rest);
    if fmi == Fmi::V3 {
        for (v2, v3) in FMI3_NAMES {
            out = out.replace(v2, v3);
        }
    }
    out
}

/// The FMU's `documentation/index.html`: what the model is, its equations with thesis
/// references, and a table of all variables.
pub fn documentation_html<M: Model>(fmi: Fmi) -> String {
    let info = M::INFO;
    let mut rows = String::new();
    for v in M::Vars::vars() {
        let kind = match (fmi, v.kind) {
            (Fmi::V2, Kind::Real) => "Real".to_string(),
            (Fmi::V2, Kind::Integer) => "Integer".to_string(),
            (Fmi::V3, Kind::Real) => "Float64".to_string(),
            (Fmi::V3, Kind::Integer) => "Int32".to_string(),
            (_, Kind::Boolean) => "Boolean".to_string(),
            (_, Kind::Enumeration(e)) => format!("Enumeration {} ({})", e.name, enum_items(e)),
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
    let (token, inputs, fmi_fn) = match fmi {
        Fmi::V2 => (
            "GUID",
            "Inputs follow their derivatives \
given by <code>fmi2SetRealInputDerivatives</code> over a step (first order); setting an input with \
<code>fmi2SetReal</code> resets its derivative to zero.",
            "fmi2",
        ),
        Fmi::V3 => {
            rows.push_str(&format!(
                "<tr><td><code>time</code></td><td>independent</td><td>continuous</td><td>Float64</td><td>s</td>\
<td></td><td></td><td></td><td>Simulation time (value reference {}; read-only)</td></tr>\n",
                time_vr::<M>()
            ));
            (
                "instantiation token",
                "Inputs are held constant over a \
step at the value set before <code>fmi3DoStep</code> (FMI 3.0 Co-Simulation has no input derivatives; \
this FMU provides no intermediate update and no event mode), the same result as the FMI 2.0 FMU \
with zero input derivatives. Enumerations are <code>Enumeration</code> variables, set and read with \
<code>fmi3SetInt64</code>/<code>fmi3GetInt64</code>.",
                "fmi3",
            )
        }
    };
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{id}</title>\n\
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}\
table{{border-collapse:collapse}}td,th{{border:1px solid #aaa;padding:.2em .5em;vertical-align:top}}\
code{{background:#f3f3f3}}</style>\n</head>\n<body>\n<h1>{id}</h1>\n<p>{desc}</p>\n\
<p>FMI {fmi_version} Co-Simulation FMU, version {ver}, {token} <code>{guid}</code>. Equation numbers refer to \
H. Su, <i>An Investigation of Vibration Isolation Systems Using Active, Semi-active and Tunable \
Passive Mechanisms with Applications to Vehicle Suspensions</i>, PhD thesis, Concordia University, 1990.</p>\n\
{doc}\n<h2>Conventions</h2>\n<p>All motions are measured from static equilibrium, vertical up positive. Element \
forces are dynamic forces (from static equilibrium), positive in tension. {inputs} Parameters are checked at \
<code>{fmi_fn}ExitInitializationMode</code>: an impossible value gives <code>{fmi_fn}Error</code> with a message naming it.</p>\n\
<h2>Variables</h2>\n<table>\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>unit</th>\
<th>start</th><th>direct feedthrough from</th><th>initial value from</th><th>description</th></tr>\n{rows}</table>\n</body>\n</html>\n",
        fmi_version = fmi.version(),
        id = escape(info.identifier),
        desc = escape(info.description),
        ver = escape(info.version),
        guid = crate::model::guid::<M>(),
        doc = component_doc(info.documentation_html, fmi),
        rows = rows
    )
}
