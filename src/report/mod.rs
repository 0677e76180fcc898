//! The HTML report of a plan (`liftsim report`): one self-contained page with inline SVG
//! figures, inline CSS, no script and no external resource.
//!
//! - [`figure`]: plain-SVG chart primitives (axes, ticks, labels with units, legends);
//! - [`filmstrip`]: the stick figure and the container to scale, eight frames side by side;
//! - [`animation`]: the same as an animated SVG (SMIL), also written as `animation.svg`;
//! - [`joints`]: per joint the planned and realized angle, torque against strength and the
//!   utilisation ratio over time;
//! - [`balance`]: the centre of mass and centre of pressure against the foot support, and the
//!   container's path against the surfaces;
//! - [`ground_reaction`]: for a plan with a measured ground reaction, the measured and the
//!   model's vertical force and centre of pressure;
//! - [`html`]: the page: task and subject, plan, figures, the check table and the NIOSH result.
//!
//! [`ReportData`] gathers what the page shows: the plan (`plan.json`), optionally the simulated
//! tracking run ([`SimTrace`], from a simulation or `sim.csv`) and the check ([`CheckTable`],
//! from a [`CheckReport`] or `check.json`), and the NIOSH result of the task. Quantities are SI
//! inside; the page shows angles in degrees, labelled.

pub mod animation;
pub mod back;
pub mod balance;
pub mod figure;
pub mod filmstrip;
pub mod ground_reaction;
pub mod html;
pub mod joints;
pub mod step;

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::body::{BodyModel, JointId, JOINT_COUNT};
use crate::check::report::Bound;
use crate::check::CheckReport;
use crate::dynamics::HeldLoad;
use crate::error::{Error, Result};
use crate::export::{Scene, SurfaceSlab};
use crate::niosh::{lifting_index, NioshResult};
use crate::plan::read::PlanInput;
use crate::sim::playback::Simulation;

/// One constraint family of the plan, as `plan.json` records it.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintRow {
    /// Family name.
    pub name: String,
    /// Worst value [unit] (`None`: not a number in the file).
    pub worst: Option<f64>,
    /// The limit [unit].
    pub limit: Option<f64>,
    /// Unit.
    pub unit: String,
    /// `upper` or `lower`.
    pub bound: String,
    /// When the worst value occurs [s].
    pub at_t_s: Option<f64>,
    /// Whether the limit holds.
    pub satisfied: bool,
}

/// What `plan.json` says about its solve, beyond the frames [`PlanInput`] reads.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanMeta {
    /// Solver name.
    pub solver: String,
    /// Status (`solved`, ...).
    pub status: String,
    /// What failed, for a failed plan.
    pub status_detail: Option<String>,
    /// Objective [s].
    pub objective: Option<f64>,
    /// Objective per joint [s].
    pub objective_per_joint: Vec<Option<f64>>,
    /// Solver iterations.
    pub iterations: Option<u64>,
    /// Wall time of the solve [s].
    pub solve_time_s: Option<f64>,
    /// Constraint families.
    pub constraints: Vec<ConstraintRow>,
    /// For a plan that did not solve: its diagnosis's summary, the change that makes it
    /// feasible and the alternatives, in words (plan.json's `diagnosis`).
    pub diagnosis: Option<DiagnosisText>,
    /// For a solved plan that passes limits between its frames: which, by how much and what to
    /// do, in words (plan.json's `between_frames.words`).
    pub between_frames: Option<String>,
}

/// A plan's diagnosis as the report shows it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiagnosisText {
    /// The kind of limit (`strength`, `balance`, ...).
    pub cause: String,
    /// What blocks the lift.
    pub summary: String,
    /// The change that makes it feasible, and whether it was planned and solved.
    pub change: Option<(String, bool)>,
    /// Other changes that also do.
    pub alternatives: Vec<String>,
}

impl DiagnosisText {
    fn from_json(v: &Value) -> Option<DiagnosisText> {
        let s = |v: &Value, k: &str| v.get(k).and_then(Value::as_str).map(String::from);
        let words = |c: &Value| s(c, "words");
        Some(DiagnosisText {
            cause: s(v, "cause").unwrap_or_default(),
            summary: s(v, "summary")?,
            change: v.get("change").and_then(|c| {
                Some((
                    words(c)?,
                    c.get("verified").and_then(Value::as_bool) == Some(true),
                ))
            }),
            alternatives: v
                .get("alternatives")
                .and_then(Value::as_array)
                .map(|a| a.iter().filter_map(words).collect())
                .unwrap_or_default(),
        })
    }
}

