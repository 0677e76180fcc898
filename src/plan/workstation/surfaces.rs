//! The box at rest against the other station's table or shelf: inside it (the task contradicts
//! itself), or under it with no way out that keeps clear of the feet and shins.

use super::geometry::{
    foot_clearing_x, foot_outline, shank_always_meets, shank_clearing_x, Rect, TOUCH_M,
};
use super::{change, reach_m, round_up, Place, WorkstationRefusal};
use crate::body::BodyModel;
use crate::plan::collision::GAP_SMOOTHING_M;
use crate::plan::problem::ProblemSettings;
use crate::task::{Station, Task};

/// How far past the blocking shape a suggested surface edge is put [m].
const MOVE_GAP_M: f64 = 0.005;

/// The least gap the planner keeps between the box and a surface it does not rest on [m]: its
/// clearance less what its smoothed gap may overstate (see
/// [`crate::plan::collision::level_box_slab_gap`]), so that no box the planner lets through is
/// called shut in.
fn surface_clearance_m() -> f64 {
    ProblemSettings::default().clearance_m - 4f64.ln() * GAP_SMOOTHING_M
}

/// The box resting at `st` inside the other station's surface: the task file contradicts
/// itself. The change moves that surface out until its front edge clears the box.
pub fn through_the_other_surface(
    task: &Task,
    place: Place,
    st: &Station,
    other: &Station,
) -> Option<WorkstationRefusal> {
    let c = &task.container;
    let b = Rect::of_box(c, st);
    let s = Rect::of_surface(c, other)?;
    if !b.overlaps(&s) {
        return None;
    }
    let depth = [b.x1 - s.x0, s.x1 - b.x0, b.z1 - s.z0, s.z1 - b.z0]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    let out = b.x1 - s.x0 + ProblemSettings::default().clearance_m;
    let moved = change(
        place.other().distance(),
        other.distance_m,
        round_up(other.distance_m + out),
    );
    Some(WorkstationRefusal {
        words: format!(
            "the container at the {place} ({:.3} to {:.3} m in front of the ankle, {:.3} to {:.3} \
             m above the floor) is {depth:.3} m inside the {} surface ({:.3} to {:.3} m in front \
             of the ankle, its top {:.3} m high): the task contradicts itself; move that surface \
             {:.2} m out ({}.distance_m {:.2} m)",
            b.x0,
            b.x1,
            b.z0,
            b.z1,
            place.other(),
            s.x0,
            s.x1,
            s.z1,
            moved.to - moved.from,
            place.other(),
            moved.to,
        ),
        change: Some(moved),
        contradiction: true,
    })
}

/// The other station's surface above the box at rest at `st`, over it, with no way for the box
/// to come out (or, at the destination, go in) without stepping: round the back edge the body
/// cannot reach ([`back_way_m`]), and toward the person the foot or the shins are in the way
/// ([`FrontWay`]).
pub fn shut_in_under_the_other_surface(
    model: &BodyModel,
    task: &Task,
    place: Place,
    st: &Station,
    other: &Station,
) -> Option<WorkstationRefusal> {
    let c = &task.container;
    let b = Rect::of_box(c, st);
    let s = Rect::of_surface(c, other)?;
    if !b.overlaps_in_x(&s) || s.z0 < b.z1 - TOUCH_M {
        return None;
    }
    let (around, reach) = (back_way_m(model, task, st, &s), reach_m(model));
    if around <= reach {
        return None;
    }
    let front = FrontWay::of(model, task, st, &s);
    if !front.foot && !front.shins {
        return None;
    }
    // Clear of both at the highest height, or the surface's edge past the box at rest.
    let (foot_x, shank_x) = front.clearing_x(model, task);
    let needed = foot_x.max(shank_x);
    let out = (needed + MOVE_GAP_M - front.x0).min(b.x1 - s.x0 + MOVE_GAP_M);
    let moved = change(
        place.other().distance(),
        other.distance_m,
        round_up(other.distance_m + out),
    );
    let (body, short) = match (front.foot, front.shins) {
        (true, true) => ("the foot and the shins", needed),
        (true, false) => ("the foot", foot_x),
        _ => ("the shins", shank_x),
    };
    Some(WorkstationRefusal {
        words: format!(
            "the {} shelf {:.2} m high, whose front edge is {:.2} m in front of the ankles, is \
             above the box at the {place}; the box cannot be {} without stepping: with its far \
             face {:.3} m in front of the edge its near face is {}, {:.3} m short of clearing \
             {body} at any height up to {:.3} m, and round the back edge the body would need \
             {around:.2} m from the ankle to the grip, beyond its reach of {reach:.2} m: move the \
             shelf {:.2} m out ({}.distance_m {:.2} m)",
            place.other(),
            s.z1,
            s.x0,
            match place {
                Place::Origin => "drawn out from under it",
                Place::Destination => "slid in under it",
            },
            front.gap,
            from_the_ankle(front.x0),
            short - front.x0,
            front.highest,
            moved.to - moved.from,
            place.other(),
            moved.to,
        ),
        change: Some(moved),
        contradiction: false,
    })
}

