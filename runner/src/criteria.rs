//! Pass/fail criteria of a scenario: any metric of the summary compared with a bound
//! (`identify.low_armax.test.mpo.fit_percent >= 60`), and metrics of recorded signals over a
//! time window (steady-state error, overshoot, rise and settling time, IAE).

use serde::{Deserialize, Serialize};

/// A `[[criteria]]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriterionSpec {
    /// Label in the report (default: the check or the metric).
    pub name: Option<String>,
    /// `PATH OP VALUE`, PATH a dotted path into the summary (e.g. `identify.m.test.mpo.fit_percent`).
    pub check: Option<String>,
    /// For signal metrics: the recorded column, e.g. `plant.speed`.
    pub signal: Option<String>,
    /// `steady_state_error`, `overshoot_percent`, `rise_time`, `settling_time` or `iae`.
    pub metric: Option<String>,
    /// The reference value the signal should reach.
    pub target: Option<f64>,
    /// Window start, s (default: the first row).
    pub from: Option<f64>,
    /// Window end, s (default: the last row).
    pub to: Option<f64>,
    /// Settling band as a fraction of |target| (default 0.02).
    pub band: Option<f64>,
    /// Comparison for signal metrics: `<`, `<=`, `>`, `>=`, `==`, `!=`.
    pub op: Option<String>,
    /// Bound for signal metrics.
    pub bound: Option<f64>,
    /// For signal metrics: publishes the measured value as `metrics.<id>` in the summary, so
    /// that later `check`s can compare two runs (`metrics.aw < 0.5 * metrics.plain`).
    pub id: Option<String>,
}

/// The outcome of one criterion.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriterionResult {
    /// Label.
    pub name: String,
    /// What was measured.
    pub measured: serde_json::Value,
    /// The comparison.
    pub op: String,
    /// The bound.
    pub bound: serde_json::Value,
    /// Whether it holds.
    pub pass: bool,
}

/// A recorded signal: times and values.
pub struct Signal<'a> {
    /// Times.
    pub time: &'a [f64],
    /// Values.
    pub values: &'a [f64],
}

/// Why a criterion cannot be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("criterion `{name}`: {message}")]
pub struct CriterionError {
    /// The criterion.
    pub name: String,
    /// What is wrong.
    pub message: String,
}

const OPS: [&str; 6] = [">=", "<=", "==", "!=", ">", "<"];

fn compare(measured: &serde_json::Value, op: &str, bound: &serde_json::Value) -> Option<bool> {
    use serde_json::Value::*;
    match (measured, bound) {
        (Number(a), Number(b)) => {
            let (a, b) = (a.as_f64()?, b.as_f64()?);
            Some(match op {
                ">=" => a >= b,
                "<=" => a <= b,
                ">" => a > b,
                "<" => a < b,
                "==" => a == b,
                "!=" => a != b,
                _ => return None,
            })
        }
        (a, b) if op == "==" => Some(a == b),
        (a, b) if op == "!=" => Some(a != b),
        _ => None,
    }
}

/// Looks up a dotted path in the summary.
fn lookup<'a>(summary: &'a serde_json::Value, path: &str) -> Result<&'a serde_json::Value, String> {
    let mut here = summary;
    let mut walked = Vec::new();
    for key in path.split('.') {
        let next = match here {
            serde_json::Value::Object(map) => map.get(key),
            serde_json::Value::Array(list) => key.parse::<usize>().ok().and_then(|i| list.get(i)),
            _ => None,
        };
        match next {
            Some(v) => here = v,
            None => {
                let options: Vec<String> = match here {
                    serde_json::Value::Object(map) => map.keys().cloned().collect(),
                    _ => vec![],
                };
                let hint = crate::suggest::closest(key, options.iter().map(String::as_str))
                    .map(|c| format!(" (did you mean `{c}`?)"))
                    .unwrap_or_default();
                let at = if walked.is_empty() {
                    "the summary".to_owned()
                } else {
                    format!("`{}`", walked.join("."))
                };
                return Err(format!(
                    "{at} has no `{key}`{hint}; it has: {}",
                    options.join(", ")
                ));
            }
        }
        walked.push(key);
    }
    Ok(here)
}

/// The bound `PATH` or `FACTOR * PATH` (e.g. `0.7 * identify.low_armax.test.mpo.mse`): a
/// value of the same summary, so that one model can be judged against another.
fn relative_bound(summary: &serde_json::Value, text: &str) -> Result<serde_json::Value, String> {
    let (factor, path) = match text.split_once('*') {
        Some((k, p)) => {
            let k: f64 = k
                .trim()
                .parse()
                .map_err(|_| format!("`{}` is not a number", k.trim()))?;
            (Some(k), p.trim())
        }
        None => (None, text.trim()),
    };
    let value = lookup(summary, path)?;
    match factor {
        None => Ok(value.clone()),
        Some(k) => value
            .as_f64()
            .map(|v| serde_json::json!(k * v))
            .ok_or_else(|| format!("`{path}` is {value}, not a number")),
    }
}

