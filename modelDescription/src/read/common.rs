//! What FMI 2.0 and FMI 3.0 share: attribute parsing with error messages, and the schema
//! types and conversions of units, log categories, the default experiment and enum items.

use super::xml::Doc;
use super::{
    BaseUnitDefinition, Diagnostics, DisplayUnitDefinition, EnumerationItem, Experiment, Pos,
    UnitDefinition, VariableType,
};
use serde::Deserialize;

/// An `xs:boolean`: `true`, `false`, `1` or `0` (surrounding whitespace allowed).
pub(super) fn parse_bool(text: &str) -> Option<bool> {
    match text.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// An `xs:double`: a decimal or exponent number, `INF`, `-INF` or `NaN`.
pub(super) fn parse_f64(text: &str) -> Option<f64> {
    let t = text.trim();
    match t {
        "INF" | "+INF" => return Some(f64::INFINITY),
        "-INF" => return Some(f64::NEG_INFINITY),
        "NaN" => return Some(f64::NAN),
        _ => {}
    }
    // Rust also accepts "inf", "infinity" and "nan" in any case; XML does not.
    if t.is_empty()
        || t.bytes()
            .any(|b| b.is_ascii_alphabetic() && b != b'e' && b != b'E')
    {
        return None;
    }
    t.parse().ok()
}

/// The inclusive integer range of an integer type (`None` for non-integer types).
pub(super) fn int_range(ty: VariableType) -> Option<(i128, i128)> {
    use VariableType as T;
    Some(match ty {
        T::Int8 => (i8::MIN.into(), i8::MAX.into()),
        T::UInt8 => (0, u8::MAX.into()),
        T::Int16 => (i16::MIN.into(), i16::MAX.into()),
        T::UInt16 => (0, u16::MAX.into()),
        T::Int32 => (i32::MIN.into(), i32::MAX.into()),
        T::UInt32 => (0, u32::MAX.into()),
        T::Int64 | T::Enumeration => (i64::MIN.into(), i64::MAX.into()),
        T::UInt64 => (0, u64::MAX.into()),
        _ => return None,
    })
}

/// An integer within an inclusive range.
fn parse_int(text: &str, (lo, hi): (i128, i128)) -> Option<i128> {
    let t = text.trim();
    let digits = t.strip_prefix(['+', '-']).unwrap_or(t);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    t.parse::<i128>().ok().filter(|i| (lo..=hi).contains(i))
}

/// What a valid value of a type looks like, for error messages.
fn expectation(ty: VariableType) -> String {
    match ty {
        VariableType::Float32 | VariableType::Float64 => {
            "a number (such as 1.5, -2e-3, INF or NaN)".to_owned()
        }
        VariableType::Boolean => "a boolean (true, false, 1 or 0)".to_owned(),
        VariableType::Binary => "hexadecimal bytes (such as 0aff)".to_owned(),
        ty => match int_range(ty) {
            Some((lo, hi)) => format!("an integer from {lo} to {hi}"),
            None => "a value".to_owned(),
        },
    }
}

/// Whether one value (not a list) is valid for a type.
fn valid_value(ty: VariableType, text: &str) -> bool {
    match ty {
        VariableType::Float32 | VariableType::Float64 => parse_f64(text).is_some(),
        VariableType::Boolean => parse_bool(text).is_some(),
        VariableType::String | VariableType::Clock => true,
        VariableType::Binary => {
            let t = text.trim();
            (t.len() & 1) == 0 && t.bytes().all(|b| b.is_ascii_hexdigit())
        }
        ty => int_range(ty).is_some_and(|r| parse_int(text, r).is_some()),
    }
}

/// The attributes of one element being converted: where it is, how to name it, where the
/// errors go.
pub(super) struct Ctx<'d> {
    diag: &'d mut Diagnostics,
    /// Position of the element.
    pub pos: Pos,
    /// How messages name the element, e.g. `variable "x"` or `<CoSimulation>`.
    pub what: String,
}

impl<'d> Ctx<'d> {
    /// A context for the element at `pos`, named `what` in messages.
    pub(super) fn new(diag: &'d mut Diagnostics, pos: Pos, what: impl Into<String>) -> Self {
        Ctx {
            diag,
            pos,
            what: what.into(),
        }
    }

