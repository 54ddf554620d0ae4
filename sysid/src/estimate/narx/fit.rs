//! Training a NARX / NARMAX model from a spec: parse the network's keys, build the regressors
//! of the (scaled) estimation set, train, and for NARMAX (`ne > 0`) re-train on the residuals
//! of the previous pass (extended least squares, the usual NARMAX iteration).

use super::{Context, Design, Keys, anfis, grnn, mlp, poly, rbf, rrbf};
use crate::data::Dataset;
use crate::data::Scaling;
use crate::estimate::IdentifyError;
use crate::model::ModelKind;
use crate::model::narx::{Lags, NARX_CONVENTION, NarxModel, Network, Training};
use crate::predict::Mode;
use crate::util::progress::Progress;

/// Passes of the NARMAX iteration after the first (NARX) fit.
pub const NARMAX_PASSES: usize = 2;

/// The keys every NARX spec accepts besides its network's own.
pub const COMMON_KEYS: &[&str] = &["ny", "nu", "nk", "ne", "seed", "name"];

/// The network keys of a kind (the common ones excluded).
pub fn network_keys(kind: ModelKind) -> &'static [&'static str] {
    match kind {
        ModelKind::Rbf => rbf::KEYS,
        ModelKind::Rrbf => rrbf::KEYS,
        ModelKind::Grnn => grnn::GrnnOptions::KEYS,
        ModelKind::Mlp => mlp::MlpOptions::KEYS,
        ModelKind::Anfis => anfis::KEYS,
        ModelKind::Poly => poly::KEYS,
        _ => &[],
    }
}

/// Checks the network keys of a spec (so that a typo fails before anything trains).
pub fn check_keys(kind: ModelKind, keys: &Keys) -> Result<(), IdentifyError> {
    match kind {
        ModelKind::Rbf => rbf::RbfOptions::parse(keys).map(drop),
        ModelKind::Rrbf => rrbf::RrbfOptions::parse(keys).map(drop),
        ModelKind::Grnn => grnn::GrnnOptions::parse(keys).map(drop),
        ModelKind::Mlp => mlp::MlpOptions::parse(keys).map(drop),
        ModelKind::Anfis => anfis::AnfisOptions::parse(keys).map(drop),
        ModelKind::Poly => poly::PolyOptions::parse(keys).map(drop),
        other => Err(IdentifyError(format!(
            "{} is not a NARX kind",
            other.as_str()
        ))),
    }
}

/// One training pass on a design.
fn train_design(
    kind: ModelKind,
    keys: &Keys,
    design: &Design,
    ctx: &mut Context,
) -> Result<(Network, Training), IdentifyError> {
    Ok(match kind {
        ModelKind::Rbf => {
            let (m, t) = rbf::fit(design, &rbf::RbfOptions::parse(keys)?, ctx)?;
            (Network::Rbf(m), t)
        }
        ModelKind::Grnn => {
            let (m, t) = grnn::fit(design, &grnn::GrnnOptions::parse(keys)?, ctx)?;
            (Network::Grnn(m), t)
        }
        ModelKind::Mlp => {
            let (m, t) = mlp::fit(design, &mlp::MlpOptions::parse(keys)?, ctx)?;
            (Network::Mlp(m), t)
        }
        ModelKind::Anfis => {
            let (m, t) = anfis::fit(design, &anfis::AnfisOptions::parse(keys)?, ctx)?;
            (Network::Anfis(m), t)
        }
        ModelKind::Poly => {
            let (m, t) = poly::fit(design, &poly::PolyOptions::parse(keys)?, ctx)?;
            (Network::Poly(m), t)
        }
        other => {
            return Err(IdentifyError(format!(
                "{} is not trained on a design",
                other.as_str()
            )));
        }
    })
}

