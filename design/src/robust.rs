//! Robustness of an RST loop on a model: closed-loop poles, and on the unit circle the gain,
//! phase, delay and modulus margins and the peaks of the sensitivity functions.
//!
//! With the plant `q^-nk B / A` (here `Bd = q^-nk B`) and the controller `R u = T r - S y`:
//!
//! ```text
//! L    = Bd S / (A R)           open loop, cut at the plant input
//! P    = A R + Bd S             closed-loop characteristic polynomial
//! Syp  = A R / P  = 1 / (1 + L) output sensitivity;  modulus margin = min |1 + L| = 1 / max |Syp|
//! Sup  = -A S / P               input sensitivity (from an output disturbance to u)
//! Typ  = Bd S / P               complementary sensitivity
//! ```
//!
//! The functions are evaluated at `z = exp(i w)` on a grid of `n` frequencies
//! `w_k = pi k / n`, k = 1..n (0 excluded: the integrator's pole); crossings of `|L| = 1` and of
//! the negative real axis are refined by bisection, and the extrema by golden-section search
//! around the best grid point. Landau's rule for a robust design: modulus margin >= 0.5
//! (a sensitivity peak below 6 dB; it implies a gain margin >= 2 and a phase margin >= 29 deg)
//! and a delay margin of at least one sample.

use crate::poly::{Complex, Poly};
use serde::Serialize;
use std::f64::consts::PI;

/// Default number of grid frequencies.
pub const GRID: usize = 2048;

/// Landau's modulus-margin rule.
pub const MODULUS_RULE: f64 = 0.5;

/// One closed-loop pole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pole {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
    /// Modulus (< 1: stable).
    pub modulus: f64,
}

impl From<Complex> for Pole {
    fn from(z: Complex) -> Self {
        Pole {
            re: z.re,
            im: z.im,
            modulus: z.norm(),
        }
    }
}

/// Robustness figures of one loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Robustness {
    /// Roots of `P = A R + Bd S` as the controller and model give it.
    pub closed_loop_poles: Vec<Pole>,
    /// Whether every closed-loop pole is inside the unit circle.
    pub stable: bool,
    /// Largest closed-loop pole modulus.
    pub max_pole_modulus: f64,
    /// Modulus margin, min over the unit circle of |1 + L|.
    pub modulus_margin: f64,
    /// Where it is attained, rad/s.
    pub modulus_margin_frequency: f64,
    /// Gain margin: smallest 1/|L| at a crossing of the negative real axis with |L| < 1
    /// (infinite when there is none).
    pub gain_margin: f64,
    /// The same in dB.
    pub gain_margin_db: f64,
    /// Its frequency (phase crossover), rad/s (NaN when none).
    pub phase_crossover_frequency: f64,
    /// Largest 1/|L| (< 1) at a crossing with |L| > 1: how far the gain may fall (NaN: none).
    pub gain_reduction_margin: f64,
    /// Phase margin, degrees: smallest 180 + arg L at a crossing of |L| = 1 (infinite: none).
    pub phase_margin_deg: f64,
    /// Its frequency (gain crossover), rad/s (NaN when none).
    pub gain_crossover_frequency: f64,
    /// Delay margin: smallest phase margin / crossover frequency over the crossings, s.
    pub delay_margin: f64,
    /// The same in samples.
    pub delay_margin_samples: f64,
    /// Peak of |Syp|, dB (= -20 log10 of the modulus margin).
    pub sensitivity_peak_db: f64,
    /// Peak of |Sup| (command units per output unit).
    pub input_sensitivity_peak: f64,
    /// Peak of |Typ|, dB.
    pub complementary_peak_db: f64,
    /// Modulus margin >= 0.5 and delay margin >= one sample.
    pub meets_landau_rule: bool,
}

/// The loop's polynomials, evaluated together on the unit circle.
struct Loop {
    /// `A R`.
    den: Poly,
    /// `Bd S`.
    num: Poly,
    /// `A S`.
    a_s: Poly,
}

