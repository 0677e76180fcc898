//! A lift with one step forward (the task's `[step]`, docs/step.md), in its simplest form: the
//! person lifts the box to a standing hold, steps forward with both feet, and lifts on from
//! the new place. Each of the two lifts is a whole plan of its own, on its own stance (both
//! feet in contact, the balance limits on that stance's feet), so the planner, the MuJoCo
//! check and the report are the single-stance ones; the step itself is taken at rest in the
//! hold posture, between them, and is not simulated (docs/step.md says what that leaves out).

use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::body::{BodyModel, JOINT_COUNT};
use crate::dynamics::kinematics::ChainState;
use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::plan::files::write_plan;
use crate::plan::planner::{plan_task, Plan, PlanOptions};
use crate::task::{Posture, Station, Task, MIN_STEP_PHASE_S};

/// Format tag of a step plan's `plan.json`.
pub const STEP_PLAN_FORMAT: &str = "liftsim-step-plan-1";

/// Folders of the two lifts beside a step plan's `plan.json`.
pub const PHASE_DIRS: [&str; 2] = ["before_step", "after_step"];

/// Fewest frames [-] of either lift of a step.
pub const MIN_PHASE_FRAMES: usize = 10;

/// How a task with a step splits into its two lifts.
#[derive(Debug, Clone, PartialEq)]
pub struct StepPhases {
    /// The lift from the origin to the hold, on the first stance.
    pub before: Task,
    /// The lift from the hold to the destination, on the second stance (its distances from
    /// the ankle after the step); its start posture is filled in from the first lift's end.
    pub after: Task,
    /// Forward move of the feet [m].
    pub length_m: f64,
    /// When the step starts (the first lift's end) [s].
    pub step_at_s: f64,
    /// When the second lift starts (the step's end) [s].
    pub resumes_at_s: f64,
    /// The box's centre during the step, from the ankle `(x, z)` [m].
    pub hold_centre_m: (f64, f64),
}

/// The height [m] of the box's underside while stepping by default: the hands at the
/// subject's standing knuckle height (the grip with every joint at 0, the arms hanging),
/// within the origin's and destination's heights.
pub fn default_hold_height_m(task: &Task, model: &BodyModel) -> f64 {
    let knuckle_z = ChainState::at_rest(model, &[0.0; JOINT_COUNT]).grip(model)[1];
    let c = &task.container;
    let underside = knuckle_z - c.grip_from_centre_m().1 - 0.5 * c.height_m;
    let (o, d) = (
        task.origin.surface_height_m.max(0.0),
        task.destination.surface_height_m.max(0.0),
    );
    underside.clamp(o.min(d), o.max(d))
}

/// Splits a validated task with a `[step]` into its two lifts. The lifting time (the task's
/// duration less the step's) is shared in proportion to the box's travel in each lift (at
/// least [`MIN_STEP_PHASE_S`] each), and the frames in proportion to the time (at least
/// [`MIN_PHASE_FRAMES`] each).
pub fn step_phases(task: &Task, model: &BodyModel) -> Result<StepPhases> {
    let step = task
        .step
        .ok_or_else(|| Error::Invalid("the task has no [step]".into()))?;
    let c = task.container;
    let hold_under = step
        .hold_height_m
        .unwrap_or_else(|| default_hold_height_m(task, model));
    let hold_x = step
        .hold_distance_m
        .unwrap_or(0.5 * c.width_m + crate::task::DEFAULT_HOLD_GAP_M);
    let hold = Station {
        surface_height_m: hold_under,
        distance_m: hold_x,
        held: true,
        ..task.destination
    };
    let destination = Station {
        distance_m: task.destination.distance_m - step.length_m,
        ..task.destination
    };
    let centre = |s: &Station| s.container_centre_m(&c);
    let travel = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
    let (o, h, d) = (centre(&task.origin), centre(&hold), centre(&destination));
    let (before_m, after_m) = (travel(o, h), travel(h, d));
    let lifting_s = task.duration_s - step.duration_s;
    let share = if before_m + after_m > 0.0 {
        before_m / (before_m + after_m)
    } else {
        0.5
    };
    let before_s = (lifting_s * share).clamp(MIN_STEP_PHASE_S, lifting_s - MIN_STEP_PHASE_S);
    let after_s = lifting_s - before_s;
    let frames =
        |s: f64| ((task.frames as f64 * s / lifting_s).round() as usize).max(MIN_PHASE_FRAMES);
    let posture = task.posture.clone().unwrap_or_default();
    let named = |which: &str| {
        if task.name.is_empty() {
            which.to_string()
        } else {
            format!("{}: {which}", task.name)
        }
    };
    let before = Task {
        name: named("before the step"),
        duration_s: before_s,
        frames: frames(before_s),
        destination: hold,
        posture: Some(Posture {
            final_deg: None,
            ..posture.clone()
        }),
        step: None,
        ..task.clone()
    };
    let after = Task {
        name: named("after the step"),
        duration_s: after_s,
        frames: frames(after_s),
        origin: hold,
        destination,
        posture: Some(Posture {
            initial_deg: None,
            ..posture
        }),
        step: None,
        ..task.clone()
    };
    Ok(StepPhases {
        before,
        after,
        length_m: step.length_m,
        step_at_s: before_s,
        resumes_at_s: before_s + step.duration_s,
        hold_centre_m: h,
    })
}

