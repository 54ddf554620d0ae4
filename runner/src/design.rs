//! `airmotor design`: the glue between saved models, a targets file and the design crate
//! ([`airmotor_design`]): models read from `identify --save-models` JSON and put in the
//! controller's units, the static map read from characterisation data or a NARX model run to
//! steady state, the design, and its result as a SpeedController parameter file (every
//! parameter, checked by the controller itself) plus a report (JSON and text).
//!
//! [`request_from_targets`] turns a targets file into a [`Request`] (files read here);
//! [`design_controller`] takes a request and returns the parameters and the report as data,
//! which is what a scenario's design stage calls.

use airmotor_design::controller::{
    AntiWindup, Design, DesignError, LowRequest, RegionRequest, Request, ScheduleRequest, pole_text,
};
use airmotor_design::low::PiGains;
use airmotor_design::placement::{Plant, RstTargets, TMode};
use airmotor_design::poly::Poly;
use airmotor_design::robust::Robustness;
use airmotor_design::targets::{Dominant, PoleTargets};
use airmotor_fmu::control::controller::ControllerParams;
use airmotor_fmu::control::feedforward::FF_MAX;
use airmotor_fmu::control::rst::MAX_DEGREE;
use airmotor_fmu::params::ParamSet;
use airmotor_sysid::data::Dataset;
use airmotor_sysid::data::csv::Csv;
use airmotor_sysid::model::{Identified, LinearModel};
use airmotor_sysid::predict::{Mode, Predictor};
use model_description::ScalarType;
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The model the parameter file is for.
pub const CONTROLLER_MODEL: &str = "SpeedController";

/// Why a design could not be made: one line naming the file and what would be right.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct DesignCliError(pub String);

/// The unit of a model's output (and of a static map's speed column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum OutputUnits {
    /// ADC counts: `speed = (adc - adc_offset) / adc_per_rpm`.
    #[default]
    Adc,
    /// rev/min.
    Rpm,
}

/// A region's section of the targets file (`[medium]`, `[high]`, `[low]`): the model, the
/// dominant pair (or rise time and overshoot), and what only the RST regions (auxiliary
/// poles, `t`, `observer`) or only the low region (PI gains, anti-windup) take.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegionTargets {
    /// The model file (relative to the targets file).
    pub model: Option<String>,
    /// The model's sample period, s (default: the file's `sample_period`).
    pub sample_period: Option<f64>,
    /// Natural frequency of the dominant pair, rad/s.
    pub natural_frequency: Option<f64>,
    /// Its damping.
    pub damping: Option<f64>,
    /// Or: the 10-90 % rise time, s.
    pub rise_time: Option<f64>,
    /// And the overshoot, %.
    pub overshoot_percent: Option<f64>,
    /// RST: auxiliary poles, z-plane.
    #[serde(default)]
    pub auxiliary: Vec<f64>,
    /// RST: auxiliary poles as time constants, s.
    #[serde(default)]
    pub auxiliary_time_constants: Vec<f64>,
    /// RST: `static` (T = S(1)), `dominant` or `poles`.
    pub t: Option<TMode>,
    /// RST: use the model's C as the observer polynomial.
    #[serde(default)]
    pub observer: bool,
    /// Low: the PI's kp given outright.
    pub kp: Option<f64>,
    /// Low: and ki.
    pub ki: Option<f64>,
    /// Low: `conditional` (default) or `back_calculation`.
    pub anti_windup: Option<String>,
    /// Low: back-calculation's tracking time, s (default kp / ki).
    pub tracking_time: Option<f64>,
}

impl RegionTargets {
    /// Refuses the keys that belong to the other kind of region.
    fn check_keys(&self, section: &str) -> Result<(), DesignCliError> {
        let low = section == "low";
        let misplaced = if low {
            [
                ("auxiliary", !self.auxiliary.is_empty()),
                (
                    "auxiliary_time_constants",
                    !self.auxiliary_time_constants.is_empty(),
                ),
                ("t", self.t.is_some()),
                ("observer", self.observer),
            ]
            .into_iter()
            .find(|(_, given)| *given)
            .map(|(k, _)| (k, "a PI places exactly the two dominant poles"))
        } else {
            [
                ("kp", self.kp.is_some()),
                ("ki", self.ki.is_some()),
                ("anti_windup", self.anti_windup.is_some()),
                ("tracking_time", self.tracking_time.is_some()),
            ]
            .into_iter()
            .find(|(_, given)| *given)
            .map(|(k, _)| (k, "only the [low] section's PI takes it"))
        };
        match misplaced {
            Some((key, why)) => Err(DesignCliError(format!("[{section}] {key}: {why}"))),
            None => Ok(()),
        }
    }

