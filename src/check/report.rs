//! The check report: one row per check, per-joint figures, the readable table and the
//! `liftsim-check/1` JSON.

use std::fmt::Write as _;

use serde::Serialize;
use serde_json::{json, Value};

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
}

impl CheckReport {
    /// Whether every check passed.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }

    /// The `liftsim-check/1` JSON (non-finite numbers become `null`).
    pub fn to_json(&self) -> Value {
        json!({
            "format": CHECK_FORMAT,
            "pass": self.pass(),
            "checks": self.checks,
            "per_joint": self
                .per_joint
                .iter()
                .map(|(name, j)| (name.clone(), serde_json::to_value(j).unwrap_or(Value::Null)))
                .collect::<serde_json::Map<String, Value>>(),
        })
    }

    /// The readable table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "Check of {}: {}\n",
            self.plan_path.display(),
            if self.pass() { "PASS" } else { "FAIL" }
        );
        let _ = writeln!(
            s,
            "  {:<28} {:>12} {:>14} {:<6} {:<5} where / when",
            "check", "value", "limit", "unit", "pass"
        );
        for c in &self.checks {
            let op = match c.bound {
                Bound::Upper => "<=",
                Bound::Lower => ">=",
            };
            let _ = writeln!(
                s,
                "  {:<28} {:>12} {:>2} {:>11} {:<6} {:<5} {}",
                c.name,
                fmt(c.value),
                op,
                fmt(c.limit),
                c.unit,
                if c.pass { "pass" } else { "FAIL" },
                c.detail
            );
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
        s
    }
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
