//! Plans that hold their limits between their frames, not only at them. The planner's problem
//! holds each limit at the frames; the motion, a polynomial, may pass one between two of them
//! (the default task's box came 16 mm from the table's edge, against its 20 mm, between its
//! 60 frames). As semi-infinite programming's exchange methods do (Hettich & Kortanek 1993,
//! SIAM Review 35:380-429), the solved motion is evaluated at
//! [`crate::plan::between_frames::REFINEMENT`] times the frames; where it passes a limit, the
//! samples where a limit binds or is passed join the problem as constraint rows (they add
//! nothing to the objective, which stays the frames' sum), and the problem is solved again
//! from the motion found, until no limit is passed by more than the between-frames
//! tolerances. The objective may move: a motion that
//! breaks a limit between two samples is not the motion the plan claims.

use crate::error::Result;
use crate::plan::between_frames::tolerance;
use crate::plan::problem::{LiftProblem, Phase};
use crate::plan::sqp::{solve_sqp, NonlinearProgram, SqpResult, SqpSettings, SqpStatus};
use crate::plan::two_phase::{better, solve_coarse_to_fine, solve_two_phase, without_jerk};

/// The lift's problem at a frame count [-] and phase, its constraints also held at the given
/// times [s] ([`LiftProblem::with_check_times`]).
pub type Variant<'v, 'a> = &'v dyn Fn(usize, Phase, &[f64]) -> LiftProblem<'a>;

/// The SQP planner's search ([`solve_coarse_to_fine`], or [`solve_two_phase`] at the task's
/// own `frames` without `coarse_to_fine`) with its outcome held between the frames: where the
/// plan passes a limit between them, [`hold_between_frames`]; and where the motion found
/// cannot be held there, the search again from the same guesses (then any further ones) with
/// the limits held from the start at the times found, and that outcome held. `full(times)` is
/// the task's problem, `variant` its other phases and frame counts, `fine` the problem at the
/// samples of the check between frames (`None`: not checked, as for many frames). Returns the
/// outcome (on `full` with the returned times), the guess it started from, every SQP
/// iteration and the times held [s].
pub fn solve_in_continuous_time<'a>(
    full: &dyn Fn(&[f64]) -> LiftProblem<'a>,
    variant: Variant<'_, 'a>,
    frames: usize,
    fine: Option<&LiftProblem>,
    coarse_to_fine: bool,
    next_guess: &mut dyn FnMut() -> Result<Option<Vec<f64>>>,
    settings: &SqpSettings,
) -> Result<(SqpResult, Vec<f64>, usize, Vec<f64>)> {
    let mut made: Vec<Vec<f64>> = Vec::new();
    let search = |times: &[f64],
                  guess: &mut dyn FnMut() -> Result<Option<Vec<f64>>>|
     -> Result<(SqpResult, Vec<f64>, usize)> {
        let problem = full(times);
        let at = |n: usize, phase: Phase| variant(n, phase, times);
        if coarse_to_fine {
            solve_coarse_to_fine(&problem, &at, guess, settings)
        } else {
            let kinematic = at(frames, Phase::Kinematic);
            let stone = without_jerk(problem.settings(), frames, &at);
            solve_two_phase(&problem, &kinematic, stone.as_ref(), guess, settings)
        }
    };
    let mut recorded = || -> Result<Option<Vec<f64>>> {
        let x = next_guess()?;
        if let Some(x) = &x {
            made.push(x.clone());
        }
        Ok(x)
    };
    let (r, x0, mut iterations) = search(&[], &mut recorded)?;
    let Some(fine) = fine.filter(|_| r.status == SqpStatus::Solved) else {
        return Ok((r, x0, iterations, Vec::new()));
    };
    let held = hold_between_frames(full, fine, frames, Vec::new(), r, settings)?;
    iterations += held.iterations;
    if held.result.status == SqpStatus::Solved || held.check_times.is_empty() {
        return Ok((held.result, x0, iterations, held.check_times));
    }
    // The motion found passes limits between frames that it cannot hold from where it is:
    // search again with them held from the start.
    let times = held.check_times.clone();
    let mut replay = made.into_iter();
    let mut again = || -> Result<Option<Vec<f64>>> {
        match replay.next() {
            Some(x) => Ok(Some(x)),
            None => next_guess(),
        }
    };
    let (r2, x02, n2) = search(&times, &mut again)?;
    iterations += n2;
    if r2.status != SqpStatus::Solved {
        let best = if better(&r2, &held.result) {
            (r2, x02)
        } else {
            (held.result, x0)
        };
        return Ok((best.0, best.1, iterations, times));
    }
    let held2 = hold_between_frames(full, fine, frames, times, r2, settings)?;
    iterations += held2.iterations;
    Ok((held2.result, x02, iterations, held2.check_times))
}

