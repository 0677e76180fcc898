//! Running a batch: each task of the shard is planned ([`plan_task`]), written
//! ([`write_plan`]), simulated and checked in MuJoCo ([`run_check`]) and scored with the
//! revised NIOSH lifting equation, on a rayon pool of `jobs` threads.
//!
//! Every task has its own folder `OUT/tasks/<id>/` (`task.json`, `plan.json`, `plan.sto`,
//! `plan.csv`, `check.json`, then the marker `row.json`) and its own MuJoCo model and data, so
//! the threads share nothing but the summary files, which one lock guards. A task's error, and
//! even a panic, becomes its row; it never stops the batch.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use crate::batch::progress::Progress;
use crate::batch::shard::Shard;
use crate::batch::source::{read_tasks, BatchTask};
use crate::batch::summary::{
    finite, read_marker, write_marker, write_summaries, SummaryAppender, SummaryRow,
};
use crate::check::{run_check, run_step_check, CheckOptions};
use crate::error::{Error, Result};
use crate::niosh::{lifting_index, NioshResult, RiskBand};
use crate::output::write_atomic;
use crate::plan::files::write_plan;
use crate::plan::planner::{plan_task, Plan, PlanOptions};
use crate::plan::step::{
    plan_step, plan_step_with_suggestions, read_step_plan, write_step_plan, PHASE_DIRS,
};
use crate::plan::suggest::plan_task_with_suggestions;
use crate::task::Task;

/// How to run a batch.
#[derive(Debug, Clone, Default)]
pub struct BatchOptions {
    /// Worker threads; `None` uses every core the system offers.
    pub jobs: Option<usize>,
    /// The slice of the tasks to run (default: all of them).
    pub shard: Option<Shard>,
    /// Planner options for every task (default: sqp).
    pub plan: PlanOptions,
    /// For each task that does not plan, search for the smallest change of one task variable
    /// that makes it feasible ([`crate::plan::suggest`]; seconds per such task; default off).
    pub suggest_changes: bool,
}

/// What a batch run did.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchOutcome {
    /// Tasks in the source.
    pub tasks_total: usize,
    /// Tasks in this run's shard.
    pub tasks_in_shard: usize,
    /// Tasks skipped because an earlier run had finished them.
    pub skipped: usize,
    /// Tasks run now.
    pub ran: usize,
    /// Rows (of the shard, old and new) whose plan solved and passed every check.
    pub passed: usize,
    /// Rows whose status or check is `error`.
    pub errors: usize,
    /// Rows (of the shard) whose plan did not solve, by diagnosis cause (`unknown` for rows
    /// written before diagnoses), in the causes' name order.
    pub by_cause: std::collections::BTreeMap<String, usize>,
    /// Solved rows (of the shard) whose motion passes a limit between its frames, by limit
    /// family (a row counts once in each family it passes), in the families' name order.
    pub between_frames: std::collections::BTreeMap<String, usize>,
    /// Solved rows (of the shard) whose motion passes any limit between its frames.
    pub passing_between_frames: usize,
    /// Wall time of this run [s].
    pub wall_time_s: f64,
    /// `summary.jsonl` and `summary.csv`.
    pub summaries: [PathBuf; 2],
}

