//! A box at rest where the body is in every posture: on the toes, in the foot, against the
//! shins. The feet do not move, and the shank turns with the ankle alone, so these places are
//! the body's whatever the person does.

use super::geometry::{
    ankle_range, foot_clearing_x, foot_outline, shank_always_meets, shank_clearing_x, Rect,
};
use super::{change, round_up, Place, WorkstationRefusal, TOE_GAP_M};
use crate::body::BodyModel;
use crate::export::mjcf::FOOT_CONTACT_RADIUS_M;
use crate::task::{Station, Task};

/// How far past the shape a suggested near face is put [m]: set down a little off it, not on it.
const SET_DOWN_GAP_M: f64 = 0.005;

/// How the box rests at a station, for the words.
fn resting(st: &Station) -> &'static str {
    if st.held {
        "held"
    } else {
        "resting"
    }
}

/// A box resting on the floor (or held that low) whose near face is behind the toe tip stands
/// on the toes.
pub fn over_the_toes(
    model: &BodyModel,
    task: &Task,
    place: Place,
    st: &Station,
) -> Option<WorkstationRefusal> {
    // The toe's contact sphere rises 2 radii above the floor: a box whose underside is higher
    // passes over it.
    if st.surface_height_m.max(0.0) >= 2.0 * FOOT_CONTACT_RADIUS_M {
        return None;
    }
    let half_width = 0.5 * task.container.width_m;
    let near_face = st.distance_m - half_width;
    let toe = model.foot.toe_x_m;
    if near_face >= toe + TOE_GAP_M {
        return None;
    }
    let at_least = toe + TOE_GAP_M + half_width + SET_DOWN_GAP_M;
    Some(WorkstationRefusal {
        words: format!(
            "the container {} at the {place} stands {:.3} m over the toes (its near face {:.3} m \
             in front of the ankle, the toe tip at {:.3} m), so it cannot be lifted without the \
             feet moving: set {place}.distance_m to at least {at_least:.3} m",
            resting(st),
            toe - near_face,
            near_face,
            toe,
        ),
        change: Some(change(place.distance(), st.distance_m, at_least)),
        contradiction: false,
    })
}

/// A box above the toes' height that still enters the foot (over the instep, or around the
/// ankle): the foot is there whatever the posture.
pub fn in_the_foot(
    model: &BodyModel,
    task: &Task,
    place: Place,
    st: &Station,
) -> Option<WorkstationRefusal> {
    let b = Rect::of_box(&task.container, st);
    if !b.meets(&foot_outline(model)) {
        return None;
    }
    let foot_x = foot_clearing_x(model, b.z0, b.z1)?;
    let at_least = round_up(st.distance_m + (foot_x - b.x0) + SET_DOWN_GAP_M);
    Some(WorkstationRefusal {
        words: format!(
            "the container {} at the {place} enters the foot by {:.3} m (its near face {:.3} m in \
             front of the ankle and its underside {:.3} m above the floor, where the foot reaches \
             {foot_x:.3} m forward), so it cannot be {} there without the feet moving: set \
             {place}.distance_m to at least {at_least:.2} m",
            resting(st),
            foot_x - b.x0,
            b.x0,
            b.z0,
            if st.held { "held" } else { "set" },
        ),
        change: Some(change(place.distance(), st.distance_m, at_least)),
        contradiction: false,
    })
}

/// A box that the shank meets at every ankle angle of the range: no posture keeps the shins
/// out of it.
pub fn on_the_shins(
    model: &BodyModel,
    task: &Task,
    place: Place,
    st: &Station,
) -> Option<WorkstationRefusal> {
    let b = Rect::of_box(&task.container, st);
    if !shank_always_meets(model, task, &[b]) {
        return None;
    }
    let (shank_x, q) = shank_clearing_x(model, task, b.z0, b.z1)?;
    let at_least = round_up(st.distance_m + (shank_x - b.x0) + SET_DOWN_GAP_M);
    let (lo, hi) = ankle_range(model, task);
    Some(WorkstationRefusal {
        words: format!(
            "the container {} at the {place} overlaps the shins at every ankle angle from {:.0} \
             to {:.0} deg (its near face {:.3} m in front of the ankle, {:.3} to {:.3} m above \
             the floor; the shank, leaning its least into it at {:.0} deg, reaches {shank_x:.3} m \
             forward there, {:.3} m into the box), so no posture keeps the legs out of it: set \
             {place}.distance_m to at least {at_least:.2} m",
            resting(st),
            lo.to_degrees(),
            hi.to_degrees(),
            b.x0,
            b.z0,
            b.z1,
            q.to_degrees(),
            shank_x - b.x0,
        ),
        change: Some(change(place.distance(), st.distance_m, at_least)),
        contradiction: false,
    })
}

#[cfg(test)]
mod tests {
    use super::super::workstation_problem;
    use super::*;

    fn task() -> (BodyModel, Task) {
        let t = crate::task::default_task().unwrap();
        (crate::plan::limits::task_model(&t).unwrap(), t)
    }

    #[test]
    fn workstation_a_box_on_the_toes_is_refused_with_the_distance_that_clears_them() {
        let (model, mut t) = task();
        t.origin.distance_m = model.foot.toe_x_m - 0.05 + 0.5 * t.container.width_m;
        let r = workstation_problem(&model, &t).unwrap();
        assert!(r.words.contains("0.050 m over the toes"), "{}", r.words);
        let c = r.change.unwrap();
        assert!(
            r.words.ends_with(&format!("at least {:.3} m", c.to)),
            "{}",
            r.words
        );
        assert_eq!(workstation_problem(&model, &c.apply(&t)), None);
    }

    #[test]
    fn workstation_a_box_held_over_the_instep_is_in_the_foot() {
        let (model, mut t) = task();
        // Held 3 cm up (above the toe spheres, below the ankle), its near face 4 cm in front
        // of the ankle.
        t.destination.held = true;
        t.destination.surface_height_m = 0.03;
        t.destination.distance_m = 0.04 + 0.5 * t.container.width_m;
        let r = in_the_foot(&model, &t, Place::Destination, &t.destination).unwrap();
        assert!(r.words.contains("enters the foot by"), "{}", r.words);
        let fixed = r.change.unwrap().apply(&t);
        assert_eq!(
            in_the_foot(&model, &fixed, Place::Destination, &fixed.destination),
            None
        );
    }

    #[test]
    fn workstation_a_box_held_against_the_shins_is_refused_and_moved_clear() {
        let (_, mut t) = task();
        // The person cannot lean the shank back past 5 deg: a box held low against the shins
        // stays against them.
        t.limits.insert(
            "ankle".into(),
            crate::task::JointLimitOverride {
                min_deg: Some(-5.0),
                ..Default::default()
            },
        );
        let model = crate::plan::limits::task_model(&t).unwrap();
        t.destination.held = true;
        t.destination.surface_height_m = 0.15;
        t.destination.distance_m = 0.02 + 0.5 * t.container.width_m;
        let r = workstation_problem(&model, &t).unwrap();
        assert!(r.words.contains("overlaps the shins"), "{}", r.words);
        let fixed = r.change.unwrap().apply(&t);
        assert_eq!(
            on_the_shins(&model, &fixed, Place::Destination, &fixed.destination),
            None
        );
    }
}
