//! Tests of the reader: our own FMUs' XML, hand-written documents of both versions using every
//! feature, the helper methods, and robustness against truncated and damaged input.

use super::*;
use crate::{
    DefaultExperiment, LogCategory, ModelSpec, ScalarType, Unit, Variable, write_model_description,
};

/// The model descriptions committed next to the crate.
const COMMITTED: [(&str, &str); 6] = [
    (
        "AirMotor/fmi2",
        include_str!("../../AirMotor/fmi2/modelDescription.xml"),
    ),
    (
        "AirMotor/fmi3",
        include_str!("../../AirMotor/fmi3/modelDescription.xml"),
    ),
    (
        "SpeedController/fmi2",
        include_str!("../../SpeedController/fmi2/modelDescription.xml"),
    ),
    (
        "SpeedController/fmi3",
        include_str!("../../SpeedController/fmi3/modelDescription.xml"),
    ),
    (
        "AirMotorServo/fmi2",
        include_str!("../../AirMotorServo/fmi2/modelDescription.xml"),
    ),
    (
        "AirMotorServo/fmi3",
        include_str!("../../AirMotorServo/fmi3/modelDescription.xml"),
    ),
];

/// An FMI 2.0 document with every variable type, units, types and annotations.
const FULL_FMI2: &str = include_str!("testdata/full_fmi2.xml");

/// An FMI 3.0 document with every variable type, arrays, aliases, clocks and annotations.
const FULL_FMI3: &str = include_str!("testdata/full_fmi3.xml");

/// Reads a document that must be valid.
fn read(xml: &str) -> ModelDescription {
    match read_model_description(xml) {
        Ok(md) => md,
        Err(_) => panic!("{:#?}", check_model_description(xml)),
    }
}

/// A spec using every feature our writer has.
fn spec() -> ModelSpec {
    let de = DefaultExperiment {
        start_time: 0.0,
        stop_time: 4.0,
        step_size: 0.02,
    };
    let mut y = Variable::output("y")
        .describe("out")
        .unit("bar")
        .display("kPa");
    y.dependencies = vec![1];
    let vars = vec![
        Variable::time(),
        Variable::input("u", 1.5)
            .describe("a \"quoted\" <input> & more")
            .unit("bar")
            .range(0.0, 10.0),
        y,
        Variable::discrete_output("state", ScalarType::Int32),
        Variable::discrete_output("ok", ScalarType::Boolean),
        Variable::parameter("n", ScalarType::Int32, 3.0)
            .describe("count")
            .range(1.0, 9.0),
        Variable::parameter("gain", ScalarType::Float64, 0.25)
            .tunable()
            .prefixed("ctl."),
        Variable::parameter("enabled", ScalarType::Boolean, 1.0),
    ];
    let units = vec![
        Unit::new(
            "bar",
            Some(crate::BaseUnit {
                kg: 1,
                m: -1,
                s: -2,
                a: 0,
                rad: 0,
                factor: 1e5,
            }),
        )
        .display("kPa", 100.0, 0.0),
        Unit::new(
            "s",
            Some(crate::BaseUnit {
                s: 1,
                factor: 1.0,
                ..Default::default()
            }),
        ),
    ];
    let cats = vec![LogCategory {
        name: "logEvents".into(),
        description: "events".into(),
    }];
    ModelSpec::new("Spec", "a test model", vars, units, de, cats)
}

