//! An FMI 3.0 `modelDescription.xml` read into a [`ModelInfo`], in one `quick-xml` pass.
//!
//! Why not `fmi-schema` (the `fmi` crate's parser, used for 2.0): its 0.8 `Float64` element
//! is strict and has no `unit`, `displayUnit`, `quantity` or `nominal` attribute, so any
//! description with units fails ("unknown field unit in element FmiFloat64"), and its
//! `ModelVariables` has no `Enumeration` element (they are silently dropped). What the master
//! needs is small: the root and `CoSimulation` attributes, the default experiment, the
//! enumeration types, the scalar variables and the `Output` dependencies.
//!
//! Every variable element is read, with its exact [`Type`] and its [`Kind`] (what the
//! master does with it: `Float32`/`Float64` are Real, `Int8` ... `UInt64` Integer), and
//! arrays with their dimensions (a `Dimension`'s `start`, or the `start` of its structural
//! parameter). Nothing is refused here: what the master cannot do with a variable (a Clock,
//! an array in a connection) is refused when a run touches it, naming the variable, so
//! `cosim info` shows every FMU. `Output` dependencies are value references in 3.0
//! (indices in 2.0); they become indices into [`ModelInfo::variables`].
//!
//! An FMU without `CoSimulation` (Model Exchange or Scheduled Execution only) is refused
//! with what it offers instead.

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};

use super::{
    Causality, FmiVersion, Kind, ModelInfo, Type, Variability, Variable, attr, index_by_vr,
};

fn bad(m: impl std::fmt::Display) -> String {
    format!("modelDescription.xml: {m}")
}

fn flag(e: &BytesStart, key: &str) -> Result<bool, String> {
    match attr(e, key)?.as_deref().map(str::trim) {
        None | Some("false") | Some("0") => Ok(false),
        Some("true") | Some("1") => Ok(true),
        Some(x) => Err(bad(format!("{key}=\"{x}\": not a boolean"))),
    }
}

fn number<T: std::str::FromStr>(e: &BytesStart, key: &str) -> Result<Option<T>, String> {
    attr(e, key)?
        .map(|x| {
            x.trim()
                .parse()
                .map_err(|_| bad(format!("{key}=\"{x}\": not a number")))
        })
        .transpose()
}

/// A variable whose element has children (a String's `Start`, annotations, aliases,
/// dimensions): kept until its end tag.
struct Open {
    var: Variable,
    tag: String,
}

/// A `Dimension` of an array: a fixed size, or the value reference of the structural
/// parameter that holds it.
enum Dim {
    Fixed(usize),
    Parameter(u32),
}

fn variable(e: &BytesStart, ty: Type) -> Result<Variable, String> {
    let kind = ty.kind();
    let name = attr(e, "name")?.ok_or_else(|| bad("a variable without a name"))?;
    let vr =
        number(e, "valueReference")?.ok_or_else(|| bad(format!("{name}: no valueReference")))?;
    let causality = match attr(e, "causality")? {
        None => Causality::Local,
        // A structural parameter (an array's size) is set like any parameter, before
        // initialization; the arrays keep the sizes of its start value.
        Some(c) if c == "structuralParameter" => Causality::Parameter,
        Some(c) => c
            .parse()
            .map_err(|_| bad(format!("{name}: causality \"{c}\" is not supported")))?,
    };
    let variability = match attr(e, "variability")? {
        Some(v) => v.parse().map_err(|m| bad(format!("{name}: {m}")))?,
        // The 3.0 defaults: fixed for parameters, continuous for Float64, else discrete.
        None if matches!(
            causality,
            Causality::Parameter | Causality::CalculatedParameter
        ) =>
        {
            Variability::Fixed
        }
        None if kind == Kind::Real => Variability::Continuous,
        None => Variability::Discrete,
    };
    Ok(Variable {
        name,
        vr,
        kind,
        ty,
        dims: Vec::new(),
        causality,
        variability,
        unit: attr(e, "unit")?,
        start: attr(e, "start")?,
        declared_type: attr(e, "declaredType")?,
        description: attr(e, "description")?,
        dependencies: None,
    })
}

