//! The lifting task a user writes: subject, container, where it starts and ends, duration, and
//! optional postures and limits. Read from TOML or JSON (chosen by extension); unknown fields
//! are errors. All lengths [m], masses [kg], times [s]; angles in the file are degrees.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::body::{JointId, Subject};
use crate::error::{Error, Result};

/// The task file's top level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// Free text shown in reports.
    #[serde(default)]
    pub name: String,
    /// Lift duration T [s].
    pub duration_s: f64,
    /// Time frames at which the objective and constraints are evaluated (default 60).
    #[serde(default = "default_frames")]
    pub frames: usize,
    /// Who lifts.
    pub subject: Subject,
    /// What is lifted.
    pub container: Container,
    /// Where the container rests at t = 0.
    pub origin: Station,
    /// Where it rests at t = T.
    pub destination: Station,
    /// Start and end postures; absent means predicted.
    #[serde(default)]
    pub posture: Option<Posture>,
    /// Per-joint overrides of range of motion and derivative bounds.
    #[serde(default)]
    pub limits: BTreeMap<String, JointLimitOverride>,
    /// Frequency, duration and coupling for the revised NIOSH lifting equation
    /// (`liftsim niosh`); absent means the defaults of [`NioshParams`].
    #[serde(default)]
    pub niosh: NioshParams,
    /// One step forward during the lift (`[step]`, docs/step.md); absent: the feet stay where
    /// they are. With a step, the destination's `distance_m` is still measured from the ankle
    /// where it stands at t = 0, and `duration_s` includes the step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<Step>,
}

/// The task's `[step]` table: the person lifts the box to a standing hold, steps forward with
/// both feet by `length_m`, and lifts on from the new place (docs/step.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// How far the feet move forward [m]: more than 0, at most half the stature.
    pub length_m: f64,
    /// Time the step takes [s] (default [`DEFAULT_STEP_DURATION_S`]), between the lift before
    /// it and the lift after it.
    #[serde(default = "default_step_duration")]
    pub duration_s: f64,
    /// Height of the box's underside above the floor while the person steps [m]; default:
    /// the hands at the subject's standing knuckle height, as in the paper's floor-to-knuckle
    /// lift (capped at the destination's height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold_height_m: Option<f64>,
    /// Horizontal distance from the ankle to the box's centre while the person steps [m];
    /// default: half the box's width plus [`DEFAULT_HOLD_GAP_M`], the paper tasks' hold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold_distance_m: Option<f64>,
}

/// Default time a step takes [s]: one step of walking at about 110 steps per minute.
pub const DEFAULT_STEP_DURATION_S: f64 = 0.55;

/// Default gap between the ankle and the box's near face while stepping [m] (the paper tasks'
/// held boxes: centre 0.30 m from the ankle for a 0.30 m wide box).
pub const DEFAULT_HOLD_GAP_M: f64 = 0.15;

/// Shortest lift before or after a step [s].
pub const MIN_STEP_PHASE_S: f64 = 0.3;

fn default_step_duration() -> f64 {
    DEFAULT_STEP_DURATION_S
}

fn default_frames() -> usize {
    60
}

/// A rigid box held at its sides by both hands.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Container {
    /// Across the body (y) [m].
    pub length_m: f64,
    /// In the sagittal plane, away from the body (x) [m].
    pub width_m: f64,
    /// Vertical (z) [m].
    pub height_m: f64,
    /// Mass with contents [kg].
    pub mass_kg: f64,
    /// Where the hands hold the box (default [`GripPlace::TopEdges`]).
    #[serde(default)]
    pub grip: GripPlace,
    /// Height of the hands (the grip point) above the box's bottom [m]; absent: from `grip`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grip_height_m: Option<f64>,
    /// Horizontal offset of the hands from the box's centre, positive away from the body [m];
    /// absent: from `grip`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grip_offset_m: Option<f64>,
}

