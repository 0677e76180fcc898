//! The SQP planning strategy: from each starting guess, first a kinematic solve (geometry and
//! derivative bounds only, smooth accelerations) that finds a path around the workstation, then
//! the full problem from there. Guesses are tried in turn until one solves; otherwise the best
//! outcome is kept (solved beats unsolved, then the smaller objective or violation).

use crate::error::Result;
use crate::plan::problem::LiftProblem;
use crate::plan::sqp::{solve_sqp, SqpResult, SqpSettings, SqpStatus};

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
/// predictions). Returns the best outcome, the guess it started from and the total number of
/// SQP iterations spent. `next_guess` must make at least one guess.
pub fn solve_two_phase(
    full: &LiftProblem,
    kinematic: &LiftProblem,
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
        let r = solve_sqp(full, &start, settings)?;
        iterations += r.iterations;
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
