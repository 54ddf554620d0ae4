//! The gain-scheduled speed controller (brief section 6): three local controllers (low: PI
//! with anti-windup on a feed-forward from the inverse static map; medium and high:
//! incremental RST pole-placement laws), a scheduler with hysteresis, bumpless transfer and
//! an output clamped to the DAC limits. Negative set-points mirror the loop.

use super::feedforward::{FF_MAX, FeedForward};
use super::low::{LowConfig, LowController};
use super::pi::{AntiWindup, PiConfig};
use super::rst::{HISTORY, History, MAX_DEGREE, RstLaw};
use super::scheduler::{Scheduler, SchedulerConfig};
use crate::params::{finite, non_negative};
use serde::{Deserialize, Serialize};

/// Default feed-forward speeds (8 points used, rev/min).
const FF_SPEEDS: [f64; FF_MAX] = [
    0.0, 95.0, 210.0, 315.0, 382.5, 465.0, 540.0, 680.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
];
/// Default feed-forward commands (8 points used, counts).
const FF_COUNTS: [f64; FF_MAX] = [
    731.0, 745.0, 780.0, 830.0, 885.0, 995.0, 1095.0, 1295.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0,
];

/// `R'` coefficients r1.. of a degree-1 default, the rest 0.
const fn r_prime(r1: f64) -> [f64; MAX_DEGREE] {
    let mut r = [0.0; MAX_DEGREE];
    r[0] = r1;
    r
}

/// `S` coefficients s0..s2 of a degree-2 default, the rest 0.
const fn s_poly(s0: f64, s1: f64, s2: f64) -> [f64; HISTORY] {
    let mut s = [0.0; HISTORY];
    s[0] = s0;
    s[1] = s1;
    s[2] = s2;
    s
}

/// The default medium-region RST coefficients (pole placement on `rst::MEDIUM_MODEL`).
const MEDIUM_R: [f64; MAX_DEGREE] = r_prime(-0.752_414_275_209_201_8);
const MEDIUM_S: [f64; HISTORY] = s_poly(
    3.150_559_141_033_74,
    -5.563_277_288_913_921_5,
    2.431_071_476_057_841,
);
/// The default high-region RST coefficients (pole placement on `rst::HIGH_MODEL`).
const HIGH_R: [f64; MAX_DEGREE] = r_prime(-0.842_120_002_784_281_6);
const HIGH_S: [f64; HISTORY] = s_poly(
    1.342_546_497_427_199,
    -2.555_934_848_877_006,
    1.219_166_987_999_757_8,
);

