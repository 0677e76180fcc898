//! `liftsim sweep` and `liftsim batch`: the sweep's cross product, a batch
//! that records a bad task and finishes the others, resuming, sharding and merging, and the
//! command line's exit codes.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

use liftsim::batch::merge::merge_summaries;
use liftsim::batch::run::task_dir;
use liftsim::batch::source::read_tasks;
use liftsim::batch::summary::{read_summary_jsonl, SummaryRow};
use liftsim::batch::{run_batch, BatchOptions, Shard};
use liftsim::body::{AgeGroup, Sex};
use liftsim::check::{run_check, CheckOptions};
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::sweep::{expand, write_tasks_jsonl, PercentileTable, SweepSpec};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("liftsim-batch-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A sweep of 2 sexes x 2 stature percentiles x 1 mass percentile x 2 age groups x 1 container
/// x 2 loads x 1 x 1 x 1 x 1 x 1 = 16 tasks.
const SPEC: &str = r#"
name = "t"
frames = 30
[population]
sexes = ["male", "female"]
stature_percentiles = [5, 95]
mass_percentiles = [50]
age_groups = ["18-25", "65+"]
[[containers]]
name = "A"
length_m = 0.61
width_m = 0.30
height_m = 0.30
[tasks]
origin_heights_m = [0.0]
origin_distances_m = [0.38]
destination_heights_m = [0.76]
destination_distances_m = [0.72]
loads_kg = [5.0, 15.0]
durations_s = [1.0]
[niosh]
frequency_lifts_per_min = 2.0
"#;

fn spec(text: &str) -> liftsim::Result<SweepSpec> {
    SweepSpec::from_toml(
        text,
        Path::new("spec.toml"),
        &PercentileTable::nhanes_2021_2023().unwrap(),
    )
}

#[test]
fn sweep_expands_the_cross_product_in_the_documented_order() {
    let table = PercentileTable::nhanes_2021_2023().unwrap();
    let s = spec(SPEC).unwrap();
    assert_eq!(s.task_count(), 16);
    let tasks = expand(&s, &table, Path::new("spec.toml")).unwrap();
    assert_eq!(tasks.len(), 16);
    // The load varies fastest, then the age group, stature percentile, sex.
    let key = |k: usize| {
        let t = &tasks[k];
        (
            t.subject.sex,
            t.subject.stature_m,
            t.subject.age_group,
            t.container.mass_kg,
        )
    };
    let (m5, m95) = (
        table.row(Sex::Male, 5).unwrap(),
        table.row(Sex::Male, 95).unwrap(),
    );
    let f95 = table.row(Sex::Female, 95).unwrap();
    assert_eq!(key(0), (Sex::Male, m5.stature_m, AgeGroup::Young, 5.0));
    assert_eq!(key(1), (Sex::Male, m5.stature_m, AgeGroup::Young, 15.0));
    assert_eq!(key(2), (Sex::Male, m5.stature_m, AgeGroup::Old, 5.0));
    assert_eq!(key(4), (Sex::Male, m95.stature_m, AgeGroup::Young, 5.0));
    assert_eq!(key(15), (Sex::Female, f95.stature_m, AgeGroup::Old, 15.0));
    // Every task carries the spec's common fields and the 50th-percentile mass of its sex.
    for t in &tasks {
        assert_eq!(t.frames, 30);
        assert_eq!(t.niosh.frequency_lifts_per_min, 2.0);
        assert_eq!(
            t.subject.mass_kg,
            table.row(t.subject.sex, 50).unwrap().mass_kg
        );
        assert!(t.name.starts_with("t: "), "{}", t.name);
    }
    let mut names: Vec<&str> = tasks.iter().map(|t| t.name.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 16, "names must tell the tasks apart");

    // The tasks file reads back as the same tasks, with ids from the line numbers.
    let dir = temp("sweep");
    let file = dir.join("tasks.jsonl");
    write_tasks_jsonl(&tasks, &file).unwrap();
    let back = read_tasks(&file).unwrap();
    assert_eq!(back.len(), 16);
    for (k, b) in back.iter().enumerate() {
        assert_eq!(b.index, k);
        assert_eq!(b.id, format!("line-{:05}", k + 1));
        assert_eq!(b.task.as_ref().unwrap(), &tasks[k]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sweep_rejects_bad_specs_naming_the_field_and_the_fix() {
    let cases = [
        (
            SPEC.replace(r#"sexes = ["male", "female"]"#, "sexes = []"),
            "population.sexes is empty",
        ),
        (
            SPEC.replace(
                "stature_percentiles = [5, 95]",
                "stature_percentiles = [5, 42]",
            ),
            "population.stature_percentiles has 42",
        ),
        (
            SPEC.replace("loads_kg = [5.0, 15.0]", "loads_kg = [5.0, 5.0]"),
            "tasks.loads_kg lists 5 twice",
        ),
        (
            SPEC.replace("durations_s = [1.0]", "durations_s = [1.0]\nspeed = 2"),
            "unknown field `speed`",
        ),
        (
            SPEC.replace(
                r#"age_groups = ["18-25", "65+"]"#,
                r#"age_groups = ["30-40"]"#,
            ),
            "30-40",
        ),
    ];
    for (text, expected) in cases {
        let e = spec(&text).unwrap_err().to_string();
        assert!(
            e.starts_with("spec.toml: ") && e.contains(expected),
            "{expected}: {e}"
        );
    }
    // The lists are fine but one combination is not a valid task: the box would be behind the
    // ankle. The message names the combination and the task's field.
    let s = spec(&SPEC.replace(
        "origin_distances_m = [0.38]",
        "origin_distances_m = [0.38, 0.1]",
    ))
    .unwrap();
    let table = PercentileTable::nhanes_2021_2023().unwrap();
    let e = expand(&s, &table, Path::new("spec.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("0 m at 0.1 m") && e.contains("origin.distance_m"),
        "{e}"
    );
}

/// Five short tasks of a sweep, with a line that is not a valid task in the middle.
fn batch_file(dir: &Path) -> PathBuf {
    let table = PercentileTable::nhanes_2021_2023().unwrap();
    let s = spec(
        &SPEC
            .replace(r#"sexes = ["male", "female"]"#, r#"sexes = ["male"]"#)
            .replace(
                "stature_percentiles = [5, 95]",
                "stature_percentiles = [50]",
            )
            .replace(
                r#"age_groups = ["18-25", "65+"]"#,
                r#"age_groups = ["18-25"]"#,
            )
            .replace(
                "loads_kg = [5.0, 15.0]",
                "loads_kg = [3.0, 5.0, 8.0, 12.0, 15.0]",
            ),
    )
    .unwrap();
    let tasks = expand(&s, &table, Path::new("spec.toml")).unwrap();
    let mut lines: Vec<String> = tasks
        .iter()
        .map(|t| serde_json::to_string(t).unwrap())
        .collect();
    // Line 3: a negative container mass.
    let mut bad: serde_json::Value = serde_json::from_str(&lines[1]).unwrap();
    bad["container"]["mass_kg"] = (-4.0).into();
    lines.insert(2, bad.to_string());
    let file = dir.join("tasks.jsonl");
    std::fs::write(&file, lines.join("\n") + "\n").unwrap();
    file
}

fn modified(p: &Path) -> SystemTime {
    std::fs::metadata(p).unwrap().modified().unwrap()
}

#[test]
fn batch_records_a_bad_task_finishes_the_others_and_resumes() {
    let dir = temp("run");
    let file = batch_file(&dir);
    let out = dir.join("out");
    let options = BatchOptions {
        jobs: Some(2),
        ..BatchOptions::default()
    };
    let first = run_batch(&file, &out, &options).unwrap();
    assert_eq!((first.tasks_total, first.ran, first.skipped), (6, 6, 0));
    let rows = read_summary_jsonl(&out.join("summary.jsonl")).unwrap();
    let ids: Vec<&str> = rows.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "line-00001",
            "line-00002",
            "line-00003",
            "line-00004",
            "line-00005",
            "line-00006"
        ]
    );
    // The bad line is recorded with its error: where, which field, what is wrong.
    let bad = &rows[2];
    assert_eq!(
        (bad.status.as_str(), bad.check.as_str()),
        ("error", "not_run")
    );
    let e = bad.error.as_deref().unwrap();
    assert!(
        e.contains("line 3") && e.contains("container.mass_kg") && e.contains("greater than zero"),
        "{e}"
    );
    assert_eq!(first.errors, 1);
    // The others ran to the end: a plan each, a check for those that solved, a lifting index.
    let mut solved = 0;
    for r in rows.iter().filter(|r| r.index != 2) {
        let d = task_dir(&out, &r.id);
        assert!(d.join("plan.json").is_file() && d.join("task.json").is_file());
        assert!(r.lifting_index.is_none() || r.lifting_index.unwrap() > 0.0);
        assert!(r.lifting_risk.is_some(), "{r:?}");
        let peak = r.peak_utilisation.unwrap();
        assert!(peak.iter().all(|u| (0.0..10.0).contains(u)), "{peak:?}");
        if r.status == "solved" {
            solved += 1;
            assert!(["pass", "fail"].contains(&r.check.as_str()), "{r:?}");
            assert!(d.join("check.json").is_file());
            assert_eq!(r.check == "pass", r.failing_checks.is_empty());
            // A solved plan respects strength: utilisation at most 1 (solver tolerance).
            assert!(peak.iter().all(|&u| u <= 1.0 + 1e-3), "{peak:?}");
        } else {
            assert_eq!(r.check, "not_run");
            assert!(!d.join("check.json").exists());
        }
    }
    assert!(solved >= 1, "the light loads must solve: {rows:?}");
    // A task planned on a worker thread gives the same plan as on its own.
    let alone = plan_task(
        read_tasks(&file).unwrap()[0].task.as_ref().unwrap(),
        &PlanOptions::default(),
    )
    .unwrap();
    assert_eq!(alone.status, rows[0].status);
    assert_eq!(Some(alone.objective), rows[0].objective_s);
    // MuJoCo on a worker thread checks a plan as on the main thread.
    let solved_row = rows.iter().find(|r| r.status == "solved").unwrap();
    let alone_dir = dir.join("alone");
    std::fs::create_dir_all(&alone_dir).unwrap();
    let plan_copy = alone_dir.join("plan.json");
    std::fs::copy(task_dir(&out, &solved_row.id).join("plan.json"), &plan_copy).unwrap();
    run_check(&plan_copy, None, &CheckOptions::default()).unwrap();
    let check_json = |p: PathBuf| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    assert_eq!(
        check_json(alone_dir.join("check.json")),
        check_json(task_dir(&out, &solved_row.id).join("check.json"))
    );
    // The CSV has the header and one line per task.
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7);
    assert!(csv.starts_with("index,id,name,status,objective_s,peak_utilisation_ankle,"));

    // Interrupted: task 4 lost its marker. Only it runs again; the others keep their files.
    let lost = task_dir(&out, "line-00004");
    std::fs::remove_file(lost.join("row.json")).unwrap();
    let kept = task_dir(&out, "line-00001").join("plan.json");
    let (kept_before, lost_before) = (modified(&kept), modified(&lost.join("plan.json")));
    let second = run_batch(&file, &out, &options).unwrap();
    assert_eq!((second.ran, second.skipped), (1, 5));
    assert_eq!(modified(&kept), kept_before);
    assert!(modified(&lost.join("plan.json")) > lost_before);
    let again = read_summary_jsonl(&out.join("summary.jsonl")).unwrap();
    assert_eq!(
        again.len(),
        6,
        "one row per task, no duplicate after resuming"
    );
    assert_eq!(again[3].objective_s, rows[3].objective_s);

    // A changed line runs again (its fingerprint changed); nothing else does.
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(&file, text.replace("-4.0", "-5.0")).unwrap();
    let third = run_batch(&file, &out, &options).unwrap();
    assert_eq!((third.ran, third.skipped), (1, 5));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Tasks that fail fast (each line is missing `duration_s`): sharding and merging do not
/// depend on what a task does.
fn quick_file(dir: &Path, n: usize) -> PathBuf {
    let lines: Vec<String> = (0..n)
        .map(|k| format!("{{\"name\": \"task {k}\"}}"))
        .collect();
    let file = dir.join("quick.jsonl");
    std::fs::write(&file, lines.join("\n")).unwrap();
    file
}

fn ids(rows: &[SummaryRow]) -> Vec<String> {
    rows.iter().map(|r| r.id.clone()).collect()
}

#[test]
fn shards_are_disjoint_deterministic_and_merge_into_the_whole() {
    let dir = temp("shards");
    let file = quick_file(&dir, 10);
    let run = |shard: Shard, out: &Path| {
        let o = BatchOptions {
            jobs: Some(2),
            shard: Some(shard),
            ..BatchOptions::default()
        };
        run_batch(&file, out, &o).unwrap();
        read_summary_jsonl(&out.join("summary.jsonl")).unwrap()
    };
    let outs: Vec<PathBuf> = (0..3).map(|i| dir.join(format!("shard-{i}"))).collect();
    let shards: Vec<Vec<SummaryRow>> = (0..3)
        .map(|i| run(Shard { index: i, count: 3 }, &outs[i]))
        .collect();
    // Round-robin: shard i holds the tasks whose position mod 3 is i.
    for (i, rows) in shards.iter().enumerate() {
        let expected: Vec<String> = (0..10)
            .filter(|k| k % 3 == i)
            .map(|k| format!("line-{:05}", k + 1))
            .collect();
        assert_eq!(ids(rows), expected);
    }
    // The same shard again, elsewhere, picks the same tasks.
    assert_eq!(
        ids(&run(Shard { index: 1, count: 3 }, &dir.join("again"))),
        ids(&shards[1])
    );
    // Merged: every task once, in order.
    let merged = dir.join("merged");
    let m = merge_summaries(&outs, &merged).unwrap();
    assert_eq!(m.rows, 10);
    let all = read_summary_jsonl(&merged.join("summary.jsonl")).unwrap();
    let whole: Vec<String> = (1..=10).map(|k| format!("line-{k:05}")).collect();
    assert_eq!(ids(&all), whole);
    assert_eq!(
        std::fs::read_to_string(merged.join("summary.csv"))
            .unwrap()
            .lines()
            .count(),
        11
    );
    // Merging a shard twice is refused, naming the task and both folders.
    let e = merge_summaries(&[outs[0].clone(), outs[0].clone()], &dir.join("twice"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("line-00001") && e.contains("shard-0"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn liftsim(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_liftsim"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cli_exits_2_for_bad_shards_jobs_and_paths() {
    let dir = temp("cli");
    let file = quick_file(&dir, 2);
    let (f, o) = (file.to_str().unwrap(), dir.join("out"));
    let o = o.to_str().unwrap();
    for shard in ["3/3", "1/0", "x/2", "2", "-1/4"] {
        let (code, _, err) = liftsim(&["batch", f, "-o", o, "--shard", shard]);
        assert_eq!(code, Some(2), "--shard {shard}: {err}");
        assert!(err.contains("--shard") && err.contains(shard), "{err}");
    }
    let (code, _, err) = liftsim(&["batch", f, "-o", o, "--jobs", "0"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--jobs"), "{err}");
    let missing = dir.join("missing.jsonl");
    let (code, _, err) = liftsim(&["batch", missing.to_str().unwrap(), "-o", o]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("missing.jsonl"), "{err}");
    let (code, _, err) = liftsim(&["batch", "--merge", dir.to_str().unwrap(), "-o", o]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("summary.jsonl"), "{err}");
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        SPEC.replace("mass_percentiles = [50]", "mass_percentiles = []"),
    )
    .unwrap();
    let (code, _, err) = liftsim(&["sweep", spec.to_str().unwrap(), "-o", o]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("population.mass_percentiles is empty"),
        "{err}"
    );
    // A good run of bad tasks still exits 0: every task has its row.
    let (code, out, err) = liftsim(&["batch", f, "-o", o, "--shard", "0/1"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("2 tasks") && out.contains("2 errors"), "{out}");
    assert!(err.contains("[1/2]") && err.contains("[2/2]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_folder_of_task_files_gives_ids_from_the_file_stems() {
    let dir = temp("folder");
    for f in ["default.toml", "paper_fk_a.toml", "woman_fk_a.toml"] {
        std::fs::copy(Path::new("data/tasks").join(f), dir.join(f)).unwrap();
    }
    std::fs::write(dir.join("broken.json"), "{\"duration_s\": 1.0}").unwrap();
    std::fs::write(dir.join("notes.txt"), "not a task").unwrap();
    std::fs::write(dir.join(".default.toml.swp"), "editor swap file").unwrap();
    let tasks = read_tasks(&dir).unwrap();
    let got: Vec<(&str, bool)> = tasks
        .iter()
        .map(|t| (t.id.as_str(), t.task.is_ok()))
        .collect();
    assert_eq!(
        got,
        [
            ("broken", false),
            ("default", true),
            ("paper_fk_a", true),
            ("woman_fk_a", true)
        ]
    );
    let e = tasks[0].task.as_ref().unwrap_err();
    assert!(
        e.contains("broken.json") && e.contains("missing field"),
        "{e}"
    );
    // Two files with one stem would share a folder: refused.
    std::fs::copy(dir.join("default.toml"), dir.join("default.json")).unwrap();
    let e = read_tasks(&dir).unwrap_err().to_string();
    assert!(e.contains("`default`") && e.contains("rename"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
