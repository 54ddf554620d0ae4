//! Stimulus signals of scenario files: the serde form of a `[[stimulus]]` table
//! ([`StimulusSpec`]) and its compiled, cheap-to-evaluate form ([`Signal`]).
//!
//! Kinds: `constant`, `step`, `ramp`, `staircase`, `sine`, `chirp` (time-based: evaluated at
//! the communication time `t`), `prbs`, `aprbs` (sample-based: evaluated at the communication
//! point index `n`, so a PRBS clocks on samples) and `table` (a CSV file, time-based).
//!
//! [`compile`] checks every parameter once (each error names the key and says what would be
//! right) and precomputes what evaluation needs; [`Signal::at`] is then a pure function of
//! `(n, t)` that neither allocates nor keeps state, so points can be evaluated in any order.
//!
//! Switching times (a `step`'s `time`, a staircase's level boundaries, a table's or ramp's
//! duplicate-time step, a PRBS `start`) are compared with a tolerance of 1e-6 communication
//! steps, so rounding in `t = t_start + n * step` never delays a switch on the grid by a step.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use airmotor_rng::{self as rng, SplitMix64};
use serde::Deserialize;

/// Tolerance, in communication steps, when comparing a time against a switching time.
const GRID_TOL: f64 = 1e-6;

/// Registers up to this length keep one full period as a bit table (2^24 bits = 2 MiB);
/// longer ones jump ahead algebraically on each evaluation.
const TABLE_MAX_REGISTER: u32 = 24;

/// Smallest and largest supported LFSR register length.
const REGISTER_RANGE: std::ops::RangeInclusive<u32> = 2..=32;

/// One `[[stimulus]]` table as written in a scenario file; the `kind` key selects the variant.
///
/// Values are in the unit of the driven input (e.g. DAC counts); times in seconds of
/// simulation time; frequencies in Hz; phases in radians. Optional keys are marked so.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StimulusSpec {
    /// `kind = "constant"`: the same value at every point.
    Constant {
        /// The value.
        value: f64,
    },
    /// `kind = "step"`: `initial` before `time`, `final` from `time` on.
    Step {
        /// Value before `time`.
        initial: f64,
        /// Value from `time` on (TOML key `final`).
        #[serde(rename = "final")]
        final_value: f64,
        /// Switching time, s.
        time: f64,
    },
    /// `kind = "ramp"`: piecewise-linear signal, in one of two forms.
    ///
    /// Either `segments = [[t0, v0], [t1, v1], ...]` (points in time order, s and value;
    /// linear between points, held before the first and after the last; two points at the same
    /// time make a step to the later one's value), or `from`, `to`, `rate` with optional
    /// `start` and `back`: from `from` at `start` to `to` at `rate` units/s, then (if `back`)
    /// down again to `from` at the same rate — up and down branches for hysteresis.
    Ramp {
        /// Points `[time s, value]`, times non-decreasing (alias `points`).
        #[serde(default, alias = "points")]
        segments: Option<Vec<[f64; 2]>>,
        /// Convenient form: value where the ramp starts.
        #[serde(default)]
        from: Option<f64>,
        /// Convenient form: value where the ramp turns (or ends).
        #[serde(default)]
        to: Option<f64>,
        /// Convenient form: slope magnitude, units/s (> 0).
        #[serde(default)]
        rate: Option<f64>,
        /// Convenient form (optional, default 0): time the ramp leaves `from`, s.
        #[serde(default)]
        start: Option<f64>,
        /// Convenient form (optional, default false): ramp back down to `from` after `to`.
        #[serde(default)]
        back: Option<bool>,
    },
    /// `kind = "staircase"`: each of `levels` held for `duration` seconds from `start`;
    /// the first level before `start`, the last one held after the end.
    Staircase {
        /// Levels in order (at least one).
        levels: Vec<f64>,
        /// How long each level is held, s (> 0).
        duration: f64,
        /// Optional (default 0): time the first level's hold begins, s.
        #[serde(default)]
        start: f64,
    },
    /// `kind = "sine"`: `offset + amplitude * sin(2π frequency t + phase)`.
    Sine {
        /// Amplitude (peak, not peak-to-peak).
        amplitude: f64,
        /// Frequency, Hz (>= 0).
        frequency: f64,
        /// Optional (default 0): mean value.
        #[serde(default)]
        offset: f64,
        /// Optional (default 0): phase at t = 0, rad.
        #[serde(default)]
        phase: f64,
    },
    /// `kind = "chirp"`: linear frequency sweep `offset + amplitude * sin(φ(τ))`,
    /// `φ(τ) = 2π (f0 τ + (f1 - f0) τ² / (2 duration))`, `τ = t - start`.
    ///
    /// Before `start` the output is `offset`; after `duration` the sweep goes on at `f1` with a
    /// continuous phase.
    Chirp {
        /// Amplitude (peak).
        amplitude: f64,
        /// Start frequency, Hz (>= 0).
        f0: f64,
        /// End frequency, Hz (>= 0), reached at `start + duration`.
        f1: f64,
        /// Sweep duration, s (> 0).
        duration: f64,
        /// Optional (default 0): mean value.
        #[serde(default)]
        offset: f64,
        /// Optional (default 0): time the sweep begins, s.
        #[serde(default)]
        start: f64,
    },
    /// `kind = "prbs"`: pseudo-random binary sequence from a maximal-length LFSR.
    ///
    /// The `register`-bit shift register steps once per clock in Galois form: the output bit
    /// is the register's lowest bit; the register shifts right by one and, when that bit was 1,
    /// is XORed with the tap mask `Σ 2^(t-1)` over the taps `t`. Taps `[n, a, b, ...]` stand for
    /// the feedback polynomial `x^n + x^a + x^b + ... + 1`, which must be primitive, so the
    /// sequence has period `2^n - 1` clocks with `2^(n-1)` ones and `2^(n-1) - 1` zeros.
    /// Clock 0 outputs `seed & 1`; another seed gives the same sequence shifted in time.
    /// Bit 0 selects `levels[0]`, bit 1 `levels[1]`; clock `k` covers the samples
    /// `k*clock ..= (k+1)*clock - 1`, counted from communication point 0 (or from `start`).
    Prbs {
        /// The two output levels: `[value for bit 0, value for bit 1]`.
        levels: Vec<f64>,
        /// LFSR length n in 2..=32: period `2^n - 1` clocks.
        register: u32,
        /// Clock period in samples (communication steps), >= 1.
        clock: u64,
        /// Initial register state; its low `register` bits must not all be zero.
        seed: u64,
        /// Optional: exponents of the feedback polynomial without the constant term, the
        /// highest equal to `register` (default: the built-in maximal-length table).
        #[serde(default)]
        taps: Option<Vec<u32>>,
        /// Optional: time the sequence starts, s; before it the output is `levels[0]`
        /// (default: clock 0 is communication point 0).
        #[serde(default)]
        start: Option<f64>,
    },
    /// `kind = "aprbs"`: amplitude-modulated PRBS.
    ///
    /// The same LFSR as `prbs` fixes the switching instants: a new segment begins at every
    /// level change of the binary sequence (and, with `hold`, at the latest every `hold`
    /// clocks). A segment beginning at clock `c` takes the amplitude
    /// `min + (max - min) * u`, `u` in [0, 1) from the `c`-th output of a SplitMix64 generator
    /// seeded with `seed`: deterministic and reproducible from the seed alone.
    Aprbs {
        /// Lowest amplitude (also the output before `start`).
        min: f64,
        /// Highest amplitude (>= `min`).
        max: f64,
        /// LFSR length n in 2..=32.
        register: u32,
        /// Clock period in samples (communication steps), >= 1.
        clock: u64,
        /// Register state and amplitude-generator seed; low `register` bits not all zero.
        seed: u64,
        /// Optional: longest time one amplitude is held, in clocks (>= 1); longer runs of
        /// the binary sequence are split (default: the run length, at most `register` clocks).
        #[serde(default)]
        hold: Option<u64>,
        /// Optional: feedback polynomial exponents, as for `prbs`.
        #[serde(default)]
        taps: Option<Vec<u32>>,
        /// Optional: time the sequence starts, s; before it the output is `min`.
        #[serde(default)]
        start: Option<f64>,
    },
    /// `kind = "noise"`: white Gaussian noise, a new value every `clock` samples, for
    /// disturbances (a fluctuating load torque or supply pressure).
    ///
    /// Value `k` is `mean + sigma * z_k`, `z_k` standard normal by Box-Muller from outputs
    /// `2k` and `2k + 1` of a SplitMix64 generator seeded with `seed`: it depends only on the
    /// seed and `k`, reproducible bit for bit.
    Noise {
        /// Standard deviation (>= 0).
        sigma: f64,
        /// Optional (default 0): the mean (also the output before `start`).
        #[serde(default)]
        mean: f64,
        /// Generator seed.
        seed: u64,
        /// Optional (default 1): samples (communication steps) each value is held, >= 1.
        #[serde(default = "one")]
        clock: u64,
        /// Optional: time the noise starts, s; before it the output is `mean`.
        #[serde(default)]
        start: Option<f64>,
    },
    /// `kind = "table"`: values from a CSV file (header row; first column time in s).
    ///
    /// Linear interpolation between rows or sample-and-hold; the first row's value before the
    /// first time and the last row's after the last; rows with equal times make a step (the
    /// later row's value from that time on). Comma separated, optional double quotes
    /// (`""` inside quotes is a quote), surrounding whitespace and CRLF line ends ignored,
    /// blank lines skipped.
    Table {
        /// CSV file, relative to the scenario file's folder (or absolute).
        file: PathBuf,
        /// Optional (default `"linear"`): `"linear"` or `"hold"`.
        #[serde(default)]
        interpolation: Interpolation,
        /// Optional: the value column, a 1-based number or a header name (default 2).
        #[serde(default)]
        column: Option<TableColumn>,
    },
}

