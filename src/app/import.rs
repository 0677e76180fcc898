//! `liftsim import MOTION --task TASK -o DIR`: a motion from elsewhere as a plan
//! ([`crate::import`]), written to DIR and summarised: what was read, and which limits of the
//! planner the motion breaks, in physical units.

use std::fmt::Write as _;
use std::path::PathBuf;

use crate::app::niosh_report::niosh_line;
use crate::compare::ReadOptions;
use crate::error::{Error, Result};
use crate::import::files::write_imported;
use crate::import::{import_motion, ImportOptions, Imported, StrengthChoice};
use crate::task::Task;

/// The command's arguments.
#[derive(Debug, Clone, clap::Args)]
pub struct ImportArgs {
    /// The motion: a CSV (.csv: a time column and joint columns, optionally torque columns
    /// tau_<joint> in N m), an OpenSim storage file (.mot, .sto; Moco's controls
    /// /forceset/<joint>_torque give torques) or a plan.json.
    pub motion: PathBuf,
    /// The task (TOML or JSON): body, box and workstation. Its duration becomes the motion's
    /// span, its postures the motion's first and last frames.
    #[arg(long, value_name = "TASK")]
    pub task: PathBuf,
    /// Low-pass the angles (and torques) first: a 2nd-order Butterworth at F Hz run forward
    /// and backward (zero phase).
    #[arg(long, value_name = "F")]
    pub filter_hz: Option<f64>,
    /// Unit (deg or rad) of angle columns whose file does not declare it.
    #[arg(long, value_name = "deg|rad")]
    pub units: Option<String>,
    /// OpenSim model of OpenSim-named columns, which sets the knee's sign: gait2392 or
    /// rajagopal (as for compare).
    #[arg(long, value_name = "MODEL")]
    pub opensim_model: Option<String>,
    /// Judge the motion with constant strength (each joint's peak), as Moco's optimal forces.
    #[arg(long, conflicts_with = "static_strength")]
    pub constant_strength: bool,
    /// Judge the motion with angle-only strength, as in the paper.
    #[arg(long)]
    pub static_strength: bool,
    /// Output folder.
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: PathBuf,
}

/// The options of `args`; bad input for an unknown unit or model or a filter cutoff that is
/// not a positive number.
fn options(args: &ImportArgs) -> Result<ImportOptions> {
    let read = ReadOptions::from_flags(args.units.as_deref(), args.opensim_model.as_deref())?;
    if let Some(f) = args.filter_hz {
        if !(f.is_finite() && f > 0.0) {
            return Err(Error::out_of_range(
                "--filter-hz",
                format!("{f}"),
                "give a cutoff frequency above 0 Hz",
            ));
        }
    }
    Ok(ImportOptions {
        read,
        filter_hz: args.filter_hz,
        strength: if args.constant_strength {
            StrengthChoice::Constant
        } else if args.static_strength {
            StrengthChoice::Static
        } else {
            StrengthChoice::AngleVelocity
        },
    })
}

/// What `liftsim import` prints: what was read and done, the limits the motion breaks.
pub fn import_summary(imported: &Imported) -> String {
    let (plan, r) = (&imported.plan, &imported.record);
    let mut out = String::new();
    let name = if plan.task.name.is_empty() {
        "task"
    } else {
        &plan.task.name
    };
    let _ = writeln!(
        out,
        "{name}: imported {} ({}, {} samples over {:.3} s from t = {:.3} s, read at {} frames{}; \
         tau from {})",
        r.source,
        r.kind,
        r.resampled_from_frames,
        r.duration_s,
        r.time_offset_s,
        plan.frames.len(),
        match r.filter_hz {
            Some(f) => format!(", low-passed at {f} Hz"),
            None => String::new(),
        },
        if r.tau_source == "file" {
            "the file"
        } else {
            "liftsim's inverse dynamics"
        }
    );
    for note in &r.notes {
        let _ = writeln!(out, "note: {note}");
    }
    if (r.duration_s - r.task_duration_s).abs() > 1e-9 {
        let _ = writeln!(
            out,
            "note: the task's duration {:.3} s is replaced by the motion's span {:.3} s",
            r.task_duration_s, r.duration_s
        );
    }
    match &plan.diagnosis {
        Some(d) => {
            let _ = writeln!(
                out,
                "breaks {} limit{} of the planner (before any simulation):",
                d.limits.len(),
                if d.limits.len() == 1 { "" } else { "s" }
            );
            for l in &d.limits {
                let _ = writeln!(out, "  {}: {}", l.constraint, l.words);
            }
        }
        None => {
            let _ = writeln!(
                out,
                "within every limit of the planner ({} constraint families)",
                plan.constraints.len()
            );
        }
    }
    let _ = writeln!(out, "{}", niosh_line(&plan.task));
    out
}

/// Imports `args.motion`, writes the plan's files and returns the text to print.
pub fn run_import(args: &ImportArgs) -> Result<String> {
    let options = options(args)?;
    let task = Task::from_file(&args.task)?;
    let imported = import_motion(&args.motion, &task, &options)?;
    let mut out = import_summary(&imported);
    for f in write_imported(&imported, &args.out)? {
        let _ = writeln!(out, "{}", f.display());
    }
    Ok(out)
}