crate::param_set! {
    /// Every gain, limit and boundary of the speed controller.
    pub struct ControllerParams {
        /// Sample period of the controller.
        sample_period: f64 = 0.01, "s", [1.0e-4, 1.0];
        /// ADC reading at standstill.
        adc_offset: f64 = 800.0, "count", [0.0, 1.0e6];
        /// ADC counts per rev/min of shaft speed.
        adc_per_rpm: f64 = 1.0, "count/(rev/min)", [-1.0e3, 1.0e3];
        /// Smallest command magnitude the controller outputs.
        command_min: f64 = 0.0, "count", [0.0, 4095.0];
        /// Largest command magnitude the controller outputs (the valve is fully open above).
        command_max: f64 = 1500.0, "count", [0.0, 4095.0];
        /// Set-point magnitude below which the command is 0 and the controller resets.
        stop_speed: f64 = 1.0, "rev/min", [0.0, 1.0e4];
        /// Scheduling variable: 0 the set-point, 1 the measured speed.
        schedule_variable: i32 = 0, "", [0.0, 1.0];
        /// Boundary between the low and medium regions.
        low_medium_boundary: f64 = 390.0, "rev/min", [0.0, 1.0e4];
        /// Full width of the hysteresis band around the low/medium boundary.
        low_medium_band: f64 = 10.0, "rev/min", [0.0, 1.0e4];
        /// Boundary between the medium and high regions.
        medium_high_boundary: f64 = 540.0, "rev/min", [0.0, 1.0e4];
        /// Full width of the hysteresis band around the medium/high boundary.
        medium_high_band: f64 = 10.0, "rev/min", [0.0, 1.0e4];
        /// Low region: proportional gain of the PI.
        low_kp: f64 = 0.2, "count/(rev/min)", [0.0, 1.0e3];
        /// Low region: integral gain of the PI.
        low_ki: f64 = 1.0, "count/(rev/min.s)", [0.0, 1.0e4];
        /// Low region: anti-windup of the PI: 0 none, 1 conditional integration, 2 back-calculation.
        low_antiwindup: i32 = 1, "", [0.0, 2.0];
        /// Low region: tracking time constant of the back-calculation (low_antiwindup = 2).
        low_tracking_time: f64 = 0.2, "s", [0.0, 100.0];
        /// Low region: largest rate of the set-point fed to the feed-forward (0: no limit).
        low_shaping_rate: f64 = 1500.0, "rev/min/s", [0.0, 1.0e6];
        /// Low region: time constant of the expected response the PI compares the speed with.
        low_model_time_constant: f64 = 0.4, "s", [0.0, 100.0];
        /// Low region: time constant with which the offset taken over at a switch fades.
        low_transfer_time_constant: f64 = 0.1, "s", [0.0, 100.0];
        /// Low region: width of the valve play the output inverts (0: none).
        low_play: f64 = 10.0, "count", [0.0, 1000.0];
        /// Number of points of the feed-forward table in use (ff_speed1.., ff_count1..).
        ff_points: i32 = 8, "", [2.0, 16.0];
        /// Medium region: degree nr of R' (R = (1 - q^-1) R', R' = 1 + r1 q^-1 + ... + r_nr q^-nr).
        medium_nr: i32 = 1, "", [0.0, 8.0];
        /// Medium region: degree ns of S = s0 + s1 q^-1 + ... + s_ns q^-ns.
        medium_ns: i32 = 2, "", [0.0, 8.0];
        /// Medium region: degree nt of T = t0 + t1 q^-1 + ... (used when medium_t_from_s is false).
        medium_nt: i32 = 0, "", [0.0, 8.0];
        /// Medium region: whether T = S(1) (unit static gain; the t coefficients are then unused).
        medium_t_from_s: bool = true, "", [f64::NEG_INFINITY, f64::INFINITY];
        /// High region: degree nr of R' (R = (1 - q^-1) R', R' = 1 + r1 q^-1 + ... + r_nr q^-nr).
        high_nr: i32 = 1, "", [0.0, 8.0];
        /// High region: degree ns of S = s0 + s1 q^-1 + ... + s_ns q^-ns.
        high_ns: i32 = 2, "", [0.0, 8.0];
        /// High region: degree nt of T = t0 + t1 q^-1 + ... (used when high_t_from_s is false).
        high_nt: i32 = 0, "", [0.0, 8.0];
        /// High region: whether T = S(1) (unit static gain; the t coefficients are then unused).
        high_t_from_s: bool = true, "", [f64::NEG_INFINITY, f64::INFINITY];
    }
    arrays {
        /// Feed-forward table (inverse static map): speed of point
        ff_speed: [f64; 16] @ [1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16] = FF_SPEEDS, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table (inverse static map): command of point
        ff_count: [f64; 16] @ [1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16] = FF_COUNTS, "count", [0.0, 4095.0];
        /// Medium region RST: coefficient of R' (of q^-i), i =
        medium_r: [f64; 8] @ [1 2 3 4 5 6 7 8] = MEDIUM_R, "", [-1.0e3, 1.0e3];
        /// Medium region RST: coefficient of S (of q^-i), i =
        medium_s: [f64; 9] @ [0 1 2 3 4 5 6 7 8] = MEDIUM_S, "count/(rev/min)", [-1.0e6, 1.0e6];
        /// Medium region RST: coefficient of T (of q^-i), i =
        medium_t: [f64; 9] @ [0 1 2 3 4 5 6 7 8] = [0.0; HISTORY], "count/(rev/min)", [-1.0e6, 1.0e6];
        /// High region RST: coefficient of R' (of q^-i), i =
        high_r: [f64; 8] @ [1 2 3 4 5 6 7 8] = HIGH_R, "", [-1.0e3, 1.0e3];
        /// High region RST: coefficient of S (of q^-i), i =
        high_s: [f64; 9] @ [0 1 2 3 4 5 6 7 8] = HIGH_S, "count/(rev/min)", [-1.0e6, 1.0e6];
        /// High region RST: coefficient of T (of q^-i), i =
        high_t: [f64; 9] @ [0 1 2 3 4 5 6 7 8] = [0.0; HISTORY], "count/(rev/min)", [-1.0e6, 1.0e6];
    }
}

