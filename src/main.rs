//! The `liftsim` command line: argument parsing and exit codes only; the work is in `liftsim::app`.
//! Exit codes: 0 success, 1 a failed check or an internal failure, 2 bad input.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use liftsim::app::batch::{run_batch_command, run_merge_command};
use liftsim::app::compare::{run_compare, CompareArgs};
use liftsim::app::demo::run_demo;
use liftsim::app::diagnosis_text::diagnosis_lines;
use liftsim::app::import::{run_import, ImportArgs};
use liftsim::app::model_export::{write_models, ModelFormat};
use liftsim::app::niosh_report::{niosh_line, run_niosh};
use liftsim::app::report::run_report;
use liftsim::app::simulate::run_simulate;
use liftsim::app::step::{run_step_plan, run_step_report};
use liftsim::app::subject_source::{resolve_subject, SubjectArgs};
use liftsim::app::sweep::run_sweep;
use liftsim::body::BodyModel;
use liftsim::check::{run_check, run_step_check, CheckOptions};
use liftsim::export::build_scene;
use liftsim::plan::files::write_plan;
use liftsim::plan::planner::{plan_task, PlanOptions, SolverKind};
use liftsim::plan::step::{read_step_plan, PHASE_DIRS};
use liftsim::plan::suggest::suggest_changes;
use liftsim::sim::playback::ContactSet;
use liftsim::task::Task;
use liftsim::Error;

