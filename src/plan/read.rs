//! Reading a `plan.json` (format `liftsim-plan/1`) back: the task, the joint names and the
//! per-frame angles, velocities, accelerations and torques. This is what the validator plays in
//! MuJoCo; it trusts only these recorded values (never the polynomial coefficients), so a plan
//! from any source with angles and torques can be checked.
//!
//! Every defect is an [`Error::BadFile`] that names the file and the field: a wrong `format`,
//! joints other than liftsim's five in order, missing or non-finite numbers, times that do not
//! start at 0 and increase, and fewer than [`MIN_FRAMES`] frames (too few for a faithful
//! interpolation of the torque profile).

use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::Value;

use crate::body::{JointId, JOINT_COUNT};
use crate::error::{Error, Result};
use crate::import::forces::GroundReactionRecord;
use crate::plan::files::PLAN_FORMAT;
use crate::task::Task;

/// Fewest frames a plan must have to be simulated: with fewer, interpolating the torques
/// between frames would no longer represent the planned profile.
pub const MIN_FRAMES: usize = 10;

/// One recorded frame of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct PlanFrame {
    /// Time [s].
    pub t: f64,
    /// Joint angles [rad].
    pub q: [f64; JOINT_COUNT],
    /// Joint velocities [rad/s].
    pub qd: [f64; JOINT_COUNT],
    /// Joint accelerations [rad/s^2].
    pub qdd: [f64; JOINT_COUNT],
    /// Joint torques [N m].
    pub tau: [f64; JOINT_COUNT],
    /// Joint strengths at this frame [N m] (optional: older or foreign plans may lack it).
    #[serde(default)]
    pub strength: Option<[f64; JOINT_COUNT]>,
    /// Whole-body centre of mass with the container, `[x, z]` [m] (optional).
    #[serde(default)]
    pub com: Option<[f64; 2]>,
    /// Centre of pressure under the foot, x [m] (optional).
    #[serde(default)]
    pub cop_x: Option<f64>,
    /// The box's pitch in the hands [rad], its rate [rad/s] and acceleration [rad/s^2], where
    /// the motion turns it (optional: absent, the box is held level).
    #[serde(default)]
    pub held_pitch: Option<[f64; 3]>,
}

/// A `plan.json` read back.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanInput {
    /// The file it was read from (for messages and as the default output folder).
    pub path: PathBuf,
    /// The task, with the planned postures filled in.
    pub task: Task,
    /// Joint names, in liftsim's order.
    pub joints: Vec<String>,
    /// The frames, times strictly increasing from 0.
    pub frames: Vec<PlanFrame>,
    /// Where an imported plan's torques came from (`import.tau_source`: `file` or
    /// `inverse_dynamics`); `None` for a planned motion.
    pub tau_source: Option<String>,
    /// The measured ground reaction at the plan's frames (`import.ground_reaction`, from a
    /// force plate); `None` when the plan has none, and then nothing is compared with it.
    pub ground_reaction: Option<GroundReactionRecord>,
    /// Whether the motion was measured on a person (`import.kind` `trc`: motion capture), so
    /// that the check judges it with the tolerances of a measurement
    /// ([`crate::check::Tolerances::measured`]).
    pub measured_motion: bool,
    /// When the measured box left its origin surface and reached its destination surface, in
    /// plan time [s] (`import.box_contact_s`): before the first and after the second the box
    /// may touch them whatever the check's resting window. `None`: that window alone.
    pub box_contact_s: Option<[f64; 2]>,
}

impl PlanInput {
    /// Duration covered by the frames [s] (the last frame's time).
    pub fn duration_s(&self) -> f64 {
        self.frames.last().map_or(0.0, |f| f.t)
    }
}

#[derive(Deserialize)]
struct RawPlan {
    task: Task,
    joints: Vec<String>,
    frames: Vec<PlanFrame>,
    #[serde(default)]
    import: Option<RawImport>,
}

/// The part of `liftsim import`'s `import` record that the validator reads.
#[derive(Deserialize)]
struct RawImport {
    tau_source: Option<String>,
    #[serde(default)]
    ground_reaction: Option<GroundReactionRecord>,
    #[serde(default)]
    kind: Option<String>,
    #[serde(default)]
    box_contact_s: Option<[f64; 2]>,
}