/// Checks an RST law's parameters (`region` is `medium` or `high`) and builds it.
fn rst_law(
    region: &str,
    (nr, ns, nt, t_from_s): (i32, i32, i32, bool),
    r: &[f64; MAX_DEGREE],
    s: &[f64; HISTORY],
    t: &[f64; HISTORY],
) -> Result<RstLaw, String> {
    let degree = |name: &str, n: i32| -> Result<usize, String> {
        usize::try_from(n)
            .ok()
            .filter(|&n| n <= MAX_DEGREE)
            .ok_or_else(|| format!("parameter `{region}_{name}`: {n} must lie in 0..={MAX_DEGREE}"))
    };
    let (nr, ns, nt) = (degree("nr", nr)?, degree("ns", ns)?, degree("nt", nt)?);
    // Coefficients of R' start at r1, of S and T at s0 and t0.
    let groups: [(&str, &[f64], usize, usize, &str); 3] = [
        ("r", r, 1, nr, "nr"),
        ("s", s, 0, ns, "ns"),
        ("t", t, 0, nt, "nt"),
    ];
    for (letter, values, first, order, order_name) in groups {
        for (k, &v) in values.iter().enumerate() {
            let i = k + first;
            let name = format!("{region}_{letter}{i}");
            finite(&name, v)?;
            let used = letter != "t" || !t_from_s;
            if used && i > order && v != 0.0 {
                return Err(format!(
                    "parameter `{name}`: {v} but `{region}_{order_name}` = {order}: coefficients \
                     above the degree must be 0 (or raise `{region}_{order_name}`)"
                ));
            }
        }
    }
    let law = RstLaw {
        r: *r,
        s: *s,
        t: *t,
        nr,
        ns,
        nt,
        t_from_s,
    };
    if law.s_sum() <= 0.0 {
        return Err(format!(
            "parameter `{region}_s0`: S(1) = s0 + ... + s{ns} = {} must be greater than 0 (it is \
             the integral gain)",
            law.s_sum()
        ));
    }
    Ok(law)
}

impl ControllerParams {
    /// The medium region's RST law (checked).
    pub fn medium_law(&self) -> Result<RstLaw, String> {
        rst_law(
            "medium",
            (
                self.medium_nr,
                self.medium_ns,
                self.medium_nt,
                self.medium_t_from_s,
            ),
            &self.medium_r,
            &self.medium_s,
            &self.medium_t,
        )
    }

    /// The high region's RST law (checked).
    pub fn high_law(&self) -> Result<RstLaw, String> {
        rst_law(
            "high",
            (self.high_nr, self.high_ns, self.high_nt, self.high_t_from_s),
            &self.high_r,
            &self.high_s,
            &self.high_t,
        )
    }

    /// Region boundaries and bands.
    pub fn scheduler_config(&self) -> SchedulerConfig {
        SchedulerConfig {
            low_medium: self.low_medium_boundary,
            low_medium_band: self.low_medium_band,
            medium_high: self.medium_high_boundary,
            medium_high_band: self.medium_high_band,
        }
    }

    /// The low region's PI gains, limits and anti-windup (checked).
    pub fn pi_config(&self) -> Result<PiConfig, String> {
        Ok(PiConfig {
            kp: self.low_kp,
            ki: self.low_ki,
            ts: self.sample_period,
            min: self.command_min,
            max: self.command_max,
            anti_windup: AntiWindup::from_mode(
                self.low_antiwindup,
                self.low_tracking_time,
                "low_antiwindup",
                "low_tracking_time",
            )?,
        })
    }

