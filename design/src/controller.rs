//! The whole speed controller's design from per-region models and targets: the medium and
//! high regions' RST laws, the low region's PI with its anti-windup and feed-forward, the
//! schedule, each law's robustness on its own model and on the neighbouring regions' models,
//! and the warnings a designer must read. Pure data in, pure data out: [`design`] is what the
//! command line and a scenario's design stage call.

use crate::diophantine::{CONDITION_WARNING, format_root};
use crate::low::{PiDesign, PiGains, design_pi};
use crate::placement::{PlacementError, Plant, RstDesign, RstTargets, place};
use crate::poly::{Complex, Poly};
use crate::robust::{GRID, MODULUS_RULE, Robustness, analyse};
use crate::static_map::{
    FeedForwardTable, MapError, Schedule, feed_forward, monotone_fit, schedule_from_map,
};
use crate::targets::PoleTargets;
use serde::{Deserialize, Serialize};

/// The regions, slowest first.
pub const REGIONS: [&str; 3] = ["low", "medium", "high"];

/// A region's model and what its RST law should achieve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegionRequest {
    /// The model, in the controller's units.
    pub plant: Plant,
    /// Where it came from (a file name), for messages.
    pub source: String,
    /// The targets.
    pub targets: RstTargets,
}

/// How the low region's integral is kept from winding up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum AntiWindup {
    /// Conditional integration: the integral is frozen while the output is clamped and the
    /// error pushes further into the limit.
    Conditional,
    /// Back-calculation: the integral is driven back by (clamped - unclamped) / tracking time.
    BackCalculation {
        /// Tracking time constant, s (`None`: the integral time kp / ki).
        tracking_time: Option<f64>,
    },
}

/// What the low region's PI should be.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LowRequest {
    /// The region's linear model (for the PI's placement and its robustness), if any.
    pub plant: Option<Plant>,
    /// Where it came from.
    pub source: String,
    /// Targets for the PI's two poles (needs `plant`); ignored when `gains` are given.
    pub targets: Option<PoleTargets>,
    /// Gains given outright.
    pub gains: Option<PiGains>,
    /// The anti-windup scheme.
    pub anti_windup: AntiWindup,
}

/// How the schedule's boundaries are found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "from")]
pub enum ScheduleRequest {
    /// Leave the controller's boundaries as they are.
    Keep,
    /// Given boundaries and bands, rev/min.
    Given {
        /// Low/medium boundary.
        low_medium: f64,
        /// Its band.
        low_medium_band: f64,
        /// Medium/high boundary.
        medium_high: f64,
        /// Its band.
        medium_high_band: f64,
    },
    /// Where the slope of the static map changes.
    Map {
        /// Smallest band, rev/min.
        min_band: f64,
    },
}

/// Everything a controller design needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Request {
    /// The controller's sample period, s (every model must have it).
    pub sample_period: f64,
    /// Highest polynomial degree the controller holds.
    pub max_degree: usize,
    /// Frequencies of the robustness grid.
    pub grid: usize,
    /// The medium region.
    pub medium: Option<RegionRequest>,
    /// The high region.
    pub high: Option<RegionRequest>,
    /// The low region.
    pub low: Option<LowRequest>,
    /// The static map as (command, speed) points in time order, if any.
    pub static_map: Option<Vec<[f64; 2]>>,
    /// Points of the feed-forward table to make from the map (0: leave the table).
    pub feed_forward_points: usize,
    /// Speed up to which the motor counts as standing still, rev/min.
    pub moving_speed: f64,
    /// The schedule.
    pub schedule: ScheduleRequest,
}

impl Request {
    /// A request with nothing to design yet (defaults for the grid and limits).
    pub fn new(sample_period: f64, max_degree: usize) -> Request {
        Request {
            sample_period,
            max_degree,
            grid: GRID,
            medium: None,
            high: None,
            low: None,
            static_map: None,
            feed_forward_points: 0,
            moving_speed: 1.0,
            schedule: ScheduleRequest::Keep,
        }
    }
}

/// What a designer should know about a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// The model has a pole on or outside the unit circle.
    UnstableModel,
    /// The model's `B` has a zero outside the unit circle.
    NonMinimumPhase,
    /// The Sylvester matrix is ill-conditioned: a near-common root of `A (1 - q^-1)` and `B`.
    IllConditioned,
    /// Modulus margin below Landau's 0.5.
    ModulusMargin,
    /// Delay margin below one sample.
    DelayMargin,
    /// The law is unstable or below the rule on a neighbouring region's model.
    Neighbour,
    /// The low model was reduced to first order for the PI.
    Reduced,
}

