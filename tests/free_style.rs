//! The free style's start posture from the floor is the semi-squat people choose (issue 26):
//! the postural index of Burgess-Limerick & Abernethy at least 1/2 for a box on the floor,
//! no bound from the standing knee's height up, linear between; a preference that gives way,
//! with a note in degrees, where the body cannot take it.

use liftsim::body::{BodyModel, JointId};
use liftsim::dynamics::ChainState;
use liftsim::plan::planner::{plan_task, Plan, PlanOptions};
use liftsim::plan::posture::{postural_index, semi_squat_bound, FREE_FLOOR_MIN_POSTURAL_INDEX};
use liftsim::task::{default_task, JointLimitOverride, Style, Task};

fn start_q(plan: &Plan) -> [f64; 5] {
    plan.frames[0].q
}

fn knee_height_m(model: &BodyModel) -> f64 {
    ChainState::at_rest(model, &[0.0; 5]).joint_m[JointId::Knee.index()].y
}

#[test]
fn the_bound_is_a_half_on_the_floor_and_none_from_the_knee_up() {
    let task = default_task().unwrap();
    let model = BodyModel::new(&task.subject).unwrap();
    let knee = knee_height_m(&model);
    assert!((0.4..0.6).contains(&knee), "standing knee {knee} m");
    assert_eq!(semi_squat_bound(&model, 0.0), FREE_FLOOR_MIN_POSTURAL_INDEX);
    assert!((semi_squat_bound(&model, 0.5 * knee) - 0.25).abs() < 1e-12);
    assert_eq!(semi_squat_bound(&model, knee), 0.0);
    assert_eq!(semi_squat_bound(&model, knee + 0.3), 0.0);
}

#[test]
fn a_free_lift_from_the_floor_starts_in_a_semi_squat_and_a_stoop_style_still_stoops() {
    let task = default_task().unwrap();
    assert_eq!(task.posture.clone().unwrap_or_default().style, Style::Free);
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail);
    let q = start_q(&plan);
    let index = postural_index(&q);
    // The bound binds: effort and discomfort alone take a stoop (knee about 22 deg) here.
    assert!(
        (index - FREE_FLOOR_MIN_POSTURAL_INDEX).abs() < 0.01,
        "postural index {index}"
    );
    // The knee of people semi-squatting over a box on the floor: 50 to 70 deg.
    let knee = q[JointId::Knee.index()].to_degrees();
    assert!((50.0..70.0).contains(&knee), "knee {knee} deg");

    let mut stoop = task.clone();
    stoop.posture = Some(liftsim::task::Posture {
        style: Style::Stoop,
        ..Default::default()
    });
    let plan = plan_task(&stoop, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail);
    assert!(postural_index(&start_q(&plan)) <= 1.0 / 3.0 + 1e-6);
}

#[test]
fn a_box_at_knee_height_is_reached_without_the_semi_squat() {
    let mut task = default_task().unwrap();
    let model = BodyModel::new(&task.subject).unwrap();
    task.origin.surface_height_m = knee_height_m(&model) - 0.15;
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail);
    // 15 cm below the knee the bound is 0.5 x 0.15 / knee height, about 0.15; the posture takes
    // what it prefers above it.
    let bound = semi_squat_bound(&model, task.origin.surface_height_m);
    let index = postural_index(&start_q(&plan));
    assert!(
        bound < 0.2 && index >= bound - 1e-6,
        "{index} against {bound}"
    );
}

fn with_knee_max(mut task: Task, max_deg: f64) -> Task {
    task.limits.insert(
        "knee".into(),
        JointLimitOverride {
            max_deg: Some(max_deg),
            ..Default::default()
        },
    );
    task
}

#[test]
fn where_the_knee_cannot_take_the_semi_squat_the_plan_says_so_in_degrees() {
    // The default's semi-squat bends the knee about 67 deg, its stoop 22: with the knee's range
    // cut to 40 deg (a stiff knee) no semi-squat reaches the box on the floor, a stoop does.
    let mut task = with_knee_max(default_task().unwrap(), 40.0);
    // In 1.4 s, where the default's upright end posture can be reached (not in its 1.2 s).
    task.duration_s = 1.4;
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail);
    let note = plan
        .posture_notes
        .iter()
        .find(|n| n.contains("semi-squat start posture"))
        .unwrap_or_else(|| panic!("no note on the semi-squat: {:?}", plan.posture_notes));
    assert!(
        note.contains("postural index at least 0.50")
            && note.contains("knee flexion")
            && note.contains(" deg")
            && note.contains("the start posture was predicted without it"),
        "{note}"
    );
    assert!(start_q(&plan)[JointId::Knee.index()].to_degrees() <= 40.0 + 1e-6);
}