    /// The low region's controller configuration (checked).
    pub fn low_config(&self) -> Result<LowConfig, String> {
        Ok(LowConfig {
            pi: self.pi_config()?,
            shaping_rate: self.low_shaping_rate,
            model_time_constant: self.low_model_time_constant,
            play: self.low_play,
            transfer_time_constant: self.low_transfer_time_constant,
        })
    }

    /// Checks every parameter; an error names the first invalid one and what would be right.
    pub fn validate(&self) -> Result<Checked, String> {
        finite("sample_period", self.sample_period)?;
        if self.sample_period <= 0.0 {
            return Err(format!(
                "parameter `sample_period`: {} s must be greater than 0 (the rig runs at 0.01 s)",
                self.sample_period
            ));
        }
        finite("adc_offset", self.adc_offset)?;
        finite("adc_per_rpm", self.adc_per_rpm)?;
        if self.adc_per_rpm == 0.0 {
            return Err(
                "parameter `adc_per_rpm`: must not be 0 (the rig: 1 count per rev/min)".into(),
            );
        }
        non_negative("command_min", self.command_min, "counts")?;
        finite("command_max", self.command_max)?;
        if self.command_max <= self.command_min {
            return Err(format!(
                "parameter `command_max`: {} counts must be greater than command_min ({} counts)",
                self.command_max, self.command_min
            ));
        }
        non_negative("stop_speed", self.stop_speed, "rev/min")?;
        if !(0..=1).contains(&self.schedule_variable) {
            return Err(format!(
                "parameter `schedule_variable`: {} must be 0 (set-point) or 1 (measured speed)",
                self.schedule_variable
            ));
        }
        non_negative("low_medium_boundary", self.low_medium_boundary, "rev/min")?;
        non_negative("low_medium_band", self.low_medium_band, "rev/min")?;
        non_negative("medium_high_boundary", self.medium_high_boundary, "rev/min")?;
        non_negative("medium_high_band", self.medium_high_band, "rev/min")?;
        let top_of_low = self.low_medium_boundary + 0.5 * self.low_medium_band;
        let bottom_of_high = self.medium_high_boundary - 0.5 * self.medium_high_band;
        if top_of_low >= bottom_of_high {
            return Err(format!(
                "parameter `medium_high_boundary`: {} rev/min with its band must lie above the \
                 low/medium boundary and its band (bands overlap: {top_of_low} >= \
                 {bottom_of_high})",
                self.medium_high_boundary
            ));
        }
        non_negative("low_kp", self.low_kp, "counts/(rev/min)")?;
        non_negative("low_ki", self.low_ki, "counts/(rev/min.s)")?;
        non_negative("low_tracking_time", self.low_tracking_time, "s")?;
        non_negative("low_shaping_rate", self.low_shaping_rate, "rev/min/s")?;
        non_negative("low_model_time_constant", self.low_model_time_constant, "s")?;
        non_negative("low_play", self.low_play, "counts")?;
        non_negative(
            "low_transfer_time_constant",
            self.low_transfer_time_constant,
            "s",
        )?;
        let low = self.low_config()?;
        let points = usize::try_from(self.ff_points).unwrap_or(0);
        let feed_forward = FeedForward::new(&self.ff_speed, &self.ff_count, points)?;
        let medium = self.medium_law()?;
        let high = self.high_law()?;
        Ok(Checked {
            feed_forward,
            low,
            medium,
            high,
        })
    }
}

/// The parameters in the form the controller runs them, once checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checked {
    /// The feed-forward table.
    pub feed_forward: FeedForward,
    /// The low region's configuration.
    pub low: LowConfig,
    /// The medium region's law.
    pub medium: RstLaw,
    /// The high region's law.
    pub high: RstLaw,
}