impl PlanMeta {
    /// Reads the solve's fields from `plan.json`'s value (absent fields stay empty: a plan from
    /// another source need only have the frames).
    pub fn from_json(v: &Value) -> PlanMeta {
        let s = |k: &str| v.get(k).and_then(Value::as_str).unwrap_or("").to_string();
        let constraints = v
            .get("constraints")
            .and_then(Value::as_array)
            .map(|a| {
                a.iter()
                    .map(|c| ConstraintRow {
                        name: c.get("name").and_then(Value::as_str).unwrap_or("").into(),
                        worst: c.get("worst").and_then(Value::as_f64),
                        limit: c.get("limit").and_then(Value::as_f64),
                        unit: c.get("unit").and_then(Value::as_str).unwrap_or("").into(),
                        bound: c.get("bound").and_then(Value::as_str).unwrap_or("").into(),
                        at_t_s: c.get("at_t").and_then(Value::as_f64),
                        satisfied: c.get("satisfied").and_then(Value::as_bool).unwrap_or(false),
                    })
                    .collect()
            })
            .unwrap_or_default();
        PlanMeta {
            solver: s("solver"),
            status: s("status"),
            status_detail: v
                .get("status_detail")
                .and_then(Value::as_str)
                .map(String::from),
            objective: v.get("objective").and_then(Value::as_f64),
            objective_per_joint: v
                .get("objective_per_joint")
                .and_then(Value::as_array)
                .map(|a| a.iter().map(Value::as_f64).collect())
                .unwrap_or_default(),
            iterations: v.get("iterations").and_then(Value::as_u64),
            solve_time_s: v.get("solve_time_s").and_then(Value::as_f64),
            constraints,
            diagnosis: v.get("diagnosis").and_then(DiagnosisText::from_json),
            between_frames: v
                .pointer("/between_frames/words")
                .and_then(Value::as_str)
                .map(String::from),
        }
    }
}

/// The simulated tracking run (MuJoCo, weak PD, every contact), as the report draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct SimTrace {
    /// Where it came from (a file, or "simulated for this report").
    pub source: String,
    /// Time [s].
    pub t_s: Vec<f64>,
    /// Simulated joint angles [rad].
    pub q_sim: Vec<[f64; JOINT_COUNT]>,
    /// Applied joint torques [N m].
    pub tau_applied: Vec<[f64; JOINT_COUNT]>,
    /// Root (foot) pose `[x, z, pitch]` [m, m, rad].
    pub root: Vec<[f64; 3]>,
}

impl SimTrace {
    /// The tracking run of a simulation.
    pub fn from_simulation(sim: &Simulation, source: &str) -> SimTrace {
        let rows = &sim.tracking.rows;
        SimTrace {
            source: source.into(),
            t_s: rows.iter().map(|r| r.t_s).collect(),
            q_sim: rows.iter().map(|r| r.q_sim).collect(),
            tau_applied: rows.iter().map(|r| r.tau_applied).collect(),
            root: rows.iter().map(|r| r.root).collect(),
        }
    }

