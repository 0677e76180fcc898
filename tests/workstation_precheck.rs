//! The workstation checks before planning (`liftsim::plan::workstation`): each refusal says
//! what blocks the lift with its sizes and a change that, applied, removes it; and no workstation
//! a person works (the shipped tasks, their neighbours, the calibration lifts) is refused.
//!
//! Run with `-- --nocapture` to see the words of each refusal and what 10,000 checks cost
//! (printed, never asserted).

use std::path::{Path, PathBuf};
use std::time::Instant;

use liftsim::body::{BodyModel, Sex};
use liftsim::plan::limits::task_model;
use liftsim::plan::task_change::TaskVariable;
use liftsim::plan::workstation::{reach_m, workstation_problem, WorkstationRefusal};
use liftsim::task::{JointLimitOverride, Task};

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

fn default_task() -> Task {
    Task::from_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks/default.toml")).unwrap()
}

fn problem(task: &Task) -> Option<WorkstationRefusal> {
    workstation_problem(&task_model(task).unwrap(), task)
}

/// The refusal of `task`, printed; its change, applied, leaves nothing to refuse.
fn refused_and_fixed(case: &str, task: &Task) -> WorkstationRefusal {
    let r = problem(task).unwrap_or_else(|| panic!("{case}: not refused"));
    println!("{case}: {}", r.words);
    let c = r
        .change
        .unwrap_or_else(|| panic!("{case}: no change in {}", r.words));
    assert!(!c.verified, "{case}: a geometric change is not verified");
    assert_eq!(c.from, c.variable.value(task), "{case}");
    let fixed = c.apply(task);
    assert_eq!(
        problem(&fixed),
        None,
        "{case}: still refused after {}",
        c.words()
    );
    r
}

#[test]
fn a_box_on_the_toes_is_refused_with_the_distance_that_clears_them() {
    let mut t = default_task();
    let toe = BodyModel::new(&t.subject).unwrap().foot.toe_x_m;
    t.origin.distance_m = toe - 0.05 + 0.5 * t.container.width_m;
    let r = refused_and_fixed("toes", &t);
    assert!(r.words.contains("0.050 m over the toes"), "{}", r.words);
    assert!(!r.contradiction);
    let c = r.change.unwrap();
    assert_eq!(c.variable, TaskVariable::OriginDistance);
    assert!(r
        .words
        .ends_with(&format!("origin.distance_m to at least {:.3} m", c.to)));
}

#[test]
fn a_box_held_over_the_instep_is_refused_as_inside_the_foot() {
    let mut t = default_task();
    // Held 3 cm off the floor (over the toe spheres, under the ankle), its near face 4 cm in
    // front of the ankle.
    t.destination.held = true;
    t.destination.surface_height_m = 0.03;
    t.destination.distance_m = 0.04 + 0.5 * t.container.width_m;
    let r = refused_and_fixed("foot", &t);
    assert!(r.words.contains("enters the foot by"), "{}", r.words);
    assert!(r.words.contains("its near face 0.040 m"), "{}", r.words);
    assert!(r.words.contains("0.030 m above the floor"), "{}", r.words);
    let c = r.change.unwrap();
    assert_eq!(c.variable, TaskVariable::DestinationDistance);
    assert!(r
        .words
        .ends_with(&format!("destination.distance_m to at least {:.2} m", c.to)));
}

/// The default task with the shank kept within 5 deg of upright backwards.
fn stiff_ankle_task() -> Task {
    let mut t = default_task();
    t.limits.insert(
        "ankle".into(),
        JointLimitOverride {
            min_deg: Some(-5.0),
            ..Default::default()
        },
    );
    t
}

#[test]
fn a_box_against_the_shins_at_every_ankle_angle_is_refused() {
    let mut t = stiff_ankle_task();
    t.destination.held = true;
    t.destination.surface_height_m = 0.15;
    t.destination.distance_m = 0.02 + 0.5 * t.container.width_m;
    let r = refused_and_fixed("shins", &t);
    assert!(
        r.words
            .contains("overlaps the shins at every ankle angle from -5 to 45 deg"),
        "{}",
        r.words
    );
    assert!(
        r.words.contains("0.150 to 0.450 m above the floor"),
        "{}",
        r.words
    );
    let c = r.change.unwrap();
    assert!(r
        .words
        .ends_with(&format!("destination.distance_m to at least {:.2} m", c.to)));
    // With the ankle's full range the shank leans back out of the same box.
    let mut free = default_task();
    free.destination = t.destination;
    assert_eq!(problem(&free), None);
}

