//! Speed sensing: the encoder's signed speed through a frequency-to-voltage converter (F2V,
//! first-order lag) and a 12-bit A/D converter (offset, gain, optional noise, rounding and
//! clamping to its range).

use super::lag::first_order_lag;
use serde::{Deserialize, Serialize};

/// Scaling of the F2V and ADC.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorConfig {
    /// F2V time constant, s.
    pub f2v_time_constant: f64,
    /// F2V gain, V per rev/min (signed speed gives a signed voltage).
    pub f2v_gain: f64,
    /// ADC gain, counts per V.
    pub adc_gain: f64,
    /// ADC reading at 0 V, counts.
    pub adc_offset: f64,
    /// Largest ADC reading, counts (12 bit: 4095).
    pub adc_max: f64,
}

impl SensorConfig {
    /// The ADC reading of `voltage` plus `noise` counts: rounded, clamped to `[0, adc_max]`.
    pub fn adc(&self, voltage: f64, noise: f64) -> f64 {
        let raw = self.adc_offset + self.adc_gain * voltage + noise;
        if raw.is_finite() {
            raw.round().clamp(0.0, self.adc_max)
        } else {
            self.adc_offset
        }
    }
}

/// The F2V converter's state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct F2v {
    /// Output voltage, V.
    voltage: f64,
}

impl F2v {
    /// A converter at 0 V (shaft at rest).
    pub fn new() -> F2v {
        F2v { voltage: 0.0 }
    }

    /// Output voltage, V.
    pub fn voltage(&self) -> f64 {
        self.voltage
    }

    /// Advances `h` s with the shaft turning at `speed_rpm` (rev/min, signed).
    pub fn step(&mut self, cfg: &SensorConfig, speed_rpm: f64, h: f64) {
        let target = cfg.f2v_gain * speed_rpm;
        self.voltage = first_order_lag(self.voltage, target, cfg.f2v_time_constant, h);
    }
}

impl Default for F2v {
    fn default() -> Self {
        F2v::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> SensorConfig {
        SensorConfig {
            f2v_time_constant: 0.03,
            f2v_gain: 5.0 / 4096.0,
            adc_gain: 4096.0 / 5.0,
            adc_offset: 800.0,
            adc_max: 4095.0,
        }
    }

    #[test]
    fn one_count_per_rpm_on_an_800_count_offset() {
        let c = cfg();
        assert_eq!(c.adc(0.0, 0.0), 800.0);
        assert_eq!(c.adc(c.f2v_gain * 700.0, 0.0), 1500.0);
        assert_eq!(c.adc(c.f2v_gain * -300.0, 0.0), 500.0);
        assert_eq!(c.adc(c.f2v_gain * 390.4, 0.0), 1190.0);
        assert_eq!(c.adc(100.0, 0.0), 4095.0);
        assert_eq!(c.adc(-100.0, 0.0), 0.0);
        assert_eq!(c.adc(f64::NAN, 0.0), 800.0);
        assert_eq!(c.adc(0.0, 2.6), 803.0);
    }

    #[test]
    fn f2v_lags_with_its_time_constant() {
        let c = cfg();
        let mut f = F2v::new();
        for _ in 0..30 {
            f.step(&c, 500.0, 1.0e-3);
        }
        let expect = c.f2v_gain * 500.0 * (1.0 - (-1.0f64).exp());
        assert!((f.voltage() - expect).abs() < 1e-12);
    }
}
