//! `liftsim check` of a lift with a step ([`crate::plan::step`]): each lift checked in MuJoCo
//! on its own stance ([`run_check`]), and the step between them: the same posture, at rest,
//! at both ends of it, and the first lift at rest in MuJoCo as it ends.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::check::{run_check, Check, CheckOptions, CheckReport, Tolerances};
use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::plan::read::read_plan;
use crate::plan::step::{StepPlanFile, PHASE_DIRS};
use crate::sim::playback::simulate_plan;

/// Largest difference [deg] between the first lift's last posture and the second's first.
pub const POSTURE_CONTINUITY_DEG: f64 = 0.01;

/// Largest joint speed [deg/s] at the step: the step is taken standing still.
pub const AT_REST_DEG_S: f64 = 0.01;

/// The check of a lift with a step: each lift's check and the checks of the step between them.
#[derive(Debug, Clone)]
pub struct StepCheckReport {
    /// The step plan checked.
    pub plan_path: PathBuf,
    /// The step's words.
    pub words: String,
    /// Each lift's check, in order (one where the first lift did not plan).
    pub lifts: Vec<CheckReport>,
    /// The checks of the step: the posture and rest at which the two lifts meet.
    pub step: Vec<Check>,
}

impl StepCheckReport {
    /// Whether both lifts were checked and every check passed.
    pub fn pass(&self) -> bool {
        self.lifts.len() == PHASE_DIRS.len()
            && self.lifts.iter().all(CheckReport::pass)
            && self.step.iter().all(|c| c.pass)
    }

    /// The terminal table: the verdict, each lift's table and the step's checks.
    pub fn table(&self) -> String {
        let mut s = format!(
            "Check of {} (a lift with a step): {}\nstep: {}\n",
            self.plan_path.display(),
            if self.pass() { "PASS" } else { "FAIL" },
            self.words
        );
        for (which, r) in ["before the step", "after the step"]
            .iter()
            .zip(&self.lifts)
        {
            let _ = writeln!(s, "\n{which}:");
            s.push_str(&r.table());
        }
        if self.lifts.len() < PHASE_DIRS.len() {
            let _ = writeln!(
                s,
                "\nafter the step: not checked: the lift before the step did not plan, so \
                 there is no lift after it (plan the task again once its first lift plans)"
            );
        }
        let _ = writeln!(s, "\nthe step:");
        for c in &self.step {
            s.push_str(&c.row());
        }
        s
    }

    /// The report as JSON (`check.json` beside the step plan).
    pub fn to_json(&self) -> Value {
        json!({
            "format": crate::check::CHECK_FORMAT,
            "pass": self.pass(),
            "plan": self.plan_path.display().to_string(),
            "step": self.words,
            "lifts": self.lifts.iter().map(CheckReport::to_json).collect::<Vec<_>>(),
            "step_checks": self.step.iter().map(|c| json!({
                "name": c.name, "pass": c.pass, "value": c.value, "limit": c.limit,
                "unit": c.unit, "detail": c.detail,
            })).collect::<Vec<_>>(),
        })
    }
}

