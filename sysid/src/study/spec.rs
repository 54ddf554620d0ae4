//! Model specifications as users write them: `KIND:key=value,...`, e.g.
//! `arx:na=2,nb=2,nk=1`, `armax:na=2,nb=2,nc=1,nk=1,method=pem`, `oe:nb=2,nf=2,nk=1`,
//! `rls:na=3,nb=3,nk=1,lambda=0.95`, and a grid for order selection
//! `arx-orders:na=1..4,nb=1..4,nk=1..2`, and the nonlinear NARX models `rbf:`, `rrbf:`,
//! `grnn:`, `mlp:`, `anfis:`, `poly:` with the common keys `ny, nu, nk, ne, seed` and their
//! network's own. Any spec may add `name=...`.

use crate::estimate::IdentifyError;
use crate::estimate::narx::Keys;
use crate::estimate::narx::fit::{COMMON_KEYS, check_keys, network_keys};
use crate::model::narx::Lags;
use crate::model::{ModelKind, Orders};
use serde::{Deserialize, Serialize};

/// ARMAX estimation method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Extended least squares.
    Els,
    /// Prediction-error minimisation (Levenberg-Marquardt).
    Pem,
}

/// What to estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Estimator {
    /// Least-squares ARX.
    Arx {
        /// Orders (nc = nf = 0).
        orders: Orders,
    },
    /// ARMAX.
    Armax {
        /// Orders (nf = 0).
        orders: Orders,
        /// Method.
        method: Method,
    },
    /// Output error.
    Oe {
        /// Orders (na = nc = 0).
        orders: Orders,
    },
    /// Recursive least squares with forgetting on an ARX structure.
    Rls {
        /// Orders (nc = nf = 0).
        orders: Orders,
        /// Forgetting factor in (0, 1].
        lambda: f64,
        /// Initial covariance P0 = delta I.
        delta: f64,
    },
    /// A nonlinear NARX / NARMAX model (RBF, recurrent RBF, GRNN, MLP, ANFIS, polynomial).
    Narx {
        /// Which network.
        model: ModelKind,
        /// Lag structure.
        lags: Lags,
        /// Seed of every random choice in training.
        seed: u64,
        /// The network's own keys, as written (checked when parsed).
        keys: Vec<(String, String)>,
    },
    /// ARX order selection over a grid.
    ArxOrders {
        /// Candidate na.
        na: Vec<usize>,
        /// Candidate nb.
        nb: Vec<usize>,
        /// Candidate nk.
        nk: Vec<usize>,
    },
}

/// A named model specification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelSpec {
    /// Name in reports and criteria (default: the kind).
    pub name: String,
    /// What to estimate.
    pub estimator: Estimator,
    /// The text it was parsed from.
    pub text: String,
}

fn number<T: std::str::FromStr>(spec: &str, key: &str, value: &str) -> Result<T, IdentifyError> {
    value.parse().map_err(|_| {
        IdentifyError(format!(
            "model `{spec}`: {key}={value} is not a valid number"
        ))
    })
}

fn range(spec: &str, key: &str, value: &str) -> Result<Vec<usize>, IdentifyError> {
    match value.split_once("..") {
        Some((a, b)) => {
            let (a, b): (usize, usize) = (number(spec, key, a)?, number(spec, key, b)?);
            if a > b {
                return Err(IdentifyError(format!(
                    "model `{spec}`: {key}={value}: the range is empty"
                )));
            }
            Ok((a..=b).collect())
        }
        None => Ok(vec![number(spec, key, value)?]),
    }
}

