//! Planning a task end to end: the options, the workstation's precheck, the search
//! ([`crate::plan::strategy`]: postures, guesses, solve, fallbacks) and the resulting [`Plan`].

use std::time::Instant;

use crate::body::strength_curve::StrengthModel;
use crate::body::{JointId, JOINT_COUNT};
use crate::error::{Error, Result};
use crate::plan::between_frames::BetweenFrames;
use crate::plan::collision::Slab;
use crate::plan::diagnosis::{Cause, Diagnosis};
use crate::plan::dp::{DpResult, DpSettings};
use crate::plan::motion::MONOMIAL_COUNT;
use crate::plan::problem::{FrameValues, ProblemSettings, StrengthFunction, Surface};
use crate::plan::sqp::SqpSettings;
use crate::plan::two_phase::COARSE_FRAMES;
use crate::task::{Station, Task};

impl StrengthFunction for StrengthModel {
    fn strength_with_gradient(
        &self,
        joint: JointId,
        theta: f64,
        omega: f64,
        tau: f64,
    ) -> (f64, f64, f64, f64) {
        StrengthModel::strength_with_gradient(self, joint, theta, omega, tau)
    }
}

/// Which solver plans the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolverKind {
    /// Sequential quadratic programming (default).
    #[default]
    Sqp,
    /// Dynamic programming over candidate postures (Lee 1988; see [`crate::plan::dp`]).
    Dp,
}

impl SolverKind {
    /// Name as written in plans and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Sqp => "sqp",
            SolverKind::Dp => "dp",
        }
    }

    /// Parses a solver name.
    pub fn parse(s: &str) -> Result<SolverKind> {
        match s {
            "sqp" => Ok(SolverKind::Sqp),
            "dp" => Ok(SolverKind::Dp),
            other => Err(Error::out_of_range("--solver", other, "use sqp or dp")),
        }
    }
}

/// Options of a planning run, each default documented.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanOptions {
    /// Solver (default sqp).
    pub solver: SolverKind,
    /// SQP tuning.
    pub sqp: SqpSettings,
    /// DP tuning (used with [`SolverKind::Dp`]).
    pub dp: DpSettings,
    /// Constraint tuning.
    pub problem: ProblemSettings,
    /// Also require zero jerk at T (three free parameters per joint; default false).
    pub jerk_free_end: bool,
    /// Angle-only strength, as in the paper (default false: angle and velocity).
    pub static_strength: bool,
    /// Constant strength: each joint's strength is its peak (see
    /// [`StrengthModel::constant`]); default false. Overrides `static_strength`.
    pub constant_strength: bool,
}

impl PlanOptions {
    /// The strength model's name as plan.json records it: `constant`, `static` (angle only)
    /// or `angle_velocity`.
    pub fn strength_name(&self) -> &'static str {
        if self.constant_strength {
            "constant"
        } else if self.static_strength {
            "static"
        } else {
            "angle_velocity"
        }
    }
}

/// One constraint family's worst value over the motion.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintReport {
    /// Family name, e.g. `strength.knee.extension`.
    pub name: String,
    /// Worst (closest to or furthest past the limit) value [unit].
    pub worst: f64,
    /// The limit [unit].
    pub limit: f64,
    /// Unit of worst and limit.
    pub unit: &'static str,
    /// Upper (`value <= limit`) or lower bound.
    pub upper: bool,
    /// When the worst value occurs [s].
    pub at_t_s: f64,
    /// Whether the limit holds within the solver's tolerance.
    pub satisfied: bool,
}

/// A planned lift.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The task, with predicted postures filled in.
    pub task: Task,
    /// Solver name.
    pub solver: String,
    /// Strength model: `angle_velocity`, `static` or `constant` ([`PlanOptions::strength_name`]).
    pub strength_model: String,
    /// `solved`, `infeasible`, `max_iterations` or `numerical_error`.
    pub status: String,
    /// For a failed plan: what failed (the binding constraint, for `infeasible`).
    pub status_detail: Option<String>,
    /// Objective: integral of the summed squared utilisation ratios plus the weighted
    /// discomfort rate and the weighted squared box jerk [s].
    pub objective: f64,
    /// The objective's share of each joint [s].
    pub objective_per_joint: [f64; JOINT_COUNT],
    /// Solver iterations.
    pub iterations: usize,
    /// Wall time of posture prediction and solve [s].
    pub solve_time_s: f64,
    /// For each joint the 9 coefficients a_0..a_8 of theta(s) = sum a_i s^i, s = t/T [rad].
    pub coefficients: [[f64; MONOMIAL_COUNT]; JOINT_COUNT],
    /// Per-frame values.
    pub frames: Vec<FrameValues>,
    /// Each constraint family with its worst value.
    pub constraints: Vec<ConstraintReport>,
    /// The motion's free parameters [rad] (see [`crate::plan::motion`]); empty for a plan that
    /// failed before its solve.
    pub parameters: Vec<f64>,
    /// The starting guess the returned SQP solve began from, as [`Plan::coefficients`] [rad]:
    /// other solvers can start from the same point. NaN for the DP solver, whose start is a
    /// table of postures, and for a plan that failed before its solve.
    pub start_coefficients: [[f64; MONOMIAL_COUNT]; JOINT_COUNT],
    /// What the planner changed in the task's given postures, in words (empty when nothing).
    pub posture_notes: Vec<String>,
    /// Weight of the discomfort rate in the objective [-] (0: the paper's objective alone).
    pub discomfort_weight: f64,
    /// Weight of the box's squared jerk in the objective [-] (0: the paper's objective alone;
    /// see [`crate::plan::problem::ProblemSettings::box_jerk_weight`]).
    pub box_jerk_weight: f64,
    /// Why the lift did not plan, for a plan that did not solve (see
    /// [`crate::plan::diagnosis`]); `None` for a solved plan.
    pub diagnosis: Option<Diagnosis>,
    /// The limits a solved plan passes between its frames (see
    /// [`crate::plan::between_frames`]); `None` when not checked (a plan that did not solve, of
    /// more than [`crate::plan::between_frames::MAX_CHECKED_FRAMES`] frames, or imported).
    pub between_frames: Option<BetweenFrames>,
}