#[test]
fn a_grip_out_of_reach_is_refused_with_the_distance_or_the_height_that_reaches_it() {
    let mut far = default_task();
    far.destination.distance_m = 2.5;
    let model = task_model(&far).unwrap();
    let (gx, gz) = far.destination.grip_m(&far.container);
    let d = gx.hypot(gz - model.foot.ankle_height_m);
    let r = refused_and_fixed("reach, far", &far);
    assert!(
        r.words.contains(&format!("{d:.2} m from the ankle")),
        "{}",
        r.words
    );
    assert!(
        r.words
            .contains(&format!("reach of {:.2} m", reach_m(&model))),
        "{}",
        r.words
    );
    assert_eq!(
        r.change.unwrap().variable,
        TaskVariable::DestinationDistance
    );

    // A short person and a shelf 2.2 m up: no distance brings the grip down within reach.
    let mut high = default_task();
    high.subject.stature_m = 1.2;
    high.subject.mass_kg = 40.0;
    high.destination.surface_height_m = 2.2;
    high.destination.distance_m = 0.9;
    let r = refused_and_fixed("reach, high", &high);
    let c = r.change.unwrap();
    assert_eq!(c.variable, TaskVariable::DestinationHeight, "{}", r.words);
    assert!(r.words.ends_with(&format!(
        "destination.surface_height_m to at most {:.2} m",
        c.to
    )));
}

#[test]
fn a_box_inside_the_other_table_is_a_contradiction() {
    let mut t = default_task();
    // The destination table top 0.20 m high, 0.30 m in front of the ankle: through the
    // origin's 0.30 m box.
    t.destination.surface_height_m = 0.2;
    t.destination.distance_m = 0.5;
    let r = refused_and_fixed("contradiction", &t);
    assert!(r.contradiction);
    assert!(
        r.words
            .contains("is 0.140 m inside the destination surface"),
        "{}",
        r.words
    );
    assert!(
        r.words.contains("the task contradicts itself"),
        "{}",
        r.words
    );
    assert_eq!(
        r.change.unwrap().variable,
        TaskVariable::DestinationDistance
    );
}

/// The default task under a low, deep shelf: 2 cm over the floor box, its front edge 0.25 m
/// in front of the ankles, 2 m deep.
fn low_deep_shelf(t: &mut liftsim::task::Station) {
    t.held = false;
    t.surface_height_m = 0.36;
    t.distance_m = 0.45;
    t.surface_depth_m = 2.0;
}

#[test]
fn a_shelf_that_shuts_the_box_in_is_refused_with_how_far_to_move_it() {
    let mut t = default_task();
    low_deep_shelf(&mut t.destination);
    let r = refused_and_fixed("shut in at the origin", &t);
    assert!(!r.contradiction);
    assert!(
        r.words.starts_with(
            "the destination shelf 0.36 m high, whose front edge is 0.25 m in front of the \
             ankles, is above the box at the origin; the box cannot be drawn out from under it"
        ),
        "{}",
        r.words
    );
    let c = r.change.unwrap();
    assert_eq!(c.variable, TaskVariable::DestinationDistance);
    assert!(r.words.ends_with(&format!(
        "move the shelf {:.2} m out (destination.distance_m {:.2} m)",
        c.to - c.from,
        c.to
    )));

    // The same shelf at the origin, the box set down on the floor under it.
    let mut back = default_task();
    low_deep_shelf(&mut back.origin);
    back.destination.surface_height_m = 0.0;
    back.destination.distance_m = 0.38;
    let r = refused_and_fixed("shut in at the destination", &back);
    assert!(r.words.contains("slid in under it"), "{}", r.words);
    assert_eq!(r.change.unwrap().variable, TaskVariable::OriginDistance);

    // A shelf of ordinary depth leaves the way round its back edge: not refused.
    let mut shallow = t.clone();
    shallow.destination.surface_depth_m = 0.6;
    assert_eq!(problem(&shallow), None);
}

/// What changing `task` by `f` gives, unless that makes no valid task.
fn neighbour(task: &Task, f: impl Fn(&mut Task)) -> Option<Task> {
    let mut t = task.clone();
    f(&mut t);
    t.validate().ok().map(|()| t)
}