impl ModelSpec {
    /// Parses `KIND:key=value,...`.
    pub fn parse(text: &str) -> Result<ModelSpec, IdentifyError> {
        let (kind, rest) = text.split_once(':').unwrap_or((text, ""));
        let kind = kind.trim().to_ascii_lowercase();
        let mut keys: Vec<(String, String)> = Vec::new();
        for pair in rest.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (k, v) = pair.split_once('=').ok_or_else(|| {
                IdentifyError(format!("model `{text}`: `{pair}` should be key=value"))
            })?;
            keys.push((k.trim().to_owned(), v.trim().to_owned()));
        }
        let narx = match kind.as_str() {
            "rbf" => Some(ModelKind::Rbf),
            "rrbf" => Some(ModelKind::Rrbf),
            "grnn" => Some(ModelKind::Grnn),
            "mlp" => Some(ModelKind::Mlp),
            "anfis" => Some(ModelKind::Anfis),
            "poly" => Some(ModelKind::Poly),
            _ => None,
        };
        if let Some(model) = narx {
            return Self::parse_narx(text, &kind, model, keys);
        }
        let allowed: &[&str] = match kind.as_str() {
            "arx" => &["na", "nb", "nk", "name"],
            "armax" => &["na", "nb", "nc", "nk", "method", "name"],
            "oe" => &["nb", "nf", "nk", "name"],
            "rls" => &["na", "nb", "nk", "lambda", "delta", "name"],
            "arx-orders" => &["na", "nb", "nk", "name"],
            other => {
                return Err(IdentifyError(format!(
                    "model `{text}`: unknown kind `{other}`; use arx, armax, oe, rls, arx-orders, rbf, rrbf, grnn, mlp, anfis or poly"
                )));
            }
        };
        if let Some((k, _)) = keys.iter().find(|(k, _)| !allowed.contains(&k.as_str())) {
            return Err(IdentifyError(format!(
                "model `{text}`: `{k}` is not a key of {kind} (keys: {})",
                allowed.join(", ")
            )));
        }
        let get = |key: &str| {
            keys.iter()
                .rev()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v.as_str())
        };
        let n = |key: &str, default: usize| -> Result<usize, IdentifyError> {
            get(key)
                .map(|v| number(text, key, v))
                .unwrap_or(Ok(default))
        };
        let estimator = match kind.as_str() {
            "arx" => Estimator::Arx {
                orders: Orders {
                    na: n("na", 2)?,
                    nb: n("nb", 2)?,
                    nk: n("nk", 1)?,
                    ..Orders::default()
                },
            },
            "armax" => Estimator::Armax {
                orders: Orders {
                    na: n("na", 2)?,
                    nb: n("nb", 2)?,
                    nc: n("nc", 1)?,
                    nk: n("nk", 1)?,
                    nf: 0,
                },
                method: match get("method").unwrap_or("pem") {
                    "pem" => Method::Pem,
                    "els" => Method::Els,
                    other => {
                        return Err(IdentifyError(format!(
                            "model `{text}`: method={other}; use pem or els"
                        )));
                    }
                },
            },
            "oe" => Estimator::Oe {
                orders: Orders {
                    nb: n("nb", 2)?,
                    nf: n("nf", 2)?,
                    nk: n("nk", 1)?,
                    ..Orders::default()
                },
            },
            "rls" => {
                let lambda: f64 = get("lambda")
                    .map(|v| number(text, "lambda", v))
                    .unwrap_or(Ok(0.95))?;
                let delta: f64 = get("delta")
                    .map(|v| number(text, "delta", v))
                    .unwrap_or(Ok(1000.0))?;
                if !(lambda > 0.0 && lambda <= 1.0) {
                    return Err(IdentifyError(format!(
                        "model `{text}`: lambda={lambda} must lie in (0, 1]"
                    )));
                }
                if !(delta > 0.0 && delta.is_finite()) {
                    return Err(IdentifyError(format!(
                        "model `{text}`: delta={delta} must be > 0"
                    )));
                }
                Estimator::Rls {
                    orders: Orders {
                        na: n("na", 3)?,
                        nb: n("nb", 3)?,
                        nk: n("nk", 1)?,
                        ..Orders::default()
                    },
                    lambda,
                    delta,
                }
            }
            _ => Estimator::ArxOrders {
                na: range(text, "na", get("na").unwrap_or("1..4"))?,
                nb: range(text, "nb", get("nb").unwrap_or("1..4"))?,
                nk: range(text, "nk", get("nk").unwrap_or("1"))?,
            },
        };
        let name = get("name").map(str::to_owned).unwrap_or(kind.clone());
        Ok(ModelSpec {
            name,
            estimator,
            text: text.to_owned(),
        })
    }
}