#[test]
fn round_trips_what_our_writer_writes_in_both_versions() {
    let spec = spec();
    for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let md = read(&write_model_description(&spec, version));
        assert_eq!(md.fmi_version, version);
        assert_eq!(md.model_name, "Spec");
        assert_eq!(md.token, spec.token());
        assert_eq!(md.description.as_deref(), Some("a test model"));
        assert_eq!(md.generation_tool.as_deref(), Some("airmotor"));
        assert_eq!(md.variable_naming_convention, "structured");
        let cs = md.co_simulation.as_ref().expect("co-simulation");
        assert_eq!(cs.model_identifier, "Spec");
        assert!(cs.can_handle_variable_communication_step_size);
        assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
        assert!(!cs.can_be_instantiated_only_once_per_process);
        assert_eq!(md.model_exchange, None);
        let de = md.default_experiment.expect("default experiment");
        assert_eq!(
            (de.start_time, de.stop_time, de.step_size, de.tolerance),
            (Some(0.0), Some(4.0), Some(0.02), None)
        );
        assert_eq!(
            md.log_categories,
            vec![("logEvents".to_owned(), Some("events".to_owned()))]
        );
        let bar = md.unit("bar").expect("bar");
        let base = bar.base_unit.expect("base unit");
        assert_eq!((base.kg, base.m, base.s, base.factor), (1, -1, -2, 1e5));
        assert_eq!(bar.display_units[0].name, "kPa");
        assert_eq!(bar.display_units[0].factor, 100.0);
        assert_eq!(md.variables.len(), spec.variables.len());
        for (v, s) in md.variables.iter().zip(&spec.variables) {
            assert_eq!(v.name, s.name);
            assert_eq!(v.value_reference, s.value_reference);
            assert_eq!(v.causality, s.causality, "{}", v.name);
            assert_eq!(v.variability, s.variability, "{}", v.name);
            assert_eq!(v.initial, s.initial, "{}", v.name);
            let ty = match s.ty {
                ScalarType::Float64 => VariableType::Float64,
                ScalarType::Int32 => VariableType::Int32,
                ScalarType::Boolean => VariableType::Boolean,
            };
            assert_eq!(v.ty, ty);
            assert_eq!(v.start_f64(), s.start, "{}", v.name);
            assert_eq!(v.unit, s.unit);
            assert_eq!(v.display_unit, s.display_unit);
            assert_eq!((v.min, v.max), (s.min, s.max), "{}", v.name);
            assert_eq!(
                v.description.as_deref().unwrap_or(""),
                s.description,
                "{}",
                v.name
            );
        }
        assert_eq!(md.variable("u").map(|v| v.line), Some(md.variables[1].line));
        let outs: Vec<&str> = md.outputs().map(|v| v.name.as_str()).collect();
        assert_eq!(outs, ["y", "state", "ok"]);
        assert_eq!(md.outputs.len(), 3);
        assert_eq!(md.outputs[0].variable, 2);
        assert_eq!(md.outputs[0].dependencies, Some(vec![1]));
        assert_eq!(md.outputs[1].dependencies, Some(vec![]));
        assert_eq!(
            md.initial_unknowns
                .iter()
                .map(|d| d.variable)
                .collect::<Vec<_>>(),
            [2, 3, 4]
        );
    }
}

#[test]
fn reads_the_committed_model_descriptions_alike_in_both_versions() {
    for pair in COMMITTED.chunks(2) {
        let [(name2, xml2), (name3, xml3)] = pair else {
            unreachable!()
        };
        let two = read(xml2);
        let three = read(xml3);
        assert_eq!(two.fmi_version, FmiVersion::Fmi2, "{name2}");
        assert_eq!(three.fmi_version, FmiVersion::Fmi3, "{name3}");
        assert_eq!(two.model_name, three.model_name);
        assert!(
            two.token.starts_with('{') && two.token.len() == 38,
            "{name2}"
        );
        assert!(xml2.contains(&format!("guid=\"{}\"", two.token)));
        assert!(xml3.contains(&format!("instantiationToken=\"{}\"", three.token)));
        assert!(two.co_simulation.is_some() && three.co_simulation.is_some());
        assert_eq!(two.units, three.units, "{name2}: the same units");
        assert_eq!(two.variables.len(), three.variables.len(), "{name2}");
        for (a, b) in two.variables.iter().zip(&three.variables) {
            assert_eq!(
                (&a.name, a.causality, a.variability, a.initial, a.ty),
                (&b.name, b.causality, b.variability, b.initial, b.ty)
            );
            assert_eq!(a.start_f64(), b.start_f64(), "{}", a.name);
            assert_eq!((a.min, a.max, &a.unit), (b.min, b.max, &b.unit));
        }
        let deps = |md: &ModelDescription| -> Vec<(usize, Option<Vec<usize>>)> {
            md.outputs
                .iter()
                .map(|d| (d.variable, d.dependencies.clone()))
                .collect()
        };
        assert_eq!(deps(&two), deps(&three), "{name2}: outputs");
        assert_eq!(two.outputs.len(), two.outputs().count());
        assert!(two.inputs().count() > 0 || two.parameters().count() > 0);
    }
}

