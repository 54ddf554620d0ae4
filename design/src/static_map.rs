//! The static characteristic (steady-state speed against command) and what the design takes
//! from it: the low region's feed-forward table (its inverse) and the region boundaries.
//!
//! The map comes as sampled `(command, speed)` points: a slow ramp up and down or a staircase
//! from a characterisation run, or a NARX model evaluated at steady state (the caller supplies
//! them). Steps:
//!
//! 1. **monotone fit**: the points sorted by command, equal commands averaged, and the
//!    isotonic (non-decreasing) least-squares fit by pool-adjacent-violators. Ramp-up and
//!    ramp-down points together give the curve between the two branches (the controller
//!    inverts the valve's play separately);
//! 2. **dead band**: the largest command whose fitted speed is at most `moving` (rev/min): the
//!    table starts at (0, that command), so any speed above 0 asks for at least the break-away
//!    command;
//! 3. **inverse table**: the fitted curve above the dead band as (speed, command), plateaus
//!    replaced by their mid command, then `n` points chosen greedily where the piecewise-linear
//!    interpolant errs most (in commands), ends always kept: speeds strictly increasing,
//!    commands non-decreasing;
//! 4. **boundaries**: a continuous piecewise-linear fit of speed against command with two
//!    knots (least squares by QR for every pair of candidate knots, the best pair kept) on the
//!    moving part; the region boundaries are the fitted speeds at the knots. A band around each
//!    is at least `min_band` and at least twice the gap between the ramp-up and ramp-down
//!    branches there (branches told apart by the sign of the command's change between
//!    successive points).

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Why the map cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct MapError(pub String);

/// The fitted monotone map, sorted by command.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonotoneMap {
    /// Distinct commands, increasing.
    pub command: Vec<f64>,
    /// Fitted speed at each, non-decreasing.
    pub speed: Vec<f64>,
}

impl MonotoneMap {
    /// Speed at command `u` (linear interpolation, flat beyond the ends).
    pub fn speed_at(&self, u: f64) -> f64 {
        interpolate(&self.command, &self.speed, u)
    }
}

/// Linear interpolation in a table with increasing `xs`, flat beyond its ends.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    if x <= xs[0] {
        return ys[0];
    }
    for i in 1..xs.len() {
        if x < xs[i] {
            let t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            return ys[i - 1] + t * (ys[i] - ys[i - 1]);
        }
    }
    ys[ys.len() - 1]
}

/// The isotonic fit of `points` (command, speed).
pub fn monotone_fit(points: &[[f64; 2]]) -> Result<MonotoneMap, MapError> {
    if let Some(p) = points
        .iter()
        .find(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(MapError(format!(
            "the static map has a point that is not finite: ({}, {})",
            p[0], p[1]
        )));
    }
    let mut sorted: Vec<[f64; 2]> = points.to_vec();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]));
    // Blocks of (command, mean speed, weight); equal commands pooled first.
    let mut xs: Vec<f64> = Vec::new();
    let mut blocks: Vec<(f64, f64, usize)> = Vec::new(); // (sum, weight, first index in xs)
    let mut means: Vec<(f64, f64)> = Vec::new();
    for p in &sorted {
        match (xs.last(), means.last_mut()) {
            (Some(&x), Some(m)) if x == p[0] => {
                m.0 += p[1];
                m.1 += 1.0;
            }
            _ => {
                xs.push(p[0]);
                means.push((p[1], 1.0));
            }
        }
    }
    if xs.len() < 2 {
        return Err(MapError(format!(
            "the static map has {} distinct command(s): at least two are needed",
            xs.len()
        )));
    }
    // Pool adjacent violators.
    for (i, &(sum, w)) in means.iter().enumerate() {
        blocks.push((sum, w, i));
        while blocks.len() > 1 {
            let n = blocks.len();
            let (s1, w1, _) = blocks[n - 2];
            let (s2, w2, _) = blocks[n - 1];
            if s1 / w1 > s2 / w2 {
                let start = blocks[n - 2].2;
                blocks.truncate(n - 2);
                blocks.push((s1 + s2, w1 + w2, start));
            } else {
                break;
            }
        }
    }
    let mut speed = vec![0.0; xs.len()];
    for (k, &(s, w, start)) in blocks.iter().enumerate() {
        let end = blocks.get(k + 1).map_or(xs.len(), |b| b.2);
        for v in &mut speed[start..end] {
            *v = s / w;
        }
    }
    Ok(MonotoneMap { command: xs, speed })
}