/// `import.kind` of a motion measured on a person by motion capture.
pub const MEASURED_MOTION_KIND: &str = "trc";

/// Linear interpolation of a per-frame value at `t` [s] (clamped to the frames); a value
/// missing from a frame is NaN, and so is the interpolation beside it.
pub fn interp(frames: &[PlanFrame], t: f64, get: impl Fn(&PlanFrame) -> f64) -> f64 {
    let n = frames.len();
    if n == 1 {
        return get(&frames[0]);
    }
    let i = frames
        .partition_point(|f| f.t <= t)
        .saturating_sub(1)
        .min(n - 2);
    let (a, b) = (&frames[i], &frames[i + 1]);
    let s = ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
    get(a) * (1.0 - s) + get(b) * s
}

/// Why a plan that did not solve has no motion to read (too few frames for one), in words,
/// from its `status`, `status_detail` and `diagnosis`; `None` for a plan with a motion.
fn unsolved_without_motion(value: &Value) -> Option<String> {
    let status = value.get("status")?.as_str()?;
    let frames = value
        .get("frames")
        .and_then(Value::as_array)
        .map_or(0, Vec::len);
    if status == "solved" || frames >= MIN_FRAMES {
        return None;
    }
    let mut why = format!("the plan did not solve (status `{status}`");
    let detail = value.get("status_detail").and_then(Value::as_str);
    if let Some(d) = detail {
        why.push_str(&format!(": {d}"));
    }
    why.push_str("), so it holds no motion to check");
    let diagnosis = value.get("diagnosis");
    if let Some(summary) = diagnosis
        .and_then(|d| d.get("summary"))
        .and_then(Value::as_str)
    {
        if !detail.is_some_and(|d| d.contains(summary)) {
            why.push_str(&format!("; {summary}"));
        }
    }
    match diagnosis
        .and_then(|d| d.get("change"))
        .and_then(|c| c.get("words"))
        .and_then(Value::as_str)
    {
        Some(change) => why.push_str(&format!(
            "; to make it feasible: {change}, then plan it again and check that plan"
        )),
        None => why
            .push_str("; change the task as its diagnosis says, plan it again and check that plan"),
    }
    Some(why)
}

/// Reads and checks `path`.
pub fn read_plan(path: &Path) -> Result<PlanInput> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_plan(&text, path)
}

