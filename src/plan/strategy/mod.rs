//! The planner's search for one lift, step by step as docs/planner.md describes it:
//! 1. the two end postures, given or predicted for their preference ([`end_postures`]);
//! 2. the problem, and the starting guesses through via postures ([`guesses`]);
//! 3. the search: the DP solver's over postures, or the SQP's from each guess in turn,
//!    geometry first, coarse to fine for many frames, with its limits held between the frames
//!    ([`crate::plan::continuous_time`], [`crate::plan::two_phase`]);
//!    a solved motion whose box sinks back onto the surface it rests on is held at its
//!    resting height ([`resting`]);
//! 4. the plan, and its diagnosis where it did not solve ([`assemble`]);
//! 5. where the upright postures cannot make the lift, the least-effort posture in place of
//!    the one the failure implicates ([`fallback`]).

pub(crate) mod assemble;
pub(crate) mod end_postures;
pub(crate) mod fallback;
pub(crate) mod guesses;
pub(crate) mod resting;

use std::time::Instant;

use crate::body::strength_curve::StrengthModel;
use crate::body::BodyModel;
use crate::dynamics::HeldLoad;
use crate::error::Result;
use crate::plan::between_frames::{check_between_frames, checked_frames, BetweenFrames};
use crate::plan::continuous_time::solve_in_continuous_time;
use crate::plan::diagnosis::Diagnosis;
use crate::plan::dp::{solve_dp, DpResult};
use crate::plan::initial_guess::via_paths;
use crate::plan::limits::joint_limits;
use crate::plan::motion::MotionBasis;
use crate::plan::planner::{failed_plan, surfaces, Plan, PlanOptions, SolverKind};
use crate::plan::posture::PostureGoal;
use crate::plan::problem::{LiftProblem, Phase, ProblemSettings};
use crate::plan::sqp::SqpStatus;
use crate::task::Task;
use assemble::{assemble, Outcome};
use end_postures::{degrees_map, end_posture};
use fallback::EndPreferences;
use guesses::Guesses;

pub(crate) use fallback::plan_with_postures;

