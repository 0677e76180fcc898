//! The planner's pieces on the default subject: exact gradients of the lifting problem against
//! finite differences, predicted postures that meet their goals, and an impossible task that
//! ends as a status naming what binds, not a crash.

use liftsim::body::strength_curve::StrengthModel;
use liftsim::body::{BodyModel, JointId};
use liftsim::dynamics::{ChainState, HeldLoad};
use liftsim::plan::limits::joint_limits;
use liftsim::plan::motion::MotionBasis;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::posture::{predict_posture, PostureGoal, GRIP_TOLERANCE_M};
use liftsim::plan::problem::{LiftProblem, ProblemSettings, Surface};
use liftsim::plan::sqp::{NonlinearProgram, SqpStatus};
use liftsim::task::{Style, Task};

fn task() -> Task {
    liftsim::app::demo::default_task().unwrap()
}

#[test]
fn lifting_problem_gradients_agree_with_finite_differences() {
    let task = task();
    let model = BodyModel::new(&task.subject).unwrap();
    let strength = StrengthModel::new(&task.subject).unwrap();
    let limits = joint_limits(&model, Some(&task)).unwrap();
    let load = HeldLoad::level(&model, &task.container);
    let basis = MotionBasis::new(task.duration_s, false).unwrap();
    let initial = [0.3, 1.2, 1.6, 1.4, 0.3];
    let final_ = [0.1, 0.2, 0.2, 0.6, 0.9];
    let surfaces = vec![Surface {
        name: "floor".into(),
        slab: None,
        rests_at_start: Some(true),
    }];
    let p = LiftProblem::new(
        &model,
        load,
        task.container,
        basis,
        12,
        initial,
        final_,
        limits,
        &strength,
        surfaces,
        ProblemSettings::default(),
    );
    let x: Vec<f64> = (0..basis.param_count())
        .map(|i| 0.1 * ((i as f64) * 1.7).sin())
        .collect();
    let e = p.evaluate(&x, true);
    let h = 1e-6;
    for i in 0..x.len() {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[i] += h;
        xm[i] -= h;
        let (ep, em) = (p.evaluate(&xp, false), p.evaluate(&xm, false));
        let g = (ep.objective - em.objective) / (2.0 * h);
        assert!(
            (g - e.objective_gradient[i]).abs() <= 1e-5 * (1.0 + g.abs()),
            "objective, parameter {i}: fd {g} exact {}",
            e.objective_gradient[i]
        );
        for r in 0..e.constraints.len() {
            let gc = (ep.constraints[r] - em.constraints[r]) / (2.0 * h);
            let exact = e.jacobian_row(r)[i];
            assert!(
                (gc - exact).abs() <= 1e-5 * (1.0 + gc.abs()),
                "{}, parameter {i}: fd {gc} exact {exact}",
                p.constraint_name(r)
            );
        }
    }
}

#[test]
fn predicted_start_posture_grips_the_box_on_the_floor_and_balances() {
    let task = task();
    let model = BodyModel::new(&task.subject).unwrap();
    let strength = StrengthModel::new(&task.subject).unwrap();
    let limits = joint_limits(&model, Some(&task)).unwrap();
    let load = HeldLoad::level(&model, &task.container);
    // A squat keeps the trunk upright, so from the floor it cannot reach a box in front of the
    // knees (the sagittal model has no room between them): it is tried from a low shelf.
    let mut shelf = task.origin;
    shelf.surface_height_m = 0.35;
    for (style, station) in [
        (Style::Free, task.origin),
        (Style::Stoop, task.origin),
        (Style::Squat, shelf),
    ] {
        let target = station.container_centre_m(&task.container);
        let goal = PostureGoal {
            model: &model,
            load,
            container: task.container,
            container_centre_m: target,
            limits,
            strength: &strength,
            style,
            forearm_angle_rad: None,
            slabs: Vec::new(),
        };
        let p = predict_posture(&goal).unwrap();
        assert_eq!(p.status, SqpStatus::Solved, "{style:?}");
        let st = ChainState::at_rest(&model, &p.q);
        let grip = st.grip(&model);
        assert!(
            (grip.x - target.0).abs() <= GRIP_TOLERANCE_M + 1e-6
                && grip.y >= target.1 - 1e-6
                && grip.y <= target.1 + 2.0 * GRIP_TOLERANCE_M + 1e-6,
            "{style:?}: grip {grip:?} target {target:?}"
        );
        let com = st.centre_of_mass(&model, Some(&load));
        assert!(
            com.x > model.foot.heel_x_m && com.x < model.foot.toe_x_m,
            "{style:?}: COM x {}",
            com.x
        );
        for j in JointId::ALL {
            assert!(
                limits[j.index()].min_rad <= p.q[j.index()]
                    && p.q[j.index()] <= limits[j.index()].max_rad
            );
        }
        let knee = p.q[JointId::Knee.index()].to_degrees();
        match style {
            Style::Squat => assert!(knee >= 59.9, "squat knee {knee}"),
            Style::Stoop => assert!(knee <= 20.1, "stoop knee {knee}"),
            Style::Free => {}
        }
    }
}

