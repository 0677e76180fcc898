//! A lift that cannot be planned says why, in words with physical units, and what single change
//! makes it feasible, through `liftsim plan` end to end: the exit code (1 for an infeasible
//! task, 2 for a file that contradicts itself), plan.json's `diagnosis`, and the change applied
//! to the task file, which then plans.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn liftsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_liftsim"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("liftsim-diag-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn default_task_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/default.toml"))
        .unwrap()
}

/// The default task with `from` replaced by `to` (which must occur exactly once).
fn edited(from: &str, to: &str) -> String {
    let t = default_task_text();
    assert_eq!(t.matches(from).count(), 1, "{from}");
    t.replacen(from, to, 1)
}

fn plan(dir: &Path, name: &str, text: &str) -> (Output, PathBuf) {
    let task = dir.join(format!("{name}.toml"));
    std::fs::write(&task, text).unwrap();
    let out = dir.join(name);
    let o = liftsim()
        .arg("plan")
        .arg(&task)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    (o, out)
}

fn plan_json(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap()
}

/// No Rust debug print, no scaled figure: what a user reads is words and units.
fn assert_readable(text: &str) {
    for bad in ["Infeasible {", "Some(", "violation:", "scaled", "NaN"] {
        assert!(!text.contains(bad), "`{bad}` in: {text}");
    }
}

/// `text` with the diagnosis's change applied to its task-file key.
fn with_change(text: &str, change: &Value) -> String {
    let key = change["variable"].as_str().unwrap();
    let to = change["to"].as_f64().unwrap();
    let (table, field) = match key.split_once('.') {
        Some((t, f)) => (Some(t), f),
        None => (None, key),
    };
    let mut doc: toml::Table = text.parse().unwrap();
    let target = match table {
        Some(t) => doc.get_mut(t).unwrap().as_table_mut().unwrap(),
        None => &mut doc,
    };
    target.insert(field.to_string(), toml::Value::Float(to));
    toml::to_string(&doc).unwrap()
}

/// [`diagnosed_and_fixed`] whatever the cause.
fn diagnosed(name: &str, text: &str) -> Value {
    diagnosed_and_fixed(name, text, "")
}

/// Plans `text`, expects an infeasible plan (exit 1) diagnosed as `cause` (any cause for "")
/// with a verified change, applies the change and expects that to plan (exit 0).
fn diagnosed_and_fixed(name: &str, text: &str, cause: &str) -> Value {
    let dir = scratch(name);
    let (o, out) = plan(&dir, name, text);
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_readable(&stdout);
    let json = plan_json(&out);
    assert_eq!(json["status"], "infeasible");
    let d = &json["diagnosis"];
    let cause = if cause.is_empty() {
        d["cause"].as_str().unwrap()
    } else {
        assert_eq!(d["cause"], cause, "{d:#}");
        cause
    };
    let summary = d["summary"].as_str().unwrap();
    assert_readable(summary);
    assert!(stdout.contains(&format!("why ({cause})")), "{stdout}");
    let change = &d["change"];
    assert_eq!(change["verified"], true, "{d:#}");
    let words = change["words"].as_str().unwrap();
    assert!(stdout.contains(words), "{stdout}");
    let (fixed, _) = plan(&dir, &format!("{name}-fixed"), &with_change(text, change));
    assert_eq!(
        fixed.status.code(),
        Some(0),
        "the change '{words}' does not plan: {}",
        String::from_utf8_lossy(&fixed.stdout)
    );
    std::fs::remove_dir_all(&dir).unwrap();
    d.clone()
}

#[test]
fn a_box_out_of_reach_is_refused_at_once_with_the_distance_that_brings_it_within_reach() {
    let d = diagnosed_and_fixed(
        "reach",
        &edited("distance_m = 0.72", "distance_m = 2.5"),
        "workstation",
    );
    let summary = d["summary"].as_str().unwrap();
    assert!(summary.contains("reach"), "{summary}");
    assert_eq!(d["change"]["variable"], "destination.distance_m");
    assert!(d["limits"].as_array().unwrap().is_empty());
}

#[test]
fn a_box_on_the_toes_is_refused_with_the_distance_that_clears_them() {
    let d = diagnosed_and_fixed(
        "toes",
        &edited("distance_m = 0.38", "distance_m = 0.30"),
        "workstation",
    );
    assert_eq!(d["change"]["variable"], "origin.distance_m");
    assert!(d["change"]["to"].as_f64().unwrap() > 0.30);
}

#[test]
fn too_short_a_time_says_which_joint_is_too_fast_and_how_much_time_makes_it() {
    let d = diagnosed("fast", &edited("duration_s = 1.2", "duration_s = 0.6"));
    // At half the time the joints would move faster than their bounds allow (the solver may
    // name another limit the rushed motion breaks as the binding one), and more time is among
    // the changes that make the lift.
    let limits = d["limits"].as_array().unwrap();
    assert!(
        limits
            .iter()
            .any(|l| ["deg/s", "deg/s^2", "deg/s^3"].contains(&l["unit"].as_str().unwrap())),
        "{d:#}"
    );
    let changes: Vec<&Value> = std::iter::once(&d["change"])
        .chain(d["alternatives"].as_array().unwrap())
        .collect();
    let more_time = changes
        .iter()
        .find(|c| c["variable"] == "duration_s")
        .unwrap_or_else(|| panic!("{d:#}"));
    assert!(more_time["to"].as_f64().unwrap() > 0.6);
}

#[test]
fn too_heavy_a_box_says_what_gives_way_and_the_load_that_can_be_lifted() {
    let d = diagnosed_and_fixed(
        "heavy",
        &edited("mass_kg = 15.0", "mass_kg = 40.0"),
        "strength",
    );
    // 40 kg cannot even be held at rest where the box is set down: refused from the end
    // posture, in milliseconds, before any motion.
    let summary = d["summary"].as_str().unwrap();
    assert!(
        summary.contains("strength") && summary.contains(" %"),
        "{summary}"
    );
    assert_eq!(d["change"]["variable"], "container.mass_kg");
    assert!(d["change"]["to"].as_f64().unwrap() < 40.0);
}

#[test]
fn a_box_resting_inside_the_other_table_is_bad_input() {
    let dir = scratch("inside");
    let text = edited("surface_height_m = 0.76", "surface_height_m = 0.2").replacen(
        "distance_m = 0.72",
        "distance_m = 0.5",
        1,
    );
    let (o, out) = plan(&dir, "inside", &text);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("inside the destination surface"),
        "{stderr}"
    );
    assert_readable(&stderr);
    assert!(!out.join("plan.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
