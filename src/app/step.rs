//! `liftsim plan`, `check` and `report` of a lift with a step (the task's `[step]`;
//! [`crate::plan::step`]): each runs on the two lifts, and says what the step joins.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::app::diagnosis_text::diagnosis_lines;
use crate::app::niosh_report::niosh_line;
use crate::check::{run_check, Check, CheckOptions, CheckReport, Tolerances};
use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::plan::planner::PlanOptions;
use crate::plan::read::read_plan;
use crate::plan::step::{plan_step, write_step_plan, StepPlanFile, PHASE_DIRS};
use crate::plan::suggest::suggest_changes;
use crate::report::step::{step_page, StepLift};
use crate::sim::playback::simulate_plan;
use crate::task::Task;

/// Largest difference [deg] between the first lift's last posture and the second's first.
pub const POSTURE_CONTINUITY_DEG: f64 = 0.01;

/// Largest joint speed [deg/s] at the step: the step is taken standing still.
pub const AT_REST_DEG_S: f64 = 0.01;

/// Plans a task with a `[step]` into `out` and returns the lines to print and whether it
/// solved. With `suggest`, the lift that does not plan gets the search for the smallest change
/// of the whole task (its own variables, the step's length among them) that makes both lifts
/// plan.
pub fn run_step_plan(
    task: &Task,
    options: &PlanOptions,
    suggest: bool,
    out: &Path,
) -> Result<(String, bool)> {
    let mut plan = plan_step(task, options)?;
    if suggest {
        let status = plan.status().to_string();
        let failed = if !plan.before.is_solved() {
            Some(&mut plan.before)
        } else {
            plan.after.as_mut().filter(|a| !a.is_solved())
        };
        if let Some(d) = failed.and_then(|lift| lift.diagnosis.as_mut()) {
            eprintln!(
                "status {}: searching for the smallest change that makes the lift feasible \
                 (--no-suggest skips this)",
                status
            );
            // A change from the lift's geometry is in that lift's distances, not the task's.
            if d.change.is_some_and(|c| !c.verified) {
                d.change = None;
            }
            suggest_changes(task, options, d);
        }
    }
    let files = write_step_plan(&plan, out)?;
    let mut text = String::new();
    let name = if task.name.is_empty() {
        "task"
    } else {
        &task.name
    };
    let _ = writeln!(
        text,
        "{name}: status {}{}, {}{:.2} s",
        plan.status(),
        plan.status_detail()
            .map(|d| format!(" ({d})"))
            .unwrap_or_default(),
        if plan.objective().is_finite() {
            format!(
                "objective {:.4} s (before the step {:.4}, after it {:.4}), {} iterations, ",
                plan.objective(),
                plan.before.objective,
                plan.after.as_ref().map_or(f64::NAN, |a| a.objective),
                plan.iterations()
            )
        } else {
            String::new()
        },
        plan.solve_time_s()
    );
    let _ = writeln!(text, "step: {}", plan.words());
    for (which, lift) in [
        ("before the step", Some(&plan.before)),
        ("after the step", plan.after.as_ref()),
    ] {
        let Some(lift) = lift else {
            let _ = writeln!(
                text,
                "{which}: not planned (the lift before the step did not plan)"
            );
            continue;
        };
        for note in &lift.posture_notes {
            let _ = writeln!(text, "note ({which}): {note}");
        }
        if let Some(words) = crate::plan::between_frames::plan_words(lift) {
            let _ = writeln!(text, "note ({which}): {words}");
        }
        if let Some(d) = &lift.diagnosis {
            if which == "after the step" {
                let _ = writeln!(
                    text,
                    "({which}: its distances are from the ankle after the {:.2} m step; a \
                     change below is to the task's own values)",
                    plan.phases.length_m
                );
            }
            text.push_str(&diagnosis_lines(d));
        }
        let _ = writeln!(text, "{which}: {}", niosh_line(&lift.task));
        let _ = writeln!(text, "{which}: {}", crate::app::summary::back_line(lift));
    }
    for f in files {
        let _ = writeln!(text, "{}", f.display());
    }
    Ok((text, plan.is_solved()))
}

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
            let _ = writeln!(
                s,
                "  {:<28} {:>12.4} {} {:>10.4} {:<6} {}  {}",
                c.name,
                c.value,
                if matches!(c.bound, crate::check::report::Bound::Upper) {
                    "<="
                } else {
                    ">="
                },
                c.limit,
                c.unit,
                if c.pass { "pass" } else { "FAIL" },
                c.detail
            );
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