/// Where on the box the hands hold it. In the lumped sagittal model both hands act at one grip
/// point on the box's side faces; the place sets its height and its fore-aft position.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GripPlace {
    /// The side faces at their near upper corner: how people hold a box without handles.
    /// The centre of the grasp sits [`GRASP_INSET_M`] below the top and
    /// [`GRASP_FACE_INSET_M`] behind the near face.
    #[default]
    TopEdges,
    /// Hand-hold cut-outs centred on the side faces, [`HANDLE_BELOW_TOP_M`] below the top.
    Handles,
    /// Under the bottom edges of the side faces, centred fore and aft.
    BottomEdges,
    /// At the box's centre (the hands on its sides at mid-height).
    Centre,
}

/// Depth of the centre of a top-edge grasp below the box's top [m]: half a hand's breadth
/// (hand breadth at the metacarpals about 9 cm in adult men, 8 cm in women), rounded to 5 cm.
pub const GRASP_INSET_M: f64 = 0.05;
/// Distance of the centre of a top-edge grasp behind the box's near face [m]: the hands take
/// the near upper corners. The measured lifts of `data/measured/` put the wrists above the
/// box's top and 6-11 cm nearer than its centre; the calibration subjects' own lift-off and
/// rest angles, on liftsim's segments, put the grasp 2-4 cm behind the near face (3 cm).
pub const GRASP_FACE_INSET_M: f64 = 0.03;

/// Depth of a hand-hold cut-out's centre below the box's top [m] (a cut-out 3-4 cm high whose
/// upper edge sits 2-3 cm below the top, as NIOSH's "good" coupling describes).
pub const HANDLE_BELOW_TOP_M: f64 = 0.05;

impl GripPlace {
    /// The name used in task files.
    pub fn name(self) -> &'static str {
        match self {
            GripPlace::TopEdges => "top_edges",
            GripPlace::Handles => "handles",
            GripPlace::BottomEdges => "bottom_edges",
            GripPlace::Centre => "centre",
        }
    }
}

impl Container {
    /// The grip point relative to the box's centre, level box, `(x forward, z up)` [m]: the
    /// explicit `grip_offset_m` / `grip_height_m` where given, else those of `grip`.
    pub fn grip_from_centre_m(&self) -> (f64, f64) {
        let (w, h) = (self.width_m, self.height_m);
        let (offset, height) = match self.grip {
            GripPlace::TopEdges => (
                -(0.5 * w - GRASP_FACE_INSET_M).max(0.0),
                (h - GRASP_INSET_M).max(0.5 * h),
            ),
            GripPlace::Handles => (0.0, (h - HANDLE_BELOW_TOP_M).max(0.5 * h)),
            GripPlace::BottomEdges => (0.0, 0.0),
            GripPlace::Centre => (0.0, 0.5 * h),
        };
        (
            self.grip_offset_m.unwrap_or(offset),
            self.grip_height_m.unwrap_or(height) - 0.5 * h,
        )
    }

    /// The box's centre relative to the grip point, level box `(x forward, z up)` [m].
    pub fn centre_from_grip_m(&self) -> (f64, f64) {
        let (x, z) = self.grip_from_centre_m();
        (-x, -z)
    }

    /// This container with its grip written out explicitly (height and offset), so that a
    /// resolved task keeps the grip it was planned with whatever the defaults become.
    pub fn with_explicit_grip(mut self) -> Container {
        let (x, z) = self.grip_from_centre_m();
        self.grip_offset_m = Some(x);
        self.grip_height_m = Some(z + 0.5 * self.height_m);
        self
    }

    /// Moment of inertia about its centre, about the hinge axis y [kg m^2] (uniform box).
    pub fn inertia_yy(&self) -> f64 {
        self.mass_kg * (self.width_m.powi(2) + self.height_m.powi(2)) / 12.0
    }

    /// Principal moments about x, y, z at the centre [kg m^2] (uniform box).
    pub fn inertia_kgm2(&self) -> [f64; 3] {
        let (l, w, h, m) = (self.length_m, self.width_m, self.height_m, self.mass_kg);
        [
            m * (l * l + h * h) / 12.0,
            m * (w * w + h * h) / 12.0,
            m * (l * l + w * w) / 12.0,
        ]
    }
}

