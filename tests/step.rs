//! A lift with a step (the task's `[step]`, docs/step.md): a floor-to-shoulder lift onto a
//! shelf beyond reach cannot be made from one stance, and with a step it plans, passes
//! `liftsim check` (each lift simulated in MuJoCo on its own stance, and the step between
//! them), and its report shows the step; the split into two lifts keeps the task's geometry
//! and time; a broken step plan fails its check; bad steps are refused with exit code 2.

use std::path::{Path, PathBuf};
use std::process::Command;

use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::step::{plan_step, step_phases};
use liftsim::plan::suggest::plan_task_with_suggestions;
use liftsim::plan::task_change::TaskVariable;
use liftsim::task::Task;
use serde_json::Value;

fn liftsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_liftsim"))
}

fn step_task_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/step/floor_to_shoulder.toml")
}

fn work(name: &str) -> PathBuf {
    let d =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("step_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(cmd: &mut Command) -> (i32, String, String) {
    let out = cmd.output().expect("run liftsim");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_shelf_beyond_reach_needs_the_step() {
    let task = Task::from_file(&step_task_path()).unwrap();
    let one_stance = Task {
        step: None,
        ..task.clone()
    };
    let plan = plan_task_with_suggestions(&one_stance, &PlanOptions::default()).unwrap();
    assert!(
        !plan.is_solved(),
        "from one stance the shelf {} m out should be beyond this person's balance: {:?}",
        task.destination.distance_m,
        plan.status_detail
    );
    // The refusal offers the step among its changes, planned (both lifts solve) and in words.
    let d = plan.diagnosis.as_ref().unwrap();
    let step = d
        .change
        .iter()
        .chain(&d.alternatives)
        .find(|c| c.variable == TaskVariable::StepLength)
        .unwrap_or_else(|| panic!("no step among the changes: {d:?}"));
    assert!(step.verified, "{step:?}");
    assert!(step.from == 0.0 && step.to > 0.0, "{step:?}");
    assert!(step.words().contains("step"), "{}", step.words());
    let stepped = step.apply(&one_stance);
    assert!(
        plan_step(&stepped, &PlanOptions::default())
            .unwrap()
            .is_solved(),
        "{}",
        step.words()
    );
    // The planner of one lift refuses a task with a step in words (batch and the library's
    // callers use it).
    let err = plan_task(&task, &PlanOptions::default()).unwrap_err();
    assert!(err.to_string().contains("[step]"), "{err}");
}

#[test]
fn the_split_keeps_the_task_geometry_and_time() {
    let task = Task::from_file(&step_task_path()).unwrap();
    let step = task.step.unwrap();
    let model = liftsim::plan::limits::task_model(&task).unwrap();
    let p = step_phases(&task, &model).unwrap();
    // Time: the two lifts and the step make the task's duration.
    let total = p.before.duration_s + step.duration_s + p.after.duration_s;
    assert!((total - task.duration_s).abs() < 1e-12, "{total}");
    assert!((p.resumes_at_s - p.step_at_s - step.duration_s).abs() < 1e-12);
    // Geometry: the first lift starts at the origin and ends at the hold; the second starts
    // at the same hold on the body (the box moves with the person) and ends at the
    // destination, measured from the ankle after the step.
    assert_eq!(p.before.origin, task.origin);
    assert!(p.before.destination.held && p.after.origin.held);
    assert_eq!(p.before.destination, p.after.origin);
    let c = &task.container;
    let hold = p.before.destination.container_centre_m(c);
    assert!(
        (hold.0 - p.hold_centre_m.0).abs() < 1e-12 && (hold.1 - p.hold_centre_m.1).abs() < 1e-12
    );
    assert!(
        (p.after.destination.distance_m - (task.destination.distance_m - step.length_m)).abs()
            < 1e-12
    );
    assert_eq!(
        p.after.destination.surface_height_m,
        task.destination.surface_height_m
    );
    // The default hold: the hands at the standing knuckle height (the grip with the arms
    // hanging), between the origin's and the destination's heights.
    let knuckle =
        liftsim::dynamics::kinematics::ChainState::at_rest(&model, &[0.0; 5]).grip(&model)[1];
    let grip_z = p.before.destination.grip_m(c).1;
    assert!((grip_z - knuckle).abs() < 1e-9, "{grip_z} vs {knuckle}");
    // Neither lift steps again.
    assert!(p.before.step.is_none() && p.after.step.is_none());
}

#[test]
fn a_lift_to_shoulder_height_with_a_step_plans_passes_the_check_and_its_report_shows_it() {
    let dir = work("plans");
    let out = dir.join("plan");
    let (code, stdout, stderr) = run(liftsim()
        .args(["plan", "--no-suggest"])
        .arg(step_task_path())
        .arg("-o")
        .arg(&out));
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stdout.contains("status solved"), "{stdout}");
    assert!(stdout.contains("steps 0.30 m forward"), "{stdout}");
    for f in [
        "plan.json",
        "before_step/plan.json",
        "before_step/plan.sto",
        "before_step/plan.csv",
        "after_step/plan.json",
        "after_step/plan.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    // The whole lift in one table: both lifts' frames at their times, with the stance.
    let csv = std::fs::read_to_string(out.join("plan.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("t_s,lift,stance_x_m,q_ankle_rad,"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let t: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[1] > w[0]), "times increase");
    assert!((t.last().unwrap() - 2.8).abs() < 1e-6, "{:?}", t.last());
    for (lift, stance) in [("before_step", "0.000000"), ("after_step", "0.300000")] {
        assert!(
            rows.iter().any(|r| r[1] == lift && r[2] == stance),
            "{lift}"
        );
    }
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(v["format"], "liftsim-step-plan-1");
    assert_eq!(v["status"], "solved");
    assert_eq!(v["phases"].as_array().unwrap().len(), 2);
    assert_eq!(v["phases"][1]["stance_x_m"].as_f64(), Some(0.3));

    // `simulate` plays each lift on its own stance, beside its plan.
    let (code, stdout, stderr) = run(liftsim().arg("simulate").arg(out.join("plan.json")));
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    for f in ["before_step/sim.csv", "after_step/sim.csv"] {
        assert!(out.join(f).is_file(), "{f}: {stdout}");
    }

    // Both lifts pass the MuJoCo check on their own stances, and the step between them.
    let (code, stdout, stderr) = run(liftsim().arg("check").arg(out.join("plan.json")));
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stdout.contains("(a lift with a step): PASS"), "{stdout}");
    assert_eq!(stdout.matches(": PASS").count(), 3, "{stdout}");
    for c in [
        "step.posture_continuity",
        "step.at_rest",
        "step.realized_at_rest",
    ] {
        assert!(stdout.contains(c), "{stdout}");
    }
    let check: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("check.json")).unwrap()).unwrap();
    assert_eq!(check["pass"], true);
    assert_eq!(check["lifts"].as_array().unwrap().len(), 2);
    // The second lift's balance is on the feet after the step: its centre of pressure stays
    // within that stance's support (the check's own support margin).
    let after = &check["lifts"][1]["checks"];
    let margin = after
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "balance.support_margin")
        .unwrap();
    assert_eq!(margin["pass"], true, "{margin}");

    // The report: the step's page, with the whole lift in the room, and each lift's page.
    let report = dir.join("report");
    let (code, stdout, stderr) = run(liftsim()
        .arg("report")
        .arg(out.join("plan.json"))
        .arg("--out")
        .arg(&report));
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let page = std::fs::read_to_string(report.join("report.html")).unwrap();
    for needle in [
        r#"id="step""#,
        r#"id="step-lifts""#,
        r#"id="room""#,
        r#"id="step-path""#,
        "ankle, forward of its start",
        "step.posture_continuity",
        "before_step/report.html",
        "after_step/report.html",
    ] {
        assert!(page.contains(needle), "the step's page lacks {needle}");
    }
    // Six panels, the feet 0.30 m further forward in the last three.
    assert_eq!(page.matches(r#"<g class="frame""#).count(), 6);
    for f in ["before_step/report.html", "after_step/report.html"] {
        assert!(report.join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_step_plan_whose_lifts_do_not_meet_fails_its_check() {
    let dir = work("fault");
    let task = Task::from_file(&step_task_path()).unwrap();
    let plan = plan_step(&task, &PlanOptions::default()).unwrap();
    assert!(plan.is_solved(), "{:?}", plan.status_detail());
    liftsim::plan::step::write_step_plan(&plan, &dir).unwrap();
    // Fault: the second lift starts from a hip 2 degrees off the first lift's end.
    let after = dir.join("after_step/plan.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&after).unwrap()).unwrap();
    let q = &mut v["frames"][0]["q"][2];
    *q = Value::from(q.as_f64().unwrap() + 2f64.to_radians());
    std::fs::write(&after, serde_json::to_string(&v).unwrap()).unwrap();
    let (code, stdout, stderr) = run(liftsim().arg("check").arg(dir.join("plan.json")));
    assert_eq!(code, 1, "{stdout}\n{stderr}");
    let line = stdout
        .lines()
        .find(|l| l.contains("step.posture_continuity"))
        .unwrap();
    assert!(line.contains("FAIL") && line.contains("hip"), "{line}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_steps_are_refused_in_words_with_exit_code_2() {
    let dir = work("bad");
    let base = std::fs::read_to_string(step_task_path()).unwrap();
    for (edit, field) in [
        ("length_m = 0.30", "length_m = 1.2"),
        ("length_m = 0.30", "length_m = -0.1"),
        ("length_m = 0.30", "length_m = 0.30\nduration_s = 2.5"),
        ("length_m = 0.30", "length_m = 0.30\nhold_height_m = 3.0"),
        ("length_m = 0.30", "length_m = 0.88"),
    ] {
        let path = dir.join("bad.toml");
        std::fs::write(&path, base.replace(edit, field)).unwrap();
        let out = dir.join("out");
        let (code, stdout, stderr) = run(liftsim().arg("plan").arg(&path).arg("-o").arg(&out));
        assert_eq!(code, 2, "{field}: {stdout}\n{stderr}");
        assert!(stderr.contains("step."), "{field}: {stderr}");
        assert!(!out.join("plan.json").exists(), "{field}: output written");
    }
    // A step plan given where one lift's plan is needed says where its lifts are.
    let fake = dir.join("plan.json");
    std::fs::write(&fake, r#"{"format": "liftsim-step-plan-1"}"#).unwrap();
    let (code, _, stderr) = run(liftsim().arg("compare").arg(&fake).arg(&fake));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("before_step/plan.json"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_batch_plans_and_checks_a_lift_with_a_step() {
    let dir = work("batch");
    let task = Task::from_file(&step_task_path()).unwrap();
    let line = serde_json::to_string(&task).unwrap();
    let tasks = dir.join("tasks.jsonl");
    std::fs::write(&tasks, format!("{line}\n")).unwrap();
    let out = dir.join("out");
    let (code, stdout, stderr) = run(liftsim()
        .arg("batch")
        .arg(&tasks)
        .arg("-o")
        .arg(&out)
        .args(["--jobs", "1"]));
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let row: Value = serde_json::from_str(
        std::fs::read_to_string(out.join("summary.jsonl"))
            .unwrap()
            .lines()
            .next()
            .unwrap(),
    )
    .unwrap();
    assert_eq!(row["status"], "solved", "{row}");
    assert_eq!(row["check"], "pass", "{row}");
    // The L5/S1 peak is over both lifts, at its time in the whole lift.
    let t = row["peak_compression_t_s"].as_f64().unwrap();
    assert!((0.0..=task.duration_s).contains(&t), "{row}");
    let lift = out.join("tasks/line-00001");
    for f in [
        "plan.json",
        "check.json",
        "before_step/plan.json",
        "after_step/plan.json",
    ] {
        assert!(lift.join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