/// One warning.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// `low`, `medium`, `high`.
    pub region: String,
    /// What kind.
    pub kind: WarningKind,
    /// One sentence.
    pub message: String,
}

/// A model's poles and zeros.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    /// Where the model came from.
    pub source: String,
    /// `A`.
    pub a: Poly,
    /// `q^-nk B`.
    pub b_delayed: Poly,
    /// Delay.
    pub nk: usize,
    /// Roots of `A`.
    pub poles: Vec<crate::robust::Pole>,
    /// Roots of `B`.
    pub zeros: Vec<crate::robust::Pole>,
    /// `B(1) / A(1)`.
    pub static_gain: f64,
}

impl ModelSummary {
    fn of(plant: &Plant, source: &str) -> ModelSummary {
        ModelSummary {
            source: source.to_owned(),
            a: plant.a_poly(),
            b_delayed: plant.bd_poly(),
            nk: plant.nk,
            poles: plant.a_poly().roots().into_iter().map(Into::into).collect(),
            zeros: Poly::new(plant.b.clone())
                .roots()
                .into_iter()
                .map(Into::into)
                .collect(),
            static_gain: plant.static_gain(),
        }
    }
}

/// A law's robustness on a neighbouring region's model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NeighbourCheck {
    /// The neighbouring region.
    pub region: String,
    /// Its model's source.
    pub source: String,
    /// The figures.
    pub robustness: Robustness,
}

/// One RST region's design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegionDesign {
    /// The model.
    pub model: ModelSummary,
    /// The design.
    pub design: RstDesign,
    /// Robustness on its own model.
    pub robustness: Robustness,
    /// Robustness on the neighbouring regions' models.
    pub neighbours: Vec<NeighbourCheck>,
}

/// The low region's design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LowDesign {
    /// The gains.
    pub gains: PiGains,
    /// The anti-windup, with its tracking time resolved.
    pub anti_windup: AntiWindup,
    /// The placement, when designed from a model.
    pub pi: Option<PiDesign>,
    /// The model.
    pub model: Option<ModelSummary>,
    /// Robustness of the PI on the full low model.
    pub robustness: Option<Robustness>,
    /// Robustness on the neighbouring (medium) model.
    pub neighbours: Vec<NeighbourCheck>,
}

/// A whole controller design: the parameters and the report, as data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// Sample period, s.
    pub sample_period: f64,
    /// The low region.
    pub low: Option<LowDesign>,
    /// The medium region.
    pub medium: Option<RegionDesign>,
    /// The high region.
    pub high: Option<RegionDesign>,
    /// The feed-forward table.
    pub feed_forward: Option<FeedForwardTable>,
    /// The schedule.
    pub schedule: Option<Schedule>,
    /// Everything a designer should read.
    pub warnings: Vec<Warning>,
}

/// Why a design failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// One region's design is impossible.
    #[error("{region} region ({source_name}): {error}")]
    Region {
        /// The region.
        region: String,
        /// The model's source.
        source_name: String,
        /// Why.
        error: Box<PlacementError>,
    },
    /// The static map is unusable.
    #[error("static map: {0}")]
    Map(#[from] MapError),
    /// The request contradicts itself.
    #[error("{0}")]
    Request(String),
}

fn region_error(region: &str, source: &str) -> impl Fn(PlacementError) -> DesignError {
    let (region, source) = (region.to_owned(), source.to_owned());
    move |error| DesignError::Region {
        region: region.clone(),
        source_name: source.clone(),
        error: Box::new(error),
    }
}

