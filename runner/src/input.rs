//! Input files of `airmotor simulate`, as fmusim and FMPy read them, through the one CSV
//! reader (`airmotor_sysid::data::csv`, which also takes quoted fields): a header,
//! `time` first (non-decreasing; a repeated time is an event: the later row holds from it
//! on), then one column per input. A cell holds a number, `true`/`false` for a Boolean, text
//! for a String (quoted if it has commas), hex digits for a Binary, or, for an array input
//! named by its variable (`x`), its elements separated by spaces in row-major order (FMPy's
//! form). Continuous inputs are interpolated linearly, discrete ones and text held; before
//! the first row the first row's value holds, after the last row the last one.

use airmotor_sysid::data::csv::Csv;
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

impl InputTable {
    /// Reads the file through the one CSV reader (`airmotor_sysid::data::csv`); errors name
    /// the file and line.
    pub fn read(path: &Path) -> Result<InputTable, String> {
        let shown = path.display();
        let csv = Csv::open(path).map_err(|e| e.to_string())?;
        let names = csv.names().to_vec();
        if names.first().map(String::as_str) != Some("time") {
            return Err(format!(
                "{shown}: line {}: the first column must be `time`",
                csv.header_line()
            ));
        }
        let all: Vec<usize> = (0..names.len()).collect();
        let (rows, lines) = csv.read_text(&all).map_err(|e| e.to_string())?;
        let mut table = InputTable {
            times: Vec::with_capacity(rows.len()),
            columns: names[1..]
                .iter()
                .map(|n| Column {
                    name: n.clone(),
                    cells: Vec::with_capacity(rows.len()),
                })
                .collect(),
        };
        for (row, line) in rows.into_iter().zip(lines) {
            let t: f64 = row[0]
                .parse()
                .ok()
                .filter(|t: &f64| t.is_finite())
                .ok_or_else(|| {
                    format!("{shown}: line {line}: time `{}` is not a number", row[0])
                })?;
            if let Some(&previous) = table.times.last().filter(|&&p| t < p) {
                return Err(format!(
                    "{shown}: line {line}: time {t} comes before the previous row's {previous}; times must not decrease"
                ));
            }
            table.times.push(t);
            for (column, cell) in table.columns.iter_mut().zip(row.into_iter().skip(1)) {
                column.cells.push(cell);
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
