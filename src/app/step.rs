//! `liftsim plan` and `report` of a lift with a step (the task's `[step]`;
//! [`crate::plan::step`]; its check is [`crate::check::step`]): each runs on the two lifts,
//! and says what the step joins.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::Value;

use crate::app::diagnosis_text::diagnosis_lines;
use crate::app::niosh_report::niosh_line;
use crate::check::{run_step_check, Check, CheckOptions};
use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::plan::planner::PlanOptions;
use crate::plan::step::{
    plan_step, suggest_step_changes, write_step_plan, StepPlanFile, PHASE_DIRS,
};
use crate::report::step::{step_page, StepLift};
use crate::task::Task;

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
    if suggest && !plan.is_solved() {
        eprintln!(
            "status {}: searching for the smallest change that makes the lift feasible \
             (--no-suggest skips this)",
            plan.status()
        );
        suggest_step_changes(&mut plan, options);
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
    }
    let _ = writeln!(
        text,
        "{} (the destination from the feet after the step)",
        niosh_line(&plan.niosh_task())
    );
    match plan.back_summary() {
        Some(b) => {
            let _ = writeln!(text, "{} (over the whole lift)", b.line());
        }
        None => {
            let _ = writeln!(
                text,
                "L5/S1 compression: not computed over the whole lift: a lift did not plan"
            );
        }
    }
    for f in files {
        let _ = writeln!(text, "{}", f.display());
    }
    Ok((text, plan.is_solved()))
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
