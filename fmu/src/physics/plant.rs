//! The air-motor plant: DAC, valve with play and lag, H-bridge, port chambers, rotor with
//! stick-slip friction, F2V and ADC composed into one deterministic, fixed-step model. Every
//! physical constant is a field of [`PlantParams`].

use super::chamber::{ChamberConfig, Chambers, FlowPath};
use super::dac;
use super::hbridge::HBridge;
use super::noise::GaussianNoise;
use super::rotor::{Rotor, RotorConfig, RotorEvent};
use super::sensors::{F2v, SensorConfig};
use super::valve::{self, Play, TABLE_LEN, ValveTable};
use super::{BAR, RPM_PER_RAD_S};
use crate::params::{finite, non_negative, positive};
use serde::{Deserialize, Serialize};

crate::param_set! {
    /// Every physical constant of the plant, valve and sensors.
    pub struct PlantParams {
        /// Internal integration step.
        internal_step: f64 = 1.0e-3, "s", [1.0e-6, 0.01];
        /// Largest DAC command magnitude (12-bit converter).
        dac_limit: f64 = 4095.0, "count", [1.0, 1.0e6];
        /// Width of the valve's play (backlash) on the command magnitude.
        valve_play: f64 = 10.0, "count", [0.0, 1000.0];
        /// Command magnitude up to which the valve gives no pressure.
        dead_band: f64 = 700.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 1: command.
        valve_x1: f64 = 745.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 2: command.
        valve_x2: f64 = 780.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 3: command.
        valve_x3: f64 = 830.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 4: command.
        valve_x4: f64 = 885.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 5: command.
        valve_x5: f64 = 995.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 6: command.
        valve_x6: f64 = 1095.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 7: command.
        valve_x7: f64 = 1295.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 8: command (flat beyond).
        valve_x8: f64 = 1500.0, "count", [0.0, 4095.0];
        /// Valve characteristic, point 1: static gauge pressure.
        valve_p1: f64 = 0.7322, "bar", [0.0, 100.0];
        /// Valve characteristic, point 2: static gauge pressure.
        valve_p2: f64 = 1.0931, "bar", [0.0, 100.0];
        /// Valve characteristic, point 3: static gauge pressure.
        valve_p3: f64 = 1.521, "bar", [0.0, 100.0];
        /// Valve characteristic, point 4: static gauge pressure.
        valve_p4: f64 = 1.8526, "bar", [0.0, 100.0];
        /// Valve characteristic, point 5: static gauge pressure.
        valve_p5: f64 = 2.3291, "bar", [0.0, 100.0];
        /// Valve characteristic, point 6: static gauge pressure.
        valve_p6: f64 = 2.8429, "bar", [0.0, 100.0];
        /// Valve characteristic, point 7: static gauge pressure.
        valve_p7: f64 = 4.0658, "bar", [0.0, 100.0];
        /// Valve characteristic, point 8: static gauge pressure.
        valve_p8: f64 = 4.4051, "bar", [0.0, 100.0];
        /// Time constant of the valve's pressure response.
        valve_time_constant: f64 = 0.06, "s", [0.0, 10.0];
        /// H-bridge dead time on a direction change, both ports venting.
        dead_time: f64 = 0.02, "s", [0.0, 1.0];
        /// ISO 6358 sonic conductance of the valve to port path.
        valve_conductance: f64 = 6.0e-9, "m3/(s.Pa)", [0.0, 1.0e-5];
        /// ISO 6358 sonic conductance of the port to exhaust path.
        exhaust_conductance: f64 = 1.6e-8, "m3/(s.Pa)", [0.0, 1.0e-5];
        /// ISO 6358 critical pressure ratio of both flow paths.
        critical_ratio: f64 = 0.3, "", [0.0, 1.0];
        /// Pressure ratio above which the flow is linearised (laminar) for stable integration.
        laminar_ratio: f64 = 0.995, "", [0.0, 1.0];
        /// Ambient (exhaust) pressure, absolute.
        ambient_pressure: f64 = 1.01325, "bar", [0.0, 10.0];
        /// Volume of each motor port chamber with its manifold and hose.
        chamber_volume: f64 = 5.0e-5, "m3", [0.0, 1.0];
        /// Motor displacement (torque per pressure difference).
        displacement: f64 = 5.0e-6, "m3/rad", [0.0, 1.0];
        /// Rotor inertia including the load.
        inertia: f64 = 6.0e-3, "kg.m2", [0.0, 100.0];
        /// Coulomb (kinetic) friction torque.
        coulomb_torque: f64 = 0.25, "N.m", [0.0, 100.0];
        /// Breakaway (static) friction torque, at least the Coulomb torque.
        breakaway_torque: f64 = 0.35, "N.m", [0.0, 100.0];
        /// Viscous friction coefficient.
        viscous_friction: f64 = 0.01, "N.m.s/rad", [0.0, 100.0];
        /// Quadratic drag coefficient.
        quadratic_drag: f64 = 1.26e-4, "N.m.s2/rad2", [0.0, 100.0];
        /// Time constant of the frequency-to-voltage converter.
        f2v_time_constant: f64 = 0.03, "s", [0.0, 10.0];
        /// Frequency-to-voltage converter gain.
        f2v_gain: f64 = 0.001_220_703_125, "V/(rev/min)", [-1.0, 1.0];
        /// A/D converter gain.
        adc_gain: f64 = 819.2, "count/V", [-1.0e6, 1.0e6];
        /// A/D converter reading at 0 V (shaft at rest).
        adc_offset: f64 = 800.0, "count", [0.0, 1.0e6];
        /// Largest A/D converter reading (12-bit converter).
        adc_max: f64 = 4095.0, "count", [1.0, 1.0e6];
        /// Whether measurement noise is added to the ADC reading.
        noise_enabled: bool = false, "", [f64::NEG_INFINITY, f64::INFINITY];
        /// Standard deviation of the ADC measurement noise.
        noise_sigma: f64 = 2.0, "count", [0.0, 1000.0];
        /// Seed of the measurement noise generator.
        noise_seed: i32 = 1, "", [-2147483648.0, 2147483647.0];
    }
}

