//! The validator's own proof: good plans of the paper's four tasks and of
//! the default task pass every check, each injected fault fails the check meant to catch it,
//! and the default tolerances separate the two. The test prints the separation table (the
//! page docs/simulate-and-check.md quotes it): per check, the worst value over the good plans, the limit, and the
//! mildest value over the faults that check must catch.
//!
//! Run with `cargo test --release --test check_sweep -- --nocapture` to see the table.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use liftsim::check::report::Bound;
use liftsim::check::{check_plan, CheckOptions, CheckReport, Tolerances};
use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, PlanOptions};
use liftsim::plan::read::{read_plan, PlanInput};
use liftsim::task::{JointLimitOverride, Task};

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("liftsim-sweep-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn task_file(name: &str) -> Task {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("data/tasks/{name}.toml"));
    Task::from_file(&path).unwrap()
}

fn planned(task: &Task, options: &PlanOptions, dir: &Path) -> PlanInput {
    let plan = plan_task(task, options).unwrap();
    assert!(
        plan.is_solved(),
        "{} did not solve: {} {:?}",
        task.name,
        plan.status,
        plan.status_detail
    );
    write_plan(&plan, dir).unwrap();
    read_plan(&dir.join("plan.json")).unwrap()
}

/// One fault: its name, the plan (and options) to check, and the checks that must fail.
struct Fault {
    name: String,
    plan: PlanInput,
    options: CheckOptions,
    caught_by: &'static [&'static str],
    /// Geom pairs the failing collision check's detail must all name, if any.
    contact: &'static [&'static str],
}

fn scaled_torque(plan: &PlanInput, joint: usize, factor: f64) -> PlanInput {
    let mut p = plan.clone();
    for f in &mut p.frames {
        f.tau[joint] *= factor;
    }
    p
}

/// The torque profile shifted later by `share` of T (linear interpolation between frames,
/// the first frame's torque held before it).
fn late_torques(plan: &PlanInput, share: f64) -> PlanInput {
    let shift = share * plan.duration_s();
    let tau_at = |t: f64| -> [f64; 5] {
        let t = t.clamp(0.0, plan.duration_s());
        let k = plan
            .frames
            .iter()
            .rposition(|f| f.t <= t)
            .unwrap_or(0)
            .min(plan.frames.len() - 2);
        let (a, b) = (&plan.frames[k], &plan.frames[k + 1]);
        let w = (t - a.t) / (b.t - a.t);
        std::array::from_fn(|j| a.tau[j] * (1.0 - w) + b.tau[j] * w)
    };
    let mut p = plan.clone();
    for f in &mut p.frames {
        f.tau = tau_at(f.t - shift);
    }
    p
}

/// The task planned with the container's clearance at -10 cm (the box allowed 10 cm into the
/// body and the surfaces): a consistent plan whose box passes through the shins (and, with a
/// table, through its front edge).
fn through_the_body(task: &Task, dir: &Path) -> PlanInput {
    let mut options = PlanOptions::default();
    options.problem.clearance_m = -0.1;
    planned(task, &options, dir)
}

fn narrowed_hip(plan: &PlanInput) -> PlanInput {
    let mut p = plan.clone();
    p.task.limits.insert(
        "hip".into(),
        JointLimitOverride {
            max_deg: Some(90.0),
            ..Default::default()
        },
    );
    p
}

