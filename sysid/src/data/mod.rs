//! Identification data: one input and one output as floating point whatever the source
//! file looked like, in one or more segments (joined experiments) that no regressor may
//! reach across; the estimation/test split, offset removal, normalisation to [-1, 1] and the
//! selection of an operating region.

pub mod csv;

use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Affine scaling of a signal: `scaled = (raw - offset) / scale`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scaling {
    /// Subtracted first.
    pub offset: f64,
    /// Then divided by.
    pub scale: f64,
}

impl Scaling {
    /// No scaling.
    pub const IDENTITY: Scaling = Scaling {
        offset: 0.0,
        scale: 1.0,
    };

    /// Raw to scaled.
    pub fn apply(&self, raw: f64) -> f64 {
        (raw - self.offset) / self.scale
    }

    /// Scaled to raw.
    pub fn invert(&self, scaled: f64) -> f64 {
        scaled * self.scale + self.offset
    }
}

/// Input/output samples in segments: regressors never reach across a segment boundary.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Dataset {
    /// Input samples (f64 whatever the source: a binary PRBS never truncates anything).
    pub u: Vec<f64>,
    /// Output samples.
    pub y: Vec<f64>,
    /// Segments as index ranges, covering the samples in order without overlap.
    pub segments: Vec<Range<usize>>,
}

/// Why data cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct DataError(pub String);

impl Dataset {
    /// One experiment.
    pub fn new(u: Vec<f64>, y: Vec<f64>) -> Result<Dataset, DataError> {
        if u.len() != y.len() {
            return Err(DataError(format!(
                "input has {} samples, output {}",
                u.len(),
                y.len()
            )));
        }
        if let Some(i) = u.iter().chain(&y).position(|x| !x.is_finite()) {
            return Err(DataError(format!(
                "sample {} is not finite",
                i % u.len().max(1)
            )));
        }
        let n = u.len();
        Ok(Dataset {
            u,
            y,
            segments: std::iter::once(0..n).collect(),
        })
    }

    /// Several experiments joined end to end, each its own segment.
    pub fn join(parts: Vec<Dataset>) -> Dataset {
        let mut out = Dataset::default();
        for part in parts {
            for seg in &part.segments {
                let start = out.u.len();
                out.u.extend_from_slice(&part.u[seg.clone()]);
                out.y.extend_from_slice(&part.y[seg.clone()]);
                out.segments.push(start..out.u.len());
            }
        }
        out
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.u.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.u.is_empty()
    }

    /// The samples in `range`, segments cut to it.
    pub fn slice(&self, range: Range<usize>) -> Dataset {
        let mut out = Dataset::default();
        for seg in &self.segments {
            let (s, e) = (seg.start.max(range.start), seg.end.min(range.end));
            if s < e {
                let start = out.u.len();
                out.u.extend_from_slice(&self.u[s..e]);
                out.y.extend_from_slice(&self.y[s..e]);
                out.segments.push(start..out.u.len());
            }
        }
        out
    }

    /// Estimation and test sets: the first `fraction` of the samples, and the rest.
    pub fn split(&self, fraction: f64) -> (Dataset, Dataset) {
        let cut = ((self.len() as f64) * fraction.clamp(0.0, 1.0)).round() as usize;
        (self.slice(0..cut), self.slice(cut..self.len()))
    }

    /// Only the samples whose output lies in `[low, high]`; each run of kept samples becomes
    /// its own segment, so no regressor spans an excluded stretch.
    pub fn select_output_range(&self, low: f64, high: f64) -> Dataset {
        let mut out = Dataset::default();
        for seg in &self.segments {
            let mut run: Option<usize> = None;
            for i in seg.clone().chain(std::iter::once(seg.end)) {
                let keep = i < seg.end && (low..=high).contains(&self.y[i]);
                match (keep, run) {
                    (true, None) => run = Some(i),
                    (false, Some(s)) => {
                        let start = out.u.len();
                        out.u.extend_from_slice(&self.u[s..i]);
                        out.y.extend_from_slice(&self.y[s..i]);
                        out.segments.push(start..out.u.len());
                        run = None;
                    }
                    _ => {}
                }
            }
        }
        out
    }

    /// Applies scalings to input and output.
    pub fn scaled(&self, input: Scaling, output: Scaling) -> Dataset {
        Dataset {
            u: self.u.iter().map(|&x| input.apply(x)).collect(),
            y: self.y.iter().map(|&x| output.apply(x)).collect(),
            segments: self.segments.clone(),
        }
    }
}

/// The scaling that removes the mean.
pub fn mean_removal(x: &[f64]) -> Scaling {
    let mean = x.iter().sum::<f64>() / x.len().max(1) as f64;
    Scaling {
        offset: mean,
        scale: 1.0,
    }
}

/// The scaling that maps `[min, max]` onto `[-1, 1]` (a constant signal maps to 0).
pub fn unit_range(x: &[f64]) -> Scaling {
    let (min, max) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if !(min.is_finite() && max.is_finite()) || max == min {
        return Scaling {
            offset: if min.is_finite() { min } else { 0.0 },
            scale: 1.0,
        };
    }
    Scaling {
        offset: 0.5 * (max + min),
        scale: 0.5 * (max - min),
    }
}

