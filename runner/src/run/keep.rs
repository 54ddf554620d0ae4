//! What a run keeps in memory of its rows: only the columns the analysis stages name
//! (`[[identify]]` inputs and outputs, signal criteria) over the time windows they use. Every
//! row goes to the CSV as it is recorded; [`Tap`] sits in front of the CSV and copies the
//! few values the analysis needs, so memory grows with the analysis windows, not with the
//! length of the run or the number of recorded variables.

use crate::master::Sink;
use crate::scenario::ScenarioFile;

/// Tolerance of the window bounds, s (the analysis stages use the same).
const TOLERANCE: f64 = 1e-9;

/// A time window `[from, to]`, either end open.
pub type Window = (Option<f64>, Option<f64>);

fn inside(window: &Window, t: f64) -> bool {
    window.0.is_none_or(|f| t >= f - TOLERANCE) && window.1.is_none_or(|e| t <= e + TOLERANCE)
}

/// The recorded columns the analysis reads and the windows it reads them over.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Needs {
    /// Positions among the recorded columns (after `time`), ascending.
    columns: Vec<usize>,
    /// One window per consumer.
    windows: Vec<Window>,
}

impl Needs {
    /// What the scenario's `[[identify]]` sections and signal criteria read of `columns`.
    /// A name that is not recorded is left to the stage that reads it to report.
    pub fn of(spec: &ScenarioFile, columns: &[String]) -> Needs {
        let mut needs = Needs::default();
        let mut add = |names: &[&str], window: Window| {
            let found: Vec<usize> = names
                .iter()
                .filter_map(|n| columns.iter().position(|c| c == n))
                .collect();
            if !found.is_empty() {
                needs.columns.extend(found);
                needs.windows.push(window);
            }
        };
        for i in &spec.identify {
            add(
                &[i.input.get_ref().as_str(), i.output.get_ref().as_str()],
                (i.from, i.to),
            );
        }
        for c in &spec.criteria {
            if let Some(signal) = &c.signal {
                add(&[signal.as_str()], (c.from, c.to));
            }
        }
        needs.columns.sort_unstable();
        needs.columns.dedup();
        needs
    }

    /// Whether a row at time `t` is inside a window someone reads.
    fn wants(&self, t: f64) -> bool {
        self.windows.iter().any(|w| inside(w, t))
    }
}

/// The kept values: times and the needed columns, row by row inside the windows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Kept {
    names: Vec<String>,
    columns: Vec<usize>,
    time: Vec<f64>,
    values: Vec<Vec<f64>>,
}

impl Kept {
    /// Nothing kept yet of the recorded `names` for `needs`.
    pub fn new(names: &[String], needs: &Needs) -> Kept {
        Kept {
            names: names.to_vec(),
            columns: needs.columns.clone(),
            time: Vec::new(),
            values: vec![Vec::new(); needs.columns.len()],
        }
    }

    /// Times of the kept rows.
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// A kept column by name (`None` if it is not recorded or nobody needs it).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let position = self.names.iter().position(|n| n == name)?;
        let slot = self.columns.iter().position(|&c| c == position)?;
        Some(&self.values[slot])
    }

    /// Number of kept rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether no row is kept.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

/// A sink in front of another (the CSV): passes every row on and keeps what [`Needs`] says.
pub struct Tap<'a> {
    inner: &'a mut dyn Sink,
    needs: &'a Needs,
    /// What was kept.
    pub kept: Kept,
}

impl<'a> Tap<'a> {
    /// A tap in front of `inner` keeping `needs` of the columns `names`.
    pub fn new(inner: &'a mut dyn Sink, needs: &'a Needs, names: &[String]) -> Tap<'a> {
        Tap {
            inner,
            needs,
            kept: Kept::new(names, needs),
        }
    }
}

impl Sink for Tap<'_> {
    fn row(&mut self, time: f64, values: &[f64]) -> std::io::Result<()> {
        self.inner.row(time, values)?;
        if !self.needs.columns.is_empty() && self.needs.wants(time) {
            self.kept.time.push(time);
            for (slot, &c) in self.needs.columns.iter().enumerate() {
                self.kept.values[slot].push(values[c]);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Count(usize);

    impl Sink for Count {
        fn row(&mut self, _: f64, _: &[f64]) -> std::io::Result<()> {
            self.0 += 1;
            Ok(())
        }
    }

    #[test]
    fn only_the_needed_columns_inside_the_windows_are_kept() {
        let spec: ScenarioFile = toml::from_str(
            "[experiment]\nstop = 10.0\nstep = 1.0\n\n\
             [[identify]]\nname = \"m\"\ninput = \"u\"\noutput = \"y\"\nfrom = 2.0\nto = 3.0\nmodels = []\n\n\
             [[criteria]]\nsignal = \"z\"\nmetric = \"iae\"\nfrom = 8.0\n\n\
             [[criteria]]\ncheck = \"outcome.rows == 11\"\n",
        )
        .expect("spec");
        let names: Vec<String> = ["a", "u", "y", "z"].map(String::from).to_vec();
        let needs = Needs::of(&spec, &names);
        let mut csv = Count(0);
        let mut tap = Tap::new(&mut csv, &needs, &names);
        for k in 0..=10 {
            let t = f64::from(k);
            tap.row(t, &[t, 10.0 + t, 20.0 + t, 30.0 + t]).expect("row");
        }
        let kept = tap.kept.clone();
        assert_eq!(csv.0, 11, "every row goes on to the CSV");
        assert_eq!(kept.time(), [2.0, 3.0, 8.0, 9.0, 10.0]);
        assert_eq!(kept.column("u"), Some(&[12.0, 13.0, 18.0, 19.0, 20.0][..]));
        assert_eq!(kept.column("z").map(|z| z[0]), Some(32.0));
        assert_eq!(kept.column("a"), None, "nobody reads `a`");
        // No analysis: nothing kept, however long the run.
        let none = Needs::of(
            &toml::from_str("[experiment]\nstop = 1.0\nstep = 1.0\n").expect("spec"),
            &names,
        );
        let mut csv = Count(0);
        let mut tap = Tap::new(&mut csv, &none, &names);
        for k in 0..1000 {
            tap.row(f64::from(k), &[0.0; 4]).expect("row");
        }
        assert!(tap.kept.is_empty());
    }
}
