//! RST pole assignment with integral action, for a model of any order.
//!
//! The plant `A y = q^-nk B u` and the controller `R u = T r - S y` with `R = (1 - q^-1) R'`
//! (the integrator built in) give the closed loop `y = q^-nk B T / P r` with
//!
//! ```text
//! A (1 - q^-1) R' + q^-nk B S = P = P_D P_F
//! ```
//!
//! `P_D` the dominant pair, `P_F` the auxiliary poles and, when asked, the noise model `C` as
//! the observer polynomial. The equation is solved by its Sylvester matrix
//! ([`crate::diophantine`]) with `deg S = deg A` and `deg R' = max(nk + nb - 2, deg P - deg A - 1)`;
//! `R'` comes out monic because `q^-nk B` starts with `nk >= 1` zeros. `T`, selectable:
//!
//! - `static`: `T = S(1)`, a scalar: unit static gain, the tracking dynamics `q^-nk B S(1) / P`;
//! - `dominant`: `T = P_F P_D(1) / B(1)`: the auxiliary and observer poles cancel in
//!   tracking, which follows `q^-nk B P_D(1) / (B(1) P_D)`;
//! - `poles`: `T = P / B(1)`: tracking `q^-nk B / B(1)`, the fastest (and largest commands).
//!
//! All three have unit static gain (`T(1) = S(1)` because `P(1) = B(1) S(1)`).

use crate::diophantine::{self, DiophantineError, Solution};
use crate::poly::Poly;
use crate::targets::{DesiredPoles, PoleTargets, TargetError, desired_poles};
use serde::{Deserialize, Serialize};

/// A linear model in the controller's units: `A y = q^-nk B u + C e`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    /// a1..a_na.
    pub a: Vec<f64>,
    /// b1..b_nb (b1 multiplies u(t - nk)).
    pub b: Vec<f64>,
    /// Input delay, samples.
    pub nk: usize,
    /// c1..c_nc of the noise model (empty: none).
    #[serde(default)]
    pub c: Vec<f64>,
    /// Sample period, s.
    pub ts: f64,
}

impl Plant {
    /// `A = 1 + a1 q^-1 + ...`.
    pub fn a_poly(&self) -> Poly {
        let mut c = vec![1.0];
        c.extend_from_slice(&self.a);
        Poly::new(c)
    }

    /// `q^-nk B`.
    pub fn bd_poly(&self) -> Poly {
        Poly::new(self.b.clone()).shifted(self.nk)
    }

    /// `C = 1 + c1 q^-1 + ...`.
    pub fn c_poly(&self) -> Poly {
        let mut c = vec![1.0];
        c.extend_from_slice(&self.c);
        Poly::new(c)
    }

    /// Static gain `B(1) / A(1)` (infinite for an integrating model).
    pub fn static_gain(&self) -> f64 {
        self.bd_poly().at_one() / self.a_poly().at_one()
    }