/// The warnings a model itself raises.
fn model_warnings(region: &str, plant: &Plant, source: &str, out: &mut Vec<Warning>) {
    for z in plant.a_poly().roots() {
        if z.norm() >= 1.0 {
            out.push(Warning {
                region: region.into(),
                kind: WarningKind::UnstableModel,
                message: format!(
                    "{source}: the model has a pole at z = {} (|z| = {:.4} >= 1): the open loop \
                     is unstable or integrating; the loop is only as stable as the model is right",
                    format_root(z),
                    z.norm()
                ),
            });
        }
    }
    for z in Poly::new(plant.b.clone()).roots() {
        if z.norm() > 1.0 {
            out.push(Warning {
                region: region.into(),
                kind: WarningKind::NonMinimumPhase,
                message: format!(
                    "{source}: B has a zero at z = {} outside the unit circle (non-minimum \
                     phase): pole assignment keeps it in the loop (cancelling it would make the \
                     controller unstable){}",
                    format_root(z),
                    if z.re > 0.0 {
                        "; the response starts the wrong way"
                    } else {
                        ""
                    }
                ),
            });
        }
    }
}

/// The warnings of a law's robustness on its model or a neighbour's.
fn robustness_warnings(region: &str, what: &str, r: &Robustness, out: &mut Vec<Warning>) {
    if !r.stable {
        out.push(Warning {
            region: region.into(),
            kind: WarningKind::Neighbour,
            message: format!(
                "{what}: the closed loop is unstable (largest pole modulus {:.4})",
                r.max_pole_modulus
            ),
        });
        return;
    }
    if r.modulus_margin < MODULUS_RULE {
        out.push(Warning {
            region: region.into(),
            kind: WarningKind::ModulusMargin,
            message: format!(
                "{what}: modulus margin {:.3} < {MODULUS_RULE} (Landau's rule; sensitivity peak \
                 {:.2} dB > 6 dB)",
                r.modulus_margin, r.sensitivity_peak_db
            ),
        });
    }
    if r.delay_margin_samples < 1.0 {
        out.push(Warning {
            region: region.into(),
            kind: WarningKind::DelayMargin,
            message: format!(
                "{what}: delay margin {:.3} samples < 1 sample",
                r.delay_margin_samples
            ),
        });
    }
}

/// The law `(R, S)` on another model.
fn on(plant: &Plant, r: &Poly, s: &Poly, ts: f64, grid: usize) -> Robustness {
    analyse(&plant.a_poly(), &plant.bd_poly(), r, s, ts, grid)
}

