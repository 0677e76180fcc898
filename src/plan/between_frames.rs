//! The limits a plan passes between its frames. The planner's problem holds every limit at the
//! frames; a motion may pass one between two of them (before the planner held them there, the
//! default task's box came 16 mm from the table's edge, against its 20 mm, between its 60
//! frames). The plan's motion, a polynomial, is evaluated at [`REFINEMENT`] times the frames;
//! the SQP planner holds every limit it passes there ([`crate::plan::continuous_time`]), and
//! what any plan still passes by more than the tolerances is reported, so that a user knows.

use crate::plan::diagnosis::broken_limit;
use crate::plan::planner::{ConstraintReport, Plan};
use crate::plan::problem::{FrameValues, LiftProblem, RowInfo};
use crate::plan::sqp::NonlinearProgram;

/// Frames between two of the plan's [-]: the check samples the motion this many times as
/// finely (the plan's own frames among the samples).
pub const REFINEMENT: usize = 8;

/// Plans of more frames than this [-] are not checked between them: their frames are at most
/// 1/249 of the lift apart (6.4 ms in 1.6 s), where 2 of 100 of the 1,000-task study's lifts
/// passed a limit between frames, by 1.3 mm (30 frames: all 97 solved, by 10.5 mm); and the
/// check's cost, which grows with the frames, would reach a tenth of a second at 1,000.
pub const MAX_CHECKED_FRAMES: usize = 250;

/// A length [m] a plan may pass a limit by between frames without it being reported: below
/// the model's accuracy (its segments' lengths are tabulated to the millimetre).
pub const LENGTH_TOLERANCE_M: f64 = 0.0005;

/// The share [-] of a limit's scale (strength, range of motion, the rate bounds) a plan may
/// pass it by between frames without it being reported.
pub const SHARE_TOLERANCE: f64 = 0.005;

/// The frame count [-] a plan of `frames` frames is checked at: [`REFINEMENT`] samples per
/// interval of its own. `None` above [`MAX_CHECKED_FRAMES`].
pub fn checked_frames(frames: usize) -> Option<usize> {
    (frames <= MAX_CHECKED_FRAMES).then(|| REFINEMENT * (frames.max(2) - 1) + 1)
}

/// What a check between a plan's frames found.
#[derive(Debug, Clone, PartialEq)]
pub struct BetweenFrames {
    /// Frames the motion was evaluated at [-] (see [`checked_frames`]).
    pub frames: usize,
    /// Each family whose limit the motion passes by more than the tolerances, with its worst
    /// value and when [unit of the family; s]; empty when every limit holds.
    pub passed: Vec<ConstraintReport>,
    /// The times between the frames at which the planner held the limits because its motion
    /// had passed one there [s], sorted ([`crate::plan::continuous_time`]); empty when the
    /// frames' limits held everywhere from the start.
    pub held_at_s: Vec<f64>,
}

/// The limits of `fine` (the plan's problem at [`checked_frames`]) that the motion of
/// parameters `x` passes by more than [`LENGTH_TOLERANCE_M`] (lengths) or
/// [`SHARE_TOLERANCE`] of their scale (everything else).
pub fn check_between_frames(fine: &LiftProblem, x: &[f64]) -> BetweenFrames {
    // Not `LiftProblem::constraint_report`: its worst is the extreme value over all of a
    // family's rows, whose limits differ (the box may touch the table in the set-down window,
    // not 20 mm from it elsewhere); the worst here is among the rows that pass their limit.
    let values = fine.evaluate(x, false).constraints;
    let mut passed: Vec<ConstraintReport> = Vec::new();
    for (row, &c) in fine.rows().iter().zip(&values) {
        if c <= tolerance(row) {
            continue;
        }
        let worst = row.value(c);
        match passed.iter_mut().find(|r| r.name == row.family) {
            Some(r) => {
                let worse = if row.upper {
                    worst > r.worst
                } else {
                    worst < r.worst
                };
                if worse {
                    (r.worst, r.limit, r.at_t_s) = (worst, row.limit, row.t_s);
                }
            }
            None => passed.push(ConstraintReport {
                name: row.family.clone(),
                worst,
                limit: row.limit,
                unit: row.unit,
                upper: row.upper,
                at_t_s: row.t_s,
                satisfied: false,
            }),
        }
    }
    BetweenFrames {
        frames: fine.times().len(),
        passed,
        held_at_s: Vec::new(),
    }
}

/// The scaled value [-] above which `row` counts as passed.
pub(crate) fn tolerance(row: &RowInfo) -> f64 {
    if row.unit == "m" {
        LENGTH_TOLERANCE_M / row.scale
    } else {
        SHARE_TOLERANCE
    }
}

/// One sentence for a user: which limits the plan passes between its frames, by how much, and
/// what to do, the torques of a strength limit from the nearest of the plan's `frames`; or,
/// where it passes none but the planner held limits between its frames, when. `None` when
/// every limit held between the frames from the start.
pub fn describe(
    check: &BetweenFrames,
    plan_frames: usize,
    frames: &[FrameValues],
) -> Option<String> {
    if check.passed.is_empty() {
        let held = &check.held_at_s;
        let (first, last) = (held.first()?, held.last()?);
        let when = if held.len() == 1 {
            format!("at t = {first:.2} s")
        } else {
            format!("at {} times from t = {first:.2} to {last:.2} s", held.len())
        };
        return Some(format!(
            "the plan holds every limit between its frames too (checked at {} frames): where \
             its motion came within a tolerance of one between two frames, the planner held the \
             limits there as well, {when}",
            check.frames
        ));
    }
    let each: Vec<String> = check
        .passed
        .iter()
        .map(|r| broken_limit(r, frames).words)
        .collect();
    let n = check.passed.len();
    Some(format!(
        "between its frames (checked at {} frames) the plan passes {n} limit{}: {}; plan with \
         frames = {} or more to hold {} there too",
        check.frames,
        if n == 1 { "" } else { "s" },
        each.join("; "),
        REFINEMENT * plan_frames,
        if n == 1 { "it" } else { "them" },
    ))
}

/// [`describe`] for `plan`'s own check; `None` when it was not checked or every limit holds.
pub fn plan_words(plan: &Plan) -> Option<String> {
    describe(
        plan.between_frames.as_ref()?,
        plan.task.frames,
        &plan.frames,
    )
}
