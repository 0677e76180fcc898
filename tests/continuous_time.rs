//! Plans hold their limits between their frames (crate::plan::continuous_time): the rows a
//! check time adds are exactly the rows of a frame at that time, with their derivatives, and
//! add nothing to the objective; and no shipped task's plan passes a limit at 8 times its
//! frames.

use liftsim::body::strength_curve::StrengthModel;
use liftsim::body::BodyModel;
use liftsim::dynamics::HeldLoad;
use liftsim::plan::between_frames::{checked_frames, REFINEMENT};
use liftsim::plan::limits::joint_limits;
use liftsim::plan::motion::{frame_times, MotionBasis};
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::problem::{LiftProblem, ProblemSettings, Surface};
use liftsim::plan::sqp::NonlinearProgram;
use liftsim::task::Task;

#[test]
fn a_check_time_adds_the_rows_of_a_frame_at_that_time_and_nothing_to_the_objective() {
    let task = liftsim::app::demo::default_task().unwrap();
    let model = BodyModel::new(&task.subject).unwrap();
    let strength = StrengthModel::new(&task.subject).unwrap();
    let limits = joint_limits(&model, Some(&task)).unwrap();
    let load = HeldLoad::level(&model, &task.container);
    let basis = MotionBasis::new(task.duration_s, false).unwrap();
    let problem = |frames: usize| {
        LiftProblem::new(
            &model,
            load,
            task.container,
            basis,
            frames,
            [0.3, 1.2, 1.6, 1.4, 0.3],
            [0.1, 0.2, 0.2, 0.6, 0.9],
            limits,
            &strength,
            vec![Surface {
                name: "floor".into(),
                slab: None,
                floor_top_m: 0.0,
                rests_at_start: Some(true),
            }],
            ProblemSettings {
                back_compression_n: Some(3400.0),
                ..ProblemSettings::default()
            },
        )
    };
    // 5 frames with the 4 times between them held too, against 9 frames.
    let nine = problem(9);
    let odd: Vec<f64> = frame_times(task.duration_s, 9)
        .into_iter()
        .skip(1)
        .step_by(2)
        .collect();
    let plain = problem(5);
    let held = problem(5).with_check_times(&odd);
    assert_eq!(held.check_times(), odd.as_slice());
    let per = nine.frame_rows(0).1;
    assert_eq!(held.rows().len(), 9 * per);
    let x: Vec<f64> = (0..basis.param_count())
        .map(|i| 0.1 * ((i as f64) * 1.7).sin())
        .collect();
    let (e9, e5, eh) = (
        nine.evaluate(&x, true),
        plain.evaluate(&x, true),
        held.evaluate(&x, true),
    );
    assert_eq!(eh.objective, e5.objective);
    assert_eq!(eh.objective_gradient, e5.objective_gradient);
    for (i, &t) in odd.iter().enumerate() {
        let (first9, _) = nine.frame_rows(2 * i + 1);
        let (firsth, _) = held.frame_rows(5 + i);
        for r in 0..per {
            let (a, b) = (&nine.rows()[first9 + r], &held.rows()[firsth + r]);
            assert_eq!((&a.family, a.limit, a.t_s), (&b.family, b.limit, t));
            let (va, vb) = (e9.constraints[first9 + r], eh.constraints[firsth + r]);
            assert!((va - vb).abs() <= 1e-12 * va.abs().max(1.0), "{}", a.family);
            for (da, db) in e9
                .jacobian_row(first9 + r)
                .iter()
                .zip(eh.jacobian_row(firsth + r))
            {
                assert!((da - db).abs() <= 1e-12 * da.abs().max(1.0), "{}", a.family);
            }
        }
    }
    // The frames' own rows come first, unchanged.
    let (_, per5) = plain.frame_rows(0);
    assert_eq!(e5.constraints[..], eh.constraints[..5 * per5]);
}

#[test]
fn no_shipped_task_passes_a_limit_between_its_frames_at_8_times_its_frames() {
    assert_eq!(REFINEMENT, 8);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 6, "{names:?}");
    for path in names {
        let task = Task::from_file(&path).unwrap();
        let plan = plan_task(&task, &PlanOptions::default()).unwrap();
        assert!(plan.is_solved(), "{}: {}", path.display(), plan.status);
        let check = plan
            .between_frames
            .as_ref()
            .expect("a solved plan is checked");
        assert_eq!(Some(check.frames), checked_frames(task.frames));
        assert_eq!(check.frames, REFINEMENT * (task.frames - 1) + 1);
        assert!(
            check.passed.is_empty(),
            "{}: {:?}",
            path.display(),
            check.passed
        );
        for c in &plan.constraints {
            assert!(c.satisfied, "{}: {c:?}", path.display());
        }
    }
}
