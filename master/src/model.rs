//! What the master needs to know about an FMU, from its `modelDescription.xml`.
//!
//! FMI 2.0: the structure (variables, causality, variability, capabilities) comes from
//! `fmi-schema` (through the `fmi` crate). `fmi-schema` 0.8 drops a few attributes the master
//! needs: the `unit` of a `Real`, the `start` of an `Enumeration` or `String`, the
//! `declaredType`, and the items of an enumeration type; a short `quick-xml` pass over the
//! same file recovers them.
//!
//! FMI 3.0: `fmi-schema` 0.8 cannot read the descriptions at all (its `Float64` rejects the
//! `unit` attribute as unknown, and it has no `Enumeration` variable), so [`fmi3`] reads
//! everything with one `quick-xml` pass, into the same [`ModelInfo`].

use std::collections::HashMap;

use fmi::fmi2::schema::{self as s, Fmi2ModelDescription, ScalarVariableElement};
use quick_xml::events::{BytesStart, Event};

mod fmi3;

/// The FMI version of an FMU: `"2.0"` or `"3.0"` in a system file and on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Deserialize)]
pub enum FmiVersion {
    #[serde(rename = "2.0")]
    V2,
    #[serde(rename = "3.0")]
    V3,
}

impl FmiVersion {
    pub fn as_str(self) -> &'static str {
        match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        }
    }
}

impl std::fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for FmiVersion {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "2" | "2.0" => Ok(FmiVersion::V2),
            "3" | "3.0" => Ok(FmiVersion::V3),
            _ => Err(format!("FMI version {s:?}: expected 2.0 or 3.0")),
        }
    }
}

/// What the master does with a variable, whatever its width: `Real` (FMI 2.0 `Real`, 3.0
/// `Float64` and `Float32`), `Integer` (2.0 `Integer`, 3.0 `Int8` ... `UInt64`), `Boolean`,
/// `Enumeration` (2.0 Integer-valued, 3.0 accessed as Int64), `String`, and the 3.0 `Binary`
/// and `Clock`. The exact type is [`Variable::ty`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Enumeration,
    String,
    Binary,
    Clock,
}

impl Kind {
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::Enumeration => "Enumeration",
            Kind::String => "String",
            Kind::Binary => "Binary",
            Kind::Clock => "Clock",
        }
    }
}

/// The exact type of a variable: FMI 2.0 `Real` is [`Type::Float64`], `Integer`
/// [`Type::Int32`]; the rest are the FMI 3.0 element names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Type {
    Float64,
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
    Clock,
}

impl Type {
    /// Every type, in the order of the FMI 3.0 standard's variable elements.
    pub const ALL: [Type; 15] = [
        Type::Float32,
        Type::Float64,
        Type::Int8,
        Type::UInt8,
        Type::Int16,
        Type::UInt16,
        Type::Int32,
        Type::UInt32,
        Type::Int64,
        Type::UInt64,
        Type::Boolean,
        Type::String,
        Type::Binary,
        Type::Enumeration,
        Type::Clock,
    ];