/// A planned lift with a step: its two lifts, the second absent where the first did not plan.
#[derive(Debug, Clone, PartialEq)]
pub struct StepPlan {
    /// The task as given, with its `[step]`.
    pub task: Task,
    /// How it splits; `phases.after` holds the start posture the second lift was given.
    pub phases: StepPhases,
    /// The lift before the step.
    pub before: Plan,
    /// The lift after the step (`None`: the first did not plan).
    pub after: Option<Plan>,
}

impl StepPlan {
    /// Whether both lifts solved.
    pub fn is_solved(&self) -> bool {
        self.before.is_solved() && self.after.as_ref().is_some_and(Plan::is_solved)
    }

    /// The lift that did not plan, and which it is (`before the step` / `after the step`).
    pub fn failed(&self) -> Option<(&'static str, &Plan)> {
        match &self.after {
            _ if !self.before.is_solved() => Some(("before the step", &self.before)),
            Some(a) if !a.is_solved() => Some(("after the step", a)),
            _ => None,
        }
    }

    /// `solved`, or the failed lift's status.
    pub fn status(&self) -> &str {
        self.failed().map_or("solved", |(_, p)| p.status.as_str())
    }

    /// The failed lift's detail, naming it.
    pub fn status_detail(&self) -> Option<String> {
        let (which, p) = self.failed()?;
        Some(format!(
            "{which}: {}",
            p.status_detail.as_deref().unwrap_or("did not plan")
        ))
    }

    /// The two lifts' objectives summed [s] (NaN where one did not plan).
    pub fn objective(&self) -> f64 {
        self.before.objective + self.after.as_ref().map_or(f64::NAN, |a| a.objective)
    }

    /// Solver iterations of both lifts [-].
    pub fn iterations(&self) -> usize {
        self.before.iterations + self.after.as_ref().map_or(0, |a| a.iterations)
    }

    /// Wall time of both lifts' planning [s].
    pub fn solve_time_s(&self) -> f64 {
        self.before.solve_time_s + self.after.as_ref().map_or(0.0, |a| a.solve_time_s)
    }

    /// The step in words, for the plan's summary.
    pub fn words(&self) -> String {
        let p = &self.phases;
        format!(
            "the person lifts the box to a standing hold (its centre {:.2} m in front of the \
             ankle, {:.2} m above the floor) by t = {:.2} s, steps {:.2} m forward with both \
             feet until t = {:.2} s, and lifts it on to the destination ({:.2} m in front of \
             the new ankle place)",
            p.hold_centre_m.0,
            p.hold_centre_m.1,
            p.step_at_s,
            p.length_m,
            p.resumes_at_s,
            p.after.destination.distance_m
        )
    }
}

impl StepPlan {
    /// The task as the revised NIOSH lifting equation sees a lift with a step: from the origin,
    /// measured from the feet at t = 0, to the destination, measured from the feet after the
    /// step (the equation's horizontal distances are from the feet at each end).
    pub fn niosh_task(&self) -> Task {
        Task {
            destination: self.phases.after.destination,
            step: None,
            ..self.task.clone()
        }
    }

    /// The low back over the whole lift: both lifts' frames, at their times in the whole lift.
    pub fn back_summary(&self) -> Option<crate::back::BackSummary> {
        let after = self.after.as_ref()?;
        if self.before.frames.is_empty() || after.frames.is_empty() {
            return None;
        }
        let offset = self.phases.resumes_at_s;
        Some(crate::back::BackSummary::of(
            self.before
                .frames
                .iter()
                .map(|f| (f.t_s, f.back))
                .chain(after.frames.iter().map(|f| (offset + f.t_s, f.back))),
        ))
    }

    /// The lift that did not plan, mutably (its diagnosis is completed by a search).
    fn failed_mut(&mut self) -> Option<&mut Plan> {
        if !self.before.is_solved() {
            Some(&mut self.before)
        } else {
            self.after.as_mut().filter(|a| !a.is_solved())
        }
    }
}