impl PlantParams {
    /// The valve characteristic's abscissae, counts.
    pub fn valve_xs(&self) -> [f64; TABLE_LEN] {
        [
            self.valve_x1,
            self.valve_x2,
            self.valve_x3,
            self.valve_x4,
            self.valve_x5,
            self.valve_x6,
            self.valve_x7,
            self.valve_x8,
        ]
    }

    /// The valve characteristic's pressures, bar (gauge).
    pub fn valve_ps(&self) -> [f64; TABLE_LEN] {
        [
            self.valve_p1,
            self.valve_p2,
            self.valve_p3,
            self.valve_p4,
            self.valve_p5,
            self.valve_p6,
            self.valve_p7,
            self.valve_p8,
        ]
    }

    /// Replaces the valve characteristic's pressures (bar, gauge).
    pub fn set_valve_ps(&mut self, ps: [f64; TABLE_LEN]) {
        [
            self.valve_p1,
            self.valve_p2,
            self.valve_p3,
            self.valve_p4,
            self.valve_p5,
            self.valve_p6,
            self.valve_p7,
            self.valve_p8,
        ] = ps;
    }

    /// Replaces the valve characteristic's abscissae (counts).
    pub fn set_valve_xs(&mut self, xs: [f64; TABLE_LEN]) {
        [
            self.valve_x1,
            self.valve_x2,
            self.valve_x3,
            self.valve_x4,
            self.valve_x5,
            self.valve_x6,
            self.valve_x7,
            self.valve_x8,
        ] = xs;
    }

    /// Chamber geometry and flow paths in SI units.
    pub fn chamber_config(&self) -> ChamberConfig {
        let path = |conductance| FlowPath {
            conductance,
            critical_ratio: self.critical_ratio,
            laminar_ratio: self.laminar_ratio,
        };
        ChamberConfig {
            volume: self.chamber_volume,
            displacement: self.displacement,
            valve: path(self.valve_conductance),
            exhaust: path(self.exhaust_conductance),
            ambient: self.ambient_pressure * BAR,
        }
    }

    /// Rotor inertia and friction.
    pub fn rotor_config(&self) -> RotorConfig {
        RotorConfig {
            inertia: self.inertia,
            coulomb: self.coulomb_torque,
            breakaway: self.breakaway_torque,
            viscous: self.viscous_friction,
            quadratic: self.quadratic_drag,
        }
    }

    /// F2V and ADC scaling.
    pub fn sensor_config(&self) -> SensorConfig {
        SensorConfig {
            f2v_time_constant: self.f2v_time_constant,
            f2v_gain: self.f2v_gain,
            adc_gain: self.adc_gain,
            adc_offset: self.adc_offset,
            adc_max: self.adc_max,
        }
    }

