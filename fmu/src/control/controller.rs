//! The gain-scheduled speed controller (brief section 6): three local controllers (low: PI
//! with anti-windup on a feed-forward from the inverse static map; medium and high:
//! incremental RST pole-placement laws), a scheduler with hysteresis, bumpless transfer and
//! an output clamped to the DAC limits. Negative set-points mirror the loop.

use super::feedforward::{FF_LEN, FeedForward};
use super::low::{LowConfig, LowController};
use super::pi::PiConfig;
use super::rst::RstCoefficients;
use super::scheduler::{Scheduler, SchedulerConfig};
use crate::params::{finite, non_negative};
use serde::{Deserialize, Serialize};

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
        /// Low region: largest rate of the set-point fed to the feed-forward (0: no limit).
        low_shaping_rate: f64 = 1500.0, "rev/min/s", [0.0, 1.0e6];
        /// Low region: time constant of the expected response the PI compares the speed with.
        low_model_time_constant: f64 = 0.4, "s", [0.0, 100.0];
        /// Low region: time constant with which the offset taken over at a switch fades.
        low_transfer_time_constant: f64 = 0.1, "s", [0.0, 100.0];
        /// Low region: width of the valve play the output inverts (0: none).
        low_play: f64 = 10.0, "count", [0.0, 1000.0];
        /// Feed-forward table, point 1: speed.
        ff_speed1: f64 = 0.0, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 2: speed.
        ff_speed2: f64 = 95.0, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 3: speed.
        ff_speed3: f64 = 210.0, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 4: speed.
        ff_speed4: f64 = 315.0, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 5: speed.
        ff_speed5: f64 = 382.5, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 6: speed.
        ff_speed6: f64 = 465.0, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 7: speed.
        ff_speed7: f64 = 540.0, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 8: speed.
        ff_speed8: f64 = 680.0, "rev/min", [0.0, 1.0e4];
        /// Feed-forward table, point 1: command.
        ff_count1: f64 = 731.0, "count", [0.0, 4095.0];
        /// Feed-forward table, point 2: command.
        ff_count2: f64 = 745.0, "count", [0.0, 4095.0];
        /// Feed-forward table, point 3: command.
        ff_count3: f64 = 780.0, "count", [0.0, 4095.0];
        /// Feed-forward table, point 4: command.
        ff_count4: f64 = 830.0, "count", [0.0, 4095.0];
        /// Feed-forward table, point 5: command.
        ff_count5: f64 = 885.0, "count", [0.0, 4095.0];
        /// Feed-forward table, point 6: command.
        ff_count6: f64 = 995.0, "count", [0.0, 4095.0];
        /// Feed-forward table, point 7: command.
        ff_count7: f64 = 1095.0, "count", [0.0, 4095.0];
        /// Feed-forward table, point 8: command.
        ff_count8: f64 = 1295.0, "count", [0.0, 4095.0];
        /// Medium region RST: coefficient r1 of R = (1 - q^-1)(1 + r1 q^-1).
        medium_r1: f64 = -0.752_414_275_209_201_8, "", [-1.0e3, 1.0e3];
        /// Medium region RST: coefficient s0 of S.
        medium_s0: f64 = 3.150_559_141_033_74, "count/(rev/min)", [-1.0e6, 1.0e6];
        /// Medium region RST: coefficient s1 of S.
        medium_s1: f64 = -5.563_277_288_913_921_5, "count/(rev/min)", [-1.0e6, 1.0e6];
        /// Medium region RST: coefficient s2 of S.
        medium_s2: f64 = 2.431_071_476_057_841, "count/(rev/min)", [-1.0e6, 1.0e6];
        /// High region RST: coefficient r1 of R = (1 - q^-1)(1 + r1 q^-1).
        high_r1: f64 = -0.842_120_002_784_281_6, "", [-1.0e3, 1.0e3];
        /// High region RST: coefficient s0 of S.
        high_s0: f64 = 1.342_546_497_427_199, "count/(rev/min)", [-1.0e6, 1.0e6];
        /// High region RST: coefficient s1 of S.
        high_s1: f64 = -2.555_934_848_877_006, "count/(rev/min)", [-1.0e6, 1.0e6];
        /// High region RST: coefficient s2 of S.
        high_s2: f64 = 1.219_166_987_999_757_8, "count/(rev/min)", [-1.0e6, 1.0e6];
    }
}