/// Designs the controller; an error names the region and the model file at fault.
pub fn design(req: &Request) -> Result<Design, DesignError> {
    let ts = req.sample_period;
    if !(ts.is_finite() && ts > 0.0) {
        return Err(DesignError::Request(format!(
            "sample period {ts} s: must be > 0"
        )));
    }
    // Every model by region index, for the neighbour checks.
    let mut models: [Option<(&Plant, &str)>; 3] = [None, None, None];
    if let Some(l) = &req.low
        && let Some(p) = &l.plant
    {
        models[0] = Some((p, l.source.as_str()));
    }
    if let Some(m) = &req.medium {
        models[1] = Some((&m.plant, m.source.as_str()));
    }
    if let Some(h) = &req.high {
        models[2] = Some((&h.plant, h.source.as_str()));
    }
    for (i, m) in models.iter().enumerate() {
        if let Some((p, source)) = m
            && (p.ts - ts).abs() > 1e-9 * ts
        {
            return Err(DesignError::Region {
                region: REGIONS[i].into(),
                source_name: (*source).into(),
                error: Box::new(PlacementError::Model(format!(
                    "the model's sample period is {} s but the controller samples every {ts} s: \
                     identify the model at the controller's sample period (or set the controller's \
                     sample_period to {} s)",
                    p.ts, p.ts
                ))),
            });
        }
    }
    let neighbours = |i: usize, r: &Poly, s: &Poly| -> Vec<NeighbourCheck> {
        (0..3)
            .filter(|&j| j + 1 == i || j == i + 1)
            .filter_map(|j| {
                models[j].map(|(p, source)| NeighbourCheck {
                    region: REGIONS[j].into(),
                    source: source.into(),
                    robustness: on(p, r, s, ts, req.grid),
                })
            })
            .collect()
    };
    let mut warnings = Vec::new();
    let mut rst_region = |i: usize, rq: &RegionRequest| -> Result<RegionDesign, DesignError> {
        let region = REGIONS[i];
        let d = place(&rq.plant, &rq.targets, req.max_degree)
            .map_err(region_error(region, &rq.source))?;
        model_warnings(region, &rq.plant, &rq.source, &mut warnings);
        if d.condition > CONDITION_WARNING {
            warnings.push(Warning {
                region: region.into(),
                kind: WarningKind::IllConditioned,
                message: format!(
                    "{}: the Sylvester matrix has condition number {:.3e}: A (1 - q^-1) and B \
                     nearly share a root, and the gains are large",
                    rq.source, d.condition
                ),
            });
        }
        let robustness = on(&rq.plant, &d.rst.r, &d.rst.s, ts, req.grid);
        robustness_warnings(
            region,
            &format!("{} (own model)", rq.source),
            &robustness,
            &mut warnings,
        );
        let near = neighbours(i, &d.rst.r, &d.rst.s);
        for n in &near {
            let mut w = Vec::new();
            robustness_warnings(
                region,
                &format!("on the {} model {}", n.region, n.source),
                &n.robustness,
                &mut w,
            );
            warnings.extend(w.into_iter().map(|mut w| {
                w.kind = WarningKind::Neighbour;
                w
            }));
        }
        Ok(RegionDesign {
            model: ModelSummary::of(&rq.plant, &rq.source),
            design: d,
            robustness,
            neighbours: near,
        })
    };
    let medium = req.medium.as_ref().map(|m| rst_region(1, m)).transpose()?;
    let high = req.high.as_ref().map(|h| rst_region(2, h)).transpose()?;

    let low = match &req.low {
        None => None,
        Some(l) => {
            let (gains, pi) = match (&l.gains, &l.targets, &l.plant) {
                (Some(g), _, _) => (*g, None),
                (None, Some(t), Some(p)) => {
                    let d = design_pi(p, t).map_err(region_error("low", &l.source))?;
                    (d.gains, Some(d))
                }
                (None, Some(_), None) => {
                    return Err(DesignError::Request(
                        "low region: PI targets need the low region's linear model".into(),
                    ));
                }
                (None, None, _) => {
                    return Err(DesignError::Request(
                        "low region: give either the PI's gains or targets for its poles".into(),
                    ));
                }
            };
            if let Some(p) = &pi
                && p.reduced
            {
                warnings.push(Warning {
                    region: "low".into(),
                    kind: WarningKind::Reduced,
                    message: format!(
                        "{}: the model was reduced to first order for the PI (pole {:.4}, gain \
                         {:.6}); the margins below are on the full model",
                        l.source, p.pole, p.static_gain
                    ),
                });
            }
            let (r, s) = (Poly::difference(), gains.s(ts));
            let robustness = l.plant.as_ref().map(|p| on(p, &r, &s, ts, req.grid));
            if let (Some(rb), Some(p)) = (&robustness, &l.plant) {
                model_warnings("low", p, &l.source, &mut warnings);
                robustness_warnings(
                    "low",
                    &format!("{} (own model)", l.source),
                    rb,
                    &mut warnings,
                );
            }
            let anti_windup = match l.anti_windup {
                AntiWindup::BackCalculation { tracking_time } => {
                    let tt = tracking_time.unwrap_or(if gains.ki > 0.0 {
                        gains.kp / gains.ki
                    } else {
                        0.0
                    });
                    if !(tt.is_finite() && tt > 0.0) {
                        return Err(DesignError::Request(format!(
                            "low region: back-calculation needs a tracking time > 0 (got {tt} s; \
                             with kp = 0 give it explicitly)"
                        )));
                    }
                    AntiWindup::BackCalculation {
                        tracking_time: Some(tt),
                    }
                }
                a => a,
            };
            Some(LowDesign {
                gains,
                anti_windup,
                pi,
                model: l.plant.as_ref().map(|p| ModelSummary::of(p, &l.source)),
                robustness,
                neighbours: neighbours(0, &r, &s),
            })
        }
    };

    let map = req
        .static_map
        .as_ref()
        .map(|pts| monotone_fit(pts))
        .transpose()?;
    let feed_forward = match (&map, req.feed_forward_points) {
        (_, 0) => None,
        (Some(m), n) => Some(feed_forward(m, n, req.moving_speed)?),
        (None, _) => {
            return Err(DesignError::Request(
                "a feed-forward table needs a static map (characterisation data or a NARX model)"
                    .into(),
            ));
        }
    };
    let schedule = match &req.schedule {
        ScheduleRequest::Keep => None,
        ScheduleRequest::Given {
            low_medium,
            low_medium_band,
            medium_high,
            medium_high_band,
        } => Some(Schedule {
            low_medium: *low_medium,
            low_medium_band: *low_medium_band,
            medium_high: *medium_high,
            medium_high_band: *medium_high_band,
            knot_commands: None,
            slopes: None,
            fit_rms: None,
        }),
        ScheduleRequest::Map { min_band } => match (&map, &req.static_map) {
            (Some(m), Some(points)) => {
                Some(schedule_from_map(points, m, req.moving_speed, *min_band)?)
            }
            _ => {
                return Err(DesignError::Request(
                    "schedule from the map needs a static map".into(),
                ));
            }
        },
    };
    Ok(Design {
        sample_period: ts,
        low,
        medium,
        high,
        feed_forward,
        schedule,
        warnings,
    })
}