/// A resting place of the container: the floor or the top of a table/shelf.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Height of the supporting surface above the floor [m]; 0 = the floor. Negative (down to
    /// [`LOWEST_SURFACE_M`]): a floor below the one the feet stand on (the person on a
    /// platform), as a measured trial may show; not for a box held in the air.
    pub surface_height_m: f64,
    /// Horizontal distance from the ankle joint to the container's centre [m].
    pub distance_m: f64,
    /// How far the container's near face sits behind the surface's front edge [m] (default 0.05).
    #[serde(default = "default_edge_inset")]
    pub edge_inset_m: f64,
    /// Depth of the surface from its front edge, away from the person [m] (default 0.8).
    #[serde(default = "default_surface_depth")]
    pub surface_depth_m: f64,
    /// The container is held in the hands here, on no surface (default false): the lift ends
    /// (or starts) standing with the box at this height, as in the paper's floor-to-knuckle and
    /// floor-to-shoulder lifts. `surface_height_m` is then the height of the box's underside.
    #[serde(default)]
    pub held: bool,
}

/// The lowest surface below the feet's floor a station may rest on [m].
pub const LOWEST_SURFACE_M: f64 = -0.5;

fn default_edge_inset() -> f64 {
    0.05
}
fn default_surface_depth() -> f64 {
    0.8
}

impl Station {
    /// Whether the container rests on the floor here.
    pub fn is_floor(&self) -> bool {
        !self.held && self.surface_height_m <= 0.0
    }

    /// Whether the container rests on a floor lower than the one the feet stand on (a box
    /// beside a raised force plate).
    pub fn rests_below_feet(&self) -> bool {
        self.is_floor() && self.surface_height_m < 0.0
    }

    /// Whether there is a table or shelf top here (not the floor, not held in the air).
    pub fn has_surface(&self) -> bool {
        !self.held && self.surface_height_m > 0.0
    }

    /// Front edge x of the surface for a container of `width_m` [m].
    pub fn front_edge_x_m(&self, container: &Container) -> f64 {
        self.distance_m - 0.5 * container.width_m - self.edge_inset_m
    }

    /// The grip point (the hands) when the container rests here `(x, z)` [m].
    pub fn grip_m(&self, container: &Container) -> (f64, f64) {
        let (cx, cz) = self.container_centre_m(container);
        let (gx, gz) = container.grip_from_centre_m();
        (cx + gx, cz + gz)
    }

    /// Container centre when resting here `(x, z)` [m].
    pub fn container_centre_m(&self, container: &Container) -> (f64, f64) {
        (
            self.distance_m,
            self.surface_height_m + 0.5 * container.height_m,
        )
    }
}

/// The task's `[niosh]` table: what the revised NIOSH lifting equation needs beyond geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NioshParams {
    /// Lifting frequency F [lifts/min] (default 0.2; must be > 0; below 0.2 counts as 0.2).
    #[serde(default = "default_frequency")]
    pub frequency_lifts_per_min: f64,
    /// Work duration [h] (default 1.0); maps to the NIOSH categories <= 1 h, 1-2 h, 2-8 h.
    /// Must be > 0 and <= 8.
    #[serde(default = "default_niosh_duration")]
    pub duration_h: f64,
    /// Hand-to-container coupling (default fair).
    #[serde(default)]
    pub coupling: Coupling,
}

fn default_frequency() -> f64 {
    0.2
}
fn default_niosh_duration() -> f64 {
    1.0
}

impl Default for NioshParams {
    fn default() -> Self {
        NioshParams {
            frequency_lifts_per_min: default_frequency(),
            duration_h: default_niosh_duration(),
            coupling: Coupling::default(),
        }
    }
}

/// Quality of the hand-to-container coupling (NIOSH Pub. 94-110, Table 6/7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase", try_from = "String")]
pub enum Coupling {
    /// Good handles or hand-hold cut-outs.
    Good,
    /// Sub-optimal handles or cut-outs, or fingers flexed about 90 degrees under the container.
    #[default]
    Fair,
    /// No handles, hard to grip.
    Poor,
}

impl Coupling {
    /// The lower-case name used in task files.
    pub fn name(self) -> &'static str {
        match self {
            Coupling::Good => "good",
            Coupling::Fair => "fair",
            Coupling::Poor => "poor",
        }
    }
}