fn faults_of(task: &str, plan: &PlanInput, dir: &Path) -> Vec<Fault> {
    let plain = CheckOptions::default();
    let mut out = vec![
        Fault {
            name: format!("{task}: hip torque x 1.2"),
            plan: scaled_torque(plan, 2, 1.2),
            options: plain,
            caught_by: &["dynamics.mj_inverse", "tracking.feedback_share"],
            contact: &[],
        },
        // The knee carries a small part of the torque (a semi-squat's hip carries most of
        // it), so the whole lift's feedback share rises only to about 2 %; the knee's own
        // share must rise as well (below).
        Fault {
            name: format!("{task}: knee torque x 0.8"),
            plan: scaled_torque(plan, 1, 0.8),
            options: plain,
            caught_by: &["dynamics.mj_inverse", "tracking.feedback_share"],
            contact: &[],
        },
        Fault {
            name: format!("{task}: torques 5 % of T late"),
            plan: late_torques(plan, 0.05),
            options: plain,
            caught_by: &["dynamics.mj_inverse"],
            contact: &[],
        },
        Fault {
            name: format!("{task}: container 30 % heavier in simulation"),
            plan: plan.clone(),
            options: CheckOptions {
                container_mass_scale: 1.3,
            },
            caught_by: &["tracking.feedback_share"],
            contact: &[],
        },
        Fault {
            name: format!("{task}: planned with the clearance at -10 cm (box through the legs)"),
            plan: through_the_body(&task_file(task), &dir.join("through")),
            options: plain,
            caught_by: &["collisions.force"],
            // With a table, the box or the forearm carrying it passes through its front edge
            // (a squatting start takes the box low under the edge, the forearm first).
            contact: if plan.task.destination.has_surface() {
                &[
                    "shank-container|thigh-container",
                    "destination_surface-container|forearm_hand-destination_surface",
                ]
            } else {
                &["shank-container|thigh-container"]
            },
        },
        Fault {
            name: format!("{task}: hip range narrowed to 90 deg"),
            plan: narrowed_hip(plan),
            options: plain,
            caught_by: &["kinematics.range_of_motion"],
            contact: &[],
        },
    ];
    if plan.task.destination.has_surface() {
        let mut nearer = plan.clone();
        nearer.task.destination.edge_inset_m += table_gap_m(plan) + 0.03;
        out.push(Fault {
            name: format!(
                "{task}: table 3 cm past the box's nearest approach (box through its front edge)"
            ),
            plan: nearer,
            options: plain,
            caught_by: &["collisions.force"],
            contact: &["destination_surface-container"],
        });
    }
    out
}

/// The plan's nearest horizontal approach of the box's far face to the destination table's
/// front edge while the box spans the height of the table's top [m] (0 when it never does):
/// moving the table that much nearer brings the box to its edge.
fn table_gap_m(plan: &PlanInput) -> f64 {
    let c = &plan.task.container;
    let d = &plan.task.destination;
    let (hw, hh) = (0.5 * c.width_m, 0.5 * c.height_m);
    let edge_x = d.distance_m - hw - d.edge_inset_m;
    let text = std::fs::read_to_string(&plan.path).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["frames"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|f| {
            let (x, z) = (f["container"][0].as_f64()?, f["container"][1].as_f64()?);
            // The table's top is a thin slab: only a box that spans its height meets its edge.
            (z - hh < d.surface_height_m && z + hh > d.surface_height_m)
                .then_some(edge_x - (x + hw))
        })
        .filter(|gap| *gap > 0.0)
        .fold(None, |m: Option<f64>, g| Some(m.map_or(g, |m| m.min(g))))
        .unwrap_or(0.0)
}

/// A plan of the default lift (its far reach onto the table binds the balance) made with a
/// balance constraint 6 cm too lax (the centre of pressure allowed 6 cm past the toes, which the
/// optimum uses): in MuJoCo the foot must tip or lift.
fn centre_of_pressure_off_the_foot(dir: &Path) -> PlanInput {
    let task = task_file("default");
    let mut options = PlanOptions::default();
    options.problem.balance_margin_m = -0.06;
    let plan = planned(&task, &options, dir);
    let toe = liftsim::body::BodyModel::new(&task.subject)
        .unwrap()
        .foot
        .toe_x_m;
    let furthest = plan
        .frames
        .iter()
        .filter_map(|f| f.cop_x)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        furthest > toe + 0.03,
        "the fault plan must put its centre of pressure past the toe: {furthest} m vs {toe} m"
    );
    plan
}

/// A check's value, its limit, whether it is an upper bound and whether it passed.
fn value(r: &CheckReport, name: &str) -> (f64, f64, bool, bool) {
    let c = r.checks.iter().find(|c| c.name == name).unwrap();
    (c.value, c.limit, c.bound == Bound::Upper, c.pass)
}

fn failed_checks(r: &CheckReport) -> Vec<String> {
    r.checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.name.clone())
        .collect()
}

