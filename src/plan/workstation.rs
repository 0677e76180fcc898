//! Checks of a workstation's geometry before any planning: a box resting where the person's
//! feet or shins are, a grip beyond the body's reach, a shelf over the box that leaves it no way
//! out, or a box through a surface. Each refusal is certain (no posture of a person standing
//! still works it) and costs microseconds, so a batch spends nothing on them.
//!
//! Certain means: the shapes tested are ones the body occupies whatever its posture (the foot,
//! fixed on the floor; the shank, which turns with the ankle alone, at every angle of its range),
//! or bounds no posture can pass (the chain laid straight).

mod body;
mod geometry;
mod surfaces;

use crate::body::BodyModel;
use crate::plan::task_change::{TaskChange, TaskVariable};
use crate::task::{Station, Task};

/// Least gap the planner keeps between a resting box and the toe tip [m]: a box set down any
/// nearer is set on the toes.
pub const TOE_GAP_M: f64 = 0.001;

/// How far inside the body's straight-line reach a suggested grip is put [m]: a chain laid
/// exactly straight holds nothing.
pub const REACH_MARGIN_M: f64 = 0.02;

/// Why a workstation cannot work for a person standing still.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkstationRefusal {
    /// What blocks the lift, in words, with the sizes in metres (what, where, by how much, what
    /// change removes it).
    pub words: String,
    /// The change of one task variable that removes this problem (computed from geometry;
    /// `verified: false`), when one exists.
    pub change: Option<TaskChange>,
    /// True when the task file contradicts itself (the box resting inside a surface it does not
    /// rest on): the planner turns that into a bad-input error (exit 2) instead of an
    /// infeasible plan (exit 1).
    pub contradiction: bool,
}

/// The first thing that makes the task's workstation unworkable for a person standing still,
/// `None` when nothing is found. Contradictions of the task file come first.
pub fn workstation_problem(model: &BodyModel, task: &Task) -> Option<WorkstationRefusal> {
    let stations = [
        (Place::Origin, &task.origin, &task.destination),
        (Place::Destination, &task.destination, &task.origin),
    ];
    for (place, st, other) in stations {
        if let Some(r) = surfaces::through_the_other_surface(task, place, st, other) {
            return Some(r);
        }
    }
    for (place, st, _) in stations {
        let found = body::over_the_toes(model, task, place, st)
            .or_else(|| body::in_the_foot(model, task, place, st))
            .or_else(|| body::on_the_shins(model, task, place, st))
            .or_else(|| out_of_reach(model, task, place, st));
        if found.is_some() {
            return found;
        }
    }
    for (place, st, other) in stations {
        if let Some(r) = surfaces::shut_in_under_the_other_surface(model, task, place, st, other) {
            return Some(r);
        }
    }
    None
}

/// The farthest the grip can be from the ankle joint: the chain from the ankle to the grip laid
/// straight [m].
pub fn reach_m(model: &BodyModel) -> f64 {
    // Each joint's centre in its parent's frame: knee in the shank, hip in the thigh, shoulder
    // in the trunk, elbow in the upper arm; then the grip in the forearm.
    let links: f64 = crate::body::JointId::ALL[1..]
        .iter()
        .map(|&j| model.joint(j).origin_in_parent_m.norm())
        .sum();
    links + model.grip_in_forearm_m.norm()
}