#[derive(Parser)]
#[command(
    name = "liftsim",
    version,
    about = "Predicts how a person lifts a box and proves the motion in MuJoCo"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Export the body model (and a task's container and workstation) as URDF and/or MJCF.
    Model {
        /// Subject file (TOML or JSON: stature_m, mass_kg, sex, age_group, anthropometry).
        #[arg(long, value_name = "FILE")]
        subject: Option<PathBuf>,
        /// Stature [m] (with --mass and --sex).
        #[arg(long, value_name = "M")]
        stature: Option<f64>,
        /// Body mass [kg].
        #[arg(long, value_name = "KG")]
        mass: Option<f64>,
        /// Sex: male or female.
        #[arg(long, value_name = "S")]
        sex: Option<String>,
        /// Age group for strength: 18-25, 55-65 or 65+.
        #[arg(long, value_name = "G")]
        age_group: Option<String>,
        /// Segment-parameter table: winter2009 (default) or deleva1996.
        #[arg(long, value_name = "TABLE")]
        anthropometry: Option<String>,
        /// Task file (TOML or JSON): adds the container in the hands and the workstation.
        #[arg(long, value_name = "FILE")]
        task: Option<PathBuf>,
        /// urdf, mjcf, both (urdf and mjcf), osim (OpenSim 4) or all.
        #[arg(long, value_name = "FMT")]
        format: String,
        /// Output folder.
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: PathBuf,
    },
    /// Plan a lift: predict the motion of a task and write plan.json, plan.sto and plan.csv.
    Plan {
        /// Task file (TOML or JSON).
        task: PathBuf,
        /// Solver: sqp or dp.
        #[arg(long, default_value = "sqp")]
        solver: String,
        /// Also require zero jerk at the end (three free parameters per joint instead of four).
        #[arg(long)]
        jerk_free_end: bool,
        /// Strength as a function of joint angle only, as in the paper (default: angle and
        /// angular velocity).
        #[arg(long)]
        static_strength: bool,
        /// Constant strength: each joint's strength is its peak (the larger of flexion and
        /// extension, the exports' effort limit), whatever its angle and velocity; for
        /// comparisons with tools that take one constant strength per joint.
        #[arg(long)]
        constant_strength: bool,
        /// Weight of the discomfort rate beside the effort in the lift's objective (default
        /// 0.1; 0 is the paper's objective alone).
        #[arg(long, value_name = "W")]
        discomfort_weight: Option<f64>,
        /// Weight of the box's squared jerk (over g per second) in the lift's objective
        /// (default 0.05; 0 is the paper's objective alone).
        #[arg(long, value_name = "W")]
        box_jerk_weight: Option<f64>,
        /// For a lift that does not plan, skip the search for the smallest change of one task
        /// variable that makes it feasible (the diagnosis then says only what blocks it).
        #[arg(long)]
        no_suggest: bool,
        /// Output folder.
        #[arg(
            short = 'o',
            long = "out",
            value_name = "DIR",
            default_value = "out/plan"
        )]
        out: PathBuf,
    },
    /// Play a plan.json in MuJoCo (open loop, and with weak PD tracking); write sim.csv and
    /// sim.sto.
    Simulate {
        /// The plan file (plan.json, format liftsim-plan/1).
        plan: PathBuf,
        /// Output folder (default: the plan's folder).
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: Option<PathBuf>,
        /// Simulate only heel and toe on the floor (no collisions of the body or container):
        /// the plan's dynamics alone.
        #[arg(long)]
        foot_contacts_only: bool,
    },
    /// Simulate a plan.json in MuJoCo and check tracking, balance, collisions and dynamics
    /// consistency; print the table (or the JSON with --json) and write check.json beside the
    /// plan. Exits 0 when every check passes, 1 when one fails, 2 for bad input.
    Check {
        /// The plan file (plan.json, format liftsim-plan/1).
        plan: PathBuf,
        /// Tolerance file (TOML or JSON; any subset of the fields of liftsim::check::Tolerances).
        #[arg(long, value_name = "FILE")]
        tolerances: Option<PathBuf>,
        /// Print the liftsim-check/1 JSON report instead of the table.
        #[arg(long)]
        json: bool,
        /// Factor on the container's mass in the simulation only (fault injection; default 1).
        #[arg(long, value_name = "F", default_value_t = 1.0, hide = true)]
        container_mass_scale: f64,
    },
    /// Evaluate the revised NIOSH lifting equation for a task (origin and destination): every
    /// multiplier, the RWL, the lifting index and its risk band. Exits 2 for bad input.
    Niosh {
        /// Task file (TOML or JSON; frequency, duration and coupling in its optional [niosh]).
        task: PathBuf,
        /// Print the liftsim-niosh/1 JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Write the HTML report of a plan.json (figures, check table, NIOSH result) to
    /// DIR/report.html, with the animation also as DIR/animation.svg.
    Report {
        /// The plan file (plan.json, format liftsim-plan/1).
        plan: PathBuf,
        /// Simulate and check the plan first (writes sim.csv, sim.sto and check.json beside
        /// it); without it the sim.csv and check.json beside the plan are used if present.
        #[arg(long)]
        check: bool,
        /// Output folder.
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: PathBuf,
    },
    /// Compare a predicted motion with a measured one, per joint (Hsiang & Ayoub 1994): sum of
    /// squared differences over equal stages, discordant pairs, RMS error and correlation.
    /// Each side is a plan.json, a CSV or an OpenSim .mot/.sto file. Exits 2 for bad input.
    Compare(CompareArgs),
    /// Import a motion from elsewhere (CSV, OpenSim .mot/.sto such as a Moco solution, or a
    /// plan.json) for a task: write DIR/plan.json (solver import, status imported), plan.sto
    /// and plan.csv, ready for simulate, check, report and compare, and print the planner's
    /// limits it breaks. Exits 0 once imported (broken limits included), 2 for bad input.
    Import(ImportArgs),
    /// Plan and check every task of TASKS in parallel, resumably; write each task's files to
    /// OUT/tasks/<id>/ and one row per task to OUT/summary.csv and OUT/summary.jsonl. With
    /// --merge, join the summaries of several batch folders (shards) into OUT instead. Exits 0
    /// when every task has its row (whatever its outcome), 2 for bad input.
    Batch {
        /// JSON-lines file (one task object per line) or folder of .toml/.json task files.
        #[arg(required_unless_present = "merge")]
        tasks: Option<PathBuf>,
        /// Output folder.
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Run only slice I (0-based) of N: the tasks whose position mod N is I.
        #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
        shard: Option<String>,
        /// Merge the summaries of these batch output folders into OUT (no task is run).
        #[arg(long, value_name = "DIR", num_args = 1.., conflicts_with_all = ["tasks", "jobs", "shard"])]
        merge: Vec<PathBuf>,
        /// For each task that does not plan, also search for the smallest change of one task
        /// variable that makes it feasible (seconds per such task); every row has its
        /// diagnosis in words either way.
        #[arg(long, conflicts_with = "merge")]
        suggest: bool,
    },
    /// Expand a sweep file (population x task variables, TOML) into a JSON-lines tasks file for
    /// `liftsim batch`.
    Sweep {
        /// Sweep file (TOML).
        spec: PathBuf,
        /// The tasks file to write (JSON lines).
        #[arg(short = 'o', long = "out", value_name = "FILE")]
        out: PathBuf,
    },
    /// Run the main job on the embedded default lift and print a summary.
    Demo {
        /// Output folder.
        #[arg(
            short = 'o',
            long = "out",
            value_name = "DIR",
            default_value = "out/demo"
        )]
        out: PathBuf,
    },
}

