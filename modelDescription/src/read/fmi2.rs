//! FMI 2.0 `modelDescription.xml`: the schema (fmi2ModelDescription.xsd and the files it
//! includes) as serde types, and their conversion into a [`ModelDescription`].
//!
//! Type-specific attributes live on the child element of `<ScalarVariable>` (`<Real start=".."/>`);
//! `<ModelStructure>` refers to variables by their 1-based index in `<ModelVariables>`.

use super::check::{Facts, VarFacts};
use super::common::{self, Ctx, RawExperiment, RawItem, RawLogCategories, RawUnitDefinitions};
use super::xml::Doc;
use super::{
    CoSimulationCaps, Dependency, DependencyKind, Diagnostics, ModelDescription, Pos, ReadError,
    ScalarVariable, TypeDefinition, VariableType,
};
use crate::spec::{Causality, Initial, Variability};
use crate::write::FmiVersion;
use serde::Deserialize;

/// `<fmiModelDescription>` (fmiVersion is read by the pre-pass).
#[derive(Debug, Deserialize)]
struct Root {
    #[serde(rename = "@modelName")]
    model_name: Option<String>,
    #[serde(rename = "@guid")]
    guid: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@author")]
    author: Option<String>,
    #[serde(rename = "@version")]
    version: Option<String>,
    #[serde(rename = "@copyright")]
    copyright: Option<String>,
    #[serde(rename = "@license")]
    license: Option<String>,
    #[serde(rename = "@generationTool")]
    generation_tool: Option<String>,
    #[serde(rename = "@generationDateAndTime")]
    generation_date_and_time: Option<String>,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: Option<String>,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: Option<String>,
    #[serde(rename = "ModelExchange")]
    model_exchange: Option<Interface>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<Interface>,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: Option<RawUnitDefinitions>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    log_categories: Option<RawLogCategories>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<RawExperiment>,
    #[serde(rename = "ModelVariables")]
    model_variables: Option<ModelVariables>,
    #[serde(rename = "ModelStructure")]
    model_structure: Option<ModelStructure>,
}

/// `<ModelExchange>` / `<CoSimulation>`: the attributes of both.
#[derive(Debug, Deserialize)]
struct Interface {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: Option<String>,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: Option<String>,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: Option<String>,
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_integrator_step_not_needed: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: Option<String>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: Option<String>,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: Option<String>,
}

/// `<TypeDefinitions>`.
#[derive(Debug, Deserialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`: a name and exactly one type element.
#[derive(Debug, Deserialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "Real")]
    real: Option<TypeAttributes>,
    #[serde(rename = "Integer")]
    integer: Option<TypeAttributes>,
    #[serde(rename = "Boolean")]
    boolean: Option<TypeAttributes>,
    #[serde(rename = "String")]
    string: Option<TypeAttributes>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<TypeAttributes>,
}

/// The attributes of a type element, of a `<SimpleType>` or of a `<ScalarVariable>`.
#[derive(Debug, Deserialize)]
struct TypeAttributes {
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "@quantity")]
    quantity: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity")]
    relative_quantity: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@nominal")]
    nominal: Option<String>,
    #[serde(rename = "@unbounded")]
    unbounded: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@derivative")]
    derivative: Option<String>,
    #[serde(rename = "@reinit")]
    reinit: Option<String>,
    #[serde(rename = "Item", default)]
    items: Vec<RawItem>,
}

/// `<ModelVariables>`.
#[derive(Debug, Deserialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<RawVariable>,
}

/// `<ScalarVariable>`.
#[derive(Debug, Deserialize)]
struct RawVariable {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "@canHandleMultipleSetPerTimeInstant")]
    can_handle_multiple_set_per_time_instant: Option<String>,
    #[serde(rename = "Real")]
    real: Option<TypeAttributes>,
    #[serde(rename = "Integer")]
    integer: Option<TypeAttributes>,
    #[serde(rename = "Boolean")]
    boolean: Option<TypeAttributes>,
    #[serde(rename = "String")]
    string: Option<TypeAttributes>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<TypeAttributes>,
}

/// `<ModelStructure>`.
#[derive(Debug, Deserialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Option<Unknowns>,
    #[serde(rename = "Derivatives")]
    derivatives: Option<Unknowns>,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Option<Unknowns>,
}

/// `<Outputs>`, `<Derivatives>` or `<InitialUnknowns>`.
#[derive(Debug, Deserialize)]
struct Unknowns {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<Unknown>,
}

