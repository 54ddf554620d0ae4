//! System identification and validation of SISO models from input/output data, whatever its
//! source (a scenario's recording, a measured CSV): no FMI, no scenarios, no command line.
//!
//! The stages, each using only those before it:
//!
//! - [`util`]: "did you mean" and training progress; [`rng`] is the seeded generator;
//! - [`data`]: the [`Dataset`](data::Dataset) (input and output in segments that no regressor
//!   reaches across), the estimation / test split, scalings, and the CSV reader;
//! - [`model`]: the saved models, [`LinearModel`](model::LinearModel) (ARX, ARMAX, OE, RLS:
//!   `A(q) y(t) = B(q)/F(q) u(t-nk) + C(q) e(t)`) and [`NarxModel`](model::narx::NarxModel)
//!   (RBF, GRNN, MLP, ANFIS, polynomial), either as [`Identified`](model::Identified);
//! - [`predict`]: one step ahead and free run of any model, and
//!   [`simulate`](predict::linear::simulate) for data from a known linear model;
//! - [`estimate`]: least squares, order selection, prediction-error methods, RLS, and the
//!   NARX / NARMAX trainers;
//! - [`validate`]: fit metrics and the five correlation tests of Billings and Voon;
//! - [`study`]: a model spec (`arx:na=2,nb=2,nk=1`) in, every requested model estimated and
//!   validated on held-out data, a JSON-ready [`Report`](study::Report) out.
//!
//! # Example
//!
//! Data from a known ARX system, identified on the first half and validated on the second:
//!
//! ```
//! use airmotor_sysid::data::Dataset;
//! use airmotor_sysid::model::{LinearModel, ModelKind, Orders};
//! use airmotor_sysid::predict::linear::simulate;
//! use airmotor_sysid::rng::SplitMix64;
//! use airmotor_sysid::study::{self, StudyOptions, spec::ModelSpec};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // y(t) = 1.5 y(t-1) - 0.7 y(t-2) + u(t-1) + 0.5 u(t-2) + e(t)
//! let orders = Orders { na: 2, nb: 2, nc: 0, nf: 0, nk: 1 };
//! let truth = LinearModel::new(
//!     ModelKind::Arx,
//!     orders,
//!     vec![-1.5, 0.7],
//!     vec![1.0, 0.5],
//!     vec![],
//!     vec![],
//! );
//! let mut rng = SplitMix64::new(7);
//! let u: Vec<f64> = (0..2000).map(|_| if rng.next_u64() & 1 == 1 { 1.0 } else { -1.0 }).collect();
//! let e: Vec<f64> = (0..2000).map(|_| 0.1 * rng.normal()).collect();
//! let data = Dataset::new(u.clone(), simulate(&truth, &u, &e))?;
//!
//! let specs = [ModelSpec::parse("arx:na=2,nb=2,nk=1")?];
//! let report = study::run(&data, &specs, &StudyOptions::default())?;
//! let arx = &report.models[0];
//!
//! // The estimates lie within four standard deviations of the truth ...
//! for (p, true_value) in arx.parameters.iter().zip([-1.5, 0.7, 1.0, 0.5]) {
//!     assert!((p.value - true_value).abs() < 4.0 * p.std, "{}: {}", p.name, p.value);
//! }
//! // ... and the free run on the unseen half fits it closely.
//! assert!(arx.test.mpo.fit_percent > 90.0, "{}", arx.test.mpo.fit_percent);
//! # Ok(())
//! # }
//! ```

pub mod data;
pub mod estimate;
pub mod model;
pub mod predict;
pub mod study;
pub mod util;
pub mod validate;

pub use airmotor_rng as rng;

#[cfg(test)]
mod testing;