/// How a `table` stimulus fills the time between rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Straight line between neighbouring rows.
    #[default]
    Linear,
    /// Each row's value held until the next row's time (zero-order hold).
    Hold,
}

/// Which CSV column a `table` stimulus reads: a 1-based number or a header name.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(
    untagged,
    expecting = "a column number (2 = the second column) or a header name"
)]
pub enum TableColumn {
    /// 1-based column number; column 1 is time, so values are in 2 and up.
    Number(u64),
    /// Header name of the column (surrounding quotes and whitespace ignored).
    Name(String),
}

/// A stimulus parameter that is missing, out of range or inconsistent, or an unreadable table.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("stimulus kind `{kind}`, key `{key}`: {message}")]
pub struct StimulusError {
    /// The stimulus kind (`prbs`, `table`, ...).
    pub kind: &'static str,
    /// The key of the `[[stimulus]]` table that is wrong (`register`, `file`, ...).
    pub key: String,
    /// What is wrong and what would be right.
    pub message: String,
}

impl StimulusSpec {
    /// The `kind` key of this stimulus (`"prbs"`, `"table"`, ...).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Constant { .. } => "constant",
            Self::Step { .. } => "step",
            Self::Ramp { .. } => "ramp",
            Self::Staircase { .. } => "staircase",
            Self::Sine { .. } => "sine",
            Self::Chirp { .. } => "chirp",
            Self::Prbs { .. } => "prbs",
            Self::Aprbs { .. } => "aprbs",
            Self::Noise { .. } => "noise",
            Self::Table { .. } => "table",
        }
    }
}

/// A compiled stimulus, ready to evaluate at communication points with [`Signal::at`].
#[derive(Clone)]
pub struct Signal {
    inner: Inner,
    step: f64,
    tol: f64,
    text: String,
}

#[derive(Clone)]
enum Inner {
    Constant(f64),
    Step {
        initial: f64,
        final_value: f64,
        time: f64,
    },
    Pwl {
        points: Arc<[(f64, f64)]>,
        hold: bool,
    },
    Staircase {
        levels: Arc<[f64]>,
        duration: f64,
        start: f64,
    },
    Sine {
        amplitude: f64,
        omega: f64,
        offset: f64,
        phase: f64,
    },
    Chirp {
        amplitude: f64,
        f0: f64,
        f1: f64,
        duration: f64,
        offset: f64,
        start: f64,
    },
    Prbs {
        lfsr: Lfsr,
        levels: [f64; 2],
        clock: u64,
        start: Option<f64>,
    },
    Aprbs {
        lfsr: Lfsr,
        min: f64,
        max: f64,
        clock: u64,
        hold: Option<u64>,
        seed: u64,
        start: Option<f64>,
    },
    Noise {
        sigma: f64,
        mean: f64,
        seed: u64,
        clock: u64,
        start: Option<f64>,
    },
}

impl fmt::Debug for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Signal")
            .field("describe", &self.text)
            .field("step", &self.step)
            .finish()
    }
}

impl Signal {
    /// Value at communication point `n`, time `t = t_start + n * step` (pure, no allocation).
    pub fn at(&self, n: u64, t: f64) -> f64 {
        match &self.inner {
            Inner::Constant(v) => *v,
            Inner::Step {
                initial,
                final_value,
                time,
            } => {
                if t + self.tol >= *time {
                    *final_value
                } else {
                    *initial
                }
            }
            Inner::Pwl { points, hold } => eval_pwl(points, *hold, t, self.tol),
            Inner::Staircase {
                levels,
                duration,
                start,
            } => {
                let first = levels.first().copied().unwrap_or(0.0);
                let x = (t - start + self.tol) / duration;
                if x >= 0.0 {
                    let i = x.floor() as usize;
                    levels.get(i).or(levels.last()).copied().unwrap_or(first)
                } else {
                    first
                }
            }
            Inner::Sine {
                amplitude,
                omega,
                offset,
                phase,
            } => offset + amplitude * (omega * t + phase).sin(),
            Inner::Chirp {
                amplitude,
                f0,
                f1,
                duration,
                offset,
                start,
            } => {
                let tau = t - start;
                if tau.is_nan() || tau <= 0.0 {
                    return *offset;
                }
                let cycles = if tau <= *duration {
                    f0 * tau + (f1 - f0) * tau * tau / (2.0 * duration)
                } else {
                    (f0 + f1) * duration / 2.0 + f1 * (tau - duration)
                };
                offset + amplitude * (std::f64::consts::TAU * cycles).sin()
            }
            Inner::Prbs {
                lfsr,
                levels,
                clock,
                start,
            } => match self.sample_index(n, t, *start) {
                Some(m) if lfsr.bit(m / clock) => levels[1],
                _ => levels[0],
            },
            Inner::Aprbs {
                lfsr,
                min,
                max,
                clock,
                hold,
                seed,
                start,
            } => match self.sample_index(n, t, *start) {
                None => *min,
                Some(m) => {
                    let k = m / clock;
                    let run = lfsr.run_start(k);
                    let segment = match hold {
                        Some(h) => run + (k - run) / h * h,
                        None => run,
                    };
                    min + (max - min) * rng::unit(SplitMix64::nth(*seed, segment))
                }
            },
            Inner::Noise {
                sigma,
                mean,
                seed,
                clock,
                start,
            } => match self.sample_index(n, t, *start) {
                None => *mean,
                Some(m) => mean + sigma * SplitMix64::normal_at(*seed, m / clock),
            },
        }
    }

    /// One line describing the signal and its parameters, for logs.
    pub fn describe(&self) -> String {
        self.text.clone()
    }

    /// Samples since the sequence start: `n` itself without `start`, else from the time.
    fn sample_index(&self, n: u64, t: f64, start: Option<f64>) -> Option<u64> {
        match start {
            None => Some(n),
            Some(s) => {
                let x = (t - s) / self.step + GRID_TOL;
                (x >= 0.0).then(|| x.floor() as u64)
            }
        }
    }
}

/// Piecewise-linear (or held) value through time-ordered points at time `t`.
fn eval_pwl(points: &[(f64, f64)], hold: bool, t: f64, tol: f64) -> f64 {
    let idx = points.partition_point(|p| p.0 <= t + tol);
    if idx == 0 {
        return points.first().map_or(0.0, |p| p.1);
    }
    let (t0, v0) = points[idx - 1];
    match points.get(idx) {
        Some(&(t1, v1)) if !hold => {
            let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
            v0 + (v1 - v0) * f
        }
        _ => v0,
    }
}

fn err(kind: &'static str, key: &str, message: impl Into<String>) -> StimulusError {
    StimulusError {
        kind,
        key: key.to_string(),
        message: message.into(),
    }
}

fn finite(kind: &'static str, key: &str, v: f64) -> Result<f64, StimulusError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(kind, key, format!("must be a finite number, got {v}")))
    }
}

fn positive(kind: &'static str, key: &str, v: f64, unit: &str) -> Result<f64, StimulusError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(err(
            kind,
            key,
            format!("must be a finite number > 0 {unit}, got {v}"),
        ))
    }
}

fn non_negative(kind: &'static str, key: &str, v: f64, unit: &str) -> Result<f64, StimulusError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(err(
            kind,
            key,
            format!("must be a finite number >= 0 {unit}, got {v}"),
        ))
    }
}

