//! The lift's two end postures: each the task's given one (moved to the nearest posture that
//! holds the box where it rests, where it breaks a posture condition) or predicted for its
//! preference, the free style's semi-squat dropped where it cannot reach the box.

use std::collections::BTreeMap;

use crate::body::{JointId, JOINT_COUNT};
use crate::error::Result;
use crate::plan::diagnosis::Cause;
use crate::plan::posture::{describe_failure, fit_given_posture, predict_posture, PostureGoal};
use crate::plan::sqp::SqpStatus;

/// Joint angles [rad], in [`JointId::ALL`] order.
pub(crate) type Angles = [f64; JOINT_COUNT];

/// The `which` ("start" or "end") posture at the `place` ("origin" or "destination") for
/// `goal`: `given_deg` [deg] where the task gives it, fitted where it breaks a condition;
/// otherwise predicted, without the semi-squat where that cannot reach the box. What it
/// changed goes to `notes`, in words. `Err((cause, words))` when no posture reaches the box.
pub(crate) fn end_posture(
    goal: &PostureGoal,
    given_deg: &Option<BTreeMap<String, f64>>,
    which: &str,
    place: &str,
    notes: &mut Vec<String>,
) -> Result<std::result::Result<Angles, (Cause, String)>> {
    let preference = goal.preference;
    if let Some(q) = given(given_deg) {
        let fit = fit_given_posture(goal, &q)?;
        if fit.broken.is_empty() {
            return Ok(Ok(q));
        }
        let what = describe_broken(&fit.broken, preference.balance_margin_m);
        if fit.status != SqpStatus::Solved {
            return Ok(Err((
                posture_cause(&fit.broken[0]),
                format!(
                    "the given {which} posture {what} at the {place}, and no posture within \
                     the range of motion near it does better: give a posture whose hands \
                     reach the box's grip with the body balanced over the feet"
                ),
            )));
        }
        let joint = fit.largest_change.1;
        notes.push(format!(
            "the given {which} posture {what} at the {place}; it was moved to the nearest \
             posture that holds the box there, balanced and clear (largest change: {joint} \
             {:+.1} deg)",
            (fit.q[joint.index()] - q[joint.index()]).to_degrees()
        ));
        return Ok(Ok(fit.q));
    }
    let mut p = predict_posture(goal)?;
    let semi_squat_applies = goal.style == crate::task::Style::Free
        && goal.preference.semi_squat
        && goal.semi_squat().1 > 0.0;
    if p.status != SqpStatus::Solved && semi_squat_applies {
        // The semi-squat is how people choose, not a limit of the body: where it cannot
        // reach the box, the posture is predicted without it, and the plan says so.
        let free = PostureGoal {
            preference: preference.without_semi_squat(),
            ..goal.clone()
        };
        let unstyled = predict_posture(&free)?;
        if unstyled.status == SqpStatus::Solved {
            let (bottom, bound) = goal.semi_squat();
            notes.push(format!(
                "the semi-squat {which} posture that people lifting freely take with the \
                 box's bottom {bottom:.2} m up (postural index at least {bound:.2}) cannot \
                 reach the container at the {place} ({}); the {which} posture was \
                 predicted without it",
                describe_failure(&p.status)
            ));
            p = unstyled;
        }
    }
    Ok(if p.status == SqpStatus::Solved {
        Ok(p.q)
    } else {
        let cause = match &p.status {
            SqpStatus::Infeasible { constraint, .. } => {
                posture_cause(constraint.trim_start_matches("posture: "))
            }
            _ => Cause::Posture,
        };
        Err((
            cause,
            format!(
                "no {which} posture reaches the container at the {place}: {}",
                describe_failure(&p.status)
            ),
        ))
    })
}

/// The cause of a posture constraint family that no posture meets: the grip, the style and
/// the forearm's match are the posture's own; the others are limits the lift shares.
fn posture_cause(family: &str) -> Cause {
    match Cause::of_family(family) {
        Cause::Convergence | Cause::Speed => Cause::Posture,
        c => c,
    }
}

/// What a given posture broke, in words, from its posture constraint families.
fn describe_broken(families: &[String], balance_margin_m: f64) -> String {
    let balance = format!(
        "puts the centre of mass outside the feet (with a {:.0} cm margin)",
        100.0 * balance_margin_m
    );
    let words: Vec<&str> = families
        .iter()
        .map(|f| match f.split('.').next().unwrap_or("") {
            "grip" => "does not hold the box's grip where the box rests",
            "balance" => balance.as_str(),
            "clearance" => "brings the box or the body too near each other or the workstation",
            "range_of_motion" => "is at or past a joint's range of motion (2 degree margin)",
            "strength" => "cannot hold the box at rest within the joints' strength",
            _ => "breaks a posture constraint",
        })
        .collect();
    let mut unique: Vec<&str> = Vec::new();
    for w in words {
        if !unique.contains(&w) {
            unique.push(w);
        }
    }
    unique.join(" and ")
}

pub(crate) fn degrees_map(q: &[f64; JOINT_COUNT]) -> std::collections::BTreeMap<String, f64> {
    JointId::ALL
        .iter()
        .map(|j| (j.name().to_string(), q[j.index()].to_degrees()))
        .collect()
}

fn given(map: &Option<std::collections::BTreeMap<String, f64>>) -> Option<[f64; JOINT_COUNT]> {
    let m = map.as_ref()?;
    Some(std::array::from_fn(|j| {
        m[JointId::ALL[j].name()].to_radians()
    }))
}