    /// The section's pole targets, or `None` when it gives none.
    fn poles(&self, section: &str) -> Result<Option<PoleTargets>, DesignCliError> {
        pole_targets(
            section,
            self.natural_frequency,
            self.damping,
            self.rise_time,
            self.overshoot_percent,
            &self.auxiliary,
            &self.auxiliary_time_constants,
        )
    }
}

/// The feed-forward section: where the static map comes from.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FeedForwardTargets {
    /// Characterisation data (CSV, e.g. a ramp's `results.csv`).
    pub data: Option<String>,
    /// Its command column.
    pub command: Option<String>,
    /// Its speed column.
    pub speed: Option<String>,
    /// Units of the speed column (default rpm).
    pub speed_units: Option<OutputUnits>,
    /// Use rows with time >= from.
    pub from: Option<f64>,
    /// Use rows with time <= to.
    pub to: Option<f64>,
    /// Or a NARX model run to steady state at each command.
    pub narx: Option<String>,
    /// The NARX staircase: `[first, last, step]` commands.
    pub commands: Option<[f64; 3]>,
    /// Samples each NARX level is held for (default 300).
    pub hold: Option<usize>,
    /// Table points (default 8, at most 16).
    pub points: Option<usize>,
    /// Speed up to which the motor counts as standing still, rev/min (default 1).
    pub moving_speed: Option<f64>,
}

/// The schedule section.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleTargets {
    /// `map` (from the static map) or `given`.
    pub from: String,
    /// Smallest band, rev/min (map; default 10).
    pub min_band: Option<f64>,
    /// Given low/medium boundary, rev/min.
    pub low_medium: Option<f64>,
    /// Its band.
    pub low_medium_band: Option<f64>,
    /// Given medium/high boundary.
    pub medium_high: Option<f64>,
    /// Its band.
    pub medium_high_band: Option<f64>,
}

/// A targets file (docs/design.md).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TargetsFile {
    /// The controller's sample period, s: the models must have been identified at it.
    pub sample_period: Option<f64>,
    /// Units of the models' output (default adc).
    pub model_output: Option<OutputUnits>,
    /// ADC counts per rev/min (default: the controller's).
    pub adc_per_rpm: Option<f64>,
    /// ADC reading at standstill (default: the controller's).
    pub adc_offset: Option<f64>,
    /// Frequencies of the robustness grid (default 2048).
    pub grid: Option<usize>,
    /// Medium region.
    pub medium: Option<RegionTargets>,
    /// High region.
    pub high: Option<RegionTargets>,
    /// Low region.
    pub low: Option<RegionTargets>,
    /// Feed-forward.
    pub feed_forward: Option<FeedForwardTargets>,
    /// Schedule.
    pub schedule: Option<ScheduleTargets>,
}

impl TargetsFile {
    /// Reads a targets file; an error names the line and the key.
    pub fn read(path: &Path) -> Result<TargetsFile, DesignCliError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| DesignCliError(format!("{}: cannot read: {e}", path.display())))?;
        toml::from_str(&text).map_err(|e| {
            let (line, column) =
                crate::suggest::line_column(&text, e.span().map_or(0, |s| s.start));
            DesignCliError(format!(
                "{}:{line}:{column}: {}",
                path.display(),
                e.message()
            ))
        })
    }
}

/// Reads a saved model.
pub fn read_model(path: &Path) -> Result<Identified, DesignCliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| DesignCliError(format!("{}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| {
        DesignCliError(format!(
            "{}: not a model saved by `airmotor identify --save-models`: {e}",
            path.display()
        ))
    })
}

/// Units the controller works in.
#[derive(Debug, Clone, Copy)]
pub struct Units {
    /// Units of the models' output.
    pub output: OutputUnits,
    /// ADC counts per rev/min.
    pub adc_per_rpm: f64,
    /// ADC reading at standstill.
    pub adc_offset: f64,
}

impl Units {
    /// A speed in rev/min from a value in `units`.
    fn speed(&self, v: f64, units: OutputUnits) -> f64 {
        match units {
            OutputUnits::Rpm => v,
            OutputUnits::Adc => (v - self.adc_offset) / self.adc_per_rpm,
        }
    }
}

/// A linear model in the controller's units: command counts in, rev/min out; `A F` as the
/// denominator of an OE / Box-Jenkins-like model, scalings undone.
pub fn to_plant(
    model: &LinearModel,
    source: &Path,
    ts: f64,
    units: &Units,
) -> Result<Plant, DesignCliError> {
    let mut a = Poly::one();
    for part in [&model.a, &model.f] {
        let mut c = vec![1.0];
        c.extend_from_slice(part);
        a = a.mul(&Poly::new(c));
    }
    // Scaled model: A y_s = q^-nk B u_s with y_s = (y - oy)/sy, u_s = (u - ou)/su, so in raw
    // units B is multiplied by sy / su (the offsets vanish in the incremental law).
    let (si, so) = (model.input_scaling, model.output_scaling);
    let mut gain = so.scale / si.scale;
    if units.output == OutputUnits::Adc {
        gain /= units.adc_per_rpm;
    }
    if !(gain.is_finite() && gain != 0.0) {
        return Err(DesignCliError(format!(
            "{}: the model's scaling (input scale {}, output scale {}) gives no finite gain",
            source.display(),
            si.scale,
            so.scale
        )));
    }
    Ok(Plant {
        a: a.coeffs()[1..].to_vec(),
        b: model.b.iter().map(|b| b * gain).collect(),
        nk: model.orders.nk,
        c: model.c.clone(),
        ts,
    })
}

