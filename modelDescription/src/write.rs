//! `modelDescription.xml` for FMI 2.0 and FMI 3.0 co-simulation, written from a [`ModelSpec`].

use crate::spec::{Causality, Initial, ModelSpec, ScalarType, Unit, Variability, Variable};
use std::fmt::Write;

/// The FMI version an XML document is written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// Escapes text for an XML attribute value.
fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A number as an XML value of the variable's type.
fn number(ty: ScalarType, x: f64) -> String {
    match ty {
        ScalarType::Float64 => format!("{x:?}"),
        ScalarType::Int32 => format!("{}", x as i32),
        ScalarType::Boolean => (if x != 0.0 { "true" } else { "false" }).to_owned(),
    }
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// Attributes common to both versions: name, value reference, description, causality, ...
fn common_attributes(v: &Variable) -> String {
    let mut a = format!(
        " name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
        esc(&v.name),
        v.value_reference,
        esc(&v.description),
        causality(v.causality),
        variability(v.variability)
    );
    if let Some(i) = v.initial {
        let _ = write!(a, " initial=\"{}\"", initial(i));
    }
    a
}

/// Type-specific attributes: start, unit, display unit, min, max.
fn type_attributes(v: &Variable) -> String {
    let mut a = String::new();
    if v.ty == ScalarType::Float64 {
        if let Some(u) = &v.unit {
            let _ = write!(a, " unit=\"{}\"", esc(u));
        }
        if let Some(d) = &v.display_unit {
            let _ = write!(a, " displayUnit=\"{}\"", esc(d));
        }
    }
    if v.ty != ScalarType::Boolean {
        if let Some(m) = v.min {
            let _ = write!(a, " min=\"{}\"", number(v.ty, m));
        }
        if let Some(m) = v.max {
            let _ = write!(a, " max=\"{}\"", number(v.ty, m));
        }
    }
    if let Some(s) = v.start {
        let _ = write!(a, " start=\"{}\"", number(v.ty, s));
    }
    a
}

fn unit_definitions(units: &[Unit]) -> String {
    if units.is_empty() {
        return String::new();
    }
    let mut x = String::from("  <UnitDefinitions>\n");
    for u in units {
        let _ = writeln!(x, "    <Unit name=\"{}\">", esc(&u.name));
        if let Some(b) = &u.base {
            x.push_str("      <BaseUnit");
            for (name, e) in [
                ("kg", b.kg),
                ("m", b.m),
                ("s", b.s),
                ("A", b.a),
                ("rad", b.rad),
            ] {
                if e != 0 {
                    let _ = write!(x, " {name}=\"{e}\"");
                }
            }
            if b.factor != 1.0 {
                let _ = write!(x, " factor=\"{:?}\"", b.factor);
            }
            x.push_str("/>\n");
        }
        for d in &u.display_units {
            let _ = write!(
                x,
                "      <DisplayUnit name=\"{}\" factor=\"{:?}\"",
                esc(&d.name),
                d.factor
            );
            if d.offset != 0.0 {
                let _ = write!(x, " offset=\"{:?}\"", d.offset);
            }
            x.push_str("/>\n");
        }
        x.push_str("    </Unit>\n");
    }
    x.push_str("  </UnitDefinitions>\n");
    x
}

fn log_categories(spec: &ModelSpec) -> String {
    let mut x = String::from("  <LogCategories>\n");
    for c in &spec.log_categories {
        let _ = writeln!(
            x,
            "    <Category name=\"{}\" description=\"{}\"/>",
            esc(&c.name),
            esc(&c.description)
        );
    }
    x.push_str("  </LogCategories>\n");
    x
}

fn default_experiment(spec: &ModelSpec) -> String {
    let d = spec.default_experiment;
    format!(
        "  <DefaultExperiment startTime=\"{:?}\" stopTime=\"{:?}\" stepSize=\"{:?}\"/>\n",
        d.start_time, d.stop_time, d.step_size
    )
}

/// Whether the variable is an initial unknown (FMI 2.0 section 2.2.8, FMI 3.0 section 2.4.8).
fn is_initial_unknown(v: &Variable) -> bool {
    (v.causality == Causality::Output
        && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
        || v.causality == Causality::CalculatedParameter
}

fn outputs(spec: &ModelSpec) -> impl Iterator<Item = &Variable> {
    spec.variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
}

fn list(items: impl Iterator<Item = String>) -> String {
    items.collect::<Vec<_>>().join(" ")
}

fn fmi2(spec: &ModelSpec) -> String {
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{id}\" guid=\"{}\" description=\"{}\" \
         version=\"{}\" generationTool=\"airmotor\" variableNamingConvention=\"structured\" \
         numberOfEventIndicators=\"0\">",
        spec.token(),
        esc(&spec.description),
        esc(&spec.version),
        id = esc(&spec.model_identifier),
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" \
         canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" \
         canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>",
        esc(&spec.model_identifier)
    );
    x.push_str(&unit_definitions(&spec.units));
    x.push_str(&log_categories(spec));
    x.push_str(&default_experiment(spec));
    x.push_str("  <ModelVariables>\n");
    for (i, v) in spec.variables.iter().enumerate() {
        let ty = match v.ty {
            ScalarType::Float64 => "Real",
            ScalarType::Int32 => "Integer",
            ScalarType::Boolean => "Boolean",
        };
        let _ = writeln!(x, "    <!-- index {} -->", i + 1);
        let _ = writeln!(x, "    <ScalarVariable{}>", common_attributes(v));
        let _ = writeln!(x, "      <{ty}{}/>", type_attributes(v));
        x.push_str("    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let index = |vr: u32| (vr + 1).to_string();
    let outs: Vec<_> = outputs(spec).collect();
    if !outs.is_empty() {
        x.push_str("    <Outputs>\n");
        for v in &outs {
            let deps = list(v.dependencies.iter().map(|&d| index(d)));
            let _ = writeln!(
                x,
                "      <Unknown index=\"{}\" dependencies=\"{deps}\"/>",
                index(v.value_reference)
            );
        }
        x.push_str("    </Outputs>\n");
    }
    let initial: Vec<_> = spec
        .variables
        .iter()
        .filter(|v| is_initial_unknown(v))
        .collect();
    if !initial.is_empty() {
        x.push_str("    <InitialUnknowns>\n");
        for v in initial {
            let deps = list(v.initial_dependencies.iter().map(|&d| index(d)));
            let _ = writeln!(
                x,
                "      <Unknown index=\"{}\" dependencies=\"{deps}\"/>",
                index(v.value_reference)
            );
        }
        x.push_str("    </InitialUnknowns>\n");
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

fn fmi3(spec: &ModelSpec) -> String {
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{id}\" instantiationToken=\"{}\" \
         description=\"{}\" version=\"{}\" generationTool=\"airmotor\" variableNamingConvention=\"structured\">",
        spec.token(),
        esc(&spec.description),
        esc(&spec.version),
        id = esc(&spec.model_identifier),
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" \
         canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"false\" \
         providesAdjointDerivatives=\"false\" providesPerElementDependencies=\"false\" \
         maxOutputDerivativeOrder=\"0\" providesIntermediateUpdate=\"false\" \
         mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" \
         hasEventMode=\"false\" providesEvaluateDiscreteStates=\"false\"/>",
        esc(&spec.model_identifier)
    );
    x.push_str(&unit_definitions(&spec.units));
    x.push_str(&log_categories(spec));
    x.push_str(&default_experiment(spec));
    x.push_str("  <ModelVariables>\n");
    for v in &spec.variables {
        let ty = match v.ty {
            ScalarType::Float64 => "Float64",
            ScalarType::Int32 => "Int32",
            ScalarType::Boolean => "Boolean",
        };
        let _ = writeln!(
            x,
            "    <{ty}{}{}/>",
            common_attributes(v),
            type_attributes(v)
        );
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for v in outputs(spec) {
        let deps = list(v.dependencies.iter().map(u32::to_string));
        let _ = writeln!(
            x,
            "    <Output valueReference=\"{}\" dependencies=\"{deps}\"/>",
            v.value_reference
        );
    }
    for v in spec.variables.iter().filter(|v| is_initial_unknown(v)) {
        let deps = list(v.initial_dependencies.iter().map(u32::to_string));
        let _ = writeln!(
            x,
            "    <InitialUnknown valueReference=\"{}\" dependencies=\"{deps}\"/>",
            v.value_reference
        );
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// The `modelDescription.xml` text of a model for one FMI version.
pub fn write_model_description(spec: &ModelSpec, version: FmiVersion) -> String {
    match version {
        FmiVersion::Fmi2 => fmi2(spec),
        FmiVersion::Fmi3 => fmi3(spec),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DefaultExperiment, LogCategory};

    #[test]
    fn writes_escaped_structured_variables_for_both_versions() {
        let de = DefaultExperiment {
            start_time: 0.0,
            stop_time: 2.0,
            step_size: 0.01,
        };
        let vars = vec![
            Variable::time(),
            Variable::input("u", 1.5)
                .describe("a \"quoted\" <input>")
                .unit("bar"),
            Variable::output("y").describe("out"),
            Variable::parameter("n", ScalarType::Int32, 3.0)
                .describe("count")
                .range(1.0, 9.0),
        ];
        let cats = vec![LogCategory {
            name: "logEvents".into(),
            description: "events".into(),
        }];
        let spec = ModelSpec::new("M", "test", vars, vec![Unit::new("bar", None)], de, cats);
        let two = write_model_description(&spec, FmiVersion::Fmi2);
        assert!(two.contains("&quot;quoted&quot; &lt;input&gt;"));
        assert!(two.contains("<Integer min=\"1\" max=\"9\" start=\"3\"/>"));
        assert!(two.contains("<Unknown index=\"3\" dependencies=\"\"/>"));
        let three = write_model_description(&spec, FmiVersion::Fmi3);
        assert!(three.contains("<Output valueReference=\"2\" dependencies=\"\"/>"));
        assert!(three.contains("<InitialUnknown valueReference=\"2\" dependencies=\"\"/>"));
        assert!(three.contains(&spec.token()));
    }
}
