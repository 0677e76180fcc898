//! The SQP planning strategy: from each starting guess, first a kinematic solve (geometry and
//! derivative bounds only, smooth accelerations) that finds a path around the workstation, then
//! the full problem from there. Guesses are tried in turn until one solves; otherwise the best
//! outcome is kept (solved beats unsolved, then the smaller objective or violation).
//!
//! A task with more frames than [`COARSE_FRAMES`] is planned coarse to fine: the whole strategy
//! on the coarse frames, then ever finer frames, each from the optimum of the coarser (the
//! motion's parameters are the same variables at any frame count, and the optimum moves little
//! with the frames). An iteration's cost grows linearly with the frames; the search's many
//! iterations are made where they are cheap, and the task's own frames see only the last few.

use crate::error::Result;
use crate::plan::problem::{LiftProblem, Phase, ProblemSettings};
use crate::plan::sqp::{solve_sqp, NonlinearProgram, SqpResult, SqpSettings, SqpStatus};

/// Whether `a` is a better outcome than `b`.
pub fn better(a: &SqpResult, b: &SqpResult) -> bool {
    match (a.status == SqpStatus::Solved, b.status == SqpStatus::Solved) {
        (true, true) => a.objective < b.objective,
        (true, false) => true,
        (false, true) => false,
        (false, false) => a.max_constraint() < b.max_constraint(),
    }
}

/// Solves `full` from each guess that `next_guess` makes, in turn, through `kinematic` first,
/// until one solves; guesses are made only as they are needed (each costs posture
/// predictions). Where `full` does not solve from the kinematic path and `without_jerk` (the
/// same lift without the box's jerk in the objective, [`without_jerk`]) is given, that is solved
/// from the path and `full` again from its optimum. Returns the best outcome, the guess it started from and
/// the total number of SQP iterations spent. `next_guess` must make at least one guess.
pub fn solve_two_phase(
    full: &LiftProblem,
    kinematic: &LiftProblem,
    without_jerk: Option<&LiftProblem>,
    next_guess: &mut dyn FnMut() -> Result<Option<Vec<f64>>>,
    settings: &SqpSettings,
) -> Result<(SqpResult, Vec<f64>, usize)> {
    let mut best: Option<(SqpResult, Vec<f64>)> = None;
    let mut iterations = 0;
    while let Some(x0) = next_guess()? {
        let path = solve_sqp(kinematic, &x0, settings)?;
        iterations += path.iterations;
        // A kinematic solve that failed still leaves a better-shaped start than the raw guess
        // when it reduced the geometric violation; otherwise start from the guess itself.
        let start = if path.status == SqpStatus::Solved || path.max_constraint() < 0.0 {
            path.x.clone()
        } else {
            x0.clone()
        };
        let mut r = solve_sqp(full, &start, settings)?;
        iterations += r.iterations;
        if let (false, Some(stepping_stone)) = (r.status == SqpStatus::Solved, without_jerk) {
            // The box's jerk pulls toward paths that carry the box out early; from a path
            // whose balance or clearance that pull breaks, the full solve can end at a local
            // infeasibility (the default task's upright postures did). The lift without the
            // jerk keeps to the feasible side, and the jerk is added from its optimum.
            let stone = solve_sqp(stepping_stone, &start, settings)?;
            iterations += stone.iterations;
            if stone.status == SqpStatus::Solved {
                let again = solve_sqp(full, &stone.x, settings)?;
                iterations += again.iterations;
                if better(&again, &r) {
                    r = again;
                }
            }
        }
        let solved = r.status == SqpStatus::Solved;
        if best.as_ref().is_none_or(|(b, _)| better(&r, b)) {
            best = Some((r, x0));
        }
        if solved {
            break;
        }
    }
    let (r, x0) = best.expect("at least one starting guess");
    Ok((r, x0, iterations))
}

/// The lift of `settings` without the box's jerk in its objective, at `frames`, made by
/// `variant` (as [`solve_coarse_to_fine`]'s): the stepping stone of [`solve_two_phase`].
/// `None` when the objective holds no jerk.
pub fn without_jerk<'a>(
    settings: &ProblemSettings,
    frames: usize,
    variant: &dyn Fn(usize, Phase) -> LiftProblem<'a>,
) -> Option<LiftProblem<'a>> {
    settings
        .has_box_jerk()
        .then(|| variant(frames, Phase::WithoutBoxJerk))
}

/// Frame count [-] of the coarse plan a finer task starts from: the shipped tasks' count, at
/// which the strategy is tuned. A task with at most this many frames is planned directly.
pub const COARSE_FRAMES: usize = 60;