/// A linear model from a file, or a clear error when the file holds a NARX model.
fn linear_plant(
    path: &Path,
    region: &str,
    ts: f64,
    units: &Units,
) -> Result<Plant, DesignCliError> {
    match read_model(path)? {
        Identified::Linear(m) => to_plant(&m, path, ts, units),
        Identified::Narx(m) => Err(DesignCliError(format!(
            "{}: a {} model (nonlinear NARX) cannot be used for the {region} region's pole \
             assignment, which needs a linear model: identify arx, armax, oe or rls there \
             (a NARX model can give the low region's static map: [feed_forward] narx = ...)",
            path.display(),
            m.kind.as_str()
        ))),
    }
}

/// The pole targets of a section, or `None` when it gives none.
fn pole_targets(
    section: &str,
    wn: Option<f64>,
    zeta: Option<f64>,
    rise: Option<f64>,
    overshoot: Option<f64>,
    auxiliary: &[f64],
    taus: &[f64],
) -> Result<Option<PoleTargets>, DesignCliError> {
    let dominant = match (wn, zeta, rise, overshoot) {
        (Some(w), Some(z), None, None) => Dominant::Frequency {
            natural_frequency: w,
            damping: z,
        },
        (None, None, Some(r), Some(o)) => Dominant::Response {
            rise_time: r,
            overshoot_percent: o,
        },
        (None, None, None, None) => return Ok(None),
        _ => {
            return Err(DesignCliError(format!(
                "[{section}]: give natural_frequency and damping, or rise_time and \
                 overshoot_percent (one pair, both of its keys)"
            )));
        }
    };
    Ok(Some(PoleTargets {
        dominant,
        auxiliary: auxiliary.to_vec(),
        auxiliary_time_constants: taus.to_vec(),
    }))
}

/// Notes the CLI adds to the report (where inputs came from).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Notes {
    /// Model files by region.
    pub models: Vec<(String, String)>,
    /// Where the static map came from, and how many points it has.
    pub static_map: Option<String>,
    /// Anything the reader should know about the inputs.
    pub remarks: Vec<String>,
}

/// The static map from characterisation data (CSV columns).
fn map_from_csv(
    ff: &FeedForwardTargets,
    path: &Path,
    units: &Units,
) -> Result<Vec<[f64; 2]>, DesignCliError> {
    let csv = Csv::open(path).map_err(|e| DesignCliError(e.to_string()))?;
    let need = |v: &Option<String>, key: &str| {
        v.clone().ok_or_else(|| {
            DesignCliError(format!(
                "[feed_forward] data = \"{}\" needs `{key}` (its column name)",
                path.display()
            ))
        })
    };
    let (cu, cs) = (need(&ff.command, "command")?, need(&ff.speed, "speed")?);
    let text = |e: airmotor_sysid::data::csv::CsvError| DesignCliError(e.to_string());
    let mut columns = vec![
        csv.column(&cu).map_err(text)?,
        csv.column(&cs).map_err(text)?,
    ];
    columns.extend(csv.find("time"));
    let values = csv.read(&columns).map_err(text)?;
    let (u, y, time) = (&values[0], &values[1], values.get(2));
    let speed_units = ff.speed_units.unwrap_or(OutputUnits::Rpm);
    Ok((0..u.len())
        .filter(|&i| {
            time.is_none_or(|t| {
                ff.from.is_none_or(|f| t[i] >= f - 1e-9) && ff.to.is_none_or(|e| t[i] <= e + 1e-9)
            })
        })
        .map(|i| [u[i], units.speed(y[i], speed_units)])
        .collect())
}

