//! The closed loop: the plant and the speed controller, the controller sampling on every
//! `ratio`-th point of the plant's internal grid (ratio = sample period / internal step).

use super::controller::{Controller, ControllerParams};
use crate::physics::plant::{Plant, PlantEvents, PlantInputs, PlantOutputs, PlantParams};
use serde::{Deserialize, Serialize};

crate::param_set! {
    /// Constants of the closed loop beyond those of the plant and the controller.
    pub struct ServoParams {
        /// Supply pressure feeding the valve (gauge).
        supply_pressure: f64 = 4.5, "bar", [0.0, 100.0];
    }
}

/// Plant and controller in one loop: the controller samples every `ratio` plant steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Servo {
    /// The plant.
    pub plant: Plant,
    /// The controller.
    pub controller: Controller,
    ratio: u64,
    supply_pressure: f64,
}

impl Servo {
    /// The loop at rest with the default [`ServoParams`]; the sample period must be a whole
    /// multiple of the plant step.
    pub fn new(plant: &PlantParams, controller: &ControllerParams) -> Result<Servo, String> {
        Servo::with_params(plant, controller, &ServoParams::default())
    }

    /// The loop at rest with explicit servo parameters.
    pub fn with_params(
        plant: &PlantParams,
        controller: &ControllerParams,
        servo: &ServoParams,
    ) -> Result<Servo, String> {
        let plant = Plant::new(plant)?;
        let controller = Controller::new(controller)?;
        if !(servo.supply_pressure.is_finite() && servo.supply_pressure >= 0.0) {
            return Err(format!(
                "parameter `supply_pressure`: {} bar must be finite and >= 0 (the rig: 4.5 bar)",
                servo.supply_pressure
            ));
        }
        let ratio = controller.sample_period() / plant.internal_step();
        let whole = ratio.round();
        if whole < 1.0 || (ratio - whole).abs() > 1.0e-6 * whole {
            return Err(format!(
                "parameter `sample_period`: {} s must be a whole multiple (>= 1) of the plant's \
                 internal_step ({} s); ratio {ratio}",
                controller.sample_period(),
                plant.internal_step()
            ));
        }
        Ok(Servo {
            plant,
            controller,
            ratio: whole as u64,
            supply_pressure: servo.supply_pressure,
        })
    }

    /// The plant's internal step.
    pub fn internal_step(&self) -> f64 {
        self.plant.internal_step()
    }

    /// Plant steps per controller sample.
    pub fn ratio(&self) -> u64 {
        self.ratio
    }

    /// Whether the controller samples at the start of internal grid point `k`.
    pub fn samples_at(&self, k: u64) -> bool {
        k.is_multiple_of(self.ratio)
    }

    /// Advances by `h`; `grid_index` is `Some(k)` when the step starts on internal grid point k.
    /// Returns whether the controller sampled, and the plant's events.
    pub fn step(
        &mut self,
        setpoint: f64,
        load_torque: f64,
        h: f64,
        grid_index: Option<u64>,
    ) -> (bool, PlantEvents) {
        let sampled = grid_index.is_some_and(|k| self.samples_at(k));
        if sampled {
            let adc = self.plant.outputs().adc_speed;
            self.controller.update(setpoint, adc);
        }
        let inputs = PlantInputs {
            valve_command: self.controller.command(),
            load_torque,
            supply_pressure: self.supply_pressure,
        };
        (sampled, self.plant.step(&inputs, h))
    }

