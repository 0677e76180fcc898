//! Unit tests of [`super`] (dp).

use super::*;
use crate::plan::planner::{plan_task_with_dp, PlanOptions, SolverKind};
use crate::task::Task;

const T12: &str = r#"name = "floor to table, 12 kg"
duration_s = 1.2
[subject]
stature_m = 1.755
mass_kg = 78.0
sex = "male"
[container]
length_m = 0.61
width_m = 0.30
height_m = 0.30
mass_kg = 12.0
[origin]
surface_height_m = 0.0
distance_m = 0.36
[destination]
surface_height_m = 0.76
distance_m = 0.72
"#;

fn task() -> Task {
    let path = std::env::temp_dir().join(format!("liftsim_dp_t12_{}.toml", std::process::id()));
    std::fs::write(&path, T12).unwrap();
    let t = Task::from_file(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    t
}

fn plan(options: &PlanOptions) -> (crate::plan::planner::Plan, DpResult) {
    let mut out = None;
    let plan = plan_task_with_dp(&task(), options, &mut out).unwrap();
    (plan, out.expect("the dp solver ran"))
}

fn dp_options(settings: DpSettings) -> PlanOptions {
    PlanOptions {
        solver: SolverKind::Dp,
        dp: settings,
        ..PlanOptions::default()
    }
}

/// A small, fast configuration for the structural tests.
fn small() -> DpSettings {
    DpSettings {
        stages: 9,
        candidates: 5,
        iterations: 6,
        polish_iterations: 0,
        ..DpSettings::default()
    }
}

#[test]
fn solver_kind_parses_dp() {
    assert_eq!(SolverKind::parse("dp").unwrap(), SolverKind::Dp);
    assert_eq!(SolverKind::Dp.name(), "dp");
    assert!(SolverKind::parse("ga").is_err());
}

#[test]
fn settings_are_validated() {
    assert!(DpSettings::default().validate().is_ok());
    for bad in [
        DpSettings {
            stages: 2,
            ..DpSettings::default()
        },
        DpSettings {
            candidates: 1,
            ..DpSettings::default()
        },
        DpSettings {
            iterations: 0,
            ..DpSettings::default()
        },
        DpSettings {
            radius_decay: 1.5,
            ..DpSettings::default()
        },
        DpSettings {
            penalty: f64::NAN,
            ..DpSettings::default()
        },
    ] {
        assert!(bad.validate().is_err(), "{bad:?}");
    }
}

#[test]
fn random_generator_is_uniform_and_repeatable() {
    let (mut a, mut b) = (SplitMix64(7), SplitMix64(7));
    let xs: Vec<f64> = (0..10_000).map(|_| a.unit()).collect();
    assert!(xs.iter().all(|&x| (0.0..1.0).contains(&x)));
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    assert!((mean - 0.5).abs() < 0.02, "mean {mean}");
    assert!(xs.iter().all(|&x| x == b.unit()));
}

#[test]
fn key_frame_path_passes_through_its_key_frames() {
    let times = crate::plan::motion::frame_times(1.2, 13);
    let (q0, q1) = ([0.1; JOINT_COUNT], [0.5; JOINT_COUNT]);
    let key = ([1.0, -0.2, 0.3, 0.7, 1.5], times[4]);
    let p = key_frame_path(&q0, &q1, &[key], &times);
    assert_eq!(p.len(), times.len());
    assert_eq!(p[0], q0);
    assert_eq!(p[12], q1);
    for j in 0..JOINT_COUNT {
        assert!((p[4][j] - key.0[j]).abs() < 1e-12);
    }
}

#[test]
fn fitted_motion_meets_the_boundary_conditions_exactly() {
    for jerk_free_end in [false, true] {
        let basis = MotionBasis::new(1.2, jerk_free_end).unwrap();
        let times = crate::plan::motion::frame_times(1.2, 16);
        let initial = [-0.19, 0.29, 2.15, 1.81, 0.12];
        let final_ = [0.31, 1.11, 1.42, 1.48, 0.53];
        let mut rng = SplitMix64(3);
        // A rough path: the straight blend plus noise, as a DP path would be.
        let path: Vec<Posture> = times
            .iter()
            .enumerate()
            .map(|(i, &t)| {
                if i == 0 {
                    return initial;
                }
                if i + 1 == times.len() {
                    return final_;
                }
                let u = t / 1.2;
                combine(|j| initial[j] + (final_[j] - initial[j]) * u + 0.2 * rng.symmetric())
            })
            .collect();
        let x = fit_parameters(&basis, &initial, &final_, &times, &path);
        assert_eq!(x.len(), basis.param_count());
        assert!(x.iter().all(|v| v.is_finite()));
        let npj = basis.params_per_joint();
        for j in 0..JOINT_COUNT {
            let p = &x[basis.param_index(j, 0)..basis.param_index(j, 0) + npj];
            let start = basis.joint_at(0.0, initial[j], final_[j], p);
            let end = basis.joint_at(1.2, initial[j], final_[j], p);
            assert_eq!(start.q, initial[j]);
            assert_eq!(end.q, final_[j]);
            assert!(start.qd.abs() < 1e-12, "{start:?}");
            assert!(end.qd.abs() < 1e-12 && end.qdd.abs() < 1e-10, "{end:?}");
            if jerk_free_end {
                assert!(end.qddd.abs() < 1e-9, "{end:?}");
            }
        }
        // Least squares: no single-parameter change lowers the residual.
        let residual = |x: &[f64]| -> f64 {
            let fitted = postures_of(&basis, &initial, &final_, x, &times);
            (1..times.len() - 1)
                .map(|i| {
                    (0..JOINT_COUNT)
                        .map(|j| (fitted[i][j] - path[i][j]).powi(2))
                        .sum::<f64>()
                })
                .sum()
        };
        let r0 = residual(&x);
        for k in 0..x.len() {
            for d in [-1e-4, 1e-4] {
                let mut y = x.clone();
                y[k] += d;
                assert!(residual(&y) >= r0 - 1e-15);
            }
        }
    }
}

#[test]
fn table_back_links_reconstruct_the_returned_path() {
    let settings = small();
    let (plan, r) = plan(&dp_options(settings.clone()));
    let t = &r.table;
    assert_eq!(t.stages.len(), settings.stages);
    assert_eq!(t.times_s, r.path_times_s);
    assert_eq!(t.stages[0].len(), 1);
    assert_eq!(t.stages[1].len(), settings.candidates);
    for i in 2..settings.stages - 1 {
        assert_eq!(t.stages[i].len(), settings.candidates * settings.candidates);
    }
    assert_eq!(t.stages[settings.stages - 1].len(), settings.candidates);
    // Layout: node a * n_i + b holds candidate b, linked to a node of candidate a.
    for i in 1..settings.stages {
        let n_i = if i + 1 == settings.stages {
            1
        } else {
            settings.candidates
        };
        for (idx, node) in t.stages[i].iter().enumerate() {
            assert_eq!(node.candidate, idx % n_i);
            if let Some(back) = node.back {
                assert_eq!(t.stages[i - 1][back].candidate, idx / n_i);
                assert!(node.cost >= t.stages[i - 1][back].cost);
            }
        }
    }
    let best = t.best_final().unwrap();
    assert_eq!(t.best_path().unwrap(), r.path);
    // Following the links by hand gives the same postures, from the end posture back to the
    // start posture.
    let (initial, final_) = (r.path[0], r.path[settings.stages - 1]);
    let mut idx = best;
    for i in (0..settings.stages).rev() {
        let node = &t.stages[i][idx];
        assert_eq!(node.angles_rad, r.path[i]);
        if i > 0 {
            idx = node.back.unwrap();
        } else {
            assert!(node.back.is_none());
        }
    }
    assert_eq!(plan.frames[0].q, initial);
    let last = plan.frames.last().unwrap();
    for j in 0..JOINT_COUNT {
        assert!((last.q[j] - final_[j]).abs() < 1e-12);
    }
    let node = &t.stages[settings.stages - 1][best];
    assert_eq!(node.objective_s, r.path_objective_s);
    assert_eq!(node.violation, r.path_violation);
    assert!(
        (node.cost - (node.objective_s + settings.penalty * node.violation)).abs()
            < 1e-9 * node.cost.max(1.0)
    );
}

#[test]
fn is_deterministic() {
    let settings = DpSettings {
        polish_iterations: 5,
        ..small()
    };
    let (p1, r1) = plan(&dp_options(settings.clone()));
    let (p2, r2) = plan(&dp_options(settings));
    assert_eq!(r1, r2);
    assert_eq!(p1.parameters, p2.parameters);
    assert_eq!(p1.objective, p2.objective);
    assert_eq!(p1.status, p2.status);
    assert_eq!(p1.status_detail, p2.status_detail);
    // Another seed draws other candidates.
    let (_, r3) = plan(&dp_options(DpSettings {
        seed: 42,
        polish_iterations: 5,
        ..small()
    }));
    assert_ne!(r1.path, r3.path);
}

#[test]
fn plans_the_test_task_feasibly_within_three_times_sqp() {
    let (dp, r) = plan(&dp_options(DpSettings::default()));
    let sqp = crate::plan::planner::plan_task(&task(), &PlanOptions::default()).unwrap();
    eprintln!(
        "dp: {} objective {:.4} s in {:.2} s ({}); sqp: {} objective {:.4} s in {:.2} s, {} iterations",
        dp.status,
        dp.objective,
        dp.solve_time_s,
        r.summary(),
        sqp.status,
        sqp.objective,
        sqp.solve_time_s,
        sqp.iterations
    );
    assert_eq!(dp.solver, "dp");
    assert_eq!(dp.status, "solved", "{:?}", dp.status_detail);
    assert!(dp.constraints.iter().all(|c| c.satisfied));
    assert!(r.max_constraint() <= 1e-6);
    assert!(dp.objective.is_finite() && dp.objective > 0.0);
    assert_eq!(dp.objective, r.objective);
    assert!(r.path_objective_s.is_finite() && r.fit_objective_s.is_finite());
    assert!(dp
        .status_detail
        .as_deref()
        .unwrap()
        .contains("path objective"));
    assert_eq!(sqp.status, "solved", "{:?}", sqp.status_detail);
    assert!(
        dp.objective <= 3.0 * sqp.objective,
        "dp {} vs sqp {}",
        dp.objective,
        sqp.objective
    );
}
