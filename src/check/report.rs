//! The check report: one row per check, per-joint figures, the readable table and the
//! `liftsim-check/1` JSON.

use std::fmt::Write as _;

use serde::Serialize;
use serde_json::{json, Value};

use crate::check::ground_reaction::{GroundReactionFigures, Residual, COP_MIN_BODY_WEIGHT_SHARE};

/// Format tag of `check.json`.
pub const CHECK_FORMAT: &str = "liftsim-check/1";

/// Whether a check's value must stay at most or at least its limit (`"upper"` / `"lower"` in
/// the JSON).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    /// value <= limit passes.
    Upper,
    /// value >= limit passes.
    Lower,
}

/// One check: its value against its limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// Name, e.g. `tracking.rms`.
    pub name: String,
    /// Whether it passed.
    pub pass: bool,
    /// Measured value.
    pub value: f64,
    /// Limit.
    pub limit: f64,
    /// Unit of value and limit.
    pub unit: String,
    /// Where and when, and how the value was found.
    pub detail: String,
    /// Upper (value <= limit) or lower (value >= limit) bound; `bound` in the JSON, an
    /// addition to the report's first six fields.
    pub bound: Bound,
}

impl Check {
    /// The check as one row of the terminal table (name, value, bound, limit, unit, verdict,
    /// where and when), ending with a newline.
    pub fn row(&self) -> String {
        let op = match self.bound {
            Bound::Upper => "<=",
            Bound::Lower => ">=",
        };
        format!(
            "  {:<28} {:>12} {:>2} {:>11} {:<6} {:<5} {}\n",
            self.name,
            fmt(self.value),
            op,
            fmt(self.limit),
            self.unit,
            if self.pass { "pass" } else { "FAIL" },
            self.detail
        )
    }

    /// A check that passes when `value <= limit` (a non-finite value fails).
    pub fn upper(name: &str, value: f64, limit: f64, unit: &str, detail: String) -> Check {
        Check {
            name: name.into(),
            pass: value.is_finite() && value <= limit,
            value,
            limit,
            unit: unit.into(),
            detail,
            bound: Bound::Upper,
        }
    }

    /// A check that passes when `value >= limit` (a non-finite value fails).
    pub fn lower(name: &str, value: f64, limit: f64, unit: &str, detail: String) -> Check {
        Check {
            name: name.into(),
            pass: value.is_finite() && value >= limit,
            value,
            limit,
            unit: unit.into(),
            detail,
            bound: Bound::Lower,
        }
    }
}

/// Per-joint figures of the report.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointFigures {
    /// RMS angle error of the tracking run [deg].
    pub tracking_rms_deg: f64,
    /// Largest |angle error| [deg].
    pub tracking_max_deg: f64,
    /// When it occurred [s].
    pub tracking_max_at_s: f64,
    /// RMS feedback torque / RMS planned torque [-].
    pub feedback_share: f64,
    /// Largest realized |torque| / strength [-] (NaN when the plan has no strength).
    pub peak_utilisation: f64,
    /// Largest |mj_inverse - plan tau| relative to the joint's largest |tau| [-].
    pub dynamics_rel_error: f64,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// The plan file checked.
    pub plan_path: std::path::PathBuf,
    /// Every check, in order.
    pub checks: Vec<Check>,
    /// Per joint, in the crate's joint order (ankle, knee, hip, shoulder, elbow).
    pub per_joint: Vec<(String, JointFigures)>,
    /// The measured ground reaction against the model's, for a plan with one (`None`: the
    /// plan has no measured reaction, and the JSON has no `ground_reaction`).
    pub ground_reaction: Option<GroundReactionFigures>,
    /// Which tolerances judged the plan, when they are not the plan defaults (`None`): a
    /// tolerance file or the measured-motion set, with each limit that differs from the plan
    /// default beside that default. `tolerances` in the JSON.
    pub tolerances: Option<ToleranceSetReport>,
}

/// The tolerances a check used, reported beside the plan defaults.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceSetReport {
    /// `measured` (the set for measured motions) or `file`.
    pub set: String,
    /// Where the set comes from (a file's path, or the shipped data file).
    pub source: String,
    /// Every limit that differs from the plan default: `(field, limit, plan default)`, in the
    /// fields' units (see [`crate::check::Tolerances`]).
    pub differing: Vec<(String, f64, f64)>,
}

impl CheckReport {
    /// Whether every check passed.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }

    /// The `liftsim-check/1` JSON (non-finite numbers become `null`); a plan with a measured
    /// ground reaction adds `ground_reaction` ([`GroundReactionFigures`]).
    pub fn to_json(&self) -> Value {
        let mut v = json!({
            "format": CHECK_FORMAT,
            "pass": self.pass(),
            "checks": self.checks,
            "per_joint": self
                .per_joint
                .iter()
                .map(|(name, j)| (name.clone(), serde_json::to_value(j).unwrap_or(Value::Null)))
                .collect::<serde_json::Map<String, Value>>(),
        });
        if let (Some(g), Some(o)) = (&self.ground_reaction, v.as_object_mut()) {
            o.insert(
                "ground_reaction".into(),
                serde_json::to_value(g).unwrap_or(Value::Null),
            );
        }
        if let (Some(t), Some(o)) = (&self.tolerances, v.as_object_mut()) {
            let differing: serde_json::Map<String, Value> = t
                .differing
                .iter()
                .map(|(name, limit, plan)| (name.clone(), json!({"limit": limit, "plan": plan})))
                .collect();
            o.insert(
                "tolerances".into(),
                json!({"set": t.set, "source": t.source, "differing": differing}),
            );
        }
        v
    }

    /// The readable table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "Check of {}: {}\n",
            self.plan_path.display(),
            if self.pass() { "PASS" } else { "FAIL" }
        );
        if let Some(t) = &self.tolerances {
            let _ = writeln!(
                s,
                "  tolerances: {} ({}); beside the plan defaults: {}",
                t.set,
                t.source,
                if t.differing.is_empty() {
                    "the same".to_string()
                } else {
                    t.differing
                        .iter()
                        .map(|(n, l, p)| format!("{n} {} (plan {})", fmt(*l), fmt(*p)))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            );
        }
        let _ = writeln!(
            s,
            "  {:<28} {:>12} {:>14} {:<6} {:<5} where / when",
            "check", "value", "limit", "unit", "pass"
        );
        for c in &self.checks {
            s.push_str(&c.row());
        }
        let _ = writeln!(
            s,
            "  {:<9} {:>11} {:>11} {:>7} {:>9} {:>11} {:>12}",
            "joint", "RMS err deg", "max err deg", "at s", "feedback", "peak util", "dyn rel err"
        );
        for (name, j) in &self.per_joint {
            let _ = writeln!(
                s,
                "  {:<9} {:>11.3} {:>11.3} {:>7.3} {:>8.1}% {:>11.3} {:>12.2e}",
                name,
                j.tracking_rms_deg,
                j.tracking_max_deg,
                j.tracking_max_at_s,
                100.0 * j.feedback_share,
                j.peak_utilisation,
                j.dynamics_rel_error
            );
        }
        if let Some(g) = &self.ground_reaction {
            s.push_str(&ground_reaction_lines(g));
        }
        s
    }
}

/// `RMS a N (b %), max c N (d %) at t s` of a residual in `unit`, shares in percent.
fn residual_words(r: &Residual, unit: &str) -> String {
    format!(
        "RMS {:.1} {unit} ({:.1} %), max {:.1} {unit} ({:.1} %) at {:.3} s",
        r.rms,
        100.0 * r.rms_share,
        r.max,
        100.0 * r.max_share,
        r.max_at_s
    )
}

/// The summary's lines on the measured ground reaction.
fn ground_reaction_lines(g: &GroundReactionFigures) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  ground reaction: measured {} ({} plate{}), plate offset {:+.3} s ({}{}), {} frames",
        g.source,
        g.plates.len(),
        if g.plates.len() == 1 { "" } else { "s" },
        g.time_offset_s,
        g.offset_source,
        g.correlation
            .map_or(String::new(), |r| format!(", r = {r:.3}")),
        g.frames
    );
    let _ = writeln!(
        s,
        "    peak vertical force {:.0} N ({:.2} x body weight); shares of it below",
        g.peak_vertical_force_n,
        g.peak_vertical_force_n / g.body_weight_n
    );
    let _ = writeln!(
        s,
        "    force z, measured - model:  {}",
        residual_words(&g.residual_force_z_n, "N")
    );
    let _ = writeln!(
        s,
        "    force x, measured - model:  {}",
        residual_words(&g.residual_force_x_n, "N")
    );
    let _ = writeln!(
        s,
        "    moment about the ankle's floor point: {} of COM height {:.3} m x peak",
        residual_words(&g.residual_moment_nm, "N m"),
        g.com_height_m
    );
    let c = &g.cop_error_m;
    let _ = writeln!(
        s,
        "    centre of pressure, |measured - model| over {} frames above {:.0} % body weight: RMS {:.1} cm, max {:.1} cm at {:.3} s",
        g.cop_frames,
        100.0 * COP_MIN_BODY_WEIGHT_SHARE,
        100.0 * c.rms,
        100.0 * c.max,
        c.max_at_s
    );
    if let Some(sim) = &g.simulated {
        let _ = writeln!(
            s,
            "    simulated (MuJoCo heel + toe) - measured: force z {}; centre of pressure RMS {:.1} cm, max {:.1} cm",
            residual_words(&sim.residual_force_z_n, "N"),
            100.0 * sim.cop_error_m.rms,
            100.0 * sim.cop_error_m.max
        );
    }
    s
}

fn fmt(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}
