//! The limits of `liftsim check`, with documented defaults, read from a TOML or JSON file.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Every limit of the checks. A tolerance file (TOML or JSON, by extension) may set any subset
/// of these fields; the others keep their defaults. Unknown fields are errors, and every value
/// must be positive and finite.
///
/// **How the defaults were chosen.** `tests/check_sweep.rs` plans the paper's four tasks and the
/// default task, checks the good plans and 32 injected faults and requires
/// every good plan to pass and every fault to fail the check meant to catch it; docs/simulate-and-check.md
/// quotes its table. Each limit sits between the worst good plan and the mildest fault that the
/// check must catch, or, where no fault is aimed at a check, at a physical bound with a margin
/// of 3 to 10 over the worst good plan. "Good" below is the worst value over the five good
/// plans; "fault" the mildest caught. The `ground_reaction_*` limits, for plans with a
/// measured ground reaction, are OpenSim's published residual guidelines instead (Hicks et al.
/// 2015, J Biomech Eng 137(2):020905).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tolerances {
    /// Largest per-joint RMS angle error of the PD-tracking run [deg]. Good: 0.21 deg.
    pub tracking_rms_deg: f64,
    /// Largest |angle error| of any joint at any time [deg]. Good: 0.34 deg.
    pub tracking_max_deg: f64,
    /// Feedback share over all joints: RMS feedback torque / RMS planned torque [-]. Good:
    /// 0.002 (the shipped plans; at most 0.0062 over the 860 passing plans of the 1,000-task
    /// study); faults: 0.020 (the default's knee torques x 0.8), 0.16 (its hip torques x
    /// 1.2). The limit, 0.012, lies between them (about twice the worst good plan, 0.6 x the
    /// mildest fault); it was 0.035 while the tracking held the ankle to the rocking foot and
    /// good plans drew up to 0.027.
    pub feedback_share: f64,
    /// Largest difference between the simulated centre of pressure (from the heel and toe
    /// normal forces) and the plan's `cop_x`, the nearest planned value within 10 ms (the
    /// contacts' lag), from 10 ms on [m]. Good: 0.008 m.
    pub cop_m: f64,
    /// Smallest distance of the simulated centre of pressure from the support's edges (heel
    /// and toe) [m], a lower bound. The planner keeps 0.02 m; the realized centre of pressure
    /// lies between the contact spheres' centres, 0.01 m inside the edges, so 0.01 m means one
    /// contact is unloaded. Good: 0.0194 m; fault: 0.0115 m (a centre of pressure planned 6 cm
    /// past the toes).
    pub support_margin_m: f64,
    /// Smallest heel and toe normal force at any time [N], a lower bound (both contacts must
    /// stay loaded). Good: 29.1 N; fault: 0 N (the heel lifts).
    pub foot_force_n: f64,
    /// Largest friction demand of the foot: the heel's and toe's tangential forces summed over
    /// mu times their summed normal force [-] (1 = the foot slides). Good: 0.17.
    pub friction_cone_fraction: f64,
    /// Largest |root pitch| (foot tipping) [deg]. Good: 0.17 deg.
    pub tip_deg: f64,
    /// Largest root height (foot lift-off) [m]. Good: below 0 (the contacts' compression).
    pub lift_m: f64,
    /// Largest |root x| (foot slip) [m]. Good: 2.3 mm.
    pub slip_m: f64,
    /// Largest distance between the simulated and the planned whole-body centre of mass
    /// (x, z) [m]. Good: 0.008 m.
    pub com_m: f64,
    /// Largest normal force of an unexpected contact (anything besides heel/toe on the
    /// floor and the container on its own resting surface near the start or the end) [N].
    /// Any real contact fails. Good: 0 N; fault: 401 N (the table 3 cm nearer than planned).
    pub collision_force_n: f64,
    /// Largest penetration of an unexpected contact [m]. Good: 0 m.
    pub collision_penetration_m: f64,
    /// Share of T at the start (lift-off) and at the end (set-down) in which the container
    /// may touch its own resting surface [-] (the planner's own window).
    pub resting_window: f64,
    /// Largest relative difference between MuJoCo's `mj_inverse` (foot welded, contacts
    /// off) and the plan's `tau`, per joint relative to the joint's largest |tau| from
    /// `mj_inverse` (at least 1 N m) [-]. Good: under 2e-15 (round-off); fault: 0.2 (a
    /// joint's torques x 1.2 or x 0.8).
    pub dynamics_rel: f64,
    /// Largest excursion of a planned joint angle beyond the task's range of motion [deg].
    /// Good: 0 (the planner bounds the angles to 1e-6 of its scaled units); fault: 33 deg (the
    /// hip's range narrowed to 90 deg).
    pub range_of_motion_deg: f64,
    /// Largest realized (applied, feedback included) torque / the plan's strength at that
    /// time [-]. Good: 1.002 (a plan at its strength bound plus a little feedback).
    pub utilisation: f64,
    /// Largest RMS residual ground force, measured (a force plate's, `import.ground_reaction`)
    /// less liftsim's inverse dynamics, of the x and z components, over the peak measured
    /// vertical force [-]. Hicks et al. (2015)'s residual-force guideline, 5 %. Checked only
    /// for plans with a measured ground reaction.
    pub ground_reaction_force_rms_share: f64,
    /// Largest |residual ground force| (x or z) at any frame over the peak measured vertical
    /// force [-]: 10 %, twice the RMS guideline (issue 24).
    pub ground_reaction_force_max_share: f64,
    /// RMS residual ground moment about the origin (under the ankle), over the standing centre
    /// of mass's height times the peak measured vertical force [-]. Hicks et al. (2015)'s
    /// residual-moment guideline, 1 %.
    pub ground_reaction_moment_rms_share: f64,
    /// Largest distance by which a measured motion's centre of pressure may leave the foot's
    /// support [m]: the root residual's torque over the foot's load (`balance.residual_moment`,
    /// checked only for measured motions, whose foot the residual holds flat). The default,
    /// 0.01 m, is the contact spheres' inset; the measured set derives its own from the
    /// calibration trials (data/check/measured_tolerances.toml).
    pub residual_cop_m: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            tracking_rms_deg: 1.0,
            tracking_max_deg: 2.0,
            feedback_share: 0.012,
            cop_m: 0.03,
            support_margin_m: 0.015,
            foot_force_n: 20.0,
            friction_cone_fraction: 0.8,
            tip_deg: 1.0,
            lift_m: 0.002,
            slip_m: 0.005,
            com_m: 0.03,
            collision_force_n: 1.0,
            collision_penetration_m: 0.001,
            resting_window: 0.1,
            dynamics_rel: 1e-6,
            range_of_motion_deg: 0.05,
            utilisation: 1.05,
            ground_reaction_force_rms_share: 0.05,
            ground_reaction_force_max_share: 0.10,
            ground_reaction_moment_rms_share: 0.01,
            residual_cop_m: 0.01,
        }
    }
}