impl Plan {
    /// Whether the plan solved with every constraint satisfied.
    pub fn is_solved(&self) -> bool {
        self.status == "solved"
    }
}

/// The task's surfaces (the floor, and the origin's and destination's tables or shelves),
/// each with its resting window, as the planner's problem and `liftsim import` evaluate them.
pub(crate) fn surfaces(task: &Task) -> Vec<Surface> {
    let c = &task.container;
    let slab = |st: &Station| Slab {
        x_front_m: st.front_edge_x_m(c),
        x_back_m: st.front_edge_x_m(c) + st.surface_depth_m,
        top_m: st.surface_height_m,
        bottom_m: st.surface_height_m - crate::export::scene::SURFACE_THICKNESS_M,
    };
    let mut out = vec![Surface {
        name: "floor".into(),
        slab: None,
        floor_top_m: crate::export::scene::LowerGround::of_task(task).map_or(0.0, |g| g.top_m),
        rests_at_start: if task.origin.is_floor() {
            Some(true)
        } else if task.destination.is_floor() {
            Some(false)
        } else {
            None
        },
    }];
    if task.origin.has_surface() {
        out.push(Surface {
            name: "origin_surface".into(),
            slab: Some(slab(&task.origin)),
            floor_top_m: 0.0,
            rests_at_start: Some(true),
        });
    }
    if task.destination.has_surface() {
        out.push(Surface {
            name: "destination_surface".into(),
            slab: Some(slab(&task.destination)),
            floor_top_m: 0.0,
            rests_at_start: Some(false),
        });
    }
    out
}

pub(crate) fn failed_plan(
    task: Task,
    options: &PlanOptions,
    diagnosis: Diagnosis,
    started: Instant,
) -> Plan {
    Plan {
        task,
        solver: options.solver.name().into(),
        strength_model: options.strength_name().into(),
        status: "infeasible".into(),
        status_detail: Some(diagnosis.summary.clone()),
        objective: f64::NAN,
        objective_per_joint: [f64::NAN; JOINT_COUNT],
        iterations: 0,
        solve_time_s: started.elapsed().as_secs_f64(),
        coefficients: [[f64::NAN; MONOMIAL_COUNT]; JOINT_COUNT],
        frames: Vec::new(),
        constraints: Vec::new(),
        parameters: Vec::new(),
        start_coefficients: [[f64::NAN; MONOMIAL_COUNT]; JOINT_COUNT],
        posture_notes: Vec::new(),
        discomfort_weight: options.problem.discomfort_weight,
        box_jerk_weight: options.problem.box_jerk_weight,
        diagnosis: Some(diagnosis),
        between_frames: None,
    }
}

/// Plans `task`. Bad input is an `Err`; an impossible task is a plan whose status says so.
pub fn plan_task(task: &Task, options: &PlanOptions) -> Result<Plan> {
    plan_task_with_dp(task, options, &mut None)
}

/// [`plan_task`], also handing back the DP solver's full result (with its linked table) when
/// the solver is [`SolverKind::Dp`].
pub(crate) fn plan_task_with_dp(
    task: &Task,
    options: &PlanOptions,
    dp_out: &mut Option<DpResult>,
) -> Result<Plan> {
    let started = Instant::now();
    task.validate()?;
    if task.step.is_some() {
        return Err(Error::Invalid(
            "the task has a [step]: a lift with a step is planned by `liftsim plan` (two lifts, \
             before and after the step; docs/step.md), not here; remove [step] to plan it as \
             one lift"
                .into(),
        ));
    }
    let model = crate::plan::limits::task_model(task)?;
    if let Some(refusal) = crate::plan::workstation::workstation_problem(&model, task) {
        if refusal.contradiction {
            return Err(Error::Invalid(refusal.words));
        }
        let mut diagnosis = Diagnosis::from_words(Cause::Workstation, refusal.words);
        diagnosis.change = refusal.change;
        return Ok(failed_plan(task.clone(), options, diagnosis, started));
    }
    let plan =
        crate::plan::strategy::plan_with_postures(task, &model, options, dp_out, true, started)?;
    if plan.is_solved() || options.solver != SolverKind::Sqp || task.frames <= COARSE_FRAMES {
        return Ok(plan);
    }
    // Coarse to fine found no plan with either postures: search at the task's own frames, as
    // for a coarse task, so that no outcome is lost (slow for many frames, but only for a lift
    // that fails otherwise; failing both preferences first keeps the slow search from a lift
    // whose upright plan holds only between its coarse frames).
    let mut plan =
        crate::plan::strategy::plan_with_postures(task, &model, options, dp_out, false, started)?;
    plan.solve_time_s = started.elapsed().as_secs_f64();
    Ok(plan)
}
