//! The motion file of `liftsim import`: what `liftsim compare` reads (a `.csv`, an OpenSim
//! `.mot`/`.sto` or a `plan.json`, see [`crate::compare::read`]), with all five joints, and the
//! joint torques when the file holds them ([`super::torques`]).

use std::path::{Path, PathBuf};

use crate::body::{BodyModel, JointId, JOINT_COUNT};
use crate::compare::read::{motion_from_table, read_table, ReadOptions};
use crate::compare::MotionKind;
use crate::error::{Error, Result};
use crate::import::differentiate::STENCIL;
use crate::import::torques::file_torques;
use crate::plan::read::read_plan;

/// A motion's samples, in liftsim's convention.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// The file.
    pub source: PathBuf,
    /// What kind of file.
    pub kind: MotionKind,
    /// Sample times [s], strictly increasing, at least [`STENCIL`].
    pub time_s: Vec<f64>,
    /// Joint angles at each time [rad].
    pub q: Vec<[f64; JOINT_COUNT]>,
    /// Joint torques at each time [N m], when the file gives them.
    pub tau: Option<Vec<[f64; JOINT_COUNT]>>,
    /// Where each joint's angles and the torques came from, and what the reader noticed.
    pub notes: Vec<String>,
}

fn bad(path: &Path, message: String) -> Error {
    Error::BadFile {
        path: path.to_path_buf(),
        message,
    }
}

/// Reads `path`; `model` (the task's body) gives the optimal forces of Moco controls.
pub fn read_samples(path: &Path, options: &ReadOptions, model: &BodyModel) -> Result<Samples> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let samples = match ext.as_str() {
        "json" => from_plan(path)?,
        "csv" | "mot" | "sto" => from_table(path, options, model)?,
        _ => {
            return Err(bad(
                path,
                "unknown file kind: give a liftsim plan (.json), a CSV file (.csv) or an \
                 OpenSim storage file (.mot or .sto)"
                    .into(),
            ))
        }
    };
    if samples.time_s.len() < STENCIL {
        return Err(bad(
            path,
            format!(
                "{} samples; at least {STENCIL} are needed to differentiate the angles",
                samples.time_s.len()
            ),
        ));
    }
    Ok(samples)
}

fn from_plan(path: &Path) -> Result<Samples> {
    let plan = read_plan(path)?;
    Ok(Samples {
        source: path.to_path_buf(),
        kind: MotionKind::Plan,
        time_s: plan.frames.iter().map(|f| f.t).collect(),
        q: plan.frames.iter().map(|f| f.q).collect(),
        tau: Some(plan.frames.iter().map(|f| f.tau).collect()),
        notes: vec!["angles: the plan's q [rad]; torques: the plan's tau [N m]".into()],
    })
}

fn from_table(path: &Path, options: &ReadOptions, model: &BodyModel) -> Result<Samples> {
    let table = read_table(path)?;
    let torques = file_torques(&table, model, path)?;
    let angles = match &torques {
        Some(t) => table.without_columns(&t.columns),
        None => table.clone(),
    };
    let motion = motion_from_table(&angles, path, options)?;
    let missing: Vec<&str> = JointId::ALL
        .iter()
        .filter(|j| motion.joint(**j).is_none())
        .map(|j| j.name())
        .collect();
    if !missing.is_empty() {
        return Err(bad(
            path,
            format!(
                "line {}: no angle column for {}: an imported motion needs all five joints \
                 (ankle, knee, hip, shoulder, elbow)",
                table.header_line,
                missing.join(", ")
            ),
        ));
    }
    let series: Vec<&Vec<f64>> = JointId::ALL
        .iter()
        .filter_map(|j| motion.joint(*j).map(|s| &s.values_rad))
        .collect();
    let q = (0..motion.time_s.len())
        .map(|i| std::array::from_fn(|j| series[j][i]))
        .collect();
    let mut notes: Vec<String> = JointId::ALL
        .iter()
        .filter_map(|j| motion.joint(*j).map(|s| format!("{j}: {}", s.origin)))
        .collect();
    if let Some(t) = &torques {
        notes.push(format!("torques: {}", t.origin));
    }
    notes.extend(motion.notes.iter().cloned());
    Ok(Samples {
        source: path.to_path_buf(),
        kind: motion.kind,
        time_s: motion.time_s,
        q,
        tau: torques.map(|t| t.tau),
        notes,
    })
}
