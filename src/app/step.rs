//! `liftsim plan` and `report` of a lift with a step (the task's `[step]`;
//! [`crate::plan::step`]; its check is [`crate::check::step`]): each runs on the two lifts,
//! and says what the step joins.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::Value;

use crate::app::diagnosis_text::diagnosis_lines;
use crate::app::niosh_report::niosh_line;
use crate::app::report::{fresh_beside, plan_dir};
use crate::check::{run_step_check, Check, CheckOptions};
use crate::error::Result;
use crate::output::write_atomic;
use crate::plan::planner::PlanOptions;
use crate::plan::read::read_plan;
use crate::plan::step::{
    plan_step, suggest_step_changes, write_step_plan, StepPlanFile, PHASE_DIRS,
};
use crate::report::step::{step_page, StepLift};
use crate::sim::playback::{simulate_plan, write_simulation};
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
/// [`PHASE_DIRS`] ([`crate::app::report::run_report`]), and the step's page,
/// `out_dir/report.html`. With `check`, the step is checked first ([`run_step_check`]: each
/// lift once, and the step) and each lift simulated, their files written beside the plans,
/// where the pages find them. Returns the lines to print, ending with `Report: DIR/report.html`.
pub fn run_step_report(file: &StepPlanFile, check: bool, out_dir: &Path) -> Result<String> {
    let mut out = String::new();
    let step_checks = if check {
        let report = run_step_check(file, None, &CheckOptions::default())?;
        let _ = writeln!(
            out,
            "check: {} ({})",
            if report.pass() { "PASS" } else { "FAIL" },
            file.path.with_file_name("check.json").display()
        );
        for (path, _, _) in &file.phases {
            let plan = read_plan(path)?;
            write_simulation(&simulate_plan(&plan)?, &plan_dir(path))?;
        }
        Some(report.step)
    } else {
        read_step_checks(file)
    };
    for (k, (path, _, _)) in file.phases.iter().enumerate() {
        let dir = out_dir.join(PHASE_DIRS[k]);
        for line in crate::app::report::run_report(path, false, &dir)?.lines() {
            let _ = writeln!(out, "{}: {line}", PHASE_DIRS[k]);
        }
    }
    // Each lift's simulation and check, written beside its plan above or before.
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
    let task = &file.task;
    let model = crate::plan::limits::task_model(task)?;
    let room = Task {
        step: None,
        ..task.clone()
    };
    let surfaces = crate::export::Scene::from_task(model, &room).surfaces;
    let page = step_page(file, task, &lifts, &surfaces, step_checks.as_deref());
    let path = out_dir.join("report.html");
    write_atomic(&path, page.as_bytes())?;
    let _ = writeln!(out, "Report: {}", path.display());
    Ok(out)
}

/// The step's checks from a `check.json` beside the step plan, no older than it, if any.
fn read_step_checks(file: &StepPlanFile) -> Option<Vec<Check>> {
    let check_path = fresh_beside(&file.path, "check.json").0?;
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
