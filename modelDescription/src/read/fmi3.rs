//! FMI 3.0 `modelDescription.xml`: the schema (fmi3ModelDescription.xsd and the files it
//! includes) as serde types, and their conversion into a [`ModelDescription`].
//!
//! Each variable is an element named by its type (`<Float64 start=".."/>`) carrying all its
//! attributes; arrays have `<Dimension>` children; `<ModelStructure>` refers to variables by
//! value reference.

use super::check::{Facts, VarFacts};
use super::common::{self, Ctx, RawExperiment, RawItem, RawLogCategories, RawUnitDefinitions};
use super::fmi2::{INITIAL, NAMING, VARIABILITY, dependency_kinds};
use super::xml::{Doc, STRUCTURE_ORDER_3};
use super::{
    CoSimulationCaps, Dependency, DependencyKind, Diagnostics, Dimension, ModelDescription, Pos,
    ReadError, ScalarVariable, TypeDefinition, VariableType,
};
use crate::spec::{Causality, Variability};
use crate::write::FmiVersion;
use serde::Deserialize;
use std::collections::HashMap;

/// `<fmiModelDescription>` (fmiVersion is read by the pre-pass).
#[derive(Debug, Deserialize)]
struct Root {
    #[serde(rename = "@modelName")]
    model_name: Option<String>,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: Option<String>,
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
    #[serde(rename = "ModelExchange")]
    model_exchange: Option<Interface>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<Interface>,
    #[serde(rename = "ScheduledExecution")]
    scheduled_execution: Option<Interface>,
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

/// `<ModelExchange>`, `<CoSimulation>` or `<ScheduledExecution>`: the attributes of all three.
#[derive(Debug, Deserialize)]
struct Interface {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: Option<String>,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: Option<String>,
    #[serde(rename = "@providesDirectionalDerivatives")]
    provides_directional_derivatives: Option<String>,
    #[serde(rename = "@providesAdjointDerivatives")]
    provides_adjoint_derivatives: Option<String>,
    #[serde(rename = "@providesPerElementDependencies")]
    provides_per_element_dependencies: Option<String>,
    #[serde(rename = "@needsCompletedIntegratorStep")]
    needs_completed_integrator_step: Option<String>,
    #[serde(rename = "@providesEvaluateDiscreteStates")]
    provides_evaluate_discrete_states: Option<String>,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@fixedInternalStepSize")]
    fixed_internal_step_size: Option<String>,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: Option<String>,
    #[serde(rename = "@recommendedIntermediateInputSmoothness")]
    recommended_intermediate_input_smoothness: Option<String>,
    #[serde(rename = "@providesIntermediateUpdate")]
    provides_intermediate_update: Option<String>,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    might_return_early_from_do_step: Option<String>,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    can_return_early_after_intermediate_update: Option<String>,
    #[serde(rename = "@hasEventMode")]
    has_event_mode: Option<String>,
    /// Not in FMI 3.0.1; accepted from pre-release documents.
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: Option<String>,
}

/// `<TypeDefinitions>`: type elements in any order.
#[derive(Debug, Deserialize)]
struct TypeDefinitions {
    #[serde(rename = "$value", default)]
    types: Vec<TypeKind>,
}

/// One element of `<TypeDefinitions>`.
#[derive(Debug, Deserialize)]
enum TypeKind {
    Float32Type(TypeAttributes),
    Float64Type(TypeAttributes),
    Int8Type(TypeAttributes),
    UInt8Type(TypeAttributes),
    Int16Type(TypeAttributes),
    UInt16Type(TypeAttributes),
    Int32Type(TypeAttributes),
    UInt32Type(TypeAttributes),
    Int64Type(TypeAttributes),
    UInt64Type(TypeAttributes),
    BooleanType(TypeAttributes),
    StringType(TypeAttributes),
    BinaryType(TypeAttributes),
    EnumerationType(TypeAttributes),
    ClockType(TypeAttributes),
    #[serde(other)]
    Other,
}

/// The element names of the type definitions, in the order of [`TypeKind`].
const TYPE_ELEMENTS: [&str; 15] = [
    "Float32Type",
    "Float64Type",
    "Int8Type",
    "UInt8Type",
    "Int16Type",
    "UInt16Type",
    "Int32Type",
    "UInt32Type",
    "Int64Type",
    "UInt64Type",
    "BooleanType",
    "StringType",
    "BinaryType",
    "EnumerationType",
    "ClockType",
];

impl TypeKind {
    /// The type and attributes of a known element.
    fn split(&self) -> Option<(VariableType, &TypeAttributes)> {
        use VariableType as T;
        Some(match self {
            TypeKind::Float32Type(a) => (T::Float32, a),
            TypeKind::Float64Type(a) => (T::Float64, a),
            TypeKind::Int8Type(a) => (T::Int8, a),
            TypeKind::UInt8Type(a) => (T::UInt8, a),
            TypeKind::Int16Type(a) => (T::Int16, a),
            TypeKind::UInt16Type(a) => (T::UInt16, a),
            TypeKind::Int32Type(a) => (T::Int32, a),
            TypeKind::UInt32Type(a) => (T::UInt32, a),
            TypeKind::Int64Type(a) => (T::Int64, a),
            TypeKind::UInt64Type(a) => (T::UInt64, a),
            TypeKind::BooleanType(a) => (T::Boolean, a),
            TypeKind::StringType(a) => (T::String, a),
            TypeKind::BinaryType(a) => (T::Binary, a),
            TypeKind::EnumerationType(a) => (T::Enumeration, a),
            TypeKind::ClockType(a) => (T::Clock, a),
            TypeKind::Other => return None,
        })
    }
}

/// The attributes of a type definition (clock type attributes are accepted and ignored).
#[derive(Debug, Deserialize)]
struct TypeAttributes {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@quantity")]
    quantity: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity")]
    relative_quantity: Option<String>,
    #[serde(rename = "@unbounded")]
    unbounded: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@nominal")]
    nominal: Option<String>,
    #[serde(rename = "@maxSize")]
    max_size: Option<String>,
    #[serde(rename = "Item", default)]
    items: Vec<RawItem>,
}

/// `<ModelVariables>`: variable elements in any order.
#[derive(Debug, Deserialize)]
struct ModelVariables {
    #[serde(rename = "$value", default)]
    variables: Vec<VariableKind>,
}

/// One element of `<ModelVariables>`, named by its type.
#[derive(Debug, Deserialize)]
enum VariableKind {
    Float32(RawVariable),
    Float64(RawVariable),
    Int8(RawVariable),
    UInt8(RawVariable),
    Int16(RawVariable),
    UInt16(RawVariable),
    Int32(RawVariable),
    UInt32(RawVariable),
    Int64(RawVariable),
    UInt64(RawVariable),
    Boolean(RawVariable),
    String(RawVariable),
    Binary(RawVariable),
    Clock(RawVariable),
    Enumeration(RawVariable),
    #[serde(other)]
    Other,
}

/// The element names of the variables, in the order of [`VariableKind`].
const VARIABLE_ELEMENTS: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Clock",
    "Enumeration",
];