    /// Checks every parameter; an error names the first invalid one and what would be right.
    pub fn validate(&self) -> Result<ValveTable, String> {
        positive("internal_step", self.internal_step, "s")?;
        positive("dac_limit", self.dac_limit, "counts")?;
        non_negative("valve_play", self.valve_play, "counts")?;
        let table = ValveTable::new(self.dead_band, self.valve_xs(), self.valve_ps())?;
        positive("valve_time_constant", self.valve_time_constant, "s")?;
        non_negative("dead_time", self.dead_time, "s")?;
        positive("valve_conductance", self.valve_conductance, "m3/(s.Pa)")?;
        positive("exhaust_conductance", self.exhaust_conductance, "m3/(s.Pa)")?;
        finite("critical_ratio", self.critical_ratio)?;
        if !(0.0..1.0).contains(&self.critical_ratio) {
            return Err(format!(
                "parameter `critical_ratio`: {} must lie in [0, 1) (typical valves: 0.2 to 0.5)",
                self.critical_ratio
            ));
        }
        finite("laminar_ratio", self.laminar_ratio)?;
        if !(self.laminar_ratio > self.critical_ratio && self.laminar_ratio < 1.0) {
            return Err(format!(
                "parameter `laminar_ratio`: {} must lie between critical_ratio ({}) and 1 \
                 (typically 0.99 to 0.999)",
                self.laminar_ratio, self.critical_ratio
            ));
        }
        positive("ambient_pressure", self.ambient_pressure, "bar")?;
        positive("chamber_volume", self.chamber_volume, "m3")?;
        positive("displacement", self.displacement, "m3/rad")?;
        positive("inertia", self.inertia, "kg.m2")?;
        non_negative("coulomb_torque", self.coulomb_torque, "N.m")?;
        finite("breakaway_torque", self.breakaway_torque)?;
        if self.breakaway_torque < self.coulomb_torque {
            return Err(format!(
                "parameter `breakaway_torque`: {} N.m is below coulomb_torque ({} N.m); static \
                 friction must be at least the kinetic friction",
                self.breakaway_torque, self.coulomb_torque
            ));
        }
        non_negative("viscous_friction", self.viscous_friction, "N.m.s/rad")?;
        non_negative("quadratic_drag", self.quadratic_drag, "N.m.s2/rad2")?;
        positive("f2v_time_constant", self.f2v_time_constant, "s")?;
        finite("f2v_gain", self.f2v_gain)?;
        finite("adc_gain", self.adc_gain)?;
        positive("adc_max", self.adc_max, "counts")?;
        finite("adc_offset", self.adc_offset)?;
        if !(0.0..=self.adc_max).contains(&self.adc_offset) {
            return Err(format!(
                "parameter `adc_offset`: {} counts must lie in [0, adc_max = {}]",
                self.adc_offset, self.adc_max
            ));
        }
        non_negative("noise_sigma", self.noise_sigma, "counts")?;
        // The internal step against the fastest dynamics.
        let h = self.internal_step;
        let fastest_lag = self.valve_time_constant.min(self.f2v_time_constant);
        if h > fastest_lag / 5.0 {
            return Err(format!(
                "parameter `internal_step`: {h} s is more than a fifth of the fastest lag \
                 ({fastest_lag} s); use at most {} s",
                fastest_lag / 5.0
            ));
        }
        let stiffness = self.chamber_config().stiffness();
        if h * stiffness > 1.0 {
            return Err(format!(
                "parameter `internal_step`: {h} s is too long for the chamber pressure dynamics \
                 (rate {stiffness:.1} 1/s from chamber_volume and the conductances); use at most \
                 {:.3e} s or a larger chamber_volume",
                1.0 / stiffness
            ));
        }
        let mech = self.viscous_friction / self.inertia;
        if h * mech > 0.5 {
            return Err(format!(
                "parameter `internal_step`: {h} s is too long for the rotor (viscous_friction / \
                 inertia = {mech:.1} 1/s); use at most {:.3e} s",
                0.5 / mech
            ));
        }
        Ok(table)
    }
}

/// Inputs of the plant at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// Signed DAC command, counts (sign: direction).
    pub valve_command: f64,
    /// External load torque on the shaft, N.m: positive against forward rotation, negative
    /// assisting it (the convention of [`super::rotor`]).
    pub load_torque: f64,
    /// Supply pressure, bar (gauge).
    pub supply_pressure: f64,
}

impl Default for PlantInputs {
    fn default() -> Self {
        PlantInputs {
            valve_command: 0.0,
            load_torque: 0.0,
            supply_pressure: DEFAULT_SUPPLY,
        }
    }
}

/// Default supply pressure of the rig, bar (gauge).
pub const DEFAULT_SUPPLY: f64 = 4.5;

/// Outputs of the plant at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// Shaft speed, rev/min, signed.
    pub speed: f64,
    /// ADC reading of the F2V voltage, counts.
    pub adc_speed: f64,
    /// F2V converter output, V.
    pub f2v_voltage: f64,
    /// Chamber pressure of the driving side, bar (gauge).
    pub chamber_pressure: f64,
    /// Valve (regulated) pressure before the H-bridge, bar (gauge).
    pub valve_pressure: f64,
    /// Signed command the DAC outputs (rounded, clamped), counts.
    pub dac_counts: f64,
    /// Motor torque from the port pressure difference, N.m, signed.
    pub motor_torque: f64,
    /// Air flow through the motor, normal litres per minute (ANR), signed.
    pub air_flow: f64,
}

/// Something worth a log line under `logEvents`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlantEvent {
    /// The rotor broke away from standstill.
    BreakAway,
    /// The rotor stuck (stopped).
    Stuck,
    /// The H-bridge switched direction.
    Reversal,
    /// The command's magnitude passed the DAC limit: the DAC clamps it.
    DacClamped,
    /// The command is back inside the DAC limit.
    DacInRange,
    /// The valve's pressure target passed the supply pressure: the valve is fully open.
    ValveSaturated,
    /// The valve's pressure target is below the supply pressure again.
    ValveUnsaturated,
}

impl PlantEvent {
    /// Every event, in the order they are reported within one step.
    pub const ALL: [PlantEvent; 7] = [
        PlantEvent::Reversal,
        PlantEvent::DacClamped,
        PlantEvent::DacInRange,
        PlantEvent::ValveSaturated,
        PlantEvent::ValveUnsaturated,
        PlantEvent::BreakAway,
        PlantEvent::Stuck,
    ];

    fn bit(self) -> u8 {
        1 << PlantEvent::ALL.iter().position(|&e| e == self).unwrap_or(0)
    }
}

/// The events of one step (several can happen in the same step).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PlantEvents(u8);

