//! Why a lift did not plan, in words a user can act on: the binding limit in its physical unit,
//! where and when, the other limits the best motion found still breaks, and (filled by
//! [`crate::plan::suggest`]) the smallest change of one task variable that makes the lift
//! feasible.

use serde::Serialize;

use crate::body::JointId;
use crate::plan::planner::{ConstraintReport, Plan};
use crate::plan::problem::FrameValues;
use crate::plan::task_change::TaskChange;

/// What kind of limit blocks the lift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// The workstation's geometry, before any motion (a box on the toes, out of reach, ...).
    Workstation,
    /// No start or end posture holds the box where it rests, balanced and clear.
    Posture,
    /// A joint would need more torque than its strength.
    Strength,
    /// The centre of pressure (or of mass) would leave the feet.
    Balance,
    /// A joint would pass its range of motion.
    RangeOfMotion,
    /// A joint would move faster (velocity, acceleration or jerk) than its bound: too little
    /// time.
    Speed,
    /// The box or the body would meet the body, a table or a shelf.
    Clearance,
    /// The low back's compression at L5/S1 would pass the task's `[limits.back]`.
    Back,
    /// The solver stopped before it settled (iteration limit or numerical trouble).
    Convergence,
}

impl Cause {
    /// The name plan.json and batch rows use.
    pub fn name(self) -> &'static str {
        match self {
            Cause::Workstation => "workstation",
            Cause::Posture => "posture",
            Cause::Strength => "strength",
            Cause::Balance => "balance",
            Cause::RangeOfMotion => "range_of_motion",
            Cause::Speed => "speed",
            Cause::Clearance => "clearance",
            Cause::Back => "back",
            Cause::Convergence => "convergence",
        }
    }

    /// The cause of a constraint family (`strength.knee.extension`, ...).
    pub fn of_family(family: &str) -> Cause {
        match family.split('.').next().unwrap_or("") {
            "strength" => Cause::Strength,
            "balance" => Cause::Balance,
            "range_of_motion" => Cause::RangeOfMotion,
            "velocity" | "acceleration" | "jerk" => Cause::Speed,
            "clearance" => Cause::Clearance,
            "grip" | "style" => Cause::Posture,
            "back" => Cause::Back,
            _ => Cause::Convergence,
        }
    }
}

/// One limit the best motion found breaks, in its physical unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BrokenLimit {
    /// Constraint family, as in plan.json's `constraints`.
    pub constraint: String,
    /// In words, with the amounts.
    pub words: String,
    /// The worst value [unit].
    pub value: f64,
    /// The limit [unit].
    pub limit: f64,
    /// Unit of value and limit (angles in deg).
    pub unit: String,
    /// When [s].
    pub at_t_s: f64,
}

/// Why a lift did not plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// The kind of limit that blocks it.
    pub cause: Cause,
    /// What blocks the lift, where and when, by how much, in words.
    pub summary: String,
    /// The binding limit and the others the best motion found still breaks, the binding one
    /// first (empty for a refusal before any motion).
    pub limits: Vec<BrokenLimit>,
    /// The smallest change of one task variable that makes the lift feasible, verified by
    /// planning the changed task (`verified`), or computed from geometry.
    pub change: Option<TaskChange>,
    /// Other single-variable changes that also make it feasible, smallest first.
    pub alternatives: Vec<TaskChange>,
    /// What the search for a change did, in words (empty when no search ran).
    pub search: String,
    /// For a refusal before any motion: the posture that could not be found, `start` or
    /// `end` (`None` otherwise). The planner's fallback reads it (not in plan.json).
    #[serde(skip)]
    pub posture: Option<&'static str>,
}

impl Diagnosis {
    /// A diagnosis from words alone (refusals before any motion is planned).
    pub fn from_words(cause: Cause, summary: String) -> Diagnosis {
        Diagnosis {
            cause,
            summary,
            limits: Vec::new(),
            change: None,
            alternatives: Vec::new(),
            search: String::new(),
            posture: None,
        }
    }

    /// The same, for a posture at `end` (`start` or `end`) that could not be found.
    pub fn of_posture(cause: Cause, summary: String, end: &'static str) -> Diagnosis {
        Diagnosis {
            posture: Some(end),
            ..Diagnosis::from_words(cause, summary)
        }
    }