impl VariableKind {
    /// The type and attributes of a known element.
    fn split(&self) -> Option<(VariableType, &RawVariable)> {
        use VariableType as T;
        Some(match self {
            VariableKind::Float32(v) => (T::Float32, v),
            VariableKind::Float64(v) => (T::Float64, v),
            VariableKind::Int8(v) => (T::Int8, v),
            VariableKind::UInt8(v) => (T::UInt8, v),
            VariableKind::Int16(v) => (T::Int16, v),
            VariableKind::UInt16(v) => (T::UInt16, v),
            VariableKind::Int32(v) => (T::Int32, v),
            VariableKind::UInt32(v) => (T::UInt32, v),
            VariableKind::Int64(v) => (T::Int64, v),
            VariableKind::UInt64(v) => (T::UInt64, v),
            VariableKind::Boolean(v) => (T::Boolean, v),
            VariableKind::String(v) => (T::String, v),
            VariableKind::Binary(v) => (T::Binary, v),
            VariableKind::Clock(v) => (T::Clock, v),
            VariableKind::Enumeration(v) => (T::Enumeration, v),
            VariableKind::Other => return None,
        })
    }
}

/// A variable element: the attributes of every variable type (`mimeType` of a Binary is
/// accepted and not recorded).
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
    #[serde(rename = "@canHandleMultipleSetPerTimeInstant")]
    can_handle_multiple_set_per_time_instant: Option<String>,
    #[serde(rename = "@intermediateUpdate")]
    intermediate_update: Option<String>,
    #[serde(rename = "@previous")]
    previous: Option<String>,
    #[serde(rename = "@clocks")]
    clocks: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "@quantity")]
    quantity: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit")]
    display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity")]
    relative_quantity: Option<String>,
    #[serde(rename = "@unbounded")]
    unbounded: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@nominal")]
    nominal: Option<String>,
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@derivative")]
    derivative: Option<String>,
    #[serde(rename = "@reinit")]
    reinit: Option<String>,
    #[serde(rename = "@maxSize")]
    max_size: Option<String>,
    #[serde(rename = "@canBeDeactivated")]
    can_be_deactivated: Option<String>,
    #[serde(rename = "@priority")]
    priority: Option<String>,
    #[serde(rename = "@intervalVariability")]
    interval_variability: Option<String>,
    #[serde(rename = "@intervalDecimal")]
    interval_decimal: Option<String>,
    #[serde(rename = "@shiftDecimal")]
    shift_decimal: Option<String>,
    #[serde(rename = "@supportsFraction")]
    supports_fraction: Option<String>,
    #[serde(rename = "@resolution")]
    resolution: Option<String>,
    #[serde(rename = "@intervalCounter")]
    interval_counter: Option<String>,
    #[serde(rename = "@shiftCounter")]
    shift_counter: Option<String>,
    #[serde(rename = "Dimension", default)]
    dimensions: Vec<RawDimension>,
    #[serde(rename = "Start", default)]
    starts: Vec<RawStart>,
    #[serde(rename = "Alias", default)]
    aliases: Vec<RawAlias>,
}