#[test]
fn reads_every_feature_of_an_fmi2_document() {
    let md = read(FULL_FMI2);
    assert_eq!(md.fmi_version, FmiVersion::Fmi2);
    assert_eq!(md.model_name, "Full2");
    assert_eq!(md.token, "{8c4e810f-3df3-4a00-8276-176fa3c9f000}");
    assert_eq!(md.author.as_deref(), Some("A. Author"));
    assert_eq!(md.version.as_deref(), Some("1.2"));
    assert_eq!(md.license.as_deref(), Some("MIT"));
    assert_eq!(md.copyright.as_deref(), Some("(c) nobody"));
    assert_eq!(
        md.generation_date_and_time.as_deref(),
        Some("2024-01-01T00:00:00Z")
    );
    assert_eq!(md.number_of_event_indicators, Some(1));
    assert_eq!(md.model_exchange.as_deref(), Some("Full2_me"));
    let cs = md.co_simulation.as_ref().expect("co-simulation");
    assert!(cs.can_interpolate_inputs && cs.can_be_instantiated_only_once_per_process);
    assert!(!cs.can_serialize_fmu_state && cs.provides_directional_derivatives);
    assert_eq!(cs.max_output_derivative_order, 2);
    assert!(!cs.has_event_mode && cs.fixed_internal_step_size.is_none());
    let de = md.default_experiment.expect("experiment");
    assert_eq!(de.tolerance, Some(1e-6));
    assert_eq!(md.log_categories[1], ("logNone".to_owned(), None));

    let k = md.unit("K").expect("K");
    assert_eq!(k.base_unit.map(|b| b.k), Some(1));
    assert_eq!(k.display_units[0].offset, -273.15);
    let odd = md.unit("mol/(A.cd.rad)").and_then(|u| u.base_unit);
    assert_eq!(
        odd.map(|b| (b.mol, b.a, b.cd, b.rad)),
        Some((1, -1, -1, -1))
    );
    assert!(md.unit("1").is_some_and(|u| u.base_unit.is_none()));

    let mode = md.type_definition("Mode").expect("Mode");
    assert_eq!(mode.ty, VariableType::Enumeration);
    assert_eq!(mode.items.len(), 3);
    assert_eq!(mode.items[0].description.as_deref(), Some("Off"));
    assert_eq!(
        md.type_definition("Count").map(|t| t.max),
        Some(Some(100.0))
    );

    let types: Vec<VariableType> = md.variables.iter().map(|v| v.ty).collect();
    for ty in [
        VariableType::Float64,
        VariableType::Int32,
        VariableType::Boolean,
        VariableType::String,
        VariableType::Enumeration,
    ] {
        assert!(types.contains(&ty), "{ty}");
    }
    let t = md.variable("T").expect("T");
    assert_eq!(t.declared_type.as_deref(), Some("Temperature"));
    assert_eq!(t.unit.as_deref(), Some("K"), "inherited from the type");
    assert_eq!(t.display_unit.as_deref(), Some("degC"));
    assert_eq!((t.min, t.nominal), (Some(0.0), Some(300.0)));
    assert_eq!(t.quantity.as_deref(), Some("ThermodynamicTemperature"));
    assert_eq!(t.description.as_deref(), Some("inlet temperature"));
    assert_eq!(t.effective_initial(), Some(Initial::Exact));
    let x = md.variable("x").expect("x");
    assert_eq!(x.min, Some(f64::NEG_INFINITY));
    assert_eq!(md.variable("der(x)").and_then(|v| v.derivative), Some(2));
    let n = md.variable("n").expect("n");
    assert_eq!(
        (n.start_f64(), n.min, n.max),
        (Some(3.0), Some(0.0), Some(100.0))
    );
    assert_eq!(md.variable("flag").and_then(|v| v.start_f64()), Some(1.0));
    assert_eq!(
        md.variable("label").and_then(|v| v.start.as_deref()),
        Some("hello & bye")
    );
    assert_eq!(md.variable("mode").and_then(|v| v.start_f64()), Some(2.0));
    let on = md.variable("on").expect("on");
    assert_eq!(on.variability, Variability::Discrete);
    assert_eq!(on.effective_initial(), Some(Initial::Calculated));
    let c = md.variable("c").expect("c");
    assert_eq!(
        (c.causality, c.variability),
        (Causality::Local, Variability::Constant)
    );
    // Aliases share the value reference; lookup finds the first.
    assert_eq!(
        md.variable_by_value_reference(4).map(|v| v.name.as_str()),
        Some("y")
    );
    assert_eq!(md.variable("y_alias").map(|v| v.value_reference), Some(4));
    // Lines are those of the <ScalarVariable> elements.
    let line_of_k = FULL_FMI2
        .lines()
        .position(|l| l.contains("name=\"k\""))
        .map(|i| i + 1);
    assert_eq!(md.variable("k").map(|v| v.line), line_of_k);
    assert_eq!(md.variable("k").map(|v| v.column), Some(5));

    assert_eq!(md.outputs.len(), 3);
    assert_eq!(md.outputs[0].variable, 8);
    assert_eq!(md.outputs[0].dependencies, Some(vec![1, 5]));
    assert_eq!(
        md.outputs[0].dependencies_kind,
        Some(vec![DependencyKind::Dependent, DependencyKind::Constant])
    );
    assert_eq!(md.outputs[1].dependencies, Some(vec![]));
    assert_eq!(md.outputs[2].dependencies, None);
    assert_eq!(md.derivatives.len(), 1);
    assert_eq!(md.derivatives[0].variable, 3);
    assert_eq!(md.initial_unknowns.len(), 4);
    assert_eq!(md.inputs().count(), 2);
    assert_eq!(md.parameters().count(), 4);
}