pub(super) fn read(xml: &str) -> Result<ModelInfo, String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut root = None;
    let mut cs: Option<(String, [bool; 3], u32)> = None;
    let mut de = (None, None, None, None);
    let mut enums: HashMap<String, Vec<(String, i32)>> = HashMap::new();
    // Units of declared Float64 types, for variables that do not carry their own.
    let mut type_units: HashMap<String, String> = HashMap::new();
    let mut enum_type: Option<String> = None;
    let (mut in_vars, mut in_structure) = (false, false);
    let mut current: Option<Open> = None;
    let mut variables: Vec<Variable> = Vec::new();
    let mut outputs: Vec<(u32, Option<Vec<u32>>)> = Vec::new();
    // The dimensions of each array, by its index in `variables`, resolved at the end.
    let mut dims: Vec<(usize, Vec<Dim>)> = Vec::new();
    let mut interfaces: Vec<&str> = Vec::new();
    loop {
        let ev = reader.read_event().map_err(bad)?;
        let (e, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                let name = e.local_name();
                match name.as_ref() {
                    "ModelVariables" => in_vars = false,
                    "ModelStructure" => in_structure = false,
                    "EnumerationType" => enum_type = None,
                    _ => {}
                }
                if let Some(c) = current.take_if(|c| c.tag == name.as_ref()) {
                    variables.push(c.var);
                    if let Some((i, _)) = dims.last_mut()
                        && *i == usize::MAX
                    {
                        *i = variables.len() - 1;
                    }
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let tag: String = e.local_name().as_ref().to_owned();
        match tag.as_str() {
            "fmiModelDescription" => {
                let version = attr(e, "fmiVersion")?.unwrap_or_default();
                if !version.starts_with("3.") {
                    return Err(bad(format!("fmiVersion \"{version}\", expected 3.x")));
                }
                root = Some((
                    attr(e, "modelName")?.unwrap_or_default(),
                    attr(e, "instantiationToken")?.ok_or_else(|| bad("no instantiationToken"))?,
                ));
            }
            "CoSimulation" => {
                cs = Some((
                    attr(e, "modelIdentifier")?
                        .ok_or_else(|| bad("CoSimulation without modelIdentifier"))?,
                    [
                        flag(e, "canGetAndSetFMUState")?,
                        flag(e, "canSerializeFMUState")?,
                        flag(e, "canHandleVariableCommunicationStepSize")?,
                    ],
                    number(e, "maxOutputDerivativeOrder")?.unwrap_or(0),
                ))
            }
            "DefaultExperiment" => {
                de = (
                    number(e, "startTime")?,
                    number(e, "stopTime")?,
                    number(e, "tolerance")?,
                    number(e, "stepSize")?,
                )
            }
            "ModelExchange" => interfaces.push("Model Exchange"),
            "ScheduledExecution" => interfaces.push("Scheduled Execution"),
            "Float64Type" | "Float32Type" => {
                if let (Some(n), Some(u)) = (attr(e, "name")?, attr(e, "unit")?) {
                    type_units.insert(n, u);
                }
            }
            "EnumerationType" => {
                let name = attr(e, "name")?.ok_or_else(|| bad("EnumerationType without name"))?;
                enums.entry(name.clone()).or_default();
                enum_type = (!empty).then_some(name);
            }
            "Item" if enum_type.is_some() => {
                let t = enum_type.as_ref().expect("checked");
                let name = attr(e, "name")?.unwrap_or_default();
                let value: i32 = number(e, "value")?
                    .ok_or_else(|| bad(format!("enumeration {t}: item {name} has no value")))?;
                enums.get_mut(t).expect("inserted").push((name, value));
            }
            "ModelVariables" => in_vars = !empty,
            "ModelStructure" => in_structure = !empty,
            "Output" if in_structure => {
                let vr = number(e, "valueReference")?
                    .ok_or_else(|| bad("Output without valueReference"))?;
                let deps = attr(e, "dependencies")?
                    .map(|d| {
                        d.split_whitespace()
                            .map(|x| {
                                x.parse::<u32>()
                                    .map_err(|_| bad(format!("Output {vr}: dependency \"{x}\"")))
                            })
                            .collect::<Result<Vec<_>, _>>()
                    })
                    .transpose()?;
                outputs.push((vr, deps));
            }
            _ if in_vars && current.is_none() => {
                let ty = Type::from_fmi3(&tag).ok_or_else(|| {
                    let name = attr(e, "name").ok().flatten().unwrap_or_default();
                    bad(format!("variable {name}: unknown element {tag}"))
                })?;
                let var = variable(e, ty)?;
                if empty {
                    variables.push(var);
                } else {
                    current = Some(Open { var, tag });
                }
            }
            // Children of an open variable: a String's start value, annotations, aliases.
            "Start" if current.is_some() => {
                if let Some(c) = current.as_mut() {
                    c.var.start = attr(e, "value")?;
                }
            }
            "Dimension" if current.is_some() => {
                let name = &current.as_ref().expect("checked").var.name;
                let dim = match (number(e, "start")?, number(e, "valueReference")?) {
                    (Some(n), _) => Dim::Fixed(n),
                    (None, Some(vr)) => Dim::Parameter(vr),
                    (None, None) => {
                        return Err(bad(format!(
                            "variable {name}: Dimension without start or valueReference"
                        )));
                    }
                };
                // `usize::MAX`: the open variable, whose index is known at its end tag.
                match dims.last_mut() {
                    Some((usize::MAX, d)) => d.push(dim),
                    _ => dims.push((usize::MAX, vec![dim])),
                }
            }
            _ => {}
        }
    }
    let (model_name, guid) = root.ok_or_else(|| bad("no fmiModelDescription element"))?;
    let (model_identifier, [get_set, serialize, variable_step], max_order) =
        cs.ok_or_else(|| {
            if interfaces.is_empty() {
                "no Co-Simulation interface (the description declares no interface)".to_owned()
            } else {
                format!(
                    "no Co-Simulation interface: the FMU offers {} only, and cosim runs \
                     Co-Simulation FMUs",
                    interfaces.join(" and ")
                )
            }
        })?;
    for (i, d) in dims {
        let size = |d: &Dim| -> Result<usize, String> {
            match *d {
                Dim::Fixed(n) => Ok(n),
                Dim::Parameter(vr) => variables
                    .iter()
                    .find(|v| v.vr == vr)
                    .and_then(|p| p.start.as_deref())
                    .and_then(|s| s.trim().parse().ok())
                    .ok_or_else(|| {
                        bad(format!(
                            "variable {}: its Dimension's structural parameter \
                             (valueReference {vr}) has no integer start",
                            variables[i].name
                        ))
                    }),
            }
        };
        let sizes = d.iter().map(size).collect::<Result<Vec<_>, _>>()?;
        variables[i].dims = sizes;
    }
    for v in &mut variables {
        if v.unit.is_none()
            && let Some(u) = v.declared_type.as_ref().and_then(|t| type_units.get(t))
        {
            v.unit = Some(u.clone());
        }
        if v.kind == Kind::Enumeration
            && !v
                .declared_type
                .as_ref()
                .is_some_and(|t| enums.contains_key(t))
        {
            return Err(bad(format!(
                "enumeration {}: declaredType {:?} is not an EnumerationType",
                v.name, v.declared_type
            )));
        }
    }
    let by_vr = index_by_vr(&variables);
    for (vr, deps) in outputs {
        let index = |vr: u32| {
            by_vr
                .get(&vr)
                .copied()
                .ok_or_else(|| bad(format!("Output: no variable with valueReference {vr}")))
        };
        let i = index(vr)?;
        variables[i].dependencies = deps
            .map(|d| d.into_iter().map(index).collect::<Result<Vec<_>, _>>())
            .transpose()?;
    }
    Ok(ModelInfo {
        fmi_version: FmiVersion::V3,
        model_name,
        model_identifier,
        guid,
        can_interpolate_inputs: false,
        max_output_derivative_order: max_order,
        can_get_and_set_fmu_state: get_set,
        can_serialize_fmu_state: serialize,
        can_handle_variable_step: variable_step,
        default_experiment: de,
        variables,
        enumerations: enums,
        by_vr,
    })
}
