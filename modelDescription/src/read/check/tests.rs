//! One test per error the reader reports: the line (and column) it points at and what the
//! message says is wrong and what would be right.

use crate::read::{ReadError, check_model_description, read_model_description};

/// The variables of the valid FMI 2.0 base document.
const VARS2: &str = r#"    <ScalarVariable name="time" valueReference="0" causality="independent"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0" unit="bar"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" initial="calculated"><Real/></ScalarVariable>"#;

/// The model structure of the valid FMI 2.0 base document.
const STRUCTURE2: &str = r#"    <Outputs><Unknown index="3" dependencies="2"/></Outputs>"#;

/// The variables of the valid FMI 3.0 base document.
const VARS3: &str = r#"    <Float64 name="time" valueReference="0" causality="independent"/>
    <Float64 name="u" valueReference="1" causality="input" start="0" unit="bar"/>
    <Float64 name="y" valueReference="2" causality="output"/>"#;

/// The model structure of the valid FMI 3.0 base document.
const STRUCTURE3: &str = r#"    <Output valueReference="2" dependencies="1"/>"#;

/// An FMI 2.0 document with these variables and model structure.
fn fmi2(vars: &str, structure: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{{g}}">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions>
    <Unit name="bar"><DisplayUnit name="kPa" factor="100"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="P"><Real unit="bar"/></SimpleType>
    <SimpleType name="E"><Enumeration><Item name="a" value="1"/><Item name="b" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1"/>
  <ModelVariables>
{vars}
  </ModelVariables>
  <ModelStructure>
{structure}
  </ModelStructure>
</fmiModelDescription>
"#
    )
}

/// An FMI 3.0 document with these variables and model structure.
fn fmi3(vars: &str, structure: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{{t}}">
  <CoSimulation modelIdentifier="M"/>
  <UnitDefinitions>
    <Unit name="bar"><DisplayUnit name="kPa" factor="100"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="P" unit="bar"/>
    <EnumerationType name="E"><Item name="a" value="1"/></EnumerationType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1"/>
  <ModelVariables>
{vars}
  </ModelVariables>
  <ModelStructure>
{structure}
  </ModelStructure>
</fmiModelDescription>
"#
    )
}

/// The base FMI 2.0 document with one more variable (index 4).
fn fmi2_with(var: &str) -> String {
    fmi2(&format!("{VARS2}\n    {var}"), STRUCTURE2)
}

/// The base FMI 3.0 document with one more variable.
fn fmi3_with(var: &str) -> String {
    fmi3(&format!("{VARS3}\n    {var}"), STRUCTURE3)
}

/// The 1-based line of the first line containing `needle`.
fn line_of(xml: &str, needle: &str) -> usize {
    xml.lines()
        .position(|l| l.contains(needle))
        .map(|i| i + 1)
        .unwrap_or_else(|| panic!("{needle:?} not in the document"))
}

/// The error of a document that must be invalid.
fn error(xml: &str) -> ReadError {
    match read_model_description(xml) {
        Ok(_) => panic!("expected an error in\n{xml}"),
        Err(e) => e,
    }
}

/// Asserts the document's first error is on the line of `needle` and says all of `says`.
#[track_caller]
fn assert_error(xml: &str, needle: &str, says: &[&str]) -> ReadError {
    let e = error(xml);
    assert_eq!(e.line, Some(line_of(xml, needle)), "{e}");
    for s in says {
        assert!(e.message.contains(s), "{e}\n  should say: {s}");
    }
    e
}

#[test]
fn the_base_documents_are_valid() {
    let two = read_model_description(&fmi2(VARS2, STRUCTURE2)).unwrap();
    assert_eq!(two.variables.len(), 3);
    let three = read_model_description(&fmi3(VARS3, STRUCTURE3)).unwrap();
    assert_eq!(three.outputs[0].dependencies, Some(vec![1]));
}

#[test]
fn xml_that_is_not_well_formed_is_located() {
    let xml = fmi2(VARS2, STRUCTURE2).replace("</ModelVariables>", "</ModelVariable>");
    let e = assert_error(
        &xml,
        "</ModelVariable>",
        &["not well-formed XML", "ModelVariable"],
    );
    assert!(e.column.is_some());
    assert!(
        e.to_string()
            .starts_with(&format!("line {}, column ", e.line.unwrap_or(0)))
    );
}

