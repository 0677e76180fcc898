//! `liftsim compare` end to end: hand-computed sums of squares and
//! discordant pairs, a plan against itself and against its own `plan.sto`, degrees against
//! radians, OpenSim names with their sign conversions, time windows, and bad input exiting 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::read::{read_plan, PlanFrame};
use liftsim::task::Task;
use serde_json::Value;

const JOINTS: [&str; 5] = ["ankle", "knee", "hip", "shoulder", "elbow"];

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("liftsim-compare-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The default lift, planned once for all tests: its folder (plan.json, plan.sto, plan.csv).
fn plan_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("plan");
        let task = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/default.toml");
        let plan = plan_task(&Task::from_file(&task).unwrap(), &PlanOptions::default()).unwrap();
        assert!(plan.is_solved());
        write_plan(&plan, &dir).unwrap();
        dir
    })
}

fn frames() -> Vec<PlanFrame> {
    read_plan(&plan_dir().join("plan.json")).unwrap().frames
}

fn liftsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_liftsim"))
        .args(args)
        .output()
        .unwrap()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `compare --json` and returns the report.
fn compare_json(predicted: &Path, measured: &Path, extra: &[&str]) -> Value {
    let mut args = vec!["compare", path(predicted), path(measured), "--json"];
    args.extend_from_slice(extra);
    let out = liftsim(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn figure(v: &Value, joint: &str, key: &str) -> f64 {
    v["joints"][joint][key]
        .as_f64()
        .unwrap_or_else(|| panic!("joints.{joint}.{key} in {v}"))
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b}");
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A CSV of the plan's angles: `time` plus one column per joint named `name(joint)`, the
/// values mapped by `value(joint index, angle [rad])`, times shifted by `shift` [s].
fn plan_table(
    sep: &str,
    header: &str,
    names: &[String],
    shift: f64,
    value: impl Fn(usize, f64) -> Vec<f64>,
) -> String {
    let mut s = format!("{header}\n{}{sep}{}\n", "time", names.join(sep));
    for f in frames() {
        let mut cells = vec![format!("{:.12}", f.t + shift)];
        for (i, q) in f.q.iter().enumerate() {
            cells.extend(value(i, *q).iter().map(|v| format!("{v:.15}")));
        }
        s.push_str(&cells.join(sep));
        s.push('\n');
    }
    s
}

#[test]
fn hand_computed_four_stage_case_through_the_command() {
    // 4 stages, 5 points. Predicted on [0, 1] s, measured on another clock, [2, 4] s.
    // knee  P = 0, .2, .5, .4, .4   A = 0, .1, .6, .7, .3
    //   d = 0, .1, -.1, -.3, .1: SSD = .01 + .01 + .09 + .01 = .12 rad^2, RMS = sqrt(.12 / 5);
    //   P rises, rises, falls, is level; A rises, rises, rises, falls: stages 3 and 4 are
    //   discordant (falling against rising, level against falling): 2 pairs.
    //   Correlation: means .3, .34; sum dP dA = .21, sum dP^2 = .16, sum dA^2 = .372.
    // hip   A = P + 0.05: SSD = 5 x .0025 = .0125, RMS .05, no discordant pair, r = 1.
    let dir = scratch("hand");
    let p = write(
        &dir,
        "p.csv",
        "time,knee_rad,hip_rad\n0,0,0.1\n0.25,0.2,0.2\n0.5,0.5,0.3\n0.75,0.4,0.2\n1,0.4,0.1\n",
    );
    let a = write(
        &dir,
        "a.csv",
        "t_s,knee,hip\n2,0,0.15\n2.5,0.1,0.25\n3,0.6,0.35\n3.5,0.7,0.25\n4,0.3,0.15\n",
    );
    let v = compare_json(&p, &a, &["--stages", "4", "--units", "rad"]);
    assert_eq!(v["stages"], 4);
    close(figure(&v, "knee", "ssd_rad2"), 0.12, 1e-12);
    assert_eq!(v["joints"]["knee"]["discordant_pairs"], 2);
    close(figure(&v, "knee", "rms_rad"), (0.12f64 / 5.0).sqrt(), 1e-12);
    close(
        figure(&v, "knee", "correlation"),
        0.21 / (0.16f64 * 0.372).sqrt(),
        1e-12,
    );
    close(figure(&v, "hip", "ssd_rad2"), 0.0125, 1e-12);
    assert_eq!(v["joints"]["hip"]["discordant_pairs"], 0);
    close(figure(&v, "hip", "rms_rad"), 0.05, 1e-12);
    close(figure(&v, "hip", "correlation"), 1.0, 1e-12);
    assert_eq!(v["measured"]["window_s"], serde_json::json!([2.0, 4.0]));
    // Only knee and hip were given: the others are in neither file and not mentioned.
    let keys: Vec<&str> = v["joints"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(keys, ["knee", "hip"]);

    // The table says the same.
    let out = liftsim(&[
        "compare",
        path(&p),
        path(&a),
        "--stages",
        "4",
        "--units",
        "rad",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let table = String::from_utf8(out.stdout).unwrap();
    let knee = table.lines().find(|l| l.starts_with("knee ")).unwrap();
    assert!(knee.contains("0.1200") && knee.contains("2 / 4"), "{table}");
    assert!(table.contains("SSD [rad^2]"), "{table}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_report_has_the_stable_json_shape() {
    let plan = plan_dir().join("plan.json");
    let v = compare_json(&plan, &plan, &[]);
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(
        keys,
        [
            "format",
            "stages",
            "joints",
            "skipped",
            "predicted",
            "measured"
        ]
    );
    assert_eq!(v["format"], "liftsim-compare/1");
    assert_eq!(v["stages"], 20);
    let joints: Vec<&str> = v["joints"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(joints, JOINTS);
    for j in JOINTS {
        let k: Vec<&str> = v["joints"][j]
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        assert_eq!(
            k,
            ["ssd_rad2", "discordant_pairs", "rms_rad", "correlation"]
        );
    }
}

#[test]
fn a_plan_compared_with_itself_is_all_zero() {
    let plan = plan_dir().join("plan.json");
    let v = compare_json(&plan, &plan, &[]);
    for j in JOINTS {
        assert_eq!(figure(&v, j, "ssd_rad2"), 0.0, "{j}");
        assert_eq!(v["joints"][j]["discordant_pairs"], 0, "{j}");
        assert_eq!(figure(&v, j, "rms_rad"), 0.0, "{j}");
        close(figure(&v, j, "correlation"), 1.0, 1e-12);
    }
}

#[test]
fn a_plan_against_its_own_sto_is_near_zero() {
    // plan.sto holds the same angles in degrees with 10 decimals: this proves the .sto reader
    // and its inDegrees handling.
    let d = plan_dir();
    let v = compare_json(&d.join("plan.json"), &d.join("plan.sto"), &[]);
    assert_eq!(v["measured"]["kind"], "OpenSim storage");
    assert_eq!(v["measured"]["columns"]["knee"], "knee [deg]");
    for j in JOINTS {
        assert!(figure(&v, j, "ssd_rad2") < 1e-18, "{j}: {v}");
        assert!(figure(&v, j, "rms_rad") < 1e-9, "{j}");
        assert_eq!(v["joints"][j]["discordant_pairs"], 0, "{j}");
        close(figure(&v, j, "correlation"), 1.0, 1e-9);
    }
    // Its plan.csv too (q_<joint>_rad columns; the other columns are ignored with a note).
    let v = compare_json(&d.join("plan.json"), &d.join("plan.csv"), &[]);
    for j in JOINTS {
        assert!(figure(&v, j, "ssd_rad2") < 1e-18, "{j}");
    }
    assert!(v["measured"]["notes"][0]
        .as_str()
        .unwrap()
        .contains("ignored"));
}

#[test]
fn a_csv_in_degrees_and_one_in_radians_give_the_same_result() {
    let dir = scratch("units");
    let names =
        |suffix: &str| -> Vec<String> { JOINTS.iter().map(|j| format!("{j}{suffix}")).collect() };
    let deg = write(
        &dir,
        "deg.csv",
        &plan_table(",", "# degrees by suffix", &names("_deg"), 0.0, |_, q| {
            vec![q.to_degrees()]
        }),
    );
    let rad = write(
        &dir,
        "rad.csv",
        &plan_table(",", "# radians by --units", &names(""), 0.0, |_, q| vec![q]),
    );
    // Tab-separated degrees without suffix, declared by --units deg.
    let tab = write(
        &dir,
        "tab.csv",
        &plan_table("\t", "# tabs", &names(""), 0.0, |_, q| vec![q.to_degrees()]),
    );
    let plan = plan_dir().join("plan.json");
    let a = compare_json(&plan, &deg, &["--units", "rad"]);
    let b = compare_json(&plan, &rad, &["--units", "rad"]);
    let c = compare_json(&plan, &tab, &["--units", "deg"]);
    for j in JOINTS {
        for k in ["ssd_rad2", "rms_rad"] {
            close(figure(&a, j, k), figure(&b, j, k), 1e-12);
            close(figure(&c, j, k), figure(&b, j, k), 1e-12);
        }
        assert!(figure(&a, j, "ssd_rad2") < 1e-18, "{j}");
        assert_eq!(
            a["joints"][j]["discordant_pairs"],
            b["joints"][j]["discordant_pairs"]
        );
    }
    let v = compare_json(&deg, &rad, &["--units", "rad"]);
    for j in JOINTS {
        assert!(figure(&v, j, "ssd_rad2") < 1e-18, "{j}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn opensim_names_are_converted_with_their_signs() {
    let dir = scratch("opensim");
    // gait2392: knee flexion negative; the hip split into hip_flexion_r (3/4) and a flexed
    // lumbar spine (lumbar_extension = -1/4 of liftsim's hip); times start at 0.5 s as IK
    // output of a trimmed trial might; pelvis_tilt and subtalar_angle_r are ignored.
    let gait2392 = |i: usize, q: f64| -> Vec<f64> {
        let d = q.to_degrees();
        match i {
            0 => vec![d, 0.0],              // ankle_angle_r, subtalar_angle_r
            1 => vec![-d],                  // knee_angle_r
            2 => vec![0.75 * d, -0.25 * d], // hip_flexion_r, lumbar_extension
            _ => vec![d],                   // arm_flex_r, elbow_flex_r
        }
    };
    let names: Vec<String> = [
        "ankle_angle_r",
        "subtalar_angle_r",
        "knee_angle_r",
        "hip_flexion_r",
        "lumbar_extension",
        "arm_flex_r",
        "elbow_flex_r",
    ]
    .map(String::from)
    .to_vec();
    let body = plan_table(
        "\t",
        "Coordinates\nversion=1\ninDegrees=yes\nendheader",
        &names,
        0.5,
        gait2392,
    );
    let mot = write(&dir, "ik.mot", &body);
    let plan = plan_dir().join("plan.json");
    let v = compare_json(&plan, &mot, &["--opensim-model", "gait2392"]);
    for j in JOINTS {
        assert!(figure(&v, j, "ssd_rad2") < 1e-18, "{j}: {v}");
        assert_eq!(v["joints"][j]["discordant_pairs"], 0, "{j}");
    }
    assert_eq!(
        v["measured"]["columns"]["knee"],
        "-knee_angle_r [deg] (gait2392)"
    );
    assert_eq!(
        v["measured"]["columns"]["hip"],
        "hip_flexion_r - lumbar_extension [deg]"
    );
    assert_eq!(v["measured"]["window_s"][0], 0.5);

    // Read as a Rajagopal file, the same knee column is the mirror image of the plan's knee.
    let v = compare_json(&plan, &mot, &["--opensim-model", "rajagopal"]);
    assert!(figure(&v, "knee", "correlation") < -0.999999, "{v}");
    assert!(figure(&v, "knee", "ssd_rad2") > 1.0);
    assert!(figure(&v, "hip", "ssd_rad2") < 1e-18);

    // A Rajagopal CSV: knee flexion positive, left side only, units by suffix.
    let names: Vec<String> = [
        "ankle_angle_l",
        "knee_angle_l",
        "hip_flexion_l",
        "arm_flex_l",
        "elbow_flex_l",
    ]
    .iter()
    .map(|n| format!("{n}_deg"))
    .collect();
    let csv = write(
        &dir,
        "rajagopal.csv",
        &plan_table(",", "# Rajagopal 2015", &names, 0.0, |_, q| {
            vec![q.to_degrees()]
        }),
    );
    let v = compare_json(&plan, &csv, &["--opensim-model", "rajagopal"]);
    for j in JOINTS {
        assert!(figure(&v, j, "ssd_rad2") < 1e-18, "{j}");
    }
    // Without lumbar_extension the hip is hip_flexion alone, and a note says so.
    let notes = v["measured"]["notes"].to_string();
    assert!(notes.contains("no lumbar_extension"), "{notes}");

    // Without --opensim-model the knee's sign is unknown: exit 2, with the fix.
    let out = liftsim(&["compare", path(&plan), path(&mot)]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--opensim-model gait2392|rajagopal"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_window_picks_the_lift_out_of_a_longer_recording() {
    // The plan's angles 0.5 s into a recording that starts and ends with 0.5 s of standing
    // still in the start and end postures.
    let dir = scratch("window");
    let f = frames();
    let t_end = f.last().unwrap().t;
    let mut s = String::from("time,ankle,knee,hip,shoulder,elbow\n");
    let row = |t: f64, q: &[f64; 5]| {
        let cells: Vec<String> = q.iter().map(|v| format!("{v:.15}")).collect();
        format!("{t:.12},{}\n", cells.join(","))
    };
    s += &row(0.0, &f[0].q);
    for fr in &f {
        s += &row(fr.t + 0.5, &fr.q);
    }
    s += &row(t_end + 1.0, &f.last().unwrap().q);
    let rec = write(&dir, "recording.csv", &s);
    let plan = plan_dir().join("plan.json");
    let window = format!("0.5,{}", t_end + 0.5);
    let v = compare_json(
        &plan,
        &rec,
        &["--units", "rad", "--measured-window", &window],
    );
    for j in JOINTS {
        assert!(figure(&v, j, "ssd_rad2") < 1e-12, "{j}: {v}");
        assert_eq!(v["joints"][j]["discordant_pairs"], 0, "{j}");
    }
    // Over the whole recording the stages no longer line up.
    let v = compare_json(&plan, &rec, &["--units", "rad"]);
    assert!(figure(&v, "knee", "ssd_rad2") > 0.01, "{v}");
    // --window applies to both sides: the plan has no 0.5 s before its start.
    let out = liftsim(&[
        "compare",
        path(&plan),
        path(&rec),
        "--units",
        "rad",
        "--window",
        &window,
    ]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_joint_missing_from_one_side_is_skipped_and_one_in_neither_is_an_error() {
    let dir = scratch("skip");
    let csv = write(&dir, "k.csv", "time,knee_deg\n0,90\n1.2,10\n");
    let plan = plan_dir().join("plan.json");
    let v = compare_json(&plan, &csv, &[]);
    let keys: Vec<&str> = v["joints"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(keys, ["knee"]);
    assert_eq!(v["skipped"]["hip"], "not in the measured motion");
    let out = liftsim(&["compare", path(&plan), path(&csv)]);
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("hip skipped: not in the measured motion"),
        "{table}"
    );
    let out = liftsim(&["compare", path(&csv), path(&csv), "--joints", "knee,hip"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("neither"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let dir = scratch("bad");
    let good = write(&dir, "good.csv", "time,knee_deg\n0,90\n1,10\n");
    let cases: Vec<(&str, &str, Vec<&str>, &str)> = vec![
        (
            "no_time.csv",
            "knee_deg,hip_deg\n1,2\n3,4\n",
            vec![],
            "no time column",
        ),
        (
            "backwards.csv",
            "time,knee_deg\n0,1\n0.5,2\n0.4,3\n",
            vec![],
            "does not increase",
        ),
        (
            "unitless.csv",
            "time,knee\n0,1\n1,2\n",
            vec![],
            "does not say its unit",
        ),
        (
            "grad.csv",
            "time,knee\n0,1\n1,2\n",
            vec!["--units", "grad"],
            "--units",
        ),
        ("empty.csv", "", vec![], "empty"),
        ("empty.mot", "", vec![], "empty"),
        (
            "noheader.sto",
            "time\tknee\n0\t1\n1\t2\n",
            vec![],
            "endheader",
        ),
        (
            "simm.mot",
            "trial\nendheader\ntime\tknee\n0\t1\n1\t2\n",
            vec![],
            "inDegrees",
        ),
        (
            "motion.txt",
            "time,knee_deg\n0,1\n1,2\n",
            vec![],
            "unknown file kind",
        ),
        (
            "nojoint.csv",
            "time,frame\n0,1\n1,2\n",
            vec![],
            "no joint angle column",
        ),
        (
            "ok.csv",
            "time,knee_deg\n0,1\n1,2\n",
            vec!["--stages", "1"],
            "--stages",
        ),
        (
            "ok2.csv",
            "time,knee_deg\n0,1\n1,2\n",
            vec!["--joints", "neck"],
            "--joints",
        ),
        (
            "ok3.csv",
            "time,knee_deg\n0,1\n1,2\n",
            vec!["--measured-window", "0.5,1.5"],
            "no extrapolation",
        ),
        (
            "ok4.csv",
            "time,knee_deg\n0,1\n1,2\n",
            vec!["--opensim-model", "arm26"],
            "--opensim-model",
        ),
    ];
    for (name, text, extra, expect) in cases {
        let p = write(&dir, name, text);
        let mut args = vec!["compare", path(&good), path(&p)];
        args.extend(extra.iter().copied());
        let out = liftsim(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(out.stdout.is_empty(), "{name}");
        assert!(
            err.starts_with("liftsim: error:") && err.contains(expect),
            "{name}: {err}"
        );
    }
    let out = liftsim(&["compare", path(&good), path(&dir.join("missing.csv"))]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}