/// The feed-forward table: the inverse of the static map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeedForwardTable {
    /// Speeds, strictly increasing (the first is 0).
    pub speeds: Vec<f64>,
    /// Commands, non-decreasing.
    pub commands: Vec<f64>,
    /// The dead band's edge: the largest command at which the fitted speed is still 0.
    pub dead_band_command: f64,
    /// Largest error of the table against the fitted inverse, in commands.
    pub max_error: f64,
}

/// The inverse curve (speed, command) above the dead band, strictly increasing in speed.
fn inverse_curve(map: &MonotoneMap, moving: f64) -> Result<(f64, Vec<f64>, Vec<f64>), MapError> {
    let edge = map
        .speed
        .iter()
        .rposition(|&v| v <= moving)
        .map(|i| map.command[i]);
    let Some(dead_band) = edge else {
        return Err(MapError(format!(
            "the static map never stands still (every fitted speed is above {moving} rev/min): \
             the dead band cannot be found; extend the characterisation to lower commands"
        )));
    };
    let mut speeds = vec![0.0];
    let mut commands = vec![dead_band];
    let mut i = map.speed.iter().rposition(|&v| v <= moving).unwrap_or(0) + 1;
    while i < map.speed.len() {
        let mut j = i;
        while j + 1 < map.speed.len() && map.speed[j + 1] == map.speed[i] {
            j += 1;
        }
        let mid = 0.5 * (map.command[i] + map.command[j]);
        if map.speed[i] > *speeds.last().unwrap_or(&0.0) {
            speeds.push(map.speed[i]);
            commands.push(mid);
        }
        i = j + 1;
    }
    if speeds.len() < 2 {
        return Err(MapError(format!(
            "the static map never moves (no fitted speed above {moving} rev/min): raise the \
             commands of the characterisation"
        )));
    }
    Ok((dead_band, speeds, commands))
}

/// The feed-forward table of `n` points (n >= 2) from the map; `moving` is the speed
/// (rev/min) up to which the motor counts as standing still.
pub fn feed_forward(
    map: &MonotoneMap,
    n: usize,
    moving: f64,
) -> Result<FeedForwardTable, MapError> {
    if n < 2 {
        return Err(MapError(format!(
            "a feed-forward table needs at least 2 points, not {n}"
        )));
    }
    let (dead_band, xs, ys) = inverse_curve(map, moving)?;
    let mut keep = vec![0, xs.len() - 1];
    keep.dedup();
    let error_of = |keep: &[usize]| {
        let (kx, ky): (Vec<f64>, Vec<f64>) = keep.iter().map(|&i| (xs[i], ys[i])).unzip();
        (0..xs.len())
            .map(|i| (i, (interpolate(&kx, &ky, xs[i]) - ys[i]).abs()))
            .fold((0, 0.0f64), |best, x| if x.1 > best.1 { x } else { best })
    };
    while keep.len() < n.min(xs.len()) {
        let (worst, err) = error_of(&keep);
        if err <= 0.0 {
            break;
        }
        keep.push(worst);
        keep.sort_unstable();
    }
    let (_, max_error) = error_of(&keep);
    Ok(FeedForwardTable {
        speeds: keep.iter().map(|&i| xs[i]).collect(),
        commands: keep.iter().map(|&i| ys[i]).collect(),
        dead_band_command: dead_band,
        max_error,
    })
}