/// Runs (or resumes) the batch of `tasks_path` into `out`.
pub fn run_batch(tasks_path: &Path, out: &Path, options: &BatchOptions) -> Result<BatchOutcome> {
    let started = Instant::now();
    let shard = options.shard.unwrap_or(Shard::ALL);
    let jobs = match options.jobs {
        Some(0) => {
            return Err(Error::out_of_range(
                "--jobs",
                "0",
                "use 1 or more worker threads (or leave it out for one per core)",
            ))
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let all = read_tasks(tasks_path)?;
    let tasks_total = all.len();
    let mine: Vec<BatchTask> = all
        .into_iter()
        .filter(|t| shard.contains(t.index))
        .collect();

    // Resume: a marker with the task's current fingerprint means done.
    let mut done_rows = Vec::new();
    let mut pending = Vec::new();
    for t in mine.iter() {
        match read_marker(&task_dir(out, &t.id)) {
            Some(row) if row.fingerprint == t.fingerprint && row.index == t.index => {
                done_rows.push(row)
            }
            _ => pending.push(t),
        }
    }
    let skipped = done_rows.len();
    write_summaries(out, &done_rows)?;
    let appender = Mutex::new(SummaryAppender::open(out)?);
    let progress = Progress::new(mine.len(), skipped);

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| Error::Invalid(format!("--jobs {jobs}: could not start the threads: {e}")))?;
    let new_rows: Vec<Result<SummaryRow>> = pool.install(|| {
        pending
            .par_iter()
            .map(|t| {
                let row = run_guarded(t, &task_dir(out, &t.id), options);
                write_marker(&task_dir(out, &t.id), &row)?;
                appender
                    .lock()
                    .map_err(|_| Error::Invalid("the summary lock was poisoned".into()))?
                    .append(&row)?;
                progress.finished(&row);
                Ok(row)
            })
            .collect()
    });
    progress.finish();
    let ran = new_rows.len();
    let mut rows = done_rows;
    for r in new_rows {
        rows.push(r?);
    }
    let summaries = write_summaries(out, &rows)?;
    Ok(BatchOutcome {
        tasks_total,
        tasks_in_shard: mine.len(),
        skipped,
        ran,
        passed: rows
            .iter()
            .filter(|r| r.status == "solved" && r.check == "pass")
            .count(),
        errors: rows
            .iter()
            .filter(|r| r.status == "error" || r.check == "error")
            .count(),
        by_cause: rows
            .iter()
            .filter(|r| r.status != "solved" && r.status != "error")
            .fold(Default::default(), |mut m, r| {
                *m.entry(r.cause.clone().unwrap_or_else(|| "unknown".into()))
                    .or_insert(0) += 1;
                m
            }),
        between_frames: rows.iter().flat_map(|r| r.between_frames.iter()).fold(
            Default::default(),
            |mut m, f| {
                *m.entry(f.clone()).or_insert(0) += 1;
                m
            },
        ),
        passing_between_frames: rows.iter().filter(|r| !r.between_frames.is_empty()).count(),
        wall_time_s: started.elapsed().as_secs_f64(),
        summaries,
    })
}

/// The output folder of the task with `id`.
pub fn task_dir(out: &Path, id: &str) -> PathBuf {
    out.join("tasks").join(id)
}

/// [`run_task`], with a panic turned into the task's error row: one task cannot stop the batch.
fn run_guarded(t: &BatchTask, dir: &Path, options: &BatchOptions) -> SummaryRow {
    catch_unwind(AssertUnwindSafe(|| run_task(t, dir, options))).unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        SummaryRow::error(
            t.index,
            &t.id,
            t.name(),
            &t.fingerprint,
            format!("internal error (a liftsim bug, please report it): {what}"),
        )
    })
}

/// Plans, writes, checks and scores one task; every failure is recorded in the row.
fn run_task(t: &BatchTask, dir: &Path, options: &BatchOptions) -> SummaryRow {
    let plan_options = &options.plan;
    let error_row =
        |message: String| SummaryRow::error(t.index, &t.id, t.name(), &t.fingerprint, message);
    let task = match &t.task {
        Ok(task) => task,
        Err(message) => return error_row(message.clone()),
    };
    // A rerun starts clean: no stale check.json from an earlier plan.
    if let Err(e) = clear_dir(dir).and_then(|()| write_task(task, dir)) {
        return error_row(e.to_string());
    }
    if task.step.is_some() {
        return run_step_task(t, task, dir, options);
    }
    let niosh = lifting_index(task);
    let plan_started = Instant::now();
    let planned = if options.suggest_changes {
        plan_task_with_suggestions(task, plan_options)
    } else {
        plan_task(task, plan_options)
    };
    let plan = match planned.and_then(|p| write_plan(&p, dir).map(|_| p)) {
        Ok(p) => p,
        Err(e) => return error_row(format!("{}: {e}", t.origin)),
    };
    let plan_time_s = plan_started.elapsed().as_secs_f64();
    let mut row = planned_row(t, task, &plan.status, plan.objective, &niosh, plan_time_s);
    row.peak_utilisation = peak_utilisation(&plan);
    describe_failure(&mut row, plan.diagnosis.as_ref());
    row.between_frames = plan
        .between_frames
        .iter()
        .flat_map(|b| b.passed.iter().map(|c| c.name.clone()))
        .collect();
    record_back(
        &mut row,
        (!plan.frames.is_empty())
            .then(|| crate::back::BackSummary::of(plan.frames.iter().map(|f| (f.t_s, f.back)))),
    );
    if !plan.is_solved() {
        if let Some(d) = &plan.status_detail {
            row.error.get_or_insert_with(|| d.clone());
        }
        return row;
    }
    let check_started = Instant::now();
    let checked = run_check(&dir.join("plan.json"), None, &CheckOptions::default()).map(|r| {
        let failing = r.checks.iter().filter(|c| !c.pass).map(|c| c.name.clone());
        (r.pass(), failing.collect())
    });
    record_check(&mut row, checked, check_started);
    row
}