#[test]
fn reads_every_feature_of_an_fmi3_document() {
    let md = read(FULL_FMI3);
    assert_eq!(md.fmi_version, FmiVersion::Fmi3);
    assert_eq!(md.token, "{3a9b2b1e-0000-4000-8000-000000000003}");
    assert_eq!(md.variable_naming_convention, "flat");
    assert_eq!(md.model_exchange.as_deref(), Some("Full3_me"));
    assert_eq!(md.scheduled_execution.as_deref(), Some("Full3_se"));
    let cs = md.co_simulation.as_ref().expect("co-simulation");
    assert_eq!(cs.fixed_internal_step_size, Some(0.001));
    assert!(cs.has_event_mode && cs.provides_intermediate_update);
    assert!(cs.might_return_early_from_do_step && cs.can_return_early_after_intermediate_update);
    assert!(cs.provides_adjoint_derivatives && !cs.can_interpolate_inputs);
    assert_eq!(cs.recommended_intermediate_input_smoothness, 1);
    assert_eq!(cs.max_output_derivative_order, 1);
    assert_eq!(md.default_experiment.and_then(|d| d.start_time), Some(1.0));
    let rads = md.unit("rad/s").expect("rad/s");
    assert!(rads.display_units[1].inverse);
    assert_eq!(md.type_definitions.len(), 9);
    assert_eq!(md.type_definition("Color").map(|t| t.items.len()), Some(2));

    let all = [
        VariableType::Float32,
        VariableType::Float64,
        VariableType::Int8,
        VariableType::UInt8,
        VariableType::Int16,
        VariableType::UInt16,
        VariableType::Int32,
        VariableType::UInt32,
        VariableType::Int64,
        VariableType::UInt64,
        VariableType::Boolean,
        VariableType::String,
        VariableType::Binary,
        VariableType::Clock,
        VariableType::Enumeration,
    ];
    for ty in all {
        assert!(md.variables.iter().any(|v| v.ty == ty), "{ty}");
    }
    let w = md.variable("w").expect("w");
    assert_eq!(w.variability, Variability::Continuous, "Float64 default");
    assert_eq!(w.unit.as_deref(), Some("rad/s"));
    assert_eq!(w.nominal, Some(100.0));
    let i16 = md.variable("i16").expect("i16");
    assert_eq!(i16.variability, Variability::Discrete, "non-float default");
    assert_eq!(i16.start_f64(), Some(-300.0));
    let n = md.variable("n").expect("n");
    assert!(n.structural_parameter && n.is_parameter());
    assert_eq!(n.causality, Causality::Parameter);
    assert_eq!(
        md.variable("f32").map(|v| (v.min, v.max)),
        Some((Some(0.0), Some(1.0)))
    );
    assert_eq!(md.variable("i8").map(|v| v.min), Some(Some(-10.0)));
    assert_eq!(
        md.variable("u64").and_then(|v| v.start.as_deref()),
        Some("18446744073709551615")
    );
    assert_eq!(
        md.variable("s").and_then(|v| v.start.as_deref()),
        Some("hello")
    );
    assert_eq!(
        md.variable("bin").and_then(|v| v.start.as_deref()),
        Some("0aff")
    );
    assert_eq!(md.variable("bin").and_then(|v| v.start_f64()), None);
    assert_eq!(md.variable("b").and_then(|v| v.start_f64()), Some(1.0));
    assert_eq!(md.variable("color").and_then(|v| v.start_f64()), Some(2.0));
    assert_eq!(
        md.variable("x").map(|v| v.aliases.clone()),
        Some(vec!["x_alias".to_owned()])
    );
    let der = md.variable("der(x)").expect("der(x)");
    assert_eq!(der.derivative, md.variable_index("x"));
    let arr = md.variable("arr").expect("arr");
    assert_eq!(
        arr.dimensions,
        vec![Dimension {
            start: None,
            value_reference: Some(8)
        }]
    );
    assert_eq!(arr.start.as_deref(), Some("1 2 3"));
    assert_eq!(arr.start_f64(), None, "not a single value");
    assert_eq!(md.variable("mat").map(|v| v.dimensions.len()), Some(2));
    let y = md.variable("y").expect("y");
    assert_eq!(y.display_unit.as_deref(), Some("s/rad"));

    let vr = |i: usize| md.variables[i].value_reference;
    assert_eq!(
        md.outputs
            .iter()
            .map(|d| vr(d.variable))
            .collect::<Vec<_>>(),
        [6, 20, 21]
    );
    assert_eq!(md.outputs[0].dependencies, Some(vec![]));
    assert_eq!(
        md.outputs[1]
            .dependencies
            .as_ref()
            .map(|d| d.iter().map(|&i| vr(i)).collect::<Vec<_>>()),
        Some(vec![1, 11])
    );
    assert_eq!(md.outputs[2].dependencies, None);
    assert_eq!(md.derivatives.len(), 1);
    assert_eq!(md.clocked_states.len(), 1);
    assert_eq!(md.initial_unknowns.len(), 3);
    assert_eq!(md.event_indicators.len(), 1);
    assert_eq!(md.inputs().count(), 4);
}