/// A z-plane pole as text, for reports.
pub fn pole_text(p: &crate::robust::Pole) -> String {
    format_root(Complex::new(p.re, p.im))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::placement::TMode;
    use crate::targets::Dominant;

    fn plant(a: Vec<f64>, b: Vec<f64>) -> Plant {
        Plant {
            a,
            b,
            nk: 1,
            c: vec![],
            ts: 0.01,
        }
    }

    fn targets(aux: f64) -> RstTargets {
        RstTargets {
            poles: PoleTargets {
                dominant: Dominant::Frequency {
                    natural_frequency: 4.0,
                    damping: 0.9,
                },
                auxiliary: vec![aux, aux],
                auxiliary_time_constants: vec![],
            },
            t: TMode::Static,
            observer: false,
        }
    }

    fn request() -> Request {
        let mut r = Request::new(0.01, 8);
        r.medium = Some(RegionRequest {
            plant: plant(
                vec![-1.774_097, 0.778_096_4],
                vec![-7.859_140e-4, 4.149_995e-3],
            ),
            source: "medium.json".into(),
            targets: targets(0.8),
        });
        r.high = Some(RegionRequest {
            plant: plant(
                vec![-1.886_524, 0.890_801_4],
                vec![-2.557_386e-4, 2.926_874e-3],
            ),
            source: "high.json".into(),
            targets: targets(0.9),
        });
        r
    }

    #[test]
    fn designs_both_regions_with_neighbour_checks_and_warnings() {
        let d = design(&request()).expect("valid");
        let m = d.medium.as_ref().expect("medium");
        assert!(m.robustness.stable);
        assert_eq!(m.neighbours.len(), 1);
        assert_eq!(m.neighbours[0].region, "high");
        // Both models have b1 < 0 < b2: a zero outside the unit circle.
        assert!(
            d.warnings
                .iter()
                .any(|w| w.kind == WarningKind::NonMinimumPhase && w.region == "medium"),
            "{:?}",
            d.warnings
        );
    }

    #[test]
    fn errors_name_the_region_and_the_file() {
        let mut r = request();
        if let Some(h) = &mut r.high {
            h.plant.ts = 0.1;
        }
        let e = design(&r).expect_err("sample period").to_string();
        assert!(e.starts_with("high region (high.json)"), "{e}");
        let mut r = request();
        if let Some(m) = &mut r.medium {
            m.targets.poles.auxiliary = vec![1.5];
        }
        let e = design(&r).expect_err("outside").to_string();
        assert!(
            e.contains("medium.json") && e.contains("outside the unit circle"),
            "{e}"
        );
    }

    #[test]
    fn low_pi_with_back_calculation_gets_a_tracking_time() {
        let mut r = Request::new(0.01, 8);
        r.low = Some(LowRequest {
            plant: Some(plant(vec![-0.95], vec![0.2])),
            source: "low.json".into(),
            targets: Some(PoleTargets {
                dominant: Dominant::Frequency {
                    natural_frequency: 3.0,
                    damping: 1.0,
                },
                auxiliary: vec![],
                auxiliary_time_constants: vec![],
            }),
            gains: None,
            anti_windup: AntiWindup::BackCalculation {
                tracking_time: None,
            },
        });
        let d = design(&r).expect("valid");
        let low = d.low.expect("low");
        let AntiWindup::BackCalculation {
            tracking_time: Some(tt),
        } = low.anti_windup
        else {
            panic!("{:?}", low.anti_windup);
        };
        assert!((tt - low.gains.kp / low.gains.ki).abs() < 1e-12);
        assert!(low.robustness.expect("on its model").stable);
    }
}
