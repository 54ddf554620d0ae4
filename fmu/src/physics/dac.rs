//! The D/A converter and H-bridge direction: a signed command in counts, rounded to a whole
//! count and clamped to the converter's range; the sign selects the bridge side.

/// The signed command the DAC actually outputs: rounded and clamped to `[-limit, limit]`.
///
/// A non-finite command outputs 0.
pub fn quantise(command: f64, limit: f64) -> f64 {
    if !command.is_finite() {
        return 0.0;
    }
    command.round().clamp(-limit, limit)
}

/// The bridge side a DAC output asks for: +1 forward, -1 reverse, 0 none (keep the current).
pub fn direction(counts: f64) -> i8 {
    if counts > 0.0 {
        1
    } else if counts < 0.0 {
        -1
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_and_clamps() {
        assert_eq!(quantise(899.4, 4095.0), 899.0);
        assert_eq!(quantise(899.5, 4095.0), 900.0);
        assert_eq!(quantise(-899.6, 4095.0), -900.0);
        assert_eq!(quantise(10_000.0, 4095.0), 4095.0);
        assert_eq!(quantise(-1.0e9, 4095.0), -4095.0);
        assert_eq!(quantise(f64::NAN, 4095.0), 0.0);
        assert_eq!(quantise(f64::INFINITY, 4095.0), 0.0);
    }

    #[test]
    fn sign_is_the_direction() {
        assert_eq!(direction(900.0), 1);
        assert_eq!(direction(-1.0), -1);
        assert_eq!(direction(0.0), 0);
        assert_eq!(direction(-0.0), 0);
    }
}
