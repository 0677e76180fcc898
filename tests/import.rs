//! `liftsim import` end to end: a plan's own angles come back with its torques and
//! pass `check`; a box driven through the shins breaks clearance and fails `collisions`;
//! malformed files exit 2 naming the line and column and write nothing; torques from a file are
//! checked against MuJoCo's inverse dynamics, not trusted.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use serde_json::Value;

use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::task::Task;

const JOINTS: [&str; 5] = ["ankle", "knee", "hip", "shoulder", "elbow"];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn default_task() -> PathBuf {
    root().join("data/tasks/default.toml")
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("liftsim-import-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn liftsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_liftsim"))
        .args(args)
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// The default task planned once (its folder holds plan.json, plan.sto and plan.csv).
fn default_plan() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("plan");
        let plan = plan_task(
            &Task::from_file(&default_task()).unwrap(),
            &PlanOptions::default(),
        )
        .unwrap();
        assert!(plan.is_solved(), "{:?}", plan.status_detail);
        write_plan(&plan, &dir).unwrap();
        dir
    })
}

fn frames(plan: &Value) -> &Vec<Value> {
    plan["frames"].as_array().unwrap()
}

fn at(v: &Value, j: usize) -> f64 {
    v[j].as_f64().unwrap()
}

/// Imports `motion` for the default task into `out`; the command must succeed.
fn import(motion: &Path, out: &Path) -> Value {
    let o = liftsim(&[
        "import",
        s(motion),
        "--task",
        s(&default_task()),
        "-o",
        s(out),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    json(&out.join("plan.json"))
}

/// `liftsim check --json` of a plan: its exit code and its checks by name.
fn check(plan: &Path) -> (i32, Vec<Value>) {
    let o = liftsim(&["check", s(plan), "--json"]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    (
        o.status.code().unwrap(),
        v["checks"].as_array().unwrap().clone(),
    )
}

fn named<'a>(checks: &'a [Value], name: &str) -> &'a Value {
    checks.iter().find(|c| c["name"] == name).unwrap()
}

/// A CSV of the default plan's frames: `time`, the angles in degrees (each joint's plus
/// `edit(t, joint)` degrees) and, when `tau_factor` is given, `tau_<joint>` columns of the
/// plan's torques times it.
fn csv_of_plan(edit: impl Fn(f64, usize) -> f64, tau_factor: Option<f64>) -> String {
    let plan = json(&default_plan().join("plan.json"));
    let mut head = vec!["time".to_string()];
    head.extend(JOINTS.iter().map(|j| format!("{j}_deg")));
    if tau_factor.is_some() {
        head.extend(JOINTS.iter().map(|j| format!("tau_{j}")));
    }
    let mut text = head.join(",") + "\n";
    for f in frames(&plan) {
        let t = f["t"].as_f64().unwrap();
        let mut row = vec![t];
        row.extend((0..5).map(|j| at(&f["q"], j).to_degrees() + edit(t, j)));
        if let Some(k) = tau_factor {
            row.extend((0..5).map(|j| k * at(&f["tau"], j)));
        }
        let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        text += &(cells.join(",") + "\n");
    }
    text
}

/// The default plan's plan.sto (angles only, in degrees, 10 decimals) read back at the same
/// 60 frames: the angles are the plan's to the file's rounding, and the torques liftsim's
/// inverse dynamics of the re-differentiated angles. The 7-point derivatives are exact for
/// polynomials of degree 6; the plan's angles are of degree 8, so the error is the stencil's
/// truncation, largest at the two end frames, where the stencil is one-sided (acceleration
/// error of order h^5 q^(7), h = 20 ms): measured 1.5e-4 of each joint's largest |tau| (0.04 N
/// m). The test allows 1e-3. Such a motion is the plan itself: within every limit of the
/// planner and through `check`.
#[test]
fn a_plan_exported_as_sto_comes_back_with_its_torques_and_passes_check() {
    let dir = scratch("round-trip");
    let planned = json(&default_plan().join("plan.json"));
    let imported = import(&default_plan().join("plan.sto"), &dir);
    assert_eq!(imported["format"], "liftsim-plan/1");
    assert_eq!(imported["solver"], "import");
    assert_eq!(imported["status"], "imported");
    let rec = &imported["import"];
    assert_eq!(rec["tau_source"], "inverse_dynamics");
    assert_eq!(rec["kind"], "opensim_storage");
    assert_eq!(rec["resampled_from_frames"], 60);
    assert!(rec["filter_hz"].is_null());
    assert!(rec["differentiator"]
        .as_str()
        .unwrap()
        .contains("7 nearest samples"));
    let (a, b) = (frames(&planned), frames(&imported));
    assert_eq!(a.len(), b.len());
    for j in 0..5 {
        let peak = a.iter().map(|f| at(&f["tau"], j).abs()).fold(0.0, f64::max);
        let dtau = a
            .iter()
            .zip(b)
            .map(|(x, y)| (at(&x["tau"], j) - at(&y["tau"], j)).abs())
            .fold(0.0, f64::max);
        let dq = a
            .iter()
            .zip(b)
            .map(|(x, y)| (at(&x["q"], j) - at(&y["q"], j)).abs())
            .fold(0.0, f64::max);
        assert!(
            dtau <= 1e-3 * peak,
            "{}: |dtau| {dtau} N m of {peak}",
            JOINTS[j]
        );
        assert!(dq <= 1e-9, "{}: |dq| {dq} rad", JOINTS[j]);
    }
    // Every per-frame field a plan has, and the postures are the motion's ends.
    for f in b {
        for (field, n) in [
            ("strength", 5),
            ("com", 2),
            ("container", 3),
            ("qd", 5),
            ("qdd", 5),
        ] {
            assert_eq!(f[field].as_array().map(Vec::len), Some(n), "{field}");
        }
        assert!(f["cop_x"].is_f64());
    }
    let posture = &imported["task"]["posture"];
    for (which, frame) in [("initial_deg", &b[0]), ("final_deg", &b[b.len() - 1])] {
        for (j, name) in JOINTS.iter().enumerate() {
            let deg = posture[which][name].as_f64().unwrap();
            assert!(
                (deg - at(&frame["q"], j).to_degrees()).abs() < 1e-9,
                "{which}.{name}"
            );
        }
    }
    let constraints = imported["constraints"].as_array().unwrap();
    let broken: Vec<&Value> = constraints
        .iter()
        .filter(|c| c["satisfied"] != true)
        .collect();
    assert!(broken.is_empty(), "{broken:?}");
    for family in [
        "grip.origin",
        "grip.destination",
        "clearance.shank",
        "strength.hip.extension",
    ] {
        assert!(constraints.iter().any(|c| c["name"] == family), "{family}");
    }
    assert!(imported["diagnosis"].is_null());
    let (code, checks) = check(&dir.join("plan.json"));
    let failed: Vec<&Value> = checks.iter().filter(|c| c["pass"] != true).collect();
    assert_eq!(code, 0, "{failed:?}");
    let dynamics = named(&checks, "dynamics.mj_inverse");
    assert!(
        dynamics["detail"]
            .as_str()
            .unwrap()
            .contains("inverse dynamics of the motion"),
        "{dynamics}"
    );
    // compare reads the imported plan like any other.
    let o = liftsim(&[
        "compare",
        s(&default_plan().join("plan.json")),
        s(&dir.join("plan.json")),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0));
}

/// The same plan.sto low-passed at 6 Hz on the way in: recorded, zero phase (a lag would move
/// the torques everywhere), and the plan's torques kept within 1 % of each joint's largest
/// beyond 0.2 s from either end (measured 0.5 %; at the end frames the reflected ends pull the
/// accelerations toward zero).
#[test]
fn a_filtered_import_keeps_the_motion_away_from_its_ends() {
    let dir = scratch("filtered");
    let o = liftsim(&[
        "import",
        s(&default_plan().join("plan.sto")),
        "--task",
        s(&default_task()),
        "--filter-hz",
        "6",
        "-o",
        s(&dir),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let imported = json(&dir.join("plan.json"));
    assert_eq!(imported["import"]["filter_hz"], 6.0);
    assert_eq!(imported["import"]["filter_evened_samples"], false);
    let planned = json(&default_plan().join("plan.json"));
    let (a, b) = (frames(&planned), frames(&imported));
    let t_end = a[a.len() - 1]["t"].as_f64().unwrap();
    for j in 0..5 {
        let peak = a.iter().map(|f| at(&f["tau"], j).abs()).fold(0.0, f64::max);
        let inner = a
            .iter()
            .zip(b)
            .filter(|(f, _)| (0.2..=t_end - 0.2).contains(&f["t"].as_f64().unwrap()))
            .map(|(x, y)| (at(&x["tau"], j) - at(&y["tau"], j)).abs())
            .fold(0.0, f64::max);
        assert!(inner <= 0.01 * peak, "{}: {inner} N m of {peak}", JOINTS[j]);
    }
}

/// The default plan's arms swung back and down (shoulder -20 deg, elbow -60 deg at the peak of
/// a smooth bump over 0.05 to 0.45 s): the hands carry the box back through the shins. The
/// constraint report says so before any simulation, and MuJoCo finds the box in the shank.
#[test]
fn a_box_driven_through_the_shins_breaks_clearance_and_fails_collisions() {
    let dir = scratch("shins");
    let bump = |t: f64| {
        let (a, b) = (0.05, 0.45);
        if t > a && t < b {
            (std::f64::consts::PI * (t - a) / (b - a)).sin().powi(2)
        } else {
            0.0
        }
    };
    let edit = |t: f64, j: usize| match j {
        3 => -20.0 * bump(t),
        4 => -60.0 * bump(t),
        _ => 0.0,
    };
    let motion = dir.join("through_the_shins.csv");
    std::fs::write(&motion, csv_of_plan(edit, None)).unwrap();
    let out = dir.join("out");
    let o = liftsim(&[
        "import",
        s(&motion),
        "--task",
        s(&default_task()),
        "-o",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(0), "broken limits still import");
    let printed = String::from_utf8_lossy(&o.stdout);
    assert!(
        printed.contains("clearance.shank: the box would pass"),
        "{printed}"
    );
    let imported = json(&out.join("plan.json"));
    let shank = imported["constraints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "clearance.shank")
        .unwrap();
    assert_eq!(shank["satisfied"], false);
    assert!(
        shank["worst"].as_f64().unwrap() < 0.0,
        "the box inside the shank: {shank}"
    );
    let d = &imported["diagnosis"];
    assert!(d["limits"]
        .as_array()
        .unwrap()
        .iter()
        .any(|l| l["constraint"] == "clearance.shank"));
    let (code, checks) = check(&out.join("plan.json"));
    assert_eq!(code, 1);
    for name in ["collisions.force", "collisions.penetration"] {
        let c = named(&checks, name);
        assert_eq!(c["pass"], false, "{c}");
        assert!(
            c["detail"].as_str().unwrap().contains("shank-container"),
            "{c}"
        );
    }
}

/// Malformed motion files: exit 2, the message names the file, the line and the column, and
/// no output is written.
#[test]
fn malformed_files_exit_2_naming_line_and_column() {
    let dir = scratch("malformed");
    let cases: [(&str, &str, &[&str]); 5] = [
        ("word.csv", "time,ankle_deg,knee_deg,hip_deg,shoulder_deg,elbow_deg\n0,1,2,3,4,5\n0.1,1,2,x3,4,5\n", &["line 3, column 4", "`x3`"]),
        ("short.csv", "# a comment\ntime,ankle_deg,knee_deg,hip_deg,shoulder_deg,elbow_deg\n0,1,2,3,4,5\n0.1,1,2\n", &["line 4, column 4", "missing"]),
        (
            "backwards.sto",
            "Moco\ninDegrees=yes\nendheader\ntime\tankle\tknee\thip\tshoulder\telbow\n0\t1\t2\t3\t4\t5\n0.2\t1\t2\t3\t4\t5\n0.1\t1\t2\t3\t4\t5\n",
            &["line 7, column 1", "does not increase"],
        ),
        ("units.mot", "inDegrees=perhaps\nendheader\ntime\tknee\n", &["line 1, column 11"]),
        ("broken.json", "{\"format\": \"liftsim-plan/1\",\n  \"frames\": [1, 2,,]\n}\n", &["line 2 column"]),
    ];
    for (name, text, says) in cases {
        let file = dir.join(name);
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("out-{name}"));
        let o = liftsim(&[
            "import",
            s(&file),
            "--task",
            s(&default_task()),
            "-o",
            s(&out),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(name), "{name}: names the file: {err}");
        for w in says {
            assert!(err.contains(w), "{name}: expected {w:?} in {err}");
        }
        assert!(!out.exists(), "{name}: wrote {}", out.display());
    }
}

/// A CSV with the angles and the plan's torques times 1.1 in `tau_<joint>` columns: the torques
/// are the file's (`tau_source: file`), and `check`'s `dynamics.mj_inverse` measures them
/// against MuJoCo's inverse dynamics of the same motion: 10 % of each joint's largest torque
/// (to the differentiation's 1.5e-4), a failure, said to be the file's.
#[test]
fn torques_from_a_file_are_checked_against_mj_inverse() {
    let dir = scratch("file-tau");
    let motion = dir.join("with_torques.csv");
    std::fs::write(&motion, csv_of_plan(|_, _| 0.0, Some(1.1))).unwrap();
    let imported = import(&motion, &dir.join("out"));
    assert_eq!(imported["import"]["tau_source"], "file");
    let planned = json(&default_plan().join("plan.json"));
    for (a, b) in frames(&planned).iter().zip(frames(&imported)) {
        for j in 0..5 {
            assert!((1.1 * at(&a["tau"], j) - at(&b["tau"], j)).abs() < 1e-9);
        }
    }
    let (code, checks) = check(&dir.join("out/plan.json"));
    assert_eq!(code, 1);
    let c = named(&checks, "dynamics.mj_inverse");
    let v = c["value"].as_f64().unwrap();
    assert!((v - 0.1).abs() < 2e-3, "{c}");
    assert_eq!(c["pass"], false);
    assert!(
        c["detail"]
            .as_str()
            .unwrap()
            .contains("import.tau_source: file"),
        "{c}"
    );
}
