//! Step 3b of the search: a solved motion whose box sinks back toward the surface it rests on.
//!
//! A predicted posture holds the box up to a centimetre above its surface at the start and the
//! end (the hands' tolerance on the grip), and in the lift-off and set-down windows the box
//! may touch that surface. A solved motion may then take the box back down onto the surface
//! it has just left: in a 1,000-task study one lowered it 8 mm again 55 ms after lift-off, to
//! 1.6 mm over the floor, and in MuJoCo the box met the floor with 263 N and the heel lifted.
//! Where that happens, the motion is solved again from where it is with the box held no lower
//! than its start (end) height less a millimetre in the windows
//! ([`ProblemSettings::hold_resting_height`]), and held between the frames again. Only such
//! motions are touched: the search itself keeps the looser windows, since holding the height
//! from the start sent 6 of the study's 861 solved lifts to other, infeasible basins.
//!
//! [`ProblemSettings::hold_resting_height`]: crate::plan::problem::ProblemSettings::hold_resting_height

use crate::error::Result;
use crate::plan::continuous_time::hold_between_frames;
use crate::plan::problem::LiftProblem;
use crate::plan::sqp::{solve_sqp, NonlinearProgram, SqpResult, SqpSettings, SqpStatus};

/// The motion `solved` (on the task's problem with the times `held` [s], without the held
/// resting height) held at its resting height: `None` where it keeps that height already, did
/// not solve, or cannot be held there (the motion found is then kept as it is); otherwise the
/// outcome on `strict(times)` with its times between the frames [s] and its SQP iterations.
/// `fine_strict()` makes the strict problem at the samples of the check between frames
/// (`None`: not checked); it is built only for a motion solved again.
pub(crate) fn hold_resting_height<'a>(
    strict: &dyn Fn(&[f64]) -> LiftProblem<'a>,
    fine_strict: &dyn Fn() -> Option<LiftProblem<'a>>,
    frames: usize,
    solved: &SqpResult,
    held: &[f64],
    settings: &SqpSettings,
) -> Result<Option<(SqpResult, Vec<f64>, usize)>> {
    if solved.status != SqpStatus::Solved {
        return Ok(None);
    }
    let problem = strict(held);
    let at = problem.evaluate(&solved.x, false);
    if at
        .constraints
        .iter()
        .all(|c| *c <= settings.feasibility_tolerance)
    {
        return Ok(None);
    }
    let r = solve_sqp(&problem, &solved.x, settings)?;
    if r.status != SqpStatus::Solved {
        return Ok(None);
    }
    let mut iterations = r.iterations;
    let (r, times) = match fine_strict() {
        Some(fine) => {
            let h = hold_between_frames(strict, &fine, frames, held.to_vec(), r, settings)?;
            iterations += h.iterations;
            (h.result, h.check_times)
        }
        None => (r, held.to_vec()),
    };
    Ok((r.status == SqpStatus::Solved).then_some((r, times, iterations)))
}