impl TryFrom<String> for Coupling {
    type Error = String;
    fn try_from(s: String) -> std::result::Result<Self, String> {
        match s.as_str() {
            "good" => Ok(Coupling::Good),
            "fair" => Ok(Coupling::Fair),
            "poor" => Ok(Coupling::Poor),
            _ => Err(format!(
                "niosh.coupling = \"{s}\" is not allowed: use \"good\", \"fair\" or \"poor\""
            )),
        }
    }
}

/// Lift style used when predicting the start posture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Style {
    /// Knees bent, trunk upright.
    Squat,
    /// Knees straight, trunk bent.
    Stoop,
    /// Whatever costs least.
    #[default]
    Free,
}

/// Start and end postures in degrees (labelled), joint name -> angle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Posture {
    /// Joint angles at t = 0 [deg].
    #[serde(default)]
    pub initial_deg: Option<BTreeMap<String, f64>>,
    /// Joint angles at t = T [deg].
    #[serde(default)]
    pub final_deg: Option<BTreeMap<String, f64>>,
    /// Style for predicting an absent start posture.
    #[serde(default)]
    pub style: Style,
}

/// Optional per-joint overrides; absent fields keep the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct JointLimitOverride {
    /// Lowest angle [deg].
    pub min_deg: Option<f64>,
    /// Highest angle [deg].
    pub max_deg: Option<f64>,
    /// Largest |angular velocity| [deg/s].
    pub velocity_deg_s: Option<f64>,
    /// Largest |angular acceleration| [deg/s^2].
    pub acceleration_deg_s2: Option<f64>,
    /// Largest |angular jerk| [deg/s^3].
    pub jerk_deg_s3: Option<f64>,
    /// Only in `[limits.back]`: the largest L5/S1 disc compression the plan may reach [N]
    /// (e.g. 3400, NIOSH's action limit), held at every frame as the constraint family
    /// `back.compression`. Absent: the back is reported, not limited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compression_n: Option<f64>,
}

/// The key of `[limits.back]` in a task's `limits`.
pub const BACK_LIMITS_KEY: &str = "back";

impl Task {
    /// The task's limit on L5/S1 compression [N] (`[limits.back] compression_n`), if any.
    pub fn back_compression_limit_n(&self) -> Option<f64> {
        self.limits
            .get(BACK_LIMITS_KEY)
            .and_then(|l| l.compression_n)
    }