    /// The FMI 3.0 element name.
    pub fn as_str(self) -> &'static str {
        match self {
            Type::Float64 => "Float64",
            Type::Float32 => "Float32",
            Type::Int8 => "Int8",
            Type::UInt8 => "UInt8",
            Type::Int16 => "Int16",
            Type::UInt16 => "UInt16",
            Type::Int32 => "Int32",
            Type::UInt32 => "UInt32",
            Type::Int64 => "Int64",
            Type::UInt64 => "UInt64",
            Type::Boolean => "Boolean",
            Type::String => "String",
            Type::Binary => "Binary",
            Type::Enumeration => "Enumeration",
            Type::Clock => "Clock",
        }
    }

    /// The type of the FMI 3.0 variable element `tag`.
    pub fn from_fmi3(tag: &str) -> Option<Type> {
        Type::ALL.into_iter().find(|t| t.as_str() == tag)
    }

    pub fn kind(self) -> Kind {
        match self {
            Type::Float64 | Type::Float32 => Kind::Real,
            Type::Boolean => Kind::Boolean,
            Type::String => Kind::String,
            Type::Binary => Kind::Binary,
            Type::Enumeration => Kind::Enumeration,
            Type::Clock => Kind::Clock,
            _ => Kind::Integer,
        }
    }

    /// The type's element name in a description of FMI version `v`.
    pub fn name_in(self, v: FmiVersion) -> &'static str {
        match (v, self) {
            (FmiVersion::V2, Type::Float64) => "Real",
            (FmiVersion::V2, Type::Int32) => "Integer",
            _ => self.as_str(),
        }
    }

    /// A number the master carries as `f64` (exactly: integers up to 2^53 in magnitude).
    pub fn is_numeric(self) -> bool {
        matches!(self.kind(), Kind::Real | Kind::Integer)
    }
}

pub use s::{Causality, Variability};

/// One `ScalarVariable`.
#[derive(Debug, Clone)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    /// The exact type ([`Variable::kind`] is what the master does with it).
    pub ty: Type,
    /// FMI 3.0 arrays: the size of each dimension (from its `start` or the `start` of its
    /// structural parameter); empty for a scalar.
    pub dims: Vec<usize>,
    pub causality: Causality,
    pub variability: Variability,
    pub unit: Option<String>,
    /// The `start` attribute as written in the XML.
    pub start: Option<String>,
    pub declared_type: Option<String>,
    pub description: Option<String>,
    /// For an output: the variables (indices into [`ModelInfo::variables`]) it depends on
    /// directly, from `ModelStructure/Outputs`; `None` when the FMU does not say, which
    /// FMI 2.0 defines as "depends on every input".
    pub dependencies: Option<Vec<usize>>,
}

impl Variable {
    /// The number of values: 1 for a scalar, the product of the dimensions for an array.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    pub fn is_array(&self) -> bool {
        !self.dims.is_empty()
    }

    /// The type as written in its FMI version's description (`Real`, `Float32`, ...), with
    /// the dimensions of an array (`Float64[3]`).
    pub fn type_name(&self, v: FmiVersion) -> String {
        let mut s = self.ty.name_in(v).to_owned();
        if self.is_array() {
            let d: Vec<String> = self.dims.iter().map(usize::to_string).collect();
            s.push_str(&format!("[{}]", d.join(",")));
        }
        s
    }
}

/// The facts about one FMU that the master uses.
#[derive(Debug, Clone)]
pub struct ModelInfo {
    pub fmi_version: FmiVersion,
    pub model_name: String,
    pub model_identifier: String,
    /// The `guid` (2.0) or `instantiationToken` (3.0).
    pub guid: String,
    /// FMI 2.0 `canInterpolateInputs`; always false for 3.0, whose Co-Simulation has no
    /// input derivatives (the master holds a 3.0 FMU's inputs over each step).
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub can_handle_variable_step: bool,
    /// `DefaultExperiment`: start, stop, tolerance, step size.
    pub default_experiment: (Option<f64>, Option<f64>, Option<f64>, Option<f64>),
    pub variables: Vec<Variable>,
    /// Items `(name, value)` of each enumeration type, by type name.
    pub enumerations: HashMap<String, Vec<(String, i32)>>,
    /// Index into `variables` by value reference.
    by_vr: HashMap<u32, usize>,
}

#[derive(Default)]
struct Extra {
    unit: Option<String>,
    start: Option<String>,
    declared_type: Option<String>,
}

