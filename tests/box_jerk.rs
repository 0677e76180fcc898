//! The box's jerk in the lift's objective (`ProblemSettings::box_jerk_weight`): a plan made with
//! it moves the box more smoothly than the plan of the paper's objective, and the default task
//! still plans with the postures it plans without it (the solve that the jerk leads to a local
//! infeasibility is retried through the lift without it).

use std::path::Path;

use liftsim::body::{BodyModel, JOINT_COUNT};
use liftsim::dynamics::{Chain, HeldLoad};
use liftsim::plan::planner::{plan_task, Plan, PlanOptions};
use liftsim::plan::problem::DEFAULT_BOX_JERK_WEIGHT;
use liftsim::task::Task;

/// The integral of the box centre's squared jerk over the plan [m^2/s^5], from its polynomial
/// coefficients on a fine grid (not the planner's frames).
fn integrated_squared_box_jerk(plan: &Plan) -> f64 {
    let model = BodyModel::new(&plan.task.subject).unwrap();
    let load = HeldLoad::level(&model, &plan.task.container);
    let t_end = plan.task.duration_s;
    let steps = 2000;
    let dt = t_end / steps as f64;
    let mut sum = 0.0;
    for k in 0..=steps {
        let s = k as f64 / steps as f64;
        // d^order/dt^order of sum_i a_i s^i, s = t / T.
        let derivative = |order: i32| -> [f64; JOINT_COUNT] {
            std::array::from_fn(|j| {
                plan.coefficients[j]
                    .iter()
                    .enumerate()
                    .skip(order as usize)
                    .map(|(i, a)| {
                        let falling: f64 = (0..order).map(|m| (i as i32 - m) as f64).product();
                        a * falling * s.powi(i as i32 - order)
                    })
                    .sum::<f64>()
                    / t_end.powi(order)
            })
        };
        let chain = Chain::<f64>::new(&model, &derivative(0), &derivative(1), &derivative(2));
        let jerk = chain.container_jerk(&model, &load, &derivative(3));
        let w = if k == 0 || k == steps { 0.5 * dt } else { dt };
        sum += w * (jerk.x * jerk.x + jerk.z * jerk.z);
    }
    sum
}

#[test]
fn the_box_jerk_term_smooths_the_box_path_and_changes_no_posture() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/default.toml");
    let task = Task::from_file(&path).unwrap();
    let smooth = plan_task(&task, &PlanOptions::default()).unwrap();
    assert!(
        smooth.is_solved(),
        "{} {:?}",
        smooth.status,
        smooth.status_detail
    );
    assert_eq!(smooth.box_jerk_weight, DEFAULT_BOX_JERK_WEIGHT);
    // The start keeps the semi-squat people take from the floor. (Whichever end posture falls
    // back, it must be the same with and without the box's jerk term: below.)
    assert!(
        !smooth
            .posture_notes
            .iter()
            .any(|n| n.contains("start posture instead") || n.contains("semi-squat")),
        "the default lift's start fell back: {:?}",
        smooth.posture_notes
    );

    let mut options = PlanOptions::default();
    options.problem.box_jerk_weight = 0.0;
    let plain = plan_task(&task, &options).unwrap();
    assert!(
        plain.is_solved(),
        "{} {:?}",
        plain.status,
        plain.status_detail
    );

    // Which posture changed, not the figures of why.
    let changed = |p: &Plan| -> Vec<String> {
        p.posture_notes
            .iter()
            .map(|n| n.split(" (").next().unwrap_or("").to_string())
            .collect()
    };
    assert_eq!(
        changed(&smooth),
        changed(&plain),
        "the box's jerk changes which postures make the lift"
    );
    let (j_smooth, j_plain) = (
        integrated_squared_box_jerk(&smooth),
        integrated_squared_box_jerk(&plain),
    );
    assert!(
        j_smooth < j_plain,
        "box jerk integral {j_smooth:.1} with the term against {j_plain:.1} m^2/s^5 without"
    );
    // Each plan is optimal for its own objective, so each pays more under the other's. The
    // jerk term is w (j / g)^2 integrated; J here is on a finer grid than the planner's frames.
    let jerk_cost = |j: f64| DEFAULT_BOX_JERK_WEIGHT * j / (9.81 * 9.81);
    let (smooth_without_jerk, plain_with_jerk) = (
        smooth.objective - jerk_cost(j_smooth),
        plain.objective + jerk_cost(j_plain),
    );
    assert!(
        smooth_without_jerk > plain.objective,
        "without its jerk term the smooth plan costs {smooth_without_jerk:.4} s, the plain {:.4} s",
        plain.objective
    );
    assert!(
        smooth.objective < plain_with_jerk,
        "with the jerk term the smooth plan costs {:.4} s, the plain {plain_with_jerk:.4} s",
        smooth.objective
    );
}