    /// Checks the model; an error says what is wrong.
    pub fn check(&self) -> Result<(), PlacementError> {
        let bad = |m: String| Err(PlacementError::Model(m));
        if !(self.ts.is_finite() && self.ts > 0.0) {
            return bad(format!("sample period {} s: must be > 0", self.ts));
        }
        for (name, v) in [("a", &self.a), ("b", &self.b), ("c", &self.c)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return bad(format!("{name}{} = {} is not finite", i + 1, v[i]));
            }
        }
        if self.b.iter().all(|&x| x == 0.0) {
            return bad("B is zero: the input does not act on the output".into());
        }
        if self.nk == 0 {
            return Err(PlacementError::Delay(
                "nk = 0: the model has a direct feedthrough from u(t) to y(t), but the RST law \
                 computes u(t) from y(t) in the same sample, so the loop needs at least one \
                 sample of delay: identify with nk >= 1"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// How `T` is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TMode {
    /// `T = S(1)`.
    #[default]
    Static,
    /// `T = P_F P_D(1) / B(1)`.
    Dominant,
    /// `T = P / B(1)`.
    Poles,
}

/// What an RST design asks for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RstTargets {
    /// Desired closed-loop poles.
    pub poles: PoleTargets,
    /// How `T` is chosen.
    #[serde(default)]
    pub t: TMode,
    /// Whether the model's `C` joins the auxiliary poles as the observer polynomial.
    #[serde(default)]
    pub observer: bool,
}

/// An RST controller: `R u = T r - S y`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rst {
    /// `R = (1 - q^-1) R'`.
    pub r: Poly,
    /// `R'` (monic).
    pub r_prime: Poly,
    /// `S`.
    pub s: Poly,
    /// `T`.
    pub t: Poly,
}

/// A pole-assignment design and how it was reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RstDesign {
    /// The controller.
    pub rst: Rst,
    /// The desired closed-loop polynomial `P = P_D P_F`.
    pub p: Poly,
    /// `P_D`.
    pub p_dominant: Poly,
    /// `P_F` (auxiliary poles, and `C` when it is the observer).
    pub p_auxiliary: Poly,
    /// The targets in the z-plane.
    pub poles: DesiredPoles,
    /// How `T` was chosen.
    pub t_mode: TMode,
    /// Condition number of the Sylvester matrix.
    pub condition: f64,
    /// Largest coefficient of `A R + q^-nk B S - P`.
    pub residual: f64,
}