impl ModelInfo {
    /// Build from the parsed description and the XML text it came from.
    pub fn new(md: &Fmi2ModelDescription, xml: &str) -> Result<Self, String> {
        let cs = md
            .co_simulation
            .as_ref()
            .ok_or(if md.model_exchange.is_some() {
                "no Co-Simulation interface: the FMU offers Model Exchange only, and cosim runs \
                 Co-Simulation FMUs"
            } else {
                "no Co-Simulation interface (the description declares no interface)"
            })?;
        let (extras, enumerations, outputs, type_units) = scan(xml)?;
        let vars = &md.model_variables.variables;
        if extras.len() != vars.len() {
            return Err(format!(
                "modelDescription.xml: {} ScalarVariables parsed, {} scanned",
                vars.len(),
                extras.len()
            ));
        }
        let mut variables: Vec<Variable> = vars
            .iter()
            .zip(extras)
            .map(|(v, x)| {
                let ty = match v.elem {
                    ScalarVariableElement::Real(_) => Type::Float64,
                    ScalarVariableElement::Integer(_) => Type::Int32,
                    ScalarVariableElement::Boolean(_) => Type::Boolean,
                    ScalarVariableElement::Enumeration => Type::Enumeration,
                    ScalarVariableElement::String => Type::String,
                };
                Variable {
                    name: v.name.clone(),
                    vr: v.value_reference,
                    kind: ty.kind(),
                    ty,
                    dims: Vec::new(),
                    causality: v.causality.clone(),
                    variability: v.variability.unwrap_or(Variability::Continuous),
                    // A variable without a unit of its own has its declared type's.
                    unit: x.unit.or_else(|| {
                        x.declared_type
                            .as_ref()
                            .and_then(|t| type_units.get(t).cloned())
                    }),
                    start: x.start,
                    declared_type: x.declared_type,
                    description: v.description.clone(),
                    dependencies: None,
                }
            })
            .collect();
        for (index, deps) in outputs {
            let n = variables.len();
            let bad = |i: usize| format!("modelDescription.xml: Outputs: no variable index {i}");
            let deps = match deps {
                Some(d) => Some(
                    d.into_iter()
                        .map(|i| (1..=n).contains(&i).then(|| i - 1).ok_or_else(|| bad(i)))
                        .collect::<Result<Vec<_>, _>>()?,
                ),
                None => None,
            };
            variables
                .get_mut(index.wrapping_sub(1))
                .ok_or_else(|| bad(index))?
                .dependencies = deps;
        }
        let de = md.default_experiment.as_ref();
        Ok(ModelInfo {
            fmi_version: FmiVersion::V2,
            model_name: md.model_name.clone(),
            model_identifier: cs.model_identifier.clone(),
            guid: md.guid.clone(),
            can_interpolate_inputs: cs.can_interpolate_inputs.unwrap_or(false),
            max_output_derivative_order: cs.max_output_derivative_order.unwrap_or(0),
            can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state.unwrap_or(false),
            can_serialize_fmu_state: cs.can_serialize_fmu_state.unwrap_or(false),
            can_handle_variable_step: cs
                .can_handle_variable_communication_step_size
                .unwrap_or(false),
            default_experiment: (
                de.and_then(|d| d.start_time),
                de.and_then(|d| d.stop_time),
                de.and_then(|d| d.tolerance),
                de.and_then(|d| d.step_size),
            ),
            by_vr: index_by_vr(&variables),
            variables,
            enumerations,
        })
    }

    /// Build from the text of an FMI 3.0 `modelDescription.xml` ([`fmi3`]).
    pub fn from_fmi3(xml: &str) -> Result<Self, String> {
        fmi3::read(xml)
    }