/// The shortest the body can be to hold the box as it rises past the slab `s` beyond its back
/// edge [m]: the way from the ankle to the grip around the slab (the chain's joints, each in
/// the body, cannot pass through it).
fn back_way_m(model: &BodyModel, task: &Task, st: &Station, s: &Rect) -> f64 {
    let c = &task.container;
    let b = Rect::of_box(c, st);
    let (gx, gz) = st.grip_m(c);
    let gap = surface_clearance_m();
    let grip = (s.x1 + gap + (gx - b.x0), s.z1 + gap + (gz - b.z0));
    s.path_around((0.0, model.foot.ankle_height_m), grip)
}

/// The box as it comes out toward the person from under the slab: the moment its far face
/// passes the slab's front edge (less the planner's clearance), it stands at one place in x,
/// below the slab (less the clearance), its underside between its lowest height and `highest`.
/// The foot and the shank at a given ankle angle are convex, so a box that meets one at both
/// heights meets it at every height between.
struct FrontWay {
    /// The box's near face then [m].
    x0: f64,
    /// Its underside's highest height [m].
    highest: f64,
    /// The clearance kept from the slab [m].
    gap: f64,
    /// Whether the foot is in the way at every height, and the shins at every height and
    /// ankle angle.
    foot: bool,
    shins: bool,
}

impl FrontWay {
    fn of(model: &BodyModel, task: &Task, st: &Station, s: &Rect) -> FrontWay {
        let c = &task.container;
        let b = Rect::of_box(c, st);
        let gap = surface_clearance_m();
        let (x0, x1) = (s.x0 - gap - c.width_m, s.x0 - gap);
        let highest = (s.z0 - gap - c.height_m).max(b.z0);
        // Still over its own table, which it cannot pass beneath, the box has not gone below
        // the table's top.
        let lowest = match Rect::of_surface(c, st) {
            Some(own) if (Rect { x0, x1, ..own }).overlaps_in_x(&own) && own.z0 < c.height_m => {
                b.z0
            }
            _ => 0.0,
        };
        let at = |z: f64| Rect {
            x0,
            x1,
            z0: z,
            z1: z + c.height_m,
        };
        let ends = [at(lowest), at(highest)];
        FrontWay {
            x0,
            highest,
            gap,
            foot: ends.iter().all(|e| e.meets(&foot_outline(model))),
            shins: shank_always_meets(model, task, &ends),
        }
    }

    /// The least near-face x [m] that clears the foot, and the shank at one sampled ankle angle,
    /// at the highest height (`-inf` where it does not reach so high).
    fn clearing_x(&self, model: &BodyModel, task: &Task) -> (f64, f64) {
        let h = task.container.height_m;
        let (z0, z1) = (self.highest, self.highest + h);
        (
            foot_clearing_x(model, z0, z1).unwrap_or(f64::NEG_INFINITY),
            shank_clearing_x(model, task, z0, z1).map_or(f64::NEG_INFINITY, |(x, _)| x),
        )
    }
}

/// Where `x` [m] is, in words: in front of or behind the ankle.
fn from_the_ankle(x: f64) -> String {
    if x >= 0.0 {
        format!("{x:.3} m in front of the ankle")
    } else {
        format!("{:.3} m behind the ankle", -x)
    }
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
    fn workstation_a_box_inside_the_other_table_is_a_contradiction() {
        let (model, mut t) = task();
        // The destination table's top 0.20 m high, over the origin box 0.30 m high.
        t.destination.surface_height_m = 0.2;
        t.destination.distance_m = 0.5;
        let r = workstation_problem(&model, &t).unwrap();
        assert!(r.contradiction, "{}", r.words);
        assert!(
            r.words.contains("inside the destination surface"),
            "{}",
            r.words
        );
        let fixed = r.change.unwrap().apply(&t);
        assert!(through_the_other_surface(
            &fixed,
            Place::Origin,
            &fixed.origin,
            &fixed.destination
        )
        .is_none());
    }

    #[test]
    fn workstation_a_low_shelf_over_the_box_shuts_it_in() {
        let (model, mut t) = task();
        // A 0.36 m shelf over the floor box: 2 cm under it, no room to lift the box over the
        // toes, and drawn out its near face is behind the toe tip.
        t.destination.surface_height_m = 0.36;
        t.destination.distance_m = 0.45;
        t.destination.surface_depth_m = 2.0;
        let r =
            shut_in_under_the_other_surface(&model, &t, Place::Origin, &t.origin, &t.destination)
                .expect("shut in");
        assert!(!r.contradiction);
        assert!(r.words.contains("drawn out from under it"), "{}", r.words);
        let fixed = r.change.unwrap().apply(&t);
        assert!(shut_in_under_the_other_surface(
            &model,
            &fixed,
            Place::Origin,
            &fixed.origin,
            &fixed.destination
        )
        .is_none());
    }
}