/// The static map of a NARX model: a slow staircase of commands in free run, each level's
/// settled output (the mean of its last tenth).
fn map_from_narx(
    ff: &FeedForwardTargets,
    path: &Path,
    units: &Units,
    notes: &mut Notes,
) -> Result<Vec<[f64; 2]>, DesignCliError> {
    let model = read_model(path)?;
    let Identified::Narx(narx) = &model else {
        return Err(DesignCliError(format!(
            "{}: [feed_forward] narx needs a NARX model; this one is linear ({}): give \
             characterisation data instead (data = \"results.csv\")",
            path.display(),
            model.kind().as_str()
        )));
    };
    let [first, last, step] = ff.commands.ok_or_else(|| {
        DesignCliError(format!(
            "[feed_forward] narx = \"{}\" needs commands = [first, last, step]",
            path.display()
        ))
    })?;
    if !(step > 0.0 && last > first && (last - first) / step <= 10_000.0) {
        return Err(DesignCliError(format!(
            "[feed_forward] commands = [{first}, {last}, {step}]: need first < last and a step > 0 \
             giving at most 10000 levels"
        )));
    }
    let hold = ff.hold.unwrap_or(300).max(narx.lags.max_lag() + 10);
    let levels: Vec<f64> = (0..)
        .map(|k| first + step * f64::from(k))
        .take_while(|&c| c <= last + 1e-9 * step)
        .collect();
    let u: Vec<f64> = levels
        .iter()
        .flat_map(|&c| std::iter::repeat_n(c, hold))
        .collect();
    let start = narx.output_scaling.invert(narx.output_range[0]);
    let data = Dataset::new(u, vec![start; levels.len() * hold])
        .map_err(|e| DesignCliError(format!("{}: {e}", path.display())))?;
    let prediction = model.predict(&data, Mode::FreeRun);
    let tail = (hold / 10).max(1);
    let mut points = Vec::new();
    let mut unsettled = 0;
    for (k, &c) in levels.iter().enumerate() {
        let seg = &prediction.yhat[(k + 1) * hold - tail..(k + 1) * hold];
        let mean = seg.iter().sum::<f64>() / tail as f64;
        let spread = seg.iter().fold(0.0f64, |m, v| m.max((v - mean).abs()));
        if spread > 1e-3 * mean.abs().max(1.0) {
            unsettled += 1;
        }
        points.push([c, units.speed(mean, units.output)]);
    }
    if unsettled > 0 {
        notes.remarks.push(format!(
            "{}: the NARX output had not settled within {hold} samples at {unsettled} of {} \
             levels (the mean of the last tenth is used)",
            path.display(),
            levels.len()
        ));
    }
    Ok(points)
}

/// Builds the request a targets file describes; relative paths are relative to `base`.
pub fn request_from_targets(
    t: &TargetsFile,
    base: &Path,
) -> Result<(Request, Units, Notes), DesignCliError> {
    let defaults = ControllerParams::default();
    let ts = t.sample_period.ok_or_else(|| {
        DesignCliError(
            "sample_period is missing: give the sample period the models were identified at \
             (the identification scenario's experiment step); the controller will run at it"
                .into(),
        )
    })?;
    let units = Units {
        output: t.model_output.unwrap_or_default(),
        adc_per_rpm: t.adc_per_rpm.unwrap_or(defaults.adc_per_rpm),
        adc_offset: t.adc_offset.unwrap_or(defaults.adc_offset),
    };
    let mut req = Request::new(ts, MAX_DEGREE);
    if let Some(g) = t.grid {
        req.grid = g;
    }
    let mut notes = Notes::default();
    let path_of = |p: &str| base.join(p);
    for (name, section) in [("medium", &t.medium), ("high", &t.high)] {
        let Some(s) = section else { continue };
        s.check_keys(name)?;
        let model = s.model.as_ref().ok_or_else(|| {
            DesignCliError(format!(
                "[{name}]: `model` is missing (a saved linear model)"
            ))
        })?;
        let path = path_of(model);
        let plant = linear_plant(&path, name, s.sample_period.unwrap_or(ts), &units)?;
        let poles = s.poles(name)?.ok_or_else(|| {
            DesignCliError(format!(
                "[{name}]: no targets: give natural_frequency and damping (or rise_time and \
                 overshoot_percent)"
            ))
        })?;
        notes
            .models
            .push((name.to_owned(), path.display().to_string()));
        let r = RegionRequest {
            plant,
            source: path.display().to_string(),
            targets: RstTargets {
                poles,
                t: s.t.unwrap_or_default(),
                observer: s.observer,
            },
        };
        if name == "medium" {
            req.medium = Some(r);
        } else {
            req.high = Some(r);
        }
    }
    if let Some(l) = &t.low {
        l.check_keys("low")?;
        let (plant, source) = match &l.model {
            Some(m) => {
                let path = path_of(m);
                notes
                    .models
                    .push(("low".to_owned(), path.display().to_string()));
                (
                    Some(linear_plant(
                        &path,
                        "low",
                        l.sample_period.unwrap_or(ts),
                        &units,
                    )?),
                    path.display().to_string(),
                )
            }
            None => (None, "given gains".to_owned()),
        };
        let targets = l.poles("low")?;
        let gains = match (l.kp, l.ki) {
            (Some(kp), Some(ki)) => Some(PiGains { kp, ki }),
            (None, None) => None,
            _ => {
                return Err(DesignCliError(
                    "[low]: give both kp and ki, or neither".into(),
                ));
            }
        };
        let anti_windup = match l.anti_windup.as_deref() {
            None | Some("conditional") => AntiWindup::Conditional,
            Some("back_calculation") => AntiWindup::BackCalculation {
                tracking_time: l.tracking_time,
            },
            Some(other) => {
                return Err(DesignCliError(format!(
                    "[low] anti_windup = \"{other}\": use \"conditional\" or \"back_calculation\""
                )));
            }
        };
        req.low = Some(LowRequest {
            plant,
            source,
            targets,
            gains,
            anti_windup,
        });
    }
    if let Some(ff) = &t.feed_forward {
        let points = match (&ff.data, &ff.narx) {
            (Some(d), None) => {
                let path = path_of(d);
                let p = map_from_csv(ff, &path, &units)?;
                notes.static_map = Some(format!(
                    "{}: {} points ({} against {})",
                    path.display(),
                    p.len(),
                    ff.speed.as_deref().unwrap_or("?"),
                    ff.command.as_deref().unwrap_or("?")
                ));
                p
            }
            (None, Some(n)) => {
                let path = path_of(n);
                let p = map_from_narx(ff, &path, &units, &mut notes)?;
                notes.static_map = Some(format!(
                    "{}: NARX model at steady state, {} levels",
                    path.display(),
                    p.len()
                ));
                p
            }
            _ => {
                return Err(DesignCliError(
                    "[feed_forward]: give either data = \"results.csv\" (with command and speed \
                     columns) or narx = \"model.json\" (with commands = [first, last, step])"
                        .into(),
                ));
            }
        };
        req.static_map = Some(points);
        let n = ff.points.unwrap_or(8);
        if !(2..=FF_MAX).contains(&n) {
            return Err(DesignCliError(format!(
                "[feed_forward] points = {n}: the controller's table holds 2 to {FF_MAX} points"
            )));
        }
        req.feed_forward_points = n;
        req.moving_speed = ff.moving_speed.unwrap_or(1.0);
    }
    if let Some(s) = &t.schedule {
        req.schedule = match s.from.as_str() {
            "map" => ScheduleRequest::Map {
                min_band: s.min_band.unwrap_or(defaults.low_medium_band),
            },
            "given" => ScheduleRequest::Given {
                low_medium: s.low_medium.unwrap_or(defaults.low_medium_boundary),
                low_medium_band: s.low_medium_band.unwrap_or(defaults.low_medium_band),
                medium_high: s.medium_high.unwrap_or(defaults.medium_high_boundary),
                medium_high_band: s.medium_high_band.unwrap_or(defaults.medium_high_band),
            },
            other => {
                return Err(DesignCliError(format!(
                    "[schedule] from = \"{other}\": use \"map\" or \"given\""
                )));
            }
        };
    }
    Ok((req, units, notes))
}