/// Builds the report of a lift with a step into `out_dir`: each lift's own page in
/// [`PHASE_DIRS`] ([`crate::app::report::run_report`]; with `check`, each lift simulated and
/// checked, and the step checked), and the step's page, `out_dir/report.html`. Returns the
/// lines to print, ending with `Report: DIR/report.html`.
pub fn run_step_report(file: &StepPlanFile, check: bool, out_dir: &Path) -> Result<String> {
    let mut out = String::new();
    for (k, (path, _, _)) in file.phases.iter().enumerate() {
        let dir = out_dir.join(PHASE_DIRS[k]);
        for line in crate::app::report::run_report(path, check, &dir)?.lines() {
            let _ = writeln!(out, "{}: {line}", PHASE_DIRS[k]);
        }
    }
    let step_checks = if check {
        Some(run_step_check(file, None, &CheckOptions::default())?.step)
    } else {
        read_step_checks(file)
    };
    // Each lift's simulation and check, written beside its plan by the pages above or before.
    let data = file
        .phases
        .iter()
        .map(|(path, _, _)| crate::app::report::build_report(path, false))
        .collect::<Result<Vec<_>>>()?;
    let lifts: Vec<StepLift> = data
        .iter()
        .zip(&file.phases)
        .map(|(d, (_, starts, stance))| StepLift {
            data: d,
            starts_at_s: *starts,
            stance_x_m: *stance,
        })
        .collect();
    let task = read_step_task(file)?;
    let model = crate::plan::limits::task_model(&task)?;
    let room = Task {
        step: None,
        ..task.clone()
    };
    let surfaces = crate::export::Scene::from_task(model, &room).surfaces;
    let page = step_page(file, &task, &lifts, &surfaces, step_checks.as_deref());
    let path = out_dir.join("report.html");
    write_atomic(&path, page.as_bytes())?;
    let _ = writeln!(out, "Report: {}", path.display());
    Ok(out)
}

/// The whole task (with its `[step]`) of a step plan.
fn read_step_task(file: &StepPlanFile) -> Result<Task> {
    let text = std::fs::read_to_string(&file.path).map_err(|e| Error::io(&file.path, e))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| Error::BadFile {
        path: file.path.clone(),
        message: format!("not valid JSON: {e}"),
    })?;
    serde_json::from_value(v.get("task").cloned().unwrap_or(Value::Null)).map_err(|e| {
        Error::BadFile {
            path: file.path.clone(),
            message: format!("field `task`: {e}; write the step plan again with `liftsim plan`"),
        }
    })
}

/// The step's checks from a `check.json` beside the step plan written after it, if any.
fn read_step_checks(file: &StepPlanFile) -> Option<Vec<Check>> {
    let dir = file.path.parent().unwrap_or(Path::new("."));
    let check_path = dir.join("check.json");
    let newer = |a: &Path, b: &Path| {
        let m = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        matches!((m(a), m(b)), (Some(x), Some(y)) if x >= y)
    };
    if !newer(&check_path, &file.path) {
        return None;
    }
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&check_path).ok()?).ok()?;
    v.get("step_checks")?
        .as_array()?
        .iter()
        .map(|c| {
            let num = |k: &str| c.get(k).and_then(Value::as_f64);
            let text = |k: &str| {
                c.get(k)
                    .and_then(Value::as_str)
                    .unwrap_or_default()
                    .to_string()
            };
            let mut check = Check::upper(
                &text("name"),
                num("value")?,
                num("limit")?,
                &text("unit"),
                text("detail"),
            );
            check.pass = c.get("pass").and_then(Value::as_bool)?;
            Some(check)
        })
        .collect()
}
