//! `liftsim check` as a command: bad tolerance files exit 2 and the JSON
//! report has exactly the specified top-level keys; a plan whose arms the tracking feedback once
//! drove unstably passes. The checks themselves, on good plans and injected faults, are proved
//! in `tests/check_sweep.rs`.

use std::path::{Path, PathBuf};
use std::process::Command;

use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::read::{read_plan, PlanInput};
use liftsim::task::Task;

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("liftsim-check-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn planned(task: &str, dir: &Path) -> PlanInput {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("data/tasks/{task}.toml"));
    let plan = plan_task(&Task::from_file(&path).unwrap(), &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{task} did not solve");
    write_plan(&plan, dir).unwrap();
    read_plan(&dir.join("plan.json")).unwrap()
}

#[test]
fn the_command_writes_the_json_report_and_refuses_bad_tolerance_files() {
    let dir = temp_dir("cli");
    planned("default", &dir);
    let plan = dir.join("plan.json");
    let exe = env!("CARGO_BIN_EXE_liftsim");
    let out = Command::new(exe)
        .args(["check", plan.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let code = out.status.code().unwrap();
    assert!(code == 0 || code == 1, "exit {code}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys, ["format", "pass", "checks", "per_joint"]);
    assert_eq!(v["format"], "liftsim-check/1");
    assert_eq!(v["pass"].as_bool().unwrap(), code == 0);
    for c in v["checks"].as_array().unwrap() {
        let k: Vec<&str> = c.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        // The report's first six fields, then `bound`, an extension.
        assert_eq!(
            k,
            ["name", "pass", "value", "limit", "unit", "detail", "bound"]
        );
        assert!(c["bound"] == "upper" || c["bound"] == "lower");
        if c["pass"] == true {
            let (v, l) = (c["value"].as_f64().unwrap(), c["limit"].as_f64().unwrap());
            assert!(if c["bound"] == "upper" {
                v <= l
            } else {
                v >= l
            });
        }
    }
    for j in ["ankle", "knee", "hip", "shoulder", "elbow"] {
        for f in [
            "tracking_rms_deg",
            "tracking_max_deg",
            "feedback_share",
            "peak_utilisation",
        ] {
            assert!(v["per_joint"][j][f].is_number(), "per_joint.{j}.{f}");
        }
    }
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("check.json")).unwrap()).unwrap();
    assert_eq!(written, v);

    // A partial tolerance file is fine; unknown fields, non-positive or non-finite values, a
    // wrong extension and a missing file are bad input (exit 2).
    std::fs::write(dir.join("ok.toml"), "tracking_rms_deg = 90.0\n").unwrap();
    std::fs::write(dir.join("unknown.toml"), "tracking_rms = 3.0\n").unwrap();
    std::fs::write(dir.join("negative.toml"), "cop_m = -0.1\n").unwrap();
    std::fs::write(dir.join("zero.json"), r#"{"slip_m": 0}"#).unwrap();
    std::fs::write(dir.join("broken.json"), "{").unwrap();
    std::fs::write(dir.join("tol.txt"), "").unwrap();
    let run = |tol: &str| {
        let o = Command::new(exe)
            .args(["check", plan.to_str().unwrap(), "--tolerances"])
            .arg(dir.join(tol))
            .output()
            .unwrap();
        (
            o.status.code().unwrap(),
            String::from_utf8_lossy(&o.stderr).to_string(),
        )
    };
    assert_ne!(run("ok.toml").0, 2);
    for bad in [
        "unknown.toml",
        "negative.toml",
        "zero.json",
        "broken.json",
        "tol.txt",
        "missing.toml",
    ] {
        let (code, err) = run(bad);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains(bad), "{bad}: {err}");
    }
    // A bad plan file is bad input too.
    std::fs::write(dir.join("bad.json"), "{}").unwrap();
    let o = Command::new(exe)
        .args(["check", dir.join("bad.json").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A short, heavy man (1.622 m, 100.6 kg) semi-squats to a 5 kg box on the floor, elbows nearly
/// straight (7 deg), and lifts it to a 0.76 m table: a study lift with its postures given. At
/// MuJoCo's 1 ms step the tracking PD's explicit damping drove his arms unstably (the elbow's
/// feedback 167 % of its planned torque, alternating in sign from step to step, its realized
/// torque 1.69 of its strength at 0.131 s, the angle error 0.1 deg); at the playback's 0.5 ms
/// (`sim::playback::PLAYBACK_TIMESTEP_S`) the feedback stays at a few per cent.
#[test]
fn a_light_box_held_on_straight_arms_is_tracked_without_chatter() {
    let json = r#"{"name": "short heavy man, semi-squat, 5 kg floor to 0.76 m", "duration_s": 1.6,
        "frames": 30,
        "subject": {"stature_m": 1.622, "mass_kg": 100.6, "sex": "male", "age_group": "18-25",
            "anthropometry": "winter2009"},
        "container": {"length_m": 0.61, "width_m": 0.3, "height_m": 0.3, "mass_kg": 5.0,
            "grip": "top_edges"},
        "origin": {"surface_height_m": 0.0, "distance_m": 0.38, "edge_inset_m": 0.05,
            "surface_depth_m": 0.8, "held": false},
        "destination": {"surface_height_m": 0.76, "distance_m": 0.75, "edge_inset_m": 0.05,
            "surface_depth_m": 0.8, "held": false},
        "posture": {"initial_deg": {"ankle": 13.49, "knee": 66.03, "hip": 118.57,
            "shoulder": 66.82, "elbow": 7.41},
            "final_deg": {"ankle": 10.43, "knee": 7.93, "hip": -3.97, "shoulder": 54.99,
            "elbow": 9.36}}}"#;
    let (_, report) = planned_and_checked(json, "chatter");
    assert!(report.pass(), "{}", report.table());
    let share = report
        .checks
        .iter()
        .find(|c| c.name == "tracking.feedback_share")
        .unwrap();
    assert!(
        share.value < liftsim::check::Tolerances::default().feedback_share,
        "{}",
        report.table()
    );
}

/// A consistent free-style lift onto a waist-high table, 2 s long, tracks in MuJoCo with
/// little feedback: the tracking PD holds the ankle's angle from the floor, as the plan's flat
/// foot has it. Held to the simulated foot, which rocks on its soft contacts with the ankle's
/// torque, the standing body tilted with the foot, and this lift drew 27 % of its ankle torque
/// and 3.6 % in all from the feedback, failing `tracking.feedback_share` (limit 3.5 %).
#[test]
fn a_long_free_style_lift_to_a_waist_high_table_tracks_with_little_feedback() {
    let json = r#"{"name": "floor to a waist-high table, 2 s", "duration_s": 2.0, "frames": 60,
        "subject": {"stature_m": 1.78, "mass_kg": 78.0, "sex": "male", "age_group": "18-25"},
        "container": {"length_m": 0.40, "width_m": 0.30, "height_m": 0.25, "mass_kg": 5.0},
        "origin": {"surface_height_m": 0.0, "distance_m": 0.5},
        "destination": {"surface_height_m": 0.95, "distance_m": 0.65}}"#;
    let (_, report) = planned_and_checked(json, "waist");
    assert!(report.pass(), "{}", report.table());
    let value = |name: &str| {
        report
            .checks
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.value)
            .unwrap()
    };
    // A consistent plan draws well under 1 % (0.5 % here), a fault of 20 % in one joint's
    // torques 2 % or more.
    assert!(
        value("tracking.feedback_share") < 0.01,
        "{}",
        report.table()
    );
    let ankle_share = report.per_joint[0].1.feedback_share;
    assert!(
        ankle_share < 0.05,
        "ankle {ankle_share}\n{}",
        report.table()
    );
    // The centre of pressure realized is the plan's to within millimetres.
    assert!(value("balance.cop_vs_plan") < 0.005, "{}", report.table());
}

/// A solved motion may not take the box back down onto the floor it has just left. The start
/// posture holds this box 10 mm up (within the hands' 1 cm tolerance on the grip); the search
/// found a motion that lowered it again to 1.6 mm over the floor 55 ms after lift-off, which
/// the lift-off window allowed, and in MuJoCo the box met the floor with 263 N, the heel lifted
/// and six checks failed. The planner now holds such a motion at the start height less 1 mm.
#[test]
fn the_box_does_not_sink_back_onto_the_floor_it_has_left() {
    let json = r#"{"name": "study line-00784", "duration_s": 1.6, "frames": 30,
        "subject": {"stature_m": 1.612, "mass_kg": 119.2, "sex": "female",
            "age_group": "18-25", "anthropometry": "winter2009"},
        "container": {"length_m": 0.61, "width_m": 0.3, "height_m": 0.3, "mass_kg": 5.0,
            "grip": "top_edges"},
        "origin": {"surface_height_m": 0.0, "distance_m": 0.38},
        "destination": {"surface_height_m": 1.2, "distance_m": 0.75}}"#;
    let (dir, report) = planned_and_checked(json, "resting");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("plan.json")).unwrap()).unwrap();
    let z: Vec<(f64, f64)> = json["frames"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            (
                f["t"].as_f64().unwrap(),
                f["container"][1].as_f64().expect("the box's centre height"),
            )
        })
        .collect();
    let z0 = z[0].1;
    for (t, zk) in z.iter().filter(|(t, _)| *t <= 0.1 * 1.6) {
        assert!(
            *zk >= z0 - 0.001 - 1e-6,
            "at t = {t:.3} s the box's centre is {:.1} mm below its start",
            1e3 * (z0 - zk)
        );
    }
    assert!(report.pass(), "{}", report.table());
}

/// Plans the task `json` (it must solve), writes its plan to a temporary folder named by `tag`,
/// reads it back and checks it with the default tolerances: the folder and the report.
fn planned_and_checked(json: &str, tag: &str) -> (PathBuf, liftsim::check::CheckReport) {
    let task: Task = serde_json::from_str(json).unwrap();
    let plan = plan_task(&task, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail);
    let dir = temp_dir(tag);
    write_plan(&plan, &dir).unwrap();
    let input = read_plan(&dir.join("plan.json")).unwrap();
    let report = liftsim::check::check_plan(
        &input,
        &liftsim::check::Tolerances::default(),
        &liftsim::check::CheckOptions::default(),
    )
    .unwrap();
    (dir, report)
}
