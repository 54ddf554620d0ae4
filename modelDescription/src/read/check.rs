//! The semantic rules of FMI 2.0 / 3.0 that the schema cannot express: unique names and value
//! references, the causality / variability / initial tables, start values, declared types,
//! units, and that `<ModelStructure>` lists exactly the outputs.

use super::{Diagnostics, ModelDescription, Pos, ScalarVariable, TypeDefinition, VariableType};
use crate::spec::{Causality, Initial, Variability};
use crate::write::FmiVersion;
use std::collections::HashMap;

/// What the conversion knows about a variable beyond [`ScalarVariable`].
#[derive(Debug, Clone, Default)]
pub(super) struct VarFacts {
    /// Position of the variable's element.
    pub pos: Pos,
    /// Position of the element carrying start/min/max (FMI 2: the `<Real>` etc. child).
    pub type_pos: Pos,
    /// Whether the name attribute was present.
    pub name_ok: bool,
    /// Whether the value reference was present and valid.
    pub vr_ok: bool,
    /// Whether a start value was given.
    pub has_start: bool,
    /// Whether the variability attribute was given (else the default was filled in).
    pub variability_given: bool,
    /// Positions of the FMI 3 `<Alias>` elements, in the order of `aliases`.
    pub alias_pos: Vec<Pos>,
}

/// What the conversion knows about the document beyond [`ModelDescription`].
#[derive(Debug, Clone)]
pub(super) struct Facts {
    /// FMI version of the document.
    pub version: FmiVersion,
    /// One entry per variable.
    pub vars: Vec<VarFacts>,
    /// Where a missing output listing belongs (`<Outputs>` or `<ModelStructure>`).
    pub outputs_at: Option<Pos>,
}

impl Facts {
    /// The element that lists variable `index` as an output, as the document would spell it.
    fn output_element(&self, index: usize, v: &ScalarVariable) -> String {
        match self.version {
            FmiVersion::Fmi2 => format!("<Unknown index=\"{}\"/> in <Outputs>", index + 1),
            FmiVersion::Fmi3 => format!("<Output valueReference=\"{}\"/>", v.value_reference),
        }
    }
}

