//! Plans that hold their limits between their frames, not only at them. The planner's problem
//! holds each limit at the frames; the motion, a polynomial, may pass one between two of them
//! (the default task's box came 16 mm from the table's edge, against its 20 mm, between its
//! 60 frames). As semi-infinite programming's exchange methods do (Hettich & Kortanek 1993,
//! SIAM Review 35:380-429), the solved motion is evaluated at
//! [`crate::plan::between_frames::REFINEMENT`] times the frames; where it passes a limit, those
//! times join the problem as constraint rows (they add nothing to the objective, which stays
//! the frames' sum), and the problem is solved again from the motion found, until no limit is
//! passed by more than the between-frames tolerances. The objective may move: a motion that
//! breaks a limit between two samples is not the motion the plan claims.

use crate::error::Result;
use crate::plan::between_frames::tolerance;
use crate::plan::problem::LiftProblem;
use crate::plan::sqp::{solve_sqp, NonlinearProgram, SqpResult, SqpSettings, SqpStatus};

/// Rounds [-] of adding times and solving again before the plan is left as it is (its
/// `between_frames` then says what it still passes). The shipped tasks and the study's lifts
/// need at most a few: each round holds the limit where it was passed, and the motion moves
/// little.
pub const MAX_ROUNDS: usize = 8;

/// The share [-] of a row's between-frames tolerance past which its time joins the problem:
/// below the tolerance, so that the times held leave the neighbouring samples within it.
pub const HOLD_SHARE: f64 = 0.5;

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

/// Holds the limits of the solved motion `solved` (a solve of `with_times(&[])`) between its
/// frames. `with_times(t)` makes the plan's problem with its constraints also held at the
/// times `t` [s]; `fine` is the same problem at the refined frames the check samples
/// ([`crate::plan::between_frames::checked_frames`]). Each round adds, for each constraint
/// family and each interval between the plan's frames, the sample where the family passes its
/// limit most, if by more than [`HOLD_SHARE`] of its tolerance, and solves from the motion
/// reached. Stops when nothing is passed, when a solve does not solve (that outcome is
/// returned: the lift cannot be made in continuous time from there) or after [`MAX_ROUNDS`].
pub fn hold_between_frames<'a>(
    with_times: &dyn Fn(&[f64]) -> LiftProblem<'a>,
    fine: &LiftProblem,
    frames: usize,
    solved: SqpResult,
    settings: &SqpSettings,
) -> Result<HeldMotion> {
    let mut held = HeldMotion {
        result: solved,
        check_times: Vec::new(),
        iterations: 0,
        rounds: 0,
    };
    while held.rounds < MAX_ROUNDS && held.result.status == SqpStatus::Solved {
        let new = passed_times(fine, frames, &held.result.x);
        let new: Vec<f64> = new
            .into_iter()
            .filter(|t| !held.check_times.iter().any(|h| (h - t).abs() < 1e-12))
            .collect();
        if new.is_empty() {
            break;
        }
        held.check_times.extend(new);
        held.check_times.sort_by(f64::total_cmp);
        let problem = with_times(&held.check_times);
        let r = solve_sqp(&problem, &held.result.x, settings)?;
        held.iterations += r.iterations;
        held.rounds += 1;
        held.result = r;
    }
    Ok(held)
}

/// The samples of `fine` at which the motion `x` passes a limit by more than [`HOLD_SHARE`]
/// of its tolerance: for each family and each interval between the `frames` frames, the
/// sample where it passes most [s].
pub fn passed_times(fine: &LiftProblem, frames: usize, x: &[f64]) -> Vec<f64> {
    let values = fine.evaluate(x, false).constraints;
    let samples = fine.times().len();
    let per_interval = (samples - 1) as f64 / (frames.max(2) - 1) as f64;
    // (family, interval) -> (share of tolerance passed, time)
    let mut worst: Vec<((&str, usize), (f64, f64))> = Vec::new();
    for (row, &c) in fine.rows().iter().zip(&values) {
        let share = c / tolerance(row);
        if share <= HOLD_SHARE {
            continue;
        }
        let interval = ((row.frame as f64) / per_interval).floor() as usize;
        let key = (row.family.as_str(), interval);
        match worst.iter_mut().find(|(k, _)| *k == key) {
            Some((_, w)) if share > w.0 => *w = (share, row.t_s),
            Some(_) => {}
            None => worst.push((key, (share, row.t_s))),
        }
    }
    let mut times: Vec<f64> = worst.into_iter().map(|(_, (_, t))| t).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}