    /// The diagnostics the context writes to, for a nested context.
    pub(super) fn diagnostics(&mut self) -> &mut Diagnostics {
        self.diag
    }

    /// Records an error at the element.
    pub(super) fn error(&mut self, message: impl Into<String>) {
        self.diag.at(self.pos, message);
    }

    /// A required attribute; an error naming it when absent.
    pub(super) fn required<'v>(
        &mut self,
        attr: &str,
        value: &'v Option<String>,
    ) -> Option<&'v str> {
        if value.is_none() {
            let what = self.what.clone();
            self.error(format!("{what} is missing the required attribute {attr}"));
        }
        value.as_deref()
    }

    /// An error saying that `attr="value"` is not what it should be.
    fn invalid(&mut self, attr: &str, value: &str, expected: &str) {
        let what = self.what.clone();
        self.error(format!(
            "attribute {attr}=\"{value}\" of {what} is not {expected}"
        ));
    }

    /// An `xs:boolean` attribute with a default.
    pub(super) fn flag(&mut self, attr: &str, value: &Option<String>, default: bool) -> bool {
        match value.as_deref() {
            None => default,
            Some(v) => parse_bool(v).unwrap_or_else(|| {
                self.invalid(attr, v, "a boolean; use \"true\" or \"false\"");
                default
            }),
        }
    }

    /// An optional `xs:double` attribute.
    pub(super) fn f64(&mut self, attr: &str, value: &Option<String>) -> Option<f64> {
        let v = value.as_deref()?;
        let x = parse_f64(v);
        if x.is_none() {
            self.invalid(attr, v, &expectation(VariableType::Float64));
        }
        x
    }

    /// An optional integer attribute within an inclusive range.
    fn int(&mut self, attr: &str, value: &Option<String>, range: (i128, i128)) -> Option<i128> {
        let v = value.as_deref()?;
        let x = parse_int(v, range);
        if x.is_none() {
            let (lo, hi) = range;
            self.invalid(attr, v, &format!("an integer from {lo} to {hi}"));
        }
        x
    }

    /// An optional `xs:unsignedInt` attribute.
    pub(super) fn u32(&mut self, attr: &str, value: &Option<String>) -> Option<u32> {
        self.int(attr, value, (0, u32::MAX.into()))
            .and_then(|x| u32::try_from(x).ok())
    }

    /// An optional `xs:int` attribute.
    pub(super) fn i32(&mut self, attr: &str, value: &Option<String>) -> Option<i32> {
        self.int(attr, value, (i32::MIN.into(), i32::MAX.into()))
            .and_then(|x| i32::try_from(x).ok())
    }

    /// An optional `xs:long` attribute.
    pub(super) fn i64(&mut self, attr: &str, value: &Option<String>) -> Option<i64> {
        self.int(attr, value, (i64::MIN.into(), i64::MAX.into()))
            .and_then(|x| i64::try_from(x).ok())
    }

    /// An optional `xs:unsignedLong` attribute.
    pub(super) fn u64(&mut self, attr: &str, value: &Option<String>) -> Option<u64> {
        self.int(attr, value, (0, u64::MAX.into()))
            .and_then(|x| u64::try_from(x).ok())
    }

    /// A list of `xs:unsignedInt` (e.g. `dependencies`); `None` when absent.
    pub(super) fn u32_list(&mut self, attr: &str, value: &Option<String>) -> Option<Vec<u32>> {
        let v = value.as_deref()?;
        let mut out = Vec::new();
        for item in v.split_ascii_whitespace() {
            match parse_int(item, (0, u32::MAX.into())).and_then(|x| u32::try_from(x).ok()) {
                Some(x) => out.push(x),
                None => {
                    let what = self.what.clone();
                    self.error(format!(
                        "item \"{item}\" of attribute {attr}=\"{v}\" of {what} is not an \
                         unsigned integer; {attr} is a space-separated list of unsigned integers"
                    ));
                }
            }
        }
        Some(out)
    }

    /// An enumeration attribute: one of the `options`, or an error listing them.
    pub(super) fn choice<T: Copy>(
        &mut self,
        attr: &str,
        value: &Option<String>,
        options: &[(&str, T)],
    ) -> Option<T> {
        let v = value.as_deref()?;
        let found = options
            .iter()
            .find(|(n, _)| *n == v.trim())
            .map(|&(_, t)| t);
        if found.is_none() {
            let allowed: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
            let what = self.what.clone();
            self.error(format!(
                "attribute {attr}=\"{v}\" of {what} is not allowed; use one of: {}",
                allowed.join(", ")
            ));
        }
        found
    }

    /// A value (start, min, max) of a variable of type `ty`; `list` allows a space-separated
    /// list (FMI 3 arrays). Returns whether it is valid.
    pub(super) fn check_values(
        &mut self,
        attr: &str,
        ty: VariableType,
        text: &str,
        list: bool,
    ) -> bool {
        if ty == VariableType::String {
            return true;
        }
        let items: Vec<&str> = if list {
            text.split_ascii_whitespace().collect()
        } else {
            vec![text]
        };
        if list && items.is_empty() {
            let what = self.what.clone();
            self.error(format!(
                "attribute {attr}=\"{text}\" of {what} is empty; it must be {}",
                expectation(ty)
            ));
            return false;
        }
        for item in &items {
            if !valid_value(ty, item) {
                let expected = expectation(ty);
                if items.len() > 1 {
                    let what = self.what.clone();
                    self.error(format!(
                        "item \"{item}\" of attribute {attr}=\"{text}\" of {what} is not {expected}"
                    ));
                } else {
                    self.invalid(attr, text, &expected);
                }
                return false;
            }
        }
        true
    }

    /// A `min` / `max` / `nominal` bound of a variable or type of type `ty`.
    pub(super) fn bound(
        &mut self,
        attr: &str,
        ty: VariableType,
        value: &Option<String>,
    ) -> Option<f64> {
        let v = value.as_deref()?;
        if ty.is_float() {
            return self.f64(attr, value);
        }
        match int_range(ty) {
            Some(range) => {
                let x = parse_int(v, range);
                if x.is_none() {
                    self.invalid(attr, v, &expectation(ty));
                }
                x.map(|i| i as f64)
            }
            None => {
                let what = self.what.clone();
                self.error(format!(
                    "{what} cannot have attribute {attr}: {} has no range; remove it",
                    super::check::article(&ty.to_string())
                ));
                None
            }
        }
    }
}

