//! The low region's PI, designed by pole assignment on a first-order approximation of the
//! region's model.
//!
//! The PI `u(t) = kp e(t) + ki Ts sum_{k <= t} e(k)` is the RST controller
//! `R = 1 - q^-1`, `S = T = (kp + ki Ts) - kp q^-1` on the error. With the first-order model
//! `(1 - a q^-1) y = b q^-1 u` the Diophantine equation `(1 - q^-1)(1 - a q^-1) + b q^-1 S = P_D`
//! has exactly the two unknowns of `S` for the two dominant poles, so `kp = -s1`,
//! `ki = (s0 + s1) / Ts`. A model of higher order is first reduced to that form: its static
//! gain `K = B(1) / A(1)` and its slowest pole `a` (the root of `A` with the largest modulus,
//! complex ones by their modulus), `b = K (1 - a)`. The robustness figures are then computed
//! on the full model, so the report shows what the reduction cost.

use crate::diophantine;
use crate::placement::{PlacementError, Plant};
use crate::poly::Poly;
use crate::targets::{PoleTargets, TargetError, desired_poles};
use serde::{Deserialize, Serialize};

/// PI gains in the controller's units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PiGains {
    /// Proportional gain, command per speed unit.
    pub kp: f64,
    /// Integral gain, command per speed unit per second.
    pub ki: f64,
}

impl PiGains {
    /// The PI as `S` of an RST law (`R = 1 - q^-1`).
    pub fn s(&self, ts: f64) -> Poly {
        Poly::new(vec![self.kp + self.ki * ts, -self.kp])
    }
}

/// A PI design and the first-order model it was placed on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PiDesign {
    /// The gains.
    pub gains: PiGains,
    /// The first-order approximation's pole `a`.
    pub pole: f64,
    /// Its static gain `K`.
    pub static_gain: f64,
    /// Its time constant `-Ts / ln a`, s.
    pub time_constant: f64,
    /// The desired closed-loop polynomial.
    pub p: Poly,
    /// Whether the model had to be reduced (order above one or delay above one sample).
    pub reduced: bool,
}

/// The first-order approximation `(pole, static gain)` of a model.
pub fn first_order(plant: &Plant) -> Result<(f64, f64), PlacementError> {
    plant.check()?;
    let a1 = plant.a_poly().at_one();
    if a1.abs() < 1e-12 {
        return Err(PlacementError::Model(
            "A(1) = 0: the model integrates, so it has no static gain for the PI's first-order \
             approximation"
                .into(),
        ));
    }
    let gain = plant.bd_poly().at_one() / a1;
    let pole = plant
        .a_poly()
        .roots()
        .into_iter()
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .map(|z| if z.re < 0.0 { -z.norm() } else { z.norm() })
        .unwrap_or(0.0);
    if !(0.0..1.0).contains(&pole) {
        return Err(PlacementError::Model(format!(
            "the model's slowest pole is z = {pole}: a PI needs a stable, non-oscillating model \
             (pole in [0, 1))"
        )));
    }
    Ok((pole, gain))
}

/// Places the PI's two closed-loop poles (the dominant pair of `targets`; auxiliary poles are
/// refused: a PI has no freedom for them).
pub fn design_pi(plant: &Plant, targets: &PoleTargets) -> Result<PiDesign, PlacementError> {
    if !targets.auxiliary.is_empty() || !targets.auxiliary_time_constants.is_empty() {
        return Err(PlacementError::Targets(TargetError(
            "a PI places exactly the two dominant poles: remove the auxiliary poles".into(),
        )));
    }
    let (pole, static_gain) = first_order(plant)?;
    let poles = desired_poles(targets, plant.ts)?;
    let p = poles.dominant_polynomial();
    let a_int = Poly::new(vec![1.0, -pole]).mul(&Poly::difference());
    let b = Poly::new(vec![0.0, static_gain * (1.0 - pole)]);
    let sol = diophantine::solve(&a_int, &b, &p, 0)?;
    let (s0, s1) = (sol.s.coeff(0), sol.s.coeff(1));
    let gains = PiGains {
        kp: -s1,
        ki: (s0 + s1) / plant.ts,
    };
    if gains.kp < 0.0 || gains.ki <= 0.0 {
        return Err(PlacementError::Targets(TargetError(format!(
            "the targets give kp = {:.6}, ki = {:.6}: a PI with a negative gain; ask for slower \
             poles (a lower natural frequency) or more damping",
            gains.kp, gains.ki
        ))));
    }
    Ok(PiDesign {
        gains,
        pole,
        static_gain,
        time_constant: if pole > 0.0 {
            -plant.ts / pole.ln()
        } else {
            0.0
        },
        p,
        reduced: plant.a.len() > 1 || plant.b.len() > 1 || plant.nk > 1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::targets::Dominant;

    #[test]
    fn a_first_order_model_gets_exactly_its_poles() {
        let plant = Plant {
            a: vec![-0.9],
            b: vec![0.05],
            nk: 1,
            c: vec![],
            ts: 0.1,
        };
        let t = PoleTargets {
            dominant: Dominant::Frequency {
                natural_frequency: 2.0,
                damping: 0.8,
            },
            auxiliary: vec![],
            auxiliary_time_constants: vec![],
        };
        let d = design_pi(&plant, &t).expect("valid");
        assert!(!d.reduced);
        let closed = plant
            .a_poly()
            .mul(&Poly::difference())
            .add(&plant.bd_poly().mul(&d.gains.s(0.1)));
        for k in 0..3 {
            assert!((closed.coeff(k) - d.p.coeff(k)).abs() < 1e-12);
        }
        assert!((d.time_constant - (-0.1 / 0.9f64.ln())).abs() < 1e-12);
        let mut with_aux = t.clone();
        with_aux.auxiliary = vec![0.5];
        assert!(design_pi(&plant, &with_aux).is_err());
    }

    #[test]
    fn a_second_order_model_is_reduced_to_gain_and_slowest_pole() {
        let plant = Plant {
            a: Poly::from_roots(&[
                crate::poly::Complex::new(0.9, 0.0),
                crate::poly::Complex::new(0.3, 0.0),
            ])
            .coeffs()[1..]
                .to_vec(),
            b: vec![0.02, 0.01],
            nk: 1,
            c: vec![],
            ts: 0.1,
        };
        let (pole, gain) = first_order(&plant).expect("stable");
        assert!((pole - 0.9).abs() < 1e-12);
        assert!((gain - 0.03 / (0.1 * 0.7)).abs() < 1e-12);
    }
}