/// `<Unknown>`.
#[derive(Debug, Deserialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: Option<String>,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind")]
    dependencies_kind: Option<String>,
}

/// The values of `causality`.
const CAUSALITY: [(&str, Causality); 6] = [
    ("parameter", Causality::Parameter),
    ("calculatedParameter", Causality::CalculatedParameter),
    ("input", Causality::Input),
    ("output", Causality::Output),
    ("local", Causality::Local),
    ("independent", Causality::Independent),
];

/// The values of `variability`.
pub(super) const VARIABILITY: [(&str, Variability); 5] = [
    ("constant", Variability::Constant),
    ("fixed", Variability::Fixed),
    ("tunable", Variability::Tunable),
    ("discrete", Variability::Discrete),
    ("continuous", Variability::Continuous),
];

/// The values of `initial`.
pub(super) const INITIAL: [(&str, Initial); 3] = [
    ("exact", Initial::Exact),
    ("approx", Initial::Approx),
    ("calculated", Initial::Calculated),
];

/// The values of `variableNamingConvention`.
pub(super) const NAMING: [(&str, &str); 2] = [("flat", "flat"), ("structured", "structured")];

/// The values of `dependenciesKind` in FMI 2.0.
const DEPENDENCY_KIND: [(&str, DependencyKind); 5] = [
    ("dependent", DependencyKind::Dependent),
    ("constant", DependencyKind::Constant),
    ("fixed", DependencyKind::Fixed),
    ("tunable", DependencyKind::Tunable),
    ("discrete", DependencyKind::Discrete),
];

/// The type elements and the types they stand for.
const TYPE_ELEMENTS: [&str; 5] = ["Real", "Integer", "Boolean", "String", "Enumeration"];

/// The type element of a `<ScalarVariable>` or `<SimpleType>`: which one, and its attributes.
fn type_element(
    elements: [&Option<TypeAttributes>; 5],
) -> Vec<(VariableType, &'static str, &TypeAttributes)> {
    const TYPES: [VariableType; 5] = [
        VariableType::Float64,
        VariableType::Int32,
        VariableType::Boolean,
        VariableType::String,
        VariableType::Enumeration,
    ];
    elements
        .into_iter()
        .zip(TYPES.iter().zip(TYPE_ELEMENTS))
        .filter_map(|(e, (&ty, name))| e.as_ref().map(|a| (ty, name, a)))
        .collect()
}

