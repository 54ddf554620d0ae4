//! The Diophantine (Bezout) equation `A R + B S = P` in `q^-1`, solved as one linear system
//! with the Sylvester matrix of `A` and `B` (QR-free: an SVD, which also gives the rank and the
//! condition number), never by hand-expanded formulas.
//!
//! With `deg S = deg A - 1` and `deg R = max(deg B - 1, deg P - deg A)` the system is square:
//! unknowns `r0..r_nr, s0..s_ns`, one equation per power of `q^-1` from 0 to `deg A + nr`,
//!
//! ```text
//! column j of R (j = 0..nr):  a_(k-j) in row k        column j of S:  b_(k-j) in row k
//! ```
//!
//! It has a unique solution exactly when `A` and `B` have no common root (are coprime). The
//! columns of each block are scaled by the block's largest coefficient first, so the rank test
//! and the condition number say something about the roots, not about the units of `B`.

use crate::poly::{Complex, Poly};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Relative smallest singular value below which `A` and `B` count as not coprime.
pub const RANK_TOLERANCE: f64 = 1.0e-11;

/// Condition number above which a solution is reported as ill-conditioned (a near-common root).
pub const CONDITION_WARNING: f64 = 1.0e6;

/// `R`, `S` and how well the system was conditioned.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// `R`, degree `nr`.
    pub r: Poly,
    /// `S`, degree `deg A - 1`.
    pub s: Poly,
    /// Condition number of the (scaled) Sylvester matrix, largest / smallest singular value.
    pub condition: f64,
    /// Largest coefficient of `A R + B S - P`.
    pub residual: f64,
}

/// Why the equation has no (unique) solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DiophantineError {
    /// `A` and `B` share a root: the Sylvester matrix is singular.
    #[error(
        "A and B are not coprime: they share the root z = {root} (A's root {a_root}, B's root {b_root}; smallest relative singular value {sigma:.3e})"
    )]
    NotCoprime {
        /// The shared root (mean of the two closest roots).
        root: String,
        /// `A`'s root.
        a_root: String,
        /// `B`'s root.
        b_root: String,
        /// Smallest singular value / largest.
        sigma: f64,
    },
    /// A polynomial is empty or not finite.
    #[error("{0}")]
    Invalid(String),
}

/// Formats a z-plane root: `0.95` or `0.8+0.3i`.
pub fn format_root(z: Complex) -> String {
    if z.im == 0.0 {
        format!("{:.6}", z.re)
    } else {
        format!("{:.6}{:+.6}i", z.re, z.im)
    }
}

/// The closest pair of a root of `a` and a root of `b`, and their distance.
pub fn closest_roots(a: &Poly, b: &Poly) -> Option<(Complex, Complex, f64)> {
    let (ra, rb) = (a.roots(), b.roots());
    let mut best: Option<(Complex, Complex, f64)> = None;
    for x in &ra {
        for y in &rb {
            let d = (x - y).norm();
            if best.is_none_or(|(_, _, bd)| d < bd) {
                best = Some((*x, *y, d));
            }
        }
    }
    best
}

/// The degrees `(nr, ns)` of the minimal solution for `A`, `B`, `P` of the given degrees.
pub fn minimal_degrees(na: usize, nb: usize, np: usize) -> (usize, usize) {
    let ns = na.saturating_sub(1);
    let nr = nb.saturating_sub(1).max(np.saturating_sub(na));
    (nr, ns)
}