/// A planned task's row before its check: its status and objective [s], NIOSH index, plan
/// time [s]; its per-joint, between-frames, back and diagnosis fields empty.
fn planned_row(
    t: &BatchTask,
    task: &Task,
    status: &str,
    objective: f64,
    niosh: &Result<NioshResult>,
    plan_time_s: f64,
) -> SummaryRow {
    SummaryRow {
        index: t.index,
        id: t.id.clone(),
        name: task.name.clone(),
        status: status.to_string(),
        objective_s: finite(objective),
        peak_utilisation: None,
        check: "not_run".into(),
        failing_checks: Vec::new(),
        lifting_index: niosh.as_ref().ok().and_then(|r| finite(r.li)),
        lifting_risk: niosh.as_ref().ok().map(|r| risk_name(r.risk()).to_string()),
        plan_time_s,
        check_time_s: 0.0,
        error: niosh.as_ref().err().map(|e| format!("lifting index: {e}")),
        fingerprint: t.fingerprint.clone(),
        cause: None,
        diagnosis: None,
        suggested_change: None,
        between_frames: Vec::new(),
        peak_compression_n: None,
        peak_compression_t_s: None,
        peak_compression_trunk_axis_n: None,
    }
}

/// The diagnosis of a plan that did not solve, in its row: cause, words and suggested change.
fn describe_failure(row: &mut SummaryRow, diagnosis: Option<&crate::plan::diagnosis::Diagnosis>) {
    if let Some(d) = diagnosis {
        row.cause = Some(d.cause.name().to_string());
        row.diagnosis = Some(d.summary.clone());
        row.suggested_change = d.change.as_ref().map(|c| c.words());
    }
}

/// The L5/S1 peaks of a plan's motion (none without one) in its row.
fn record_back(row: &mut SummaryRow, back: Option<crate::back::BackSummary>) {
    if let Some(b) = back {
        row.peak_compression_n = finite(b.peak_compression_n);
        row.peak_compression_t_s = Some(b.peak_compression_t_s);
        row.peak_compression_trunk_axis_n = finite(b.peak_compression_trunk_axis_n);
    }
}

/// Puts a check's outcome (whether it passed, and the names of the checks that failed) or its
/// error into `row`, with the time since `started`.
fn record_check(row: &mut SummaryRow, checked: Result<(bool, Vec<String>)>, started: Instant) {
    match checked {
        Ok((pass, failing)) => {
            row.check = if pass { "pass" } else { "fail" }.into();
            row.failing_checks = failing;
        }
        Err(e) => {
            row.check = "error".into();
            row.error = Some(format!("check: {e}"));
        }
    }
    row.check_time_s = started.elapsed().as_secs_f64();
}