impl ModelSpec {
    /// Parses the keys of a NARX spec: the common ones here, the network's by its module.
    fn parse_narx(
        text: &str,
        kind: &str,
        model: ModelKind,
        pairs: Vec<(String, String)>,
    ) -> Result<ModelSpec, IdentifyError> {
        let own = network_keys(model);
        if let Some((k, _)) = pairs
            .iter()
            .find(|(k, _)| !COMMON_KEYS.contains(&k.as_str()) && !own.contains(&k.as_str()))
        {
            let all: Vec<&str> = COMMON_KEYS.iter().chain(own).copied().collect();
            return Err(IdentifyError(format!(
                "model `{text}`: `{k}` is not a key of {kind} (keys: {})",
                all.join(", ")
            )));
        }
        let keys = Keys {
            spec: text.to_owned(),
            pairs,
        };
        let lags = Lags {
            ny: keys.parse("ny", 2)?,
            nu: keys.parse("nu", 2)?,
            nk: keys.parse("nk", 1)?,
            ne: keys.parse("ne", 0)?,
        };
        if lags.ny + lags.nu == 0 {
            return Err(IdentifyError(format!(
                "model `{text}`: ny=0 and nu=0 leave no regressors"
            )));
        }
        let seed: u64 = keys.parse("seed", 1)?;
        check_keys(model, &keys)?;
        let name = keys.get("name").unwrap_or(kind).to_owned();
        let own_pairs = keys
            .pairs
            .into_iter()
            .filter(|(k, _)| !COMMON_KEYS.contains(&k.as_str()))
            .collect();
        Ok(ModelSpec {
            name,
            estimator: Estimator::Narx {
                model,
                lags,
                seed,
                keys: own_pairs,
            },
            text: text.to_owned(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_with_defaults_and_clear_errors() {
        let s = ModelSpec::parse("armax:na=2,nb=2,nc=1,nk=1").expect("armax");
        assert_eq!(s.name, "armax");
        assert!(matches!(
            s.estimator,
            Estimator::Armax {
                method: Method::Pem,
                orders: Orders { nc: 1, .. }
            }
        ));
        let s = ModelSpec::parse("rls:na=3,nb=3,nk=1,lambda=0.95,name=low_rls").expect("rls");
        assert_eq!(s.name, "low_rls");
        let s = ModelSpec::parse("arx-orders:na=1..3,nb=2,nk=1..2").expect("grid");
        assert!(matches!(s.estimator, Estimator::ArxOrders { ref na, .. } if na == &[1, 2, 3]));
        assert!(
            ModelSpec::parse("arx:nc=1")
                .expect_err("key")
                .0
                .contains("`nc` is not a key of arx")
        );
        assert!(
            ModelSpec::parse("foo:na=1")
                .expect_err("kind")
                .0
                .contains("unknown kind `foo`")
        );
        assert!(
            ModelSpec::parse("rls:lambda=1.5")
                .expect_err("lambda")
                .0
                .contains("(0, 1]")
        );
        let s =
            ModelSpec::parse("rbf:ny=1,centres=kmeans,units=3,seed=7,name=low_rbf").expect("rbf");
        assert_eq!(s.name, "low_rbf");
        assert!(matches!(
            &s.estimator,
            Estimator::Narx {
                model: ModelKind::Rbf,
                seed: 7,
                ..
            }
        ));
        let Estimator::Narx { lags, keys, .. } = &s.estimator else {
            unreachable!("checked above")
        };
        assert_eq!((lags.ny, lags.nu, lags.nk, lags.ne), (1, 2, 1, 0));
        assert_eq!(keys.len(), 2, "only the network's own keys: {keys:?}");
        let e = ModelSpec::parse("mlp:hiden=10").expect_err("typo").0;
        assert!(
            e.contains("`hiden` is not a key of mlp") && e.contains("hidden"),
            "{e}"
        );
        let e = ModelSpec::parse("rbf:centres=best").expect_err("value").0;
        assert!(e.contains("centres=best"), "{e}");
        assert!(ModelSpec::parse("grnn:ny=0,nu=0").is_err());
        assert!(
            ModelSpec::parse("arx:na=x")
                .expect_err("number")
                .0
                .contains("na=x is not a valid number")
        );
    }
}