/// [`plan_step`], and where a lift does not plan, its diagnosis completed with the smallest
/// change of the whole task (its own variables, the step's length among them) that makes both
/// lifts plan ([`crate::plan::suggest::suggest_changes`]).
pub fn plan_step_with_suggestions(task: &Task, options: &PlanOptions) -> Result<StepPlan> {
    let mut plan = plan_step(task, options)?;
    suggest_step_changes(&mut plan, options);
    Ok(plan)
}

/// Completes the diagnosis of the lift of `plan` that did not plan (if any) with the smallest
/// change of the whole task that makes both lifts plan.
pub fn suggest_step_changes(plan: &mut StepPlan, options: &PlanOptions) {
    let task = plan.task.clone();
    if let Some(d) = plan.failed_mut().and_then(|lift| lift.diagnosis.as_mut()) {
        // A change from the lift's geometry is in that lift's distances, not the task's.
        if d.change.is_some_and(|c| !c.verified) {
            d.change = None;
        }
        crate::plan::suggest::suggest_changes(&task, options, d);
    }
}

/// Plans a task with a `[step]`: the lift before the step, then the lift after it from the
/// posture the first ends in. Bad input is an `Err`; a lift that cannot be made is a plan whose
/// failed lift says why.
pub fn plan_step(task: &Task, options: &PlanOptions) -> Result<StepPlan> {
    task.validate()?;
    let model = crate::plan::limits::task_model(task)?;
    let mut phases = step_phases(task, &model)?;
    let before = plan_task(&phases.before, options)?;
    let after = if before.is_solved() {
        let hold_posture = before
            .task
            .posture
            .as_ref()
            .and_then(|p| p.final_deg.clone());
        if let Some(p) = phases.after.posture.as_mut() {
            p.initial_deg = hold_posture;
        }
        Some(plan_task(&phases.after, options)?)
    } else {
        None
    };
    Ok(StepPlan {
        task: task.clone(),
        phases,
        before,
        after,
    })
}

/// The step plan's `plan.json`: the task, the step and where its two lifts' plans are.
pub fn step_plan_json(plan: &StepPlan) -> Result<Value> {
    let task = serde_json::to_value(&plan.task).map_err(|e| Error::Export(format!("task: {e}")))?;
    let p = &plan.phases;
    let phase = |dir: &str, lift: &Plan, starts: f64, stance: f64| {
        json!({
            "plan": format!("{dir}/plan.json"),
            "starts_at_s": starts,
            "duration_s": lift.task.duration_s,
            "stance_x_m": stance,
            "status": lift.status,
            "objective": finite_or_null(lift.objective),
        })
    };
    let mut phases = vec![phase(PHASE_DIRS[0], &plan.before, 0.0, 0.0)];
    if let Some(a) = &plan.after {
        phases.push(phase(PHASE_DIRS[1], a, p.resumes_at_s, p.length_m));
    }
    Ok(json!({
        "format": STEP_PLAN_FORMAT,
        "units": "SI: m, s; stance_x_m is the ankle's forward move from where it stands at t = 0",
        "task": task,
        "status": plan.status(),
        "status_detail": plan.status_detail(),
        "objective": finite_or_null(plan.objective()),
        "iterations": plan.iterations(),
        "solve_time_s": plan.solve_time_s(),
        "step": {
            "length_m": p.length_m,
            "at_s": p.step_at_s,
            "ends_at_s": p.resumes_at_s,
            "hold_centre_m": [p.hold_centre_m.0, p.hold_centre_m.1],
            "words": plan.words(),
        },
        "phases": phases,
    }))
}