/// Region boundaries and bands, rev/min.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Schedule {
    /// Low/medium boundary.
    pub low_medium: f64,
    /// Full width of its band.
    pub low_medium_band: f64,
    /// Medium/high boundary.
    pub medium_high: f64,
    /// Full width of its band.
    pub medium_high_band: f64,
    /// The knots in commands (when found from a map).
    pub knot_commands: Option<[f64; 2]>,
    /// Slopes of the three pieces, speed per command (when found from a map).
    pub slopes: Option<[f64; 3]>,
    /// Root-mean-square residual of the piecewise-linear fit, rev/min (when from a map).
    pub fit_rms: Option<f64>,
}

/// Continuous piecewise-linear least squares with knots `k1 < k2`: (coefficients, SSE).
fn hinge_fit(u: &[f64], y: &[f64], k1: f64, k2: f64) -> Option<(DVector<f64>, f64)> {
    let n = u.len();
    let m = DMatrix::from_fn(n, 4, |i, j| match j {
        0 => 1.0,
        1 => u[i] - k1,
        2 => (u[i] - k1).max(0.0),
        _ => (u[i] - k2).max(0.0),
    });
    let rhs = DVector::from_column_slice(y);
    let qr = m.clone().qr();
    let r = qr.r();
    if (0..4).any(|i| r[(i, i)].abs() < 1e-12 * r[(0, 0)].abs()) {
        return None;
    }
    let qtb = qr.q().transpose() * &rhs;
    let x = r.solve_upper_triangular(&qtb)?;
    let resid = &m * &x - rhs;
    Some((x, resid.norm_squared()))
}