    /// plan.json's `diagnosis` object: every field above, each change with its unit and its
    /// words.
    pub fn to_json(&self) -> serde_json::Value {
        let change = |c: &TaskChange| {
            serde_json::json!({
                "variable": c.variable.key(), "from": c.from, "to": c.to,
                "unit": c.variable.unit(), "verified": c.verified, "words": c.words(),
            })
        };
        serde_json::json!({
            "cause": self.cause.name(),
            "summary": self.summary,
            "limits": self.limits,
            "change": self.change.as_ref().map(change),
            "alternatives": self.alternatives.iter().map(change).collect::<Vec<_>>(),
            "search": self.search,
        })
    }

    /// The summary and the change to make, in one line for terminals and batch rows.
    pub fn one_line(&self) -> String {
        match &self.change {
            Some(c) => format!("{}; to make it feasible: {}", self.summary, c.words()),
            None => self.summary.clone(),
        }
    }
}

/// The diagnosis of a plan whose solve ended without a feasible motion: `binding` is the
/// family the solver named (None for an iteration limit or a numerical failure).
pub fn diagnose_solve(plan: &Plan, binding: Option<&str>) -> Diagnosis {
    let mut broken: Vec<&ConstraintReport> =
        plan.constraints.iter().filter(|c| !c.satisfied).collect();
    // The binding family first, then the others by how far past their limits they are.
    broken.sort_by(|a, b| {
        let key = |c: &ConstraintReport| {
            (
                Some(c.name.as_str()) != binding,
                -relative_excess(c).min(1e6),
            )
        };
        key(a)
            .partial_cmp(&key(b))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let limits: Vec<BrokenLimit> = broken
        .iter()
        .map(|c| broken_limit(c, &plan.frames))
        .collect();
    let cause = match (binding, plan.status.as_str()) {
        (Some(f), _) => Cause::of_family(f),
        (None, _) => Cause::Convergence,
    };
    let summary = match (binding, limits.first()) {
        (Some(_), Some(first)) => {
            let others: Vec<&str> = limits[1..]
                .iter()
                .take(3)
                .map(|l| l.constraint.as_str())
                .collect();
            if others.is_empty() {
                first.words.clone()
            } else {
                format!(
                    "{}; the best motion found also breaks {}",
                    first.words,
                    others.join(", ")
                )
            }
        }
        (Some(f), None) => format!("the solver found no motion that satisfies {f}"),
        (None, _) => format!(
            "the solver stopped before it settled ({}){}",
            plan.status_detail.as_deref().unwrap_or(&plan.status),
            match limits.first() {
                Some(l) => format!("; its last motion breaks {}", l.words),
                None => String::new(),
            }
        ),
    };
    Diagnosis {
        cause,
        summary,
        limits,
        change: None,
        alternatives: Vec::new(),
        search: String::new(),
        posture: None,
    }
}

/// How far past its limit a family is, on the limit's own scale [-].
fn relative_excess(c: &ConstraintReport) -> f64 {
    let past = if c.upper {
        c.worst - c.limit
    } else {
        c.limit - c.worst
    };
    let scale = match c.unit {
        "m" => 0.1,
        "rad" => 0.1,
        _ => c.limit.abs().max(1e-9),
    };
    past / scale
}

/// The frame nearest `t` [s].
fn frame_at(frames: &[FrameValues], t: f64) -> Option<&FrameValues> {
    frames.iter().min_by(|a, b| {
        (a.t_s - t)
            .abs()
            .partial_cmp(&(b.t_s - t).abs())
            .unwrap_or(std::cmp::Ordering::Equal)
    })
}

/// A clearance `gap` [m] short of the `need` [m] between `what` and `other`, in words: a
/// negative gap is an overlap. A negative `need` is a resting contact (the lift-off and
/// set-down windows, where the box may sink a millimetre into the surface it
/// rests on): its words say how far the box is pressed into the surface beyond that
/// (`plan::problem::RESTING_CONTACT_TOLERANCE_M`). The floor rests the box at the lift-off or
/// the set-down: which one, from `t` in the lift of `duration_s` [s] (the set-down when unknown).
fn clearance_words(
    what: &str,
    other: &str,
    gap: f64,
    need: f64,
    t: f64,
    duration_s: Option<f64>,
) -> String {
    let short = need - gap;
    // The floor rests the box at the lift-off or the set-down: which one, from the time.
    let at_start = other.starts_with("origin")
        || (!other.starts_with("destination") && duration_s.is_some_and(|d| t < 0.5 * d));
    if need < 0.0 {
        let mm = |m: f64| format!("{:.1} mm", 1000.0 * m);
        let (moment, posture) = if at_start {
            ("lifted off", "start")
        } else {
            ("set down", "end")
        };
        return format!(
            "{what} would be pressed {} into the {other} at t = {t:.2} s, as it is {moment}: \
             {} deeper than the {} a resting contact allows, so the motion drives the box \
             through its surface instead of resting it there; give the lift more time \
             (duration_s) or the {posture} posture's box more room on its surface",
            mm(-gap),
            mm(short),
            mm(-need)
        );
    }
    // A need below the carried box's clearance is a resting window's: the box held above its
    // surface by the start or end posture may not sink back below that height (less 1 mm).
    let carried = crate::plan::problem::ProblemSettings::default().clearance_m;
    if gap >= 0.0 && need < carried - 1e-6 {
        let (moment, posture) = if at_start {
            ("after it is lifted off", "start")
        } else {
            ("before it is set down", "end")
        };
        return format!(
            "{what} would come down to {:.1} mm over the {other} at t = {t:.2} s, {moment}: \
             {:.1} mm below the {:.1} mm at which the {posture} posture holds it, less the \
             1.0 mm a resting contact allows, so it would strike the surface it rests on; give \
             the lift more time (duration_s)",
            1000.0 * gap,
            1000.0 * short,
            1000.0 * (need + crate::plan::problem::RESTING_CONTACT_TOLERANCE_M)
        );
    }
    if gap < 0.0 {
        format!(
            "{what} would pass {:.3} m into the {other} at t = {t:.2} s ({short:.3} m short of \
             the {need:.3} m clearance it needs)",
            -gap
        )
    } else {
        format!(
            "{what} would come within {gap:.3} m of the {other} at t = {t:.2} s, {short:.3} m \
             nearer than the {need:.3} m it needs"
        )
    }
}

/// A broken family in words with its physical amounts (the torques of a strength limit from
/// the frame of `frames` nearest its time).
pub(crate) fn broken_limit(c: &ConstraintReport, frames: &[FrameValues]) -> BrokenLimit {
    let (scale, unit) = match c.unit {
        "rad" => (180.0 / std::f64::consts::PI, "deg"),
        "rad/s" => (180.0 / std::f64::consts::PI, "deg/s"),
        "rad/s^2" => (180.0 / std::f64::consts::PI, "deg/s^2"),
        "rad/s^3" => (180.0 / std::f64::consts::PI, "deg/s^3"),
        u => (1.0, u),
    };
    let (value, limit) = (c.worst * scale, c.limit * scale);
    let duration = frames.last().map(|f| f.t_s);
    let past = if c.upper {
        value - limit
    } else {
        limit - value
    };
    let t = c.at_t_s;
    let parts: Vec<&str> = c.name.split('.').collect();
    let joint = parts.get(1).copied().unwrap_or("");
    let words = match parts.as_slice() {
        ["strength", _, direction] => {
            let muscles = if *direction == "extension" {
                "extensors"
            } else {
                "flexors"
            };
            let newton_metres = JointId::from_name(joint)
                .and_then(|j| {
                    frame_at(frames, t).map(|f| (f.tau[j.index()], f.strength[j.index()]))
                })
                .map(|(tau, s)| format!(" ({:.0} N m against {:.0} N m)", tau.abs(), s))
                .unwrap_or_default();
            format!(
                "the {joint} {muscles} would need {:.0} % of their strength at t = {t:.2} s{newton_metres}",
                100.0 * value.abs()
            )
        }
        ["back", "compression"] => format!(
            "the L5/S1 compression would reach {value:.0} N at t = {t:.2} s, {:.0} N over the \
             task's limit of {limit:.0} N (limits.back.compression_n)",
            past.abs()
        ),
        ["balance", kind, side] => {
            let what = if kind.contains("pressure") {
                "centre of pressure"
            } else {
                "centre of mass"
            };
            let tip = if *side == "toe" {
                "forward"
            } else {
                "backward"
            };
            format!(
                "the {what} would be {:.3} m past its {side} limit at t = {t:.2} s ({:.3} m from \
                 the ankle, the limit {:.3} m): the person would tip {tip}",
                past.abs(),
                value,
                limit
            )
        }
        ["range_of_motion", _, bound] => format!(
            "the {joint} would reach {value:.1} deg at t = {t:.2} s, {:.1} deg past its {} of \
             {limit:.1} deg",
            past.abs(),
            if *bound == "max" {
                "largest angle"
            } else {
                "smallest angle"
            }
        ),
        [kind @ ("velocity" | "acceleration" | "jerk"), _, _] => format!(
            "the {joint}'s {kind} would reach {:.0} {unit} at t = {t:.2} s, {:.0} {unit} over \
             its bound of {:.0} {unit}: the lift has too little time",
            value.abs(),
            past.abs(),
            limit.abs()
        ),
        ["clearance", "body", part, surface] => clearance_words(
            &format!("the {part}"),
            &surface.replace('_', " "),
            value,
            limit,
            t,
            duration,
        ),
        ["clearance", rest @ ..] => clearance_words(
            "the box",
            &rest.join(" ").replace('_', " "),
            value,
            limit,
            t,
            duration,
        ),
        _ => format!(
            "{} reaches {value:.3} {unit} at t = {t:.2} s against its limit of {limit:.3} {unit}",
            c.name
        ),
    };
    BrokenLimit {
        constraint: c.name.clone(),
        words,
        value,
        limit,
        unit: unit.to_string(),
        at_t_s: t,
    }
}

#[cfg(test)]
mod clearance_words_tests {
    use super::clearance_words;

    #[test]
    fn a_box_sinking_back_toward_the_surface_it_left_says_so_in_millimetres() {
        // The start posture holds the box 10 mm up: it may come down to 9 mm, not to 4 mm.
        let w = clearance_words("the box", "floor", 0.004, 0.009, 0.06, Some(1.6));
        assert!(w.contains("come down to 4.0 mm over the floor"), "{w}");
        assert!(w.contains("after it is lifted off"), "{w}");
        assert!(
            w.contains("5.0 mm below the 10.0 mm at which the start posture"),
            "{w}"
        );
        let w = clearance_words(
            "the box",
            "destination surface",
            0.002,
            0.004,
            1.55,
            Some(1.6),
        );
        assert!(
            w.contains("before it is set down") && w.contains("end posture"),
            "{w}"
        );
        // A carried box's clearance keeps its words.
        let w = clearance_words("the box", "floor", 0.01, 0.02, 0.8, Some(1.6));
        assert!(w.contains("within 0.010 m of the floor"), "{w}");
    }

    #[test]
    fn a_resting_contact_says_how_far_the_box_is_pressed_in_beyond_what_is_allowed() {
        let w = clearance_words(
            "the box",
            "destination surface",
            -0.0014,
            -0.001,
            1.6,
            Some(1.6),
        );
        assert!(
            w.contains("pressed 1.4 mm into the destination surface"),
            "{w}"
        );
        assert!(w.contains("0.4 mm deeper than the 1.0 mm"), "{w}");
        assert!(w.contains("set down") && w.contains("end posture"), "{w}");
        assert!(!w.contains("-0."), "no negative amounts: {w}");
        let w = clearance_words("the box", "origin surface", -0.003, -0.001, 0.05, Some(1.6));
        assert!(
            w.contains("lifted off") && w.contains("start posture"),
            "{w}"
        );
        // The floor rests the box at either end: the time says which.
        let w = clearance_words("the box", "floor", -0.003, -0.001, 0.0, Some(1.6));
        assert!(
            w.contains("lifted off") && w.contains("start posture"),
            "{w}"
        );
        let w = clearance_words("the box", "floor", -0.003, -0.001, 1.6, Some(1.6));
        assert!(w.contains("set down") && w.contains("end posture"), "{w}");
    }

    #[test]
    fn a_carried_box_says_how_near_it_comes() {
        let w = clearance_words(
            "the box",
            "destination surface",
            0.017,
            0.02,
            0.62,
            Some(1.6),
        );
        assert!(w.contains("within 0.017 m") && w.contains("0.003 m nearer than the 0.020 m"));
    }
}