/// Solves `A R + B S = P` with `deg R = nr`, `deg S = deg A - 1` (`nr` from
/// [`minimal_degrees`] or larger).
pub fn solve(a: &Poly, b: &Poly, p: &Poly, nr: usize) -> Result<Solution, DiophantineError> {
    for (name, x) in [("A", a), ("B", b), ("P", p)] {
        if x.coeffs().iter().any(|c| !c.is_finite()) {
            return Err(DiophantineError::Invalid(format!(
                "{name} has a coefficient that is not finite: {x}"
            )));
        }
    }
    let (a, b, p) = (a.trimmed(), b.trimmed(), p.trimmed());
    let na = a.degree();
    if na == 0 {
        return Err(DiophantineError::Invalid(
            "A must have degree >= 1 (the integrator alone gives 1)".into(),
        ));
    }
    let ns = na - 1;
    let n = nr + ns + 2;
    if p.degree() > na + nr {
        return Err(DiophantineError::Invalid(format!(
            "P has degree {} but A R reaches only {}: raise the degree of R",
            p.degree(),
            na + nr
        )));
    }
    if b.degree() > nr + 1 {
        return Err(DiophantineError::Invalid(format!(
            "B has degree {} but R has degree {nr}: the minimal degree of R is deg B - 1",
            b.degree()
        )));
    }
    let scale = |x: &Poly| {
        let m = x.coeffs().iter().fold(0.0f64, |m, c| m.max(c.abs()));
        if m > 0.0 { m } else { 1.0 }
    };
    let (ka, kb) = (scale(&a), scale(&b));
    let mut m = DMatrix::<f64>::zeros(n, n);
    for j in 0..=nr {
        for (i, &c) in a.coeffs().iter().enumerate() {
            m[(i + j, j)] = c / ka;
        }
    }
    for j in 0..=ns {
        for (i, &c) in b.coeffs().iter().enumerate() {
            if i + j < n {
                m[(i + j, nr + 1 + j)] = c / kb;
            }
        }
    }
    let rhs = DVector::<f64>::from_fn(n, |k, _| p.coeff(k));
    let svd = m.svd(true, true);
    let sv = &svd.singular_values;
    let (smax, smin) = (sv.max(), sv.min());
    if smin <= RANK_TOLERANCE * smax {
        let (x, y, _) = closest_roots(&a, &b).unwrap_or_default();
        return Err(DiophantineError::NotCoprime {
            root: format_root((x + y) * 0.5),
            a_root: format_root(x),
            b_root: format_root(y),
            sigma: smin / smax,
        });
    }
    let x = svd
        .solve(&rhs, 0.0)
        .map_err(|e| DiophantineError::Invalid(format!("SVD solve: {e}")))?;
    let r = Poly::new((0..=nr).map(|j| x[j] / ka).collect());
    let s = Poly::new((0..=ns).map(|j| x[nr + 1 + j] / kb).collect());
    let check = a.mul(&r).add(&b.mul(&s));
    let len = check.coeffs().len().max(p.coeffs().len());
    let residual = (0..len)
        .map(|k| (check.coeff(k) - p.coeff(k)).abs())
        .fold(0.0, f64::max);
    Ok(Solution {
        r,
        s,
        condition: smax / smin,
        residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_textbook_case_exactly() {
        // A = (1 - q^-1)(1 - 0.5 q^-1), B = q^-1 (1 + 0.5 q^-1), P = (1 - 0.2 q^-1)^3.
        let a = Poly::new(vec![1.0, -1.0]).mul(&Poly::new(vec![1.0, -0.5]));
        let b = Poly::new(vec![0.0, 1.0, 0.5]);
        let p = Poly::from_roots(&[Complex::new(0.2, 0.0); 3]);
        let (nr, ns) = minimal_degrees(a.degree(), b.degree(), p.degree());
        assert_eq!((nr, ns), (1, 1));
        let sol = solve(&a, &b, &p, nr).expect("coprime");
        let got = a.mul(&sol.r).add(&b.mul(&sol.s));
        for k in 0..4 {
            assert!(
                (got.coeff(k) - p.coeff(k)).abs() < 1e-14,
                "{k}: {got} vs {p}"
            );
        }
        assert!(
            (sol.r.coeff(0) - 1.0).abs() < 1e-15,
            "R is monic when B has a delay"
        );
        assert!(sol.residual < 1e-14 && sol.condition < 100.0);
    }

    #[test]
    fn names_the_common_root() {
        let a = Poly::new(vec![1.0, -1.0]).mul(&Poly::new(vec![1.0, -0.9]));
        let b = Poly::new(vec![0.0, 2.0, -1.8]); // 2 q^-1 (1 - 0.9 q^-1)
        let p = Poly::from_roots(&[Complex::new(0.5, 0.0); 3]);
        let err = solve(&a, &b, &p, 1).expect_err("not coprime");
        let text = err.to_string();
        assert!(text.contains("z = 0.900000"), "{text}");
        // B(1) = 0 shares the integrator's root z = 1.
        let b = Poly::new(vec![0.0, 1.0, -1.0]);
        let text = solve(&a, &b, &p, 1).expect_err("zero gain").to_string();
        assert!(text.contains("z = 1.000000"), "{text}");
    }

    #[test]
    fn scaling_of_b_does_not_matter() {
        let a = Poly::new(vec![1.0, -1.0]).mul(&Poly::new(vec![1.0, -1.77, 0.78]));
        let p = Poly::from_roots(&[
            Complex::from_polar(0.96, 0.035),
            Complex::from_polar(0.96, -0.035),
            Complex::new(0.8, 0.0),
            Complex::new(0.8, 0.0),
        ]);
        let b1 = Poly::new(vec![0.0, -7.9e-4, 4.1e-3]);
        let s1 = solve(&a, &b1, &p, 1).expect("coprime");
        let s2 = solve(&a, &b1.scale(1.0e4), &p, 1).expect("coprime");
        assert!((s1.condition - s2.condition).abs() < 1e-6 * s1.condition);
        for k in 0..3 {
            let (x, y) = (s1.s.coeff(k), s2.s.coeff(k) * 1.0e4);
            assert!((x - y).abs() < 1e-9 * x.abs(), "{x} vs {y}");
        }
    }

    #[test]
    fn a_larger_p_raises_the_degree_of_r() {
        let a = Poly::new(vec![1.0, -1.0]).mul(&Poly::new(vec![1.0, -0.5]));
        let b = Poly::new(vec![0.0, 1.0]);
        let p = Poly::from_roots(&[Complex::new(0.3, 0.0); 4]);
        let (nr, ns) = minimal_degrees(a.degree(), b.degree(), p.degree());
        assert_eq!((nr, ns), (2, 1));
        let sol = solve(&a, &b, &p, nr).expect("coprime");
        assert!(sol.residual < 1e-13);
        assert!(solve(&a, &b, &p, 1).is_err(), "R too short for P");
    }
}