/// `<UnitDefinitions>`.
#[derive(Debug, Default, Deserialize)]
pub(super) struct RawUnitDefinitions {
    #[serde(rename = "Unit", default)]
    units: Vec<RawUnit>,
}

/// `<Unit>`.
#[derive(Debug, Deserialize)]
struct RawUnit {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "BaseUnit")]
    base_unit: Option<RawBaseUnit>,
    #[serde(rename = "DisplayUnit", default)]
    display_units: Vec<RawDisplayUnit>,
}

/// `<BaseUnit>`.
#[derive(Debug, Deserialize)]
struct RawBaseUnit {
    #[serde(rename = "@kg")]
    kg: Option<String>,
    #[serde(rename = "@m")]
    m: Option<String>,
    #[serde(rename = "@s")]
    s: Option<String>,
    #[serde(rename = "@A")]
    a: Option<String>,
    #[serde(rename = "@K")]
    k: Option<String>,
    #[serde(rename = "@mol")]
    mol: Option<String>,
    #[serde(rename = "@cd")]
    cd: Option<String>,
    #[serde(rename = "@rad")]
    rad: Option<String>,
    #[serde(rename = "@factor")]
    factor: Option<String>,
    #[serde(rename = "@offset")]
    offset: Option<String>,
}

/// `<DisplayUnit>`.
#[derive(Debug, Deserialize)]
struct RawDisplayUnit {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@factor")]
    factor: Option<String>,
    #[serde(rename = "@offset")]
    offset: Option<String>,
    #[serde(rename = "@inverse")]
    inverse: Option<String>,
}

