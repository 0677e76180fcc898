//! Predicted postures move continuously with the task (issue 26): the default lift's origin
//! swept in 1 cm steps, out from the toes and up from the floor, plans at every step, and its
//! start posture changes by at most [`MAX_STEP_DEG`] per step at every joint.
//!
//! The default's upright end posture cannot always be reached in its 1.2 s (the elbow's jerk
//! passes its bound as the box is set down): the fallback to the least-effort posture then
//! changes that end posture alone and says so. Before, it changed both, and the start flipped
//! between a stoop (knee 22 deg) and a deep squat (knee 93 deg) from one centimetre to the next.

use liftsim::app::demo::default_task;
use liftsim::plan::planner::{plan_task, Plan, PlanOptions};
use liftsim::task::Task;

/// Largest change of a start angle between neighbouring origins 1 cm apart [deg].
const MAX_STEP_DEG: f64 = 3.0;

fn plan_at(distance_m: f64, height_m: f64) -> (Task, Plan) {
    let mut task = default_task().unwrap();
    task.origin.distance_m = distance_m;
    task.origin.surface_height_m = height_m;
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    (task, plan)
}

fn start_deg(plan: &Plan) -> [f64; 5] {
    std::array::from_fn(|j| plan.frames[0].q[j].to_degrees())
}

/// Plans each origin in turn and returns the largest start-angle change between neighbours
/// [deg], with where it happened.
fn largest_step(origins: &[(f64, f64)]) -> (f64, String) {
    let mut previous: Option<[f64; 5]> = None;
    let mut worst = (0.0, String::new());
    for &(d, h) in origins {
        let (_, plan) = plan_at(d, h);
        assert!(
            plan.is_solved(),
            "origin {d:.2} m out, {h:.2} m up: {} ({:?})",
            plan.status,
            plan.status_detail
        );
        let q = start_deg(&plan);
        if let Some(p) = previous {
            for j in 0..5 {
                let step = (q[j] - p[j]).abs();
                if step > worst.0 {
                    worst = (
                        step,
                        format!("joint {j} at {d:.2} m out, {h:.2} m up: {p:?} -> {q:?}"),
                    );
                }
            }
        }
        previous = Some(q);
    }
    worst
}

/// Asserts that no start angle changes by more than [`MAX_STEP_DEG`] between neighbours.
fn assert_continuous(origins: impl Iterator<Item = (f64, f64)>) {
    let (step, at) = largest_step(&origins.collect::<Vec<_>>());
    assert!(
        step <= MAX_STEP_DEG,
        "start angle jumps {step:.1} deg: {at}"
    );
}

#[test]
fn start_posture_moves_continuously_with_the_origin_distance() {
    assert_continuous((35..=47).map(|cm| (cm as f64 / 100.0, 0.0)));
}

#[test]
fn start_posture_moves_continuously_with_the_origin_height() {
    assert_continuous((0..=20).map(|cm| (0.38, cm as f64 / 100.0)));
}

#[test]
fn a_fallback_changes_only_the_posture_that_failed_and_says_so() {
    // In the default's 1.2 s, no lift from the semi-squat start reaches the upright end posture
    // within the elbow's jerk bound (the end's elbow moves too fast too late); in 1.4 s one does.
    let (_, plan) = plan_at(0.37, 0.0);
    assert!(plan.is_solved(), "{:?}", plan.status_detail);
    let note = plan
        .posture_notes
        .iter()
        .find(|n| n.contains("least-effort"))
        .unwrap_or_else(|| panic!("no fallback note: {:?}", plan.posture_notes));
    assert!(
        note.contains("the upright end posture")
            && note.contains("least-effort end posture")
            && note.contains("the start posture kept"),
        "{note}"
    );
    assert!(
        note.contains("deg/s^3") && note.contains("over its bound"),
        "the note says why, in physical units: {note}"
    );
    // The start is the one of the same lift given the time, whose plan needs no fallback.
    let mut slower = default_task().unwrap();
    slower.origin.distance_m = 0.37;
    slower.duration_s = 1.4;
    let upright = plan_task(&slower, &PlanOptions::default()).unwrap();
    assert!(upright.is_solved(), "{:?}", upright.status_detail);
    assert!(
        upright.posture_notes.is_empty(),
        "{:?}",
        upright.posture_notes
    );
    let (a, b) = (start_deg(&plan), start_deg(&upright));
    for j in 0..5 {
        assert!((a[j] - b[j]).abs() < 1e-6, "{a:?} against {b:?}");
    }
}
