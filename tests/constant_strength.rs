//! `PlanOptions::constant_strength` (`liftsim plan --constant-strength`): every joint's strength
//! is its peak, the exports' effort limit, at every frame, and the plan's objective is the
//! trapezoidal integral of sum_j (tau_j / S_j)^2 recomputed from its frames.

use std::path::Path;

use liftsim::body::{BodyModel, JointId, JOINT_COUNT};
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::task::Task;

#[test]
fn constant_strength_is_the_peak_at_every_frame_and_the_objective_follows_from_the_frames() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/default.toml");
    let task = Task::from_file(&path).unwrap();
    let mut options = PlanOptions {
        constant_strength: true,
        ..PlanOptions::default()
    };
    // The paper's objective alone, as the tools this mode is compared with have it.
    options.problem.discomfort_weight = 0.0;
    options.problem.box_jerk_weight = 0.0;
    let plan = plan_task(&task, &options).unwrap();
    assert!(plan.is_solved(), "{} {:?}", plan.status, plan.status_detail);
    assert_eq!(plan.strength_model, "constant");
    let model = BodyModel::new(&plan.task.subject).unwrap();
    let peak: [f64; JOINT_COUNT] =
        std::array::from_fn(|j| model.joint(JointId::ALL[j]).strength.effort_nm());
    for f in &plan.frames {
        assert_eq!(f.strength, peak, "at t = {} s", f.t_s);
    }
    let n = plan.frames.len();
    let dt = task.duration_s / (n - 1) as f64;
    let mut objective = 0.0;
    for (k, f) in plan.frames.iter().enumerate() {
        let w = if k == 0 || k + 1 == n { 0.5 * dt } else { dt };
        objective += w
            * (0..JOINT_COUNT)
                .map(|j| (f.tau[j] / peak[j]).powi(2))
                .sum::<f64>();
    }
    assert!(
        (objective - plan.objective).abs() <= 1e-9 * plan.objective,
        "recomputed {objective} vs plan {}",
        plan.objective
    );
}