impl ControllerParams {
    /// The feed-forward table's speeds, rev/min.
    pub fn ff_speeds(&self) -> [f64; FF_LEN] {
        [
            self.ff_speed1,
            self.ff_speed2,
            self.ff_speed3,
            self.ff_speed4,
            self.ff_speed5,
            self.ff_speed6,
            self.ff_speed7,
            self.ff_speed8,
        ]
    }

    /// The feed-forward table's commands, counts.
    pub fn ff_counts(&self) -> [f64; FF_LEN] {
        [
            self.ff_count1,
            self.ff_count2,
            self.ff_count3,
            self.ff_count4,
            self.ff_count5,
            self.ff_count6,
            self.ff_count7,
            self.ff_count8,
        ]
    }

    /// The medium region's RST coefficients.
    pub fn medium_rst(&self) -> RstCoefficients {
        RstCoefficients {
            r1: self.medium_r1,
            s0: self.medium_s0,
            s1: self.medium_s1,
            s2: self.medium_s2,
        }
    }

    /// The high region's RST coefficients.
    pub fn high_rst(&self) -> RstCoefficients {
        RstCoefficients {
            r1: self.high_r1,
            s0: self.high_s0,
            s1: self.high_s1,
            s2: self.high_s2,
        }
    }

    /// Writes the medium region's RST coefficients (e.g. from a pole-placement design).
    pub fn set_medium_rst(&mut self, c: &RstCoefficients) {
        (
            self.medium_r1,
            self.medium_s0,
            self.medium_s1,
            self.medium_s2,
        ) = (c.r1, c.s0, c.s1, c.s2);
    }