/// Checks a lift with a step: each lift's plan in MuJoCo on its own stance ([`run_check`],
/// which writes each lift's `check.json`), then the step between them (the same posture at
/// rest at both ends of it, and the first lift at rest in MuJoCo as it ends); writes the
/// step's `check.json` beside its plan.
pub fn run_step_check(
    file: &StepPlanFile,
    tolerances: Option<&Path>,
    options: &CheckOptions,
) -> Result<StepCheckReport> {
    let mut lifts = Vec::new();
    let mut inputs = Vec::new();
    for (path, _, _) in &file.phases {
        lifts.push(run_check(path, tolerances, options)?);
        inputs.push(read_plan(path)?);
    }
    let mut step = Vec::new();
    if let [a, b] = inputs.as_slice() {
        let (Some(end), Some(start)) = (a.frames.last(), b.frames.first()) else {
            return Err(Error::Invalid(format!(
                "{}: a lift of the step has no frames; plan the task again",
                file.path.display()
            )));
        };
        let (gap, joint) = largest(end.q.iter().zip(&start.q).map(|(x, y)| (x - y).abs()));
        step.push(Check::upper(
            "step.posture_continuity",
            gap.to_degrees(),
            POSTURE_CONTINUITY_DEG,
            "deg",
            format!(
                "largest |posture before - after| at the step: {}",
                a.joints.get(joint).map_or("?", String::as_str)
            ),
        ));
        let (speed, joint) = largest(end.qd.iter().chain(&start.qd).map(|v| v.abs()));
        step.push(Check::upper(
            "step.at_rest",
            speed.to_degrees(),
            AT_REST_DEG_S,
            "deg/s",
            format!(
                "largest joint speed as the step starts or ends: {}",
                a.joints
                    .get(joint % a.joints.len().max(1))
                    .map_or("?", String::as_str)
            ),
        ));
        step.push(realized_at_rest(a, file, tolerances)?);
    }
    let report = StepCheckReport {
        plan_path: file.path.clone(),
        words: file.words.clone(),
        lifts,
        step,
    };
    let dir = file.path.parent().unwrap_or(Path::new("."));
    let text = serde_json::to_string_pretty(&report.to_json())
        .map_err(|e| Error::Export(format!("check.json: {e}")))?;
    write_atomic(&dir.join("check.json"), text.as_bytes())?;
    Ok(report)
}

/// Time over which the realized speed at the end of the first lift is measured [s].
pub const REALIZED_SPEED_WINDOW_S: f64 = 0.01;

/// `step.realized_at_rest`: in MuJoCo (the tracking run of [`simulate_plan`]), the first lift
/// comes to rest at the hold. Its joints' speed over its last
/// [`REALIZED_SPEED_WINDOW_S`] may be at most the tracking tolerance over the step's time:
/// held still through the step at that speed, the posture would drift no more than the
/// tracking check allows a lift's angles to.
fn realized_at_rest(
    before: &crate::plan::read::PlanInput,
    file: &StepPlanFile,
    tolerances: Option<&Path>,
) -> Result<Check> {
    let tol = match tolerances {
        Some(p) => Tolerances::from_file(p)?,
        None => Tolerances::default(),
    };
    let step_s = (file.at_s.1 - file.at_s.0).max(1e-3);
    let limit = tol.tracking_max_deg / step_s;
    let sim = simulate_plan(before)?;
    let rows = &sim.tracking.rows;
    let back = ((REALIZED_SPEED_WINDOW_S / sim.timestep_s).round() as usize).max(1);
    let (speed, joint) = match rows.len().checked_sub(back + 1) {
        Some(i) => {
            let (a, b) = (&rows[i], &rows[rows.len() - 1]);
            let dt = (b.t_s - a.t_s).max(1e-9);
            largest(
                a.q_sim
                    .iter()
                    .zip(&b.q_sim)
                    .map(|(x, y)| ((y - x) / dt).abs().to_degrees()),
            )
        }
        None => (f64::INFINITY, 0),
    };
    Ok(Check::upper(
        "step.realized_at_rest",
        speed,
        limit,
        "deg/s",
        format!(
            "largest simulated joint speed as the first lift ends ({}; over its last {:.0} ms): \
             the tracking tolerance of {:.1} deg over the {:.2} s step",
            before.joints.get(joint).map_or("?", String::as_str),
            1e3 * REALIZED_SPEED_WINDOW_S,
            tol.tracking_max_deg,
            step_s
        ),
    ))
}

fn largest(values: impl Iterator<Item = f64>) -> (f64, usize) {
    values.enumerate().fold(
        (0.0, 0),
        |(m, i), (j, v)| if v > m { (v, j) } else { (m, i) },
    )
}