/// Writes to standard output; a closed pipe (`liftsim ... | head`) is not an error worth a panic.
fn emit(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().write_all(text.as_bytes());
}

fn exit_code(e: &Error) -> u8 {
    match e {
        Error::OutOfRange { .. } | Error::BadFile { .. } | Error::Invalid(_) | Error::Io { .. } => {
            2
        }
        _ => 1,
    }
}

fn run(cli: Cli) -> Result<Outcome, Error> {
    match cli.command {
        Command::Model {
            subject,
            stature,
            mass,
            sex,
            age_group,
            anthropometry,
            task,
            format,
            out,
        } => {
            let format = ModelFormat::parse(&format)?;
            let task = task.map(|p| Task::from_file(&p)).transpose()?;
            let args = SubjectArgs {
                file: subject.as_deref(),
                stature_m: stature,
                mass_kg: mass,
                sex: sex.as_deref(),
                age_group: age_group.as_deref(),
                anthropometry: anthropometry.as_deref(),
            };
            let subject = resolve_subject(&args, task.as_ref())?;
            let mut model = BodyModel::new(&subject)?;
            if let Some(task) = &task {
                model = liftsim::plan::limits::with_task_ranges(model, task)?;
            }
            let scene = build_scene(model, task.as_ref());
            for p in write_models(&scene, format, &out)? {
                emit(&format!("{}\n", p.display()));
            }
        }
        Command::Plan {
            task,
            solver,
            jerk_free_end,
            static_strength,
            constant_strength,
            discomfort_weight,
            box_jerk_weight,
            no_suggest,
            out,
        } => {
            let mut options = PlanOptions {
                solver: SolverKind::parse(&solver)?,
                jerk_free_end,
                static_strength,
                constant_strength,
                ..PlanOptions::default()
            };
            if let Some(w) = discomfort_weight {
                options.problem.discomfort_weight = objective_weight("--discomfort-weight", w)?;
            }
            if let Some(w) = box_jerk_weight {
                options.problem.box_jerk_weight = objective_weight("--box-jerk-weight", w)?;
            }
            let task_path = task;
            let task = Task::from_file(&task_path)?;
            if task.step.is_some() {
                let (text, solved) = run_step_plan(&task, &options, !no_suggest, &out)
                    .map_err(|e| e.in_file(&task_path))?;
                emit(&text);
                return Ok(if solved {
                    Outcome::Done
                } else {
                    Outcome::Failed
                });
            }
            let mut plan = plan_task(&task, &options).map_err(|e| e.in_file(&task_path))?;
            if let (Some(d), false) = (plan.diagnosis.as_mut(), no_suggest) {
                eprintln!(
                    "status {}: searching for the smallest change that makes the lift \
                     feasible (--no-suggest skips this)",
                    plan.status
                );
                suggest_changes(&task, &options, d);
            }
            let files = write_plan(&plan, &out)?;
            emit(&format!(
                "{}: status {}{}, {}{:.2} s\n",
                if task.name.is_empty() {
                    "task"
                } else {
                    &task.name
                },
                plan.status,
                plan.status_detail
                    .as_deref()
                    .map(|d| format!(" ({d})"))
                    .unwrap_or_default(),
                if plan.objective.is_finite() {
                    format!(
                        "objective {:.4} s, {} iterations, ",
                        plan.objective, plan.iterations
                    )
                } else {
                    String::new()
                },
                plan.solve_time_s
            ));
            for note in &plan.posture_notes {
                emit(&format!("note: {note}\n"));
            }
            if let Some(words) = liftsim::plan::between_frames::plan_words(&plan) {
                emit(&format!("note: {words}\n"));
            }
            if let Some(d) = &plan.diagnosis {
                emit(&diagnosis_lines(d));
            }
            emit(&format!("{}\n", niosh_line(&plan.task)));
            emit(&format!("{}\n", liftsim::app::summary::back_line(&plan)));
            for f in files {
                emit(&format!("{}\n", f.display()));
            }
            if !plan.is_solved() {
                return Ok(Outcome::Failed);
            }
        }
        Command::Simulate {
            plan,
            out,
            foot_contacts_only,
        } => {
            let contacts = if foot_contacts_only {
                ContactSet::FootOnly
            } else {
                ContactSet::All
            };
            match read_step_plan(&plan)? {
                // A lift with a step: each lift simulated on its own stance, into its folder.
                Some(step) => {
                    for (k, (path, _, _)) in step.phases.iter().enumerate() {
                        let dir = out.as_deref().map(|o| o.join(PHASE_DIRS[k]));
                        emit(&format!("{}:\n", PHASE_DIRS[k]));
                        emit(&run_simulate(path, dir.as_deref(), contacts)?);
                    }
                }
                None => emit(&run_simulate(&plan, out.as_deref(), contacts)?),
            }
        }
        Command::Check {
            plan,
            tolerances,
            json,
            container_mass_scale,
        } => {
            let options = CheckOptions {
                container_mass_scale,
            };
            // A step plan is checked lift by lift and across its step; either report prints
            // the same way.
            let (value, table, pass) = match read_step_plan(&plan)? {
                Some(step) => {
                    let r = run_step_check(&step, tolerances.as_deref(), &options)?;
                    (r.to_json(), r.table(), r.pass())
                }
                None => {
                    let r = run_check(&plan, tolerances.as_deref(), &options)?;
                    (r.to_json(), r.table(), r.pass())
                }
            };
            if json {
                let text = serde_json::to_string_pretty(&value)
                    .map_err(|e| Error::Export(format!("check report: {e}")))?;
                emit(&format!("{text}\n"));
            } else {
                emit(&table);
            }
            if !pass {
                return Ok(Outcome::Failed);
            }
        }
        Command::Niosh { task, json } => emit(&run_niosh(&task, json)?),
        Command::Report { plan, check, out } => match read_step_plan(&plan)? {
            Some(step) => emit(&run_step_report(&step, check, &out)?),
            None => emit(&run_report(&plan, check, &out)?),
        },
        Command::Compare(args) => emit(&run_compare(&args)?),
        Command::Import(args) => emit(&run_import(&args)?),
        Command::Batch {
            tasks,
            out,
            jobs,
            shard,
            merge,
            suggest,
        } => match tasks {
            Some(tasks) => emit(&run_batch_command(
                &tasks,
                &out,
                jobs,
                shard.as_deref(),
                suggest,
            )?),
            None => emit(&run_merge_command(&merge, &out)?),
        },
        Command::Sweep { spec, out } => emit(&run_sweep(&spec, &out)?),
        Command::Demo { out } => emit(&run_demo(&out)?),
    }
    Ok(Outcome::Done)
}

/// How a successful run ended: done, or a result that failed its own test (a plan that did not
/// solve), which exits 1.
enum Outcome {
    Done,
    Failed,
}

/// A weight of an objective term given on the command line: finite and not negative.
fn objective_weight(flag: &str, w: f64) -> liftsim::error::Result<f64> {
    if w.is_finite() && w >= 0.0 {
        Ok(w)
    } else {
        Err(liftsim::error::Error::out_of_range(
            flag,
            format!("{w}"),
            "give a weight of 0 or more (0 is the paper's objective alone)",
        ))
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(Outcome::Done) => ExitCode::SUCCESS,
        Ok(Outcome::Failed) => ExitCode::from(1),
        Err(e) => {
            eprintln!("liftsim: error: {e}");
            ExitCode::from(exit_code(&e))
        }
    }
}
