//! Parameter-set files: the start values of one model's parameters as a small TOML file, what
//! `airmotor design` writes and a scenario unit (`parameters_file = "designed.toml"`) or
//! `airmotor simulate --parameters-file` reads:
//!
//! ```toml
//! # comments say where the values came from
//! model = "SpeedController"     # the model the names belong to
//!
//! [parameters]
//! sample_period = 0.1
//! medium_nr = 1
//! medium_r1 = -0.75
//! ```
//!
//! The values are checked against the unit's variables as the scenario's own `parameters`
//! are (name, causality, type). A file for another model is refused unless a prefix says
//! where its names live in the unit (`parameters_prefix = "controller."` for the
//! SpeedController's parameters inside AirMotorServo).

use crate::record::write_atomic;
use crate::suggest::{closest, line_column};
use crate::unit::{Direction, PortType, Unit, Value};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A parameter file error: where, and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{file}:{line}:{column}: {message}", file = .file.display())]
pub struct ParameterFileError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong and what would be right.
    pub message: String,
}

/// The file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    model: Spanned<String>,
    parameters: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
}

/// One value with its position in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Variable name (without the unit's prefix).
    pub name: String,
    /// Value.
    pub value: toml::Value,
    /// Byte span of the name in the file.
    pub span: std::ops::Range<usize>,
}

/// A parameter file, read and parsed.
#[derive(Debug, Clone)]
pub struct ParameterFile {
    /// The file.
    pub path: PathBuf,
    /// Its text (for positions).
    text: String,
    /// The model the names belong to.
    pub model: String,
    /// The values, by name.
    pub entries: Vec<Entry>,
}

impl ParameterFile {
    fn error(&self, span: std::ops::Range<usize>, message: String) -> ParameterFileError {
        let (line, column) = line_column(&self.text, span.start);
        ParameterFileError {
            file: self.path.clone(),
            line,
            column,
            message,
        }
    }

    /// Reads and parses `path`.
    pub fn read(path: &Path) -> Result<ParameterFile, ParameterFileError> {
        let fail = |line, column, message: String| ParameterFileError {
            file: path.to_owned(),
            line,
            column,
            message,
        };
        let text =
            std::fs::read_to_string(path).map_err(|e| fail(1, 1, format!("cannot read: {e}")))?;
        let raw: Raw = toml::from_str(&text).map_err(|e| {
            let (line, column) = line_column(&text, e.span().map_or(0, |s| s.start));
            fail(
                line,
                column,
                format!(
                    "{} (a parameter file has `model = \"NAME\"` and a [parameters] table)",
                    e.message()
                ),
            )
        })?;
        Ok(ParameterFile {
            path: path.to_owned(),
            model: raw.model.get_ref().clone(),
            entries: raw
                .parameters
                .into_iter()
                .map(|(k, v)| Entry {
                    span: k.span(),
                    name: k.into_inner(),
                    value: v.into_inner(),
                })
                .collect(),
            text,
        })
    }

    /// The values as start values of `unit`, whose model is `model_name`: with no `prefix` the
    /// file must be for that model; with one, every `prefix + name` must be a parameter of the
    /// unit.
    pub fn start_values(
        &self,
        unit: &dyn Unit,
        model_name: &str,
        prefix: Option<&str>,
    ) -> Result<Vec<(usize, Value)>, ParameterFileError> {
        if prefix.is_none() && self.model != model_name {
            return Err(self.error(
                0..0,
                format!(
                    "a parameter set for `{}`, but unit `{}` is a `{model_name}`: use it on a \
                     `{}` unit, or give the prefix under which the unit holds these parameters \
                     (e.g. parameters_prefix = \"controller.\" for a SpeedController set on \
                     AirMotorServo)",
                    self.model,
                    unit.name(),
                    self.model
                ),
            ));
        }
        let mut out = Vec::new();
        for e in &self.entries {
            let name = format!("{}{}", prefix.unwrap_or(""), e.name);
            let values = start_value(unit, &name, &e.value).map_err(|m| {
                self.error(
                    e.span.clone(),
                    format!("{m} (this file is a parameter set for `{}`)", self.model),
                )
            })?;
            out.extend(values);
        }
        Ok(out)
    }
}