    /// The variable of value reference `vr` (the first, if aliases share it).
    pub fn variable_of_vr(&self, vr: u32) -> Option<&Variable> {
        self.by_vr.get(&vr).map(|&i| &self.variables[i])
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// Variables with `causality="output"`, in the order of the XML.
    pub fn outputs(&self) -> impl Iterator<Item = &Variable> {
        self.variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// The outputs a default recording takes: every output but the clocks (which have no
    /// value to record).
    pub fn recordable_outputs(&self) -> impl Iterator<Item = &Variable> {
        self.outputs().filter(|v| v.kind != Kind::Clock)
    }
}

fn index_by_vr(variables: &[Variable]) -> HashMap<u32, usize> {
    let mut m = HashMap::new();
    for (i, v) in variables.iter().enumerate() {
        m.entry(v.vr).or_insert(i);
    }
    m
}

pub(crate) fn attr(e: &BytesStart, key: &str) -> Result<Option<String>, String> {
    for a in e.attributes() {
        let a = a.map_err(|e| format!("modelDescription.xml: {e}"))?;
        if a.key.as_ref() == key {
            let v = a
                .normalized_value(quick_xml::XmlVersion::Explicit1_0)
                .map_err(|e| format!("modelDescription.xml: {e}"))?;
            return Ok(Some(v.into_owned()));
        }
    }
    Ok(None)
}

/// The attributes of each ScalarVariable's type element, and the enumeration items.
/// Also the `Unknown`s of `ModelStructure/Outputs`: (1-based index, dependencies if given),
/// and the unit of each `SimpleType` with a `Real` unit.
#[allow(clippy::type_complexity)]
fn scan(
    xml: &str,
) -> Result<
    (
        Vec<Extra>,
        HashMap<String, Vec<(String, i32)>>,
        Vec<(usize, Option<Vec<usize>>)>,
        HashMap<String, String>,
    ),
    String,
> {
    let mut type_units = HashMap::new();
    let mut outputs = Vec::new();
    let mut in_outputs = false;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut extras = Vec::new();
    let mut enums: HashMap<String, Vec<(String, i32)>> = HashMap::new();
    let mut in_var = false;
    let mut simple_type: Option<String> = None;
    loop {
        let ev = reader
            .read_event()
            .map_err(|e| format!("modelDescription.xml: {e}"))?;
        let (e, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                match e.local_name().as_ref() {
                    "ScalarVariable" => in_var = false,
                    "SimpleType" => simple_type = None,
                    "Outputs" => in_outputs = false,
                    _ => {}
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        match e.local_name().as_ref() {
            "ScalarVariable" => {
                extras.push(Extra::default());
                in_var = !empty;
            }
            "SimpleType" if !empty => simple_type = attr(e, "name")?,
            "Outputs" => in_outputs = !empty,
            "Unknown" if in_outputs => {
                let bad = || "modelDescription.xml: Outputs: bad Unknown index".to_owned();
                let index = attr(e, "index")?.and_then(|i| i.trim().parse().ok());
                let deps = attr(e, "dependencies")?
                    .map(|d| {
                        d.split_whitespace()
                            .map(|x| x.parse::<usize>().map_err(|_| bad()))
                            .collect::<Result<Vec<_>, _>>()
                    })
                    .transpose()?;
                outputs.push((index.ok_or_else(bad)?, deps));
            }
            "Item" => {
                if let Some(t) = &simple_type {
                    let name = attr(e, "name")?.unwrap_or_default();
                    let value = attr(e, "value")?
                        .and_then(|v| v.trim().parse().ok())
                        .ok_or_else(|| {
                            format!("enumeration {t}: item {name} has no integer value")
                        })?;
                    enums.entry(t.clone()).or_default().push((name, value));
                }
            }
            "Real" if !in_var && simple_type.is_some() => {
                if let (Some(t), Some(u)) = (&simple_type, attr(e, "unit")?) {
                    type_units.insert(t.clone(), u);
                }
            }
            "Real" | "Integer" | "Boolean" | "String" | "Enumeration" if in_var => {
                if let Some(x) = extras.last_mut() {
                    x.unit = attr(e, "unit")?;
                    x.start = attr(e, "start")?;
                    x.declared_type = attr(e, "declaredType")?;
                }
            }
            _ => {}
        }
    }
    Ok((extras, enums, outputs, type_units))
}