/// Why a design is impossible.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlacementError {
    /// The model cannot be used.
    #[error("{0}")]
    Model(String),
    /// The delay does not fit the controller structure.
    #[error("{0}")]
    Delay(String),
    /// The targets are impossible.
    #[error(transparent)]
    Targets(#[from] TargetError),
    /// `A (1 - q^-1)` and `q^-nk B` share a root.
    #[error(transparent)]
    Diophantine(#[from] DiophantineError),
}

/// Designs the RST controller for `plant`; `max_degree` is the highest degree of `R'`, `S`
/// and `T` the controller that will run it can hold.
pub fn place(
    plant: &Plant,
    targets: &RstTargets,
    max_degree: usize,
) -> Result<RstDesign, PlacementError> {
    plant.check()?;
    let poles = desired_poles(&targets.poles, plant.ts)?;
    let pd = poles.dominant_polynomial();
    let mut pf = poles.auxiliary_polynomial();
    if targets.observer && !plant.c.is_empty() {
        let c = plant.c_poly();
        if let Some(z) = c.roots().into_iter().find(|z| z.norm() >= 1.0) {
            return Err(PlacementError::Model(format!(
                "C has a root at z = {} outside the unit circle: it cannot be the observer polynomial (turn observer off)",
                diophantine::format_root(z)
            )));
        }
        pf = pf.mul(&c);
    }
    let p = pd.mul(&pf);
    let a_int = plant.a_poly().mul(&Poly::difference());
    let bd = plant.bd_poly().trimmed();
    let (nr, ns) = diophantine::minimal_degrees(a_int.degree(), bd.degree(), p.degree());
    let nt = match targets.t {
        TMode::Static => 0,
        TMode::Dominant => pf.degree(),
        TMode::Poles => p.degree(),
    };
    for (what, degree) in [("R'", nr), ("S", ns), ("T", nt)] {
        if degree > max_degree {
            return Err(PlacementError::Delay(format!(
                "the model (na = {}, nb = {}, nk = {}) with {} target poles needs {what} of \
                 degree {degree}, but the controller holds polynomials up to degree \
                 {max_degree}: identify a lower order or a shorter delay nk, or ask for fewer \
                 auxiliary poles",
                plant.a.len(),
                plant.b.len(),
                plant.nk,
                p.degree()
            )));
        }
    }
    let Solution {
        r: r_prime,
        s,
        condition,
        residual,
    } = diophantine::solve(&a_int, &bd, &p, nr)?;
    // R' is monic in exact arithmetic (q^-nk B has no q^0 term): make it so exactly.
    let mut r_prime = r_prime;
    r_prime.0[0] = 1.0;
    let b1 = bd.at_one();
    let t = match targets.t {
        TMode::Static => Poly::new(vec![s.at_one()]),
        TMode::Dominant => pf.scale(pd.at_one() / b1),
        TMode::Poles => p.scale(1.0 / b1),
    };
    let r = r_prime.mul(&Poly::difference());
    let closed = plant.a_poly().mul(&r).add(&plant.bd_poly().mul(&s));
    let len = closed.coeffs().len().max(p.coeffs().len());
    let check = (0..len)
        .map(|k| (closed.coeff(k) - p.coeff(k)).abs())
        .fold(residual, f64::max);
    Ok(RstDesign {
        rst: Rst { r, r_prime, s, t },
        p,
        p_dominant: pd,
        p_auxiliary: pf,
        poles,
        t_mode: targets.t,
        condition,
        residual: check,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::targets::Dominant;

    /// The medium region's ARX model of the default plant (10 ms samples).
    pub(crate) fn medium() -> Plant {
        Plant {
            a: vec![-1.774_097, 0.778_096_4],
            b: vec![-7.859_140e-4, 4.149_995e-3],
            nk: 1,
            c: vec![],
            ts: 0.01,
        }
    }

    fn targets(t: TMode) -> RstTargets {
        RstTargets {
            poles: PoleTargets {
                dominant: Dominant::Frequency {
                    natural_frequency: 4.0,
                    damping: 0.9,
                },
                auxiliary: vec![0.8, 0.8],
                auxiliary_time_constants: vec![],
            },
            t,
            observer: false,
        }
    }

    #[test]
    fn places_the_poles_and_keeps_unit_static_gain() {
        for mode in [TMode::Static, TMode::Dominant, TMode::Poles] {
            let d = place(&medium(), &targets(mode), 8).expect("coprime");
            assert!(d.residual < 1e-12, "{}", d.residual);
            assert_eq!((d.rst.r_prime.degree(), d.rst.s.degree()), (1, 2));
            let m = medium();
            // Closed-loop static gain B(1) T(1) / P(1) = 1.
            let gain = m.bd_poly().at_one() * d.rst.t.at_one() / d.p.at_one();
            assert!((gain - 1.0).abs() < 1e-9, "{mode:?}: {gain}");
        }
    }

    #[test]
    fn any_order_and_delay() {
        // Third-order model, two samples of delay, three B coefficients, an observer C.
        let plant = Plant {
            a: vec![-2.2, 1.6, -0.38],
            b: vec![0.01, 0.02, -0.004],
            nk: 2,
            c: vec![-0.5],
            ts: 0.05,
        };
        let mut t = targets(TMode::Dominant);
        t.observer = true;
        let d = place(&plant, &t, 8).expect("coprime");
        assert_eq!(d.rst.r_prime.degree(), plant.nk + plant.b.len() - 2);
        assert_eq!(d.rst.s.degree(), plant.a.len());
        assert!(d.residual < 1e-10, "{}", d.residual);
        // The closed loop's poles are the targets (and C's root).
        let closed = plant
            .a_poly()
            .mul(&d.rst.r)
            .add(&plant.bd_poly().mul(&d.rst.s));
        let roots = closed.roots();
        assert!(
            roots
                .iter()
                .any(|z| (z.re - 0.5).abs() < 1e-7 && z.im == 0.0)
        );
        // Too small a controller for the delay: a clear error.
        let e = place(&plant, &t, 2).expect_err("does not fit");
        assert!(e.to_string().contains("nk = 2"), "{e}");
    }

    #[test]
    fn direct_feedthrough_and_common_roots_are_refused() {
        let mut p = medium();
        p.nk = 0;
        let e = place(&p, &targets(TMode::Static), 8).expect_err("nk = 0");
        assert!(e.to_string().contains("nk = 0"), "{e}");
        // B = b (1 - 0.9 q^-1) and A with a root at 0.9.
        let p = Plant {
            a: vec![-0.9],
            b: vec![0.1, -0.09],
            nk: 1,
            c: vec![],
            ts: 0.01,
        };
        let e = place(&p, &targets(TMode::Static), 8).expect_err("not coprime");
        assert!(e.to_string().contains("z = 0.900000"), "{e}");
    }
}
