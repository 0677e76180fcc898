//! Planning at a finer time resolution plans the same lift: above 60 frames the planner goes
//! coarse to fine (the whole search at 60 frames, then the task's own frames from there), and
//! the result must still be a plan of the task's frames, whose every limit holds at every one of
//! them (and between them), with the objective of the 60-frame plan.
//! Timings belong in `benches/planning.rs`, not here.

use liftsim::plan::planner::{plan_task, Plan, PlanOptions};
use liftsim::plan::two_phase::{frame_ladder, COARSE_FRAMES};
use liftsim::task::Task;

fn plan_at(task: &Task, frames: usize) -> Plan {
    plan_task(
        &Task {
            frames,
            ..task.clone()
        },
        &PlanOptions::default(),
    )
    .unwrap()
}

fn paper_task(name: &str) -> Task {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/tasks");
    Task::from_file(&dir.join(name)).unwrap()
}

/// Every limit of a plan holds at all of its frames, and the plan has them all.
fn assert_holds_at_every_frame(plan: &Plan, frames: usize) {
    assert_eq!(plan.frames.len(), frames);
    for c in &plan.constraints {
        assert!(
            c.satisfied,
            "{} broken: {} vs {} {}",
            c.name, c.worst, c.limit, c.unit
        );
    }
}

#[test]
fn the_ladder_ends_at_the_task_frames_and_leaves_coarse_tasks_alone() {
    for frames in [5, 30, COARSE_FRAMES] {
        assert_eq!(frame_ladder(frames), vec![frames]);
    }
    assert_eq!(frame_ladder(250), vec![COARSE_FRAMES, 250]);
    assert_eq!(frame_ladder(1000), vec![COARSE_FRAMES, 240, 1000]);
    for frames in [61, 119, 479, 481, 10_000] {
        let ladder = frame_ladder(frames);
        assert_eq!(ladder[0], COARSE_FRAMES);
        assert_eq!(*ladder.last().unwrap(), frames);
        assert!(ladder.windows(2).all(|w| w[0] < w[1]), "{ladder:?}");
    }
}

#[test]
fn a_paper_lift_at_250_frames_has_the_objective_of_its_60_frame_plan() {
    let task = paper_task("paper_fk_a.toml");
    let coarse = plan_at(&task, 60);
    let fine = plan_at(&task, 250);
    assert!(
        coarse.is_solved() && fine.is_solved(),
        "{} / {}",
        coarse.status,
        fine.status
    );
    assert_holds_at_every_frame(&fine, 250);
    let change = fine.objective / coarse.objective - 1.0;
    assert!(
        change.abs() < 0.01,
        "objective {} vs {}",
        fine.objective,
        coarse.objective
    );
}

#[test]
fn the_default_lift_at_60_250_and_500_frames_is_one_lift() {
    // The plan holds its limits between its frames (crate::plan::continuous_time): the
    // 60-frame plan cannot save effort by passing the table's edge between two frames, as it
    // did before, and its objective is the finer plans' within 1 %.
    let task = liftsim::app::demo::default_task().unwrap();
    let coarse = plan_at(&task, 60);
    let fine = plan_at(&task, 250);
    let finer = plan_at(&task, 500);
    assert!(
        coarse.is_solved() && fine.is_solved() && finer.is_solved(),
        "{} / {} / {}",
        coarse.status,
        fine.status,
        finer.status
    );
    assert_holds_at_every_frame(&fine, 250);
    assert_holds_at_every_frame(&finer, 500);
    for (frames, plan) in [(60, &coarse), (500, &finer)] {
        let change = plan.objective / fine.objective - 1.0;
        assert!(
            change.abs() < 0.01,
            "objective {} at {frames} frames vs {} at 250",
            plan.objective,
            fine.objective
        );
    }
}

#[test]
fn the_check_between_frames_samples_the_plan_frames_among_its_own() {
    use liftsim::plan::between_frames::{checked_frames, MAX_CHECKED_FRAMES, REFINEMENT};
    use liftsim::plan::motion::frame_times;
    for frames in [5, 30, 60, 120, MAX_CHECKED_FRAMES] {
        let fine = checked_frames(frames).unwrap();
        let (own, checked) = (frame_times(1.6, frames), frame_times(1.6, fine));
        for (i, t) in own.iter().enumerate() {
            assert_eq!(*t, checked[REFINEMENT * i], "frame {i} of {frames}");
        }
    }
    assert_eq!(checked_frames(MAX_CHECKED_FRAMES + 1), None);
}

#[test]
fn the_default_plan_holds_its_box_clear_of_the_table_edge_between_its_frames() {
    // Held at the 60 frames only, the box came about 16.5 mm from the table's front edge
    // between two of them, against the 20 mm clearance. The planner finds that pass at 8 times
    // the frames and holds the clearance there too: the check between frames finds nothing,
    // and the plan names the times it held.
    let task = liftsim::app::demo::default_task().unwrap();
    let plan = plan_at(&task, 60);
    assert!(plan.is_solved(), "{}", plan.status);
    assert_holds_at_every_frame(&plan, 60);
    let check = plan
        .between_frames
        .as_ref()
        .expect("a solved plan is checked");
    assert_eq!(check.frames, 473);
    assert!(check.passed.is_empty(), "{:?}", check.passed);
    let words = liftsim::plan::between_frames::plan_words(&plan).unwrap();
    assert!(
        words.contains("holds every limit between its frames too"),
        "{words}"
    );
    assert!(
        check.held_at_s.iter().any(|t| *t > 0.3 && *t < 0.9),
        "held at {:?} s",
        check.held_at_s
    );
    let edge = plan
        .constraints
        .iter()
        .find(|c| c.name == "clearance.destination_surface")
        .unwrap();
    assert!(edge.satisfied, "{edge:?}");
}

#[test]
fn a_paper_plan_that_holds_between_its_frames_reports_nothing_there() {
    for name in ["paper_fk_a.toml", "paper_fs_b.toml"] {
        let plan = plan_at(&paper_task(name), 60);
        let check = plan.between_frames.as_ref().unwrap();
        assert!(check.passed.is_empty(), "{name}: {:?}", check.passed);
        assert_eq!(liftsim::plan::between_frames::plan_words(&plan), None);
    }
}
