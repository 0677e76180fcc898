//! Predicted postures move continuously with the task (issue 26): the default lift's origin
//! swept in 1 cm steps, out from the toes and up from the floor, plans at every step, and its
//! start posture changes by at most [`MAX_STEP_DEG`] per step at every joint.
//!
//! The default's upright end posture cannot always hold the 15 kg box at the far table (its
//! centre of pressure passes the toes as the box is set down): the fallback to the least-effort
//! posture then changes that end posture alone and says so. Before, it changed both, and the start flipped
//! between a stoop (knee 22 deg) and a deep squat (knee 93 deg) from one centimetre to the next;
//! and while the planner chose the posture to change by the time of the broken limit, the start
//! fell back to a crouch 0.50 m out (knee 108 deg) between two semi-squats. Out to 0.60 m.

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
    assert_continuous((35..=60).map(|cm| (cm as f64 / 100.0, 0.0)));
}

#[test]
fn start_posture_moves_continuously_with_the_origin_height() {
    assert_continuous((0..=20).map(|cm| (0.38, cm as f64 / 100.0)));
}

#[test]
fn a_fallback_changes_only_the_posture_that_failed_and_says_so() {
    // Near the default's origin the upright end posture holds at one origin and, 1 cm further,
    // tips the person forward as the box is set down (the centre of pressure passes the toes):
    // the plan there changes that end posture alone, says why, and keeps the start posture of
    // its neighbour.
    let plans: Vec<(f64, Plan)> = (35..=40)
        .map(|cm| (cm as f64 / 100.0, plan_at(cm as f64 / 100.0, 0.0).1))
        .collect();
    let fell_back = |p: &Plan| p.posture_notes.iter().any(|n| n.contains("least-effort"));
    let (fallback, upright) = plans
        .windows(2)
        .find_map(|w| match (fell_back(&w[0].1), fell_back(&w[1].1)) {
            (true, false) => Some((&w[0], &w[1])),
            (false, true) => Some((&w[1], &w[0])),
            _ => None,
        })
        .unwrap_or_else(|| {
            panic!(
                "no neighbouring origins 0.35 to 0.40 m out where one plan falls back and the other \
                 not: {:?}",
                plans
                    .iter()
                    .map(|(d, p)| (*d, fell_back(p)))
                    .collect::<Vec<_>>()
            )
        });
    let (d, plan) = fallback;
    assert!(plan.is_solved(), "{d} m: {:?}", plan.status_detail);
    let note = plan
        .posture_notes
        .iter()
        .find(|n| n.contains("least-effort"))
        .unwrap();
    assert!(
        note.contains("the upright end posture")
            && note.contains("least-effort end posture")
            && note.contains("the start posture kept"),
        "{d} m: {note}"
    );
    assert!(
        note.contains("centre of pressure") && note.contains(" m "),
        "the note says why, in physical units: {note}"
    );
    assert!(
        upright.1.posture_notes.is_empty(),
        "{:?}",
        upright.1.posture_notes
    );
    let (a, b) = (start_deg(plan), start_deg(&upright.1));
    for j in 0..5 {
        assert!((a[j] - b[j]).abs() < MAX_STEP_DEG, "{a:?} against {b:?}");
    }
}