/// Parses and checks plan text; `path` names the file in errors.
pub fn parse_plan(text: &str, path: &Path) -> Result<PlanInput> {
    let bad = |message: String| Error::BadFile {
        path: path.to_path_buf(),
        message,
    };
    let value: Value = serde_json::from_str(text)
        .map_err(|e| bad(format!("not a valid plan file (JSON): {e}")))?;
    match value.get("format") {
        Some(Value::String(f)) if f == PLAN_FORMAT => {}
        Some(Value::String(f)) if f == crate::plan::step::STEP_PLAN_FORMAT => {
            return Err(bad(
                "this is the plan of a lift with a step: its two lifts' plans are \
                 before_step/plan.json and after_step/plan.json beside it; give one of them \
                 (`liftsim check` and `liftsim report` also take the whole step)"
                    .into(),
            ))
        }
        Some(Value::String(f)) => {
            return Err(bad(format!(
                "field `format` is \"{f}\", but only \"{PLAN_FORMAT}\" can be read; \
                 write the plan with this version of liftsim"
            )))
        }
        Some(other) => {
            return Err(bad(format!(
                "field `format` must be the string \"{PLAN_FORMAT}\", found {other}"
            )))
        }
        None => {
            return Err(bad(format!(
                "missing field `format` (expected \"{PLAN_FORMAT}\"): is this a liftsim plan.json?"
            )))
        }
    }
    if let Some(refusal) = unsolved_without_motion(&value) {
        return Err(bad(refusal));
    }
    // Each frame on its own first, so that a bad value is reported with its frame's index.
    if let Some(frames) = value.get("frames").and_then(Value::as_array) {
        for (i, f) in frames.iter().enumerate() {
            if let Err(e) = PlanFrame::deserialize(f) {
                return Err(bad(format!("field `frames[{i}]`: {e}")));
            }
        }
    }
    let raw: RawPlan = serde_json::from_value(value)
        .map_err(|e| bad(format!("not a valid {PLAN_FORMAT} plan: {e}")))?;
    raw.task
        .validate()
        .map_err(|e| bad(format!("field `task`: {e}")))?;
    let expected: Vec<&str> = JointId::ALL.iter().map(|j| j.name()).collect();
    if raw.joints != expected {
        return Err(bad(format!(
            "field `joints` is [{}]; it must be [{}], in that order",
            raw.joints.join(", "),
            expected.join(", ")
        )));
    }
    let n = raw.frames.len();
    if n < MIN_FRAMES {
        return Err(bad(format!(
            "field `frames` has {n} frames, at least {MIN_FRAMES} are needed for a faithful \
             interpolation of the torques; plan with more frames"
        )));
    }
    for (i, f) in raw.frames.iter().enumerate() {
        let all = std::iter::once(f.t)
            .chain(f.q)
            .chain(f.qd)
            .chain(f.qdd)
            .chain(f.tau)
            .chain(f.strength.into_iter().flatten())
            .chain(f.com.into_iter().flatten())
            .chain(f.cop_x);
        if all.into_iter().any(|v| !v.is_finite()) {
            return Err(bad(format!(
                "field `frames[{i}]` holds a non-finite number"
            )));
        }
    }
    if raw.frames[0].t.abs() > 1e-9 {
        return Err(bad(format!(
            "field `frames[0].t` is {} s; the frames must start at t = 0",
            raw.frames[0].t
        )));
    }
    for i in 1..n {
        if raw.frames[i].t <= raw.frames[i - 1].t {
            return Err(bad(format!(
                "field `frames[{i}].t` = {} s does not increase (previous {} s)",
                raw.frames[i].t,
                raw.frames[i - 1].t
            )));
        }
    }
    let (tau_source, ground_reaction, measured_motion, box_contact_s) = match raw.import {
        Some(i) => (
            i.tau_source,
            i.ground_reaction,
            i.kind.as_deref() == Some(MEASURED_MOTION_KIND),
            i.box_contact_s,
        ),
        None => (None, None, false, None),
    };
    if let Some([a, b]) = box_contact_s {
        if !(a.is_finite() && b.is_finite() && a <= b) {
            return Err(bad(format!(
                "field `import.box_contact_s` = [{a}, {b}] must be two finite times [s], the \
                 first not after the second"
            )));
        }
    }
    if let Some(g) = &ground_reaction {
        check_ground_reaction(g, &raw.frames).map_err(bad)?;
    }
    Ok(PlanInput {
        path: path.to_path_buf(),
        task: raw.task,
        joints: raw.joints,
        frames: raw.frames,
        tau_source,
        ground_reaction,
        measured_motion,
        box_contact_s,
    })
}

/// The measured ground reaction must give one frame per plan frame, at the same times.
fn check_ground_reaction(
    g: &GroundReactionRecord,
    frames: &[PlanFrame],
) -> std::result::Result<(), String> {
    let field = "field `import.ground_reaction";
    if g.frames.len() != frames.len() {
        return Err(format!(
            "{field}.frames` has {} frames, the plan {}: the measured reaction is read at              every plan frame; import the motion and its forces again",
            g.frames.len(),
            frames.len()
        ));
    }
    if !matches!(g.offset_source.as_str(), "estimated" | "given") {
        return Err(format!(
            "{field}.offset_source` is \"{}\"; it must be \"estimated\" or \"given\"",
            g.offset_source
        ));
    }
    for (i, (m, f)) in g.frames.iter().zip(frames).enumerate() {
        if (m.t - f.t).abs() > 1e-6 {
            return Err(format!(
                "{field}.frames[{i}].t` = {} s, but the plan's frame {i} is at {} s",
                m.t, f.t
            ));
        }
    }
    Ok(())
}