/// The speed controller: parameters plus state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    params: ControllerParams,
    checked: Checked,
    scheduler: Scheduler,
    /// Direction of the mirrored loop: +1 forward, -1 reverse.
    sign: f64,
    /// Speeds, set-points and commands in the loop's direction.
    history: History,
    /// The low region's controller.
    low: LowController,
    /// Last command, counts (signed).
    command: f64,
    /// Whether the last update changed region.
    switched: bool,
    /// Whether the loop is running (false at rest and after a direction change).
    running: bool,
    /// Whether the last command sat on `command_min` or `command_max`.
    #[serde(default)]
    clamped: bool,
    /// Whether the last update changed `clamped`.
    #[serde(default)]
    clamp_changed: bool,
}

impl Controller {
    /// The controller at rest; an error names the first invalid parameter.
    pub fn new(params: &ControllerParams) -> Result<Controller, String> {
        let checked = params.validate()?;
        Ok(Controller {
            params: params.clone(),
            checked,
            scheduler: Scheduler::new(),
            sign: 1.0,
            history: History::new(),
            low: LowController::new(),
            command: 0.0,
            switched: false,
            running: false,
            clamped: false,
            clamp_changed: false,
        })
    }

    /// The parameters the controller was built with.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Sample period, s.
    pub fn sample_period(&self) -> f64 {
        self.params.sample_period
    }

    /// One sample: reads set-point (rev/min) and measured ADC counts, returns the DAC command.
    pub fn update(&mut self, setpoint: f64, measured_adc: f64) -> f64 {
        let p = &self.params;
        let measured = (measured_adc - p.adc_offset) / p.adc_per_rpm;
        // A missing reading repeats the last one.
        let measured = if measured.is_finite() {
            measured
        } else {
            self.sign * self.history.y[0]
        };
        let setpoint = if setpoint.is_finite() { setpoint } else { 0.0 };
        let previous = self.scheduler.region();
        let sched = p.scheduler_config();

        if setpoint.abs() < p.stop_speed {
            // Stop: no command, controller back at rest (keeps its direction).
            self.history
                .push_measurement(self.sign * measured, self.sign * setpoint);
            self.low = LowController::new();
            self.history.clear_commands();
            self.running = false;
            self.command = 0.0;
            self.switched = self.scheduler.update(&sched, 0.0) != previous;
            self.clamp_changed = self.clamped;
            self.clamped = false;
            return 0.0;
        }

        let sign = setpoint.signum();
        if sign != self.sign {
            // Direction change: restart in the mirrored frame from a zero command.
            self.sign = sign;
            self.history.mirror();
            self.low = LowController::new();
            self.history.clear_commands();
            self.running = false;
        }
        let y0 = sign * measured;
        let r = setpoint.abs();
        self.history.push_measurement(y0, r);
        let v = if p.schedule_variable == 1 { y0 } else { r };
        let region = self.scheduler.update(&sched, v);
        self.switched = region != previous;

        let u1 = self.history.u[0];
        let c = &self.checked;
        let u = match region {
            1 => {
                if !self.running {
                    self.low.reset(y0);
                } else if self.switched {
                    self.low.take_over(&c.feed_forward, y0, u1);
                }
                self.low.update(&c.low, &c.feed_forward, r, y0)
            }
            _ => {
                let law = if region == 2 { &c.medium } else { &c.high };
                (u1 + law.increment(&self.history)).clamp(p.command_min, p.command_max)
            }
        };
        self.history.push_command(u);
        self.running = true;
        self.command = sign * u;
        let clamped = u >= p.command_max || u <= p.command_min;
        self.clamp_changed = clamped != self.clamped;
        self.clamped = clamped;
        self.command
    }

    /// Last command, DAC counts.
    pub fn command(&self) -> f64 {
        self.command
    }

    /// Active region: 1 low, 2 medium, 3 high.
    pub fn region(&self) -> i32 {
        self.scheduler.region()
    }

    /// Whether the last update switched region (for `logEvents`).
    pub fn switched(&self) -> bool {
        self.switched
    }