/// Growth [-] of the frame count from one level of the coarse-to-fine ladder to the next.
const LADDER_GROWTH: usize = 4;

/// Iteration cap [-] of each refining solve. From the level below it usually needs a handful,
/// but where the coarser optimum breaks limits between its frames (the default task's box
/// passes the table's edge between frames at 60) the refine moves that motion in many short
/// steps: 51 iterations from 240 to 1,000 frames for the default task. A refine that needs
/// more has likely left that optimum's basin, and the direct search at full resolution (the
/// planner's fallback, far slower at 1,000 frames) takes over.
pub const REFINE_MAX_ITERATIONS: usize = 100;

/// Optimality tolerance [-] (as [`SqpSettings::optimality_tolerance`]) of the levels between
/// the coarsest and the task's own: they only seed the next level, which polishes anyway, so
/// their last, polishing iterations would be spent twice.
const SEED_OPTIMALITY_TOLERANCE: f64 = 1e-4;

/// The frame counts [-] a task of `frames` frames is solved at, coarse to fine:
/// [`COARSE_FRAMES`], growing [`LADDER_GROWTH`]-fold, and `frames` last; a level within a
/// factor of 2 of `frames` is left out. Just `[frames]` for a task of at most
/// [`COARSE_FRAMES`] frames. Each level refines the one below in a few iterations whose cost
/// grows with its frames, so the total stays near that of the last level's few iterations;
/// and a coarse optimum that breaks a limit between its frames fails at a cheap level.
pub fn frame_ladder(frames: usize) -> Vec<usize> {
    if frames <= COARSE_FRAMES {
        return vec![frames];
    }
    let mut ladder = vec![COARSE_FRAMES];
    let mut n = COARSE_FRAMES * LADDER_GROWTH;
    while 2 * n < frames {
        ladder.push(n);
        n *= LADDER_GROWTH;
    }
    ladder.push(frames);
    ladder
}

/// Plans `full` with the two-phase strategy on the levels of [`frame_ladder`]: the whole
/// strategy on the coarsest, then each finer level by one solve from the optimum of the level
/// below (the motion's parameters are the same variables at any frame count).
/// `variant(frames, phase)` makes the same lift at another frame count or phase. Stops at the
/// first level that does not solve; the result is then that level's, evaluated on `full`. For
/// a task of at most [`COARSE_FRAMES`] frames this is [`solve_two_phase`] itself. Returns as
/// [`solve_two_phase`]; the iterations count every solve at every level.
pub fn solve_coarse_to_fine<'a>(
    full: &LiftProblem<'a>,
    variant: &dyn Fn(usize, Phase) -> LiftProblem<'a>,
    next_guess: &mut dyn FnMut() -> Result<Option<Vec<f64>>>,
    settings: &SqpSettings,
) -> Result<(SqpResult, Vec<f64>, usize)> {
    let ladder = frame_ladder(full.times().len());
    let without_jerk = without_jerk(full.settings(), ladder[0], variant);
    if ladder.len() == 1 {
        return solve_two_phase(
            full,
            &variant(ladder[0], Phase::Kinematic),
            without_jerk.as_ref(),
            next_guess,
            settings,
        );
    }
    let (mut r, x0, mut iterations) = solve_two_phase(
        &variant(ladder[0], Phase::Full),
        &variant(ladder[0], Phase::Kinematic),
        without_jerk.as_ref(),
        next_guess,
        settings,
    )?;
    let refine = SqpSettings {
        max_iterations: REFINE_MAX_ITERATIONS.min(settings.max_iterations),
        ..settings.clone()
    };
    let seed = SqpSettings {
        optimality_tolerance: settings.optimality_tolerance.max(SEED_OPTIMALITY_TOLERANCE),
        ..refine.clone()
    };
    let mut on_full = false;
    for (i, &n) in ladder.iter().enumerate().skip(1) {
        if r.status != SqpStatus::Solved {
            break;
        }
        on_full = i + 1 == ladder.len();
        r = if on_full {
            solve_sqp(full, &r.x, &refine)?
        } else {
            solve_sqp(&variant(n, Phase::Full), &r.x, &seed)?
        };
        iterations += r.iterations;
    }
    if !on_full {
        // A level below failed; the planner reports on `full`'s rows, at the point reached.
        let e = full.evaluate(&r.x, false);
        r = SqpResult {
            objective: e.objective,
            multipliers: vec![0.0; e.constraints.len()],
            constraints: e.constraints,
            ..r
        };
    }
    Ok((r, x0, iterations))
}
