//! `liftsim compare`: a predicted motion against a measured one, joint by
//! joint, with the evaluation tools of Hsiang & Ayoub (1994): the sum of squared differences
//! over equal stages and the number of discordant pairs ([`metrics`]), plus RMS error and
//! Pearson correlation.
//!
//! Each side is a [`Motion`] read from a liftsim plan, a CSV file or an OpenSim `.mot`/`.sto`
//! file ([`read`], names and signs in [`columns`]). Time is normalised per side: each side's
//! window (its whole span by default, or one the user gives, in that side's seconds) is
//! divided into the same number of equal stages, and both curves are read at the stage
//! boundaries by linear interpolation between their samples
//! ([`motion::Motion::value_at`]). So two lifts of different durations or clocks compare
//! stage by stage, as in the paper.

pub mod columns;
pub mod metrics;
pub mod motion;
pub mod read;

pub use columns::{AngleUnit, OpenSimModel};
pub use metrics::{JointMetrics, LEVEL_TOLERANCE_RAD};
pub use motion::{JointSeries, Motion, MotionKind};
pub use read::{read_motion, ReadOptions};

use crate::body::JointId;
use crate::error::{Error, Result};

/// The paper's number of stages.
pub const DEFAULT_STAGES: usize = 20;

/// Most stages accepted.
pub const MAX_STAGES: usize = 100_000;

/// A time window [s] on one side's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Start [s].
    pub start_s: f64,
    /// End [s], after the start.
    pub end_s: f64,
}

impl Window {
    /// Parses `START,END` in seconds; `option` names the option in messages.
    pub fn parse(text: &str, option: &str) -> Result<Window> {
        let bad = |reason: &str| Error::out_of_range(option, text, reason);
        let (a, b) = text
            .split_once(',')
            .ok_or_else(|| bad("give START,END in seconds, e.g. 0.5,2.1"))?;
        let parse = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        let (Some(start_s), Some(end_s)) = (parse(a), parse(b)) else {
            return Err(bad(
                "START and END must be numbers of seconds, e.g. 0.5,2.1",
            ));
        };
        if end_s <= start_s {
            return Err(bad("END must be after START"));
        }
        Ok(Window { start_s, end_s })
    }
}

/// How to compare.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareOptions {
    /// Number of equal stages (the paper: 20); the curves are read at `stages + 1` points.
    pub stages: usize,
    /// Window of the predicted motion (default: its whole span).
    pub predicted_window: Option<Window>,
    /// Window of the measured motion (default: its whole span).
    pub measured_window: Option<Window>,
    /// Joints to compare (default: every joint both sides give). A listed joint that neither
    /// side gives is an error; one that only one side gives is skipped with a note.
    pub joints: Option<Vec<JointId>>,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            stages: DEFAULT_STAGES,
            predicted_window: None,
            measured_window: None,
            joints: None,
        }
    }
}

/// One joint's comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct JointComparison {
    /// The joint.
    pub joint: JointId,
    /// Its four figures.
    pub metrics: JointMetrics,
    /// Predicted angles at the stage points [rad].
    pub predicted_rad: Vec<f64>,
    /// Measured angles at the stage points [rad].
    pub measured_rad: Vec<f64>,
}

/// The result of [`compare`].
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Number of stages.
    pub stages: usize,
    /// The window used on the predicted side [s].
    pub predicted_window: Window,
    /// The window used on the measured side [s].
    pub measured_window: Window,
    /// The compared joints, in liftsim's joint order.
    pub joints: Vec<JointComparison>,
    /// Joints given by one side only, with the reason.
    pub skipped: Vec<(JointId, String)>,
}

fn resolve_window(m: &Motion, given: Option<Window>, side: &str) -> Result<Window> {
    let (t0, t1) = m.span_s();
    let Some(w) = given else {
        return Ok(Window {
            start_s: t0,
            end_s: t1,
        });
    };
    let slack = 1e-9 * (1.0 + t1.abs().max(t0.abs()));
    if w.start_s < t0 - slack || w.end_s > t1 + slack {
        return Err(Error::out_of_range(
            format!("--{side}-window"),
            format!("{},{} s", w.start_s, w.end_s),
            format!(
                "{} covers {t0} to {t1} s; the window must lie within it (no extrapolation)",
                m.source.display()
            ),
        ));
    }
    Ok(Window {
        start_s: w.start_s.max(t0),
        end_s: w.end_s.min(t1),
    })
}