#[test]
fn good_plans_pass_every_check_and_each_fault_is_caught_by_its_check() {
    let dir = temp_dir("sweep");
    let tol = Tolerances::default();
    let mut good_worst: BTreeMap<String, (f64, String)> = BTreeMap::new();
    let mut fault_mildest: BTreeMap<String, (f64, String)> = BTreeMap::new();
    let mut limits: BTreeMap<String, (f64, bool)> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut failed_by_fault: Vec<(String, Vec<String>)> = Vec::new();

    let mut record = |r: &CheckReport,
                      label: &str,
                      good: bool,
                      caught_by: &[&str],
                      failures: &mut Vec<String>| {
        for c in &r.checks {
            let (v, limit, upper, pass) = value(r, &c.name);
            limits.insert(c.name.clone(), (limit, upper));
            let worse = |a: f64, b: f64| if upper { a > b } else { a < b };
            if good {
                if !pass {
                    failures.push(format!("good plan {label} fails {}: {}", c.name, c.detail));
                }
                let e = good_worst
                    .entry(c.name.clone())
                    .or_insert((v, label.to_string()));
                if worse(v, e.0) {
                    *e = (v, label.to_string());
                }
            } else if caught_by.contains(&c.name.as_str()) {
                if pass {
                    failures.push(format!("fault {label} passes {}: {}", c.name, c.detail));
                }
                let e = fault_mildest
                    .entry(c.name.clone())
                    .or_insert((v, label.to_string()));
                if worse(e.0, v) {
                    *e = (v, label.to_string());
                }
            }
        }
    };

    for task in [
        "paper_fk_a",
        "paper_fk_b",
        "paper_fs_a",
        "paper_fs_b",
        "default",
    ] {
        let plan = planned(&task_file(task), &PlanOptions::default(), &dir.join(task));
        let r = check_plan(&plan, &tol, &CheckOptions::default()).unwrap();
        record(&r, task, true, &[], &mut failures);
        let knee_share = |r: &CheckReport| r.per_joint[1].1.feedback_share;
        let good_knee_share = knee_share(&r);
        for fault in faults_of(task, &plan, &dir.join(task)) {
            let r = check_plan(&fault.plan, &tol, &fault.options).unwrap();
            if fault.name.contains("knee torque")
                && knee_share(&r) < 3.0 * good_knee_share.max(0.02)
            {
                failures.push(format!(
                    "fault {}: the knee's feedback share {:.1} % is not 3 times the plan's {:.1} %",
                    fault.name,
                    100.0 * knee_share(&r),
                    100.0 * good_knee_share
                ));
            }
            record(&r, &fault.name, false, fault.caught_by, &mut failures);
            failed_by_fault.push((fault.name.clone(), failed_checks(&r)));
            if !fault.contact.is_empty() {
                let c = r
                    .checks
                    .iter()
                    .find(|c| c.name == "collisions.force")
                    .unwrap();
                // Each entry is a contact, or alternatives separated by '|'.
                let shows = |w: &&str| w.split('|').any(|a| c.detail.contains(a));
                if !fault.contact.iter().all(shows) {
                    failures.push(format!(
                        "fault {} does not show a {:?} contact: {}",
                        fault.name, fault.contact, c.detail
                    ));
                }
            }
        }
    }
    let cop = centre_of_pressure_off_the_foot(&dir.join("cop"));
    let r = check_plan(&cop, &tol, &CheckOptions::default()).unwrap();
    let balance_failed = ["balance.tip", "balance.lift", "balance.foot_force"]
        .iter()
        .any(|n| !r.checks.iter().find(|c| c.name == *n).unwrap().pass);
    if !balance_failed {
        failures.push(format!(
            "the centre-of-pressure fault neither tips, lifts nor unloads the foot:\n{}",
            r.table()
        ));
    }
    record(
        &r,
        "paper_fk_b: centre of pressure planned 6 cm past the toes",
        false,
        &["balance.foot_force", "balance.support_margin"],
        &mut failures,
    );

    failed_by_fault.push((
        "paper_fk_b: centre of pressure planned 6 cm past the toes".into(),
        failed_checks(&r),
    ));

    println!("| check | worst good plan | limit | mildest fault it catches |");
    println!("|---|---|---|---|");
    for (name, (limit, upper)) in &limits {
        let good = good_worst
            .get(name)
            .map_or("-".to_string(), |(v, l)| format!("{v:.4} ({l})"));
        let fault = fault_mildest
            .get(name)
            .map_or("-".to_string(), |(v, l)| format!("{v:.4} ({l})"));
        let op = if *upper { "<=" } else { ">=" };
        let limit = if name == "simulation.completed" {
            "T (the plan's duration)".to_string()
        } else {
            format!("{limit:.4}")
        };
        println!("| {name} | {good} | {op} {limit} | {fault} |");
    }
    println!();
    println!("| fault | checks that fail |");
    println!("|---|---|");
    for (name, failed) in &failed_by_fault {
        println!("| {name} | {} |", failed.join(", "));
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