#[test]
fn a_container_too_heavy_to_lift_ends_infeasible_naming_the_binding_constraint() {
    let mut task = task();
    task.container.mass_kg = 95.0;
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    assert_eq!(plan.status, "infeasible", "{:?}", plan.status_detail);
    let detail = plan.status_detail.clone().unwrap();
    // With 95 kg in the hands no posture keeps the centre of mass over the feet within the
    // range of motion, or the joints are too weak: the detail names the constraint.
    assert!(
        ["strength", "balance", "range_of_motion"]
            .iter()
            .any(|n| detail.contains(n)),
        "{detail}"
    );
    assert!(!plan.is_solved());
}

#[test]
fn the_kinematic_phase_reaches_the_least_squares_optimum_when_no_constraint_binds() {
    // With every constraint slack, the kinematic phase minimises the trapezoidal sum of
    // w_k (qdd_j(t_k) / a_j)^2, a quadratic in each joint's parameters whose minimiser solves
    // the normal equations: a known optimum to check the SQP, the problem and the basis against.
    use liftsim::plan::problem::{LiftProblem, Phase, ProblemSettings};
    use nalgebra::{Matrix4, Vector4};
    let task = task();
    let model = BodyModel::new(&task.subject).unwrap();
    let strength = StrengthModel::new(&task.subject).unwrap();
    let limits = joint_limits(&model, Some(&task)).unwrap();
    let load = HeldLoad::level(&model, &task.container);
    let basis = MotionBasis::new(task.duration_s, false).unwrap();
    let deg = |v: [f64; 5]| v.map(f64::to_radians);
    let initial = deg([0.0, 5.0, 5.0, 60.0, 70.0]);
    let final_ = deg([5.0, 15.0, 20.0, 85.0, 40.0]);
    let frames = 30;
    let settings = ProblemSettings {
        phase: Phase::Kinematic,
        ..ProblemSettings::default()
    };
    let p = LiftProblem::new(
        &model,
        load,
        task.container,
        basis,
        frames,
        initial,
        final_,
        limits,
        &strength,
        Vec::new(),
        settings,
    );
    let r = liftsim::plan::sqp::solve_sqp(&p, &vec![0.0; basis.param_count()], &Default::default())
        .unwrap();
    assert_eq!(r.status, SqpStatus::Solved);
    assert!(
        r.max_constraint() < -1e-3,
        "a constraint binds ({}), the optimum is not the unconstrained one",
        r.max_constraint()
    );

    let times = p.times().to_vec();
    let dt = task.duration_s / (frames - 1) as f64;
    let mut expected = 0.0;
    for j in 0..5 {
        let a = limits[j].acceleration_rad_s2;
        let (mut h, mut g) = (Matrix4::<f64>::zeros(), Vector4::<f64>::zeros());
        let mut terms = Vec::new();
        for (k, &t) in times.iter().enumerate() {
            let w = if k == 0 || k + 1 == frames {
                0.5 * dt
            } else {
                dt
            };
            let bv = basis.basis_at(t);
            let phi = Vector4::new(bv.phi[2][0], bv.phi[2][1], bv.phi[2][2], bv.phi[2][3]) / a;
            let b = (final_[j] - initial[j]) * bv.blend[2] / a;
            h += w * phi * phi.transpose();
            g += w * b * phi;
            terms.push((w, phi, b));
        }
        let x = h.lu().solve(&(-g)).unwrap();
        for k in 0..4 {
            let got = r.x[basis.param_index(j, k)];
            assert!(
                (got - x[k]).abs() < 1e-5 * (1.0 + x[k].abs()),
                "joint {j} parameter {k}: sqp {got} optimum {}",
                x[k]
            );
        }
        expected += terms
            .iter()
            .map(|(w, phi, b)| w * (b + phi.dot(&x)).powi(2))
            .sum::<f64>();
    }
    assert!(
        (r.objective - expected).abs() < 1e-8 * expected.max(1e-12),
        "objective {} vs {expected}",
        r.objective
    );
}