    /// Parses `sim.csv` (as `liftsim simulate` writes it); columns are found by name.
    pub fn from_csv(text: &str, path: &Path) -> Result<SimTrace> {
        let bad = |m: String| Error::BadFile {
            path: path.to_path_buf(),
            message: m,
        };
        let mut lines = text.lines();
        let head: Vec<&str> = lines
            .next()
            .ok_or_else(|| bad("empty file".into()))?
            .split(',')
            .collect();
        let col = |name: &str| {
            head.iter()
                .position(|h| *h == name)
                .ok_or_else(|| bad(format!("missing column `{name}`")))
        };
        let names = JointId::ALL.map(|j| j.name());
        let t = col("t_s")?;
        let q: Vec<usize> = names
            .iter()
            .map(|j| col(&format!("q_sim_{j}_rad")))
            .collect::<Result<_>>()?;
        let tau: Vec<usize> = names
            .iter()
            .map(|j| col(&format!("tau_applied_{j}_nm")))
            .collect::<Result<_>>()?;
        let root = [col("root_x_m")?, col("root_z_m")?, col("root_pitch_rad")?];
        let mut out = SimTrace {
            source: path.display().to_string(),
            t_s: Vec::new(),
            q_sim: Vec::new(),
            tau_applied: Vec::new(),
            root: Vec::new(),
        };
        for (i, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let cells: Vec<f64> = line
                .split(',')
                .map(|c| c.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| bad(format!("row {}: {e}", i + 2)))?;
            if cells.len() != head.len() {
                return Err(bad(format!(
                    "row {} has {} cells, the header {}",
                    i + 2,
                    cells.len(),
                    head.len()
                )));
            }
            out.t_s.push(cells[t]);
            out.q_sim.push(std::array::from_fn(|j| cells[q[j]]));
            out.tau_applied.push(std::array::from_fn(|j| cells[tau[j]]));
            out.root.push(root.map(|k| cells[k]));
        }
        if out.t_s.len() < 2 {
            return Err(bad("fewer than two rows".into()));
        }
        Ok(out)
    }

    /// Index of the row nearest time `t` [s].
    pub fn nearest(&self, t: f64) -> usize {
        let i = self.t_s.partition_point(|&x| x < t);
        if i == 0 {
            0
        } else if i >= self.t_s.len() {
            self.t_s.len() - 1
        } else if (self.t_s[i] - t).abs() < (t - self.t_s[i - 1]).abs() {
            i
        } else {
            i - 1
        }
    }

    /// Row indices thinned to at most `max` (first and last kept), for drawing.
    pub fn thinned(&self, max: usize) -> Vec<usize> {
        let len = self.t_s.len();
        let step = len.div_ceil(max.max(2)).max(1);
        let mut v: Vec<usize> = (0..len).step_by(step).collect();
        if v.last() != Some(&(len - 1)) {
            v.push(len - 1);
        }
        v
    }
}

/// Per-joint figures of a check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckJoint {
    /// Joint name.
    pub name: String,
    /// RMS angle error [deg].
    pub tracking_rms_deg: Option<f64>,
    /// Largest angle error [deg].
    pub tracking_max_deg: Option<f64>,
    /// When [s].
    pub tracking_max_at_s: Option<f64>,
    /// Feedback share [-].
    pub feedback_share: Option<f64>,
    /// Peak realized utilisation [-].
    pub peak_utilisation: Option<f64>,
    /// mj_inverse relative error [-].
    pub dynamics_rel_error: Option<f64>,
}

/// One row of the check table.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRow {
    /// Check name.
    pub name: String,
    /// Whether it passed.
    pub pass: bool,
    /// Value [unit].
    pub value: Option<f64>,
    /// Limit [unit].
    pub limit: Option<f64>,
    /// `<=` or `>=` when known (`check.json` files before the `bound` field lack it).
    pub op: Option<&'static str>,
    /// Unit.
    pub unit: String,
    /// Where and when.
    pub detail: String,
}