#[test]
fn closest_name_suggests_near_misses_only() {
    let md = read(FULL_FMI3);
    assert_eq!(md.closest_name("der(x)"), Some("der(x)"));
    assert_eq!(md.closest_name("COLOR"), Some("color"));
    assert_eq!(md.closest_name("colour"), Some("color"));
    assert_eq!(md.closest_name("time_"), Some("time"));
    assert_eq!(md.closest_name("completely_different"), None);
    assert_eq!(md.closest_name("q"), None);
    assert_eq!(md.closest_name(""), None);
    assert!(md.variable("colour").is_none());
    assert_eq!(edit_distance(&['a', 'b'], &[]), 2);
}

#[test]
fn start_values_convert_to_numbers() {
    let mut v = ScalarVariable::new("b".into(), 0, VariableType::Boolean, Pos::default());
    for (text, want) in [("true", 1.0), ("false", 0.0), ("1", 1.0), ("0", 0.0)] {
        v.start = Some(text.into());
        assert_eq!(v.start_f64(), Some(want), "{text}");
    }
    v.start = Some("yes".into());
    assert_eq!(v.start_f64(), None);
    v.ty = VariableType::UInt64;
    v.start = Some(" 18446744073709551615 ".into());
    assert_eq!(v.start_f64(), Some(18446744073709551615.0));
    v.ty = VariableType::Float32;
    v.start = Some("INF".into());
    assert_eq!(v.start_f64(), Some(f64::INFINITY));
    v.ty = VariableType::String;
    v.start = Some("1".into());
    assert_eq!(v.start_f64(), None);
}

