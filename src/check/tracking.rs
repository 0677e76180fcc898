//! The run's own checks: it completed, the planned angles stay within the range of motion,
//! and the simulated angles track the plan with little feedback.

use crate::body::{BodyModel, JOINT_COUNT};
use crate::check::checks::{argmax, joint_names};
use crate::check::report::Check;
use crate::check::samples::Samples;
use crate::check::tolerances::Tolerances;
use crate::error::Result;
use crate::plan::read::PlanInput;
use crate::sim::playback::TrackingResult;

/// `simulation.completed`: the run reached T [s] without diverging. The run takes the whole
/// time steps nearest T, so it ends within half a step of it (a lift of 1.3981 s ends at
/// 1.398 s).
pub(super) fn completed(smp: &Samples, tr: &TrackingResult, duration: f64) -> Check {
    let simulated = smp.t.last().copied().unwrap_or(0.0);
    let half_step = 0.5 * crate::export::MjcfOptions::default().timestep_s;
    Check::lower(
        "simulation.completed",
        simulated,
        (duration - half_step).max(0.0) - 1e-9,
        "s",
        match tr.diverged_at_s {
            Some(t) => format!("the simulation diverged at {t:.3} s"),
            None => "simulated to T without divergence".into(),
        },
    )
}

/// `kinematics.range_of_motion`: the planned angles within the task's ranges [deg]. The
/// simulated ones follow them within the tracking error, which the tracking checks bound;
/// MuJoCo's joint limits are soft.
pub(super) fn range_of_motion(
    plan: &PlanInput,
    model: &BodyModel,
    tol: &Tolerances,
) -> Result<Check> {
    let names = joint_names();
    let limits = crate::plan::limits::joint_limits(model, Some(&plan.task))?;
    let beyond = |q: &[f64; JOINT_COUNT]| -> (f64, usize) {
        (0..JOINT_COUNT)
            .map(|j| {
                (
                    (limits[j].min_rad - q[j])
                        .max(q[j] - limits[j].max_rad)
                        .max(0.0),
                    j,
                )
            })
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
    };
    let mut rom = (0.0, 0, 0.0);
    for f in &plan.frames {
        let (v, j) = beyond(&f.q);
        if v > rom.0 {
            rom = (v, j, f.t);
        }
    }
    Ok(Check::upper(
        "kinematics.range_of_motion",
        rom.0.to_degrees(),
        tol.range_of_motion_deg,
        "deg",
        if rom.0 > 0.0 {
            format!(
                "planned {} beyond its range by {:.2} deg at {:.3} s",
                names[rom.1],
                rom.0.to_degrees(),
                rom.2
            )
        } else {
            "planned angles within the range of motion".into()
        },
    ))
}

/// `tr` with its angle errors (RMS, largest and when) over the rows up to `t_end` [s] only;
/// the feedback shares and the rest as they are.
pub(super) fn until(tr: &TrackingResult, t_end: f64) -> TrackingResult {
    let rows: Vec<&crate::sim::playback::SimRow> =
        tr.rows.iter().filter(|r| r.t_s <= t_end).collect();
    if rows.len() == tr.rows.len() || rows.is_empty() {
        return tr.clone();
    }
    let mut out = tr.clone();
    for j in 0..JOINT_COUNT {
        let (mut sum, mut worst, mut at) = (0.0, 0.0_f64, 0.0);
        for r in &rows {
            let e = (r.q_sim[j] - r.q_plan[j]).abs();
            sum += e * e;
            if e > worst {
                (worst, at) = (e, r.t_s);
            }
        }
        out.rms_error_rad[j] = (sum / rows.len() as f64).sqrt();
        out.max_error_rad[j] = worst;
        out.max_error_at_s[j] = at;
    }
    out
}

/// `tracking.rms`, `tracking.max` [deg] and `tracking.feedback_share`, with each joint's RMS
/// and largest error [deg].
pub(super) fn tracking(
    tr: &TrackingResult,
    tol: &Tolerances,
) -> (Vec<Check>, [f64; JOINT_COUNT], [f64; JOINT_COUNT]) {
    let names = joint_names();
    let mut checks = Vec::new();
    let rms_deg = tr.rms_error_rad.map(f64::to_degrees);
    let max_deg = tr.max_error_rad.map(f64::to_degrees);
    let j = argmax(&rms_deg);
    checks.push(Check::upper(
        "tracking.rms",
        rms_deg[j],
        tol.tracking_rms_deg,
        "deg",
        format!("largest per-joint RMS angle error: {}", names[j]),
    ));
    let j = argmax(&max_deg);
    checks.push(Check::upper(
        "tracking.max",
        max_deg[j],
        tol.tracking_max_deg,
        "deg",
        format!("{} at {:.3} s", names[j], tr.max_error_at_s[j]),
    ));
    let j = argmax(&tr.feedback_share);
    checks.push(Check::upper(
        "tracking.feedback_share",
        tr.feedback_share_total,
        tol.feedback_share,
        "-",
        format!(
            "all joints; largest per joint: {} {:.1} %",
            names[j],
            100.0 * tr.feedback_share[j]
        ),
    ));

    (checks, rms_deg, max_deg)
}