impl PlantEvents {
    /// Adds an event.
    pub fn push(&mut self, event: PlantEvent) {
        self.0 |= event.bit();
    }

    /// Whether `event` happened.
    pub fn contains(self, event: PlantEvent) -> bool {
        self.0 & event.bit() != 0
    }

    /// Whether nothing happened.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The events in [`PlantEvent::ALL`] order.
    pub fn iter(self) -> impl Iterator<Item = PlantEvent> {
        PlantEvent::ALL
            .into_iter()
            .filter(move |&e| self.contains(e))
    }

    /// Both steps' events.
    pub fn union(self, other: PlantEvents) -> PlantEvents {
        PlantEvents(self.0 | other.0)
    }
}

/// The plant: parameters plus state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    table: ValveTable,
    chamber_cfg: ChamberConfig,
    rotor_cfg: RotorConfig,
    sensor_cfg: SensorConfig,
    /// Last DAC output, counts (signed).
    dac: f64,
    play: Play,
    /// Valve pressure, Pa (gauge).
    p_valve: f64,
    bridge: HBridge,
    chambers: Chambers,
    rotor: Rotor,
    f2v: F2v,
    /// Last ADC reading, counts.
    adc: f64,
    /// Last motor air flow, ANR m3/s.
    motor_flow: f64,
    noise: GaussianNoise,
    /// Whether the DAC clamps the command (for the clamping events).
    #[serde(default)]
    dac_clamped: bool,
    /// Whether the valve's target is limited by the supply (for the saturation events).
    #[serde(default)]
    valve_saturated: bool,
}

