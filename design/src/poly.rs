//! Polynomials in the backward shift operator `q^-1`: `P(q^-1) = p0 + p1 q^-1 + ... + pn q^-n`,
//! stored as `[p0, p1, ..., pn]`. The z-plane roots of `P` are those of
//! `z^n P(z^-1) = p0 z^n + p1 z^(n-1) + ... + pn`; leading zero coefficients are pure delays
//! (`q^-k`) and have no finite root, trailing zeros are roots at `z = 0`.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A complex number (for roots and frequency responses).
pub type Complex = nalgebra::Complex<f64>;

/// Serialises z-plane roots as `[re, im]` pairs.
pub fn serialize_roots<S: serde::Serializer>(roots: &[Complex], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(roots.len()))?;
    for z in roots {
        seq.serialize_element(&[z.re, z.im])?;
    }
    seq.end()
}

/// A polynomial in `q^-1`; element k multiplies `q^-k`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Poly(pub Vec<f64>);

impl Poly {
    /// The polynomial with coefficients `c` (`c[k]` multiplies `q^-k`); empty means 0.
    pub fn new(c: Vec<f64>) -> Poly {
        if c.is_empty() {
            Poly(vec![0.0])
        } else {
            Poly(c)
        }
    }

    /// The constant 1.
    pub fn one() -> Poly {
        Poly(vec![1.0])
    }

    /// The integrator's factor `1 - q^-1`.
    pub fn difference() -> Poly {
        Poly(vec![1.0, -1.0])
    }

    /// The coefficients, from `q^0`.
    pub fn coeffs(&self) -> &[f64] {
        &self.0
    }

    /// Coefficient of `q^-k` (0 beyond the stored ones).
    pub fn coeff(&self, k: usize) -> f64 {
        self.0.get(k).copied().unwrap_or(0.0)
    }

    /// Index of the last non-zero coefficient (0 for a constant or the zero polynomial).
    pub fn degree(&self) -> usize {
        self.0.iter().rposition(|&c| c != 0.0).unwrap_or(0)
    }

    /// Number of leading zero coefficients: the pure delay `q^-d` the polynomial contains.
    pub fn delay(&self) -> usize {
        self.0
            .iter()
            .position(|&c| c != 0.0)
            .unwrap_or(self.0.len())
    }

    /// The same polynomial without trailing zero coefficients (at least one coefficient kept).
    pub fn trimmed(&self) -> Poly {
        Poly(self.0[..=self.degree()].to_vec())
    }

    /// Product.
    pub fn mul(&self, other: &Poly) -> Poly {
        let mut out = vec![0.0; self.0.len() + other.0.len() - 1];
        for (i, x) in self.0.iter().enumerate() {
            for (j, y) in other.0.iter().enumerate() {
                out[i + j] += x * y;
            }
        }
        Poly(out)
    }

    /// Sum.
    pub fn add(&self, other: &Poly) -> Poly {
        let n = self.0.len().max(other.0.len());
        Poly((0..n).map(|k| self.coeff(k) + other.coeff(k)).collect())
    }

    /// Every coefficient times `k`.
    pub fn scale(&self, k: f64) -> Poly {
        Poly(self.0.iter().map(|c| c * k).collect())
    }

    /// `q^-k P`.
    pub fn shifted(&self, k: usize) -> Poly {
        let mut c = vec![0.0; k];
        c.extend_from_slice(&self.0);
        Poly(c)
    }

    /// `P(1)`, the sum of the coefficients (the static gain of `P`).
    pub fn at_one(&self) -> f64 {
        self.0.iter().sum()
    }

    /// `P` at `z`: `sum_k p_k z^-k` (Horner's scheme in `z^-1`).
    pub fn eval(&self, z: Complex) -> Complex {
        let w = z.inv();
        self.0
            .iter()
            .rev()
            .fold(Complex::new(0.0, 0.0), |acc, &c| acc * w + c)
    }

    /// `P(z)` and `dP/dz` at `z`, for Newton polishing of roots.
    fn eval_with_derivative(c: &[f64], z: Complex) -> (Complex, Complex) {
        // The z-plane polynomial c0 z^m + ... + cm (descending powers) and its derivative.
        let mut p = Complex::new(0.0, 0.0);
        let mut d = Complex::new(0.0, 0.0);
        for &x in c {
            d = d * z + p;
            p = p * z + x;
        }
        (p, d)
    }

    /// The polynomial `prod_i (1 - r_i q^-1)` with the given z-plane roots; complex roots
    /// must come in conjugate pairs (the imaginary parts of the product are dropped).
    pub fn from_roots(roots: &[Complex]) -> Poly {
        let mut c = vec![Complex::new(1.0, 0.0)];
        for r in roots {
            let mut next = vec![Complex::new(0.0, 0.0); c.len() + 1];
            for (k, x) in c.iter().enumerate() {
                next[k] += x;
                next[k + 1] -= x * r;
            }
            c = next;
        }
        Poly(c.into_iter().map(|x| x.re).collect())
    }

