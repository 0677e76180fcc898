//! A task's `[limits]` reach every model made of it: the URDF, MJCF and .osim exports, and the
//! MJCF that `simulate` and `check` build. A plan made within an overridden range passes
//! `check`; the same motion checked against a range it exceeds fails in MuJoCo itself (its
//! joint limit fights the motion), not only in the planned-angle check.

use std::path::Path;

use liftsim::app::model_export::{write_models, ModelFormat};
use liftsim::check::{check_plan, CheckOptions, Tolerances};
use liftsim::export::build_scene;
use liftsim::plan::files::write_plan;
use liftsim::plan::limits::task_model;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::read::read_plan;
use liftsim::task::{JointLimitOverride, Task};

fn task() -> Task {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/paper_fk_a.toml");
    Task::from_file(&path).unwrap()
}

fn with_hip_max(mut t: Task, max_deg: f64) -> Task {
    t.limits.insert(
        "hip".into(),
        JointLimitOverride {
            max_deg: Some(max_deg),
            ..Default::default()
        },
    );
    t
}

#[test]
fn overridden_ranges_reach_every_export_and_the_check() {
    let dir = std::env::temp_dir().join(format!("liftsim-limits-{}", std::process::id()));
    // A range wider than the default (150 deg) and one narrower, in every export.
    for max in [170.0_f64, 120.0] {
        let t = with_hip_max(task(), max);
        let scene = build_scene(task_model(&t).unwrap(), Some(&t));
        let files = write_models(&scene, ModelFormat::All, &dir).unwrap();
        let rad = max.to_radians().to_string();
        for f in &files {
            let text = std::fs::read_to_string(f).unwrap();
            assert!(
                text.contains(&rad[..8]),
                "{}: no hip limit {rad}",
                f.display()
            );
        }
        let sim = liftsim::sim::playback::task_mjcf(&t).unwrap();
        assert!(
            sim.contains(&rad[..8]),
            "simulation MJCF: no hip limit {rad}"
        );
    }

    // Planned within a narrowed hip range: the plan uses it, and passes check.
    let unbounded = plan_task(&task(), &PlanOptions::default()).unwrap();
    assert!(unbounded.is_solved(), "{:?}", unbounded.status_detail);
    let peak = |frames: &[liftsim::plan::problem::FrameValues]| {
        frames
            .iter()
            .map(|f| f.q[2])
            .fold(f64::MIN, f64::max)
            .to_degrees()
    };
    let narrowed_to = peak(&unbounded.frames) - 6.0;
    let narrowed = with_hip_max(task(), narrowed_to);
    let plan = plan_task(&narrowed, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail);
    let used = peak(&plan.frames);
    assert!(
        used <= narrowed_to + 1e-6,
        "hip peak {used} past {narrowed_to}"
    );
    // The narrowed range binds, or it took away the posture the plan preferred, and the plan
    // says which.
    assert!(
        used > narrowed_to - 3.0
            || plan
                .posture_notes
                .iter()
                .any(|n| (n.contains("instead") || n.contains("without it")) && n.contains("hip")),
        "hip peak {used}, well inside {narrowed_to}, and no posture note names the hip: {:?}",
        plan.posture_notes
    );
    write_plan(&plan, &dir).unwrap();
    let input = read_plan(&dir.join("plan.json")).unwrap();
    let tol = Tolerances::default();
    let report = check_plan(&input, &tol, &CheckOptions::default()).unwrap();
    let failed: Vec<&str> = report
        .checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.name.as_str())
        .collect();
    assert!(failed.is_empty(), "failed: {failed:?}");

    // The same motion against a hip range 10 degrees short of it: MuJoCo's joint limit stops
    // the hip, so tracking fails as well as the planned-angle check.
    let mut tight = input.clone();
    tight.task = with_hip_max(tight.task, used - 10.0);
    let report = check_plan(&tight, &tol, &CheckOptions::default()).unwrap();
    let fails = |name: &str| report.checks.iter().any(|c| c.name == name && !c.pass);
    assert!(fails("kinematics.range_of_motion"));
    assert!(
        fails("tracking.max"),
        "MuJoCo's hip limit did not fight the motion"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
