//! An FMI 3.0 `modelDescription.xml` read into a [`ModelInfo`], in one `quick-xml` pass.
//!
//! Why not `fmi-schema` (the `fmi` crate's parser, used for 2.0): its 0.8 `Float64` element
//! is strict and has no `unit`, `displayUnit`, `quantity` or `nominal` attribute, so any
//! description with units fails ("unknown field unit in element FmiFloat64"), and its
//! `ModelVariables` has no `Enumeration` element (they are silently dropped). What the master
//! needs is small: the root and `CoSimulation` attributes, the default experiment, the
//! enumeration types, the scalar variables and the `Output` dependencies.
//!
//! Mapped onto the master's types: `Float64` -> [`Kind::Real`], `Int32` -> [`Kind::Integer`],
//! `Boolean`, `String`, `Enumeration` (with its `declaredType`'s items). Other types
//! (`Float32`, the other integer widths, `Binary`, `Clock`) and arrays (`Dimension`) are
//! rejected by name: the master has no getter for them, and a silently missing variable
//! would surface later as a confusing "no variable named". `Output` dependencies are value
//! references in 3.0 (indices in 2.0); they become indices into [`ModelInfo::variables`].

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};

use super::{Causality, FmiVersion, Kind, ModelInfo, Variability, Variable, attr, index_by_vr};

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

/// A variable whose element has children (a String's `Start`, annotations, aliases): kept
/// until its end tag.
struct Open {
    var: Variable,
    tag: String,
}

fn variable(e: &BytesStart, kind: Kind) -> Result<Variable, String> {
    let name = attr(e, "name")?.ok_or_else(|| bad("a variable without a name"))?;
    let vr =
        number(e, "valueReference")?.ok_or_else(|| bad(format!("{name}: no valueReference")))?;
    let causality = match attr(e, "causality")? {
        None => Causality::Local,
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
            "Float64Type" => {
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
                let kind = match tag.as_str() {
                    "Float64" => Kind::Real,
                    "Int32" => Kind::Integer,
                    "Boolean" => Kind::Boolean,
                    "String" => Kind::String,
                    "Enumeration" => Kind::Enumeration,
                    other => {
                        let name = attr(e, "name")?.unwrap_or_default();
                        return Err(bad(format!(
                            "variable {name}: type {other} is not supported by cosim \
                             (Float64, Int32, Boolean, Enumeration, String)"
                        )));
                    }
                };
                let var = variable(e, kind)?;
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
                return Err(bad(format!(
                    "variable {name}: arrays are not supported by cosim"
                )));
            }
            _ => {}
        }
    }
    let (model_name, guid) = root.ok_or_else(|| bad("no fmiModelDescription element"))?;
    let (model_identifier, [get_set, serialize, variable_step], max_order) =
        cs.ok_or("the FMU does not support FMI 3.0 Co-Simulation")?;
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