/// Writes one region's RST law into the parameters.
fn set_law(
    p: &mut ControllerParams,
    region: &str,
    d: &airmotor_design::placement::RstDesign,
) -> Result<(), DesignCliError> {
    let rst = &d.rst;
    let degree = |x: &Poly| x.trimmed().degree();
    let (nr, ns, nt) = (degree(&rst.r_prime), degree(&rst.s), degree(&rst.t));
    let mut r = [0.0; MAX_DEGREE];
    for (i, v) in r.iter_mut().enumerate().take(nr) {
        *v = rst.r_prime.coeff(i + 1);
    }
    let mut s = [0.0; MAX_DEGREE + 1];
    for (i, v) in s.iter_mut().enumerate().take(ns + 1) {
        *v = rst.s.coeff(i);
    }
    let t_from_s = d.t_mode == TMode::Static;
    let mut t = [0.0; MAX_DEGREE + 1];
    if !t_from_s {
        for (i, v) in t.iter_mut().enumerate().take(nt + 1) {
            *v = rst.t.coeff(i);
        }
    }
    let as_i32 = |n: usize| i32::try_from(n).unwrap_or(i32::MAX);
    let nt = if t_from_s { 0 } else { as_i32(nt) };
    match region {
        "medium" => {
            (p.medium_nr, p.medium_ns, p.medium_nt) = (as_i32(nr), as_i32(ns), nt);
            (p.medium_r, p.medium_s, p.medium_t, p.medium_t_from_s) = (r, s, t, t_from_s);
        }
        _ => {
            (p.high_nr, p.high_ns, p.high_nt) = (as_i32(nr), as_i32(ns), nt);
            (p.high_r, p.high_s, p.high_t, p.high_t_from_s) = (r, s, t, t_from_s);
        }
    }
    Ok(())
}