/// Trains a model of `kind` on `data` (already in the model's scaled units).
#[allow(clippy::too_many_arguments)]
pub fn fit(
    kind: ModelKind,
    lags: Lags,
    keys: &Keys,
    seed: u64,
    data: &Dataset,
    input_scaling: Scaling,
    output_scaling: Scaling,
    progress: &mut dyn Progress,
) -> Result<NarxModel, IdentifyError> {
    let mut ctx = Context::new(seed, progress);
    let range = data
        .y
        .iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], &v| {
            [lo.min(v), hi.max(v)]
        });
    let model = |network, training| NarxModel {
        kind,
        lags,
        network,
        input_scaling: Scaling::IDENTITY,
        output_scaling: Scaling::IDENTITY,
        training,
        output_range: range,
        convention: NARX_CONVENTION.to_owned(),
    };
    let mut out = if kind == ModelKind::Rrbf {
        if lags.ne > 0 {
            return Err(IdentifyError(
                "the recurrent RBF feeds back its own outputs and has no residual terms: use ne=0"
                    .into(),
            ));
        }
        let (m, t) = rrbf::fit(data, &lags, &rrbf::RrbfOptions::parse(keys)?, &mut ctx)?;
        model(Network::Rbf(m), t)
    } else {
        let narx = Lags { ne: 0, ..lags };
        let design = Design::build(data, &narx, &[])?;
        let (network, training) = train_design(kind, keys, &design, &mut ctx)?;
        let mut current = model(network, training);
        current.lags = narx;
        if lags.ne > 0 {
            for _ in 0..NARMAX_PASSES {
                let osa = crate::predict::narx::predict(&current, data, Mode::OneStep);
                let e: Vec<f64> = data
                    .y
                    .iter()
                    .zip(&osa.yhat)
                    .zip(&osa.used)
                    .map(|((y, p), &used)| if used { y - p } else { 0.0 })
                    .collect();
                let design = Design::build(data, &lags, &e)?;
                let (network, training) = train_design(kind, keys, &design, &mut ctx)?;
                current = model(network, training);
            }
        }
        current
    };
    out.input_scaling = input_scaling;
    out.output_scaling = output_scaling;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::progress::Quiet;
    use airmotor_rng::SplitMix64 as Rng;

    /// `y(t) = 0.6 y(t-1) + tanh(u(t-1)) + e(t) + 0.8 e(t-1)`: NARMAX noise.
    fn narmax(n: usize) -> Dataset {
        let mut rng = Rng::new(5);
        let u: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
        let e: Vec<f64> = (0..n).map(|_| 0.2 * rng.normal()).collect();
        let mut y = vec![0.0; n];
        for t in 1..n {
            y[t] = 0.6 * y[t - 1] + u[t - 1].tanh() + e[t] + 0.8 * e[t - 1];
        }
        Dataset::new(u, y).expect("data")
    }

    #[test]
    fn narmax_terms_lower_the_one_step_error() {
        let data = narmax(1500);
        let keys = |spec: &str| Keys {
            spec: spec.into(),
            pairs: vec![("degree".into(), "3".into()), ("terms".into(), "12".into())],
        };
        let lags = |ne| Lags {
            ny: 1,
            nu: 1,
            nk: 1,
            ne,
        };
        let train = |ne| {
            fit(
                ModelKind::Poly,
                lags(ne),
                &keys("poly:degree=3,terms=12"),
                1,
                &data,
                Scaling::IDENTITY,
                Scaling::IDENTITY,
                &mut Quiet,
            )
            .expect("fit")
        };
        let osa_mse = |m: &NarxModel| {
            let p = crate::predict::narx::predict(m, &data, Mode::OneStep);
            let r = p.residuals(&data.y);
            r.iter().map(|e| e * e).sum::<f64>() / p.used.iter().filter(|&&u| u).count() as f64
        };
        let (narx, narmax) = (train(0), train(1));
        assert_eq!(narmax.lags.ne, 1);
        // The innovations have variance 0.04; without e(t-1) the one-step error is much larger.
        let (a, b) = (osa_mse(&narx), osa_mse(&narmax));
        assert!(b < 0.05 && a > 1.3 * b, "NARX {a}, NARMAX {b}");
        assert!(
            fit(
                ModelKind::Rrbf,
                lags(1),
                &keys("rrbf"),
                1,
                &data,
                Scaling::IDENTITY,
                Scaling::IDENTITY,
                &mut Quiet
            )
            .is_err()
        );
    }
}