/// The loop's values at one frequency.
#[derive(Clone, Copy)]
struct At {
    /// `Bd S`.
    num: Complex,
    /// `A R`.
    den: Complex,
    /// `A S`.
    a_s: Complex,
}

/// `|z|` without `hypot`'s care for overflow (the magnitudes here are far from it), which
/// makes the grid several times faster.
fn abs(z: Complex) -> f64 {
    z.norm_sqr().sqrt()
}

impl At {
    fn l(&self) -> Complex {
        self.num / self.den
    }
    /// `|1 + L| = |P| / |A R|`.
    fn distance(&self) -> f64 {
        (self.num + self.den).norm_sqr().sqrt() / abs(self.den)
    }
    /// `|Sup| = |A S| / |P|`.
    fn sup(&self) -> f64 {
        abs(self.a_s) / abs(self.num + self.den)
    }
    /// `|Typ| = |Bd S| / |P|`.
    fn typ(&self) -> f64 {
        abs(self.num) / abs(self.num + self.den)
    }
}

/// Horner's scheme in `w = z^-1`.
fn horner(p: &Poly, w: Complex) -> Complex {
    p.coeffs()
        .iter()
        .rev()
        .fold(Complex::new(0.0, 0.0), |acc, &c| acc * w + c)
}

impl Loop {
    /// The values at `z = exp(i x)` (on the unit circle `z^-1` is the conjugate).
    fn at(&self, x: f64) -> At {
        let (sin, cos) = x.sin_cos();
        let w = Complex::new(cos, -sin);
        At {
            num: horner(&self.num, w),
            den: horner(&self.den, w),
            a_s: horner(&self.a_s, w),
        }
    }
    fn l(&self, x: f64) -> Complex {
        self.at(x).l()
    }
}