/// [`run_task`] for a task with a `[step]` ([`crate::plan::step`]): both lifts planned and
/// written into the task's folder, checked with the step between them; the row's figures
/// span both lifts (peaks over both, the L5/S1 peak at its time in the whole lift), its NIOSH
/// index is that of [`crate::plan::step::StepPlan::niosh_task`], and a failed check's names are prefixed with
/// the lift they belong to.
fn run_step_task(t: &BatchTask, task: &Task, dir: &Path, options: &BatchOptions) -> SummaryRow {
    let error_row =
        |message: String| SummaryRow::error(t.index, &t.id, t.name(), &t.fingerprint, message);
    let plan_started = Instant::now();
    let planned = if options.suggest_changes {
        plan_step_with_suggestions(task, &options.plan)
    } else {
        plan_step(task, &options.plan)
    };
    let plan = match planned.and_then(|p| write_step_plan(&p, dir).map(|_| p)) {
        Ok(p) => p,
        Err(e) => return error_row(format!("{}: {e}", t.origin)),
    };
    let plan_time_s = plan_started.elapsed().as_secs_f64();
    let niosh = lifting_index(&plan.niosh_task());
    let lifts: Vec<&Plan> = std::iter::once(&plan.before).chain(&plan.after).collect();
    let failed = plan.failed().map(|(_, p)| p);
    let peaks: Option<Vec<[f64; 5]>> = lifts.iter().map(|p| peak_utilisation(p)).collect();
    let mut row = planned_row(
        t,
        task,
        plan.status(),
        plan.objective(),
        &niosh,
        plan_time_s,
    );
    row.peak_utilisation =
        peaks.map(|ps| std::array::from_fn(|j| ps.iter().map(|p| p[j]).fold(0.0, f64::max)));
    describe_failure(&mut row, failed.and_then(|p| p.diagnosis.as_ref()));
    row.between_frames = lifts
        .iter()
        .zip(PHASE_DIRS)
        .flat_map(|(p, which)| {
            p.between_frames
                .iter()
                .flat_map(move |b| b.passed.iter().map(move |c| format!("{which}:{}", c.name)))
        })
        .collect();
    record_back(&mut row, plan.back_summary());
    if !plan.is_solved() {
        if let Some(d) = plan.status_detail() {
            row.error.get_or_insert(d);
        }
        return row;
    }
    let check_started = Instant::now();
    let checked = read_step_plan(&dir.join("plan.json")).and_then(|file| {
        let file = file.ok_or_else(|| Error::Invalid("the step plan was not written".into()))?;
        let report = run_step_check(&file, None, &CheckOptions::default())?;
        let lifts = report.lifts.iter().zip(PHASE_DIRS).flat_map(|(r, which)| {
            let failed = r.checks.iter().filter(|c| !c.pass);
            failed.map(move |c| format!("{which}:{}", c.name))
        });
        let step = report
            .step
            .iter()
            .filter(|c| !c.pass)
            .map(|c| c.name.clone());
        Ok((report.pass(), lifts.chain(step).collect()))
    });
    record_check(&mut row, checked, check_started);
    row
}

fn risk_name(band: RiskBand) -> &'static str {
    match band {
        RiskBand::Acceptable => "acceptable",
        RiskBand::Increased => "increased",
        RiskBand::High => "high",
    }
}

/// Peak |tau| / strength per joint over the plan's frames, or `None` for a plan without frames.
fn peak_utilisation(plan: &Plan) -> Option<[f64; 5]> {
    if plan.frames.is_empty() {
        return None;
    }
    let mut peak = [0.0f64; 5];
    for f in &plan.frames {
        for j in 0..5 {
            if f.strength[j] > 0.0 {
                peak[j] = peak[j].max(f.tau[j].abs() / f.strength[j]);
            }
        }
    }
    peak.iter().all(|p| p.is_finite()).then_some(peak)
}

fn clear_dir(dir: &Path) -> Result<()> {
    match std::fs::remove_dir_all(dir) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(Error::io(dir, e)),
    }
}

/// The task as read, so that `liftsim plan OUT/tasks/<id>/task.json` reproduces it.
fn write_task(task: &Task, dir: &Path) -> Result<()> {
    let text =
        serde_json::to_string_pretty(task).map_err(|e| Error::Export(format!("task.json: {e}")))?;
    write_atomic(&dir.join("task.json"), text.as_bytes())
}