#[test]
fn no_shipped_task_nor_its_neighbours_is_refused() {
    type Change = (&'static str, fn(&mut Task));
    let changes: [Change; 9] = [
        ("as shipped", |_| {}),
        ("origin 5 cm nearer", |t| t.origin.distance_m -= 0.05),
        ("origin 5 cm farther", |t| t.origin.distance_m += 0.05),
        ("destination 5 cm nearer", |t| {
            t.destination.distance_m -= 0.05
        }),
        ("destination 5 cm farther", |t| {
            t.destination.distance_m += 0.05
        }),
        ("origin 5 cm lower", |t| t.origin.surface_height_m -= 0.05),
        ("origin 5 cm higher", |t| t.origin.surface_height_m += 0.05),
        ("destination 5 cm lower", |t| {
            t.destination.surface_height_m -= 0.05
        }),
        ("destination 5 cm higher", |t| {
            t.destination.surface_height_m += 0.05
        }),
    ];
    let mut on_the_toes = Vec::new();
    for (name, task) in shipped_tasks() {
        for (what, f) in changes {
            let Some(t) = neighbour(&task, f) else {
                continue;
            };
            let Some(r) = problem(&t) else { continue };
            // Only a box that truly stands on the toes may be refused: its near face behind
            // the toe tip, on the floor.
            let toe = BodyModel::new(&t.subject).unwrap().foot.toe_x_m;
            let on_toes = [&t.origin, &t.destination].iter().any(|s| {
                s.surface_height_m < 0.02 && s.distance_m - 0.5 * t.container.width_m < toe
            });
            assert!(
                on_toes && r.words.contains("over the toes"),
                "{name}, {what}: {}",
                r.words
            );
            on_the_toes.push(format!("{name}, {what}: {}", r.words));
        }
    }
    println!(
        "refused neighbours (box on the toes): {}",
        on_the_toes.len()
    );
    for w in &on_the_toes {
        println!("  {w}");
    }
}

#[test]
fn no_calibration_workstation_is_refused() {
    // The calibration lifts: a 0.427 x 0.277 x 0.218 m box from the floor about 0.43 m out onto
    // a 0.671 m table about 0.67 m out, the measured subjects 1.6 to 1.9 m tall; and the spread
    // of their places and boxes.
    let mut count = 0;
    for stature in [1.6, 1.65, 1.7, 1.716, 1.75, 1.8, 1.85, 1.9] {
        for sex in [Sex::Male, Sex::Female] {
            for (origin, destination) in [(0.43, 0.67), (0.408, 0.661), (0.541, 0.785)] {
                for (width, height) in [(0.277, 0.218), (0.303, 0.224)] {
                    let mut t = default_task();
                    t.subject.stature_m = stature;
                    t.subject.mass_kg = 23.5 * stature * stature;
                    t.subject.sex = sex;
                    t.container.length_m = 0.427;
                    t.container.width_m = width;
                    t.container.height_m = height;
                    t.container.mass_kg = 10.5;
                    t.origin.surface_height_m = 0.0;
                    t.origin.distance_m = origin;
                    t.destination.surface_height_m = 0.671;
                    t.destination.distance_m = destination;
                    t.validate().unwrap();
                    assert_eq!(
                        problem(&t),
                        None,
                        "{stature} m {sex:?}, {origin} -> {destination}"
                    );
                    count += 1;
                }
            }
        }
    }
    println!("calibration workstations checked: {count}");
}

#[test]
fn what_ten_thousand_checks_cost() {
    let mut toes = default_task();
    toes.origin.distance_m = 0.3;
    let mut shins = stiff_ankle_task();
    shins.destination.held = true;
    shins.destination.surface_height_m = 0.15;
    shins.destination.distance_m = 0.17;
    let mut reach = default_task();
    reach.destination.distance_m = 2.5;
    let mut inside = default_task();
    inside.destination.surface_height_m = 0.2;
    inside.destination.distance_m = 0.5;
    let mut shut_in = default_task();
    low_deep_shelf(&mut shut_in.destination);
    let cases = [
        ("nothing found (default task)", default_task(), false),
        ("on the toes", toes, true),
        ("against the shins", shins, true),
        ("out of reach", reach, true),
        ("inside a table", inside, true),
        ("shut in under a shelf", shut_in, true),
    ];
    for (what, task, refused) in cases {
        let model = task_model(&task).unwrap();
        assert_eq!(
            workstation_problem(&model, &task).is_some(),
            refused,
            "{what}"
        );
        let n = 10_000;
        let started = Instant::now();
        for _ in 0..n {
            std::hint::black_box(workstation_problem(
                std::hint::black_box(&model),
                std::hint::black_box(&task),
            ));
        }
        let s = started.elapsed().as_secs_f64();
        println!(
            "{what}: {n} checks in {:.1} ms, {:.2} us each",
            1e3 * s,
            1e6 * s / n as f64
        );
    }
}