impl Plant {
    /// The plant at rest; an error names the first invalid parameter.
    pub fn new(params: &PlantParams) -> Result<Plant, String> {
        let table = params.validate()?;
        let sensor_cfg = params.sensor_config();
        Ok(Plant {
            params: params.clone(),
            table,
            chamber_cfg: params.chamber_config(),
            rotor_cfg: params.rotor_config(),
            sensor_cfg,
            dac: 0.0,
            play: Play::new(),
            p_valve: 0.0,
            bridge: HBridge::new(),
            chambers: Chambers::new(),
            rotor: Rotor::new(),
            f2v: F2v::new(),
            adc: sensor_cfg.adc(0.0, 0.0),
            motor_flow: 0.0,
            noise: GaussianNoise::new(params.noise_seed),
            dac_clamped: false,
            valve_saturated: false,
        })
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// The internal step the FMU sub-steps with.
    pub fn internal_step(&self) -> f64 {
        self.params.internal_step
    }

    /// Advances by `h` (0 < h <= internal step) with inputs held.
    ///
    /// A longer `h` is split into internal steps (the events of all are returned); a
    /// non-positive or non-finite `h` does nothing.
    pub fn step(&mut self, inputs: &PlantInputs, h: f64) -> PlantEvents {
        if !(h.is_finite() && h > 0.0) {
            return PlantEvents::default();
        }
        let hi = self.params.internal_step;
        if h <= hi * (1.0 + 1.0e-9) {
            return self.sub_step(inputs, h);
        }
        // Whole internal steps, then the remainder (unless it is a whole step up to rounding).
        let n = (h / hi - 1.0e-9).ceil().max(1.0) as u64;
        let mut last = h - (n - 1) as f64 * hi;
        if (last - hi).abs() <= 1.0e-9 * hi {
            last = hi;
        }
        let mut events = PlantEvents::default();
        for k in 0..n {
            let dt = if k + 1 == n { last } else { hi };
            events = events.union(self.sub_step(inputs, dt));
        }
        events
    }

    /// One explicit step of length `h`: every derivative from the state at the step's start.
    fn sub_step(&mut self, inputs: &PlantInputs, h: f64) -> PlantEvents {
        let p = &self.params;
        let supply = if inputs.supply_pressure.is_finite() {
            inputs.supply_pressure.max(0.0) * BAR
        } else {
            0.0
        };
        let load = if inputs.load_torque.is_finite() {
            inputs.load_torque
        } else {
            0.0
        };

        let mut events = PlantEvents::default();
        let mut edge = |was: &mut bool, now: bool, on: PlantEvent, off: PlantEvent| {
            if now != *was {
                events.push(if now { on } else { off });
                *was = now;
            }
        };

        // DAC and H-bridge.
        self.dac = dac::quantise(inputs.valve_command, p.dac_limit);
        let clamped = inputs.valve_command.is_finite() && inputs.valve_command.abs() > p.dac_limit;
        edge(
            &mut self.dac_clamped,
            clamped,
            PlantEvent::DacClamped,
            PlantEvent::DacInRange,
        );
        let reversal = self.bridge.request(dac::direction(self.dac), p.dead_time);

        // Valve: play, dead band and table, supply limit, lag.
        let x = self.play.update(self.dac.abs(), p.valve_play);
        let wanted = self.table.pressure(x) * BAR;
        edge(
            &mut self.valve_saturated,
            wanted > supply,
            PlantEvent::ValveSaturated,
            PlantEvent::ValveUnsaturated,
        );
        let target = wanted.min(supply);
        let p_valve = self.p_valve.min(supply);
        self.p_valve = valve::pressure_step(p_valve, target, supply, p.valve_time_constant, h);

        // Chambers and rotor, both from the state at the start of the step.
        let speed = self.rotor.speed();
        let drive = self.chambers.differential() * self.chamber_cfg.displacement;
        self.motor_flow =
            self.chambers
                .step(&self.chamber_cfg, p_valve, self.bridge.feeding(), speed, h);
        let rotor_event = self.rotor.step(&self.rotor_cfg, drive, load, h);

        // Sensors.
        self.f2v.step(&self.sensor_cfg, speed * RPM_PER_RAD_S, h);
        let noise = if p.noise_enabled {
            p.noise_sigma * self.noise.gaussian()
        } else {
            0.0
        };
        self.adc = self.sensor_cfg.adc(self.f2v.voltage(), noise);

        self.bridge.advance(h);

        if reversal {
            events.push(PlantEvent::Reversal);
        }
        match rotor_event {
            Some(RotorEvent::BreakAway) => events.push(PlantEvent::BreakAway),
            Some(RotorEvent::Stuck) => events.push(PlantEvent::Stuck),
            None => {}
        }
        events
    }

    /// Current outputs.
    pub fn outputs(&self) -> PlantOutputs {
        PlantOutputs {
            speed: self.rotor.speed() * RPM_PER_RAD_S,
            adc_speed: self.adc,
            f2v_voltage: self.f2v.voltage(),
            chamber_pressure: self.chambers.driving() / BAR,
            valve_pressure: self.p_valve / BAR,
            dac_counts: self.dac,
            motor_torque: self.chambers.differential() * self.chamber_cfg.displacement,
            air_flow: self.motor_flow * 60_000.0,
        }
    }

    /// Whether static friction holds the rotor.
    pub fn is_stuck(&self) -> bool {
        self.rotor.is_stuck()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 1.0e-3;

    fn inputs(command: f64) -> PlantInputs {
        PlantInputs {
            valve_command: command,
            ..PlantInputs::default()
        }
    }

    /// Holds `command` for `seconds`; returns the final outputs.
    fn hold(plant: &mut Plant, command: f64, seconds: f64) -> PlantOutputs {
        let n = (seconds / H).round() as usize;
        for _ in 0..n {
            plant.step(&inputs(command), H);
        }
        plant.outputs()
    }

    /// A slow linear ramp: the speed each time the command passes a whole count, and the
    /// commands at which the rotor broke away or stuck.
    struct Ramp {
        speeds: Vec<(f64, f64)>,
        start: Option<f64>,
        stop: Option<f64>,
    }

    impl Ramp {
        fn run(from: f64, to: f64, rate: f64) -> Ramp {
            let mut plant = Plant::new(&PlantParams::default()).expect("defaults are valid");
            hold(&mut plant, from, 3.0);
            let n = ((to - from).abs() / rate / H).round() as usize;
            let (mut speeds, mut start, mut stop) = (Vec::new(), None, None);
            speeds.push((from, plant.outputs().speed));
            for k in 1..=n {
                let cmd = from + (to - from) * k as f64 / n as f64;
                let events = plant.step(&inputs(cmd), H);
                if events.contains(PlantEvent::BreakAway) {
                    start = start.or(Some(cmd));
                }
                if events.contains(PlantEvent::Stuck) {
                    stop = Some(cmd);
                }
                if (cmd - cmd.round()).abs() < 1.0e-9 {
                    speeds.push((cmd.round(), plant.outputs().speed));
                }
            }
            Ramp {
                speeds,
                start,
                stop,
            }
        }

        fn at(&self, command: f64) -> f64 {
            self.speeds
                .iter()
                .find(|s| s.0 == command)
                .map_or(f64::NAN, |s| s.1)
        }
    }

    #[test]
    fn ramp_up_steady_state_matches_the_table() {
        let up = Ramp::run(600.0, 1320.0, 2.0);
        for c in (600..=740).step_by(10) {
            assert_eq!(
                up.at(f64::from(c)),
                0.0,
                "moving at {c} counts inside the dead band"
            );
        }
        let (s900, s1000, s1100, s1300) =
            (up.at(900.0), up.at(1000.0), up.at(1100.0), up.at(1300.0));
        assert!((s900 - 390.0).abs() <= 15.0, "900 counts: {s900}");
        assert!((s1000 - 465.0).abs() <= 15.0, "1000 counts: {s1000}");
        assert!((s1100 - 540.0).abs() <= 15.0, "1100 counts: {s1100}");
        assert!((s1300 - 680.0).abs() <= 20.0, "1300 counts: {s1300}");
        // Monotone along the ramp.
        assert!(up.speeds.windows(2).all(|w| w[1].1 >= w[0].1 - 1.0e-9));
        let start = up.start.expect("breaks away");
        assert!(
            (740.0..=770.0).contains(&start),
            "breakaway at {start} counts"
        );
    }

    #[test]
    fn ramp_down_shows_stiction_and_low_speed_hysteresis() {
        let up = Ramp::run(600.0, 1320.0, 2.0);
        let down = Ramp::run(1320.0, 600.0, 2.0);
        let start = up.start.expect("breaks away on the way up");
        let stop = down.stop.expect("sticks on the way down");
        assert!(stop < start - 10.0, "stops at {stop}, starts at {start}");
        let low = (750..=900).map(|c| down.at(f64::from(c)) - up.at(f64::from(c)));
        let low_max = low.fold(f64::MIN, f64::max);
        assert!(low_max >= 15.0, "largest low-speed hysteresis {low_max}");
        for c in 900..=1300 {
            let d = down.at(f64::from(c)) - up.at(f64::from(c));
            assert!(d.abs() <= 10.0, "hysteresis {d} at {c} counts");
            assert!(d >= -1.0, "ramp-down below ramp-up at {c} counts");
        }
    }

    #[test]
    fn negative_commands_mirror_the_map() {
        for c in [800.0, 900.0, 1300.0] {
            let fwd = hold(
                &mut Plant::new(&PlantParams::default()).expect("valid"),
                c,
                4.0,
            );
            let rev = hold(
                &mut Plant::new(&PlantParams::default()).expect("valid"),
                -c,
                4.0,
            );
            assert!(fwd.speed > 100.0);
            assert_eq!(
                fwd.speed, -rev.speed,
                "the map must mirror exactly at {c} counts"
            );
            assert!((fwd.adc_speed - 800.0 + (rev.adc_speed - 800.0)).abs() <= 1.0);
            assert_eq!(fwd.chamber_pressure, rev.chamber_pressure);
        }
    }

    /// Runs forward at 1000 counts, then reverses with step `h`: (reversal events, whether the
    /// speed sat at zero, largest chamber pressure change in one step in bar, speeds before
    /// and after).
    fn reverse(h: f64) -> (usize, bool, f64, f64, f64) {
        let mut plant = Plant::new(&PlantParams::default()).expect("valid");
        let before = hold(&mut plant, 1000.0, 3.0).speed;
        let (mut reversals, mut saw_zero, mut max_dp) = (0, false, 0.0f64);
        let mut last = plant.outputs();
        for _ in 0..(4.0 / h).round() as usize {
            if plant
                .step(&inputs(-1000.0), h)
                .contains(PlantEvent::Reversal)
            {
                reversals += 1;
            }
            let now = plant.outputs();
            max_dp = max_dp.max((now.chamber_pressure - last.chamber_pressure).abs());
            assert!(
                !(last.speed > 0.0 && now.speed < 0.0),
                "speed jumped through zero"
            );
            saw_zero |= now.speed == 0.0;
            last = now;
        }
        (reversals, saw_zero, max_dp, before, last.speed)
    }

    #[test]
    fn reversal_passes_through_standstill_without_pressure_jump() {
        let (reversals, saw_zero, max_dp, before, after) = reverse(H);
        assert!(before > 400.0);
        assert_eq!(reversals, 1);
        assert!(saw_zero);
        assert!((after + before).abs() < 0.5, "{after} vs {before}");
        assert!(
            max_dp < 0.15,
            "largest pressure change in one step {max_dp} bar"
        );
        // Continuous, not a jump: half the step, about half the largest change.
        let (_, _, half_dp, _, _) = reverse(0.5 * H);
        assert!(
            half_dp < 0.6 * max_dp,
            "{half_dp} bar at 0.5 ms vs {max_dp} bar at 1 ms"
        );
    }

    #[test]
    fn dac_clamps_and_pressure_never_exceeds_supply() {
        let mut plant = Plant::new(&PlantParams::default()).expect("valid");
        let supply = 3.0;
        let inp = PlantInputs {
            valve_command: 10_000.0,
            load_torque: 0.0,
            supply_pressure: supply,
        };
        for _ in 0..3000 {
            plant.step(&inp, H);
            let o = plant.outputs();
            assert_eq!(o.dac_counts, 4095.0);
            assert!(
                o.valve_pressure <= supply + 1.0e-12,
                "valve {}",
                o.valve_pressure
            );
            assert!(
                o.chamber_pressure <= supply + 1.0e-9,
                "chamber {}",
                o.chamber_pressure
            );
        }
        assert!(plant.outputs().valve_pressure > 0.99 * supply);
        // Full supply: the valve saturates at the supply or the table's top, whichever is lower.
        let mut full = Plant::new(&PlantParams::default()).expect("valid");
        let top = hold(&mut full, -1.0e9, 3.0);
        assert_eq!(top.dac_counts, -4095.0);
        assert!(top.valve_pressure <= DEFAULT_SUPPLY);
        assert!(top.speed < -680.0);
        // A supply drop caps the valve pressure at once.
        full.step(
            &PlantInputs {
                valve_command: -4095.0,
                load_torque: 0.0,
                supply_pressure: 1.0,
            },
            H,
        );
        assert!(full.outputs().valve_pressure <= 1.0);
    }

    #[test]
    fn step_900_to_1200_settles_with_a_time_constant_of_0_15_to_0_4_s() {
        let mut plant = Plant::new(&PlantParams::default()).expect("valid");
        let w0 = hold(&mut plant, 900.0, 5.0).speed;
        let mut trace = Vec::new();
        for _ in 0..5000 {
            plant.step(&inputs(1200.0), H);
            trace.push(plant.outputs().speed);
        }
        let w1 = trace[trace.len() - 1];
        assert!(w1 - w0 > 150.0);
        let k63 = trace
            .iter()
            .position(|&w| w >= w0 + 0.632 * (w1 - w0))
            .expect("rises");
        let tau = (k63 + 1) as f64 * H;
        assert!((0.15..=0.4).contains(&tau), "time constant {tau} s");
        // Settled: the last second is flat.
        assert!((trace[3999] - w1).abs() < 0.5);
    }

    #[test]
    fn runs_are_deterministic_and_state_round_trips() {
        let run = |p: &PlantParams| {
            let mut plant = Plant::new(p).expect("valid");
            let mut adc = Vec::new();
            for k in 0..3000 {
                let cmd = if k < 1500 { 1000.0 } else { -850.0 };
                plant.step(&inputs(cmd), H);
                adc.push(plant.outputs().adc_speed);
            }
            (plant, adc)
        };
        let p = PlantParams::default();
        let (a, adc_a) = run(&p);
        let (b, adc_b) = run(&p);
        assert_eq!(a, b);
        assert_eq!(adc_a, adc_b);
        // Snapshot mid-run, restore, continue: bit-identical.
        let mut x = Plant::new(&p).expect("valid");
        hold(&mut x, 1000.0, 0.7);
        let json = serde_json::to_string(&x).expect("serialises");
        let mut y: Plant = serde_json::from_str(&json).expect("deserialises");
        assert_eq!(x, y);
        hold(&mut x, 1100.0, 0.5);
        hold(&mut y, 1100.0, 0.5);
        assert_eq!(x, y);
        assert_eq!(x.outputs().speed.to_bits(), y.outputs().speed.to_bits());
    }

    #[test]
    fn noise_only_when_enabled_and_reproducible_from_its_seed() {
        let adc = |enabled: bool, seed: i32| {
            let p = PlantParams {
                noise_enabled: enabled,
                noise_seed: seed,
                ..PlantParams::default()
            };
            let mut plant = Plant::new(&p).expect("valid");
            (0..2000)
                .map(|_| {
                    plant.step(&inputs(1000.0), H);
                    plant.outputs().adc_speed
                })
                .collect::<Vec<f64>>()
        };
        let clean = adc(false, 1);
        assert_eq!(
            clean,
            adc(false, 99),
            "the seed must not matter with noise off"
        );
        let noisy = adc(true, 1);
        assert_ne!(noisy, clean);
        assert_eq!(noisy, adc(true, 1));
        assert_ne!(noisy, adc(true, 2));
        // Noise of about the configured size around the clean reading.
        let tail = 1000..2000;
        let dev: f64 = tail
            .clone()
            .map(|k| (noisy[k] - clean[k]).powi(2))
            .sum::<f64>()
            / 1000.0;
        let sigma = PlantParams::default().noise_sigma;
        assert!(
            (dev.sqrt() - sigma).abs() < 0.5,
            "rms deviation {} vs sigma {sigma}",
            dev.sqrt()
        );
        assert!(
            noisy
                .iter()
                .all(|&c| c == c.round() && (0.0..=4095.0).contains(&c))
        );
    }

    #[test]
    fn long_steps_split_on_the_internal_grid_and_short_steps_work() {
        let p = PlantParams::default();
        let mut fine = Plant::new(&p).expect("valid");
        let mut coarse = Plant::new(&p).expect("valid");
        for _ in 0..100 {
            for _ in 0..10 {
                fine.step(&inputs(1000.0), H);
            }
            coarse.step(&inputs(1000.0), 10.0 * H);
        }
        assert_eq!(fine, coarse);
        // Communication steps of 2.5 ms: two whole internal steps and a shortened one.
        let mut short = Plant::new(&p).expect("valid");
        let mut half = Plant::new(&p).expect("valid");
        for _ in 0..800 {
            for dt in [H, H, 0.5 * H] {
                short.step(&inputs(1000.0), dt);
            }
            for _ in 0..5 {
                half.step(&inputs(1000.0), 0.5 * H);
            }
        }
        let (s, r) = (short.outputs(), half.outputs());
        assert!(s.speed.is_finite() && s.speed > 400.0);
        assert!(
            (s.speed - r.speed).abs() < 0.5,
            "{} vs {}",
            s.speed,
            r.speed
        );
        assert!((s.chamber_pressure - r.chamber_pressure).abs() < 0.01);
        // Degenerate steps change nothing.
        let before = short.clone();
        short.step(&inputs(1000.0), 0.0);
        short.step(&inputs(1000.0), f64::NAN);
        short.step(&inputs(1000.0), -1.0);
        assert_eq!(short, before);
    }

    #[test]
    fn invalid_inputs_do_not_corrupt_the_state() {
        let mut plant = Plant::new(&PlantParams::default()).expect("valid");
        let bad = PlantInputs {
            valve_command: f64::NAN,
            load_torque: f64::INFINITY,
            supply_pressure: f64::NAN,
        };
        for _ in 0..100 {
            plant.step(&bad, H);
        }
        let o = plant.outputs();
        assert_eq!((o.speed, o.dac_counts, o.valve_pressure), (0.0, 0.0, 0.0));
        assert!(hold(&mut plant, 1000.0, 2.0).speed > 400.0);
    }

    #[test]
    fn an_opposing_load_slows_the_motor_an_assisting_one_speeds_it_up() {
        // Steady speed at 1000 counts after 4 s under a constant load.
        let speed_under = |load: f64| {
            let mut plant = Plant::new(&PlantParams::default()).expect("valid");
            let inp = PlantInputs {
                load_torque: load,
                ..inputs(1000.0)
            };
            for _ in 0..4000 {
                plant.step(&inp, H);
            }
            plant.outputs().speed
        };
        let free = speed_under(0.0);
        assert!(speed_under(0.3) < free - 50.0, "opposing");
        assert!(speed_under(-0.3) > free + 20.0, "assisting");
        // The H-bridge's pressure cannot hold a load far above the motor torque (about
        // 2.2 N.m at 4.5 bar): the load drives the motor backwards.
        assert!(speed_under(5.0) < -50.0, "overhauled");
        // With the valve closed, stiction holds a small load of either sign; a larger
        // assisting load turns the motor forward, an opposing one backward.
        for (load, moving) in [(0.3, false), (-0.3, false), (-1.0, true), (1.0, true)] {
            let mut plant = Plant::new(&PlantParams::default()).expect("valid");
            let inp = PlantInputs {
                load_torque: load,
                ..inputs(0.0)
            };
            for _ in 0..2000 {
                plant.step(&inp, H);
            }
            let w = plant.outputs().speed;
            if moving {
                assert_eq!(w.signum(), -load.signum(), "load {load}: {w}");
            } else {
                assert_eq!(w, 0.0, "load {load}");
                assert!(plant.is_stuck());
            }
        }
    }

    #[test]
    fn clamping_and_saturation_are_reported_once_each_way() {
        let params = PlantParams {
            dac_limit: 1200.0,
            ..PlantParams::default()
        };
        let mut plant = Plant::new(&params).expect("valid");
        let mut seen = Vec::new();
        let mut run = |plant: &mut Plant, inp: PlantInputs, steps: usize| {
            for _ in 0..steps {
                seen.extend(plant.step(&inp, H).iter());
            }
        };
        run(&mut plant, inputs(1000.0), 100);
        run(&mut plant, inputs(2000.0), 100);
        run(&mut plant, inputs(1000.0), 100);
        let low_supply = PlantInputs {
            supply_pressure: 1.0,
            ..inputs(1000.0)
        };
        run(&mut plant, low_supply, 100);
        run(&mut plant, inputs(1000.0), 100);
        let clamping: Vec<PlantEvent> = seen
            .iter()
            .copied()
            .filter(|e| !matches!(e, PlantEvent::BreakAway | PlantEvent::Stuck))
            .collect();
        assert_eq!(
            clamping,
            [
                PlantEvent::DacClamped,
                PlantEvent::DacInRange,
                PlantEvent::ValveSaturated,
                PlantEvent::ValveUnsaturated
            ]
        );
        assert_eq!(plant.outputs().dac_counts, 1000.0);
        // Several events of one step are all reported.
        let mut e = PlantEvents::default();
        e.push(PlantEvent::Stuck);
        e.push(PlantEvent::Reversal);
        assert_eq!(
            e.iter().collect::<Vec<_>>(),
            [PlantEvent::Reversal, PlantEvent::Stuck]
        );
    }

    #[test]
    fn defaults_lie_inside_their_declared_ranges() {
        use crate::params::ParamSet;
        let d = PlantParams::default();
        for (i, info) in PlantParams::INFO.iter().enumerate() {
            let v = d.get(i);
            assert!(v >= info.min && v <= info.max, "{} = {v}", info.name);
            assert!(info.description.trim().ends_with('.'), "{}", info.name);
        }
    }

    #[test]
    fn invalid_parameters_name_the_first_offender() {
        let err = |p: PlantParams| Plant::new(&p).expect_err("must be rejected");
        let d = PlantParams::default;
        assert!(
            err(PlantParams {
                inertia: 0.0,
                ..d()
            })
            .starts_with("parameter `inertia`")
        );
        assert!(
            err(PlantParams {
                valve_p5: 1.0,
                ..d()
            })
            .starts_with("parameter `valve_p5`")
        );
        assert!(
            err(PlantParams {
                valve_x3: 700.0,
                ..d()
            })
            .starts_with("parameter `valve_x3`")
        );
        assert!(
            err(PlantParams {
                internal_step: 0.02,
                ..d()
            })
            .starts_with("parameter `internal_step`")
        );
        let stiff = PlantParams {
            chamber_volume: 1.0e-6,
            ..d()
        };
        assert!(err(stiff).starts_with("parameter `internal_step`"));
        let slip = PlantParams {
            breakaway_torque: 0.1,
            ..d()
        };
        assert!(err(slip).starts_with("parameter `breakaway_torque`"));
        assert!(
            err(PlantParams {
                laminar_ratio: 0.2,
                ..d()
            })
            .starts_with("parameter `laminar_ratio`")
        );
        assert!(
            err(PlantParams {
                dead_time: f64::NAN,
                ..d()
            })
            .starts_with("parameter `dead_time`")
        );
        // Every message says what would be right.
        assert!(
            err(PlantParams {
                internal_step: 0.02,
                ..d()
            })
            .contains("use at most")
        );
        assert!(Plant::new(&d()).is_ok());
    }
}