#[test]
fn errors_display_their_place() {
    let both = ReadError {
        line: Some(14),
        column: Some(5),
        message: "duplicate".into(),
    };
    assert_eq!(both.to_string(), "line 14, column 5: duplicate");
    let line = ReadError {
        column: None,
        ..both.clone()
    };
    assert_eq!(line.to_string(), "line 14: duplicate");
    assert_eq!(ReadError::nowhere("oops").to_string(), "oops");
    let e: &dyn std::error::Error = &both;
    assert!(e.source().is_none());
}

#[test]
fn accepts_a_byte_order_mark_and_no_co_simulation() {
    let xml = format!(
        "\u{feff}{}",
        FULL_FMI2.replace(
            "<CoSimulation modelIdentifier=\"Full2\"",
            "<Removed modelIdentifier=\"Full2\""
        )
    );
    let md = read(&xml);
    assert!(md.co_simulation.is_none());
    assert_eq!(md.model_exchange.as_deref(), Some("Full2_me"));
}

/// Prefixes of a document (every `step` bytes) and copies damaged at every `damage_step`
/// bytes are read without panicking; every prefix is an error.
fn survives_damage(xml: &str, step: usize, damage_step: usize) {
    for end in (0..xml.trim_end().len()).step_by(step) {
        if let Some(prefix) = xml.get(..end) {
            assert!(
                read_model_description(prefix).is_err(),
                "prefix of {end} bytes"
            );
        }
    }
    for (k, at) in (0..xml.len()).step_by(damage_step).enumerate() {
        let (Some(head), Some(tail)) = (xml.get(..at), xml.get(at + 1..)) else {
            continue;
        };
        for replacement in ["<", "\"", "&", "x", "", "/>", "<a>"] {
            let damaged = format!("{head}{replacement}{tail}");
            if k % 2 == 0 {
                let _ = read_model_description(&damaged);
            } else {
                let _ = check_model_description(&damaged);
            }
        }
    }
}

#[test]
fn truncated_and_damaged_fmi2_never_panics() {
    survives_damage(FULL_FMI2, 5, 151);
}

#[test]
fn truncated_and_damaged_fmi3_never_panics() {
    survives_damage(FULL_FMI3, 5, 151);
}

#[test]
fn deeply_nested_annotations_are_read_up_to_the_depth_limit() {
    let depth = xml::MAX_DEPTH - 5;
    let deep = format!("{}{}", "<a>".repeat(depth), "</a>".repeat(depth));
    let ok = FULL_FMI2.replace("<Whatever/>", &deep);
    assert!(read_model_description(&ok).is_ok());
    let too_deep = FULL_FMI2.replace("<Whatever/>", &format!("<b>{deep}</b><b>{deep}{deep}</b>"));
    let e = read_model_description(&too_deep).unwrap_err();
    assert!(e.message.contains("nested more than"), "{e}");
}

#[test]
fn a_prefix_is_an_error_with_a_position() {
    let cut = &FULL_FMI3[..FULL_FMI3.len() / 2];
    let e = read_model_description(cut).unwrap_err();
    assert!(e.line.is_some(), "{e}");
    assert!(e.message.contains("not well-formed"), "{e}");
}