/// Plans a validated task and its `model` with the given posture `preferences`. With
/// `coarse_to_fine`, the SQP solver plans a task of many frames coarse to fine
/// ([`crate::plan::two_phase::solve_coarse_to_fine`]); otherwise at its own frames only.
/// `dp_out` receives the DP solver's full result when it planned.
pub(crate) fn plan_with_preference(
    task: &Task,
    model: &BodyModel,
    options: &PlanOptions,
    dp_out: &mut Option<DpResult>,
    preferences: EndPreferences,
    coarse_to_fine: bool,
) -> Result<Plan> {
    let started = Instant::now();
    let strength = StrengthModel::new(&task.subject)?
        .with_static_only(options.static_strength)
        .with_constant(options.constant_strength);
    let limits = joint_limits(model, Some(task))?;
    let basis = MotionBasis::new(task.duration_s, options.jerk_free_end)?;
    // The hands keep the box level, as people do between a floor and a table.
    let load = HeldLoad::level(model, &task.container);
    let posture = task.posture.clone().unwrap_or_default();
    let mut resolved = task.clone();
    // The plan records the grip it was made with, whatever the defaults become.
    resolved.container = task.container.with_explicit_grip();
    let goal_at = |container_centre_m: (f64, f64), style, preference| PostureGoal {
        model,
        load,
        container: task.container,
        container_centre_m,
        limits,
        strength: &strength,
        style,
        forearm_angle_rad: None,
        slabs: surfaces(task).into_iter().filter_map(|s| s.slab).collect(),
        anchor: None,
        preference,
        within_strength: false,
    };
    let mut posture_notes: Vec<String> = Vec::new();

    // 1. Each end posture: given, or predicted with the hands at the container resting
    // there (the end posture also within the joints' strength).
    let initial = match end_posture(
        &goal_at(
            task.origin.container_centre_m(&task.container),
            posture.style,
            preferences.start,
        ),
        &posture.initial_deg,
        "start",
        "origin",
        &mut posture_notes,
    )? {
        Ok(q) => q,
        Err((cause, detail)) => {
            return Ok(failed_plan(
                resolved,
                options,
                Diagnosis::of_posture(cause, detail, "start"),
                started,
            ))
        }
    };
    let final_ = match end_posture(
        &PostureGoal {
            within_strength: true,
            ..goal_at(
                task.destination.container_centre_m(&task.container),
                crate::task::Style::Free,
                preferences.end,
            )
        },
        &posture.final_deg,
        "end",
        "destination",
        &mut posture_notes,
    )? {
        Ok(q) => q,
        Err((cause, detail)) => {
            return Ok(failed_plan(
                resolved,
                options,
                Diagnosis::of_posture(cause, detail, "end"),
                started,
            ))
        }
    };
    resolved.posture = Some(crate::task::Posture {
        initial_deg: Some(degrees_map(&initial)),
        final_deg: Some(degrees_map(&final_)),
        style: posture.style,
    });

    // 2. The problem at any frame count and settings (the task's back limit joins them
    // all), and the starting guesses.
    let problem_with = |frames: usize, settings: ProblemSettings| {
        LiftProblem::new(
            model,
            load,
            task.container,
            basis,
            frames,
            initial,
            final_,
            limits,
            &strength,
            surfaces(task),
            ProblemSettings {
                back_compression_n: task.back_compression_limit_n(),
                ..settings
            },
        )
    };
    let problem = problem_with(task.frames, options.problem.clone());
    let mut guesses = Guesses::new(
        via_paths(task, options.problem.clearance_m),
        |centre| {
            goal_at(
                centre,
                crate::task::Style::Free,
                preferences.via().without_semi_squat(),
            )
        },
        basis,
        initial,
        final_,
    );

    // 3. The search. The DP solver replaces the SQP's: it starts from every guess, and its
    // plan stays on its grid of postures, as the paper's method has it (checked between the
    // frames, not held there).
    let fine = checked_frames(task.frames).map(|n| problem_with(n, options.problem.clone()));
    let dp_run = match options.solver {
        SolverKind::Sqp => None,
        SolverKind::Dp => {
            let (mut starts, mut key_frames) = (Vec::new(), Vec::new());
            while let Some((x, via)) = guesses.next_guess()? {
                starts.push(x);
                if !via.is_empty() {
                    key_frames.push(via);
                }
            }
            Some(solve_dp(&problem, &starts, &key_frames, &options.dp)?)
        }
    };
    // The problem with the box held at its resting height in the windows (3b), at any frames.
    let resting = ProblemSettings {
        hold_resting_height: true,
        ..options.problem.clone()
    };
    let strict_with = |frames: usize| problem_with(frames, resting.clone());
    let (result, start, sqp_iterations, check_times, strict) = match &dp_run {
        Some(dp) => (dp.to_sqp_result(), None, None, Vec::new(), false),
        None => {
            let variant = |frames: usize, phase: Phase, times: &[f64]| {
                problem_with(
                    frames,
                    ProblemSettings {
                        phase,
                        ..options.problem.clone()
                    },
                )
                .with_check_times(times)
            };
            let full = |times: &[f64]| {
                problem_with(task.frames, options.problem.clone()).with_check_times(times)
            };
            let mut guess = || Ok(guesses.next_guess()?.map(|(x, _)| x));
            let (r, x0, total, times) = solve_in_continuous_time(
                &full,
                &variant,
                task.frames,
                fine.as_ref(),
                coarse_to_fine,
                &mut guess,
                &options.sqp,
            )?;
            let strict = |times: &[f64]| strict_with(task.frames).with_check_times(times);
            let fine_strict = || checked_frames(task.frames).map(strict_with);
            match resting::hold_resting_height(
                &strict,
                &fine_strict,
                task.frames,
                &r,
                &times,
                &options.sqp,
            )? {
                Some((r2, times2, n2)) => (r2, Some(x0), Some(total + n2), times2, true),
                None => (r, Some(x0), Some(total), times, false),
            }
        }
    };
    let (problem, fine) = if strict {
        (
            strict_with(task.frames),
            checked_frames(task.frames).map(strict_with),
        )
    } else {
        (problem, fine)
    };
    let problem = if check_times.is_empty() {
        problem
    } else {
        problem.with_check_times(&check_times)
    };
    let between_frames = fine
        .filter(|_| result.status == SqpStatus::Solved)
        .map(|fine| BetweenFrames {
            held_at_s: check_times,
            ..check_between_frames(&fine, &result.x)
        });

    // 4. The plan.
    let plan = assemble(
        resolved,
        options,
        &problem,
        basis,
        (initial, final_),
        Outcome {
            result: &result,
            start,
            sqp_iterations,
            dp_run: dp_run.as_ref(),
            between_frames,
        },
        posture_notes,
        started,
    )?;
    *dp_out = dp_run;
    Ok(plan)
}
