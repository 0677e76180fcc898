//! Which columns of an imported table hold joint torques.
//!
//! - `tau_<joint>` or `<joint>_tau`, optionally ending in `_nm` (so `plan.csv`'s
//!   `tau_knee_nm` reads): the torque in N m, liftsim's sign (positive flexing the joint);
//! - `/forceset/<joint>_torque`: an OpenSim Moco control of the coordinate actuator of
//!   liftsim's `.osim` export, tau = control x the actuator's optimal force, which the export
//!   sets to the joint's peak strength ([`crate::body::BodyModel`]'s `effort_nm`).
//!
//! A file gives all five joints' torques or none.

use std::path::Path;

use crate::body::{BodyModel, JointId, JOINT_COUNT};
use crate::compare::read::Table;
use crate::error::{Error, Result};

/// What a torque column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TorqueKind {
    /// The torque [N m].
    NewtonMetres,
    /// A Moco control [-], times the actuator's optimal force [N m].
    MocoControl,
}

/// The joint and kind of a torque column, or `None` for any other column.
pub fn torque_column(label: &str) -> Option<(JointId, TorqueKind)> {
    let n = label.trim().trim_matches('"').to_ascii_lowercase();
    if let Some(rest) = n.strip_prefix("/forceset/") {
        let joint = JointId::from_name(rest.strip_suffix("_torque")?)?;
        return Some((joint, TorqueKind::MocoControl));
    }
    let n = n.strip_suffix("_nm").unwrap_or(&n);
    let name = n.strip_prefix("tau_").or_else(|| n.strip_suffix("_tau"))?;
    JointId::from_name(name).map(|j| (j, TorqueKind::NewtonMetres))
}

/// The torques a table gives, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct FileTorques {
    /// Per row, per joint [N m].
    pub tau: Vec<[f64; JOINT_COUNT]>,
    /// The table's columns that held them.
    pub columns: Vec<usize>,
    /// Where they came from, in words.
    pub origin: String,
}

/// The torques of `table` (read from `path`), if it has torque columns; the Moco controls
/// scaled by `model`'s peak strengths. Bad input when only some joints have one, a joint has two, or the kinds
/// are mixed.
pub fn file_torques(table: &Table, model: &BodyModel, path: &Path) -> Result<Option<FileTorques>> {
    let found: Vec<(usize, JointId, TorqueKind)> = table
        .labels
        .iter()
        .enumerate()
        .filter_map(|(i, l)| torque_column(l).map(|(j, k)| (i, j, k)))
        .collect();
    if found.is_empty() {
        return Ok(None);
    }
    let bad = |message: String| Error::BadFile {
        path: path.to_path_buf(),
        message: format!("line {}: {message}", table.header_line),
    };
    let kind = found[0].2;
    if found.iter().any(|f| f.2 != kind) {
        return Err(bad(
            "the torque columns mix N m (tau_<joint>) and Moco controls (/forceset/<joint>_torque): \
             keep one kind"
                .into(),
        ));
    }
    let mut column = [None; JOINT_COUNT];
    for &(i, j, _) in &found {
        if let Some(first) = column[j.index()].replace(i) {
            return Err(bad(format!(
                "columns `{}` and `{}` both give the {j}'s torque: keep one",
                table.labels[first], table.labels[i]
            )));
        }
    }
    let missing: Vec<&str> = JointId::ALL
        .iter()
        .filter(|j| column[j.index()].is_none())
        .map(|j| j.name())
        .collect();
    if !missing.is_empty() {
        return Err(bad(format!(
            "torque columns for some joints but not for {}: give all five joints' torques or none \
             (then liftsim's inverse dynamics gives them)",
            missing.join(", ")
        )));
    }
    let column: [usize; JOINT_COUNT] = std::array::from_fn(|j| column[j].unwrap_or(0));
    let factor: [f64; JOINT_COUNT] = std::array::from_fn(|j| match kind {
        TorqueKind::NewtonMetres => 1.0,
        TorqueKind::MocoControl => model.joint(JointId::ALL[j]).strength.effort_nm(),
    });
    let tau = table
        .rows
        .iter()
        .map(|r| std::array::from_fn(|j| factor[j] * r[column[j]]))
        .collect();
    let origin = match kind {
        TorqueKind::NewtonMetres => "the file's torque columns [N m]".to_string(),
        TorqueKind::MocoControl => format!(
            "the file's Moco controls x the optimal forces of liftsim's .osim export (the peak \
             strengths {} N m)",
            factor.map(|f| format!("{f:.0}")).join(", ")
        ),
    };
    Ok(Some(FileTorques {
        tau,
        columns: column.to_vec(),
        origin,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_column_names() {
        for (label, want) in [
            ("tau_knee", Some((JointId::Knee, TorqueKind::NewtonMetres))),
            ("TAU_HIP_NM", Some((JointId::Hip, TorqueKind::NewtonMetres))),
            (
                "elbow_tau",
                Some((JointId::Elbow, TorqueKind::NewtonMetres)),
            ),
            (
                "ankle_tau_nm",
                Some((JointId::Ankle, TorqueKind::NewtonMetres)),
            ),
            (
                "/forceset/shoulder_torque",
                Some((JointId::Shoulder, TorqueKind::MocoControl)),
            ),
            ("/forceset/container_wrist", None),
            ("tau_neck", None),
            ("knee", None),
            ("qd_knee_rad_s", None),
        ] {
            assert_eq!(torque_column(label), want, "{label}");
        }
    }
}
