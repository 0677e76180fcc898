//! The plan a solve makes: its status in words, its frames, constraint report and check
//! between frames, and for a plan that did not solve its diagnosis.

use std::time::Instant;

use crate::body::JOINT_COUNT;
use crate::error::Result;
use crate::plan::between_frames::BetweenFrames;
use crate::plan::diagnosis::diagnose_solve;
use crate::plan::dp::DpResult;
use crate::plan::motion::{Motion, MotionBasis, MONOMIAL_COUNT};
use crate::plan::planner::{Plan, PlanOptions};
use crate::plan::problem::LiftProblem;
use crate::plan::sqp::{SqpResult, SqpStatus};
use crate::plan::strategy::end_postures::Angles;
use crate::task::Task;

/// What a search found, for [`assemble`].
pub(crate) struct Outcome<'r> {
    /// The solve's outcome, on `problem`'s rows.
    pub result: &'r SqpResult,
    /// The guess the SQP began from (`None` for the DP solver).
    pub start: Option<Vec<f64>>,
    /// Every SQP iteration of the search (`None`: the DP's own count).
    pub sqp_iterations: Option<usize>,
    /// The DP solver's run, when it planned.
    pub dp_run: Option<&'r DpResult>,
    /// The check between the frames of a solved plan.
    pub between_frames: Option<BetweenFrames>,
}

/// The plan of `task` (its postures resolved) from `outcome` on `problem`, whose motion runs
/// from `initial` to `final_` [rad] in `basis`; `started` when its planning began.
#[allow(clippy::too_many_arguments)]
pub(crate) fn assemble(
    resolved: Task,
    options: &PlanOptions,
    problem: &LiftProblem,
    basis: MotionBasis,
    (initial, final_): (Angles, Angles),
    outcome: Outcome,
    posture_notes: Vec<String>,
    started: Instant,
) -> Result<Plan> {
    let Outcome {
        result,
        start,
        sqp_iterations,
        dp_run,
        between_frames,
    } = outcome;
    let constraints =
        problem.constraint_report(&result.constraints, options.sqp.feasibility_tolerance);
    let motion = Motion::new(basis, initial, final_, result.x.clone())?;
    let (status, detail, binding) = match &result.status {
        SqpStatus::Solved => ("solved", None, None),
        SqpStatus::Infeasible { constraint, .. } => {
            let family = constraint.split(" at t = ").next().unwrap_or(constraint);
            ("infeasible", None, Some(family.to_string()))
        }
        SqpStatus::MaxIterations => (
            "max_iterations",
            Some(format!("{} iterations", result.iterations)),
            None,
        ),
        SqpStatus::NumericalError(m) => ("numerical_error", Some(m.clone()), None),
    };
    let mut plan = Plan {
        task: resolved,
        solver: options.solver.name().into(),
        strength_model: options.strength_name().into(),
        status: status.into(),
        status_detail: match dp_run {
            Some(r) => Some(match detail {
                Some(d) => format!("{d}; {}", r.summary()),
                None => r.summary(),
            }),
            None => detail,
        },
        objective: result.objective,
        objective_per_joint: problem.objective_per_joint(&result.x),
        // Every SQP iteration of every phase and guess (the DP reports its own count).
        iterations: sqp_iterations.unwrap_or(result.iterations),
        solve_time_s: started.elapsed().as_secs_f64(),
        coefficients: motion.monomial_coefficients(),
        frames: problem.frames(&result.x),
        constraints,
        parameters: result.x.clone(),
        start_coefficients: match start {
            Some(x0) => Motion::new(basis, initial, final_, x0)?.monomial_coefficients(),
            None => [[f64::NAN; MONOMIAL_COUNT]; JOINT_COUNT],
        },
        posture_notes,
        discomfort_weight: options.problem.discomfort_weight,
        box_jerk_weight: options.problem.box_jerk_weight,
        diagnosis: None,
        between_frames,
    };
    if !plan.is_solved() {
        let diagnosis = diagnose_solve(&plan, binding.as_deref());
        if let Some(family) = &binding {
            let words = match diagnosis.limits.first() {
                Some(l) if &l.constraint == family => format!(": {}", l.words),
                _ => String::new(),
            };
            let d = format!("cannot satisfy {family}{words}");
            plan.status_detail = Some(match dp_run {
                Some(r) => format!("{d}; {}", r.summary()),
                None => d,
            });
        }
        plan.diagnosis = Some(diagnosis);
    }
    Ok(plan)
}