/// A grip farther from the ankle joint than the chain laid straight: no posture holds it. The
/// change brings it [`REACH_MARGIN_M`] inside the reach, by the distance or else the height,
/// whichever moves less.
fn out_of_reach(
    model: &BodyModel,
    task: &Task,
    place: Place,
    st: &Station,
) -> Option<WorkstationRefusal> {
    let reach = reach_m(model);
    let (gx, gz) = st.grip_m(&task.container);
    let dz = gz - model.foot.ankle_height_m;
    let d = gx.hypot(dz);
    if d <= reach {
        return None;
    }
    let within = reach - REACH_MARGIN_M;
    let along = |across: f64| (within * within - across * across).sqrt();
    // Nearer, but not so near that the box's near face passes the ankle (a task file may not
    // put it there).
    let by_distance = (dz.abs() < within)
        .then(|| round_down(st.distance_m - (gx - along(dz))))
        .filter(|&d| d > 0.5 * task.container.width_m)
        .map(|d| change(place.distance(), st.distance_m, d));
    let by_height = (gx.abs() < within)
        .then(|| round_down(st.surface_height_m - (dz - along(gx))))
        .filter(|&h| h >= 0.0)
        .map(|h| change(place.height(), st.surface_height_m, h));
    let best = [by_distance, by_height]
        .into_iter()
        .flatten()
        .min_by(|a, b| a.size(task).total_cmp(&b.size(task)));
    let fix = best.map_or(
        "no single change of its place brings it within reach".to_string(),
        |c| format!("set {} to at most {:.2} m", c.variable.key(), c.to),
    );
    Some(WorkstationRefusal {
        words: format!(
            "the hands' grip on the container at the {place} is {d:.2} m from the ankle, {:.2} m \
             beyond the subject's reach of {reach:.2} m (the body and arm laid straight), so no \
             posture holds it: {fix}",
            d - reach
        ),
        change: best,
        contradiction: false,
    })
}

/// Which station.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place {
    Origin,
    Destination,
}

impl Place {
    fn distance(self) -> TaskVariable {
        match self {
            Place::Origin => TaskVariable::OriginDistance,
            Place::Destination => TaskVariable::DestinationDistance,
        }
    }

    fn other(self) -> Place {
        match self {
            Place::Origin => Place::Destination,
            Place::Destination => Place::Origin,
        }
    }

    fn height(self) -> TaskVariable {
        match self {
            Place::Origin => TaskVariable::OriginHeight,
            Place::Destination => TaskVariable::DestinationHeight,
        }
    }
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Place::Origin => "origin",
            Place::Destination => "destination",
        })
    }
}

/// An unverified change of `variable` from `from` to `to`.
fn change(variable: TaskVariable, from: f64, to: f64) -> TaskChange {
    TaskChange {
        variable,
        from,
        to,
        verified: false,
    }
}

/// `v` rounded up to the centimetre a user sets a place to [m] (a hair below a whole
/// centimetre stays on it).
fn round_up(v: f64) -> f64 {
    (v * 100.0 - 1e-6).ceil() / 100.0
}

/// `v` rounded down to the centimetre [m].
fn round_down(v: f64) -> f64 {
    (v * 100.0 + 1e-6).floor() / 100.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task() -> Task {
        crate::task::default_task().unwrap()
    }

    #[test]
    fn workstation_the_default_task_is_not_refused() {
        let t = task();
        let model = crate::plan::limits::task_model(&t).unwrap();
        assert_eq!(workstation_problem(&model, &t), None);
    }

    #[test]
    fn workstation_reach_is_the_chain_laid_straight() {
        let model = crate::plan::limits::task_model(&task()).unwrap();
        let r = reach_m(&model);
        let s = model.subject.stature_m;
        assert!(r > 0.7 * s && r < 1.2 * s, "{r} for {s}");
    }

    #[test]
    fn workstation_a_grip_out_of_reach_is_brought_within_it_by_the_smaller_move() {
        let mut t = task();
        let model = crate::plan::limits::task_model(&t).unwrap();
        t.destination.distance_m = 2.5;
        let r = workstation_problem(&model, &t).expect("out of reach");
        assert!(
            r.words.contains("beyond the subject's reach"),
            "{}",
            r.words
        );
        assert!(!r.contradiction);
        let c = r.change.unwrap();
        assert_eq!(c.variable, TaskVariable::DestinationDistance);
        assert!(
            r.words.ends_with(&format!("at most {:.2} m", c.to)),
            "{}",
            r.words
        );
        let fixed = c.apply(&t);
        let (gx, gz) = fixed.destination.grip_m(&fixed.container);
        let d = gx.hypot(gz - model.foot.ankle_height_m);
        assert!(d <= reach_m(&model) - REACH_MARGIN_M, "{d}");
        assert_eq!(workstation_problem(&model, &fixed), None);
    }

    #[test]
    fn workstation_rounding_stays_on_whole_centimetres() {
        assert_eq!(round_up(0.97), 0.97);
        assert_eq!(round_up(0.9701), 0.98);
        assert_eq!(round_down(0.97), 0.97);
        assert_eq!(round_down(0.9799), 0.97);
    }
}