/// The shipped tolerances of measured motions, relative to the repository root.
pub const MEASURED_TOLERANCES_FILE: &str = "data/check/measured_tolerances.toml";

impl Tolerances {
    /// The tolerances of a motion measured on a person (`liftsim import` of motion capture):
    /// `data/check/measured_tolerances.toml`, embedded, whose comments derive each limit from
    /// the measurement's own error; every field it does not set keeps the plan default.
    pub fn measured() -> Result<Tolerances> {
        Tolerances::from_str_with_format(
            include_str!("../../data/check/measured_tolerances.toml"),
            Path::new(MEASURED_TOLERANCES_FILE),
        )
    }

    /// Each field whose value differs from the plan default: `(name, value, default)`.
    pub fn differing_from_defaults(&self) -> Vec<(String, f64, f64)> {
        let d = Tolerances::default().fields();
        self.fields()
            .iter()
            .zip(d)
            .filter(|((_, v), (_, dv))| v != dv)
            .map(|((n, v), (_, dv))| (n.to_string(), *v, dv))
            .collect()
    }

    /// Every field with its name, in declaration order.
    pub fn fields(&self) -> [(&'static str, f64); 21] {
        [
            ("tracking_rms_deg", self.tracking_rms_deg),
            ("tracking_max_deg", self.tracking_max_deg),
            ("feedback_share", self.feedback_share),
            ("cop_m", self.cop_m),
            ("support_margin_m", self.support_margin_m),
            ("foot_force_n", self.foot_force_n),
            ("friction_cone_fraction", self.friction_cone_fraction),
            ("tip_deg", self.tip_deg),
            ("lift_m", self.lift_m),
            ("slip_m", self.slip_m),
            ("com_m", self.com_m),
            ("collision_force_n", self.collision_force_n),
            ("collision_penetration_m", self.collision_penetration_m),
            ("resting_window", self.resting_window),
            ("dynamics_rel", self.dynamics_rel),
            ("range_of_motion_deg", self.range_of_motion_deg),
            ("utilisation", self.utilisation),
            (
                "ground_reaction_force_rms_share",
                self.ground_reaction_force_rms_share,
            ),
            (
                "ground_reaction_force_max_share",
                self.ground_reaction_force_max_share,
            ),
            (
                "ground_reaction_moment_rms_share",
                self.ground_reaction_moment_rms_share,
            ),
            ("residual_cop_m", self.residual_cop_m),
        ]
    }

    /// Checks that every value is positive and finite (and the resting window below 0.5).
    pub fn validate(&self) -> std::result::Result<(), String> {
        for (name, v) in self.fields() {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "field `{name}` = {v} must be a positive, finite number"
                ));
            }
        }
        if self.resting_window >= 0.5 {
            return Err(format!(
                "field `resting_window` = {} must be below 0.5 (a share of T at each end)",
                self.resting_window
            ));
        }
        Ok(())
    }

    /// Reads a tolerance file (`.toml` or `.json`); every defect is an [`Error::BadFile`].
    pub fn from_file(path: &Path) -> Result<Tolerances> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Tolerances::from_str_with_format(&text, path)
    }

    /// Parses tolerance text whose format follows `path`'s extension.
    pub fn from_str_with_format(text: &str, path: &Path) -> Result<Tolerances> {
        let bad = |message: String| Error::BadFile {
            path: path.to_path_buf(),
            message,
        };
        let t: Tolerances = match path.extension().and_then(|e| e.to_str()) {
            Some("toml") => {
                toml::from_str(text).map_err(|e| bad(format!("not a valid tolerance file: {e}")))?
            }
            Some("json") => serde_json::from_str(text)
                .map_err(|e| bad(format!("not a valid tolerance file: {e}")))?,
            _ => return Err(bad("a tolerance file must end in .toml or .json".into())),
        };
        t.validate().map_err(bad)?;
        Ok(t)
    }
}
