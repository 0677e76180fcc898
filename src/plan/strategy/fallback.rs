//! The fallback between posture preferences: people stand upright where they can, and where
//! that cannot make the lift they crouch to keep the load over their feet at the end of the
//! lift that needs it. The plan with the upright postures first; if it fails, the least-effort
//! posture at one end (the end posture, unless the start could not be found), then at the
//! other alone, then both.

use std::time::Instant;

use crate::body::BodyModel;
use crate::error::Result;
use crate::plan::dp::DpResult;
use crate::plan::planner::{Plan, PlanOptions};
use crate::plan::posture::PosturePreference;
use crate::task::Task;

/// Which end posture changes first where the upright postures cannot make the lift: the one
/// that could not be found, where the failure names one; otherwise the end posture. The
/// start's semi-squat is what people are seen to take, and the upright end over a far table
/// is what balance most often breaks. Choosing by the time of the broken limit (the start for
/// one in the first half) let a search that ended at an infeasible lift-off turn the default's
/// start into a crouch 0.50 m out (knee 108 deg) where the origins 1 cm either side kept the
/// semi-squat and changed the end; on the 1,000-task study both rules plan and pass the same
/// lifts.
fn first_to_change(plan: &Plan) -> EndOfLift {
    match &plan.diagnosis {
        Some(d) if d.posture == Some("start") => EndOfLift::Start,
        _ => EndOfLift::End,
    }
}

/// The start or the end of a lift.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EndOfLift {
    Start,
    End,
}

impl EndOfLift {
    fn other(self) -> EndOfLift {
        match self {
            EndOfLift::Start => EndOfLift::End,
            EndOfLift::End => EndOfLift::Start,
        }
    }
    fn name(self) -> &'static str {
        match self {
            EndOfLift::Start => "start",
            EndOfLift::End => "end",
        }
    }
}

/// What each end posture of a lift prefers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EndPreferences {
    /// The start posture's preference.
    pub start: PosturePreference,
    /// The end posture's preference.
    pub end: PosturePreference,
}

impl EndPreferences {
    pub(crate) const COMFORT: EndPreferences = EndPreferences {
        start: PosturePreference::COMFORT,
        end: PosturePreference::COMFORT,
    };
    const EFFORT: EndPreferences = EndPreferences {
        start: PosturePreference::EFFORT,
        end: PosturePreference::EFFORT,
    };
    /// The upright postures with one of them the least effort's.
    fn effort_at(which: EndOfLift) -> EndPreferences {
        match which {
            EndOfLift::Start => EndPreferences {
                start: PosturePreference::EFFORT,
                end: PosturePreference::COMFORT,
            },
            EndOfLift::End => EndPreferences {
                start: PosturePreference::COMFORT,
                end: PosturePreference::EFFORT,
            },
        }
    }
    /// The via postures of the starting guesses lie on the way to the destination: they
    /// prefer what the end posture prefers.
    pub(crate) fn via(self) -> PosturePreference {
        self.end
    }
}

/// Plans a validated task and its model with the preferred postures; if they cannot make the
/// lift, with the least-effort posture in place of one of them ([`first_to_change`], then the
/// other; the unchanged one kept, so that a far table does not turn the start into a crouch);
/// and only if that fails too, with both least-effort postures. `coarse_to_fine` as for
/// [`super::plan_with_preference`].
pub(crate) fn plan_with_postures(
    task: &Task,
    model: &BodyModel,
    options: &PlanOptions,
    dp_out: &mut Option<DpResult>,
    coarse_to_fine: bool,
    started: Instant,
) -> Result<Plan> {
    let preferred = super::plan_with_preference(
        task,
        model,
        options,
        dp_out,
        EndPreferences::COMFORT,
        coarse_to_fine,
    )?;
    let given = task.posture.as_ref();
    let predicts = given.is_none_or(|p| p.initial_deg.is_none() || p.final_deg.is_none());
    // A given posture that the upright preference moved (its balance margin is the wider one)
    // may stand unmoved within the least-effort margin.
    let moved_given = !preferred.posture_notes.is_empty();
    if preferred.is_solved() || !(predicts || moved_given) {
        return Ok(preferred);
    }
    let why = preferred
        .status_detail
        .clone()
        .unwrap_or_else(|| preferred.status.clone());
    // People stand upright where they can; where that cannot make the lift, they crouch to
    // keep the load over their feet at the end of the lift that needs it.
    let which = first_to_change(&preferred);
    let other = which.other();
    // A failure may belong to either end: the other posture is tried alone too before both
    // change.
    let attempts = [
        (EndPreferences::effort_at(which), Some(which)),
        (EndPreferences::effort_at(other), Some(other)),
        (EndPreferences::EFFORT, None),
    ];
    for (preferences, changed) in attempts {
        let mut dp_effort = None;
        let mut plan = super::plan_with_preference(
            task,
            model,
            options,
            &mut dp_effort,
            preferences,
            coarse_to_fine,
        )?;
        if !plan.is_solved() {
            continue;
        }
        plan.posture_notes.push(match changed {
            Some(w) => format!(
                "the upright {} posture people prefer could not make this lift ({why}); it was planned with the least-effort {} posture instead, the {} posture kept",
                w.name(),
                w.name(),
                w.other().name()
            ),
            None => format!(
                "the upright postures people prefer could not make this lift ({why}), nor with only the {} posture changed; it was planned with the least-effort postures at both ends instead",
                which.name()
            ),
        });
        plan.solve_time_s = started.elapsed().as_secs_f64();
        *dp_out = dp_effort;
        return Ok(plan);
    }
    let mut plan = preferred;
    plan.solve_time_s = started.elapsed().as_secs_f64();
    Ok(plan)
}