/// Checks the parameters of `spec` and precomputes what evaluation needs.
///
/// `base_dir` is the scenario file's folder (for `table` files); `step` is the communication
/// step in seconds (> 0), used for the sample-based kinds' `start` and the switching tolerance.
pub fn compile(spec: &StimulusSpec, base_dir: &Path, step: f64) -> Result<Signal, StimulusError> {
    let kind = spec.kind();
    if !(step.is_finite() && step > 0.0) {
        return Err(err(
            kind,
            "step",
            format!("the communication step must be a finite number > 0 s, got {step}"),
        ));
    }
    let (inner, text) = match spec {
        StimulusSpec::Constant { value } => {
            let v = finite(kind, "value", *value)?;
            (Inner::Constant(v), format!("constant {v}"))
        }
        StimulusSpec::Step {
            initial,
            final_value,
            time,
        } => {
            let initial = finite(kind, "initial", *initial)?;
            let final_value = finite(kind, "final", *final_value)?;
            let time = finite(kind, "time", *time)?;
            (
                Inner::Step {
                    initial,
                    final_value,
                    time,
                },
                format!("step {initial} -> {final_value} at {time} s"),
            )
        }
        StimulusSpec::Ramp {
            segments,
            from,
            to,
            rate,
            start,
            back,
        } => compile_ramp(segments.as_deref(), *from, *to, *rate, *start, *back)?,
        StimulusSpec::Staircase {
            levels,
            duration,
            start,
        } => {
            if levels.is_empty() {
                return Err(err(
                    kind,
                    "levels",
                    "is empty: give at least one level, e.g. levels = [800.0, 900.0, 1000.0]",
                ));
            }
            for (i, v) in levels.iter().enumerate() {
                finite(kind, &format!("levels[{i}]"), *v)?;
            }
            let duration = positive(kind, "duration", *duration, "s")?;
            let start = finite(kind, "start", *start)?;
            let text = format!(
                "staircase {} levels {}, {duration} s each from {start} s (ends {} s)",
                levels.len(),
                list(levels),
                start + duration * levels.len() as f64
            );
            (
                Inner::Staircase {
                    levels: levels.as_slice().into(),
                    duration,
                    start,
                },
                text,
            )
        }
        StimulusSpec::Sine {
            amplitude,
            frequency,
            offset,
            phase,
        } => {
            let amplitude = finite(kind, "amplitude", *amplitude)?;
            let frequency = non_negative(kind, "frequency", *frequency, "Hz")?;
            let offset = finite(kind, "offset", *offset)?;
            let phase = finite(kind, "phase", *phase)?;
            (
                Inner::Sine {
                    amplitude,
                    omega: std::f64::consts::TAU * frequency,
                    offset,
                    phase,
                },
                format!(
                    "sine amplitude {amplitude} around {offset}, {frequency} Hz, phase {phase} rad"
                ),
            )
        }
        StimulusSpec::Chirp {
            amplitude,
            f0,
            f1,
            duration,
            offset,
            start,
        } => {
            let amplitude = finite(kind, "amplitude", *amplitude)?;
            let f0 = non_negative(kind, "f0", *f0, "Hz")?;
            let f1 = non_negative(kind, "f1", *f1, "Hz")?;
            let duration = positive(kind, "duration", *duration, "s")?;
            let offset = finite(kind, "offset", *offset)?;
            let start = finite(kind, "start", *start)?;
            (
                Inner::Chirp {
                    amplitude,
                    f0,
                    f1,
                    duration,
                    offset,
                    start,
                },
                format!(
                    "chirp amplitude {amplitude} around {offset}, {f0} -> {f1} Hz over \
                     {duration} s from {start} s"
                ),
            )
        }
        StimulusSpec::Prbs {
            levels,
            register,
            clock,
            seed,
            taps,
            start,
        } => {
            let levels: [f64; 2] = match levels.as_slice() {
                [a, b] => [
                    finite(kind, "levels[0]", *a)?,
                    finite(kind, "levels[1]", *b)?,
                ],
                other => {
                    return Err(err(
                        kind,
                        "levels",
                        format!(
                            "needs exactly 2 values [level for bit 0, level for bit 1], got {}",
                            other.len()
                        ),
                    ));
                }
            };
            let lfsr = Lfsr::from_spec(kind, *register, taps.as_deref(), *seed)?;
            let clock = check_clock(kind, *clock)?;
            let start = start.map(|s| finite(kind, "start", s)).transpose()?;
            let text = format!(
                "prbs levels {}, {}, clock {clock} samples (period {} samples = {} s){}",
                list(&levels),
                lfsr.describe(),
                lfsr.period.saturating_mul(clock),
                lfsr.period as f64 * clock as f64 * step,
                start.map_or(String::new(), |s| format!(", from {s} s"))
            );
            (
                Inner::Prbs {
                    lfsr,
                    levels,
                    clock,
                    start,
                },
                text,
            )
        }
        StimulusSpec::Aprbs {
            min,
            max,
            register,
            clock,
            seed,
            hold,
            taps,
            start,
        } => {
            let min = finite(kind, "min", *min)?;
            let max = finite(kind, "max", *max)?;
            if max < min {
                return Err(err(
                    kind,
                    "max",
                    format!("must be >= min ({min}), got {max}; swap `min` and `max`"),
                ));
            }
            let lfsr = Lfsr::from_spec(kind, *register, taps.as_deref(), *seed)?;
            let clock = check_clock(kind, *clock)?;
            if *hold == Some(0) {
                return Err(err(
                    kind,
                    "hold",
                    "must be >= 1 clock (or left out for no limit)",
                ));
            }
            let start = start.map(|s| finite(kind, "start", s)).transpose()?;
            let text = format!(
                "aprbs amplitudes in [{min}, {max}], {}, clock {clock} samples{}{}",
                lfsr.describe(),
                hold.map_or(String::new(), |h| format!(", hold at most {h} clocks")),
                start.map_or(String::new(), |s| format!(", from {s} s"))
            );
            (
                Inner::Aprbs {
                    lfsr,
                    min,
                    max,
                    clock,
                    hold: *hold,
                    seed: *seed,
                    start,
                },
                text,
            )
        }
        StimulusSpec::Noise {
            sigma,
            mean,
            seed,
            clock,
            start,
        } => {
            let sigma = finite(kind, "sigma", *sigma)?;
            if sigma < 0.0 {
                return Err(err(kind, "sigma", format!("must be >= 0, got {sigma}")));
            }
            let mean = finite(kind, "mean", *mean)?;
            let clock = check_clock(kind, *clock)?;
            let start = start.map(|s| finite(kind, "start", s)).transpose()?;
            let text = format!(
                "white noise, mean {mean}, sigma {sigma}, seed {seed}, clock {clock} samples{}",
                start.map_or(String::new(), |s| format!(", from {s} s"))
            );
            (
                Inner::Noise {
                    sigma,
                    mean,
                    seed: *seed,
                    clock,
                    start,
                },
                text,
            )
        }
        StimulusSpec::Table {
            file,
            interpolation,
            column,
        } => {
            let table = load_table(file, base_dir, column.as_ref())
                .map_err(|(key, message)| err(kind, key, message))?;
            let (first, last) = (table.points[0].0, table.points[table.points.len() - 1].0);
            let mode = match interpolation {
                Interpolation::Linear => "linear",
                Interpolation::Hold => "hold",
            };
            let text = format!(
                "table {} column {} '{}': {} rows, t {first}..{last} s, {mode}",
                file.display(),
                table.column,
                table.name,
                table.points.len()
            );
            (
                Inner::Pwl {
                    points: table.points.into(),
                    hold: *interpolation == Interpolation::Hold,
                },
                text,
            )
        }
    };
    Ok(Signal {
        inner,
        step,
        tol: step * GRID_TOL,
        text,
    })
}

fn list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| v.to_string()).collect();
    format!("[{}]", items.join(", "))
}

fn check_clock(kind: &'static str, clock: u64) -> Result<u64, StimulusError> {
    if clock == 0 {
        Err(err(
            kind,
            "clock",
            "must be >= 1 sample (the PRBS clock period in communication steps)",
        ))
    } else {
        Ok(clock)
    }
}