/// Reads an FMI 2.0 document whose structure the pre-pass has checked.
pub(super) fn read(
    xml: &str,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> Result<(ModelDescription, Facts), ReadError> {
    let raw: Root = quick_xml::de::from_str(xml).map_err(|e| {
        ReadError::nowhere(format!(
            "the document does not have the structure of an FMI 2.0 model description: {e}"
        ))
    })?;
    let mut cx = Ctx::new(diag, doc.pos(Doc::ROOT), "<fmiModelDescription>");
    let model_name = cx
        .required("modelName", &raw.model_name)
        .unwrap_or_default()
        .to_owned();
    let token = cx
        .required("guid", &raw.guid)
        .unwrap_or_default()
        .to_owned();
    let variable_naming_convention = cx
        .choice(
            "variableNamingConvention",
            &raw.variable_naming_convention,
            &NAMING,
        )
        .unwrap_or("flat")
        .to_owned();
    let number_of_event_indicators =
        cx.u32("numberOfEventIndicators", &raw.number_of_event_indicators);
    let model_exchange = raw
        .model_exchange
        .as_ref()
        .map(|me| model_exchange(me, doc, diag));
    let co_simulation = raw
        .co_simulation
        .as_ref()
        .map(|cs| co_simulation(cs, doc, diag));
    let units = common::units(raw.unit_definitions.as_ref(), doc, diag);
    let type_definitions = type_definitions(raw.type_definitions.as_ref(), doc, diag);
    let log_categories = common::log_categories(raw.log_categories.as_ref(), doc, diag);
    let default_experiment = common::experiment(raw.default_experiment.as_ref(), doc, diag);
    let (variables, vars) = variables(raw.model_variables.as_ref(), doc, diag);
    let mut md = ModelDescription {
        fmi_version: FmiVersion::Fmi2,
        model_name,
        token,
        description: raw.description,
        version: raw.version,
        author: raw.author,
        copyright: raw.copyright,
        license: raw.license,
        generation_tool: raw.generation_tool,
        generation_date_and_time: raw.generation_date_and_time,
        variable_naming_convention,
        number_of_event_indicators,
        co_simulation,
        model_exchange,
        scheduled_execution: None,
        default_experiment,
        log_categories,
        units,
        type_definitions,
        variables,
        outputs: Vec::new(),
        derivatives: Vec::new(),
        clocked_states: Vec::new(),
        initial_unknowns: Vec::new(),
        event_indicators: Vec::new(),
    };
    let ms_node = doc.child(Doc::ROOT, "ModelStructure");
    let mut outputs_at = ms_node.map(|n| doc.pos(n));
    if let Some(ms) = &raw.model_structure {
        let n = md.variables.len();
        let lists = [
            (&ms.outputs, "Outputs"),
            (&ms.derivatives, "Derivatives"),
            (&ms.initial_unknowns, "InitialUnknowns"),
        ];
        let mut converted = lists.map(|(list, name)| {
            let node = ms_node.and_then(|m| doc.child(m, name));
            if let Some(node) = node.filter(|_| name == "Outputs") {
                outputs_at = Some(doc.pos(node));
            }
            unknowns(list.as_ref(), name, node, doc, n, diag)
        });
        md.initial_unknowns = std::mem::take(&mut converted[2]);
        md.derivatives = std::mem::take(&mut converted[1]);
        md.outputs = std::mem::take(&mut converted[0]);
        for d in &md.derivatives {
            if let Some(v) = md
                .variables
                .get(d.variable)
                .filter(|v| v.derivative.is_none())
            {
                diag.at(
                    Pos {
                        line: d.line,
                        column: d.column,
                    },
                    format!(
                        "<Unknown index=\"{}\"> in <Derivatives> names variable \"{}\", which \
                         has no derivative attribute; <Derivatives> lists the state \
                         derivatives, the Real variables with derivative=\"...\"",
                        d.variable + 1,
                        v.name
                    ),
                );
            }
        }
    }
    let facts = Facts {
        version: FmiVersion::Fmi2,
        vars,
        outputs_at,
    };
    Ok((md, facts))
}

/// The modelIdentifier of `<ModelExchange>`, its flags checked.
fn model_exchange(me: &Interface, doc: &Doc, diag: &mut Diagnostics) -> String {
    let pos = doc.pos_or(doc.child(Doc::ROOT, "ModelExchange"), Doc::ROOT);
    let mut cx = Ctx::new(diag, pos, "<ModelExchange>");
    for (attr, value) in [
        ("needsExecutionTool", &me.needs_execution_tool),
        (
            "completedIntegratorStepNotNeeded",
            &me.completed_integrator_step_not_needed,
        ),
        (
            "canBeInstantiatedOnlyOncePerProcess",
            &me.can_be_instantiated_only_once_per_process,
        ),
        (
            "canNotUseMemoryManagementFunctions",
            &me.can_not_use_memory_management_functions,
        ),
        ("canGetAndSetFMUstate", &me.can_get_and_set_fmu_state),
        ("canSerializeFMUstate", &me.can_serialize_fmu_state),
        (
            "providesDirectionalDerivative",
            &me.provides_directional_derivative,
        ),
    ] {
        cx.flag(attr, value, false);
    }
    cx.required("modelIdentifier", &me.model_identifier)
        .unwrap_or_default()
        .to_owned()
}

/// The capabilities of `<CoSimulation>`.
fn co_simulation(cs: &Interface, doc: &Doc, diag: &mut Diagnostics) -> CoSimulationCaps {
    let pos = doc.pos_or(doc.child(Doc::ROOT, "CoSimulation"), Doc::ROOT);
    let mut cx = Ctx::new(diag, pos, "<CoSimulation>");
    cx.flag(
        "canNotUseMemoryManagementFunctions",
        &cs.can_not_use_memory_management_functions,
        false,
    );
    cx.flag("canRunAsynchronuously", &cs.can_run_asynchronuously, false);
    CoSimulationCaps {
        model_identifier: cx
            .required("modelIdentifier", &cs.model_identifier)
            .unwrap_or_default()
            .to_owned(),
        needs_execution_tool: cx.flag("needsExecutionTool", &cs.needs_execution_tool, false),
        can_handle_variable_communication_step_size: cx.flag(
            "canHandleVariableCommunicationStepSize",
            &cs.can_handle_variable_communication_step_size,
            false,
        ),
        can_be_instantiated_only_once_per_process: cx.flag(
            "canBeInstantiatedOnlyOncePerProcess",
            &cs.can_be_instantiated_only_once_per_process,
            false,
        ),
        can_get_and_set_fmu_state: cx.flag(
            "canGetAndSetFMUstate",
            &cs.can_get_and_set_fmu_state,
            false,
        ),
        can_serialize_fmu_state: cx.flag(
            "canSerializeFMUstate",
            &cs.can_serialize_fmu_state,
            false,
        ),
        provides_directional_derivatives: cx.flag(
            "providesDirectionalDerivative",
            &cs.provides_directional_derivative,
            false,
        ),
        provides_adjoint_derivatives: false,
        can_interpolate_inputs: cx.flag("canInterpolateInputs", &cs.can_interpolate_inputs, false),
        max_output_derivative_order: cx
            .u32("maxOutputDerivativeOrder", &cs.max_output_derivative_order)
            .unwrap_or(0),
        has_event_mode: false,
        provides_intermediate_update: false,
        might_return_early_from_do_step: false,
        can_return_early_after_intermediate_update: false,
        recommended_intermediate_input_smoothness: 0,
        fixed_internal_step_size: None,
    }
}

/// Converts `<TypeDefinitions>`.
fn type_definitions(
    raw: Option<&TypeDefinitions>,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> Vec<TypeDefinition> {
    let Some(raw) = raw else {
        return Vec::new();
    };
    let node = doc.child(Doc::ROOT, "TypeDefinitions");
    let nodes = node
        .map(|n| doc.children_named(n, &["SimpleType"]))
        .unwrap_or_default();
    let mut out = Vec::new();
    for (i, st) in raw.simple_types.iter().enumerate() {
        let st_node = nodes.get(i).copied();
        let pos = doc.pos_or(st_node, node.unwrap_or(Doc::ROOT));
        let mut cx = Ctx::new(diag, pos, "<SimpleType>");
        let name = cx.required("name", &st.name).unwrap_or_default().to_owned();
        if st.name.is_some() {
            cx.what = format!("type \"{name}\"");
        }
        let found = type_element([
            &st.real,
            &st.integer,
            &st.boolean,
            &st.string,
            &st.enumeration,
        ]);
        let Some(&(ty, element, a)) = found.first() else {
            cx.error(format!(
                "type \"{name}\" has no type element; add one of <Real>, <Integer>, <Boolean>, \
                 <String> or <Enumeration>"
            ));
            continue;
        };
        if found.len() > 1 {
            cx.error(format!(
                "type \"{name}\" has more than one type element (<{element}> and <{}>); a \
                 <SimpleType> has exactly one",
                found.get(1).map_or("", |f| f.1)
            ));
        }
        let type_node = st_node.and_then(|n| doc.child(n, element));
        cx.pos = doc.pos_or(type_node, st_node.unwrap_or(Doc::ROOT));
        cx.flag("relativeQuantity", &a.relative_quantity, false);
        cx.flag("unbounded", &a.unbounded, false);
        let real = ty == VariableType::Float64;
        let ranged = matches!(
            ty,
            VariableType::Float64 | VariableType::Int32 | VariableType::Enumeration
        );
        let min = if ranged {
            cx.bound("min", ty, &a.min)
        } else {
            None
        };
        let max = if ranged {
            cx.bound("max", ty, &a.max)
        } else {
            None
        };
        let nominal = if real {
            cx.f64("nominal", &a.nominal)
        } else {
            None
        };
        let items = if ty == VariableType::Enumeration {
            let fallback = cx.pos;
            common::items(&a.items, type_node, doc, &name, fallback, diag)
        } else {
            Vec::new()
        };
        out.push(TypeDefinition {
            description: st.description.clone(),
            ty,
            quantity: a.quantity.clone(),
            unit: if real { a.unit.clone() } else { None },
            display_unit: if real { a.display_unit.clone() } else { None },
            min,
            max,
            nominal,
            items,
            line: pos.line,
            column: pos.column,
            name,
        });
    }
    out
}

/// Converts `<ModelVariables>`; derivative indices are resolved once all are known.
fn variables(
    raw: Option<&ModelVariables>,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> (Vec<ScalarVariable>, Vec<VarFacts>) {
    let mut variables = Vec::new();
    let mut facts = Vec::new();
    let Some(raw) = raw else {
        return (variables, facts);
    };
    let node = doc.child(Doc::ROOT, "ModelVariables");
    let nodes = node
        .map(|n| doc.children_named(n, &["ScalarVariable"]))
        .unwrap_or_default();
    let mut derivatives: Vec<(usize, u32, Pos)> = Vec::new();
    for (i, sv) in raw.variables.iter().enumerate() {
        let sv_node = nodes.get(i).copied();
        let pos = doc.pos_or(sv_node, node.unwrap_or(Doc::ROOT));
        let mut cx = Ctx::new(diag, pos, "<ScalarVariable>");
        let name = cx.required("name", &sv.name).map(str::to_owned);
        if let Some(n) = &name {
            cx.what = format!("variable \"{n}\"");
        }
        let vr = cx
            .required("valueReference", &sv.value_reference)
            .and_then(|_| cx.u32("valueReference", &sv.value_reference));
        let causality = cx
            .choice("causality", &sv.causality, &CAUSALITY)
            .unwrap_or(Causality::Local);
        let variability = cx.choice("variability", &sv.variability, &VARIABILITY);
        let initial = cx.choice("initial", &sv.initial, &INITIAL);
        cx.flag(
            "canHandleMultipleSetPerTimeInstant",
            &sv.can_handle_multiple_set_per_time_instant,
            false,
        );
        let found = type_element([
            &sv.real,
            &sv.integer,
            &sv.boolean,
            &sv.string,
            &sv.enumeration,
        ]);
        let what = cx.what.clone();
        if found.is_empty() {
            cx.error(format!(
                "{what} has no type element; add one of <Real>, <Integer>, <Boolean>, <String> \
                 or <Enumeration> inside <ScalarVariable>"
            ));
        } else if found.len() > 1 {
            cx.error(format!(
                "{what} has more than one type element (<{}> and <{}>); a <ScalarVariable> has \
                 exactly one",
                found.first().map_or("", |f| f.1),
                found.get(1).map_or("", |f| f.1)
            ));
        }
        let (ty, element, a) = match found.first() {
            Some(&(ty, element, a)) => (ty, element, Some(a)),
            None => (VariableType::Float64, "Real", None),
        };
        let type_node = sv_node.and_then(|n| doc.child(n, element));
        let type_pos = doc.pos_or(type_node, sv_node.unwrap_or(Doc::ROOT));
        let mut v = ScalarVariable::new(name.clone().unwrap_or_default(), vr.unwrap_or(0), ty, pos);
        v.description = sv.description.clone();
        v.causality = causality;
        v.variability = variability.unwrap_or(if ty == VariableType::Float64 {
            Variability::Continuous
        } else {
            Variability::Discrete
        });
        v.initial = initial;
        let mut has_start = false;
        if let Some(a) = a {
            cx.pos = type_pos;
            let real = ty == VariableType::Float64;
            let ranged = matches!(
                ty,
                VariableType::Float64 | VariableType::Int32 | VariableType::Enumeration
            );
            v.declared_type = a.declared_type.clone();
            if let Some(start) = &a.start {
                has_start = true;
                if cx.check_values("start", ty, start, false) {
                    v.start = Some(start.clone());
                }
            }
            if ranged {
                v.min = cx.bound("min", ty, &a.min);
                v.max = cx.bound("max", ty, &a.max);
                v.quantity = a.quantity.clone();
            }
            if real {
                v.unit = a.unit.clone();
                v.display_unit = a.display_unit.clone();
                v.nominal = cx.f64("nominal", &a.nominal);
                cx.flag("relativeQuantity", &a.relative_quantity, false);
                cx.flag("unbounded", &a.unbounded, false);
                cx.flag("reinit", &a.reinit, false);
                if let Some(d) = cx.u32("derivative", &a.derivative) {
                    derivatives.push((variables.len(), d, type_pos));
                }
            }
        }
        facts.push(VarFacts {
            pos,
            type_pos,
            name_ok: name.is_some(),
            vr_ok: vr.is_some(),
            has_start,
            variability_given: variability.is_some(),
            alias_pos: Vec::new(),
        });
        variables.push(v);
    }
    let n = variables.len();
    for (i, d, pos) in derivatives {
        let name = variables.get(i).map_or(String::new(), |v| v.name.clone());
        let target = (d as usize).checked_sub(1).filter(|&t| t < n);
        match target.and_then(|t| variables.get(t).map(|s| (t, s.ty))) {
            Some((t, VariableType::Float64)) => {
                if let Some(v) = variables.get_mut(i) {
                    v.derivative = Some(t);
                }
            }
            Some((t, _)) => diag.at(
                pos,
                format!(
                    "derivative=\"{d}\" of variable \"{name}\" names variable \"{}\", which is \
                     not a Real; a derivative belongs to a Real state",
                    variables.get(t).map_or("", |s| s.name.as_str())
                ),
            ),
            None => diag.at(
                pos,
                format!(
                    "derivative=\"{d}\" of variable \"{name}\" refers to no variable; it is the \
                     1-based index of the state in <ModelVariables>, which has {n} variables"
                ),
            ),
        }
    }
    (variables, facts)
}

/// Converts one list of `<ModelStructure>`; entries naming no variable are reported and left
/// out.
fn unknowns(
    raw: Option<&Unknowns>,
    list: &str,
    node: Option<usize>,
    doc: &Doc,
    n: usize,
    diag: &mut Diagnostics,
) -> Vec<Dependency> {
    let Some(raw) = raw else {
        return Vec::new();
    };
    let nodes = node
        .map(|n| doc.children_named(n, &["Unknown"]))
        .unwrap_or_default();
    let mut out = Vec::new();
    let index = |i: u32| (i as usize).checked_sub(1).filter(|&x| x < n);
    for (k, u) in raw.unknowns.iter().enumerate() {
        let pos = doc.pos_or(nodes.get(k).copied(), node.unwrap_or(Doc::ROOT));
        let mut cx = Ctx::new(diag, pos, format!("an <Unknown> of <{list}>"));
        let Some(i) = cx
            .required("index", &u.index)
            .and_then(|_| cx.u32("index", &u.index))
        else {
            continue;
        };
        cx.what = format!("<Unknown index=\"{i}\"> of <{list}>");
        let Some(variable) = index(i) else {
            cx.error(format!(
                "index=\"{i}\" of <Unknown> in <{list}> refers to no variable; it is the 1-based \
                 position in <ModelVariables>, which has {n} variables"
            ));
            continue;
        };
        let dependencies = cx.u32_list("dependencies", &u.dependencies).map(|list_| {
            list_
                .into_iter()
                .filter_map(|d| {
                    let found = index(d);
                    if found.is_none() {
                        cx.error(format!(
                            "dependencies of <Unknown index=\"{i}\"> in <{list}> lists {d}, \
                             which is no variable; dependencies are 1-based positions in \
                             <ModelVariables>, which has {n} variables"
                        ));
                    }
                    found
                })
                .collect::<Vec<_>>()
        });
        let dependencies_kind = dependency_kinds(
            &mut cx,
            &u.dependencies,
            &u.dependencies_kind,
            &DEPENDENCY_KIND,
        );
        out.push(Dependency {
            variable,
            dependencies,
            dependencies_kind,
            line: pos.line,
            column: pos.column,
        });
    }
    out
}

/// Parses `dependenciesKind`: one known kind per entry of `dependencies`.
pub(super) fn dependency_kinds(
    cx: &mut Ctx<'_>,
    dependencies: &Option<String>,
    kinds: &Option<String>,
    allowed: &[(&str, DependencyKind)],
) -> Option<Vec<DependencyKind>> {
    let text = kinds.as_deref()?;
    let what = cx.what.clone();
    let Some(deps) = dependencies.as_deref() else {
        cx.error(format!(
            "{what} has dependenciesKind but no dependencies; give the dependencies the kinds \
             belong to, or remove dependenciesKind"
        ));
        return None;
    };
    let mut out = Vec::new();
    for item in text.split_ascii_whitespace() {
        match allowed.iter().find(|(n, _)| *n == item) {
            Some(&(_, k)) => out.push(k),
            None => {
                let names: Vec<&str> = allowed.iter().map(|(n, _)| *n).collect();
                cx.error(format!(
                    "item \"{item}\" of dependenciesKind of {what} is not allowed; use one of: {}",
                    names.join(", ")
                ));
                return None;
            }
        }
    }
    let count = deps.split_ascii_whitespace().count();
    if out.len() != count {
        cx.error(format!(
            "dependenciesKind of {what} lists {} kinds but dependencies lists {count} variables; \
             give exactly one kind per dependency",
            out.len()
        ));
    }
    Some(out)
}