/// Golden-section search for the minimum of `f` on `[a, b]`, to a relative width of 1e-10
/// (near a minimum `f` is flat, so the value is then exact to rounding).
fn golden_min(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while (b - a).abs() > 1e-10 * b.abs().max(1e-300) {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    if fc < fd { (c, fc) } else { (d, fd) }
}

/// The root of `f` in `[a, b]` where `f` changes sign: the Illinois variant of regula falsi
/// (superlinear), bracketing kept, to machine precision.
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let (mut fa, mut fb) = (f(a), f(b));
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut side = 0;
    for _ in 0..200 {
        let c = (a * fb - b * fa) / (fb - fa);
        let c = if c > a && c < b { c } else { 0.5 * (a + b) };
        let fc = f(c);
        if fc == 0.0 || (b - a) <= 4.0 * f64::EPSILON * b.abs() {
            return c;
        }
        if (fc < 0.0) == (fb < 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (a + b)
}

/// Index of the smallest value.
fn argmin(values: &[f64]) -> usize {
    (0..values.len())
        .min_by(|&i, &j| values[i].total_cmp(&values[j]))
        .unwrap_or(0)
}

/// Robustness of the loop `A R + Bd S` (`bd` includes the delay) at sample period `ts` on a
/// grid of `n` frequencies.
pub fn analyse(a: &Poly, bd: &Poly, r: &Poly, s: &Poly, ts: f64, n: usize) -> Robustness {
    let lp = Loop {
        den: a.mul(r),
        num: bd.mul(s),
        a_s: a.mul(s),
    };
    let p = lp.den.add(&lp.num);
    let poles: Vec<Pole> = p.roots().into_iter().map(Pole::from).collect();
    let max_pole_modulus = poles.iter().map(|p| p.modulus).fold(0.0, f64::max);
    let n = n.max(8);
    let w: Vec<f64> = (1..=n).map(|k| PI * k as f64 / n as f64).collect();
    // One pass over the grid, without a division, square root or transcendental function per
    // point: z^-1 = exp(-i w_k) by rotation from an exact anchor every 64 points (drift below
    // 1e-14), and every figure as a square or a sign. The refinements below evaluate exactly.
    let rotation = Complex::from_polar(1.0, -PI / n as f64);
    let mut zinv = Complex::new(1.0, 0.0);
    let mut dist = Vec::with_capacity(n);
    let mut sup = Vec::with_capacity(n);
    let mut typ = Vec::with_capacity(n);
    let mut above = Vec::with_capacity(n);
    let mut im_sign = Vec::with_capacity(n);
    for (k, &x) in w.iter().enumerate() {
        zinv = if (k + 1) % 64 == 0 {
            let (sin, cos) = x.sin_cos();
            Complex::new(cos, -sin)
        } else {
            zinv * rotation
        };
        let (num, den, a_s) = (
            horner(&lp.num, zinv),
            horner(&lp.den, zinv),
            horner(&lp.a_s, zinv),
        );
        let (pn, dn) = ((num + den).norm_sqr(), den.norm_sqr());
        dist.push(pn / dn);
        sup.push(-a_s.norm_sqr() / pn);
        typ.push(-num.norm_sqr() / pn);
        above.push(num.norm_sqr() >= dn);
        // Im L has the sign of Im(num conj(den)).
        im_sign.push((num * den.conj()).im);
    }

    // Modulus margin min |1 + L|, and the peaks of |Sup| and |Typ| (maxima: minimise the
    // negative), each refined between the neighbours of its best grid point.
    let refine = |f: &dyn Fn(f64) -> f64, values: &[f64]| {
        let k = argmin(values);
        let a = if k == 0 { w[0] * 0.5 } else { w[k - 1] };
        let b = if k + 1 == w.len() { w[k] } else { w[k + 1] };
        let (x, fx) = golden_min(f, a, b);
        let fk = f(w[k]);
        if fx <= fk { (x, fx) } else { (w[k], fk) }
    };
    let (w_mod, modulus_margin) = refine(&|x: f64| lp.at(x).distance(), &dist);
    let input_sensitivity_peak = -refine(&|x: f64| -lp.at(x).sup(), &sup).1;
    let complementary_peak = -refine(&|x: f64| -lp.at(x).typ(), &typ).1;

    // Gain crossovers (|L| = 1): phase and delay margins.
    let mag = |x: f64| lp.l(x).norm_sqr().ln();
    let (mut phase_margin, mut w_gc, mut delay_margin) = (f64::INFINITY, f64::NAN, f64::INFINITY);
    for k in 1..n {
        if above[k - 1] != above[k] {
            let wc = bisect(mag, w[k - 1], w[k]);
            // 180 deg + arg L, wrapped into (-180, 180].
            let mut pm = lp.l(wc).arg() + PI;
            while pm > PI {
                pm -= 2.0 * PI;
            }
            while pm <= -PI {
                pm += 2.0 * PI;
            }
            let pm_deg = pm.to_degrees();
            if pm_deg < phase_margin {
                phase_margin = pm_deg;
                w_gc = wc / ts;
            }
            let dm = if pm > 0.0 { pm / wc } else { 0.0 };
            delay_margin = delay_margin.min(dm);
        }
    }

    // Phase crossovers (Im L = 0 with Re L < 0): gain margins.
    let im = |x: f64| lp.l(x).im;
    let (mut gain_margin, mut w_pc, mut reduction) = (f64::INFINITY, f64::NAN, f64::NAN);
    let mut crossing = |wx: f64, lx: Complex| {
        if lx.re < 0.0 {
            let g = 1.0 / lx.norm();
            if g > 1.0 {
                if g < gain_margin {
                    gain_margin = g;
                    w_pc = wx / ts;
                }
            } else if reduction.is_nan() || g > reduction {
                reduction = g;
            }
        }
    };
    // Interior crossings; the last interval ends at the Nyquist frequency, where L is real in
    // exact arithmetic (only rounding decides the sign of its imaginary part there).
    for k in 1..n - 1 {
        let (i0, i1) = (im_sign[k - 1], im_sign[k]);
        if i0 != 0.0 && (i0 < 0.0) != (i1 < 0.0) {
            let x = bisect(im, w[k - 1], w[k]);
            crossing(x, lp.l(x));
        }
    }
    let minus_one = Complex::new(-1.0, 0.0);
    crossing(PI, lp.num.eval(minus_one) / lp.den.eval(minus_one));

    let delay_samples = delay_margin;
    Robustness {
        stable: max_pole_modulus < 1.0,
        closed_loop_poles: poles,
        max_pole_modulus,
        modulus_margin,
        modulus_margin_frequency: w_mod / ts,
        gain_margin,
        gain_margin_db: 20.0 * gain_margin.log10(),
        phase_crossover_frequency: w_pc,
        gain_reduction_margin: reduction,
        phase_margin_deg: phase_margin,
        gain_crossover_frequency: w_gc,
        delay_margin: delay_samples * ts,
        delay_margin_samples: delay_samples,
        sensitivity_peak_db: -20.0 * modulus_margin.log10(),
        input_sensitivity_peak,
        complementary_peak_db: 20.0 * complementary_peak.log10(),
        meets_landau_rule: modulus_margin >= MODULUS_RULE && delay_samples >= 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A first-order plant under an integral controller, whose margins are known in closed form.
    #[test]
    fn pure_integral_control_of_a_delay() {
        // Plant q^-1 (gain 1, A = 1), controller u = k/(1 - q^-1) e: L = k q^-1 / (1 - q^-1).
        // On the unit circle |L| = k / (2 sin(w/2)) and arg L = -pi/2 - w/2 (mod 2 pi).
        let k = 0.5;
        let a = Poly::one();
        let bd = Poly::new(vec![0.0, 1.0]);
        let r = Poly::difference();
        let s = Poly::new(vec![k]);
        let rb = analyse(&a, &bd, &r, &s, 0.01, GRID);
        // Gain crossover: 2 sin(w/2) = k.
        let wc = 2.0 * (k / 2.0f64).asin();
        let pm = 180.0 - 90.0 - wc.to_degrees() / 2.0;
        assert!((rb.gain_crossover_frequency * 0.01 - wc).abs() < 1e-12);
        assert!(
            (rb.phase_margin_deg - pm).abs() < 1e-9,
            "{}",
            rb.phase_margin_deg
        );
        assert!((rb.delay_margin_samples - pm.to_radians() / wc).abs() < 1e-9);
        // Phase crossover at Nyquist: |L| = k / 2.
        assert!((rb.gain_margin - 2.0 / k).abs() < 1e-12);
        // |1 + L|: min at Nyquist, 1 - k/2.
        assert!((rb.modulus_margin - (1.0 - k / 2.0)).abs() < 1e-9);
        // Closed loop: 1 - q^-1 + k q^-1 -> pole 1 - k.
        assert!((rb.closed_loop_poles[0].re - (1.0 - k)).abs() < 1e-15);
        assert!(rb.stable && rb.meets_landau_rule);
    }

    #[test]
    fn refinement_finds_the_minimum_between_grid_points() {
        // A lightly damped plant: a sharp sensitivity peak that a coarse grid misses.
        let a = Poly::from_roots(&[
            Complex::from_polar(0.99, 0.3),
            Complex::from_polar(0.99, -0.3),
        ]);
        let bd = Poly::new(vec![0.0, 0.02]);
        let r = Poly::difference();
        let s = Poly::new(vec![0.05]);
        let fine = analyse(&a, &bd, &r, &s, 1.0, 1 << 16);
        let coarse = analyse(&a, &bd, &r, &s, 1.0, GRID);
        assert!(
            (fine.modulus_margin - coarse.modulus_margin).abs() < 1e-9,
            "{} vs {}",
            fine.modulus_margin,
            coarse.modulus_margin
        );
    }
}