/// Rounds [-] of adding times and solving again before the plan is left as it is (its
/// `between_frames` then says what it still passes). The shipped tasks and the study's lifts
/// need at most a few: each round holds the limits where they bind or were passed.
pub const MAX_ROUNDS: usize = 8;

/// The share [-] of a row's between-frames tolerance past which its time joins the problem:
/// -1, a sample within one tolerance short of its limit. Holding only the worst sample of
/// each family between two frames moved the pass to the next sample, round after round: 17
/// of the 1,000-task study's lifts at 30 frames still passed the table's clearance after 8
/// rounds. Holding every nearly binding sample settles the default in 1 round.
pub const HOLD_SHARE: f64 = -1.0;

/// A motion held between its frames.
#[derive(Debug, Clone)]
pub struct HeldMotion {
    /// The last solve's outcome, on the problem with [`HeldMotion::check_times`] (its
    /// constraints in the order of that problem's rows).
    pub result: SqpResult,
    /// The times between the frames at which the limits are held [s], sorted.
    pub check_times: Vec<f64>,
    /// SQP iterations of the rounds' solves [-].
    pub iterations: usize,
    /// Rounds that added times and solved again [-] (0: the motion held everywhere already).
    pub rounds: usize,
}

/// Holds the limits of the solved motion `solved` (a solve of `with_times(&held)`) between its
/// frames, the times `held` [s] already held. `with_times(t)` makes the plan's problem with its
/// constraints also held at the times `t` [s]; `fine` is the same problem at the refined frames
/// the check samples ([`crate::plan::between_frames::checked_frames`]). While a sample passes a
/// limit by more than its tolerance, each round adds every sample (between the plan's frames)
/// at which a limit is past [`HOLD_SHARE`] of its tolerance, and solves from the motion
/// reached. Stops when nothing is
/// passed, when a solve does not solve (that outcome is returned: the lift cannot be made in
/// continuous time from there) or after [`MAX_ROUNDS`].
pub fn hold_between_frames<'a>(
    with_times: &dyn Fn(&[f64]) -> LiftProblem<'a>,
    fine: &LiftProblem,
    frames: usize,
    held: Vec<f64>,
    solved: SqpResult,
    settings: &SqpSettings,
) -> Result<HeldMotion> {
    let mut held = HeldMotion {
        result: solved,
        check_times: held,
        iterations: 0,
        rounds: 0,
    };
    while held.rounds < MAX_ROUNDS && held.result.status == SqpStatus::Solved {
        let samples = samples_to_hold(fine, frames, &held.result.x);
        if !samples.passed {
            break;
        }
        let before = held.check_times.len();
        for t in samples.times {
            if !held.check_times.iter().any(|h| (h - t).abs() < 1e-12) {
                held.check_times.push(t);
            }
        }
        if held.check_times.len() == before {
            break;
        }
        held.check_times.sort_by(f64::total_cmp);
        let problem = with_times(&held.check_times);
        let r = solve_sqp(&problem, &held.result.x, settings)?;
        held.iterations += r.iterations;
        held.rounds += 1;
        held.result = r;
    }
    Ok(held)
}

/// What the samples between a motion's frames ask of it.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplesToHold {
    /// Whether a sample passes a limit by more than its tolerance.
    pub passed: bool,
    /// The samples at which a limit is past [`HOLD_SHARE`] of its tolerance [s], sorted.
    pub times: Vec<f64>,
}

/// The samples of `fine` (not the plan's own `frames`, which are among them) that the motion
/// `x` asks to hold (see [`SamplesToHold`]).
pub fn samples_to_hold(fine: &LiftProblem, frames: usize, x: &[f64]) -> SamplesToHold {
    let values = fine.evaluate(x, false).constraints;
    let samples = fine.times().len();
    let per_interval = (samples - 1) / (frames.max(2) - 1);
    let mut passed = false;
    let mut times: Vec<f64> = Vec::new();
    for (row, &c) in fine.rows().iter().zip(&values) {
        let share = c / tolerance(row);
        // The plan's own frames' rows are the problem's already.
        if share <= HOLD_SHARE || row.frame % per_interval == 0 {
            continue;
        }
        passed |= share > 1.0;
        times.push(row.t_s);
    }
    times.sort_by(f64::total_cmp);
    times.dedup();
    SamplesToHold { passed, times }
}
