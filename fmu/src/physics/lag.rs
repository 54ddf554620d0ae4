//! First-order lag with exact exponential discretisation: the response to an input held
//! constant over the step, correct for any step length.

/// The lag's state after `h` seconds with `input` held, time constant `tau` (> 0).
pub fn first_order_lag(state: f64, input: f64, tau: f64, h: f64) -> f64 {
    input + (state - input) * (-h / tau).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reaches_63_percent_after_one_time_constant() {
        let y = first_order_lag(0.0, 1.0, 0.06, 0.06);
        assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn splitting_a_step_gives_the_same_state() {
        let one = first_order_lag(0.3, 2.0, 0.03, 1.0e-3);
        let half = first_order_lag(first_order_lag(0.3, 2.0, 0.03, 0.5e-3), 2.0, 0.03, 0.5e-3);
        assert!((one - half).abs() < 1e-14);
    }

    #[test]
    fn never_overshoots_even_for_long_steps() {
        let y = first_order_lag(0.0, 1.0, 1.0e-3, 10.0);
        assert!(y <= 1.0 && y > 0.999_999);
    }
}