    /// `Some(true)` when the last update started clamping the command at `command_min` /
    /// `command_max`, `Some(false)` when it stopped, else `None` (for `logEvents`).
    pub fn clamp_changed(&self) -> Option<bool> {
        self.clamp_changed.then_some(self.clamped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn adc(speed: f64) -> f64 {
        800.0 + speed
    }

    #[test]
    fn default_laws_are_second_order_with_unit_static_gain() {
        let c = ControllerParams::default().validate().expect("valid");
        for law in [c.medium, c.high] {
            assert_eq!((law.nr, law.ns, law.t_from_s), (1, 2, true));
            assert!(law.s_sum() > 0.0);
        }
    }

    #[test]
    fn coefficients_above_the_degree_are_refused() {
        let mut p = ControllerParams::default();
        p.medium_s[3] = 0.5;
        let err = Controller::new(&p).expect_err("above ns");
        assert!(err.starts_with("parameter `medium_s3`"), "{err}");
        p.medium_ns = 3;
        assert!(Controller::new(&p).is_ok());
        p.high_r[1] = 0.1;
        assert!(
            Controller::new(&p)
                .expect_err("above nr")
                .starts_with("parameter `high_r2`")
        );
        p.high_nr = 2;
        p.high_nt = 9;
        assert!(
            Controller::new(&p)
                .expect_err("too high")
                .starts_with("parameter `high_nt`")
        );
    }

    #[test]
    fn a_higher_order_law_with_explicit_t_runs() {
        // The default law with T = S(1) written out as t0 and R' padded by a zero-degree
        // increase gives the same commands.
        let base = ControllerParams::default();
        let mut p = base.clone();
        p.medium_t_from_s = false;
        p.medium_t[0] = p.medium_s[..3].iter().sum();
        p.medium_nr = 4;
        p.medium_ns = 6;
        let mut a = Controller::new(&base).expect("valid");
        let mut b = Controller::new(&p).expect("valid");
        for k in 0..300 {
            let y = adc(f64::from(k) * 1.5);
            assert_eq!(a.update(450.0, y), b.update(450.0, y), "sample {k}");
        }
    }

    #[test]
    fn schedules_on_the_set_point_with_hysteresis() {
        let mut c = Controller::new(&ControllerParams::default()).expect("valid");
        c.update(200.0, adc(0.0));
        assert_eq!((c.region(), c.switched()), (1, false));
        c.update(450.0, adc(200.0));
        assert_eq!((c.region(), c.switched()), (2, true));
        c.update(450.0, adc(210.0));
        assert_eq!((c.region(), c.switched()), (2, false));
        c.update(387.0, adc(300.0));
        assert_eq!(c.region(), 2, "inside the band: stays");
        c.update(620.0, adc(400.0));
        assert_eq!((c.region(), c.switched()), (3, true));
        c.update(100.0, adc(600.0));
        assert_eq!((c.region(), c.switched()), (1, true));
    }

    #[test]
    fn can_schedule_on_the_measured_speed() {
        let p = ControllerParams {
            schedule_variable: 1,
            ..ControllerParams::default()
        };
        let mut c = Controller::new(&p).expect("valid");
        c.update(620.0, adc(200.0));
        assert_eq!(c.region(), 1);
        c.update(620.0, adc(450.0));
        assert_eq!(c.region(), 2);
        c.update(620.0, adc(600.0));
        assert_eq!(c.region(), 3);
    }

    #[test]
    fn negative_set_points_mirror_the_command() {
        let mut fwd = Controller::new(&ControllerParams::default()).expect("valid");
        let mut rev = Controller::new(&ControllerParams::default()).expect("valid");
        for k in 0..400 {
            let sp = if k < 200 { 300.0 } else { 500.0 };
            let y = f64::from(k * 13 / 10);
            let a = fwd.update(sp, adc(y));
            let b = rev.update(-sp, adc(-y));
            assert_eq!(a, -b, "sample {k}");
            assert!(a > 0.0);
        }
        assert_eq!(fwd.region(), rev.region());
    }

    #[test]
    fn stops_below_the_stop_speed_and_clamps_the_output() {
        let p = ControllerParams::default();
        let mut c = Controller::new(&p).expect("valid");
        let mut changes = Vec::new();
        for _ in 0..500 {
            let u = c.update(5000.0, adc(0.0));
            assert!((p.command_min..=p.command_max).contains(&u), "{u}");
            changes.extend(c.clamp_changed());
        }
        assert_eq!(c.command(), p.command_max);
        assert_eq!(changes, [true], "clamping starts once and is reported once");
        assert_eq!(c.update(0.0, adc(100.0)), 0.0);
        assert_eq!(c.clamp_changed(), Some(false), "stopping ends the clamping");
        assert_eq!(c.update(0.5, adc(100.0)), 0.0);
        // Non-finite inputs are not propagated.
        let u = c.update(f64::NAN, f64::NAN);
        assert_eq!(u, 0.0);
        assert!(c.update(200.0, f64::INFINITY).is_finite());
    }

    #[test]
    fn integral_does_not_wind_up_while_clamped() {
        let mut c = Controller::new(&ControllerParams::default()).expect("valid");
        // Unreachable set-point with the motor stuck at 700 rev/min: clamped at the maximum.
        for _ in 0..2000 {
            c.update(900.0, adc(700.0));
        }
        assert_eq!(c.command(), 1500.0);
        // The set-point drops below the speed: the command leaves the limit at once.
        let u = c.update(600.0, adc(700.0));
        assert!(u < 1500.0, "{u}");
    }

    #[test]
    fn defaults_lie_inside_their_declared_ranges() {
        use crate::control::servo::ServoParams;
        use crate::params::ParamSet;
        fn check<P: ParamSet>() {
            let d = P::default();
            for (i, info) in P::INFO.iter().enumerate() {
                let v = d.get(i);
                assert!(v >= info.min && v <= info.max, "{} = {v}", info.name);
                assert!(info.description.trim().ends_with('.'), "{}", info.name);
            }
        }
        check::<ControllerParams>();
        check::<ServoParams>();
    }

    #[test]
    fn invalid_parameters_name_the_first_offender() {
        let d = ControllerParams::default;
        let err = |p: ControllerParams| Controller::new(&p).expect_err("must be rejected");
        assert!(
            err(ControllerParams {
                sample_period: 0.0,
                ..d()
            })
            .starts_with("parameter `sample_period`")
        );
        assert!(
            err(ControllerParams {
                command_max: 0.0,
                ..d()
            })
            .starts_with("parameter `command_max`")
        );
        assert!(
            err(ControllerParams {
                schedule_variable: 2,
                ..d()
            })
            .starts_with("parameter `schedule_variable`")
        );
        let overlap = ControllerParams {
            medium_high_boundary: 395.0,
            ..d()
        };
        assert!(err(overlap).starts_with("parameter `medium_high_boundary`"));
        assert!(
            err({
                let mut p = d();
                p.ff_count[3] = 100.0;
                p
            })
            .starts_with("parameter `ff_count4`")
        );
        assert!(
            err({
                let mut p = d();
                p.high_s[0] = -10.0;
                p
            })
            .starts_with("parameter `high_s0`")
        );
        assert!(
            err(ControllerParams {
                low_antiwindup: 2,
                low_tracking_time: 0.0,
                ..d()
            })
            .starts_with("parameter `low_tracking_time`")
        );
        assert!(
            err(ControllerParams {
                low_ki: -1.0,
                ..d()
            })
            .starts_with("parameter `low_ki`")
        );
        assert!(Controller::new(&d()).is_ok());
    }

    #[test]
    fn state_round_trips_through_serde() {
        let mut c = Controller::new(&ControllerParams::default()).expect("valid");
        for k in 0..50 {
            c.update(450.0, adc(f64::from(k) * 5.0));
        }
        let json = serde_json::to_string(&c).expect("serialises");
        let mut d: Controller = serde_json::from_str(&json).expect("deserialises");
        assert_eq!(c, d);
        for k in 0..50 {
            let y = adc(250.0 + f64::from(k) * 3.0);
            assert_eq!(c.update(620.0, y).to_bits(), d.update(620.0, y).to_bits());
        }
    }
}