/// The design's result as the controller's parameters, checked by the controller itself.
pub fn controller_parameters(
    design: &Design,
    units: &Units,
) -> Result<ControllerParams, DesignCliError> {
    let mut p = ControllerParams {
        sample_period: design.sample_period,
        adc_per_rpm: units.adc_per_rpm,
        adc_offset: units.adc_offset,
        ..ControllerParams::default()
    };
    if let Some(m) = &design.medium {
        set_law(&mut p, "medium", &m.design)?;
    }
    if let Some(h) = &design.high {
        set_law(&mut p, "high", &h.design)?;
    }
    if let Some(l) = &design.low {
        p.low_kp = l.gains.kp;
        p.low_ki = l.gains.ki;
        match l.anti_windup {
            AntiWindup::Conditional => p.low_antiwindup = 1,
            AntiWindup::BackCalculation { tracking_time } => {
                p.low_antiwindup = 2;
                p.low_tracking_time = tracking_time.unwrap_or(p.low_tracking_time);
            }
        }
        if let Some(pi) = &l.pi {
            p.low_model_time_constant = pi.time_constant;
        }
    }
    if let Some(ff) = &design.feed_forward {
        p.ff_points = i32::try_from(ff.speeds.len()).unwrap_or(0);
        p.ff_speed = [0.0; FF_MAX];
        p.ff_count = [0.0; FF_MAX];
        for (i, (&s, &c)) in ff.speeds.iter().zip(&ff.commands).enumerate().take(FF_MAX) {
            p.ff_speed[i] = s;
            p.ff_count[i] = c;
        }
    }
    if let Some(s) = &design.schedule {
        p.low_medium_boundary = s.low_medium;
        p.low_medium_band = s.low_medium_band;
        p.medium_high_boundary = s.medium_high;
        p.medium_high_band = s.medium_high_band;
    }
    p.validate().map_err(|e| {
        DesignCliError(format!(
            "the designed parameters are refused by the {CONTROLLER_MODEL}: {e}"
        ))
    })?;
    Ok(p)
}

/// Every parameter of `p` as (name, TOML value), in the FMU's order.
pub fn parameter_values(p: &ControllerParams) -> Vec<(String, toml::Value)> {
    ControllerParams::INFO
        .iter()
        .enumerate()
        .map(|(i, info)| {
            let v = p.get(i);
            let value = match info.ty {
                ScalarType::Int32 => toml::Value::Integer(v as i64),
                ScalarType::Boolean => toml::Value::Boolean(v != 0.0),
                _ => toml::Value::Float(v),
            };
            (info.name.to_owned(), value)
        })
        .collect()
}

/// A design's outcome as data: the parameters, their values and the report.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The controller's parameters.
    pub parameters: ControllerParams,
    /// Every parameter as (name, value), for the parameter file.
    pub values: Vec<(String, toml::Value)>,
    /// The design and its figures.
    pub design: Design,
}

/// Designs the controller a request describes (no files).
pub fn design_controller(req: &Request, units: &Units) -> Result<Outcome, DesignCliError> {
    let design = airmotor_design::controller::design(req).map_err(|e| match e {
        DesignError::Region {
            region,
            source_name,
            error,
        } => DesignCliError(format!("{source_name}: {region} region: {error}")),
        other => DesignCliError(other.to_string()),
    })?;
    let parameters = controller_parameters(&design, units)?;
    Ok(Outcome {
        values: parameter_values(&parameters),
        parameters,
        design,
    })
}

/// The report's JSON: the design, the parameter values and where the inputs came from.
#[derive(Debug, Serialize)]
pub struct Report<'a> {
    /// The model convention the polynomials follow.
    pub convention: &'static str,
    /// Where inputs came from.
    pub notes: &'a Notes,
    /// The design.
    pub design: &'a Design,
    /// The parameters written, by name.
    pub parameters: serde_json::Map<String, serde_json::Value>,
}

/// The model convention, stated in every report.
pub const CONVENTION: &str = "A(q) y(t) = q^-nk B(q) u(t), controller R(q) u(t) = T(q) r(t) - S(q) y(t), R = (1 - q^-1) R', u in DAC counts, y and r in rev/min; polynomials as coefficients of q^0, q^-1, ...";

/// The report as JSON.
pub fn report_json(outcome: &Outcome, notes: &Notes) -> serde_json::Value {
    let parameters = outcome
        .values
        .iter()
        .map(|(n, v)| {
            let j = match v {
                toml::Value::Integer(i) => serde_json::json!(i),
                toml::Value::Boolean(b) => serde_json::json!(b),
                toml::Value::Float(x) => serde_json::json!(x),
                other => serde_json::json!(other.to_string()),
            };
            (n.clone(), j)
        })
        .collect();
    serde_json::to_value(Report {
        convention: CONVENTION,
        notes,
        design: &outcome.design,
        parameters,
    })
    .unwrap_or_default()
}

