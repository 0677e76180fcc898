//! A box that pitches in the hands, as measured boxes do: an imported motion that gives the
//! box's pitch is evaluated with it (torques, centre of mass, the box's outline), plays in
//! MuJoCo with the wrist following that pitch, and passes the check; the same torques played
//! with a level box do not reproduce the motion's dynamics.

use std::path::{Path, PathBuf};

use liftsim::check::{check_plan, CheckOptions, Tolerances};
use liftsim::dynamics::BoxPitch;
use liftsim::import::assemble::{imported_plan, StrengthChoice};
use liftsim::import::resample::Resampled;
use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::read::read_plan;
use liftsim::task::Task;

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("liftsim-pitch-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The paper's floor-to-knuckle lift planned, then its own motion with the box turning
/// front-down by up to `peak_rad` mid-lift (a smooth bump, level at both ends).
fn pitched_import(peak_rad: f64) -> (Task, liftsim::plan::planner::Plan) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let task = Task::from_file(&root.join("data/tasks/paper_fk_a.toml")).unwrap();
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    let t_end = plan.frames.last().unwrap().t_s;
    let w = std::f64::consts::PI / t_end;
    let pitch = plan
        .frames
        .iter()
        .map(|f| {
            // peak * sin^2(w t) and its derivatives.
            let (s, c) = (w * f.t_s).sin_cos();
            BoxPitch {
                angle_rad: peak_rad * s * s,
                rate_rad_s: peak_rad * w * 2.0 * s * c,
                acceleration_rad_s2: peak_rad * w * w * 2.0 * (c * c - s * s),
                jerk_rad_s3: -peak_rad * w * w * w * 8.0 * s * c,
            }
        })
        .collect();
    let motion = Resampled {
        duration_s: t_end,
        states: plan
            .frames
            .iter()
            .map(|f| [f.q, f.qd, f.qdd, [0.0; 5]])
            .collect(),
        tau: None,
        evened_for_filter: false,
        held_pitch: Some(pitch),
    };
    let model = liftsim::plan::limits::task_model(&plan.task).unwrap();
    let imported =
        imported_plan(&plan.task, &model, &motion, StrengthChoice::AngleVelocity).unwrap();
    (plan.task.clone(), imported)
}

#[test]
fn a_pitched_box_is_held_in_the_dynamics_and_in_mujoco() {
    let (_, level) = pitched_import(0.0);
    let (_, pitched) = pitched_import(-0.35);
    let mid = pitched.frames.len() / 2;
    // The box's recorded pitch is the prescribed one, and it moves the box and the torques.
    assert!((pitched.frames[mid].container[2] - (-0.35)).abs() < 0.02);
    assert!(pitched.frames[mid].held_pitch.is_some());
    assert!(
        level.frames[mid].held_pitch.is_some(),
        "a zero pitch given is still recorded"
    );
    let dx = pitched.frames[mid].container[0] - level.frames[mid].container[0];
    assert!(
        dx.abs() > 0.005,
        "the box's centre moves with its pitch: {dx}"
    );
    // Over the lift, not at one instant: mid-lift the centre's shift and the box's
    // acceleration can all but cancel at the elbow.
    let dtau = pitched
        .frames
        .iter()
        .zip(&level.frames)
        .map(|(p, l)| (p.tau[4] - l.tau[4]).abs())
        .fold(0.0, f64::max);
    assert!(dtau > 0.5, "the elbow feels the pitched box: {dtau} N m");

    let dir = temp_dir("pass");
    write_plan(&pitched, &dir).unwrap();
    let input = read_plan(&dir.join("plan.json")).unwrap();
    assert!(input.frames[mid].held_pitch.is_some());
    let report = check_plan(&input, &Tolerances::default(), &CheckOptions::default()).unwrap();
    assert!(report.pass(), "{}", report.table());

    // The same torques with the pitch dropped: MuJoCo's level box needs other torques.
    let text = std::fs::read_to_string(dir.join("plan.json")).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    for f in json["frames"].as_array_mut().unwrap() {
        f.as_object_mut().unwrap().remove("held_pitch");
    }
    let dropped = temp_dir("dropped");
    std::fs::write(dropped.join("plan.json"), json.to_string()).unwrap();
    let input = read_plan(&dropped.join("plan.json")).unwrap();
    let report = check_plan(&input, &Tolerances::default(), &CheckOptions::default()).unwrap();
    let mj = report
        .checks
        .iter()
        .find(|c| c.name == "dynamics.mj_inverse")
        .unwrap();
    assert!(!mj.pass, "{}", report.table());
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&dropped).unwrap();
}