/// Boundaries from the map: the two knots where the slope of the moving part changes most.
pub fn schedule_from_map(
    points: &[[f64; 2]],
    map: &MonotoneMap,
    moving: f64,
    min_band: f64,
) -> Result<Schedule, MapError> {
    let first = map
        .speed
        .iter()
        .rposition(|&v| v <= moving)
        .map_or(0, |i| i + 1);
    let (u, y) = (&map.command[first..], &map.speed[first..]);
    if u.len() < 12 {
        return Err(MapError(format!(
            "the moving part of the static map has {} distinct commands: at least 12 are needed \
             to find two region boundaries; give the boundaries instead",
            u.len()
        )));
    }
    // Candidate knots: up to 60 commands spread over the moving part, 3 points kept clear of
    // each end and of each other.
    let margin = 3;
    let candidates: Vec<usize> = {
        let span = u.len() - 2 * margin;
        let count = span.min(60);
        (0..count)
            .map(|k| margin + k * (span - 1) / (count - 1).max(1))
            .collect()
    };
    let mut best: Option<(f64, f64, f64, DVector<f64>)> = None;
    for (a, &i) in candidates.iter().enumerate() {
        for &j in &candidates[a + 1..] {
            if j < i + margin {
                continue;
            }
            if let Some((x, sse)) = hinge_fit(u, y, u[i], u[j])
                && best.as_ref().is_none_or(|b| sse < b.2)
            {
                best = Some((u[i], u[j], sse, x));
            }
        }
    }
    let Some((k1, k2, sse, x)) = best else {
        return Err(MapError(
            "no piecewise-linear fit of the static map is well posed: give the boundaries instead"
                .into(),
        ));
    };
    let at = |c: f64| x[0] + x[1] * (c - k1) + x[2] * (c - k1).max(0.0) + x[3] * (c - k2).max(0.0);
    // Ramp-up and ramp-down branches (time order), for the bands.
    let branch = |up: bool| -> Vec<[f64; 2]> {
        points
            .windows(2)
            .filter(|w| {
                if up {
                    w[1][0] > w[0][0]
                } else {
                    w[1][0] < w[0][0]
                }
            })
            .map(|w| w[1])
            .collect()
    };
    let gap = |c: f64| -> f64 {
        let (up, down) = (branch(true), branch(false));
        if up.len() < 2 || down.len() < 2 {
            return 0.0;
        }
        let fit = |b: &[[f64; 2]]| monotone_fit(b).ok().map(|m| m.speed_at(c));
        match (fit(&up), fit(&down)) {
            (Some(a), Some(b)) => (a - b).abs(),
            _ => 0.0,
        }
    };
    let band = |c: f64| min_band.max(2.0 * gap(c));
    Ok(Schedule {
        low_medium: at(k1),
        low_medium_band: band(k1),
        medium_high: at(k2),
        medium_high_band: band(k2),
        knot_commands: Some([k1, k2]),
        slopes: Some([x[1], x[1] + x[2], x[1] + x[2] + x[3]]),
        fit_rms: Some((sse / u.len() as f64).sqrt()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map shaped like the rig's: dead band to 750, steep to 900, then two gentler slopes.
    fn rig(u: f64) -> f64 {
        if u <= 750.0 {
            0.0
        } else if u <= 900.0 {
            390.0 * (u - 750.0) / 150.0
        } else if u <= 1100.0 {
            390.0 + 150.0 * (u - 900.0) / 200.0
        } else {
            540.0 + 40.0 * (u - 1100.0) / 200.0
        }
    }

    fn ramp() -> Vec<[f64; 2]> {
        let up = (0..=150).map(|k| 600.0 + 5.0 * f64::from(k));
        let down = (0..=150).rev().map(|k| 600.0 + 5.0 * f64::from(k));
        up.chain(down).map(|u| [u, rig(u)]).collect()
    }

    #[test]
    fn isotonic_fit_pools_violators() {
        let m = monotone_fit(&[[1.0, 1.0], [2.0, 3.0], [3.0, 2.0], [4.0, 4.0], [2.0, 3.0]])
            .expect("valid");
        assert_eq!(m.command, vec![1.0, 2.0, 3.0, 4.0]);
        // (3 + 3)/2 at 2 and 2 at 3 violate: pooled to (3 + 3 + 2) / 3.
        let pooled = 8.0 / 3.0;
        assert_eq!(m.speed, vec![1.0, pooled, pooled, 4.0]);
    }

    #[test]
    fn feed_forward_inverts_the_map_and_starts_at_the_dead_band() {
        let m = monotone_fit(&ramp()).expect("valid");
        let t = feed_forward(&m, 8, 1.0).expect("valid");
        // Piecewise linear with four pieces: fewer points than asked already fit exactly.
        assert!(t.speeds.len() <= 8);
        assert_eq!((t.speeds[0], t.commands[0]), (0.0, 750.0));
        assert!(t.speeds.windows(2).all(|w| w[1] > w[0]));
        assert!(t.commands.windows(2).all(|w| w[1] >= w[0]));
        assert!(t.max_error < 1e-9, "{}", t.max_error);
        for v in [100.0, 390.0, 450.0, 560.0] {
            let u = interpolate(&t.speeds, &t.commands, v);
            assert!((rig(u) - v).abs() < 1e-9, "{v}: {u}");
        }
    }

    #[test]
    fn boundaries_are_where_the_slope_changes() {
        let pts = ramp();
        let m = monotone_fit(&pts).expect("valid");
        let s = schedule_from_map(&pts, &m, 1.0, 10.0).expect("valid");
        let [k1, k2] = s.knot_commands.expect("from map");
        assert!(
            (k1 - 900.0).abs() <= 5.0 && (k2 - 1100.0).abs() <= 5.0,
            "{s:?}"
        );
        assert!((s.low_medium - 390.0).abs() < 15.0, "{s:?}");
        assert!((s.medium_high - 540.0).abs() < 15.0, "{s:?}");
        assert_eq!(s.low_medium_band, 10.0);
    }

    #[test]
    fn a_map_that_never_stops_or_never_moves_is_refused() {
        let moving: Vec<[f64; 2]> = (0..20)
            .map(|k| [f64::from(k), 10.0 + f64::from(k)])
            .collect();
        let m = monotone_fit(&moving).expect("valid");
        assert!(
            feed_forward(&m, 8, 1.0)
                .unwrap_err()
                .0
                .contains("dead band")
        );
        let still: Vec<[f64; 2]> = (0..20).map(|k| [f64::from(k), 0.0]).collect();
        let m = monotone_fit(&still).expect("valid");
        assert!(
            feed_forward(&m, 8, 1.0)
                .unwrap_err()
                .0
                .contains("never moves")
        );
    }
}