/// `<Dimension>` of an array variable.
#[derive(Debug, Deserialize)]
struct RawDimension {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
}

/// `<Start>` of a String or Binary variable.
#[derive(Debug, Deserialize)]
struct RawStart {
    #[serde(rename = "@value")]
    value: Option<String>,
}

/// `<Alias>` of a variable (its description and displayUnit are accepted and not recorded).
#[derive(Debug, Deserialize)]
struct RawAlias {
    #[serde(rename = "@name")]
    name: Option<String>,
}

/// `<ModelStructure>`: its unknowns in any order (the order is checked by the pre-pass).
#[derive(Debug, Deserialize)]
struct ModelStructure {
    #[serde(rename = "$value", default)]
    unknowns: Vec<UnknownKind>,
}

/// One element of `<ModelStructure>`.
#[derive(Debug, Deserialize)]
enum UnknownKind {
    Output(Unknown),
    ContinuousStateDerivative(Unknown),
    ClockedState(Unknown),
    InitialUnknown(Unknown),
    EventIndicator(Unknown),
    #[serde(other)]
    Other,
}

/// An unknown of `<ModelStructure>`.
#[derive(Debug, Deserialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind")]
    dependencies_kind: Option<String>,
}

/// The values of `causality`.
const CAUSALITY: [(&str, (Causality, bool)); 7] = [
    ("parameter", (Causality::Parameter, false)),
    (
        "calculatedParameter",
        (Causality::CalculatedParameter, false),
    ),
    ("input", (Causality::Input, false)),
    ("output", (Causality::Output, false)),
    ("local", (Causality::Local, false)),
    ("independent", (Causality::Independent, false)),
    ("structuralParameter", (Causality::Parameter, true)),
];

/// The values of `dependenciesKind` in FMI 3.0.
const DEPENDENCY_KIND: [(&str, DependencyKind); 6] = [
    ("independent", DependencyKind::Independent),
    ("constant", DependencyKind::Constant),
    ("fixed", DependencyKind::Fixed),
    ("tunable", DependencyKind::Tunable),
    ("discrete", DependencyKind::Discrete),
    ("dependent", DependencyKind::Dependent),
];

