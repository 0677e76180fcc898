//! Robustness of the planner: small changes of every shipped task (duration +-10 %, stature
//! +-3 cm, load +-2 kg, origin +-2 cm, destination 3 cm nearer or higher, the other sex), each
//! planned and checked in MuJoCo. A lift that a person makes is not impossible a few
//! centimetres or kilograms away: at least 95 % of the suite must solve and pass `check`, and
//! every case that does not must carry a diagnosis whose suggested change, applied, solves;
//! and no solved plan may pass a limit between its frames.
//!
//! The test counts outcomes, it does not time them. Run with `-- --nocapture` for the table.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use liftsim::body::subject::Sex;
use liftsim::check::{check_plan, CheckOptions, Tolerances};
use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, Plan, PlanOptions};
use liftsim::plan::read::read_plan;
use liftsim::plan::suggest::suggest_changes;
use liftsim::task::Task;

/// Least share of the suite that must solve and pass `check`.
const REQUIRED_SHARE: f64 = 0.95;

type Perturb = fn(&mut Task);

/// The perturbations, by name.
const PERTURBATIONS: [(&str, Perturb); 11] = [
    ("duration +10 %", |t| t.duration_s *= 1.1),
    ("duration -10 %", |t| t.duration_s *= 0.9),
    ("stature +3 cm", |t| t.subject.stature_m += 0.03),
    ("stature -3 cm", |t| t.subject.stature_m -= 0.03),
    ("load +2 kg", |t| t.container.mass_kg += 2.0),
    ("load -2 kg", |t| t.container.mass_kg -= 2.0),
    ("origin +2 cm", |t| t.origin.distance_m += 0.02),
    ("origin -2 cm", |t| t.origin.distance_m -= 0.02),
    ("destination 3 cm nearer", |t| {
        t.destination.distance_m -= 0.03
    }),
    ("destination 3 cm higher", |t| {
        t.destination.surface_height_m += 0.03
    }),
    ("other sex", |t| {
        t.subject.sex = match t.subject.sex {
            Sex::Male => Sex::Female,
            Sex::Female => Sex::Male,
        }
    }),
];

fn shipped_tasks() -> Vec<(String, Task)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            (stem, Task::from_file(&p).unwrap())
        })
        .collect()
}

/// One case's outcome.
struct Outcome {
    case: String,
    task: Task,
    plan: Plan,
    /// The failing checks of a solved plan (empty when it passed or did not solve).
    failing: Vec<String>,
}

impl Outcome {
    fn passed(&self) -> bool {
        self.plan.is_solved() && self.failing.is_empty()
    }
}

fn run_case(case: String, task: &Task, dir: &Path) -> Outcome {
    let plan = plan_task(task, &PlanOptions::default()).unwrap();
    let mut failing = Vec::new();
    if plan.is_solved() {
        std::fs::create_dir_all(dir).unwrap();
        write_plan(&plan, dir).unwrap();
        let input = read_plan(&dir.join("plan.json")).unwrap();
        let report = check_plan(&input, &Tolerances::default(), &CheckOptions::default()).unwrap();
        failing = report
            .checks
            .iter()
            .filter(|c| !c.pass)
            .map(|c| format!("{} ({})", c.name, c.detail))
            .collect();
    }
    Outcome {
        case,
        task: task.clone(),
        plan,
        failing,
    }
}

#[test]
fn small_changes_of_the_shipped_tasks_still_plan_and_pass_check() {
    let root = std::env::temp_dir().join(format!("liftsim-perturb-{}", std::process::id()));
    let mut cases: Vec<(String, Task)> = Vec::new();
    for (stem, task) in shipped_tasks() {
        for (name, perturb) in PERTURBATIONS {
            let mut t = task.clone();
            perturb(&mut t);
            cases.push((format!("{stem}: {name}"), t));
        }
    }
    let total = cases.len();
    let queue = Mutex::new(cases.into_iter().enumerate());
    let outcomes = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let Some((i, (case, task))) = queue.lock().unwrap().next() else {
                    break;
                };
                let o = run_case(case, &task, &root.join(i.to_string()));
                outcomes.lock().unwrap().push((i, o));
            });
        }
    });
    let mut outcomes = outcomes.into_inner().unwrap();
    outcomes.sort_by_key(|(i, _)| *i);
    let passed = outcomes.iter().filter(|(_, o)| o.passed()).count();
    let solved = outcomes.iter().filter(|(_, o)| o.plan.is_solved()).count();
    println!(
        "perturbation suite: {solved}/{total} solved, {passed}/{total} solved and passed check"
    );
    for (_, o) in &outcomes {
        if !o.passed() {
            println!(
                "  {}: {} {}{}",
                o.case,
                o.plan.status,
                o.plan.status_detail.as_deref().unwrap_or(""),
                if o.failing.is_empty() {
                    String::new()
                } else {
                    format!(" failing checks: {}", o.failing.join("; "))
                }
            );
        }
    }
    let _ = std::fs::remove_dir_all(&root);
    // Every solved plan holds its limits between its frames too (at 8 times its frames).
    let between: Vec<String> = outcomes
        .iter()
        .filter(|(_, o)| o.plan.is_solved())
        .filter_map(|(_, o)| {
            let check = o.plan.between_frames.as_ref()?;
            (!check.passed.is_empty()).then(|| format!("{}: {:?}", o.case, check.passed))
        })
        .collect();
    assert!(
        between.is_empty(),
        "solved plans passing a limit between their frames: {between:?}"
    );
    // Every case that does not pass is a plan that did not solve (a solved plan that fails the
    // check is the planner's error), and its diagnosis carries a change that, applied, solves.
    let mut undiagnosed = Vec::new();
    for (_, o) in outcomes.iter().filter(|(_, o)| !o.passed()) {
        if o.plan.is_solved() {
            undiagnosed.push(format!("{}: solved but fails check", o.case));
            continue;
        }
        let mut d = o
            .plan
            .diagnosis
            .clone()
            .expect("a plan that did not solve has a diagnosis");
        suggest_changes(&o.task, &PlanOptions::default(), &mut d);
        println!("  diagnosis of {}: {}", o.case, d.one_line());
        match d.change {
            Some(c) => {
                let changed = plan_task(&c.apply(&o.task), &PlanOptions::default()).unwrap();
                if !changed.is_solved() {
                    undiagnosed.push(format!(
                        "{}: the change '{}' does not solve",
                        o.case,
                        c.words()
                    ));
                }
            }
            None => undiagnosed.push(format!("{}: no change found ({})", o.case, d.search)),
        }
    }
    assert!(undiagnosed.is_empty(), "{undiagnosed:#?}");
    assert!(
        passed as f64 >= REQUIRED_SHARE * total as f64,
        "only {passed} of {total} perturbed tasks solved and passed check (at least {:.0} % \
         must)",
        100.0 * REQUIRED_SHARE
    );
}