/// Converts `<UnitDefinitions>`.
pub(super) fn units(
    raw: Option<&RawUnitDefinitions>,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> Vec<UnitDefinition> {
    let Some(raw) = raw else {
        return Vec::new();
    };
    let node = doc.child(Doc::ROOT, "UnitDefinitions");
    let nodes = node
        .map(|n| doc.children_named(n, &["Unit"]))
        .unwrap_or_default();
    let mut out = Vec::new();
    for (i, u) in raw.units.iter().enumerate() {
        let unit_node = nodes.get(i).copied();
        let pos = doc.pos_or(unit_node, node.unwrap_or(Doc::ROOT));
        let mut cx = Ctx::new(diag, pos, "<Unit>");
        let name = cx.required("name", &u.name).unwrap_or_default().to_owned();
        if u.name.is_some() {
            cx.what = format!("unit \"{name}\"");
        }
        let base_unit = u.base_unit.as_ref().map(|b| {
            let base_pos = doc.pos_or(unit_node.and_then(|n| doc.child(n, "BaseUnit")), Doc::ROOT);
            let mut cx = Ctx::new(diag, base_pos, format!("<BaseUnit> of unit \"{name}\""));
            BaseUnitDefinition {
                kg: cx.i32("kg", &b.kg).unwrap_or(0),
                m: cx.i32("m", &b.m).unwrap_or(0),
                s: cx.i32("s", &b.s).unwrap_or(0),
                a: cx.i32("A", &b.a).unwrap_or(0),
                k: cx.i32("K", &b.k).unwrap_or(0),
                mol: cx.i32("mol", &b.mol).unwrap_or(0),
                cd: cx.i32("cd", &b.cd).unwrap_or(0),
                rad: cx.i32("rad", &b.rad).unwrap_or(0),
                factor: cx.f64("factor", &b.factor).unwrap_or(1.0),
                offset: cx.f64("offset", &b.offset).unwrap_or(0.0),
            }
        });
        let display_nodes = unit_node
            .map(|n| doc.children_named(n, &["DisplayUnit"]))
            .unwrap_or_default();
        let display_units = u
            .display_units
            .iter()
            .enumerate()
            .map(|(j, d)| {
                let dpos = doc.pos_or(display_nodes.get(j).copied(), Doc::ROOT);
                let mut cx = Ctx::new(diag, dpos, format!("a <DisplayUnit> of unit \"{name}\""));
                let dname = cx.required("name", &d.name).unwrap_or_default().to_owned();
                if d.name.is_some() {
                    cx.what = format!("display unit \"{dname}\"");
                }
                DisplayUnitDefinition {
                    factor: cx.f64("factor", &d.factor).unwrap_or(1.0),
                    offset: cx.f64("offset", &d.offset).unwrap_or(0.0),
                    inverse: cx.flag("inverse", &d.inverse, false),
                    name: dname,
                }
            })
            .collect();
        out.push(UnitDefinition {
            name,
            base_unit,
            display_units,
            line: pos.line,
            column: pos.column,
        });
    }
    out
}

/// `<LogCategories>`.
#[derive(Debug, Default, Deserialize)]
pub(super) struct RawLogCategories {
    #[serde(rename = "Category", default)]
    categories: Vec<RawCategory>,
}

/// `<Category>`.
#[derive(Debug, Deserialize)]
struct RawCategory {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
}

/// Converts `<LogCategories>`.
pub(super) fn log_categories(
    raw: Option<&RawLogCategories>,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> Vec<(String, Option<String>)> {
    let Some(raw) = raw else {
        return Vec::new();
    };
    let node = doc.child(Doc::ROOT, "LogCategories");
    let nodes = node
        .map(|n| doc.children_named(n, &["Category"]))
        .unwrap_or_default();
    raw.categories
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let pos = doc.pos_or(nodes.get(i).copied(), node.unwrap_or(Doc::ROOT));
            let mut cx = Ctx::new(diag, pos, "a log <Category>");
            let name = cx.required("name", &c.name).unwrap_or_default().to_owned();
            (name, c.description.clone())
        })
        .collect()
}

/// `<DefaultExperiment>`.
#[derive(Debug, Default, Deserialize)]
pub(super) struct RawExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<String>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<String>,
    #[serde(rename = "@tolerance")]
    tolerance: Option<String>,
    #[serde(rename = "@stepSize")]
    step_size: Option<String>,
}