/// The input and output columns of a CSV file as a data set. Only these columns (and `time`)
/// are parsed: the others may hold anything. When the file has a `time` column, time must
/// increase from row to row (an error names the line where it does not), and `window` keeps
/// only the rows with time in `[from, to]` (a window without a `time` column is an error).
pub fn from_csv(
    path: &std::path::Path,
    input: &str,
    output: &str,
    window: (Option<f64>, Option<f64>),
) -> Result<Dataset, DataError> {
    let text = |e: csv::CsvError| DataError(e.to_string());
    let file = csv::Csv::open(path).map_err(text)?;
    let mut columns = vec![
        file.column(input).map_err(text)?,
        file.column(output).map_err(text)?,
    ];
    let time = file.find("time");
    if time.is_none() && (window.0.is_some() || window.1.is_some()) {
        return Err(DataError(format!(
            "{}: a time window needs a `time` column; the columns are {}",
            path.display(),
            file.names().join(", ")
        )));
    }
    columns.extend(time);
    let mut values = file.read(&columns).map_err(text)?;
    let mut keep = 0..values[0].len();
    if time.is_some() {
        let t = &values[2];
        // Values are finite (the reader refuses others): `<=` is the whole story.
        if let Some(i) = (1..t.len()).find(|&i| t[i] <= t[i - 1]) {
            let line = |row: usize| file.line_of_row(row).unwrap_or(0);
            return Err(DataError(format!(
                "{}: line {}: time {} does not increase (line {} has {}): the rows must be in \
                 time order, one sample each",
                path.display(),
                line(i),
                t[i],
                line(i - 1),
                t[i - 1]
            )));
        }
        let (from, to) = window;
        let start = from.map_or(0, |f| t.partition_point(|&v| v < f - 1e-9));
        let end = to.map_or(t.len(), |e| t.partition_point(|&v| v <= e + 1e-9));
        keep = start..end.max(start);
    }
    values.truncate(2);
    let y = values.pop().unwrap_or_default();
    let u = values.pop().unwrap_or_default();
    let cut = |mut v: Vec<f64>| {
        v.truncate(keep.end);
        v.drain(..keep.start);
        v
    };
    Dataset::new(cut(u), cut(y)).map_err(|e| DataError(format!("{}: {}", path.display(), e.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_select_join_keep_segments_apart() {
        let d = Dataset::new(
            (0..10).map(f64::from).collect(),
            vec![0., 1., 2., 9., 9., 3., 4., 9., 5., 6.],
        )
        .expect("data");
        let (est, test) = d.split(0.5);
        assert_eq!((est.len(), test.len()), (5, 5));
        let r = d.select_output_range(0.0, 6.0);
        assert_eq!(r.segments, vec![0..3, 3..5, 5..7]);
        assert_eq!(r.u, vec![0., 1., 2., 5., 6., 8., 9.]);
        let j = Dataset::join(vec![est, test]);
        assert_eq!(j.segments, vec![0..5, 5..10]);
        let s = unit_range(&[2.0, 4.0, 6.0]);
        assert_eq!(
            (s.apply(2.0), s.apply(6.0), s.invert(0.0)),
            (-1.0, 1.0, 4.0)
        );
        assert!(Dataset::new(vec![1.0], vec![f64::NAN]).is_err());
    }

    #[test]
    fn csv_files_as_users_have_them() {
        let dir = tempfile::tempdir().expect("dir");
        let path = dir.path().join("rig.csv");
        let write = |text: &str| std::fs::write(&path, text).expect("write");
        write(
            "\u{feff}\"time\",\"u\",\"y\",split,note\r\n0,1,0.5,train,a\r\n0.1,0,1,train,\"b, c\"\r\n\
             \r\n0.2,1,2,test,\r\n",
        );
        let d = from_csv(&path, "u", "y", (None, None)).expect("read");
        assert_eq!((d.u, d.y), (vec![1.0, 0.0, 1.0], vec![0.5, 1.0, 2.0]));
        let d = from_csv(&path, "u", "y", (Some(0.1), Some(0.2))).expect("window");
        assert_eq!(d.u, [0.0, 1.0]);
        write("time,u,y\n0,1,2\n0.1,1,2\n0.1,1,2\n");
        let e = from_csv(&path, "u", "y", (None, None)).expect_err("time");
        assert!(
            e.0.ends_with(
                "rig.csv: line 4: time 0.1 does not increase (line 3 has 0.1): the rows \
                           must be in time order, one sample each"
            ),
            "{e}"
        );
        write("u,y\n1,2\n3,4\n");
        assert_eq!(
            from_csv(&path, "u", "y", (None, None)).expect("no time").y,
            [2.0, 4.0]
        );
        assert!(
            from_csv(&path, "u", "y", (Some(1.0), None))
                .expect_err("window")
                .0
                .contains("a time window needs a `time` column")
        );
    }
}