    /// Plant outputs.
    pub fn outputs(&self) -> PlantOutputs {
        self.plant.outputs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 1.0e-3;

    /// What one set-point segment of a closed-loop run did.
    #[derive(Debug)]
    struct Segment {
        /// Time after the set-point change after which the speed stays in the band, s.
        settle: f64,
        /// Largest excursion beyond the set-point in the direction of the step, % of the step.
        overshoot: f64,
        /// Largest command change from one sample to the next at a region switch and the ten
        /// samples after it, counts.
        switch_jump: f64,
        /// Largest command change from one sample to the next anywhere, counts.
        max_jump: f64,
        /// Speed at the end, rev/min.
        last: f64,
    }

    /// Runs the servo at `setpoint` for `seconds` from grid point `k`; `band` is the relative
    /// settling band and `from` the previous set-point.
    fn segment(
        s: &mut Servo,
        k: &mut u64,
        from: f64,
        setpoint: f64,
        seconds: f64,
        band: f64,
    ) -> Segment {
        let n = (seconds / H).round() as u64;
        let mut speeds = Vec::new();
        let (mut switch_jump, mut max_jump) = (0.0f64, 0.0f64);
        let mut after_switch = None;
        let mut last_command = s.controller.command();
        for _ in 0..n {
            s.step(setpoint, 0.0, H, Some(*k));
            if s.samples_at(*k) {
                let jump = (s.controller.command() - last_command).abs();
                if s.controller.switched() {
                    after_switch = Some(0);
                }
                if let Some(j) = after_switch {
                    switch_jump = switch_jump.max(jump);
                    after_switch = (j < 10).then_some(j + 1);
                }
                max_jump = max_jump.max(jump);
                last_command = s.controller.command();
            }
            *k += 1;
            speeds.push(s.outputs().speed);
        }
        let tol = band * setpoint.abs();
        let settle = speeds
            .iter()
            .rposition(|w| (w - setpoint).abs() > tol)
            .map_or(0.0, |i| (i + 1) as f64 * H);
        let dir = (setpoint - from).signum();
        let beyond = speeds
            .iter()
            .map(|w| dir * (w - setpoint))
            .fold(f64::MIN, f64::max);
        let overshoot = 100.0 * beyond.max(0.0) / (setpoint - from).abs();
        Segment {
            settle,
            overshoot,
            switch_jump,
            max_jump,
            last: speeds[speeds.len() - 1],
        }
    }

    fn servo() -> Servo {
        Servo::new(&PlantParams::default(), &ControllerParams::default()).expect("valid")
    }

    #[test]
    fn set_points_in_each_region_settle_within_3_s_without_overshoot_or_bumps() {
        let mut s = servo();
        let mut k = 0;
        let mut from = 0.0;
        for (sp, band, region) in [
            (200.0, 0.05, 1),
            (450.0, 0.02, 2),
            (620.0, 0.02, 3),
            (200.0, 0.05, 1),
        ] {
            let seg = segment(&mut s, &mut k, from, sp, 5.0, band);
            assert_eq!(s.controller.region(), region);
            assert!(seg.settle <= 3.0, "{sp} rev/min: {seg:?}");
            assert!(seg.overshoot < 15.0, "{sp} rev/min: {seg:?}");
            assert!(seg.switch_jump <= 50.0, "{sp} rev/min: {seg:?}");
            if from > 0.0 {
                // Once running, the command is smooth everywhere, not only at switches.
                assert!(seg.max_jump <= 50.0, "{sp} rev/min: {seg:?}");
            }
            assert!((seg.last - sp).abs() <= band * sp, "{sp} rev/min: {seg:?}");
            from = sp;
        }
    }

    #[test]
    fn scheduling_on_the_measured_speed_also_settles_without_bumps() {
        let c = ControllerParams {
            schedule_variable: 1,
            ..ControllerParams::default()
        };
        let mut s = Servo::new(&PlantParams::default(), &c).expect("valid");
        let mut k = 0;
        let mut from = 0.0;
        for (sp, band) in [(200.0, 0.05), (450.0, 0.02), (620.0, 0.02), (300.0, 0.05)] {
            let seg = segment(&mut s, &mut k, from, sp, 5.0, band);
            assert!(seg.settle <= 3.0, "{sp} rev/min: {seg:?}");
            assert!(seg.overshoot < 15.0, "{sp} rev/min: {seg:?}");
            assert!(seg.switch_jump <= 50.0, "{sp} rev/min: {seg:?}");
            assert!((seg.last - sp).abs() <= band * sp, "{sp} rev/min: {seg:?}");
            from = sp;
        }
    }

    #[test]
    fn recovers_from_a_long_saturation_without_windup() {
        let mut s = servo();
        let mut k = 0;
        segment(&mut s, &mut k, 0.0, 450.0, 4.0, 0.02);
        let sat = segment(&mut s, &mut k, 450.0, 900.0, 5.0, 0.02);
        assert!(
            sat.last < 800.0,
            "900 rev/min must be out of reach: {sat:?}"
        );
        assert_eq!(
            s.controller.command(),
            ControllerParams::default().command_max
        );
        let back = segment(&mut s, &mut k, sat.last, 450.0, 5.0, 0.02);
        assert!(back.overshoot < 15.0, "{back:?}");
        assert!(back.settle <= 3.0, "{back:?}");
        assert!(back.switch_jump <= 50.0, "{back:?}");
    }

    #[test]
    fn reverse_set_points_mirror_the_loop() {
        let mut fwd = servo();
        let mut rev = servo();
        for k in 0..4000 {
            fwd.step(450.0, 0.0, H, Some(k));
            rev.step(-450.0, 0.0, H, Some(k));
        }
        assert_eq!(fwd.outputs().speed, -rev.outputs().speed);
        assert_eq!(fwd.controller.command(), -rev.controller.command());
    }

    #[test]
    fn controller_samples_only_on_its_grid_points() {
        let mut s = servo();
        assert_eq!(s.ratio(), 10);
        let mut last = s.controller.command();
        for k in 0..300u64 {
            s.step(450.0, 0.0, H, Some(k));
            let now = s.controller.command();
            if now != last {
                assert_eq!(k % 10, 0, "command changed off the sample grid at {k}");
            }
            last = now;
        }
        // A shortened step off the grid does not sample.
        let before = s.controller.clone();
        s.step(620.0, 0.0, 0.4 * H, None);
        assert_eq!(s.controller, before);
    }

    #[test]
    fn runs_are_deterministic_and_snapshots_restore_bit_exactly() {
        let run = || {
            let mut s = servo();
            for k in 0..3000 {
                s.step(if k < 1500 { 200.0 } else { 620.0 }, 0.0, H, Some(k));
            }
            s
        };
        assert_eq!(run(), run());
        let mut a = servo();
        for k in 0..1234 {
            a.step(450.0, 0.0, H, Some(k));
        }
        let mut b: Servo = serde_json::from_str(&serde_json::to_string(&a).expect("serialises"))
            .expect("deserialises");
        assert_eq!(a, b);
        for k in 1234..3000 {
            a.step(620.0, 0.1, H, Some(k));
            b.step(620.0, 0.1, H, Some(k));
        }
        assert_eq!(a, b);
    }

    #[test]
    fn sample_period_must_be_a_whole_number_of_plant_steps() {
        let c = ControllerParams {
            sample_period: 0.0105,
            ..ControllerParams::default()
        };
        let err = Servo::new(&PlantParams::default(), &c).expect_err("not whole");
        assert!(err.starts_with("parameter `sample_period`"), "{err}");
        let c = ControllerParams {
            sample_period: 0.0005,
            ..ControllerParams::default()
        };
        assert!(Servo::new(&PlantParams::default(), &c).is_err());
        let low = ServoParams {
            supply_pressure: -1.0,
        };
        let err = Servo::with_params(&PlantParams::default(), &ControllerParams::default(), &low)
            .expect_err("negative supply");
        assert!(err.starts_with("parameter `supply_pressure`"));
    }

    #[test]
    fn supply_pressure_limits_the_top_speed() {
        let weak = ServoParams {
            supply_pressure: 2.0,
        };
        let mut s =
            Servo::with_params(&PlantParams::default(), &ControllerParams::default(), &weak)
                .expect("valid");
        for k in 0..5000 {
            s.step(620.0, 0.0, H, Some(k));
            assert!(s.outputs().valve_pressure <= 2.0 + 1e-12);
        }
        assert!(s.outputs().speed < 500.0);
    }
}