/// Converts `<DefaultExperiment>`, checking that its numbers make sense.
pub(super) fn experiment(
    raw: Option<&RawExperiment>,
    doc: &Doc,
    diag: &mut Diagnostics,
) -> Option<Experiment> {
    let raw = raw?;
    let pos = doc.pos_or(doc.child(Doc::ROOT, "DefaultExperiment"), Doc::ROOT);
    let mut cx = Ctx::new(diag, pos, "<DefaultExperiment>");
    let e = Experiment {
        start_time: cx.f64("startTime", &raw.start_time),
        stop_time: cx.f64("stopTime", &raw.stop_time),
        tolerance: cx.f64("tolerance", &raw.tolerance),
        step_size: cx.f64("stepSize", &raw.step_size),
    };
    if let Some(h) = e.step_size.filter(|h| !(*h > 0.0 && h.is_finite())) {
        cx.error(format!(
            "stepSize=\"{h}\" of <DefaultExperiment> must be a positive, finite number of seconds"
        ));
    }
    if let Some(tol) = e.tolerance.filter(|t| !(*t > 0.0 && t.is_finite())) {
        cx.error(format!(
            "tolerance=\"{tol}\" of <DefaultExperiment> must be a positive, finite number"
        ));
    }
    if let Some((t0, t1)) = e.start_time.zip(e.stop_time).filter(|(t0, t1)| t1 < t0) {
        cx.error(format!(
            "stopTime=\"{t1}\" of <DefaultExperiment> is before startTime=\"{t0}\"; the stop \
             time must not be earlier than the start time"
        ));
    }
    Some(e)
}

/// An `<Item>` of an enumeration type.
#[derive(Debug, Deserialize)]
pub(super) struct RawItem {
    #[serde(rename = "@name")]
    name: Option<String>,
    #[serde(rename = "@value")]
    value: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
}

/// Converts the `<Item>`s of an enumeration type; `item_parent` is the element holding them.
pub(super) fn items(
    raw: &[RawItem],
    item_parent: Option<usize>,
    doc: &Doc,
    type_name: &str,
    fallback: Pos,
    diag: &mut Diagnostics,
) -> Vec<EnumerationItem> {
    let nodes = item_parent
        .map(|n| doc.children_named(n, &["Item"]))
        .unwrap_or_default();
    raw.iter()
        .enumerate()
        .map(|(i, item)| {
            let pos = nodes.get(i).map_or(fallback, |&n| doc.pos(n));
            let mut cx = Ctx::new(diag, pos, format!("an <Item> of type \"{type_name}\""));
            let name = cx
                .required("name", &item.name)
                .unwrap_or_default()
                .to_owned();
            if item.name.is_some() {
                cx.what = format!("item \"{name}\" of type \"{type_name}\"");
            }
            let value = if cx.required("value", &item.value).is_some() {
                cx.i64("value", &item.value).unwrap_or(0)
            } else {
                0
            };
            EnumerationItem {
                name,
                value,
                description: item.description.clone(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_xml_schema_numbers_and_booleans() {
        assert_eq!(parse_bool(" true "), Some(true));
        assert_eq!(parse_bool("0"), Some(false));
        assert_eq!(parse_bool("yes"), None);
        assert_eq!(parse_f64("1e-3"), Some(1e-3));
        assert_eq!(parse_f64("-INF"), Some(f64::NEG_INFINITY));
        assert!(parse_f64("NaN").is_some_and(f64::is_nan));
        assert_eq!(parse_f64("inf"), None);
        assert_eq!(parse_f64("abc"), None);
        assert_eq!(parse_f64(""), None);
        assert_eq!(
            parse_int("-128", int_range(VariableType::Int8).unwrap()),
            Some(-128)
        );
        assert_eq!(
            parse_int("128", int_range(VariableType::Int8).unwrap()),
            None
        );
        assert_eq!(parse_int("+7", (0, 9)), Some(7));
        assert_eq!(parse_int("1.0", (0, 9)), None);
        assert!(valid_value(VariableType::Binary, "0aFF"));
        assert!(!valid_value(VariableType::Binary, "0aF"));
        assert!(valid_value(VariableType::UInt64, "18446744073709551615"));
    }
}