/// Evaluates `PATH OP BOUND` against the summary; BOUND is a JSON value, another summary
/// path, or `FACTOR * PATH`.
pub fn check(
    summary: &serde_json::Value,
    name: &str,
    text: &str,
) -> Result<CriterionResult, CriterionError> {
    let fail = |message: String| CriterionError {
        name: name.to_owned(),
        message,
    };
    let (path, op, value) = OPS
        .iter()
        .find_map(|op| text.split_once(op).map(|(p, v)| (p.trim(), *op, v.trim())))
        .ok_or_else(|| {
            fail(format!(
                "`{text}`: write PATH OP VALUE with OP one of {}",
                OPS.join(" ")
            ))
        })?;
    let bound = match serde_json::from_str::<serde_json::Value>(value) {
        Ok(v) => v,
        Err(_) => relative_bound(summary, value).map_err(|e| {
            fail(format!(
                "`{value}` is not a number, true, false, a \"string\", a summary path or \
                 `FACTOR * PATH`: {e}"
            ))
        })?,
    };
    let measured = lookup(summary, path).map_err(fail)?.clone();
    let pass = compare(&measured, op, &bound).ok_or_else(|| {
        fail(format!(
            "`{path}` is {measured}, which cannot be compared with {op} {bound}"
        ))
    })?;
    Ok(CriterionResult {
        name: name.to_owned(),
        measured,
        op: op.to_owned(),
        bound,
        pass,
    })
}

/// A metric of a signal over `[from, to]` against `target`.
pub fn signal_metric(
    signal: &Signal<'_>,
    metric: &str,
    target: f64,
    window: (Option<f64>, Option<f64>),
    band: f64,
) -> Result<f64, String> {
    let idx: Vec<usize> = (0..signal.time.len())
        .filter(|&i| {
            window.0.is_none_or(|f| signal.time[i] >= f - 1e-9)
                && window.1.is_none_or(|t| signal.time[i] <= t + 1e-9)
        })
        .collect();
    if idx.len() < 2 {
        return Err("the window holds fewer than two samples".into());
    }
    let t = |k: usize| signal.time[idx[k]];
    let y = |k: usize| signal.values[idx[k]];
    let n = idx.len();
    let initial = y(0);
    let span = target - initial;
    match metric {
        "steady_state_error" => {
            // Mean absolute error over the last 10 % of the window.
            let tail = (n / 10).max(1);
            Ok((n - tail..n).map(|k| (target - y(k)).abs()).sum::<f64>() / tail as f64)
        }
        "overshoot_percent" => {
            if span == 0.0 {
                return Err("the signal starts at the target: overshoot is undefined".into());
            }
            let peak = (0..n)
                .map(|k| (y(k) - initial) / span)
                .fold(f64::MIN, f64::max);
            Ok(((peak - 1.0) * 100.0).max(0.0))
        }
        "rise_time" => {
            if span == 0.0 {
                return Err("the signal starts at the target: rise time is undefined".into());
            }
            let reach = |level: f64| (0..n).find(|&k| (y(k) - initial) / span >= level).map(t);
            match (reach(0.1), reach(0.9)) {
                (Some(a), Some(b)) => Ok(b - a),
                _ => Ok(f64::INFINITY),
            }
        }
        "settling_time" => {
            let tolerance = band * target.abs().max(f64::MIN_POSITIVE);
            let last_out = (0..n).rev().find(|&k| (y(k) - target).abs() > tolerance);
            Ok(match last_out {
                None => 0.0,
                Some(k) if k + 1 == n => f64::INFINITY,
                Some(k) => t(k + 1) - t(0),
            })
        }
        "iae" => Ok((1..n)
            .map(|k| 0.5 * ((target - y(k)).abs() + (target - y(k - 1)).abs()) * (t(k) - t(k - 1)))
            .sum()),
        other => Err(format!(
            "unknown metric `{other}`; use steady_state_error, overshoot_percent, rise_time, settling_time or iae"
        )),
    }
}