fn margins_line(r: &Robustness) -> String {
    let gm = if r.gain_margin.is_finite() {
        format!("{:.2} ({:.1} dB)", r.gain_margin, r.gain_margin_db)
    } else {
        "inf".into()
    };
    let pm = if r.phase_margin_deg.is_finite() {
        format!("{:.1} deg", r.phase_margin_deg)
    } else {
        "inf".into()
    };
    format!(
        "modulus margin {:.3} (Syp peak {:.2} dB){}, gain margin {gm}, phase margin {pm}, delay \
         margin {:.3} s ({:.2} samples), Sup peak {:.3}, Typ peak {:.2} dB, {}",
        r.modulus_margin,
        r.sensitivity_peak_db,
        if r.modulus_margin >= 0.5 {
            ""
        } else {
            " BELOW 0.5"
        },
        r.delay_margin,
        r.delay_margin_samples,
        r.input_sensitivity_peak,
        r.complementary_peak_db,
        if r.stable {
            format!("stable (largest pole {:.4})", r.max_pole_modulus)
        } else {
            format!("UNSTABLE (largest pole {:.4})", r.max_pole_modulus)
        }
    )
}

fn poles_line(poles: &[airmotor_design::robust::Pole]) -> String {
    poles.iter().map(pole_text).collect::<Vec<_>>().join(", ")
}

/// The report as text for the terminal.
pub fn report_text(outcome: &Outcome, notes: &Notes) -> String {
    let d = &outcome.design;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "controller design, sample period {} s ({CONVENTION})",
        d.sample_period
    );
    for (name, region) in [("medium", &d.medium), ("high", &d.high)] {
        let Some(r) = region else { continue };
        let m = &r.model;
        let _ = writeln!(s, "\n{name} region: {}", m.source);
        let _ = writeln!(s, "  model  A = {}", m.a);
        let _ = writeln!(s, "         q^-nk B = {} (nk = {})", m.b_delayed, m.nk);
        let _ = writeln!(
            s,
            "         poles {}; zeros {}; static gain {:.6} rev/min per count",
            poles_line(&m.poles),
            poles_line(&m.zeros),
            m.static_gain
        );
        let g = &r.design;
        let _ = writeln!(
            s,
            "  target wn {:.4} rad/s, zeta {:.4}; P = {}",
            g.poles.natural_frequency, g.poles.damping, g.p
        );
        let _ = writeln!(s, "  R  = {}", g.rst.r);
        let _ = writeln!(s, "  S  = {}", g.rst.s);
        let _ = writeln!(s, "  T  = {} ({:?})", g.rst.t, g.t_mode);
        let _ = writeln!(
            s,
            "  Sylvester condition number {:.3e}, |A R + q^-nk B S - P| {:.1e}",
            g.condition, g.residual
        );
        let _ = writeln!(
            s,
            "  closed-loop poles {}",
            poles_line(&r.robustness.closed_loop_poles)
        );
        let _ = writeln!(s, "  own model: {}", margins_line(&r.robustness));
        for n in &r.neighbours {
            let _ = writeln!(
                s,
                "  on the {} model: {}",
                n.region,
                margins_line(&n.robustness)
            );
        }
    }
    if let Some(l) = &d.low {
        let _ = writeln!(
            s,
            "\nlow region: PI kp {:.6}, ki {:.6} /s, {:?}",
            l.gains.kp, l.gains.ki, l.anti_windup
        );
        if let Some(pi) = &l.pi {
            let _ = writeln!(
                s,
                "  placed on the first-order model pole {:.5}, gain {:.6} (time constant {:.4} s); P = {}",
                pi.pole, pi.static_gain, pi.time_constant, pi.p
            );
        }
        if let Some(r) = &l.robustness {
            let _ = writeln!(s, "  own model: {}", margins_line(r));
        }
        for n in &l.neighbours {
            let _ = writeln!(
                s,
                "  on the {} model: {}",
                n.region,
                margins_line(&n.robustness)
            );
        }
    }
    if let Some(ff) = &d.feed_forward {
        let _ = writeln!(
            s,
            "\nfeed-forward ({}): dead band up to {} counts, {} points, largest error {:.2} counts",
            notes.static_map.as_deref().unwrap_or("static map"),
            ff.dead_band_command,
            ff.speeds.len(),
            ff.max_error
        );
        for (v, c) in ff.speeds.iter().zip(&ff.commands) {
            let _ = writeln!(s, "  {v:9.3} rev/min -> {c:9.3} counts");
        }
    }
    if let Some(sc) = &d.schedule {
        let _ = writeln!(
            s,
            "\nschedule: low/medium {:.2} rev/min (band {:.2}), medium/high {:.2} rev/min (band {:.2}){}",
            sc.low_medium,
            sc.low_medium_band,
            sc.medium_high,
            sc.medium_high_band,
            match (sc.knot_commands, sc.slopes) {
                (Some([k1, k2]), Some([a, b, c])) => format!(
                    "; slope changes at {k1} and {k2} counts (slopes {a:.3}, {b:.3}, {c:.3} rev/min per count)"
                ),
                _ => String::new(),
            }
        );
    }
    for r in &notes.remarks {
        let _ = writeln!(s, "note: {r}");
    }
    if d.warnings.is_empty() {
        let _ = writeln!(s, "\nno warnings");
    } else {
        let _ = writeln!(s);
        for w in &d.warnings {
            let _ = writeln!(s, "warning ({}): {}", w.region, w.message);
        }
    }
    s
}