/// The check of the plan, as the page shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckTable {
    /// Where it came from.
    pub source: String,
    /// Whether every check passed.
    pub pass: bool,
    /// The checks.
    pub rows: Vec<CheckRow>,
    /// Per joint.
    pub joints: Vec<CheckJoint>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl CheckTable {
    /// From a check run.
    pub fn from_report(r: &CheckReport, source: &str) -> CheckTable {
        CheckTable {
            source: source.into(),
            pass: r.pass(),
            rows: r
                .checks
                .iter()
                .map(|c| CheckRow {
                    name: c.name.clone(),
                    pass: c.pass,
                    value: finite(c.value),
                    limit: finite(c.limit),
                    op: Some(match c.bound {
                        Bound::Upper => "<=",
                        Bound::Lower => ">=",
                    }),
                    unit: c.unit.clone(),
                    detail: c.detail.clone(),
                })
                .collect(),
            joints: r
                .per_joint
                .iter()
                .map(|(name, j)| CheckJoint {
                    name: name.clone(),
                    tracking_rms_deg: finite(j.tracking_rms_deg),
                    tracking_max_deg: finite(j.tracking_max_deg),
                    tracking_max_at_s: finite(j.tracking_max_at_s),
                    feedback_share: finite(j.feedback_share),
                    peak_utilisation: finite(j.peak_utilisation),
                    dynamics_rel_error: finite(j.dynamics_rel_error),
                })
                .collect(),
        }
    }

    /// From `check.json` (format `liftsim-check/1`).
    pub fn from_json(text: &str, path: &Path) -> Result<CheckTable> {
        let bad = |m: String| Error::BadFile {
            path: path.to_path_buf(),
            message: m,
        };
        let v: Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
        if v.get("format").and_then(Value::as_str) != Some(crate::check::CHECK_FORMAT) {
            return Err(bad(format!(
                "field `format` must be \"{}\"",
                crate::check::CHECK_FORMAT
            )));
        }
        let checks = v
            .get("checks")
            .and_then(Value::as_array)
            .ok_or_else(|| bad("missing array `checks`".into()))?;
        let str_of =
            |c: &Value, k: &str| c.get(k).and_then(Value::as_str).unwrap_or("").to_string();
        let rows: Vec<CheckRow> = checks
            .iter()
            .map(|c| CheckRow {
                name: str_of(c, "name"),
                pass: c.get("pass").and_then(Value::as_bool).unwrap_or(false),
                value: c.get("value").and_then(Value::as_f64),
                limit: c.get("limit").and_then(Value::as_f64),
                op: match c.get("bound").and_then(Value::as_str) {
                    Some("upper") => Some("<="),
                    Some("lower") => Some(">="),
                    _ => None,
                },
                unit: str_of(c, "unit"),
                detail: str_of(c, "detail"),
            })
            .collect();
        let joints = v
            .get("per_joint")
            .and_then(Value::as_object)
            .map(|m| {
                m.iter()
                    .map(|(name, j)| {
                        let f = |k: &str| j.get(k).and_then(Value::as_f64);
                        CheckJoint {
                            name: name.clone(),
                            tracking_rms_deg: f("tracking_rms_deg"),
                            tracking_max_deg: f("tracking_max_deg"),
                            tracking_max_at_s: f("tracking_max_at_s"),
                            feedback_share: f("feedback_share"),
                            peak_utilisation: f("peak_utilisation"),
                            dynamics_rel_error: f("dynamics_rel_error"),
                        }
                    })
                    .collect()
            })
            .unwrap_or_default();
        Ok(CheckTable {
            source: path.display().to_string(),
            pass: v
                .get("pass")
                .and_then(Value::as_bool)
                .unwrap_or_else(|| rows.iter().all(|r| r.pass)),
            rows,
            joints,
        })
    }
}

/// Everything the page shows.
#[derive(Debug, Clone)]
pub struct ReportData {
    /// The plan file.
    pub plan_path: PathBuf,
    /// The plan's task and frames.
    pub plan: PlanInput,
    /// The plan's solve.
    pub meta: PlanMeta,
    /// The subject's body model.
    pub model: BodyModel,
    /// The container as the plan holds it (level at the grip).
    pub load: HeldLoad,
    /// The task's table and shelf tops.
    pub surfaces: Vec<SurfaceSlab>,
    /// The simulated tracking run, if any.
    pub sim: Option<SimTrace>,
    /// The check, if any.
    pub check: Option<CheckTable>,
    /// The revised NIOSH lifting equation, or why it could not be evaluated.
    pub niosh: std::result::Result<NioshResult, String>,
    /// Notes shown at the top of the page (what was not available, and why).
    pub notes: Vec<String>,
}

impl ReportData {
    /// Gathers the plan's report data (without simulation or check; set those after).
    pub fn new(plan: PlanInput, meta: PlanMeta) -> Result<ReportData> {
        let model = crate::plan::limits::task_model(&plan.task)?;
        let load = HeldLoad::level(&model, &plan.task.container);
        let surfaces = Scene::from_task(model.clone(), &plan.task).surfaces;
        let niosh = lifting_index(&plan.task).map_err(|e| e.to_string());
        Ok(ReportData {
            plan_path: plan.path.clone(),
            plan,
            meta,
            model,
            load,
            surfaces,
            sim: None,
            check: None,
            niosh,
            notes: Vec::new(),
        })
    }

    /// The plan frames' times [s].
    pub fn times(&self) -> Vec<f64> {
        self.plan.frames.iter().map(|f| f.t).collect()
    }