/// Compares `predicted` with `measured`.
pub fn compare(
    predicted: &Motion,
    measured: &Motion,
    options: &CompareOptions,
) -> Result<Comparison> {
    if options.stages < 2 || options.stages > MAX_STAGES {
        return Err(Error::out_of_range(
            "--stages",
            options.stages.to_string(),
            format!("give 2 to {MAX_STAGES} stages (the paper uses {DEFAULT_STAGES})"),
        ));
    }
    let pw = resolve_window(predicted, options.predicted_window, "predicted")?;
    let mw = resolve_window(measured, options.measured_window, "measured")?;
    let wanted: Vec<JointId> = match &options.joints {
        Some(list) => {
            let mut v = Vec::new();
            for j in JointId::ALL {
                if list.contains(&j) {
                    if predicted.joint(j).is_none() && measured.joint(j).is_none() {
                        return Err(Error::Invalid(format!(
                            "--joints lists {j}, but neither {} nor {} gives it",
                            predicted.source.display(),
                            measured.source.display()
                        )));
                    }
                    v.push(j);
                }
            }
            v
        }
        None => JointId::ALL.to_vec(),
    };
    let pts_p = metrics::stage_points(pw.start_s, pw.end_s, options.stages);
    let pts_m = metrics::stage_points(mw.start_s, mw.end_s, options.stages);
    let mut joints = Vec::new();
    let mut skipped = Vec::new();
    for j in wanted {
        let sample = |m: &Motion, pts: &[f64]| -> Option<Vec<f64>> {
            pts.iter().map(|&t| m.value_at(j, t)).collect()
        };
        match (sample(predicted, &pts_p), sample(measured, &pts_m)) {
            (Some(p), Some(a)) => joints.push(JointComparison {
                joint: j,
                metrics: metrics::evaluate(&p, &a),
                predicted_rad: p,
                measured_rad: a,
            }),
            (None, None) => {}
            (Some(_), None) => skipped.push((j, "not in the measured motion".to_string())),
            (None, Some(_)) => skipped.push((j, "not in the predicted motion".to_string())),
        }
    }
    if joints.is_empty() {
        return Err(Error::Invalid(format!(
            "no joint to compare: {} gives {} and {} gives {}",
            predicted.source.display(),
            given(predicted),
            measured.source.display(),
            given(measured)
        )));
    }
    Ok(Comparison {
        stages: options.stages,
        predicted_window: pw,
        measured_window: mw,
        joints,
        skipped,
    })
}

fn given(m: &Motion) -> String {
    let v: Vec<&str> = JointId::ALL
        .iter()
        .filter(|j| m.joint(**j).is_some())
        .map(|j| j.name())
        .collect();
    v.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(t: Vec<f64>, joints: Vec<(JointId, Vec<f64>)>) -> Motion {
        Motion::from_samples("m", t, joints).unwrap()
    }

    #[test]
    fn each_side_is_normalised_to_its_own_window() {
        // The same curve on two clocks: [0, 1] s and [10, 12] s.
        let p = motion(
            vec![0.0, 0.5, 1.0],
            vec![(JointId::Knee, vec![0.0, 1.0, 0.0])],
        );
        let a = motion(
            vec![10.0, 11.0, 12.0],
            vec![(JointId::Knee, vec![0.0, 1.0, 0.0])],
        );
        let o = CompareOptions {
            stages: 4,
            ..Default::default()
        };
        let c = compare(&p, &a, &o).unwrap();
        let k = &c.joints[0];
        assert_eq!(k.measured_rad, vec![0.0, 0.5, 1.0, 0.5, 0.0]);
        assert_eq!(k.metrics.ssd_rad2, 0.0);
        assert_eq!(
            c.measured_window,
            Window {
                start_s: 10.0,
                end_s: 12.0
            }
        );
        // A window on the measured side picks its first half: a rising line.
        let o = CompareOptions {
            stages: 4,
            measured_window: Some(Window::parse("10,11", "w").unwrap()),
            ..Default::default()
        };
        let c = compare(&p, &a, &o).unwrap();
        assert_eq!(c.joints[0].measured_rad, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(c.joints[0].metrics.discordant_pairs, 2);
    }

    #[test]
    fn joints_on_one_side_are_skipped_and_bad_options_refused() {
        let p = motion(
            vec![0.0, 1.0],
            vec![
                (JointId::Knee, vec![0.0, 1.0]),
                (JointId::Hip, vec![0.0, 1.0]),
            ],
        );
        let a = motion(
            vec![0.0, 1.0],
            vec![
                (JointId::Knee, vec![0.0, 1.0]),
                (JointId::Ankle, vec![0.0, 1.0]),
            ],
        );
        let c = compare(&p, &a, &CompareOptions::default()).unwrap();
        assert_eq!(c.joints.len(), 1);
        assert_eq!(
            c.skipped,
            vec![
                (JointId::Ankle, "not in the predicted motion".into()),
                (JointId::Hip, "not in the measured motion".into())
            ]
        );
        let with = |joints: Vec<JointId>| CompareOptions {
            joints: Some(joints),
            ..Default::default()
        };
        assert!(compare(&p, &a, &with(vec![JointId::Elbow])).is_err());
        assert!(compare(&p, &a, &with(vec![JointId::Hip])).is_err()); // nothing left
        let c = compare(&p, &a, &with(vec![JointId::Knee, JointId::Hip])).unwrap();
        assert_eq!(c.skipped.len(), 1);
        for stages in [0, 1, MAX_STAGES + 1] {
            let o = CompareOptions {
                stages,
                ..Default::default()
            };
            assert!(compare(&p, &a, &o).is_err());
        }
        let o = CompareOptions {
            measured_window: Some(Window::parse("0.5,1.5", "w").unwrap()),
            ..Default::default()
        };
        assert!(compare(&p, &a, &o).is_err());
        for w in ["1", "a,b", "1,1", "2,1", "1,inf"] {
            assert!(Window::parse(w, "w").is_err(), "{w}");
        }
    }
}
