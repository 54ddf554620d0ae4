//! Input files of `airmotor simulate`, as fmusim and FMPy read them: a CSV with a header,
//! `time` first (non-decreasing; a repeated time is an event: the later row holds from it
//! on), then one column per input. A cell holds a number, `true`/`false` for a Boolean, text
//! for a String (quoted if it has commas), hex digits for a Binary, or, for an array input
//! named by its variable (`x`), its elements separated by spaces in row-major order (FMPy's
//! form). Continuous inputs are interpolated linearly, discrete ones and text held; before
//! the first row the first row's value holds, after the last row the last one.

use std::path::Path;

/// One column: its header name and its cells as text, one per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Header name.
    pub name: String,
    /// The cells, one per row.
    pub cells: Vec<String>,
}

/// A parsed input file.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// Row times.
    pub times: Vec<f64>,
    /// The columns after `time`.
    pub columns: Vec<Column>,
}

/// Splits one CSV line into fields (double quotes around a field, `""` inside for a quote).
fn split(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (false, '"') if field.trim().is_empty() => {
                field.clear();
                quoted = true;
            }
            (false, ',') => fields.push(std::mem::take(&mut field)),
            (_, c) => field.push(c),
        }
    }
    if quoted {
        return Err("a quoted field is not closed".into());
    }
    fields.push(field);
    Ok(fields)
}

impl InputTable {
    /// Reads the file; errors name the file and line.
    pub fn read(path: &Path) -> Result<InputTable, String> {
        let shown = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: {e}"))?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| format!("{shown}: the file is empty; it needs a header"))?;
        let names: Vec<String> = split(header)
            .map_err(|e| format!("{shown}: line 1: {e}"))?
            .into_iter()
            .map(|n| n.trim().to_owned())
            .collect();
        if names.first().map(String::as_str) != Some("time") {
            return Err(format!("{shown}: line 1: the first column must be `time`"));
        }
        let mut table = InputTable {
            times: Vec::new(),
            columns: names[1..]
                .iter()
                .map(|n| Column {
                    name: n.clone(),
                    cells: Vec::new(),
                })
                .collect(),
        };
        for (i, line) in lines {
            let at = i + 1;
            let fields = split(line).map_err(|e| format!("{shown}: line {at}: {e}"))?;
            if fields.len() != names.len() {
                return Err(format!(
                    "{shown}: line {at}: {} fields, but the header has {} columns",
                    fields.len(),
                    names.len()
                ));
            }
            let t: f64 = fields[0].trim().parse().map_err(|_| {
                format!(
                    "{shown}: line {at}: time `{}` is not a number",
                    fields[0].trim()
                )
            })?;
            if let Some(&previous) = table.times.last().filter(|&&p| t < p || !t.is_finite()) {
                return Err(format!(
                    "{shown}: line {at}: time {t} comes before the previous row's {previous}; times must not decrease"
                ));
            }
            table.times.push(t);
            for (column, cell) in table.columns.iter_mut().zip(&fields[1..]) {
                column.cells.push(cell.trim().to_owned());
            }
        }
        if table.times.is_empty() {
            return Err(format!("{shown}: no data rows after the header"));
        }
        Ok(table)
    }
}

/// A numeric signal through time-ordered points: linear or held.
#[derive(Debug, Clone)]
pub struct Series {
    /// (time, value), time non-decreasing.
    pub points: Vec<(f64, f64)>,
    /// Held (zero-order) instead of linear.
    pub hold: bool,
}

/// The row that holds at `t`: the last with time <= t (ties: the later row, after the event).
pub fn row_at(times: &[f64], t: f64) -> Option<usize> {
    let tol = 1e-12 * (1.0 + t.abs());
    times.partition_point(|&x| x <= t + tol).checked_sub(1)
}

impl Series {
    /// The value at `t`.
    pub fn at(&self, t: f64) -> f64 {
        let tol = 1e-12 * (1.0 + t.abs());
        let idx = self.points.partition_point(|p| p.0 <= t + tol);
        if idx == 0 {
            return self.points.first().map_or(0.0, |p| p.1);
        }
        let (t0, v0) = self.points[idx - 1];
        match self.points.get(idx) {
            Some(&(t1, v1)) if !self.hold && t1 > t0 => {
                let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                v0 + (v1 - v0) * f
            }
            _ => v0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_quoted_text_arrays_and_events() {
        let dir = tempfile::tempdir().expect("dir");
        let path = dir.path().join("in.csv");
        std::fs::write(
            &path,
            "\"time\",s,\"x\",b\n0,\"a, b\",1 2,0aff\n1,c,3 4,\n1,d,5 6,00\n",
        )
        .expect("write");
        let t = InputTable::read(&path).expect("read");
        assert_eq!(t.times, [0.0, 1.0, 1.0]);
        assert_eq!(t.columns[0].cells, ["a, b", "c", "d"]);
        assert_eq!(t.columns[1].cells[2], "5 6");
        assert_eq!(row_at(&t.times, 0.5), Some(0));
        assert_eq!(row_at(&t.times, 1.0), Some(2), "after the event");
        let s = Series {
            points: vec![(0.0, 0.0), (1.0, 10.0), (1.0, 20.0)],
            hold: false,
        };
        assert_eq!(s.at(0.25), 2.5);
        assert_eq!(s.at(1.0), 20.0);
        assert_eq!(s.at(-1.0), 0.0);
        assert_eq!(s.at(5.0), 20.0);
        std::fs::write(&path, "time,u\n1,2\n0,3\n").expect("write");
        let e = InputTable::read(&path).expect_err("decreasing");
        assert!(e.contains("line 3"), "{e}");
    }
}