fn finite_or_null(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// Writes a step plan into `dir`: each lift's `plan.json`, `plan.sto` and `plan.csv` in
/// [`PHASE_DIRS`], then the step plan's own `plan.json`; returns the paths written.
pub fn write_step_plan(plan: &StepPlan, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files = write_plan(&plan.before, &dir.join(PHASE_DIRS[0]))?;
    if let Some(a) = &plan.after {
        files.extend(write_plan(a, &dir.join(PHASE_DIRS[1]))?);
    } else {
        // A second lift left by an earlier run is not this plan's.
        let stale = dir.join(PHASE_DIRS[1]);
        if stale.exists() {
            std::fs::remove_dir_all(&stale).map_err(|e| Error::io(&stale, e))?;
        }
    }
    if plan.after.is_some() {
        let path = dir.join("plan.csv");
        write_atomic(&path, step_plan_csv(plan).as_bytes())?;
        files.push(path);
    } else {
        let stale = dir.join("plan.csv");
        if stale.exists() {
            std::fs::remove_file(&stale).map_err(|e| Error::io(&stale, e))?;
        }
    }
    let text = serde_json::to_string_pretty(&step_plan_json(plan)?)
        .map_err(|e| Error::Export(format!("plan.json: {e}")))?;
    let path = dir.join("plan.json");
    write_atomic(&path, text.as_bytes())?;
    files.push(path);
    Ok(files)
}

/// The whole lift's frames in one table: each lift's `plan.csv` rows
/// ([`crate::plan::files::plan_csv`]) at their time in the whole lift (`t_s`), with the lift's
/// folder (`lift`) and the ankle's forward move from where it stood at t = 0 (`stance_x_m`,
/// m); the other `_x_m` columns stay measured from the ankle where it stands then. The step
/// has no rows: it is taken at rest between the two lifts' end and start frames.
pub fn step_plan_csv(plan: &StepPlan) -> String {
    let lifts = std::iter::once((PHASE_DIRS[0], &plan.before, 0.0, 0.0)).chain(
        plan.after.iter().map(|a| {
            (
                PHASE_DIRS[1],
                a,
                plan.phases.resumes_at_s,
                plan.phases.length_m,
            )
        }),
    );
    let mut out = String::new();
    for (k, (dir, lift, starts, stance)) in lifts.enumerate() {
        let csv = crate::plan::files::plan_csv(lift);
        let mut lines = csv.lines();
        let header = lines.next().unwrap_or_default();
        if k == 0 {
            let rest = header.split_once(',').map_or("", |(_, r)| r);
            out.push_str(&format!("t_s,lift,stance_x_m,{rest}\n"));
        }
        for line in lines {
            let Some((t, rest)) = line.split_once(',') else {
                continue;
            };
            let t: f64 = t.parse().unwrap_or(f64::NAN);
            out.push_str(&format!("{:.6},{dir},{stance:.6},{rest}\n", starts + t));
        }
    }
    out
}

/// A step plan's `plan.json` as read back: where its lifts are.
#[derive(Debug, Clone, PartialEq)]
pub struct StepPlanFile {
    /// The file read.
    pub path: PathBuf,
    /// The whole task, with its `[step]`.
    pub task: Task,
    /// Its status (`solved` or the failed lift's).
    pub status: String,
    /// The step's words.
    pub words: String,
    /// Forward move of the feet [m].
    pub length_m: f64,
    /// When the step starts and ends [s].
    pub at_s: (f64, f64),
    /// Each lift's plan file, its start time [s] and its stance's forward move [m].
    pub phases: Vec<(PathBuf, f64, f64)>,
}

/// Reads `path` as a step plan: `Ok(None)` when it is another kind of file (a plan of one lift,
/// read by [`crate::plan::read::read_plan`]); an error when it is a step plan that cannot be
/// read.
pub fn read_step_plan(path: &Path) -> Result<Option<StepPlanFile>> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    let Ok(v) = serde_json::from_str::<Value>(&text) else {
        return Ok(None);
    };
    if v.get("format").and_then(Value::as_str) != Some(STEP_PLAN_FORMAT) {
        return Ok(None);
    }
    let bad = |message: &str| Error::BadFile {
        path: path.to_path_buf(),
        message: format!("{message}; write the step plan again with `liftsim plan`"),
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let num = |v: &Value, k: &str| v.get(k).and_then(Value::as_f64);
    let step = v.get("step").ok_or_else(|| bad("missing field `step`"))?;
    let mut phases = Vec::new();
    for p in v
        .get("phases")
        .and_then(Value::as_array)
        .ok_or_else(|| bad("missing field `phases`"))?
    {
        let file = p
            .get("plan")
            .and_then(Value::as_str)
            .ok_or_else(|| bad("a phase lacks its `plan`"))?;
        phases.push((
            dir.join(file),
            num(p, "starts_at_s").ok_or_else(|| bad("a phase lacks `starts_at_s`"))?,
            num(p, "stance_x_m").ok_or_else(|| bad("a phase lacks `stance_x_m`"))?,
        ));
    }
    let task = serde_json::from_value(v.get("task").cloned().unwrap_or(Value::Null))
        .map_err(|e| bad(&format!("field `task`: {e}")))?;
    Ok(Some(StepPlanFile {
        path: path.to_path_buf(),
        task,
        status: v
            .get("status")
            .and_then(Value::as_str)
            .unwrap_or("unknown")
            .to_string(),
        words: step
            .get("words")
            .and_then(Value::as_str)
            .unwrap_or_default()
            .to_string(),
        length_m: num(step, "length_m").ok_or_else(|| bad("the step lacks `length_m`"))?,
        at_s: (
            num(step, "at_s").ok_or_else(|| bad("the step lacks `at_s`"))?,
            num(step, "ends_at_s").ok_or_else(|| bad("the step lacks `ends_at_s`"))?,
        ),
        phases,
    }))
}