/// Where `airmotor design` writes.
#[derive(Debug, Clone)]
pub struct Outputs {
    /// The parameter file.
    pub parameters: PathBuf,
    /// The JSON report, if asked.
    pub report: Option<PathBuf>,
}

/// Runs a design from a targets file and writes its outputs (atomically); returns the
/// outcome and the notes for printing.
pub fn run(
    targets: &TargetsFile,
    base: &Path,
    out: &Outputs,
    source: &str,
) -> Result<(Outcome, Notes), DesignCliError> {
    let (req, units, notes) = request_from_targets(targets, base)?;
    let outcome = design_controller(&req, &units)?;
    let mut comments = vec![
        format!(
            "{CONTROLLER_MODEL} parameters designed by `airmotor design` ({source}); every parameter of the model."
        ),
        "Use: [[unit]] parameters_file = \"<this file>\" (parameters_prefix = \"controller.\" on AirMotorServo),".into(),
        "or airmotor simulate --parameters-file <this file>.".into(),
    ];
    for (region, file) in &notes.models {
        comments.push(format!("{region}: {file}"));
    }
    crate::params_file::write(
        &out.parameters,
        CONTROLLER_MODEL,
        &comments,
        &outcome.values,
    )
    .map_err(|e| DesignCliError(format!("writing {}: {e}", out.parameters.display())))?;
    if let Some(path) = &out.report {
        let json = serde_json::to_vec_pretty(&report_json(&outcome, &notes)).unwrap_or_default();
        crate::record::write_atomic(path, &json)
            .map_err(|e| DesignCliError(format!("writing {}: {e}", path.display())))?;
    }
    Ok((outcome, notes))
}

#[cfg(test)]
mod tests {
    use super::*;
    use airmotor_design::placement::place;
    use airmotor_fmu::control::rst::{
        ArxModel, HIGH_DESIGN, HIGH_MODEL, MEDIUM_DESIGN, MEDIUM_MODEL,
    };

    fn plant(m: ArxModel) -> Plant {
        Plant {
            a: vec![m.a1, m.a2],
            b: vec![m.b1, m.b2],
            nk: 1,
            c: vec![],
            ts: 0.01,
        }
    }

    #[test]
    fn the_controllers_default_coefficients_are_the_pole_placement_design() {
        let p = ControllerParams::default();
        for (region, model, (wn, zeta, aux)) in [
            ("medium", MEDIUM_MODEL, MEDIUM_DESIGN),
            ("high", HIGH_MODEL, HIGH_DESIGN),
        ] {
            let targets = RstTargets {
                poles: PoleTargets {
                    dominant: Dominant::Frequency {
                        natural_frequency: wn,
                        damping: zeta,
                    },
                    auxiliary: vec![aux, aux],
                    auxiliary_time_constants: vec![],
                },
                t: TMode::Static,
                observer: false,
            };
            let d = place(&plant(model), &targets, MAX_DEGREE).expect("coprime");
            let mut designed = ControllerParams::default();
            set_law(&mut designed, region, &d).expect("fits");
            let (got, want) = if region == "medium" {
                (
                    (p.medium_r, p.medium_s, p.medium_nr, p.medium_ns),
                    (
                        designed.medium_r,
                        designed.medium_s,
                        designed.medium_nr,
                        designed.medium_ns,
                    ),
                )
            } else {
                (
                    (p.high_r, p.high_s, p.high_nr, p.high_ns),
                    (
                        designed.high_r,
                        designed.high_s,
                        designed.high_nr,
                        designed.high_ns,
                    ),
                )
            };
            assert_eq!((got.2, got.3), (want.2, want.3), "{region} degrees");
            for (a, b) in got.0.iter().chain(&got.1).zip(want.0.iter().chain(&want.1)) {
                assert!(
                    (a - b).abs() < 1e-9 * b.abs().max(1.0),
                    "{region}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn every_parameter_is_written_with_its_type() {
        let v = parameter_values(&ControllerParams::default());
        assert_eq!(v.len(), ControllerParams::INFO.len());
        let find = |n: &str| v.iter().find(|(k, _)| k == n).map(|(_, v)| v.clone());
        assert_eq!(find("medium_nr"), Some(toml::Value::Integer(1)));
        assert_eq!(find("medium_t_from_s"), Some(toml::Value::Boolean(true)));
        assert_eq!(find("sample_period"), Some(toml::Value::Float(0.01)));
    }
}
