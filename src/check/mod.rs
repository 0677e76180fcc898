//! `liftsim check`: simulate a plan in MuJoCo and check it.
//!
//! The plan is played with the weak-PD tracking run of [`crate::sim::playback`] on the plan's
//! MJCF ([`crate::sim::playback::plan_mjcf`]: free foot, every contact, the container on its
//! hinge at the grip), and four families of checks are made, five with a measured ground reaction (see
//! [`checks`]):
//! - **tracking**: per joint RMS and largest angle error, and the feedback share;
//! - **balance**: from the simulated heel and toe contacts, the centre of pressure against the
//!   plan's `cop_x` and against the support, heel and toe normal forces, friction within the
//!   cone, foot tipping, lift-off and slip (root pitch, z and x), and MuJoCo's whole-body
//!   centre of mass (`subtree_com` of the foot) against the plan's `com`;
//! - **collisions**: every contact besides heel/toe on the floor; the container on its own
//!   resting surface within [`Tolerances::resting_window`] of T at the start or the end is
//!   expected, anything else is a collision;
//! - **dynamics consistency**: MuJoCo's `mj_inverse` on the plan's model with the foot welded
//!   and contacts off at each frame's (q, qd, qdd) against the plan's `tau`, and the realized
//!   (applied) torques against the plan's strength;
//! - **ground reaction**, for a plan with a measured one (an imported lift with a force plate,
//!   `import.ground_reaction`): the residual force and moment of the measured reaction less
//!   liftsim's inverse dynamics against Hicks et al.'s guidelines, the centre of pressure's
//!   error, and the simulated reaction against the measured one ([`ground_reaction`]).
//!
//! [`run_check`] is what `liftsim check` calls; it writes `check.json` beside the plan.

mod balance;
pub mod checks;
mod collisions;
mod dynamics;
pub mod ground_reaction;
pub mod report;
mod samples;
pub mod step;
pub mod tolerances;
mod tracking;

use std::path::{Path, PathBuf};

pub use checks::{check_plan, CheckOptions};
pub use report::{Check, CheckReport, JointFigures, ToleranceSetReport, CHECK_FORMAT};
pub use step::{run_step_check, StepCheckReport};
pub use tolerances::{Tolerances, MEASURED_TOLERANCES_FILE};

use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::plan::read::read_plan;

/// Reads the plan (and the tolerance file, if given; else the measured-motion set for a motion
/// measured on a person, else the plan defaults), checks the plan, writes `check.json`
/// beside it and returns the report. Bad input (plan or tolerance file) is an error with exit
/// code 2; a failed check is a report whose [`CheckReport::pass`] is false.
pub fn run_check(
    plan_path: &Path,
    tolerances: Option<&Path>,
    options: &CheckOptions,
) -> Result<CheckReport> {
    let plan = read_plan(plan_path)?;
    let (tol, set, source) = match tolerances {
        Some(p) => (Tolerances::from_file(p)?, "file", p.display().to_string()),
        None if plan.measured_motion => (
            Tolerances::measured()?,
            "measured",
            MEASURED_TOLERANCES_FILE.to_string(),
        ),
        None => (Tolerances::default(), "plan", String::new()),
    };
    let mut report = check_plan(&plan, &tol, options)?;
    if set != "plan" {
        report.tolerances = Some(ToleranceSetReport {
            set: set.into(),
            source,
            differing: tol.differing_from_defaults(),
        });
    }
    let dir: PathBuf = plan_path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let text = serde_json::to_string_pretty(&report.to_json())
        .map_err(|e| Error::Export(format!("check.json: {e}")))?;
    write_atomic(&dir.join("check.json"), text.as_bytes())?;
    Ok(report)
}