    /// The planned pose at plan frame `i`.
    pub fn planned_pose(&self, i: usize) -> filmstrip::Pose {
        filmstrip::pose(
            &self.model,
            Some((&self.load, &self.plan.task.container)),
            &self.plan.frames[i].q,
            [0.0; 3],
        )
    }

    /// The simulated pose at row `k` of the simulation.
    pub fn realized_pose(&self, k: usize) -> Option<filmstrip::Pose> {
        let s = self.sim.as_ref()?;
        Some(filmstrip::pose(
            &self.model,
            Some((&self.load, &self.plan.task.container)),
            &s.q_sim[k],
            s.root[k],
        ))
    }

    /// The page.
    pub fn html(&self) -> String {
        html::page(self)
    }

    /// The animation alone, as a standalone SVG document.
    pub fn animation_svg(&self) -> String {
        format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{}",
            html::animation(self)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::{Check, JointFigures};

    #[test]
    fn sim_csv_columns_are_found_by_name() {
        let names = JointId::ALL.map(|j| j.name());
        let mut head = vec!["t_s".to_string()];
        for g in ["q_sim", "q_plan"] {
            head.extend(names.iter().map(|n| format!("{g}_{n}_rad")));
        }
        head.extend(["root_x_m", "root_z_m", "root_pitch_rad"].map(String::from));
        for g in ["tau_applied", "tau_plan", "tau_feedback"] {
            head.extend(names.iter().map(|n| format!("{g}_{n}_nm")));
        }
        let row = |t: f64| {
            let mut v = vec![t];
            v.extend((0..5).map(|j| t + j as f64)); // q_sim
            v.extend([9.0; 5]); // q_plan
            v.extend([0.01, 0.0, 0.02]); // root
            v.extend((0..5).map(|j| 100.0 * t + j as f64)); // tau_applied
            v.extend([7.0; 10]);
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(",")
        };
        let text = format!("{}\n{}\n{}\n", head.join(","), row(0.0), row(0.5));
        let s = SimTrace::from_csv(&text, Path::new("sim.csv")).unwrap();
        assert_eq!(s.t_s, vec![0.0, 0.5]);
        assert_eq!(s.q_sim[1], [0.5, 1.5, 2.5, 3.5, 4.5]);
        assert_eq!(s.tau_applied[1], [50.0, 51.0, 52.0, 53.0, 54.0]);
        assert_eq!(s.root[0], [0.01, 0.0, 0.02]);
        assert_eq!(s.nearest(0.3), 1);
        assert_eq!(s.nearest(0.2), 0);
        let short = format!("{}\n{}\n", head[..3].join(","), "0,1,2");
        let e = SimTrace::from_csv(&short, Path::new("sim.csv")).unwrap_err();
        assert!(e.to_string().contains("missing column"), "{e}");
    }

    #[test]
    fn check_json_reads_back_as_the_table() {
        let figures = JointFigures {
            tracking_rms_deg: 0.1,
            tracking_max_deg: 0.2,
            tracking_max_at_s: 0.3,
            feedback_share: 0.02,
            peak_utilisation: f64::NAN,
            dynamics_rel_error: 1e-15,
        };
        let report = CheckReport {
            plan_path: "plan.json".into(),
            checks: vec![
                Check::upper("tracking.rms", 0.1, 1.0, "deg", "ankle".into()),
                Check::lower("balance.foot_force", 10.0, 20.0, "N", "heel".into()),
            ],
            per_joint: vec![("ankle".into(), figures)],
            ground_reaction: None,
            tolerances: None,
        };
        let direct = CheckTable::from_report(&report, "run");
        let text = serde_json::to_string(&report.to_json()).unwrap();
        let read = CheckTable::from_json(&text, Path::new("check.json")).unwrap();
        assert!(!direct.pass && !read.pass);
        assert_eq!(direct.rows[1].op, Some(">="));
        assert_eq!(read.rows.len(), 2);
        for (a, b) in direct.rows.iter().zip(&read.rows) {
            assert_eq!(
                (&a.name, a.pass, a.value, a.limit),
                (&b.name, b.pass, b.value, b.limit)
            );
        }
        assert_eq!(read.joints[0].peak_utilisation, None);
        assert_eq!(read.joints[0].tracking_max_deg, Some(0.2));
        assert!(CheckTable::from_json("{}", Path::new("check.json")).is_err());
    }
}