    /// Writes the high region's RST coefficients (e.g. from a pole-placement design).
    pub fn set_high_rst(&mut self, c: &RstCoefficients) {
        (self.high_r1, self.high_s0, self.high_s1, self.high_s2) = (c.r1, c.s0, c.s1, c.s2);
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

    /// The low region's PI gains and the output limits.
    pub fn pi_config(&self) -> PiConfig {
        PiConfig {
            kp: self.low_kp,
            ki: self.low_ki,
            ts: self.sample_period,
            min: self.command_min,
            max: self.command_max,
        }
    }

    /// The low region's controller configuration.
    pub fn low_config(&self) -> LowConfig {
        LowConfig {
            pi: self.pi_config(),
            shaping_rate: self.low_shaping_rate,
            model_time_constant: self.low_model_time_constant,
            play: self.low_play,
            transfer_time_constant: self.low_transfer_time_constant,
        }
    }

    /// Checks every parameter; an error names the first invalid one and what would be right.
    pub fn validate(&self) -> Result<FeedForward, String> {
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
        non_negative("low_shaping_rate", self.low_shaping_rate, "rev/min/s")?;
        non_negative("low_model_time_constant", self.low_model_time_constant, "s")?;
        non_negative("low_play", self.low_play, "counts")?;
        non_negative(
            "low_transfer_time_constant",
            self.low_transfer_time_constant,
            "s",
        )?;
        let ff = FeedForward::new(self.ff_speeds(), self.ff_counts())?;
        for (region, c) in [("medium", self.medium_rst()), ("high", self.high_rst())] {
            for (name, v) in [("r1", c.r1), ("s0", c.s0), ("s1", c.s1), ("s2", c.s2)] {
                finite(&format!("{region}_{name}"), v)?;
            }
            if c.s_sum() <= 0.0 {
                return Err(format!(
                    "parameter `{region}_s0`: S(1) = s0 + s1 + s2 = {} must be greater than 0 \
                     (it is the integral gain)",
                    c.s_sum()
                ));
            }
        }
        Ok(ff)
    }
}

/// The speed controller: parameters plus state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    params: ControllerParams,
    feed_forward: FeedForward,
    scheduler: Scheduler,
    /// Direction of the mirrored loop: +1 forward, -1 reverse.
    sign: f64,
    /// Measured speed in the loop's direction, rev/min: y(t), y(t-1), y(t-2).
    y: [f64; 3],
    /// The low region's controller.
    low: LowController,
    /// Command magnitudes, counts: u(t-1), u(t-2).
    u: [f64; 2],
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
        let feed_forward = params.validate()?;
        Ok(Controller {
            params: params.clone(),
            feed_forward,
            scheduler: Scheduler::new(),
            sign: 1.0,
            y: [0.0; 3],
            low: LowController::new(),
            u: [0.0; 2],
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
            self.sign * self.y[0]
        };
        let setpoint = if setpoint.is_finite() { setpoint } else { 0.0 };
        let previous = self.scheduler.region();
        let sched = p.scheduler_config();

        if setpoint.abs() < p.stop_speed {
            // Stop: no command, controller back at rest (keeps its direction).
            self.y = [self.sign * measured, self.y[0], self.y[1]];
            self.low = LowController::new();
            self.u = [0.0; 2];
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
            self.y = self.y.map(|y| -y);
            self.low = LowController::new();
            self.u = [0.0; 2];
            self.running = false;
        }
        let y0 = sign * measured;
        self.y = [y0, self.y[0], self.y[1]];
        let r = setpoint.abs();
        let v = if p.schedule_variable == 1 { y0 } else { r };
        let region = self.scheduler.update(&sched, v);
        self.switched = region != previous;

        let (u1, du1) = (self.u[0], self.u[0] - self.u[1]);
        let u = match region {
            1 => {
                let cfg = p.low_config();
                if !self.running {
                    self.low.reset(y0);
                } else if self.switched {
                    self.low.take_over(&self.feed_forward, y0, u1);
                }
                self.low.update(&cfg, &self.feed_forward, r, y0)
            }
            _ => {
                let c = if region == 2 {
                    p.medium_rst()
                } else {
                    p.high_rst()
                };
                (u1 + c.increment(r, self.y, du1)).clamp(p.command_min, p.command_max)
            }
        };
        self.u = [u, u1];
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
    use super::super::rst::{HIGH_DESIGN, HIGH_MODEL, MEDIUM_DESIGN, MEDIUM_MODEL};
    use super::super::rst::{desired_polynomial, pole_placement};
    use super::*;

    fn adc(speed: f64) -> f64 {
        800.0 + speed
    }

    #[test]
    fn default_rst_coefficients_are_the_pole_placement_design() {
        let p = ControllerParams::default();
        for (got, model, (wn, zeta, aux)) in [
            (p.medium_rst(), MEDIUM_MODEL, MEDIUM_DESIGN),
            (p.high_rst(), HIGH_MODEL, HIGH_DESIGN),
        ] {
            let want = pole_placement(&model, desired_polynomial(wn, zeta, aux, p.sample_period))
                .expect("coprime");
            for (a, b) in [
                (got.r1, want.r1),
                (got.s0, want.s0),
                (got.s1, want.s1),
                (got.s2, want.s2),
            ] {
                assert!((a - b).abs() < 1.0e-9 * b.abs().max(1.0), "{a} vs {b}");
            }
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
            err(ControllerParams {
                ff_count4: 100.0,
                ..d()
            })
            .starts_with("parameter `ff_count4`")
        );
        assert!(
            err(ControllerParams {
                high_s0: -10.0,
                ..d()
            })
            .starts_with("parameter `high_s0`")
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