    /// The z-plane roots (finite ones; a delay has none), each polished by Newton steps.
    ///
    /// Eigenvalues of the balanced companion matrix (real Schur form), then two Newton steps
    /// on the polynomial itself.
    pub fn roots(&self) -> Vec<Complex> {
        let start = self.delay();
        if start >= self.0.len() {
            return Vec::new();
        }
        let end = self.degree();
        let c = &self.0[start..=end];
        let mut roots: Vec<Complex> = vec![Complex::new(0.0, 0.0); self.0.len() - 1 - end];
        let m = c.len() - 1;
        if m == 0 {
            return roots;
        }
        let lead = c[0];
        let mut companion = DMatrix::<f64>::zeros(m, m);
        for j in 0..m {
            companion[(0, j)] = -c[j + 1] / lead;
        }
        for i in 1..m {
            companion[(i, i - 1)] = 1.0;
        }
        balance(&mut companion);
        for z in companion.complex_eigenvalues().iter() {
            let mut z = *z;
            for _ in 0..2 {
                let (p, d) = Poly::eval_with_derivative(c, z);
                if d.norm() == 0.0 {
                    break;
                }
                let next = z - p / d;
                // Only a step that lowers |P| is taken (near a multiple root Newton is slow
                // and may overshoot).
                if Poly::eval_with_derivative(c, next).0.norm() < p.norm() {
                    z = next;
                }
            }
            roots.push(z);
        }
        // Real roots exactly real (conjugate pairs stay exact mirror images: every step above
        // is mirrored exactly for a conjugate).
        for z in &mut roots {
            if z.im.abs() <= 1e-12 * z.norm().max(1.0) {
                z.im = 0.0;
            }
        }
        roots.sort_by(|a, b| {
            b.norm()
                .total_cmp(&a.norm())
                .then(b.re.total_cmp(&a.re))
                .then(b.im.total_cmp(&a.im))
        });
        roots
    }
}

/// Parlett-Reinsch balancing: scales rows and columns by powers of 2 so that their norms are
/// close, which makes the eigenvalues of a companion matrix much more accurate.
fn balance(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    let radix = 2.0f64;
    loop {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            // Numerical Recipes' `balanc`: c is scaled by radix^2 per step of f.
            let s = c + r;
            let mut f = 1.0;
            let mut cc = c;
            while cc < r / radix {
                f *= radix;
                cc *= radix * radix;
            }
            while cc > r * radix {
                f /= radix;
                cc /= radix * radix;
            }
            if (cc + r) / f < 0.95 * s {
                converged = false;
                for j in 0..n {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
}

impl fmt::Display for Poly {
    /// `1 - 1.774 q^-1 + 0.7781 q^-2`, with every coefficient in full precision.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (k, &c) in self.0.iter().enumerate() {
            if c == 0.0 && !(first && k == self.0.len() - 1) {
                continue;
            }
            let term = match k {
                0 => String::new(),
                1 => " q^-1".to_owned(),
                _ => format!(" q^-{k}"),
            };
            if first {
                write!(f, "{c}{term}")?;
                first = false;
            } else if c < 0.0 {
                write!(f, " - {}{term}", -c)?;
            } else {
                write!(f, " + {c}{term}")?;
            }
        }
        if first {
            write!(f, "0")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Complex, b: Complex, tol: f64) -> bool {
        (a - b).norm() <= tol
    }

    #[test]
    fn arithmetic() {
        let a = Poly::new(vec![1.0, -0.5]);
        let b = Poly::new(vec![2.0, 0.0, 1.0]);
        assert_eq!(a.mul(&b).0, vec![2.0, -1.0, 1.0, -0.5]);
        assert_eq!(a.add(&b).0, vec![3.0, -0.5, 1.0]);
        assert_eq!(a.shifted(2).0, vec![0.0, 0.0, 1.0, -0.5]);
        assert_eq!(a.shifted(2).delay(), 2);
        assert_eq!(Poly::new(vec![1.0, 2.0, 0.0]).degree(), 1);
        assert_eq!(b.at_one(), 3.0);
        assert_eq!(format!("{}", a.mul(&b)), "2 - 1 q^-1 + 1 q^-2 - 0.5 q^-3");
    }

    #[test]
    fn eval_is_the_sum_of_powers_of_z_inverse() {
        let p = Poly::new(vec![1.0, -1.5, 0.7]);
        let z = Complex::from_polar(0.9, 0.3);
        let want = Complex::new(1.0, 0.0) - z.inv() * 1.5 + z.inv() * z.inv() * 0.7;
        assert!(close(p.eval(z), want, 1e-14));
    }

    #[test]
    fn roots_and_from_roots_are_inverse() {
        let want = [
            Complex::new(0.95, 0.0),
            Complex::from_polar(0.8, 0.4),
            Complex::from_polar(0.8, -0.4),
            Complex::new(-0.3, 0.0),
        ];
        let p = Poly::from_roots(&want).shifted(1);
        let mut got = p.roots();
        assert_eq!(got.len(), 4, "a delay has no root: {got:?}");
        for w in want {
            let i = got
                .iter()
                .position(|g| close(*g, w, 1e-12))
                .unwrap_or_else(|| panic!("{w} not in {got:?}"));
            got.remove(i);
        }
        // Trailing zeros are roots at the origin.
        let q = Poly::new(vec![1.0, -0.5, 0.0, 0.0]);
        let r = q.roots();
        assert_eq!(r.len(), 3);
        assert!(close(r[0], Complex::new(0.5, 0.0), 1e-15));
        assert_eq!(r[2], Complex::new(0.0, 0.0));
    }

    #[test]
    fn roots_of_a_badly_scaled_polynomial_are_accurate() {
        // Roots spanning four decades: balancing keeps them accurate.
        let want = [1.0e-3, 0.05, 0.5, 0.999];
        let roots: Vec<Complex> = want.iter().map(|&r| Complex::new(r, 0.0)).collect();
        let got = Poly::from_roots(&roots).roots();
        for w in want {
            assert!(
                got.iter().any(|g| (g.re - w).abs() <= 1e-12 * w.max(1e-3)),
                "{w}: {got:?}"
            );
        }
    }
}