/// Evaluates a signal criterion.
pub fn signal_check(
    spec: &CriterionSpec,
    name: &str,
    signal: &Signal<'_>,
) -> Result<CriterionResult, CriterionError> {
    let fail = |message: String| CriterionError {
        name: name.to_owned(),
        message,
    };
    let metric = spec
        .metric
        .as_deref()
        .ok_or_else(|| fail("a signal criterion needs `metric`".into()))?;
    let target = spec
        .target
        .ok_or_else(|| fail("a signal criterion needs `target`".into()))?;
    let op = spec.op.as_deref().unwrap_or("<=");
    if !OPS.contains(&op) {
        return Err(fail(format!("op = \"{op}\": use one of {}", OPS.join(" "))));
    }
    let bound = spec
        .bound
        .ok_or_else(|| fail("a signal criterion needs `bound`".into()))?;
    let value = signal_metric(
        signal,
        metric,
        target,
        (spec.from, spec.to),
        spec.band.unwrap_or(0.02),
    )
    .map_err(fail)?;
    let measured = serde_json::Number::from_f64(value)
        .map(serde_json::Value::Number)
        .unwrap_or(serde_json::Value::Null);
    let bound = serde_json::json!(bound);
    let pass = compare(&measured, op, &bound).unwrap_or(false);
    Ok(CriterionResult {
        name: name.to_owned(),
        measured,
        op: op.to_owned(),
        bound,
        pass,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_compare_paths_and_explain_typos() {
        let summary = serde_json::json!({"identify": {"low": {"test": {"mpo": {"fit_percent": 72.5}}, "pass": true}}});
        assert!(
            check(&summary, "c", "identify.low.test.mpo.fit_percent >= 60")
                .expect("ok")
                .pass
        );
        assert!(
            !check(&summary, "c", "identify.low.test.mpo.fit_percent < 60")
                .expect("ok")
                .pass
        );
        assert!(
            check(&summary, "c", "identify.low.pass == true")
                .expect("ok")
                .pass
        );
        let e = check(&summary, "c", "identify.lwo.test >= 1").expect_err("typo");
        assert!(e.message.contains("did you mean `low`?"), "{e}");
    }

    #[test]
    fn one_model_is_judged_against_another() {
        let summary = serde_json::json!({"identify": {
            "rbf": {"mse": 0.6, "tests_passed": 5},
            "armax": {"mse": 1.0, "tests_passed": 3}}});
        let r = check(
            &summary,
            "c",
            "identify.rbf.mse <= 0.7 * identify.armax.mse",
        )
        .expect("ok");
        assert!(r.pass);
        assert_eq!(r.bound, serde_json::json!(0.7));
        assert!(
            !check(
                &summary,
                "c",
                "identify.rbf.mse <= 0.5 * identify.armax.mse"
            )
            .expect("ok")
            .pass
        );
        assert!(
            check(
                &summary,
                "c",
                "identify.rbf.tests_passed > identify.armax.tests_passed"
            )
            .expect("ok")
            .pass
        );
        let e =
            check(&summary, "c", "identify.rbf.mse <= 0.7 * identify.armx.mse").expect_err("typo");
        assert!(e.message.contains("did you mean `armax`?"), "{e}");
        let e =
            check(&summary, "c", "identify.rbf.mse <= x * identify.armax.mse").expect_err("factor");
        assert!(e.message.contains("`x` is not a number"), "{e}");
    }

    #[test]
    fn step_metrics_on_a_known_response() {
        // First-order step 0 -> 1 with tau = 1 s, sampled at 1 ms, plus a 10 % overshoot bump.
        let time: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-3).collect();
        let values: Vec<f64> = time.iter().map(|&t| 1.0 - (-t).exp()).collect();
        let s = Signal {
            time: &time,
            values: &values,
        };
        let rise = signal_metric(&s, "rise_time", 1.0, (None, None), 0.02).expect("rise");
        assert!((rise - 9f64.ln()).abs() < 2e-3, "rise {rise}");
        let settle = signal_metric(&s, "settling_time", 1.0, (None, None), 0.02).expect("settle");
        assert!((settle - 50f64.ln()).abs() < 2e-3, "settle {settle}");
        assert_eq!(
            signal_metric(&s, "overshoot_percent", 1.0, (None, None), 0.02).expect("os"),
            0.0
        );
        let iae = signal_metric(&s, "iae", 1.0, (None, None), 0.02).expect("iae");
        assert!((iae - (1.0 - (-10f64).exp())).abs() < 1e-3, "iae {iae}");
        let bumped: Vec<f64> = values
            .iter()
            .zip(&time)
            .map(|(v, &t)| v + 0.1 * (-(t - 3.0).powi(2) * 10.0).exp())
            .collect();
        let os = signal_metric(
            &Signal {
                time: &time,
                values: &bumped,
            },
            "overshoot_percent",
            1.0,
            (None, None),
            0.02,
        )
        .expect("os");
        assert!(os > 5.0 && os < 10.5, "{os}");
    }
}
