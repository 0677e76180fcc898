//! Hardened inputs: one case per class of bad input, through the command
//! line. Each must exit 2 with a message that names the file (or option), the field and the
//! problem, must not panic, and must leave its output folder without a single file.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn default_task() -> String {
    std::fs::read_to_string(root().join("data/tasks/default.toml")).unwrap()
}

fn subst(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "the fixture must contain {from:?}");
    text.replacen(from, to, 1)
}

struct Case {
    class: &'static str,
    /// File name (its extension chooses the format) and content.
    file: (&'static str, String),
    /// The command, with `{file}` for the written file and `{out}` for an output folder.
    args: &'static [&'static str],
    /// Words the message must hold (besides the file's name).
    says: &'static [&'static str],
}

fn run(case: &Case, dir: &Path) {
    let file = dir.join(case.file.0);
    std::fs::write(&file, &case.file.1).unwrap();
    let out = dir.join(format!("out-{}", case.class.replace(' ', "-")));
    let args: Vec<String> = case
        .args
        .iter()
        .map(|a| {
            a.replace("{file}", file.to_str().unwrap())
                .replace("{out}", out.to_str().unwrap())
        })
        .collect();
    let o = Command::new(env!("CARGO_BIN_EXE_liftsim"))
        .args(&args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{}: {err}", case.class);
    assert!(!err.contains("panicked"), "{}: {err}", case.class);
    assert!(
        err.contains(case.file.0) || case.file.0.is_empty(),
        "{}: the message names the file: {err}",
        case.class
    );
    for w in case.says {
        assert!(err.contains(w), "{}: expected {w:?} in: {err}", case.class);
    }
    let written = std::fs::read_dir(&out).map_or(0, |d| d.count());
    assert_eq!(written, 0, "{}: wrote {written} files", case.class);
    assert!(
        !dir.join("check.json").exists(),
        "{}: wrote check.json",
        case.class
    );
}

fn plan_json() -> String {
    let dir = std::env::temp_dir().join(format!("liftsim-bad-plan-{}", std::process::id()));
    let mut task = liftsim::task::Task::from_file(&root().join("data/tasks/default.toml")).unwrap();
    task.frames = 20;
    let plan = liftsim::plan::planner::plan_task(&task, &Default::default()).unwrap();
    liftsim::plan::files::write_plan(&plan, &dir).unwrap();
    let text = std::fs::read_to_string(dir.join("plan.json")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    text
}

#[test]
fn every_class_of_bad_input_exits_2_naming_the_problem_and_writes_nothing() {
    let dir: PathBuf =
        std::env::temp_dir().join(format!("liftsim-bad-inputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let task = default_task();
    let plan = plan_json();
    let plan_cmd: &[&str] = &["plan", "{file}", "-o", "{out}"];
    let check_cmd: &[&str] = &["check", "{file}"];
    let cases = [
        Case {
            class: "missing field",
            file: ("task.toml", subst(&task, "duration_s = 1.2", "")),
            args: plan_cmd,
            says: &["duration_s"],
        },
        Case {
            class: "wrong type",
            file: (
                "task.toml",
                subst(&task, "mass_kg = 15.0", "mass_kg = \"heavy\""),
            ),
            args: plan_cmd,
            says: &["mass_kg", "invalid type"],
        },
        Case {
            class: "unknown field",
            file: (
                "task.toml",
                subst(&task, "frames = 60", "frames = 60\ncolour = \"red\""),
            ),
            args: plan_cmd,
            says: &["colour"],
        },
        Case {
            class: "nan",
            file: (
                "task.toml",
                subst(&task, "distance_m = 0.38", "distance_m = nan"),
            ),
            args: plan_cmd,
            says: &["origin.distance_m"],
        },
        Case {
            class: "infinity",
            file: (
                "task.toml",
                subst(&task, "duration_s = 1.2", "duration_s = inf"),
            ),
            args: plan_cmd,
            says: &["duration_s", "finite"],
        },
        Case {
            class: "zero container mass",
            file: ("task.toml", subst(&task, "mass_kg = 15.0", "mass_kg = 0.0")),
            args: plan_cmd,
            says: &["container.mass_kg"],
        },
        Case {
            class: "negative body mass",
            file: (
                "task.toml",
                subst(&task, "mass_kg = 78.0", "mass_kg = -78.0"),
            ),
            args: plan_cmd,
            says: &["mass_kg"],
        },
        Case {
            class: "stature out of range",
            file: (
                "task.toml",
                subst(&task, "stature_m = 1.755", "stature_m = 3.0"),
            ),
            args: plan_cmd,
            says: &["stature_m"],
        },
        Case {
            class: "zero duration",
            file: (
                "task.toml",
                subst(&task, "duration_s = 1.2", "duration_s = 0.0"),
            ),
            args: plan_cmd,
            says: &["duration_s"],
        },
        Case {
            class: "empty task file",
            file: ("task.toml", String::new()),
            args: plan_cmd,
            says: &["duration_s"],
        },
        Case {
            class: "truncated task file",
            file: ("task.json", {
                let t = liftsim::task::Task::from_file(&root().join("data/tasks/default.toml"))
                    .unwrap();
                let json = serde_json::to_string(&t).unwrap();
                json[..json.len() / 2].to_string()
            }),
            args: plan_cmd,
            says: &["not a valid task file"],
        },
        Case {
            class: "truncated plan",
            file: ("plan.json", plan[..plan.len() / 3].to_string()),
            args: check_cmd,
            says: &["not a valid plan file"],
        },
        Case {
            class: "empty plan",
            file: ("plan.json", String::new()),
            args: check_cmd,
            says: &["not a valid plan file"],
        },
        Case {
            class: "unknown plan format version",
            file: (
                "plan.json",
                subst(&plan, "\"liftsim-plan/1\"", "\"liftsim-plan/9\""),
            ),
            args: check_cmd,
            says: &["format", "liftsim-plan/9"],
        },
        Case {
            class: "plan missing its frames",
            file: ("plan.json", subst(&plan, "\"frames\"", "\"frame_list\"")),
            args: check_cmd,
            says: &["frames"],
        },
        Case {
            class: "plan with a null angle",
            file: ("plan.json", {
                let mut v: serde_json::Value = serde_json::from_str(&plan).unwrap();
                v["frames"][3]["q"][1] = serde_json::Value::Null;
                v.to_string()
            }),
            args: check_cmd,
            says: &["frames"],
        },
        Case {
            class: "bad command-line value",
            file: ("", String::new()),
            args: &[
                "model",
                "--stature",
                "1.7",
                "--mass",
                "70",
                "--sex",
                "robot",
                "--format",
                "urdf",
                "-o",
                "{out}",
            ],
            says: &["sex", "male", "female"],
        },
    ];
    for case in &cases {
        if case.file.0.is_empty() {
            // No file: only the command line is bad.
            let out = dir.join("out-cli");
            let args: Vec<String> = case
                .args
                .iter()
                .map(|a| a.replace("{out}", out.to_str().unwrap()))
                .collect();
            let o = Command::new(env!("CARGO_BIN_EXE_liftsim"))
                .args(&args)
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{err}");
            for w in case.says {
                assert!(err.contains(w), "expected {w:?} in {err}");
            }
            assert!(!out.exists());
            continue;
        }
        run(case, &dir);
    }
    // A malformed tolerance file, against a good plan.
    let plan_path = dir.join("good-plan.json");
    std::fs::write(&plan_path, &plan).unwrap();
    let tol = dir.join("tol.toml");
    std::fs::write(&tol, "tracking_rms_deg = [1,\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_liftsim"))
        .arg("check")
        .arg(&plan_path)
        .arg("--tolerances")
        .arg(&tol)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("tol.toml"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