/// Causality as the tables of the standards have it (with FMI 3 `structuralParameter`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Caus {
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local`.
    Local,
    /// `independent`.
    Independent,
    /// FMI 3 `structuralParameter`.
    Structural,
}

impl Caus {
    /// The causality of a variable.
    pub(super) fn of(v: &ScalarVariable) -> Caus {
        match v.causality {
            Causality::Parameter if v.structural_parameter => Caus::Structural,
            Causality::Parameter => Caus::Parameter,
            Causality::CalculatedParameter => Caus::CalculatedParameter,
            Causality::Input => Caus::Input,
            Causality::Output => Caus::Output,
            Causality::Local => Caus::Local,
            Causality::Independent => Caus::Independent,
        }
    }

    /// The attribute value.
    fn name(self) -> &'static str {
        match self {
            Caus::Parameter => "parameter",
            Caus::CalculatedParameter => "calculatedParameter",
            Caus::Input => "input",
            Caus::Output => "output",
            Caus::Local => "local",
            Caus::Independent => "independent",
            Caus::Structural => "structuralParameter",
        }
    }

    /// What the standard allows for the variability of this causality.
    fn variability_rule(self) -> &'static str {
        match self {
            Caus::Parameter => "a parameter must be fixed or tunable",
            Caus::CalculatedParameter => "a calculatedParameter must be fixed or tunable",
            Caus::Structural => "a structuralParameter must be fixed or tunable",
            Caus::Input => "an input must be discrete or continuous",
            Caus::Output => "an output must be constant, discrete or continuous",
            Caus::Independent => "the independent variable must be continuous",
            Caus::Local => "any variability is allowed for a local",
        }
    }
}

/// The attribute value of a variability.
pub(super) fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The attribute value of an initial.
fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The cells (A) to (E) of the initial table (FMI 2.0 section 2.2.7, FMI 3.0 section 2.4.7.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    /// Only `exact`.
    A,
    /// `approx` or `calculated` (default).
    B,
    /// `exact`, `approx` or `calculated` (default).
    C,
    /// Inputs: FMI 2 no initial, FMI 3 only `exact`.
    D,
    /// The independent variable: no initial.
    E,
}

/// The cell of the table for a combination, `None` if the combination is not allowed.
fn rule(c: Caus, v: Variability) -> Option<Rule> {
    use Variability::{Constant, Continuous, Discrete, Fixed, Tunable};
    match (c, v) {
        (Caus::Output | Caus::Local, Constant) => Some(Rule::A),
        (Caus::Parameter | Caus::Structural, Fixed | Tunable) => Some(Rule::A),
        (Caus::CalculatedParameter | Caus::Local, Fixed | Tunable) => Some(Rule::B),
        (Caus::Output | Caus::Local, Discrete | Continuous) => Some(Rule::C),
        (Caus::Input, Discrete | Continuous) => Some(Rule::D),
        (Caus::Independent, Continuous) => Some(Rule::E),
        _ => None,
    }
}

/// The initial the standard implies when the attribute is absent (inputs: exact).
pub(super) fn default_initial(c: Caus, v: Variability) -> Option<Initial> {
    match rule(c, v)? {
        Rule::A | Rule::D => Some(Initial::Exact),
        Rule::B | Rule::C => Some(Initial::Calculated),
        Rule::E => None,
    }
}

/// The initial values that may be written for a cell of the table.
fn allowed_initials(rule: Rule, version: FmiVersion) -> &'static [Initial] {
    match (rule, version) {
        (Rule::A, _) | (Rule::D, FmiVersion::Fmi3) => &[Initial::Exact],
        (Rule::B, _) => &[Initial::Approx, Initial::Calculated],
        (Rule::C, _) => &[Initial::Exact, Initial::Approx, Initial::Calculated],
        (Rule::D, FmiVersion::Fmi2) | (Rule::E, _) => &[],
    }
}

/// A word with its indefinite article: `a Real`, `an Int32`.
pub(super) fn article(word: &str) -> String {
    let vowel = word
        .chars()
        .next()
        .is_some_and(|c| "AEIOUaeiou".contains(c));
    format!("{} {word}", if vowel { "an" } else { "a" })
}

/// `"a", "b" or "c"`.
fn quoted_alternatives(items: &[&str]) -> String {
    let quoted: Vec<String> = items.iter().map(|i| format!("\"{i}\"")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// A short list of names for a message (at most ten, then "...").
fn name_list<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let names: Vec<&str> = names.collect();
    let mut text = names
        .iter()
        .take(10)
        .copied()
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > 10 {
        text.push_str(", ...");
    }
    text
}

/// Runs every semantic check, filling in what the declared types give the variables.
pub(super) fn run(md: &mut ModelDescription, facts: &Facts, diag: &mut Diagnostics) {
    declared_types(md, facts, diag);
    unique_definitions(md, diag);
    names(md, facts, diag);
    if facts.version == FmiVersion::Fmi3 {
        value_references(md, facts, diag);
    }
    let mut independent: Option<usize> = None;
    for (i, v) in md.variables.iter().enumerate() {
        let f = facts.vars.get(i).cloned().unwrap_or_default();
        variable(v, &f, facts.version, diag);
        if Caus::of(v) == Caus::Independent {
            match independent.and_then(|first| md.variables.get(first)) {
                Some(first) => diag.at(
                    f.pos,
                    format!(
                        "variable \"{}\" is a second independent variable (the first is \"{}\" \
                         at line {}); at most one variable may have causality independent",
                        v.name, first.name, first.line
                    ),
                ),
                None => independent = Some(i),
            }
        }
        units_of(md, v, f.type_pos, &format!("variable \"{}\"", v.name), diag);
    }
    for t in &md.type_definitions {
        let pos = Pos {
            line: t.line,
            column: t.column,
        };
        units_of(md, t, pos, &format!("type \"{}\"", t.name), diag);
    }
    outputs(md, facts, diag);
    let lists = [
        (&md.derivatives, "derivatives"),
        (&md.initial_unknowns, "initial unknowns"),
        (&md.clocked_states, "clocked states"),
        (&md.event_indicators, "event indicators"),
    ];
    for (list, what) in lists {
        let mut seen: HashMap<usize, usize> = HashMap::new();
        for d in list {
            if let Some(first) = seen.insert(d.variable, d.line) {
                let name = md.variables.get(d.variable).map_or("", |v| v.name.as_str());
                diag.at(
                    Pos {
                        line: d.line,
                        column: d.column,
                    },
                    format!(
                        "variable \"{name}\" is listed twice among the {what} of \
                         <ModelStructure> (first at line {first}); list each variable once"
                    ),
                );
            }
        }
    }
}

/// Resolves `declaredType`: the type must exist and be of the variable's type; the variable
/// inherits unit, display unit, range, nominal and quantity it does not set itself.
fn declared_types(md: &mut ModelDescription, facts: &Facts, diag: &mut Diagnostics) {
    let version = facts.version;
    let defs = &md.type_definitions;
    for (i, v) in md.variables.iter_mut().enumerate() {
        let pos = facts.vars.get(i).map_or_else(Pos::default, |f| f.type_pos);
        let Some(name) = v.declared_type.as_deref() else {
            if v.ty == VariableType::Enumeration {
                diag.at(
                    pos,
                    format!(
                        "variable \"{}\" is an Enumeration without declaredType; name its \
                         enumeration type from <TypeDefinitions> with declaredType=\"...\"",
                        v.name
                    ),
                );
            }
            continue;
        };
        let Some(t) = defs.iter().find(|t| t.name == name) else {
            let same: Vec<&TypeDefinition> = defs.iter().filter(|t| t.ty == v.ty).collect();
            let hint = if defs.is_empty() {
                "the document has no <TypeDefinitions>".to_owned()
            } else if same.is_empty() {
                format!("no {} type is defined there", v.ty.element_name(version))
            } else {
                format!(
                    "the {} types defined are: {}",
                    v.ty.element_name(version),
                    name_list(same.iter().map(|t| t.name.as_str()))
                )
            };
            diag.at(
                pos,
                format!(
                    "declaredType \"{name}\" of variable \"{}\" is not defined in \
                     <TypeDefinitions>; {hint}",
                    v.name
                ),
            );
            continue;
        };
        if t.ty != v.ty {
            diag.at(
                pos,
                format!(
                    "declaredType \"{name}\" of variable \"{}\" is {} type (line {}), but the \
                     variable is {}; declare a type of the variable's own type",
                    v.name,
                    article(t.ty.element_name(version)),
                    t.line,
                    article(v.ty.element_name(version))
                ),
            );
            continue;
        }
        v.unit = v.unit.take().or_else(|| t.unit.clone());
        v.display_unit = v.display_unit.take().or_else(|| t.display_unit.clone());
        v.min = v.min.or(t.min);
        v.max = v.max.or(t.max);
        v.nominal = v.nominal.or(t.nominal);
        v.quantity = v.quantity.take().or_else(|| t.quantity.clone());
        let enum_start = v
            .start
            .as_deref()
            .filter(|_| v.ty == VariableType::Enumeration);
        if let Some(start) = enum_start {
            for item in start.split_ascii_whitespace() {
                let Ok(value) = item.parse::<i64>() else {
                    continue; // reported as not a number already
                };
                if !t.items.iter().any(|it| it.value == value) {
                    let allowed: Vec<String> = t
                        .items
                        .iter()
                        .map(|it| format!("{} ({})", it.value, it.name))
                        .collect();
                    diag.at(
                        pos,
                        format!(
                            "start=\"{start}\" of variable \"{}\" is not a value of enumeration \
                             type \"{name}\"; its values are: {}",
                            v.name,
                            allowed.join(", ")
                        ),
                    );
                    break;
                }
            }
        }
    }
}

/// Unit and type names must be unique.
fn unique_definitions(md: &ModelDescription, diag: &mut Diagnostics) {
    let mut units: HashMap<&str, usize> = HashMap::new();
    for u in &md.units {
        if let Some(first) = units.insert(u.name.as_str(), u.line) {
            diag.at(
                Pos {
                    line: u.line,
                    column: u.column,
                },
                format!(
                    "duplicate unit \"{}\" (first defined at line {first}); unit names must be \
                     unique",
                    u.name
                ),
            );
        }
    }
    let mut types: HashMap<&str, usize> = HashMap::new();
    for t in &md.type_definitions {
        if let Some(first) = types.insert(t.name.as_str(), t.line) {
            diag.at(
                Pos {
                    line: t.line,
                    column: t.column,
                },
                format!(
                    "duplicate type definition \"{}\" (first defined at line {first}); type \
                     names must be unique",
                    t.name
                ),
            );
        }
    }
}

/// Variable names (and FMI 3 alias names) must be non-empty and unique.
fn names(md: &ModelDescription, facts: &Facts, diag: &mut Diagnostics) {
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, v) in md.variables.iter().enumerate() {
        let Some(f) = facts.vars.get(i) else {
            continue;
        };
        if !f.name_ok {
            continue;
        }
        let mut entries = vec![(v.name.as_str(), f.pos, "variable name".to_owned())];
        for (j, alias) in v.aliases.iter().enumerate() {
            let pos = f.alias_pos.get(j).copied().unwrap_or(f.pos);
            entries.push((
                alias.as_str(),
                pos,
                format!("alias name (of variable \"{}\")", v.name),
            ));
        }
        for (name, pos, what) in entries {
            if name.trim().is_empty() {
                diag.at(
                    pos,
                    format!("the {what} is empty; every variable needs a name"),
                );
            } else if let Some(&first) = seen.get(name) {
                diag.at(
                    pos,
                    format!(
                        "duplicate {what} \"{name}\" (first declared at line {first}); variable \
                         names must be unique"
                    ),
                );
            } else {
                seen.insert(name, pos.line);
            }
        }
    }
}

/// FMI 3: every variable has its own value reference.
fn value_references(md: &ModelDescription, facts: &Facts, diag: &mut Diagnostics) {
    let mut seen: HashMap<u32, usize> = HashMap::new();
    for (i, v) in md.variables.iter().enumerate() {
        let Some(f) = facts.vars.get(i) else {
            continue;
        };
        if !f.vr_ok {
            continue;
        }
        match seen
            .get(&v.value_reference)
            .and_then(|&j| md.variables.get(j))
        {
            Some(first) => diag.at(
                f.pos,
                format!(
                    "duplicate value reference {} of variable \"{}\" (already used by \"{}\" at \
                     line {}); in FMI 3.0 every variable needs its own valueReference",
                    v.value_reference, v.name, first.name, first.line
                ),
            ),
            None => {
                seen.insert(v.value_reference, i);
            }
        }
    }
}

/// The causality / variability / initial tables and the start value rules for one variable.
fn variable(v: &ScalarVariable, f: &VarFacts, version: FmiVersion, diag: &mut Diagnostics) {
    let c = Caus::of(v);
    let var = variability_name(v.variability);
    let ty = v.ty.element_name(version);
    let a_ty = article(ty);
    let default_note = format!(" (the default for {a_ty} without a variability attribute)");
    let default_note = default_note.as_str();
    if v.variability == Variability::Continuous && !v.ty.is_float() {
        let floats = match version {
            FmiVersion::Fmi2 => "only Real variables",
            FmiVersion::Fmi3 => "only Float32 and Float64 variables",
        };
        let note = if f.variability_given {
            ""
        } else {
            default_note
        };
        diag.at(
            f.pos,
            format!(
                "variable \"{}\" is {a_ty} with variability continuous{note}, but {floats} can be \
                 continuous; use variability=\"discrete\" (or fixed, tunable, constant)",
                v.name
            ),
        );
    }
    if c == Caus::Independent && !v.ty.is_float() {
        let want = match version {
            FmiVersion::Fmi2 => "a Real",
            FmiVersion::Fmi3 => "a Float64 (or Float32)",
        };
        diag.at(
            f.pos,
            format!(
                "the independent variable \"{}\" is {a_ty}; it must be {want} with variability \
                 continuous",
                v.name
            ),
        );
    }
    let Some(cell) = rule(c, v.variability) else {
        let note = if f.variability_given {
            ""
        } else {
            default_note
        };
        diag.at(
            f.pos,
            format!(
                "variable \"{}\" has causality {} with variability {var}{note}, which the \
                 standard does not allow: {}",
                v.name,
                c.name(),
                c.variability_rule()
            ),
        );
        return;
    };
    let allowed = allowed_initials(cell, version);
    let mut initial = default_initial(c, v.variability);
    if let Some(given) = v.initial {
        if allowed.contains(&given) {
            initial = Some(given);
        } else if allowed.is_empty() {
            let why = match c {
                Caus::Independent => {
                    "the independent variable gets its value from the importer".to_owned()
                }
                _ => "FMI 2.0 does not allow initial on inputs; their start value is used until \
                      they are set"
                    .to_owned(),
            };
            diag.at(
                f.pos,
                format!(
                    "variable \"{}\" (causality {}) must not have an initial attribute: {why}; \
                     remove initial=\"{}\"",
                    v.name,
                    c.name(),
                    initial_name(given)
                ),
            );
        } else {
            let names: Vec<&str> = allowed.iter().map(|&i| initial_name(i)).collect();
            let default = initial.map_or("", initial_name);
            diag.at(
                f.pos,
                format!(
                    "variable \"{}\" has initial=\"{}\", which is not allowed for causality {} \
                     with variability {var}; use initial={} or leave it out (the default is \
                     \"{default}\")",
                    v.name,
                    initial_name(given),
                    c.name(),
                    quoted_alternatives(&names)
                ),
            );
        }
    }
    if v.ty == VariableType::Clock {
        return;
    }
    let needs = c == Caus::Input || matches!(initial, Some(Initial::Exact | Initial::Approx));
    let forbidden = c == Caus::Independent || initial == Some(Initial::Calculated);
    if needs && !f.has_start {
        let reason = if c == Caus::Input {
            "causality input".to_owned()
        } else if let Some(i) = v.initial {
            format!("initial {}", initial_name(i))
        } else if v.variability == Variability::Constant {
            "variability constant".to_owned()
        } else if matches!(c, Caus::Parameter | Caus::Structural) {
            format!("causality {}", c.name())
        } else {
            format!("initial defaults to {}", initial.map_or("", initial_name))
        };
        let place = match version {
            FmiVersion::Fmi2 => format!(" to its <{ty}> element"),
            FmiVersion::Fmi3 if matches!(v.ty, VariableType::String | VariableType::Binary) => {
                " as a <Start value=\"...\"/> child".to_owned()
            }
            FmiVersion::Fmi3 => String::new(),
        };
        diag.at(
            f.pos,
            format!(
                "variable \"{}\" ({reason}) needs a start value; add start=\"...\"{place}",
                v.name
            ),
        );
    }
    if forbidden && f.has_start {
        let message = if c == Caus::Independent {
            format!(
                "variable \"{}\" (causality independent) must not have a start value: the \
                 importer sets the independent variable; remove start",
                v.name
            )
        } else {
            let how = if v.initial.is_some() {
                "initial=\"calculated\"".to_owned()
            } else {
                format!(
                    "initial defaults to \"calculated\" for causality {} with variability {var}",
                    c.name()
                )
            };
            let settable: Vec<&str> = allowed
                .iter()
                .filter(|&&i| i != Initial::Calculated)
                .map(|&i| initial_name(i))
                .collect();
            let alternative = if settable.is_empty() {
                String::new()
            } else {
                format!(
                    ", or set initial={} if the start value matters",
                    quoted_alternatives(&settable)
                )
            };
            format!(
                "variable \"{}\" has a start value, but {how}: the FMU computes the value, so a \
                 start value is not allowed; remove start{alternative}",
                v.name
            )
        };
        diag.at(f.type_pos, message);
    }
    if let Some((lo, hi)) = v.min.zip(v.max).filter(|(lo, hi)| lo > hi) {
        diag.at(
            f.type_pos,
            format!(
                "variable \"{}\" has min=\"{lo}\" greater than max=\"{hi}\"; min must not exceed \
                 max",
                v.name
            ),
        );
    }
}

/// Something with a unit and a display unit: a variable or a type definition.
trait HasUnit {
    /// The unit name.
    fn unit_name(&self) -> Option<&str>;
    /// The display unit name.
    fn display_unit_name(&self) -> Option<&str>;
}

impl HasUnit for ScalarVariable {
    fn unit_name(&self) -> Option<&str> {
        self.unit.as_deref()
    }
    fn display_unit_name(&self) -> Option<&str> {
        self.display_unit.as_deref()
    }
}

impl HasUnit for TypeDefinition {
    fn unit_name(&self) -> Option<&str> {
        self.unit.as_deref()
    }
    fn display_unit_name(&self) -> Option<&str> {
        self.display_unit.as_deref()
    }
}

/// The unit must be defined in `<UnitDefinitions>` and the display unit must be one of its.
fn units_of(md: &ModelDescription, x: &impl HasUnit, pos: Pos, what: &str, diag: &mut Diagnostics) {
    let display = x.display_unit_name();
    let Some(unit) = x.unit_name() else {
        if let Some(d) = display {
            diag.at(
                pos,
                format!(
                    "{what} has displayUnit \"{d}\" but no unit; a display unit converts from a \
                     unit, so give unit=\"...\" too"
                ),
            );
        }
        return;
    };
    let Some(def) = md.unit(unit) else {
        let hint = if md.units.is_empty() {
            "the document has no <UnitDefinitions>".to_owned()
        } else {
            format!(
                "the units defined are: {}",
                name_list(md.units.iter().map(|u| u.name.as_str()))
            )
        };
        diag.at(
            pos,
            format!(
                "unit \"{unit}\" of {what} is not defined in <UnitDefinitions>; define it there \
                 ({hint})"
            ),
        );
        return;
    };
    let foreign =
        display.filter(|&d| d != unit && !def.display_units.iter().any(|du| du.name == d));
    if let Some(d) = foreign {
        let hint = if def.display_units.is_empty() {
            format!("unit \"{unit}\" has no display units")
        } else {
            format!(
                "its display units are: {}",
                name_list(def.display_units.iter().map(|du| du.name.as_str()))
            )
        };
        diag.at(
            pos,
            format!(
                "displayUnit \"{d}\" of {what} is not a display unit of unit \"{unit}\" (line \
                 {}); {hint}",
                def.line
            ),
        );
    }
}

/// The output listing must name every output exactly once, and nothing else.
fn outputs(md: &ModelDescription, facts: &Facts, diag: &mut Diagnostics) {
    let mut listed: HashMap<usize, usize> = HashMap::new();
    for d in &md.outputs {
        let pos = Pos {
            line: d.line,
            column: d.column,
        };
        let Some(v) = md.variables.get(d.variable) else {
            continue;
        };
        let element = facts.output_element(d.variable, v);
        if v.causality != Causality::Output {
            diag.at(
                pos,
                format!(
                    "{element} names variable \"{}\" (line {}), which has causality {}; the \
                     outputs of <ModelStructure> are exactly the variables with causality \
                     output",
                    v.name,
                    v.line,
                    Caus::of(v).name()
                ),
            );
        }
        if let Some(first) = listed.insert(d.variable, d.line) {
            diag.at(
                pos,
                format!(
                    "output \"{}\" is listed twice in <ModelStructure> (first at line {first}); \
                     list each output exactly once",
                    v.name
                ),
            );
        }
    }
    for (i, v) in md.variables.iter().enumerate() {
        if v.causality == Causality::Output && !listed.contains_key(&i) {
            let pos = facts.outputs_at.unwrap_or(Pos {
                line: v.line,
                column: v.column,
            });
            diag.at(
                pos,
                format!(
                    "output \"{}\" (line {}) is not listed in <ModelStructure>; add {}",
                    v.name,
                    v.line,
                    facts.output_element(i, v)
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests;