#[test]
fn a_truncated_document_names_the_unclosed_element() {
    let full = fmi3(VARS3, STRUCTURE3);
    let cut = &full[..full.find("<ModelStructure>").unwrap_or(0)];
    let e = error(cut);
    assert!(
        e.message.contains("ends before <fmiModelDescription>"),
        "{e}"
    );
    assert!(e.message.contains("opened at line 2"), "{e}");
    assert_eq!(e.line, Some(cut.lines().count()));
}

#[test]
fn unknown_entities_are_not_well_formed() {
    let xml =
        fmi2_with(r#"<ScalarVariable name="a&nbsp;b" valueReference="9"><Real/></ScalarVariable>"#);
    assert_error(&xml, "a&nbsp;b", &["not well-formed", "ScalarVariable"]);
}

#[test]
fn the_root_must_be_fmi_model_description() {
    let xml = "<?xml version=\"1.0\"?>\n<modelDescription fmiVersion=\"2.0\"/>\n";
    assert_error(
        xml,
        "<modelDescription",
        &["<modelDescription>", "<fmiModelDescription>"],
    );
}

#[test]
fn fmi_version_is_required_and_must_be_2_0_or_3_0() {
    let xml = fmi2(VARS2, STRUCTURE2).replace(" fmiVersion=\"2.0\"", "");
    assert_error(&xml, "<fmiModelDescription", &["fmiVersion", "\"2.0\""]);
    let xml = fmi2(VARS2, STRUCTURE2).replace("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"");
    assert_error(
        &xml,
        "<fmiModelDescription",
        &["fmiVersion=\"1.0\" is not supported", "\"3.0.x\""],
    );
    let xml = fmi3(VARS3, STRUCTURE3).replace("fmiVersion=\"3.0\"", "fmiVersion=\"3.1\"");
    assert_error(&xml, "<fmiModelDescription", &["\"3.1\""]);
    let xml = fmi3(VARS3, STRUCTURE3).replace("fmiVersion=\"3.0\"", "fmiVersion=\"3.0.2\"");
    assert!(read_model_description(&xml).is_ok());
}

#[test]
fn model_name_and_token_are_required() {
    let xml = fmi2(VARS2, STRUCTURE2).replace(" modelName=\"M\"", "");
    assert_error(
        &xml,
        "<fmiModelDescription",
        &["missing the required attribute modelName"],
    );
    let xml = fmi2(VARS2, STRUCTURE2).replace(" guid=\"{g}\"", "");
    assert_error(
        &xml,
        "<fmiModelDescription",
        &["missing the required attribute guid"],
    );
    let xml = fmi3(VARS3, STRUCTURE3).replace(" instantiationToken=\"{t}\"", "");
    assert_error(
        &xml,
        "<fmiModelDescription",
        &["missing the required attribute instantiationToken"],
    );
    let xml = fmi3(VARS3, STRUCTURE3).replace(" modelIdentifier=\"M\"", "");
    assert_error(
        &xml,
        "<CoSimulation",
        &["<CoSimulation>", "modelIdentifier"],
    );
}

#[test]
fn variables_need_a_name_and_a_value_reference() {
    let xml = fmi2_with(r#"<ScalarVariable valueReference="7"><Real/></ScalarVariable>"#);
    assert_error(
        &xml,
        "valueReference=\"7\"",
        &["<ScalarVariable> is missing the required attribute name"],
    );
    let xml = fmi2_with(r#"<ScalarVariable name="novr"><Real/></ScalarVariable>"#);
    let e = assert_error(
        &xml,
        "novr",
        &["variable \"novr\" is missing the required attribute valueReference"],
    );
    assert_eq!(e.column, Some(5));
    let xml = fmi3_with(r#"<Int32 name="novr3"/>"#);
    assert_error(&xml, "novr3", &["valueReference"]);
    let xml = fmi3_with(r#"<Int32 valueReference="9"/>"#);
    assert_error(
        &xml,
        "valueReference=\"9\"",
        &["<Int32> is missing the required attribute name"],
    );
    let xml = fmi2_with(r#"<ScalarVariable name=" " valueReference="9"><Real/></ScalarVariable>"#);
    assert_error(&xml, "name=\" \"", &["empty"]);
}

#[test]
fn top_level_elements_must_come_in_schema_order() {
    let xml = fmi2(VARS2, STRUCTURE2)
        .replace(
            "  <DefaultExperiment startTime=\"0\" stopTime=\"1\"/>\n",
            "",
        )
        .replace(
            "  </ModelVariables>\n",
            "  </ModelVariables>\n  <DefaultExperiment startTime=\"0\"/>\n",
        );
    assert_error(
        &xml,
        "<DefaultExperiment",
        &[
            "ModelVariables must come after DefaultExperiment",
            "VendorAnnotations, ModelVariables",
        ],
    );
    let xml = fmi3(VARS3, STRUCTURE3).replace(
        "  <DefaultExperiment",
        "  <ScheduledExecution modelIdentifier=\"M\"/>\n  <DefaultExperiment",
    );
    assert_error(
        &xml,
        "<ScheduledExecution",
        &[
            "TypeDefinitions must come after ScheduledExecution",
            "ModelExchange, CoSimulation, ScheduledExecution",
        ],
    );
    let xml = fmi2(VARS2, STRUCTURE2).replace(
        "  <ModelVariables>",
        "  <DefaultExperiment/>\n  <ModelVariables>",
    );
    assert_error(&xml, "<DefaultExperiment/>", &["second time", "only one"]);
}

#[test]
fn model_structure_lists_must_come_in_schema_order() {
    let xml = fmi3(
        &format!(
            "{VARS3}\n    <Float64 name=\"x\" valueReference=\"3\" initial=\"exact\" start=\"0\"/>"
        ),
        "    <InitialUnknown valueReference=\"2\"/>\n    <Output valueReference=\"2\"/>",
    );
    assert_error(
        &xml,
        "<Output valueReference",
        &["InitialUnknown must come after Output"],
    );
}

#[test]
fn model_variables_are_required() {
    let xml = "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"M\" guid=\"g\">\n  <ModelStructure/>\n</fmiModelDescription>";
    assert_error(
        xml,
        "<fmiModelDescription",
        &["no <ModelVariables>", "required"],
    );
}

#[test]
fn list_elements_must_stand_together() {
    let xml = fmi2(VARS2, STRUCTURE2).replace(
        "    <Unit name=\"bar\">",
        "    <Unit name=\"s\"/>\n    <Other/>\n    <Unit name=\"bar\">",
    );
    assert_error(
        &xml,
        "<Unit name=\"bar\"",
        &["must stand together", "<Other>"],
    );
    let xml = fmi2(VARS2, STRUCTURE2).replace(
        "<Unit name=\"bar\">",
        "<Unit name=\"bar\"><BaseUnit m=\"1\"/><BaseUnit m=\"2\"/>",
    );
    assert_error(
        &xml,
        "<BaseUnit m=\"1\"",
        &["<BaseUnit> appears a second time"],
    );
    let xml = fmi3_with(
        "<String name=\"s\" valueReference=\"9\" causality=\"parameter\" variability=\"fixed\">\n      \
         <Start value=\"a\"/>text<Start value=\"b\"/><Dimension start=\"2\"/></String>",
    );
    assert_error(
        &xml,
        "<Start value=\"a\"/>",
        &[
            "<Start> elements of <String> must stand together",
            "but text",
        ],
    );
    let xml = fmi3_with(
        "<String name=\"s\" valueReference=\"9\" causality=\"parameter\" variability=\"fixed\">\
         <Start value=\"a\"/><Start value=\"b\"/></String>",
    );
    assert_error(&xml, "name=\"s\"", &["scalar", "not 2"]);
    let xml = fmi2(VARS2, STRUCTURE2)
        .replace("</fmiModelDescription>", "</fmiModelDescription>\ntrailing");
    assert_error(&xml, "trailing", &["text outside the root element"]);
}

#[test]
fn variable_names_must_be_unique() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="u" valueReference="9" causality="local"><Real/></ScalarVariable>"#,
    );
    let first = line_of(&xml, "name=\"u\"");
    let e = assert_error(
        &xml,
        "valueReference=\"9\"",
        &[&format!(
            "duplicate variable name \"u\" (first declared at line {first})"
        )],
    );
    assert_eq!(e.column, Some(5));
    let xml = fmi3_with(r#"<Float64 name="a" valueReference="9"><Alias name="u"/></Float64>"#);
    assert_error(
        &xml,
        "<Alias name=\"u\"",
        &["duplicate alias name", "\"u\""],
    );
}

#[test]
fn fmi3_value_references_must_be_unique() {
    let xml = fmi3_with(r#"<Int32 name="dup" valueReference="1"/>"#);
    let first = line_of(&xml, "name=\"u\"");
    assert_error(
        &xml,
        "name=\"dup\"",
        &[
            "duplicate value reference 1 of variable \"dup\"",
            &format!("\"u\" at line {first}"),
            "own valueReference",
        ],
    );
}

#[test]
fn fmi2_aliases_may_share_a_value_reference() {
    let xml = fmi2(
        &format!(
            "{VARS2}\n    <ScalarVariable name=\"y2\" valueReference=\"2\"><Real/></ScalarVariable>\n    \
             <ScalarVariable name=\"i\" valueReference=\"2\" variability=\"discrete\"><Integer/></ScalarVariable>"
        ),
        STRUCTURE2,
    );
    let md = read_model_description(&xml).unwrap();
    assert_eq!(
        md.variables
            .iter()
            .filter(|v| v.value_reference == 2)
            .count(),
        3
    );
}

#[test]
fn inputs_need_a_start_value() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="u2" valueReference="9" causality="input"><Real/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"u2\"",
        &[
            "variable \"u2\" (causality input) needs a start value",
            "<Real>",
        ],
    );
    let xml = fmi3_with(r#"<Boolean name="u3" valueReference="9" causality="input"/>"#);
    assert_error(
        &xml,
        "name=\"u3\"",
        &["variable \"u3\" (causality input) needs a start value"],
    );
    let xml = fmi3_with(r#"<String name="u4" valueReference="9" causality="input"/>"#);
    assert_error(&xml, "name=\"u4\"", &["<Start value="]);
}

#[test]
fn parameters_constants_and_exact_or_approx_need_a_start_value() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="p" valueReference="9" causality="parameter" variability="fixed"><Real/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"p\"",
        &["(causality parameter) needs a start value"],
    );
    let xml = fmi3_with(r#"<Float64 name="c" valueReference="9" variability="constant"/>"#);
    assert_error(
        &xml,
        "name=\"c\"",
        &["(variability constant) needs a start value"],
    );
    let xml = fmi3_with(r#"<Float64 name="ap" valueReference="9" initial="approx"/>"#);
    assert_error(
        &xml,
        "name=\"ap\"",
        &["(initial approx) needs a start value"],
    );
    let xml = fmi3_with(
        r#"<UInt8 name="sp" valueReference="9" causality="structuralParameter" variability="fixed"/>"#,
    );
    assert_error(
        &xml,
        "name=\"sp\"",
        &["(causality structuralParameter) needs a start value"],
    );
}

#[test]
fn calculated_and_independent_variables_must_not_have_a_start_value() {
    let xml = fmi2(
        &VARS2.replace(
            "initial=\"calculated\"><Real/>",
            "initial=\"calculated\">\n      <Real start=\"1\"/>",
        ),
        STRUCTURE2,
    );
    assert_error(
        &xml,
        "<Real start=\"1\"/>",
        &[
            "variable \"y\" has a start value, but initial=\"calculated\"",
            "remove start",
            "\"exact\" or \"approx\"",
        ],
    );
    let xml = fmi3(
        &VARS3.replace("causality=\"output\"", "causality=\"output\" start=\"1\""),
        STRUCTURE3,
    );
    assert_error(
        &xml,
        "name=\"y\"",
        &["initial defaults to \"calculated\" for causality output"],
    );
    let xml = fmi3(
        &VARS3.replace(
            "causality=\"independent\"",
            "causality=\"independent\" start=\"0\"",
        ),
        STRUCTURE3,
    );
    assert_error(
        &xml,
        "name=\"time\"",
        &["(causality independent) must not have a start value"],
    );
}

#[test]
fn causality_and_variability_must_be_a_valid_combination() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="p" valueReference="9" causality="parameter" variability="continuous"><Real start="1"/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"p\"",
        &[
            "causality parameter with variability continuous",
            "a parameter must be fixed or tunable",
        ],
    );
    let xml = fmi2_with(
        r#"<ScalarVariable name="p" valueReference="9" causality="parameter"><Real start="1"/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"p\"",
        &["variability continuous (the default for a Real without a variability attribute)"],
    );
    let xml = fmi3_with(
        r#"<Float64 name="ic" valueReference="9" causality="input" variability="constant" start="1"/>"#,
    );
    assert_error(
        &xml,
        "name=\"ic\"",
        &["an input must be discrete or continuous"],
    );
    let xml = fmi3_with(
        r#"<Float64 name="ot" valueReference="9" causality="output" variability="tunable"/>"#,
    );
    assert_error(
        &xml,
        "name=\"ot\"",
        &["an output must be constant, discrete or continuous"],
    );
}

#[test]
fn only_floats_can_be_continuous_and_the_independent_variable_is_one() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="n" valueReference="9" variability="continuous"><Integer/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"n\"",
        &[
            "is an Integer with variability continuous",
            "only Real variables",
        ],
    );
    let xml = fmi3_with(r#"<Int32 name="n" valueReference="9" variability="continuous"/>"#);
    assert_error(
        &xml,
        "name=\"n\"",
        &[
            "only Float32 and Float64 variables",
            "variability=\"discrete\"",
        ],
    );
    let xml = fmi3(
        &VARS3.replace("<Float64 name=\"time\"", "<Int32 name=\"time\""),
        STRUCTURE3,
    );
    assert_error(
        &xml,
        "name=\"time\"",
        &["independent variable \"time\" is an Int32", "Float64"],
    );
    let xml = fmi3_with(r#"<Float64 name="t2" valueReference="9" causality="independent"/>"#);
    assert_error(
        &xml,
        "name=\"t2\"",
        &["second independent variable", "\"time\""],
    );
}

#[test]
fn initial_must_be_allowed_for_the_combination() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="cp" valueReference="9" causality="calculatedParameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"cp\"",
        &[
            "initial=\"exact\", which is not allowed for causality calculatedParameter",
            "\"approx\" or \"calculated\"",
        ],
    );
    let xml = fmi2(
        &VARS2.replace(
            "causality=\"input\"",
            "causality=\"input\" initial=\"exact\"",
        ),
        STRUCTURE2,
    );
    assert_error(
        &xml,
        "name=\"u\"",
        &["must not have an initial attribute", "FMI 2.0"],
    );
    let xml = fmi3(
        &VARS3.replace(
            "causality=\"input\"",
            "causality=\"input\" initial=\"exact\"",
        ),
        STRUCTURE3,
    );
    assert!(
        read_model_description(&xml).is_ok(),
        "FMI 3 inputs may say initial=exact"
    );
    let xml = fmi3(
        &VARS3.replace(
            "causality=\"input\"",
            "causality=\"input\" initial=\"approx\"",
        ),
        STRUCTURE3,
    );
    assert_error(
        &xml,
        "name=\"u\"",
        &["initial=\"approx\"", "use initial=\"exact\""],
    );
}

#[test]
fn enumeration_attributes_must_have_a_value_of_the_standard() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="f" valueReference="9" causality="foo"><Real/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"f\"",
        &[
            "attribute causality=\"foo\" of variable \"f\" is not allowed",
            "parameter, calculatedParameter, input, output, local, independent",
        ],
    );
    let xml = fmi3_with(r#"<Float64 name="f" valueReference="9" causality="foo"/>"#);
    assert_error(&xml, "name=\"f\"", &["structuralParameter"]);
    let xml = fmi3_with(r#"<Float64 name="f" valueReference="9" variability="sometimes"/>"#);
    assert_error(
        &xml,
        "name=\"f\"",
        &[
            "variability=\"sometimes\"",
            "constant, fixed, tunable, discrete, continuous",
        ],
    );
    let xml = fmi2_with(
        r#"<ScalarVariable name="f" valueReference="9" initial="maybe"><Real/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"f\"",
        &["initial=\"maybe\"", "exact, approx, calculated"],
    );
    let xml = fmi2(VARS2, STRUCTURE2).replace("guid=", "variableNamingConvention=\"tree\" guid=");
    assert_error(
        &xml,
        "<fmiModelDescription",
        &["variableNamingConvention=\"tree\"", "flat, structured"],
    );
}

#[test]
fn numbers_that_do_not_parse_name_the_attribute() {
    let xml = fmi2_with(r#"<ScalarVariable name="v" valueReference="x"><Real/></ScalarVariable>"#);
    assert_error(
        &xml,
        "name=\"v\"",
        &[
            "attribute valueReference=\"x\" of variable \"v\"",
            "integer from 0 to 4294967295",
        ],
    );
    let xml = fmi2_with(
        "<ScalarVariable name=\"v\" valueReference=\"9\" causality=\"input\">\n      <Real start=\"abc\"/></ScalarVariable>",
    );
    assert_error(
        &xml,
        "start=\"abc\"",
        &["attribute start=\"abc\" of variable \"v\" is not a number"],
    );
    let xml = fmi3_with(r#"<Int8 name="v" valueReference="9" causality="input" start="300"/>"#);
    assert_error(&xml, "name=\"v\"", &["start=\"300\"", "from -128 to 127"]);
    let xml = fmi3_with(r#"<Boolean name="v" valueReference="9" causality="input" start="yes"/>"#);
    assert_error(
        &xml,
        "name=\"v\"",
        &["start=\"yes\"", "true, false, 1 or 0"],
    );
    let xml = fmi3_with(r#"<Float64 name="v" valueReference="9" min="a"/>"#);
    assert_error(&xml, "name=\"v\"", &["min=\"a\""]);
    let xml = fmi3_with(
        r#"<Float64 name="v" valueReference="9" causality="parameter" variability="fixed" start="1 x"><Dimension start="2"/></Float64>"#,
    );
    assert_error(
        &xml,
        "name=\"v\"",
        &["item \"x\" of attribute start=\"1 x\""],
    );
    let xml = fmi3_with(
        r#"<Float64 name="v" valueReference="9" causality="parameter" variability="fixed" start="1 2"/>"#,
    );
    assert_error(&xml, "name=\"v\"", &["scalar", "not 2"]);
    let xml = fmi3_with(
        r#"<Binary name="v" valueReference="9" causality="parameter" variability="fixed"><Start value="xyz"/></Binary>"#,
    );
    assert_error(&xml, "name=\"v\"", &["hexadecimal"]);
    let xml = fmi3_with(r#"<Float64 name="v" valueReference="9" min="2" max="1"/>"#);
    assert_error(&xml, "name=\"v\"", &["min=\"2\" greater than max=\"1\""]);
}

#[test]
fn model_structure_must_refer_to_existing_variables() {
    let xml = fmi2(
        VARS2,
        "    <Outputs><Unknown index=\"3\"/><Unknown index=\"12\"/></Outputs>",
    );
    assert_error(
        &xml,
        "index=\"12\"",
        &[
            "index=\"12\"",
            "refers to no variable",
            "1-based",
            "3 variables",
        ],
    );
    let xml = fmi2(
        VARS2,
        "    <Outputs><Unknown index=\"3\" dependencies=\"2 99\"/></Outputs>",
    );
    assert_error(&xml, "<Outputs>", &["lists 99, which is no variable"]);
    let xml = fmi3(
        VARS3,
        "    <Output valueReference=\"2\"/>\n    <InitialUnknown valueReference=\"77\"/>",
    );
    assert_error(
        &xml,
        "valueReference=\"77\"",
        &["<InitialUnknown valueReference=\"77\">", "no variable has"],
    );
    let xml = fmi3(
        VARS3,
        "    <Output valueReference=\"2\" dependencies=\"5\"/>",
    );
    assert_error(
        &xml,
        "<Output",
        &["lists value reference 5, which no variable has"],
    );
    let xml = fmi3(
        VARS3,
        "    <Output valueReference=\"2\" dependencies=\"1\" dependenciesKind=\"dependent constant\"/>",
    );
    assert_error(&xml, "<Output", &["lists 2 kinds but dependencies lists 1"]);
}

#[test]
fn outputs_must_list_exactly_the_output_variables() {
    let xml = fmi2(VARS2, "    <Outputs>\n    </Outputs>");
    let y = line_of(&xml, "name=\"y\"");
    assert_error(
        &xml,
        "<Outputs>",
        &[
            &format!("output \"y\" (line {y}) is not listed"),
            "add <Unknown index=\"3\"/> in <Outputs>",
        ],
    );
    let xml = fmi3(VARS3, "");
    assert_error(
        &xml,
        "<ModelStructure>",
        &["add <Output valueReference=\"2\"/>"],
    );
    let xml = fmi3(
        VARS3,
        "    <Output valueReference=\"2\"/>\n    <Output valueReference=\"1\"/>",
    );
    assert_error(
        &xml,
        "<Output valueReference=\"1\"",
        &[
            "names variable \"u\"",
            "has causality input",
            "exactly the variables with causality output",
        ],
    );
    let xml = fmi3(
        VARS3,
        "    <Output valueReference=\"2\"/>\n    <Output valueReference=\"2\" dependencies=\"\"/>",
    );
    assert_error(&xml, "dependencies=\"\"", &["listed twice"]);
}

#[test]
fn declared_types_must_exist_and_match() {
    let xml = fmi2_with(
        r#"<ScalarVariable name="d" valueReference="9"><Real declaredType="Q"/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"d\"",
        &[
            "declaredType \"Q\" of variable \"d\" is not defined",
            "the Real types defined are: P",
        ],
    );
    let xml = fmi3_with(r#"<Int32 name="d" valueReference="9" declaredType="P"/>"#);
    assert_error(
        &xml,
        "name=\"d\"",
        &["is a Float64 type", "the variable is an Int32"],
    );
    let xml = fmi3_with(r#"<Enumeration name="e" valueReference="9"/>"#);
    assert_error(&xml, "name=\"e\"", &["Enumeration without declaredType"]);
    let xml = fmi2_with(
        r#"<ScalarVariable name="e" valueReference="9" causality="input"><Enumeration declaredType="E" start="5"/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"e\"",
        &["start=\"5\"", "its values are: 1 (a), 2 (b)"],
    );
    let xml = fmi2_with(
        r#"<ScalarVariable name="d" valueReference="9"><Real declaredType="P"/></ScalarVariable>"#,
    );
    let md = read_model_description(&xml).unwrap();
    assert_eq!(
        md.variable("d").and_then(|v| v.unit.as_deref()),
        Some("bar")
    );
}

#[test]
fn units_and_display_units_must_be_defined() {
    let xml = fmi3_with(r#"<Float64 name="d" valueReference="9" unit="psi"/>"#);
    assert_error(
        &xml,
        "name=\"d\"",
        &[
            "unit \"psi\" of variable \"d\" is not defined in <UnitDefinitions>",
            "bar",
        ],
    );
    let xml = fmi3_with(r#"<Float64 name="d" valueReference="9" unit="bar" displayUnit="MPa"/>"#);
    assert_error(
        &xml,
        "name=\"d\"",
        &["displayUnit \"MPa\"", "its display units are: kPa"],
    );
    let xml = fmi3_with(r#"<Float64 name="d" valueReference="9" displayUnit="kPa"/>"#);
    assert_error(&xml, "name=\"d\"", &["no unit"]);
    let xml = fmi2(VARS2, STRUCTURE2).replace(
        "<SimpleType name=\"P\"><Real unit=\"bar\"/>",
        "<SimpleType name=\"P\"><Real unit=\"atm\"/>",
    );
    assert_error(&xml, "unit=\"atm\"", &["unit \"atm\" of type \"P\""]);
    let xml = fmi2(VARS2, STRUCTURE2).replace(
        "  </UnitDefinitions>",
        "    <Unit name=\"bar\"/>\n  </UnitDefinitions>",
    );
    assert_error(&xml, "<Unit name=\"bar\"/>", &["duplicate unit \"bar\""]);
}

#[test]
fn type_elements_and_derivatives_are_checked() {
    let xml = fmi2_with(r#"<ScalarVariable name="none" valueReference="9"/>"#);
    assert_error(&xml, "name=\"none\"", &["has no type element", "<Real>"]);
    let xml = fmi2_with(
        r#"<ScalarVariable name="two" valueReference="9"><Real/><Integer/></ScalarVariable>"#,
    );
    assert_error(&xml, "name=\"two\"", &["more than one type element"]);
    let xml = fmi2_with(
        r#"<ScalarVariable name="dx" valueReference="9"><Real derivative="40"/></ScalarVariable>"#,
    );
    assert_error(
        &xml,
        "name=\"dx\"",
        &["derivative=\"40\"", "refers to no variable"],
    );
    let xml = fmi3_with(r#"<Float64 name="dx" valueReference="9" derivative="40"/>"#);
    assert_error(
        &xml,
        "name=\"dx\"",
        &["derivative of variable \"dx\" refers to value reference 40"],
    );
    let xml = fmi2(
        VARS2,
        &format!("{STRUCTURE2}\n    <Derivatives><Unknown index=\"2\"/></Derivatives>"),
    );
    assert_error(
        &xml,
        "<Derivatives>",
        &["names variable \"u\", which has no derivative attribute"],
    );
}

#[test]
fn array_dimensions_are_checked() {
    let xml = fmi3_with(r#"<Float64 name="a" valueReference="9"><Dimension/></Float64>"#);
    assert_error(
        &xml,
        "<Dimension/>",
        &["exactly one of start", "valueReference"],
    );
    let xml = fmi3_with(
        r#"<Float64 name="a" valueReference="9"><Dimension valueReference="42"/></Float64>"#,
    );
    assert_error(
        &xml,
        "<Dimension valueReference",
        &["refers to value reference 42"],
    );
    let xml = fmi3_with(
        r#"<Float64 name="a" valueReference="9"><Dimension valueReference="1"/></Float64>"#,
    );
    assert_error(
        &xml,
        "<Dimension valueReference",
        &["integer structural parameter or constant"],
    );
}

#[test]
fn default_experiment_and_capabilities_are_checked() {
    let xml = fmi2(VARS2, STRUCTURE2).replace("stopTime=\"1\"", "stopTime=\"1\" stepSize=\"0\"");
    assert_error(&xml, "<DefaultExperiment", &["stepSize=\"0\"", "positive"]);
    let xml = fmi2(VARS2, STRUCTURE2).replace("startTime=\"0\"", "startTime=\"5\"");
    assert_error(&xml, "<DefaultExperiment", &["before startTime=\"5\""]);
    let xml = fmi2(VARS2, STRUCTURE2).replace(
        "<CoSimulation modelIdentifier=\"M\"/>",
        "<CoSimulation modelIdentifier=\"M\" canGetAndSetFMUstate=\"yes\"/>",
    );
    assert_error(
        &xml,
        "<CoSimulation",
        &[
            "canGetAndSetFMUstate=\"yes\" of <CoSimulation>",
            "\"true\" or \"false\"",
        ],
    );
    let xml = fmi3(VARS3, STRUCTURE3).replace(
        "<CoSimulation modelIdentifier=\"M\"/>",
        "<CoSimulation modelIdentifier=\"M\" maxOutputDerivativeOrder=\"-1\"/>",
    );
    assert_error(&xml, "<CoSimulation", &["maxOutputDerivativeOrder=\"-1\""]);
}

#[test]
fn no_co_simulation_is_not_an_error() {
    let xml = fmi3(VARS3, STRUCTURE3).replace("  <CoSimulation modelIdentifier=\"M\"/>\n", "");
    let md = read_model_description(&xml).unwrap();
    assert!(md.co_simulation.is_none());
}

#[test]
fn check_reports_every_error_in_document_order() {
    let xml = fmi2(
        &format!(
            "{VARS2}\n    <ScalarVariable name=\"u\" valueReference=\"9\" causality=\"input\"><Real/></ScalarVariable>"
        ),
        "    <Outputs/>",
    );
    let errors = check_model_description(&xml);
    let dup = line_of(&xml, "valueReference=\"9\"");
    let messages: Vec<String> = errors.iter().map(ToString::to_string).collect();
    assert_eq!(errors.len(), 3, "{messages:#?}");
    assert!(errors[0].message.contains("duplicate variable name"));
    assert!(errors[1].message.contains("needs a start value"));
    assert_eq!((errors[0].line, errors[1].line), (Some(dup), Some(dup)));
    assert!(errors[2].message.contains("is not listed"));
    assert!(check_model_description(&fmi2(VARS2, STRUCTURE2)).is_empty());
}