/// The start value `name = value` of `unit`, checked against the variable's causality, type
/// and declared `min`/`max`: one port, or an array variable given as a TOML list of its
/// elements (row-major), each checked; an error names the variable (or element) and what
/// would be right.
pub fn start_value(
    unit: &dyn Unit,
    name: &str,
    value: &toml::Value,
) -> Result<Vec<(usize, Value)>, String> {
    let ports = unit.ports();
    let targets: Vec<usize> = match ports.iter().position(|p| p.name == name) {
        Some(i) => vec![i],
        None => crate::unit::array_elements(ports, name),
    };
    if targets.is_empty() {
        let hint = closest(name, ports.iter().map(|p| p.name.as_str()))
            .map(|c| format!(" (did you mean `{c}`?)"))
            .unwrap_or_default();
        return Err(format!(
            "unit `{}` has no variable `{name}`{hint}",
            unit.name()
        ));
    }
    let port = &ports[targets[0]];
    if !matches!(port.direction, Direction::Parameter | Direction::Input) {
        return Err(format!(
            "`{}.{name}` is an {:?}, not a parameter or input: it cannot be given a value",
            unit.name(),
            port.direction
        )
        .to_lowercase());
    }
    let items: Vec<&toml::Value> = match (targets.len(), value) {
        (1, v) => vec![v],
        (n, toml::Value::Array(a)) if a.len() == n => a.iter().collect(),
        (n, v) => {
            return Err(format!(
                "`{}.{name}` is an array of {n} elements: give them as a list, not {v}",
                unit.name()
            ));
        }
    };
    let mut out = Vec::with_capacity(targets.len());
    for (&p, item) in targets.iter().zip(items) {
        let ty = ports[p].ty;
        let at = |e: String| format!("`{}.{name}`: {e}", unit.name());
        let converted = match (ty, item) {
            (PortType::String | PortType::Binary, toml::Value::String(s)) => {
                ty.parse(s).map_err(at)?
            }
            (PortType::Boolean, toml::Value::Boolean(b)) => {
                Value::Number(if *b { 1.0 } else { 0.0 })
            }
            (PortType::Float32 | PortType::Float64, toml::Value::Float(x)) => {
                Value::Number(ty.check_number(*x).map_err(at)?)
            }
            (t, toml::Value::Integer(i)) if t.is_numeric() && t != PortType::Boolean => {
                Value::Number(ty.check_number(*i as f64).map_err(at)?)
            }
            (ty, v) => {
                return Err(format!(
                    "`{}.{name}` is {ty:?}; {v} is not a {ty:?} value",
                    unit.name()
                ));
            }
        };
        if let Value::Number(x) = converted
            && let Some(why) = ports[p].refuses(x)
        {
            return Err(format!("{}.{}: {why}", unit.name(), ports[p].name));
        }
        out.push((p, converted));
    }
    Ok(out)
}

/// The text of a parameter file for `model`: `comments` (one per line, without `#`), then
/// the values in the order given.
pub fn to_text(model: &str, comments: &[String], values: &[(String, toml::Value)]) -> String {
    let mut s = String::new();
    for c in comments {
        s.push_str(&format!("# {c}\n"));
    }
    s.push_str(&format!(
        "model = {}\n\n[parameters]\n",
        toml::Value::String(model.to_owned())
    ));
    for (name, value) in values {
        s.push_str(&format!("{name} = {value}\n"));
    }
    s
}

/// Writes a parameter file atomically (temporary file, then rename).
pub fn write(
    path: &Path,
    model: &str,
    comments: &[String],
    values: &[(String, toml::Value)],
) -> std::io::Result<()> {
    write_atomic(path, to_text(model, comments, values).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_files_read_back_with_every_value_exact() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("p.toml");
        let values = vec![
            ("sample_period".to_owned(), toml::Value::Float(0.1)),
            ("medium_nr".to_owned(), toml::Value::Integer(3)),
            (
                "medium_s0".to_owned(),
                toml::Value::Float(3.150_559_141_033_74),
            ),
            ("tiny".to_owned(), toml::Value::Float(-7.859_140e-14)),
            ("medium_t_from_s".to_owned(), toml::Value::Boolean(false)),
        ];
        write(
            &path,
            "SpeedController",
            &["made by a test".into()],
            &values,
        )
        .expect("write");
        let f = ParameterFile::read(&path).expect("read");
        assert_eq!(f.model, "SpeedController");
        for (name, value) in &values {
            let e = f.entries.iter().find(|e| &e.name == name).expect("entry");
            assert_eq!(&e.value, value, "{name}");
        }
    }

    #[test]
    fn a_file_without_a_model_says_what_it_needs() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("p.toml");
        std::fs::write(&path, "[parameters]\nkp = 1.0\n").expect("write");
        let e = ParameterFile::read(&path)
            .expect_err("no model")
            .to_string();
        assert!(
            e.contains("model = \\\"NAME\\\"") || e.contains("model = \"NAME\""),
            "{e}"
        );
    }
}