    /// Reads and validates a task file (`.toml` or `.json`).
    pub fn from_file(path: &Path) -> Result<Task> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Task::from_str_with_format(&text, path)
    }

    /// Parses task text whose format follows `path`'s extension; `path` names it in errors.
    pub fn from_str_with_format(text: &str, path: &Path) -> Result<Task> {
        let bad = |message: String| Error::BadFile {
            path: path.to_path_buf(),
            message,
        };
        let task: Task = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => {
                toml::from_str(text).map_err(|e| bad(format!("not a valid task file: {e}")))?
            }
            Some("json") => serde_json::from_str(text)
                .map_err(|e| bad(format!("not a valid task file: {e}")))?,
            _ => return Err(bad("a task file must end in .toml or .json".into())),
        };
        task.validate().map_err(|e| bad(e.to_string()))?;
        Ok(task)
    }

    /// Checks every number for sign, finiteness and plausibility.
    pub fn validate(&self) -> Result<()> {
        self.subject.validate()?;
        positive("duration_s", self.duration_s)?;
        if self.frames < 5 || self.frames > 10_000 {
            return Err(Error::out_of_range(
                "frames",
                self.frames.to_string(),
                "use 5 to 10000 frames",
            ));
        }
        let c = &self.container;
        positive("container.length_m", c.length_m)?;
        positive("container.width_m", c.width_m)?;
        positive("container.height_m", c.height_m)?;
        positive("container.mass_kg", c.mass_kg)?;
        if let Some(v) = c.grip_height_m {
            finite("container.grip_height_m", v)?;
            if v < 0.0 || v > c.height_m {
                return Err(Error::out_of_range(
                    "container.grip_height_m",
                    format!("{v} m"),
                    format!(
                        "the hands must hold the box between its bottom (0 m) and its top \
                         ({} m)",
                        c.height_m
                    ),
                ));
            }
        }
        if let Some(v) = c.grip_offset_m {
            finite("container.grip_offset_m", v)?;
            if v.abs() > 0.5 * c.width_m {
                return Err(Error::out_of_range(
                    "container.grip_offset_m",
                    format!("{v} m"),
                    format!(
                        "the hands must hold the box within its sagittal width: use -{0} to \
                         {0} m from its centre",
                        0.5 * c.width_m
                    ),
                ));
            }
        }
        if c.mass_kg > 100.0 {
            return Err(Error::out_of_range(
                "container.mass_kg",
                format!("{} kg", c.mass_kg),
                "at most 100 kg can be lifted by one person here",
            ));
        }
        for (name, s) in [("origin", &self.origin), ("destination", &self.destination)] {
            finite(&format!("{name}.surface_height_m"), s.surface_height_m)?;
            let lowest = if s.held { 0.0 } else { LOWEST_SURFACE_M };
            if s.surface_height_m < lowest || s.surface_height_m > 2.2 {
                return Err(Error::out_of_range(
                    format!("{name}.surface_height_m"),
                    format!("{} m", s.surface_height_m),
                    if s.held {
                        "a box held in the air has its underside 0 to 2.2 m above the floor"
                            .to_string()
                    } else {
                        format!("use 0 (floor) to 2.2 m, or down to {LOWEST_SURFACE_M} m for a floor below the one the feet stand on")
                    },
                ));
            }
            positive(&format!("{name}.distance_m"), s.distance_m)?;
            finite(&format!("{name}.edge_inset_m"), s.edge_inset_m)?;
            positive(&format!("{name}.surface_depth_m"), s.surface_depth_m)?;
            if s.distance_m - 0.5 * c.width_m <= 0.0 {
                return Err(Error::out_of_range(
                    format!("{name}.distance_m"),
                    format!("{} m", s.distance_m),
                    "the container's near face would be behind the ankle; increase the distance",
                ));
            }
        }
        if let Some(p) = &self.posture {
            for (which, map) in [("initial_deg", &p.initial_deg), ("final_deg", &p.final_deg)] {
                if let Some(map) = map {
                    for (k, v) in map {
                        if JointId::from_name(k).is_none() {
                            return Err(Error::out_of_range(
                                format!("posture.{which}.{k}"),
                                k.clone(),
                                "joints are ankle, knee, hip, shoulder, elbow",
                            ));
                        }
                        finite(&format!("posture.{which}.{k}"), *v)?;
                    }
                    if map.len() != 5 {
                        return Err(Error::Invalid(format!("posture.{which} must give all five joints (ankle, knee, hip, shoulder, elbow)")));
                    }
                }
            }
        }
        for (k, l) in &self.limits {
            if k == BACK_LIMITS_KEY {
                let joint_fields = [
                    l.min_deg,
                    l.max_deg,
                    l.velocity_deg_s,
                    l.acceleration_deg_s2,
                    l.jerk_deg_s3,
                ];
                if joint_fields.iter().any(Option::is_some) {
                    return Err(Error::Invalid(
                        "limits.back takes only compression_n (the largest L5/S1 compression, N); \
                         angle and speed limits belong to a joint's table"
                            .into(),
                    ));
                }
                if let Some(v) = l.compression_n {
                    positive("limits.back.compression_n", v)?;
                }
                continue;
            }
            if l.compression_n.is_some() {
                return Err(Error::Invalid(format!(
                    "limits.{k}.compression_n: a compression limit belongs in [limits.back], not \
                     in a joint's table"
                )));
            }
            if JointId::from_name(k).is_none() {
                return Err(Error::out_of_range(
                    format!("limits.{k}"),
                    k.clone(),
                    "joints are ankle, knee, hip, shoulder, elbow; the back's limit is [limits.back]",
                ));
            }
            for (f, v) in [("min_deg", l.min_deg), ("max_deg", l.max_deg)] {
                if let Some(v) = v {
                    finite(&format!("limits.{k}.{f}"), v)?;
                }
            }
            for (f, v) in [
                ("velocity_deg_s", l.velocity_deg_s),
                ("acceleration_deg_s2", l.acceleration_deg_s2),
                ("jerk_deg_s3", l.jerk_deg_s3),
            ] {
                if let Some(v) = v {
                    positive(&format!("limits.{k}.{f}"), v)?;
                }
            }
            if let (Some(a), Some(b)) = (l.min_deg, l.max_deg) {
                if a >= b {
                    return Err(Error::out_of_range(
                        format!("limits.{k}"),
                        format!("{a}..{b} deg"),
                        "min_deg must be below max_deg",
                    ));
                }
            }
        }
        if let Some(step) = &self.step {
            self.validate_step(step)?;
        }
        let n = &self.niosh;
        positive("niosh.frequency_lifts_per_min", n.frequency_lifts_per_min)?;
        positive("niosh.duration_h", n.duration_h)?;
        if n.duration_h > 8.0 {
            return Err(Error::out_of_range(
                "niosh.duration_h",
                format!("{} h", n.duration_h),
                "the NIOSH lifting equation covers work durations up to 8 h",
            ));
        }
        Ok(())
    }

    fn validate_step(&self, step: &Step) -> Result<()> {
        positive("step.length_m", step.length_m)?;
        let longest = 0.5 * self.subject.stature_m;
        if step.length_m > longest {
            return Err(Error::out_of_range(
                "step.length_m",
                format!("{} m", step.length_m),
                format!(
                    "a step is at most half the stature ({longest:.2} m; a walking step is about \
                     0.4 of it); shorten the step or move the destination nearer"
                ),
            ));
        }
        positive("step.duration_s", step.duration_s)?;
        let lifting = self.duration_s - step.duration_s;
        if lifting < 2.0 * MIN_STEP_PHASE_S {
            return Err(Error::out_of_range(
                "step.duration_s",
                format!("{} s of a {} s lift", step.duration_s, self.duration_s),
                format!(
                    "the lifts before and after the step need at least {MIN_STEP_PHASE_S} s \
                     each: make duration_s at least {:.2} s or the step shorter",
                    step.duration_s + 2.0 * MIN_STEP_PHASE_S
                ),
            ));
        }
        if let Some(h) = step.hold_height_m {
            finite("step.hold_height_m", h)?;
            if !(0.0..=2.2).contains(&h) {
                return Err(Error::out_of_range(
                    "step.hold_height_m",
                    format!("{h} m"),
                    "the box's underside is held 0 to 2.2 m above the floor",
                ));
            }
        }
        if let Some(d) = step.hold_distance_m {
            positive("step.hold_distance_m", d)?;
            if d - 0.5 * self.container.width_m <= 0.0 {
                return Err(Error::out_of_range(
                    "step.hold_distance_m",
                    format!("{d} m"),
                    "the container's near face would be behind the ankle; increase the distance",
                ));
            }
        }
        let after = self.destination.distance_m - step.length_m;
        if after - 0.5 * self.container.width_m <= 0.0 {
            return Err(Error::out_of_range(
                "step.length_m",
                format!("{} m", step.length_m),
                format!(
                    "after the step the destination ({} m from the starting ankle) would be \
                     {after:.2} m from the ankle, the box's near face behind it; shorten the \
                     step to at most {:.2} m",
                    self.destination.distance_m,
                    self.destination.distance_m - 0.5 * self.container.width_m - 0.05
                ),
            ));
        }
        if self.destination.held || self.origin.held {
            return Err(Error::Invalid(
                "step: a lift with a step runs from a surface to a surface; a box held at the \
                 origin or the destination is one lift, without [step]"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// The embedded default task (`data/tasks/default.toml`), the demo's lift.
pub const DEFAULT_TASK_TOML: &str = include_str!("../data/tasks/default.toml");

/// The embedded default task, parsed.
pub fn default_task() -> Result<Task> {
    Task::from_str_with_format(DEFAULT_TASK_TOML, Path::new("data/tasks/default.toml"))
}

fn finite(field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::out_of_range(
            field,
            format!("{v}"),
            "it must be a finite number",
        ))
    }
}

fn positive(field: &str, v: f64) -> Result<()> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(Error::out_of_range(
            field,
            format!("{v}"),
            "it must be greater than zero",
        ))
    }
}
