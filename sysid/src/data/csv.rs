//! Reading numeric CSV files: a header row of (optionally quoted) names, then rows of numbers.
//! Every value is read as f64, whatever it looks like (`1`, `1.0`, `1e3`), so integer-typed
//! columns such as a binary PRBS never truncate anything downstream. Errors name the file,
//! the line and the column.

use crate::util::names::did_you_mean;
use std::path::{Path, PathBuf};

/// A CSV file's columns.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// Where it came from.
    pub path: PathBuf,
    /// Column names from the header.
    pub names: Vec<String>,
    /// Values by column.
    pub columns: Vec<Vec<f64>>,
}

/// Why a CSV file cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}", path = .path.display())]
pub struct CsvError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong, with the line and column.
    pub message: String,
}

/// Splits one CSV line into trimmed fields, honouring double quotes (`""` inside quotes).
pub fn split_fields(line: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if quoted {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    chars.next();
                    cur.push('"');
                } else {
                    quoted = false;
                }
            } else {
                cur.push(c);
            }
        } else if c == '"' && cur.trim().is_empty() {
            cur.clear();
            quoted = true;
        } else if c == ',' {
            out.push(cur.trim().to_string());
            cur.clear();
        } else {
            cur.push(c);
        }
    }
    if quoted {
        return Err(
            "unterminated quote (a field opened with \" is not closed on this line)".into(),
        );
    }
    out.push(cur.trim().to_string());
    Ok(out)
}

/// Reads a numeric CSV file.
pub fn read(path: &Path) -> Result<CsvTable, CsvError> {
    let fail = |message: String| CsvError {
        path: path.to_owned(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut lines = text
        .split('\n')
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
        .filter(|(_, l)| !l.trim().is_empty());
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| fail("the file is empty: expected a header row".into()))?;
    let names = split_fields(header).map_err(|e| fail(format!("line {header_line}: {e}")))?;
    let mut columns = vec![Vec::new(); names.len()];
    for (line, row) in lines {
        let fields = split_fields(row).map_err(|e| fail(format!("line {line}: {e}")))?;
        if fields.len() != names.len() {
            return Err(fail(format!(
                "line {line}: {} values, the header has {} columns",
                fields.len(),
                names.len()
            )));
        }
        for (c, cell) in fields.iter().enumerate() {
            let value = match cell.as_str() {
                "true" | "True" => Ok(1.0),
                "false" | "False" => Ok(0.0),
                text => text.parse::<f64>(),
            };
            match value {
                Ok(v) => columns[c].push(v),
                Err(_) => {
                    return Err(fail(format!(
                        "line {line}, column {} (`{}`): `{cell}` is not a number",
                        c + 1,
                        names[c]
                    )));
                }
            }
        }
    }
    Ok(CsvTable {
        path: path.to_owned(),
        names,
        columns,
    })
}

impl CsvTable {
    /// The column named `name`, or an error with the closest name.
    pub fn column(&self, name: &str) -> Result<&[f64], CsvError> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => Ok(&self.columns[i]),
            None => {
                let hint = did_you_mean(name, self.names.iter().map(String::as_str));
                Err(CsvError {
                    path: self.path.clone(),
                    message: format!(
                        "no column `{name}`{hint}; the columns are {}",
                        self.names.join(", ")
                    ),
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_read_as_floats_and_errors_name_the_line() {
        let dir = tempfile::tempdir().expect("dir");
        let path = dir.path().join("d.csv");
        std::fs::write(&path, "\"time\",\"u\",\"y\"\r\n0,1,0.5\n0.1,0,1e-3\n").expect("write");
        let t = read(&path).expect("read");
        assert_eq!(t.column("u").expect("u"), [1.0, 0.0]);
        assert!(
            t.column("yy")
                .expect_err("typo")
                .to_string()
                .contains("did you mean `y`?")
        );
        std::fs::write(&path, "time,u\n0,1\n0.1,x\n").expect("write");
        assert!(
            read(&path)
                .expect_err("bad")
                .to_string()
                .contains("line 3, column 2 (`u`): `x` is not a number")
        );
    }
}