fn compile_ramp(
    segments: Option<&[[f64; 2]]>,
    from: Option<f64>,
    to: Option<f64>,
    rate: Option<f64>,
    start: Option<f64>,
    back: Option<bool>,
) -> Result<(Inner, String), StimulusError> {
    const KIND: &str = "ramp";
    let convenient = from.is_some() || to.is_some() || rate.is_some() || start.is_some();
    let convenient = convenient || back.is_some();
    match (segments, convenient) {
        (Some(_), true) => Err(err(
            KIND,
            "segments",
            "give either `segments` or `from`/`to`/`rate` (with optional `start`, `back`), \
             not both",
        )),
        (None, false) => Err(err(
            KIND,
            "segments",
            "missing: give `segments = [[t0, v0], [t1, v1], ...]` or `from`, `to` and `rate`",
        )),
        (Some(segments), false) => {
            if segments.is_empty() {
                return Err(err(
                    KIND,
                    "segments",
                    "is empty: give at least one point [time s, value]",
                ));
            }
            let mut points: Vec<(f64, f64)> = Vec::with_capacity(segments.len());
            for (i, &[t, v]) in segments.iter().enumerate() {
                let key = format!("segments[{i}]");
                finite(KIND, &key, t)?;
                finite(KIND, &key, v)?;
                if let Some(prev) = points.last().map(|p| p.0).filter(|&prev| t < prev) {
                    return Err(err(
                        KIND,
                        &key,
                        format!(
                            "time {t} s is before the previous point's time {prev} s \
                             (times must be non-decreasing)"
                        ),
                    ));
                }
                points.push((t, v));
            }
            let (first, last) = (points[0], points[points.len() - 1]);
            let text = format!(
                "ramp through {} points, ({} s, {}) .. ({} s, {})",
                points.len(),
                first.0,
                first.1,
                last.0,
                last.1
            );
            Ok((
                Inner::Pwl {
                    points: points.into(),
                    hold: false,
                },
                text,
            ))
        }
        (None, true) => {
            let need = |key: &str, v: Option<f64>, what: &str| {
                v.ok_or_else(|| err(KIND, key, format!("missing: {what}")))
            };
            let from = finite(
                KIND,
                "from",
                need("from", from, "the value the ramp starts at")?,
            )?;
            let to = finite(KIND, "to", need("to", to, "the value the ramp goes to")?)?;
            let rate = need("rate", rate, "the slope in units per second (> 0)")?;
            let rate = positive(KIND, "rate", rate, "units/s")?;
            let start = finite(KIND, "start", start.unwrap_or(0.0))?;
            let back = back.unwrap_or(false);
            let turn = start + (to - from).abs() / rate;
            let mut points = vec![(start, from), (turn, to)];
            let end = if back {
                let end = turn + (to - from).abs() / rate;
                points.push((end, from));
                end
            } else {
                turn
            };
            let text = format!(
                "ramp {from} -> {to}{} at {rate}/s from {start} s (ends {end} s)",
                if back {
                    format!(" -> {from}")
                } else {
                    String::new()
                }
            );
            Ok((
                Inner::Pwl {
                    points: points.into(),
                    hold: false,
                },
                text,
            ))
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Maximal-length LFSR (Galois form) with random access.
// ---------------------------------------------------------------------------------------------

/// Maximal-length taps per register length n (index n): exponents of a primitive feedback
/// polynomial `x^n + ... + 1` without the constant term (the classic XAPP052 table).
const MAXIMAL_TAPS: [&[u32]; 33] = [
    &[],
    &[],
    &[2, 1],
    &[3, 2],
    &[4, 3],
    &[5, 3],
    &[6, 5],
    &[7, 6],
    &[8, 6, 5, 4],
    &[9, 5],
    &[10, 7],
    &[11, 9],
    &[12, 6, 4, 1],
    &[13, 4, 3, 1],
    &[14, 5, 3, 1],
    &[15, 14],
    &[16, 15, 13, 4],
    &[17, 14],
    &[18, 11],
    &[19, 6, 2, 1],
    &[20, 17],
    &[21, 19],
    &[22, 21],
    &[23, 18],
    &[24, 23, 22, 17],
    &[25, 22],
    &[26, 6, 2, 1],
    &[27, 5, 2, 1],
    &[28, 25],
    &[29, 27],
    &[30, 6, 4, 1],
    &[31, 28],
    &[32, 22, 2, 1],
];

/// One Galois step: shift right, XOR the tap mask when the bit shifted out is 1.
fn galois_step(state: u64, mask: u64) -> u64 {
    (state >> 1) ^ (mask & (state & 1).wrapping_neg())
}

/// Carry-less product of two polynomials over GF(2) of degree < 32 (branch-free).
fn clmul(a: u64, b: u64) -> u64 {
    let mut r = 0;
    for i in 0..32 {
        r ^= (a << i) & ((b >> i) & 1).wrapping_neg();
    }
    r
}

/// `a * b mod poly` over GF(2), `poly` of degree `n` in 2..=32, `a` and `b` reduced.
fn mulmod(a: u64, b: u64, poly: u64, n: u32) -> u64 {
    let mut r = clmul(a, b);
    for i in (n..=2 * n - 2).rev() {
        r ^= (poly << (i - n)) & ((r >> i) & 1).wrapping_neg();
    }
    r
}

/// `base^e mod poly` over GF(2).
fn powmod(base: u64, mut e: u64, poly: u64, n: u32) -> u64 {
    let mut result = 1;
    let mut b = base;
    while e != 0 {
        if e & 1 == 1 {
            result = mulmod(result, b, poly, n);
        }
        b = mulmod(b, b, poly, n);
        e >>= 1;
    }
    result
}

/// Distinct prime factors of `m` by trial division (m < 2^32 here).
fn prime_factors(mut m: u64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut d = 2;
    while d * d <= m {
        if m.is_multiple_of(d) {
            out.push(d);
            while m.is_multiple_of(d) {
                m /= d;
            }
        }
        d += 1;
    }
    if m > 1 {
        out.push(m);
    }
    out
}

/// Whether `poly` (degree `n`, constant term 1) is primitive: `x` has order `2^n - 1`.
fn is_primitive(poly: u64, n: u32) -> bool {
    let period = (1u64 << n) - 1;
    if poly & 1 == 0 || powmod(2, period, poly, n) != 1 {
        return false;
    }
    prime_factors(period)
        .into_iter()
        .all(|q| powmod(2, period / q, poly, n) != 1)
}

/// A maximal-length Galois LFSR with random access to its output bits.
///
/// The state polynomial after one step is the previous one times `x^-1 mod p`, and
/// `x^-1 ≡ mask`, so the state after `k` steps is `seed * mask^k mod p`: computed from a
/// precomputed table of `mask^(d * 256^j)` in at most 4 multiplications, or read from a
/// one-period bit table for short registers.
#[derive(Clone)]
struct Lfsr {
    register: u32,
    taps: Vec<u32>,
    builtin: bool,
    mask: u64,
    poly: u64,
    seed: u64,
    period: u64,
    bits: Option<Arc<[u64]>>,
    jump: Arc<[[u64; 256]; 4]>,
}

impl Lfsr {
    /// Validates `register`, `taps` and `seed` of a `prbs`/`aprbs` stimulus.
    fn from_spec(
        kind: &'static str,
        register: u32,
        taps: Option<&[u32]>,
        seed: u64,
    ) -> Result<Self, StimulusError> {
        if !REGISTER_RANGE.contains(&register) {
            return Err(err(
                kind,
                "register",
                format!("must be in 2..=32 (LFSR length n, period 2^n - 1 clocks), got {register}"),
            ));
        }
        let builtin = MAXIMAL_TAPS[register as usize];
        let taps: Vec<u32> = match taps {
            None => builtin.to_vec(),
            Some(given) => {
                let mut sorted = given.to_vec();
                sorted.sort_unstable_by(|a, b| b.cmp(a));
                sorted.dedup();
                let hint = format!("leave `taps` out to use the built-in {builtin:?}");
                if sorted.len() != given.len() {
                    return Err(err(
                        kind,
                        "taps",
                        format!("{given:?} repeats a tap; {hint}"),
                    ));
                }
                if sorted.first() != Some(&register) {
                    return Err(err(
                        kind,
                        "taps",
                        format!(
                            "{given:?} must have the register length {register} as its highest \
                             tap, the others in 1..{register}; {hint}"
                        ),
                    ));
                }
                if sorted.contains(&0) {
                    return Err(err(
                        kind,
                        "taps",
                        format!("{given:?}: taps are in 1..={register} (0 is implied); {hint}"),
                    ));
                }
                let lfsr = Self::poly_of(&sorted);
                if !is_primitive(lfsr, register) {
                    return Err(err(
                        kind,
                        "taps",
                        format!(
                            "{given:?} is not a maximal-length tap set for register {register} \
                             (the polynomial is not primitive, so the period is shorter than \
                             2^{register} - 1); {hint}"
                        ),
                    ));
                }
                sorted
            }
        };
        let full = (1u64 << register) - 1;
        let state = seed & full;
        if state == 0 {
            return Err(err(
                kind,
                "seed",
                format!(
                    "{seed} has its low {register} bits all zero (the register would stay 0); \
                     use a seed in 1..={full}"
                ),
            ));
        }
        let is_builtin = taps.as_slice() == builtin;
        Ok(Self::new(
            register,
            taps,
            is_builtin,
            state,
            register <= TABLE_MAX_REGISTER,
        ))
    }

    /// Feedback polynomial `x^n + ... + 1` as a bit set, from taps.
    fn poly_of(taps: &[u32]) -> u64 {
        taps.iter().fold(1u64, |p, &t| p | (1u64 << t))
    }

    /// Builds the generator (with a one-period bit table if `table`); `taps` must be a valid
    /// maximal set and `seed` reduced and non-zero.
    fn new(register: u32, taps: Vec<u32>, builtin: bool, seed: u64, table: bool) -> Self {
        let mask = taps.iter().fold(0u64, |m, &t| m | (1u64 << (t - 1)));
        let poly = Self::poly_of(&taps);
        let period = (1u64 << register) - 1;
        let mut jump = [[0u64; 256]; 4];
        let mut base = mask;
        for row in &mut jump {
            row[0] = 1;
            for d in 1..256 {
                row[d] = mulmod(row[d - 1], base, poly, register);
            }
            base = mulmod(row[255], base, poly, register);
        }
        let bits = table.then(|| {
            let mut words = vec![0u64; period.div_ceil(64) as usize];
            let mut s = seed;
            for i in 0..period as usize {
                words[i / 64] |= (s & 1) << (i % 64);
                s = galois_step(s, mask);
            }
            Arc::from(words)
        });
        Self {
            register,
            taps,
            builtin,
            mask,
            poly,
            seed,
            period,
            bits,
            jump: Arc::new(jump),
        }
    }

    /// Register state after `k` clocks.
    fn state_at(&self, k: u64) -> u64 {
        let mut e = k % self.period;
        let mut acc = self.seed;
        for row in self.jump.iter() {
            let d = (e & 255) as usize;
            if d != 0 {
                acc = mulmod(acc, row[d], self.poly, self.register);
            }
            e >>= 8;
        }
        acc
    }

    /// Output bit of clock `k`.
    fn bit(&self, k: u64) -> bool {
        match &self.bits {
            Some(words) => {
                let i = k % self.period;
                words
                    .get((i / 64) as usize)
                    .is_some_and(|w| (w >> (i % 64)) & 1 == 1)
            }
            None => self.state_at(k) & 1 == 1,
        }
    }

    /// First clock of the run of equal bits that contains clock `k` (0 at the very start).
    fn run_start(&self, k: u64) -> u64 {
        // A maximal-length sequence has no run longer than `register` clocks.
        let lo = k.saturating_sub(u64::from(self.register));
        let len = k - lo;
        let window = match &self.bits {
            Some(_) => (0..=len).fold(0u64, |w, j| w | (u64::from(self.bit(lo + j)) << j)),
            None => {
                let mut s = self.state_at(lo);
                let mut w = 0u64;
                for j in 0..=len {
                    w |= (s & 1) << j;
                    s = galois_step(s, self.mask);
                }
                w
            }
        };
        let b = (window >> len) & 1;
        let mut c = k;
        while c > lo && (window >> (c - 1 - lo)) & 1 == b {
            c -= 1;
        }
        c
    }

    fn describe(&self) -> String {
        format!(
            "register {} (period {} clocks), taps {:?}{} (Galois), seed {}",
            self.register,
            self.period,
            self.taps,
            if self.builtin { " built-in" } else { "" },
            self.seed
        )
    }
}

/// Serde default of one.
fn one() -> u64 {
    1
}

// ---------------------------------------------------------------------------------------------
// CSV tables.
// ---------------------------------------------------------------------------------------------

use airmotor_sysid::data::csv::{Csv, CsvError};

struct Table {
    points: Vec<(f64, f64)>,
    column: usize,
    name: String,
}

/// Reads a CSV table (the project's one reader: quotes, BOM, CRLF, text columns; every row as
/// wide as the header); an error names the key at fault (`file` or `column`) and what is wrong.
fn load_table(
    file: &Path,
    base_dir: &Path,
    column: Option<&TableColumn>,
) -> Result<Table, (&'static str, String)> {
    let in_file = |m: String| ("file", m);
    let shown = file.display();
    let resolved = base_dir.join(file);
    let csv = Csv::open(&resolved).map_err(|e| {
        in_file(match e {
            CsvError::Io { source, .. } => {
                format!("cannot read '{shown}' ({}): {source}", resolved.display())
            }
            other => other.to_string(),
        })
    })?;
    let names = csv.names();
    if names.len() < 2 {
        return Err(in_file(format!(
            "{shown} line {}: the header has {} column ('{}'); a time column and at least one \
             value column are needed",
            csv.header_line(),
            names.len(),
            names.join("', '")
        )));
    }
    let index = resolve_column(names, column, &shown.to_string()).map_err(|m| ("column", m))?;
    let mut values = csv.read(&[0, index]).map_err(|e| in_file(e.to_string()))?;
    let v = values.pop().unwrap_or_default();
    let t = values.pop().unwrap_or_default();
    if t.is_empty() {
        return Err(in_file(format!(
            "'{shown}' has no data rows after the header"
        )));
    }
    if let Some(k) = (1..t.len()).find(|&k| t[k] < t[k - 1]) {
        let line = csv.line_of_row(k).unwrap_or(0);
        return Err(in_file(format!(
            "{shown} line {line}: time {} is less than the previous row's time {} (times must \
             be non-decreasing)",
            t[k],
            t[k - 1]
        )));
    }
    Ok(Table {
        points: t.into_iter().zip(v).collect(),
        column: index + 1,
        name: names[index].clone(),
    })
}

/// 0-based index of the value column named by the `column` key (default: the second).
fn resolve_column(
    names: &[String],
    column: Option<&TableColumn>,
    shown: &str,
) -> Result<usize, String> {
    let quoted_names = format!("'{}'", names.join("', '"));
    let range = format!("2..={}", names.len());
    match column {
        None => Ok(1),
        Some(TableColumn::Number(c)) => match usize::try_from(*c) {
            Ok(c) if (2..=names.len()).contains(&c) => Ok(c - 1),
            _ if *c == 1 => Err(format!(
                "1 is the time column of '{shown}'; value columns are {range} ({quoted_names})"
            )),
            _ => Err(format!(
                "{c} is not a value column of '{shown}', whose header has {} columns \
                 ({quoted_names}); use {range} or a header name",
                names.len()
            )),
        },
        Some(TableColumn::Name(want)) => {
            let want = want.trim();
            let found = names
                .iter()
                .position(|n| n == want)
                .or_else(|| names.iter().position(|n| n.eq_ignore_ascii_case(want)));
            match found {
                Some(0) => Err(format!(
                    "'{want}' is the time column of '{shown}'; pick a value column \
                     ({quoted_names})"
                )),
                Some(i) => Ok(i),
                None => Err(format!(
                    "'{want}' is not in the header of '{shown}' (columns: {quoted_names})"
                )),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    const STEP: f64 = 0.01;

    fn spec(src: &str) -> StimulusSpec {
        toml::from_str(src).unwrap_or_else(|e| panic!("{src}\n{e}"))
    }

    fn signal(src: &str) -> Signal {
        compile(&spec(src), Path::new("."), STEP).unwrap_or_else(|e| panic!("{src}\n{e}"))
    }

    fn compile_err(src: &str) -> StimulusError {
        match compile(&spec(src), Path::new("."), STEP) {
            Ok(s) => panic!("expected an error for {src}, got {}", s.describe()),
            Err(e) => e,
        }
    }

    /// Value at point n on the grid t = n * STEP.
    fn at(s: &Signal, n: u64) -> f64 {
        s.at(n, n as f64 * STEP)
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
    }

    struct TempDir(PathBuf);

    impl TempDir {
        fn new() -> Self {
            static COUNTER: AtomicU64 = AtomicU64::new(0);
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let dir = std::env::temp_dir()
                .join(format!("airmotor-stimulus-test-{}-{n}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            Self(dir)
        }

        fn write(&self, name: &str, content: &str) {
            std::fs::write(self.0.join(name), content).unwrap();
        }

        fn compile(&self, src: &str) -> Result<Signal, StimulusError> {
            compile(&spec(src), &self.0, STEP)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// Reference Galois LFSR stepped one clock at a time.
    fn reference_bits(register: u32, seed: u64, count: usize) -> Vec<bool> {
        let taps = MAXIMAL_TAPS[register as usize];
        let mask = taps.iter().fold(0u64, |m, &t| m | (1 << (t - 1)));
        let mut s = seed;
        (0..count)
            .map(|_| {
                let b = s & 1 == 1;
                s = galois_step(s, mask);
                b
            })
            .collect()
    }

    fn prbs(register: u32, clock: u64, seed: u64) -> Signal {
        signal(&format!(
            "kind = 'prbs'\nlevels = [0, 1]\nregister = {register}\nclock = {clock}\nseed = {seed}"
        ))
    }

    // ----- simple kinds -----

    #[test]
    fn constant_is_constant() {
        let s = signal("kind = 'constant'\nvalue = 900");
        assert_eq!(at(&s, 0), 900.0);
        assert_eq!(s.at(123_456, 1e6), 900.0);
        assert_eq!(s.describe(), "constant 900");
    }

    #[test]
    fn step_switches_on_the_grid() {
        let s = signal("kind = 'step'\ninitial = 900\nfinal = 1200\ntime = 0.3");
        // 30 * 0.01 is 0.30000000000000004 and 0.1 * 3 rounds differently: both must switch.
        assert_eq!(at(&s, 29), 900.0);
        assert_eq!(at(&s, 30), 1200.0);
        let s = compile(
            &spec("kind = 'step'\ninitial = 1\nfinal = 2\ntime = 0.3"),
            Path::new("."),
            0.1,
        )
        .unwrap();
        assert_eq!(s.at(2, 0.2), 1.0);
        assert_eq!(s.at(3, 0.1 * 3.0), 2.0);
        assert_eq!(s.at(3, 0.299_999_999_999_9), 2.0);
        assert_eq!(s.at(100, 10.0), 2.0);
        assert_eq!(s.describe(), "step 1 -> 2 at 0.3 s");
    }

    #[test]
    fn ramp_segments_up_and_down() {
        let s = signal("kind = 'ramp'\nsegments = [[1, 700], [11, 1300], [21, 700]]");
        assert_eq!(s.at(0, 0.0), 700.0);
        assert!(close(s.at(0, 6.0), 1000.0));
        assert!(close(s.at(0, 11.0), 1300.0));
        assert!(close(s.at(0, 16.0), 1000.0));
        assert_eq!(s.at(0, 21.0), 700.0);
        assert_eq!(s.at(0, 99.0), 700.0);
        assert_eq!(s.at(0, -5.0), 700.0);
    }

    #[test]
    fn ramp_duplicate_time_is_a_step() {
        let s = signal("kind = 'ramp'\npoints = [[0, 0], [1, 10], [1, 20], [2, 30]]");
        assert!(close(s.at(0, 0.5), 5.0));
        assert_eq!(s.at(0, 1.0), 20.0);
        assert!(close(s.at(0, 1.5), 25.0));
    }

    #[test]
    fn ramp_convenient_form() {
        let s = signal("kind = 'ramp'\nfrom = 700\nto = 1300\nrate = 10\nstart = 5\nback = true");
        let expect = [
            (0.0, 700.0),
            (5.0, 700.0),
            (35.0, 1000.0),
            (65.0, 1300.0),
            (95.0, 1000.0),
            (125.0, 700.0),
            (500.0, 700.0),
        ];
        for (t, v) in expect {
            assert!(close(s.at(0, t), v), "t = {t}: {} != {v}", s.at(0, t));
        }
        assert_eq!(
            s.describe(),
            "ramp 700 -> 1300 -> 700 at 10/s from 5 s (ends 125 s)"
        );
        // Down-going, no way back, start defaults to 0.
        let s = signal("kind = 'ramp'\nfrom = 1300\nto = 700\nrate = 100");
        assert!(close(s.at(0, 3.0), 1000.0));
        assert_eq!(s.at(0, 60.0), 700.0);
    }

    #[test]
    fn ramp_errors_name_the_key() {
        let e = compile_err("kind = 'ramp'\nsegments = [[0, 1]]\nrate = 3");
        assert_eq!(e.key, "segments");
        assert!(e.message.contains("not both"), "{e}");
        let e = compile_err("kind = 'ramp'");
        assert_eq!(e.key, "segments");
        let e = compile_err("kind = 'ramp'\nfrom = 1\nto = 2");
        assert_eq!(e.key, "rate");
        assert!(e.message.starts_with("missing"), "{e}");
        let e = compile_err("kind = 'ramp'\nfrom = 1\nto = 2\nrate = 0");
        assert_eq!(e.key, "rate");
        let e = compile_err("kind = 'ramp'\nsegments = [[0, 1], [2, 3], [1, 4]]");
        assert_eq!(e.key, "segments[2]");
        assert!(e.message.contains("non-decreasing"), "{e}");
        let e = compile_err("kind = 'ramp'\nsegments = []");
        assert_eq!(e.key, "segments");
    }

    #[test]
    fn staircase_levels_and_boundaries() {
        let s = compile(
            &spec("kind = 'staircase'\nlevels = [1, 2, 3]\nduration = 0.5\nstart = 1"),
            Path::new("."),
            0.1,
        )
        .unwrap();
        let t = |n: u64| n as f64 * 0.1;
        assert_eq!(s.at(0, t(0)), 1.0);
        assert_eq!(s.at(14, t(14)), 1.0);
        assert_eq!(s.at(15, t(15)), 2.0);
        assert_eq!(s.at(19, t(19)), 2.0);
        assert_eq!(s.at(20, t(20)), 3.0);
        assert_eq!(s.at(1000, t(1000)), 3.0);
        assert_eq!(
            s.describe(),
            "staircase 3 levels [1, 2, 3], 0.5 s each from 1 s (ends 2.5 s)"
        );
        let e = compile_err("kind = 'staircase'\nlevels = []\nduration = 1");
        assert_eq!(e.key, "levels");
        let e = compile_err("kind = 'staircase'\nlevels = [1]\nduration = -1");
        assert_eq!(e.key, "duration");
    }

    #[test]
    fn sine_values() {
        let s = signal("kind = 'sine'\namplitude = 2\nfrequency = 1\noffset = 1");
        assert!(close(s.at(0, 0.0), 1.0));
        assert!(close(s.at(0, 0.25), 3.0));
        assert!(close(s.at(0, 0.75), -1.0));
        let s = signal("kind = 'sine'\namplitude = 1\nfrequency = 0.5\nphase = 1.5707963267948966");
        assert!(close(s.at(0, 0.0), 1.0));
        assert!(close(s.at(0, 2.0), 1.0));
        assert_eq!(
            compile_err("kind = 'sine'\namplitude = 1\nfrequency = -1").key,
            "frequency"
        );
    }

    #[test]
    fn chirp_follows_the_phase_law_and_continues_at_f1() {
        let s = signal(
            "kind = 'chirp'\namplitude = 3\nf0 = 0.5\nf1 = 4.5\nduration = 10\noffset = 1\nstart = 2",
        );
        let phase = |tau: f64| std::f64::consts::TAU * (0.5 * tau + 4.0 * tau * tau / 20.0);
        assert_eq!(s.at(0, 1.0), 1.0);
        assert_eq!(s.at(0, 2.0), 1.0);
        for tau in [0.1, 0.77, 3.3, 5.0, 9.99, 10.0] {
            let want = 1.0 + 3.0 * phase(tau).sin();
            assert!(close(s.at(0, 2.0 + tau), want), "tau = {tau}");
        }
        // After the sweep: frequency f1, phase continuous.
        for dt in [0.0, 0.01, 0.3, 7.0] {
            let want = 1.0 + 3.0 * (phase(10.0) + std::f64::consts::TAU * 4.5 * dt).sin();
            assert!((s.at(0, 12.0 + dt) - want).abs() < 1e-9, "dt = {dt}");
        }
        assert_eq!(
            compile_err("kind = 'chirp'\namplitude = 1\nf0 = 0\nf1 = 1\nduration = 0").key,
            "duration"
        );
        assert_eq!(
            compile_err("kind = 'chirp'\namplitude = 1\nf0 = -1\nf1 = 1\nduration = 1").key,
            "f0"
        );
    }

    // ----- LFSR -----

    #[test]
    fn tap_table_is_primitive_for_every_register_length() {
        for n in REGISTER_RANGE {
            let taps = MAXIMAL_TAPS[n as usize];
            assert_eq!(taps[0], n, "table entry {n}");
            assert!(
                is_primitive(Lfsr::poly_of(taps), n),
                "taps {taps:?} for n = {n}"
            );
        }
        // Known non-primitive ones are rejected: x^4 + x^2 + 1 = (x^2 + x + 1)^2,
        // x^6 + x^3 + 1 (irreducible, order 9).
        assert!(!is_primitive(0b10101, 4));
        assert!(!is_primitive(0b1001001, 6));
    }

    #[test]
    fn prbs_period_is_exactly_2n_minus_1() {
        for n in 2..=20u32 {
            let taps = MAXIMAL_TAPS[n as usize];
            let mask = taps.iter().fold(0u64, |m, &t| m | (1 << (t - 1)));
            let seed = 1u64;
            let mut s = galois_step(seed, mask);
            let mut steps = 1u64;
            while s != seed {
                assert_ne!(s, 0, "n = {n}: register reached 0");
                s = galois_step(s, mask);
                steps += 1;
            }
            assert_eq!(steps, (1u64 << n) - 1, "n = {n}");
        }
    }

    #[test]
    fn prbs_balance_over_one_period() {
        for n in [2u32, 3, 5, 7, 10, 12, 16] {
            let s = prbs(n, 1, 1);
            let period = (1u64 << n) - 1;
            let ones = (0..period).filter(|&k| at(&s, k) == 1.0).count() as u64;
            assert_eq!(ones, 1 << (n - 1), "n = {n}");
            assert_eq!(period - ones, (1 << (n - 1)) - 1, "n = {n}");
            // And it repeats with that period.
            for k in 0..200 {
                assert_eq!(at(&s, k), at(&s, k + period), "n = {n}, k = {k}");
            }
        }
    }

    #[test]
    fn prbs_matches_a_stepped_register_short_and_long() {
        for n in [4u32, 10, 20, 21, 24, 25, 31, 32] {
            let seed = 0x5A5A_5A5Bu64 & ((1 << n) - 1);
            let s = prbs(n, 1, seed);
            let reference = reference_bits(n, seed, 5000);
            for (k, &b) in reference.iter().enumerate() {
                assert_eq!(at(&s, k as u64), f64::from(u8::from(b)), "n = {n}, k = {k}");
            }
        }
    }

    #[test]
    fn jump_ahead_agrees_with_stepping_far_out() {
        for n in REGISTER_RANGE {
            let taps = MAXIMAL_TAPS[n as usize].to_vec();
            let lfsr = Lfsr::new(n, taps, true, 1, false);
            assert_eq!(lfsr.state_at(0), 1);
            assert_eq!(lfsr.state_at(lfsr.period), 1, "n = {n}");
            let mut s = lfsr.seed;
            for k in 0..300 {
                assert_eq!(lfsr.state_at(k), s, "n = {n}, k = {k}");
                s = galois_step(s, lfsr.mask);
            }
            for k in [12_345u64, 987_654_321, lfsr.period - 1, 3 * lfsr.period + 7] {
                let here = lfsr.state_at(k);
                assert_eq!(
                    galois_step(here, lfsr.mask),
                    lfsr.state_at(k + 1),
                    "n = {n}, k = {k}"
                );
            }
        }
    }

    #[test]
    fn prbs_clock_stretching() {
        let fast = prbs(7, 1, 1);
        let slow = prbs(7, 5, 1);
        for k in 0..400u64 {
            for j in 0..5 {
                assert_eq!(at(&slow, 5 * k + j), at(&fast, k));
            }
        }
    }

    #[test]
    fn prbs_seed_shifts_the_phase() {
        let period = 127usize;
        let a: Vec<f64> = (0..period as u64).map(|k| at(&prbs(7, 1, 1), k)).collect();
        let b: Vec<f64> = (0..period as u64).map(|k| at(&prbs(7, 1, 77), k)).collect();
        assert_ne!(a, b);
        let shift = (0..period)
            .find(|&d| (0..period).all(|i| b[i] == a[(i + d) % period]))
            .expect("seed 77 gives a shifted copy of seed 1");
        assert_ne!(shift, 0);
    }

    #[test]
    fn prbs_is_deterministic_and_random_access() {
        let a = prbs(27, 3, 12_345);
        let b = prbs(27, 3, 12_345);
        let forward: Vec<f64> = (0..3000).map(|n| at(&a, n)).collect();
        let backward: Vec<f64> = (0..3000).rev().map(|n| at(&b, n)).collect();
        assert!(forward.iter().eq(backward.iter().rev()));
        assert!(forward.contains(&0.0) && forward.contains(&1.0));
    }

    #[test]
    fn prbs_levels_start_and_describe() {
        let s = signal(
            "kind = 'prbs'\nlevels = [850.0, 900.0]\nregister = 10\nclock = 5\nseed = 1\nstart = 0.105",
        );
        let base = signal("kind = 'prbs'\nlevels = [850, 900]\nregister = 10\nclock = 5\nseed = 1");
        // 0.105 s is between points 10 and 11: the sequence starts at point 11.
        for n in 0..=10 {
            assert_eq!(at(&s, n), 850.0, "n = {n}");
        }
        for n in 11..2000 {
            assert_eq!(at(&s, n), at(&base, n - 11), "n = {n}");
        }
        assert_eq!(at(&base, 0), 900.0, "seed 1: clock 0 outputs bit 1");
        assert_eq!(
            base.describe(),
            "prbs levels [850, 900], register 10 (period 1023 clocks), taps [10, 7] built-in \
             (Galois), seed 1, clock 5 samples (period 5115 samples = 51.15 s)"
        );
    }

    #[test]
    fn prbs_custom_taps() {
        // x^10 + x^3 + 1 is the reciprocal of the built-in x^10 + x^7 + 1: also maximal.
        let s = signal(
            "kind = 'prbs'\nlevels = [0, 1]\nregister = 10\nclock = 1\nseed = 1\ntaps = [3, 10]",
        );
        let ones = (0..1023).filter(|&k| at(&s, k) == 1.0).count();
        assert_eq!(ones, 512);
        assert!(
            s.describe().contains("taps [10, 3] (Galois)"),
            "{}",
            s.describe()
        );
        let bad = |taps: &str| {
            compile_err(&format!(
                "kind = 'prbs'\nlevels = [0, 1]\nregister = 10\nclock = 1\nseed = 1\ntaps = {taps}"
            ))
        };
        let e = bad("[10, 5]");
        assert_eq!(e.key, "taps");
        assert!(e.message.contains("not primitive"), "{e}");
        assert!(e.message.contains("[10, 7]"), "{e}");
        assert!(bad("[9, 5]").message.contains("highest"));
        assert!(bad("[11, 9]").message.contains("highest"));
        assert!(bad("[10, 7, 7]").message.contains("repeats"));
        assert_eq!(bad("[10, 0]").key, "taps");
    }

    #[test]
    fn prbs_parameter_errors() {
        let with = |register: &str, clock: &str, seed: &str, levels: &str| {
            compile_err(&format!(
                "kind = 'prbs'\nlevels = {levels}\nregister = {register}\nclock = {clock}\nseed = {seed}"
            ))
        };
        let e = with("1", "1", "1", "[0, 1]");
        assert_eq!(e.key, "register");
        assert!(e.message.contains("2..=32"), "{e}");
        assert_eq!(with("33", "1", "1", "[0, 1]").key, "register");
        assert_eq!(with("10", "0", "1", "[0, 1]").key, "clock");
        let e = with("10", "1", "0", "[0, 1]");
        assert_eq!(e.key, "seed");
        assert!(e.message.contains("1..=1023"), "{e}");
        assert_eq!(with("10", "1", "1024", "[0, 1]").key, "seed");
        let e = with("10", "1", "1", "[1, 2, 3]");
        assert_eq!(e.key, "levels");
        assert!(e.message.contains("exactly 2"), "{e}");
        assert_eq!(
            e.to_string(),
            "stimulus kind `prbs`, key `levels`: needs exactly 2 values [level for bit 0, \
             level for bit 1], got 3"
        );
        // Seeds above the register are masked.
        let a = prbs(10, 1, 1025);
        let b = prbs(10, 1, 1);
        assert!((0..2000).all(|n| at(&a, n) == at(&b, n)));
    }

    #[test]
    fn prbs_850_900_is_persistently_exciting() {
        let s =
            signal("kind = 'prbs'\nlevels = [850.0, 900.0]\nregister = 10\nclock = 1\nseed = 1");
        let period = 1023usize;
        let u: Vec<f64> = (0..period as u64)
            .map(|n| (at(&s, n) - 875.0) / 25.0)
            .collect();
        assert!(u.iter().all(|&x| x == 1.0 || x == -1.0));
        // Cyclic autocorrelation over one period: 1 at lag 0, exactly -1/(2^n - 1) elsewhere.
        for lag in 0..period {
            let r: f64 = (0..period)
                .map(|i| u[i] * u[(i + lag) % period])
                .sum::<f64>()
                / period as f64;
            let want = if lag == 0 { 1.0 } else { -1.0 / period as f64 };
            assert!((r - want).abs() < 1e-12, "lag {lag}: {r}");
        }
        // Over the 1000-sample experiment: small sample autocorrelation off lag 0, and the
        // covariance matrix of order 20 is well conditioned (Cholesky pivots bounded away from 0).
        let x = &u[..1000];
        let mean = x.iter().sum::<f64>() / 1000.0;
        let r = |lag: usize| {
            (0..1000 - lag)
                .map(|i| (x[i] - mean) * (x[i + lag] - mean))
                .sum::<f64>()
                / 1000.0
        };
        let r0 = r(0);
        for lag in 1..=50 {
            assert!((r(lag) / r0).abs() < 0.1, "lag {lag}: {}", r(lag) / r0);
        }
        let order: usize = 20;
        let mut a: Vec<Vec<f64>> = (0..order)
            .map(|i| (0..order).map(|j| r(i.abs_diff(j)) / r0).collect())
            .collect();
        // Gaussian elimination of the symmetric matrix: all pivots > 0 means positive definite.
        for k in 0..order {
            let pivot_row = a[k].clone();
            assert!(pivot_row[k] > 0.5, "pivot {k}: {}", pivot_row[k]);
            for row in a.iter_mut().skip(k + 1) {
                let f = row[k] / pivot_row[k];
                for (x, p) in row.iter_mut().zip(&pivot_row).skip(k) {
                    *x -= f * p;
                }
            }
        }
    }

    // ----- APRBS -----

    fn aprbs(extra: &str) -> Signal {
        signal(&format!(
            "kind = 'aprbs'\nmin = 750\nmax = 1300\nregister = 9\nclock = 4\nseed = 42\n{extra}"
        ))
    }

    #[test]
    fn aprbs_amplitudes_in_range_switching_with_the_prbs() {
        let s = aprbs("");
        let binary = signal("kind = 'prbs'\nlevels = [0, 1]\nregister = 9\nclock = 4\nseed = 42");
        let values: Vec<f64> = (0..20_000).map(|n| at(&s, n)).collect();
        assert!(values.iter().all(|v| (750.0..1300.0).contains(v)));
        let mut distinct = values.clone();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        assert!(
            distinct.len() > 1000,
            "{} distinct amplitudes",
            distinct.len()
        );
        let mean = distinct.iter().sum::<f64>() / distinct.len() as f64;
        assert!((mean - 1025.0).abs() < 20.0, "mean {mean}");
        for n in 1..20_000u64 {
            let prbs_changes = at(&binary, n) != at(&binary, n - 1);
            let aprbs_changes = values[n as usize] != values[n as usize - 1];
            assert_eq!(prbs_changes, aprbs_changes, "n = {n}");
        }
    }

    #[test]
    fn noise_is_white_gaussian_held_per_clock_and_reproducible() {
        let s = signal("kind = 'noise'\nsigma = 0.5\nmean = 2\nseed = 9");
        let n = 40_000u64;
        let v: Vec<f64> = (0..n).map(|k| at(&s, k)).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            (mean - 2.0).abs() < 0.01 && (var.sqrt() - 0.5).abs() < 0.01,
            "{mean} {var}"
        );
        // White: the lag-1 correlation is within the 99.9 % band of zero.
        let r1 = v
            .windows(2)
            .map(|w| (w[0] - mean) * (w[1] - mean))
            .sum::<f64>()
            / (n as f64 * var);
        assert!(r1.abs() < 3.3 / (n as f64).sqrt(), "lag-1 correlation {r1}");
        // Random access: the same value whatever the order it is asked for.
        let again = signal("kind = 'noise'\nsigma = 0.5\nmean = 2\nseed = 9");
        assert!((0..n).rev().all(|k| at(&again, k) == v[k as usize]));
        let held = signal("kind = 'noise'\nsigma = 1\nseed = 9\nclock = 3\nstart = 1.0");
        assert_eq!(at(&held, 0), 0.0, "the mean before the start");
        let first = at(&held, 100);
        assert_eq!(at(&held, 101), first);
        assert_eq!(at(&held, 102), first);
        assert_ne!(at(&held, 103), first);
        let e = compile_err("kind = 'noise'\nsigma = -1\nseed = 1");
        assert!(e.to_string().contains("sigma"), "{e}");
    }

    #[test]
    fn aprbs_is_reproducible_and_seeded() {
        let (first, second) = (aprbs(""), aprbs(""));
        let a: Vec<f64> = (0..5000).map(|n| at(&first, n)).collect();
        let b: Vec<f64> = (0..5000).rev().map(|n| at(&second, n)).collect();
        assert!(a.iter().eq(b.iter().rev()));
        let other =
            signal("kind = 'aprbs'\nmin = 750\nmax = 1300\nregister = 9\nclock = 4\nseed = 43");
        let c: Vec<f64> = (0..5000).map(|n| at(&other, n)).collect();
        assert_ne!(a, c);
    }

    #[test]
    fn aprbs_hold_limits_segment_length() {
        let s = aprbs("hold = 2");
        let mut run = 1;
        for n in 1..20_000u64 {
            if at(&s, n) == at(&s, n - 1) {
                run += 1;
                assert!(
                    run <= 8,
                    "n = {n}: held for {run} samples (hold 2 clocks of 4)"
                );
            } else {
                run = 1;
            }
        }
        assert_eq!(
            compile_err(
                "kind = 'aprbs'\nmin = 0\nmax = 1\nregister = 9\nclock = 4\nseed = 42\nhold = 0"
            )
            .key,
            "hold"
        );
    }

    #[test]
    fn aprbs_long_register_and_start() {
        let s = signal(
            "kind = 'aprbs'\nmin = -1\nmax = 1\nregister = 28\nclock = 1\nseed = 99\nstart = 0.5",
        );
        assert_eq!(at(&s, 0), -1.0);
        assert_eq!(at(&s, 49), -1.0);
        let reference = reference_bits(28, 99, 3000);
        for n in 51..3050u64 {
            let k = (n - 50) as usize;
            let changes = reference[k] != reference[k - 1];
            assert_eq!(at(&s, n) != at(&s, n - 1), changes, "n = {n}");
            assert!((-1.0..1.0).contains(&at(&s, n)));
        }
        let e = compile_err("kind = 'aprbs'\nmin = 2\nmax = 1\nregister = 9\nclock = 1\nseed = 1");
        assert_eq!(e.key, "max");
    }

    // ----- tables -----

    #[test]
    fn table_linear_hold_and_steps() {
        let dir = TempDir::new();
        dir.write(
            "valve.csv",
            "time,valve,other\n0,800,1\n1,900,2\n1,1000,3\n3,1200,4\n",
        );
        let s = dir.compile("kind = 'table'\nfile = 'valve.csv'").unwrap();
        assert_eq!(s.at(0, -1.0), 800.0);
        assert!(close(s.at(0, 0.5), 850.0));
        assert_eq!(s.at(0, 1.0), 1000.0);
        assert!(close(s.at(0, 2.0), 1100.0));
        assert_eq!(s.at(0, 10.0), 1200.0);
        assert_eq!(
            s.describe(),
            "table valve.csv column 2 'valve': 4 rows, t 0..3 s, linear"
        );
        let s = dir
            .compile("kind = 'table'\nfile = 'valve.csv'\ninterpolation = 'hold'")
            .unwrap();
        assert_eq!(s.at(0, 0.99), 800.0);
        assert_eq!(s.at(0, 1.0), 1000.0);
        assert_eq!(s.at(0, 2.9), 1000.0);
        assert_eq!(s.at(0, 3.0), 1200.0);
        let s = dir
            .compile("kind = 'table'\nfile = 'valve.csv'\ncolumn = 'OTHER'")
            .unwrap();
        assert!(close(s.at(0, 2.0), 3.5));
        let s = dir
            .compile("kind = 'table'\nfile = 'valve.csv'\ncolumn = 3")
            .unwrap();
        assert!(close(s.at(0, 0.5), 1.5));
    }

    #[test]
    fn table_crlf_quotes_whitespace_bom_blank_lines() {
        let dir = TempDir::new();
        dir.write(
            "q.csv",
            "\u{feff}\"time [s]\" , \"valve, counts\",\"say \"\"hi\"\"\"\r\n\r\n 0 , 1 ,x\r\n\"2\",  3,y\r\n",
        );
        let s = dir
            .compile("kind = 'table'\nfile = 'q.csv'\ncolumn = 'valve, counts'")
            .unwrap();
        assert!(close(s.at(0, 1.0), 2.0));
        assert_eq!(s.at(0, 5.0), 3.0);
        let e = dir
            .compile("kind = 'table'\nfile = 'q.csv'\ncolumn = 'nope'")
            .unwrap_err();
        assert_eq!(e.key, "column");
        assert!(
            e.message
                .contains("'time [s]', 'valve, counts', 'say \"hi\"'"),
            "{e}"
        );
    }

    #[test]
    fn table_errors_name_file_and_line() {
        let dir = TempDir::new();
        let check = |content: &str, extra: &str, key: &str, want: &str| {
            dir.write("bad.csv", content);
            let e = dir
                .compile(&format!("kind = 'table'\nfile = 'bad.csv'\n{extra}"))
                .unwrap_err();
            assert_eq!(e.key, key, "{e}");
            assert!(e.message.contains(want), "{e}\nwanted: {want}");
        };
        check(
            "t,v\n0,1\n1,2\n2,3\n3,4\n4,5\n5,abc\n",
            "",
            "file",
            "bad.csv: line 7: column 2 (`v`): `abc` is not a number",
        );
        check(
            "t,v\n0,1\n\n1x,2\n",
            "",
            "file",
            "line 4: column 1 (`t`): `1x` is not a number",
        );
        check(
            "t,v\n0,1\n2,2\n1,3\n",
            "",
            "file",
            "line 4: time 1 is less than",
        );
        check(
            "t,v\n0,1\n1\n",
            "",
            "file",
            "line 3: 1 field, the header has 2",
        );
        check(
            "t,v\n0,\n",
            "",
            "file",
            "line 2: column 2 (`v`): an empty cell where a number is needed",
        );
        check(
            "t,v,note\n0,1,a\n1,2\n",
            "",
            "file",
            "line 3: 2 fields, the header has 3",
        );
        check(
            "t,v,note\n0,1,a\n1,2,b,c\n",
            "",
            "file",
            "line 3: 4 fields, the header has 3",
        );
        check("t,v\n0,inf\n", "", "file", "`inf` is not a finite number");
        check(
            "t,v\n0,\"1\n",
            "",
            "file",
            "line 2: a field opened with `\"` is not closed",
        );
        check("t,v\n\n", "", "file", "no data rows");
        check("\n \n", "", "file", "the file is empty");
        check("time\n0\n", "", "file", "line 1: the header has 1 column");
        check("t,v\n0,1\n", "column = 1", "column", "time column");
        check("t,v\n0,1\n", "column = 3", "column", "use 2..=2");
        check("t,v\n0,1\n", "column = 't'", "column", "time column");
        let e = dir
            .compile("kind = 'table'\nfile = 'missing.csv'")
            .unwrap_err();
        assert_eq!(e.key, "file");
        assert!(e.message.starts_with("cannot read 'missing.csv'"), "{e}");
    }

    // ----- TOML form -----

    #[test]
    fn toml_examples_of_every_kind_parse() {
        #[derive(Deserialize)]
        struct Scenario {
            stimulus: Vec<Entry>,
        }
        #[derive(Deserialize)]
        struct Entry {
            input: String,
            #[serde(flatten)]
            spec: StimulusSpec,
        }
        let src = r#"
[[stimulus]]
input = "plant.load_torque"
kind = "constant"
value = 0.0

[[stimulus]]
input = "plant.valve_command"
kind = "step"
initial = 900.0
final = 1200.0
time = 2.0

[[stimulus]]
input = "plant.valve_command"
kind = "ramp"
segments = [[0.0, 700.0], [60.0, 1300.0], [120.0, 700.0]]

[[stimulus]]
input = "plant.valve_command"
kind = "ramp"
from = 700.0
to = 1300.0
rate = 5.0
start = 1.0
back = true

[[stimulus]]
input = "plant.valve_command"
kind = "staircase"
levels = [750, 800, 850, 900, 1000, 1100, 1200, 1300]
duration = 5.0
start = 0.0

[[stimulus]]
input = "controller.setpoint"
kind = "sine"
amplitude = 50.0
frequency = 0.2
offset = 450.0
phase = 0.0

[[stimulus]]
input = "plant.valve_command"
kind = "chirp"
amplitude = 50.0
f0 = 0.05
f1 = 5.0
duration = 60.0
offset = 1000.0

[[stimulus]]
input = "plant.valve_command"
kind = "prbs"
levels = [850.0, 900.0]
register = 10
clock = 5
seed = 1
start = 0.0

[[stimulus]]
input = "plant.valve_command"
kind = "aprbs"
min = 750.0
max = 1300.0
register = 9
clock = 20
seed = 7
hold = 4
"#;
        let scenario: Scenario = toml::from_str(src).unwrap();
        let kinds: Vec<&str> = scenario.stimulus.iter().map(|e| e.spec.kind()).collect();
        assert_eq!(
            kinds,
            [
                "constant",
                "step",
                "ramp",
                "ramp",
                "staircase",
                "sine",
                "chirp",
                "prbs",
                "aprbs"
            ]
        );
        assert_eq!(scenario.stimulus[1].input, "plant.valve_command");
        for e in &scenario.stimulus {
            let s = compile(&e.spec, Path::new("."), STEP).unwrap();
            assert!(at(&s, 123).is_finite(), "{}", s.describe());
        }
        // A table, with its CSV beside the scenario.
        let dir = TempDir::new();
        dir.write(
            "speed_profile.csv",
            "time,setpoint\n0,0\n10,390\n20,540\n30,680\n",
        );
        let table: Scenario = toml::from_str(
            r#"
[[stimulus]]
input = "controller.setpoint"
kind = "table"
file = "speed_profile.csv"
interpolation = "hold"
column = "setpoint"
"#,
        )
        .unwrap();
        let s = compile(&table.stimulus[0].spec, &dir.0, STEP).unwrap();
        assert_eq!(s.at(0, 15.0), 390.0);
        // Unknown keys are rejected, also next to a flattened `input`.
        let bad = toml::from_str::<Scenario>(
            "[[stimulus]]\ninput = 'a.b'\nkind = 'constant'\nvalue = 1\nvalu = 2",
        );
        let msg = bad.err().expect("unknown key rejected").to_string();
        assert!(msg.contains("valu"), "{msg}");
    }

    #[test]
    fn toml_errors_from_serde() {
        let e = toml::from_str::<StimulusSpec>(
            "kind = 'prbs'\nlevels = [0, 1]\nregister = 10\nclock = 1\nseed = 1\nclok = 2",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("unknown field `clok`"), "{e}");
        let e = toml::from_str::<StimulusSpec>("kind = 'square'\nvalue = 1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("square"), "{e}");
        let e = toml::from_str::<StimulusSpec>(
            "kind = 'prbs'\nlevels = [0, 1]\nregister = 10\nclock = 1",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("seed"), "{e}");
        let e = toml::from_str::<StimulusSpec>(
            "kind = 'table'\nfile = 'a.csv'\ninterpolation = 'cubic'",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("cubic"), "{e}");
    }

    #[test]
    fn deserializes_from_a_toml_value_table_too() {
        let mut table: toml::Table = toml::from_str(
            "input = 'plant.valve_command'\nkind = 'prbs'\nlevels = [850, 900]\nregister = 10\n\
             clock = 5\nseed = 1",
        )
        .unwrap();
        table.remove("input");
        let spec = StimulusSpec::deserialize(toml::Value::Table(table)).unwrap();
        assert_eq!(at(&compile(&spec, Path::new("."), STEP).unwrap(), 0), 900.0);
        let mut table = toml::Table::new();
        table.insert("kind".into(), "table".into());
        table.insert("file".into(), "a.csv".into());
        table.insert("column".into(), 3.into());
        let spec = StimulusSpec::deserialize(toml::Value::Table(table)).unwrap();
        assert!(matches!(
            spec,
            StimulusSpec::Table {
                column: Some(TableColumn::Number(3)),
                ..
            }
        ));
    }

    #[test]
    fn bad_communication_step_is_an_error() {
        let e = compile(&spec("kind = 'constant'\nvalue = 1"), Path::new("."), 0.0).unwrap_err();
        assert_eq!(e.key, "step");
        let e = compile(&spec("kind = 'constant'\nvalue = nan"), Path::new("."), 0.1).unwrap_err();
        assert_eq!(e.key, "value");
    }

    #[test]
    fn signal_is_send_sync_and_clone_is_cheap() {
        fn assert_send_sync<T: Send + Sync + Clone>() {}
        assert_send_sync::<Signal>();
        let s = prbs(20, 1, 3);
        let c = s.clone();
        assert_eq!(at(&c, 777), at(&s, 777));
        assert!(format!("{s:?}").len() < 300);
    }
}