/// The values of the clock attribute `intervalVariability`.
const INTERVAL_VARIABILITY: [(&str, ()); 6] = [
    ("constant", ()),
    ("fixed", ()),
    ("tunable", ()),
    ("changing", ()),
    ("countdown", ()),
    ("triggered", ()),
];

/// Reads an FMI 3.0 document whose structure the pre-pass has checked.
pub(super) fn read(
    xml: &str,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> Result<(ModelDescription, Facts), ReadError> {
    let raw: Root = quick_xml::de::from_str(xml).map_err(|e| {
        ReadError::nowhere(format!(
            "the document does not have the structure of an FMI 3.0 model description: {e}"
        ))
    })?;
    let mut cx = Ctx::new(diag, doc.pos(Doc::ROOT), "<fmiModelDescription>");
    let model_name = cx
        .required("modelName", &raw.model_name)
        .unwrap_or_default()
        .to_owned();
    let token = cx
        .required("instantiationToken", &raw.instantiation_token)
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
    let model_exchange = raw
        .model_exchange
        .as_ref()
        .map(|me| interface(me, "ModelExchange", doc, diag).model_identifier);
    let co_simulation = raw
        .co_simulation
        .as_ref()
        .map(|cs| interface(cs, "CoSimulation", doc, diag));
    let scheduled_execution = raw
        .scheduled_execution
        .as_ref()
        .map(|se| interface(se, "ScheduledExecution", doc, diag).model_identifier);
    let units = common::units(raw.unit_definitions.as_ref(), doc, diag);
    let type_definitions = type_definitions(raw.type_definitions.as_ref(), doc, diag);
    let log_categories = common::log_categories(raw.log_categories.as_ref(), doc, diag);
    let default_experiment = common::experiment(raw.default_experiment.as_ref(), doc, diag);
    let (variables, vars, by_vr) = variables(raw.model_variables.as_ref(), doc, diag);
    let mut md = ModelDescription {
        fmi_version: FmiVersion::Fmi3,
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
        number_of_event_indicators: None,
        co_simulation,
        model_exchange,
        scheduled_execution,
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
    if let Some(ms) = &raw.model_structure {
        structure(ms, ms_node, doc, &by_vr, &mut md, diag);
    }
    let facts = Facts {
        version: FmiVersion::Fmi3,
        vars,
        outputs_at: ms_node.map(|n| doc.pos(n)),
    };
    Ok((md, facts))
}

/// The capabilities of an interface element (only the identifier matters for ME and SE).
fn interface(i: &Interface, element: &str, doc: &Doc, diag: &mut Diagnostics) -> CoSimulationCaps {
    let pos = doc.pos_or(doc.child(Doc::ROOT, element), Doc::ROOT);
    let mut cx = Ctx::new(diag, pos, format!("<{element}>"));
    cx.flag(
        "providesPerElementDependencies",
        &i.provides_per_element_dependencies,
        false,
    );
    cx.flag(
        "needsCompletedIntegratorStep",
        &i.needs_completed_integrator_step,
        false,
    );
    cx.flag(
        "providesEvaluateDiscreteStates",
        &i.provides_evaluate_discrete_states,
        false,
    );
    let fixed_internal_step_size = cx.f64("fixedInternalStepSize", &i.fixed_internal_step_size);
    if let Some(h) = fixed_internal_step_size.filter(|h| !(*h > 0.0 && h.is_finite())) {
        cx.error(format!(
            "fixedInternalStepSize=\"{h}\" of <{element}> must be a positive, finite number of \
             seconds"
        ));
    }
    CoSimulationCaps {
        model_identifier: cx
            .required("modelIdentifier", &i.model_identifier)
            .unwrap_or_default()
            .to_owned(),
        needs_execution_tool: cx.flag("needsExecutionTool", &i.needs_execution_tool, false),
        can_handle_variable_communication_step_size: cx.flag(
            "canHandleVariableCommunicationStepSize",
            &i.can_handle_variable_communication_step_size,
            false,
        ),
        can_be_instantiated_only_once_per_process: cx.flag(
            "canBeInstantiatedOnlyOncePerProcess",
            &i.can_be_instantiated_only_once_per_process,
            false,
        ),
        can_get_and_set_fmu_state: cx.flag(
            "canGetAndSetFMUState",
            &i.can_get_and_set_fmu_state,
            false,
        ),
        can_serialize_fmu_state: cx.flag("canSerializeFMUState", &i.can_serialize_fmu_state, false),
        provides_directional_derivatives: cx.flag(
            "providesDirectionalDerivatives",
            &i.provides_directional_derivatives,
            false,
        ),
        provides_adjoint_derivatives: cx.flag(
            "providesAdjointDerivatives",
            &i.provides_adjoint_derivatives,
            false,
        ),
        can_interpolate_inputs: cx.flag("canInterpolateInputs", &i.can_interpolate_inputs, false),
        max_output_derivative_order: cx
            .u32("maxOutputDerivativeOrder", &i.max_output_derivative_order)
            .unwrap_or(0),
        has_event_mode: cx.flag("hasEventMode", &i.has_event_mode, false),
        provides_intermediate_update: cx.flag(
            "providesIntermediateUpdate",
            &i.provides_intermediate_update,
            false,
        ),
        might_return_early_from_do_step: cx.flag(
            "mightReturnEarlyFromDoStep",
            &i.might_return_early_from_do_step,
            false,
        ),
        can_return_early_after_intermediate_update: cx.flag(
            "canReturnEarlyAfterIntermediateUpdate",
            &i.can_return_early_after_intermediate_update,
            false,
        ),
        recommended_intermediate_input_smoothness: cx
            .i32(
                "recommendedIntermediateInputSmoothness",
                &i.recommended_intermediate_input_smoothness,
            )
            .unwrap_or(0),
        fixed_internal_step_size,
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
        .map(|n| doc.children_named(n, &TYPE_ELEMENTS))
        .unwrap_or_default();
    let mut out = Vec::new();
    for (k, (ty, a)) in raw.types.iter().filter_map(TypeKind::split).enumerate() {
        let type_node = nodes.get(k).copied();
        let pos = doc.pos_or(type_node, node.unwrap_or(Doc::ROOT));
        let mut cx = Ctx::new(
            diag,
            pos,
            format!("<{}Type>", ty.element_name(FmiVersion::Fmi3)),
        );
        let name = cx.required("name", &a.name).unwrap_or_default().to_owned();
        if a.name.is_some() {
            cx.what = format!("type \"{name}\"");
        }
        cx.flag("relativeQuantity", &a.relative_quantity, false);
        cx.flag("unbounded", &a.unbounded, false);
        cx.u64("maxSize", &a.max_size);
        let ranged = common::int_range(ty).is_some() || ty.is_float();
        let items = if ty == VariableType::Enumeration {
            common::items(&a.items, type_node, doc, &name, pos, diag)
        } else {
            Vec::new()
        };
        let mut cx = Ctx::new(diag, pos, format!("type \"{name}\""));
        out.push(TypeDefinition {
            description: a.description.clone(),
            ty,
            quantity: a.quantity.clone(),
            unit: if ty.is_float() { a.unit.clone() } else { None },
            display_unit: if ty.is_float() {
                a.display_unit.clone()
            } else {
                None
            },
            min: if ranged {
                cx.bound("min", ty, &a.min)
            } else {
                None
            },
            max: if ranged {
                cx.bound("max", ty, &a.max)
            } else {
                None
            },
            nominal: if ty.is_float() {
                cx.f64("nominal", &a.nominal)
            } else {
                None
            },
            items,
            line: pos.line,
            column: pos.column,
            name,
        });
    }
    out
}

/// A reference to another variable by value reference, resolved once all are known.
struct Reference {
    /// Index of the referring variable.
    from: usize,
    /// What refers: `derivative`, `previous`, `clocks`, a `<Dimension>`.
    what: &'static str,
    /// The value reference.
    vr: u32,
    /// Where to report.
    pos: Pos,
}

/// Converts `<ModelVariables>`; returns the variables, their facts and the value-reference
/// index.
fn variables(
    raw: Option<&ModelVariables>,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> (Vec<ScalarVariable>, Vec<VarFacts>, HashMap<u32, usize>) {
    let mut variables = Vec::new();
    let mut facts = Vec::new();
    let mut by_vr = HashMap::new();
    let Some(raw) = raw else {
        return (variables, facts, by_vr);
    };
    let node = doc.child(Doc::ROOT, "ModelVariables");
    let nodes = node
        .map(|n| doc.children_named(n, &VARIABLE_ELEMENTS))
        .unwrap_or_default();
    let mut references = Vec::new();
    for (k, (ty, rv)) in raw
        .variables
        .iter()
        .filter_map(VariableKind::split)
        .enumerate()
    {
        let var_node = nodes.get(k).copied();
        let pos = doc.pos_or(var_node, node.unwrap_or(Doc::ROOT));
        let (v, f) = variable(
            ty,
            rv,
            var_node,
            pos,
            doc,
            diag,
            &mut references,
            variables.len(),
        );
        if f.vr_ok {
            by_vr.entry(v.value_reference).or_insert(variables.len());
        }
        variables.push(v);
        facts.push(f);
    }
    for r in references {
        let from = variables
            .get(r.from)
            .map_or(String::new(), |v| v.name.clone());
        let target = by_vr
            .get(&r.vr)
            .and_then(|&t| variables.get(t).map(|v| (t, v)));
        let Some((t, target)) = target else {
            diag.at(
                r.pos,
                format!(
                    "{} of variable \"{from}\" refers to value reference {}, which no variable \
                     has",
                    r.what, r.vr
                ),
            );
            continue;
        };
        let problem = match r.what {
            "derivative" if !target.ty.is_float() => Some("a Float32 or Float64 state"),
            "clocks" if target.ty != VariableType::Clock => Some("a Clock"),
            "a <Dimension>"
                if !(target.structural_parameter
                    || target.variability == Variability::Constant)
                    || common::int_range(target.ty).is_none() =>
            {
                Some("an integer structural parameter or constant")
            }
            _ => None,
        };
        if let Some(want) = problem {
            diag.at(
                r.pos,
                format!(
                    "{} of variable \"{from}\" refers to \"{}\" (value reference {}), but it \
                     must refer to {want}",
                    r.what, target.name, r.vr
                ),
            );
        } else if let Some(v) = variables.get_mut(r.from).filter(|_| r.what == "derivative") {
            v.derivative = Some(t);
        }
    }
    (variables, facts, by_vr)
}

/// Converts one variable element.
#[allow(clippy::too_many_arguments)]
fn variable(
    ty: VariableType,
    rv: &RawVariable,
    var_node: Option<usize>,
    pos: Pos,
    doc: &Doc,
    diag: &mut Diagnostics,
    references: &mut Vec<Reference>,
    index: usize,
) -> (ScalarVariable, VarFacts) {
    let element = ty.element_name(FmiVersion::Fmi3);
    let mut cx = Ctx::new(diag, pos, format!("<{element}>"));
    let name = cx.required("name", &rv.name).map(str::to_owned);
    if let Some(n) = &name {
        cx.what = format!("variable \"{n}\"");
    }
    let vr = cx
        .required("valueReference", &rv.value_reference)
        .and_then(|_| cx.u32("valueReference", &rv.value_reference));
    let (causality, structural) = cx
        .choice("causality", &rv.causality, &CAUSALITY)
        .unwrap_or((Causality::Local, false));
    let variability = cx.choice("variability", &rv.variability, &VARIABILITY);
    let initial = cx.choice("initial", &rv.initial, &INITIAL);
    for (attr, value) in [
        (
            "canHandleMultipleSetPerTimeInstant",
            &rv.can_handle_multiple_set_per_time_instant,
        ),
        ("intermediateUpdate", &rv.intermediate_update),
        ("relativeQuantity", &rv.relative_quantity),
        ("unbounded", &rv.unbounded),
        ("reinit", &rv.reinit),
        ("canBeDeactivated", &rv.can_be_deactivated),
        ("supportsFraction", &rv.supports_fraction),
    ] {
        cx.flag(attr, value, false);
    }
    cx.u32("priority", &rv.priority);
    cx.u64("maxSize", &rv.max_size);
    cx.u64("resolution", &rv.resolution);
    cx.u64("intervalCounter", &rv.interval_counter);
    cx.u64("shiftCounter", &rv.shift_counter);
    cx.f64("intervalDecimal", &rv.interval_decimal);
    cx.f64("shiftDecimal", &rv.shift_decimal);
    cx.choice(
        "intervalVariability",
        &rv.interval_variability,
        &INTERVAL_VARIABILITY,
    );

    let mut v = ScalarVariable::new(name.clone().unwrap_or_default(), vr.unwrap_or(0), ty, pos);
    v.description = rv.description.clone();
    v.causality = causality;
    v.structural_parameter = structural;
    v.variability = variability.unwrap_or(if ty.is_float() {
        Variability::Continuous
    } else {
        Variability::Discrete
    });
    v.initial = initial;
    v.declared_type = rv.declared_type.clone();
    v.quantity = rv.quantity.clone();
    if ty.is_float() {
        v.unit = rv.unit.clone();
        v.display_unit = rv.display_unit.clone();
        v.nominal = cx.f64("nominal", &rv.nominal);
    }
    if ty.is_float() || common::int_range(ty).is_some() {
        v.min = cx.bound("min", ty, &rv.min);
        v.max = cx.bound("max", ty, &rv.max);
    }

    // Dimensions, then start (whose number of values depends on them).
    let dim_nodes = var_node
        .map(|n| doc.children_named(n, &["Dimension"]))
        .unwrap_or_default();
    for (j, d) in rv.dimensions.iter().enumerate() {
        let dpos = dim_nodes.get(j).map_or(pos, |&n| doc.pos(n));
        let what = cx.what.clone();
        let mut dcx = Ctx::new(cx.diagnostics(), dpos, format!("a <Dimension> of {what}"));
        let start = dcx.u64("start", &d.start);
        let dim_vr = dcx.u32("valueReference", &d.value_reference);
        if d.start.is_some() == d.value_reference.is_some() {
            dcx.error(format!(
                "a <Dimension> of {what} needs exactly one of start (a fixed size) or \
                 valueReference (a structural parameter giving the size)"
            ));
        }
        if let Some(r) = dim_vr {
            references.push(Reference {
                from: index,
                what: "a <Dimension>",
                vr: r,
                pos: dpos,
            });
        }
        v.dimensions.push(Dimension {
            start,
            value_reference: dim_vr,
        });
    }
    let start_values: Vec<&str> = rv
        .starts
        .iter()
        .filter_map(|s| s.value.as_deref())
        .collect();
    let start = match (&rv.start, start_values.is_empty()) {
        (Some(s), _) => Some(s.clone()),
        (None, false) => Some(start_values.join(" ")),
        (None, true) => None,
    };
    let has_start = start.is_some() || !rv.starts.is_empty();
    if let Some(s) = &start {
        let array = !v.dimensions.is_empty();
        let count = match (&rv.start, ty) {
            (Some(_), VariableType::String) => 1,
            (Some(_), _) => s.split_ascii_whitespace().count(),
            (None, _) => start_values.len(),
        };
        let what = cx.what.clone();
        if ty == VariableType::Clock {
            cx.error(format!(
                "{what} is a Clock, which has no start value; remove start"
            ));
        } else if !array && count > 1 {
            cx.error(format!(
                "{what} is a scalar (it has no <Dimension>), so it takes one start value, not \
                 {count}"
            ));
        } else if rv.start.is_some() && cx.check_values("start", ty, s, array) {
            v.start = Some(s.clone());
        } else if rv.start.is_none() {
            let mut ok = true;
            for value in &start_values {
                ok &= cx.check_values("value of <Start>", ty, value, false);
            }
            if ok {
                v.start = Some(s.clone());
            }
        }
    }

    // References resolved later.
    if let Some(d) = cx.u32("derivative", &rv.derivative) {
        references.push(Reference {
            from: index,
            what: "derivative",
            vr: d,
            pos,
        });
    }
    if let Some(p) = cx.u32("previous", &rv.previous) {
        references.push(Reference {
            from: index,
            what: "previous",
            vr: p,
            pos,
        });
    }
    for c in cx.u32_list("clocks", &rv.clocks).unwrap_or_default() {
        references.push(Reference {
            from: index,
            what: "clocks",
            vr: c,
            pos,
        });
    }

    let alias_nodes = var_node
        .map(|n| doc.children_named(n, &["Alias"]))
        .unwrap_or_default();
    let mut alias_pos = Vec::new();
    for (j, a) in rv.aliases.iter().enumerate() {
        let apos = alias_nodes.get(j).map_or(pos, |&n| doc.pos(n));
        let what = cx.what.clone();
        let mut acx = Ctx::new(cx.diagnostics(), apos, format!("an <Alias> of {what}"));
        if let Some(alias) = acx.required("name", &a.name) {
            v.aliases.push(alias.to_owned());
            alias_pos.push(apos);
        }
    }
    let facts = VarFacts {
        pos,
        type_pos: pos,
        name_ok: name.is_some(),
        vr_ok: vr.is_some(),
        has_start,
        variability_given: variability.is_some(),
        alias_pos,
    };
    (v, facts)
}

/// Converts `<ModelStructure>` into the lists of `md`.
fn structure(
    ms: &ModelStructure,
    ms_node: Option<usize>,
    doc: &Doc,
    by_vr: &HashMap<u32, usize>,
    md: &mut ModelDescription,
    diag: &mut Diagnostics,
) {
    let nodes = ms_node
        .map(|n| doc.children_named(n, &STRUCTURE_ORDER_3))
        .unwrap_or_default();
    let known = ms.unknowns.iter().filter_map(|u| match u {
        UnknownKind::Output(x) => Some(("Output", x)),
        UnknownKind::ContinuousStateDerivative(x) => Some(("ContinuousStateDerivative", x)),
        UnknownKind::ClockedState(x) => Some(("ClockedState", x)),
        UnknownKind::InitialUnknown(x) => Some(("InitialUnknown", x)),
        UnknownKind::EventIndicator(x) => Some(("EventIndicator", x)),
        UnknownKind::Other => None,
    });
    for (k, (element, u)) in known.enumerate() {
        let pos = doc.pos_or(nodes.get(k).copied(), ms_node.unwrap_or(Doc::ROOT));
        let mut cx = Ctx::new(diag, pos, format!("<{element}>"));
        let Some(vr) = cx
            .required("valueReference", &u.value_reference)
            .and_then(|_| cx.u32("valueReference", &u.value_reference))
        else {
            continue;
        };
        cx.what = format!("<{element} valueReference=\"{vr}\">");
        let Some(&variable) = by_vr.get(&vr) else {
            cx.error(format!(
                "<{element} valueReference=\"{vr}\"> refers to value reference {vr}, which no \
                 variable has"
            ));
            continue;
        };
        let dependencies = cx.u32_list("dependencies", &u.dependencies).map(|list| {
            list.into_iter()
                .filter_map(|d| {
                    let found = by_vr.get(&d).copied();
                    if found.is_none() {
                        cx.error(format!(
                            "dependencies of <{element} valueReference=\"{vr}\"> lists value \
                             reference {d}, which no variable has"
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
        if element == "ContinuousStateDerivative"
            && md
                .variables
                .get(variable)
                .is_some_and(|v| v.derivative.is_none())
        {
            let name = md.variables.get(variable).map_or("", |v| v.name.as_str());
            cx.error(format!(
                "<ContinuousStateDerivative valueReference=\"{vr}\"> names variable \"{name}\", \
                 which has no derivative attribute; list only state derivatives (variables with \
                 derivative=\"...\")"
            ));
        }
        let d = Dependency {
            variable,
            dependencies,
            dependencies_kind,
            line: pos.line,
            column: pos.column,
        };
        match element {
            "Output" => md.outputs.push(d),
            "ContinuousStateDerivative" => md.derivatives.push(d),
            "ClockedState" => md.clocked_states.push(d),
            "InitialUnknown" => md.initial_unknowns.push(d),
            _ => md.event_indicators.push(d),
        }
    }
}
