//! The measurements and checks of `liftsim check` (see the module notes of [`crate::check`]).

use crate::body::{JointId, JOINT_COUNT};
use crate::check::report::{Check, CheckReport, JointFigures};
use crate::check::tolerances::Tolerances;
use crate::check::{balance, collisions, dynamics, ground_reaction, samples, tracking};
use crate::error::{Error, Result};
use crate::plan::read::PlanInput;
use crate::sim::playback::{task_mjcf_with, PlaybackOptions};

pub use crate::check::samples::{ContactRecord, CONTACT_LAG_S};

/// Options of [`check_plan`] beyond the tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckOptions {
    /// Factor on the container's mass in the simulation only (default 1): the plan's own
    /// model, and so the dynamics-consistency check, keep the planned mass. For the
    /// validator's fault tests (`tests/check_sweep.rs`: the container 30 % heavier than planned).
    pub container_mass_scale: f64,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            container_mass_scale: 1.0,
        }
    }
}

/// Simulates and checks `plan` against `tol`: one MuJoCo run with weak-PD tracking, then each
/// family of checks on what it recorded.
pub fn check_plan(
    plan: &PlanInput,
    tol: &Tolerances,
    options: &CheckOptions,
) -> Result<CheckReport> {
    let s = options.container_mass_scale;
    if !(s.is_finite() && s > 0.0) {
        return Err(Error::Invalid(format!(
            "container mass scale {s} must be positive and finite"
        )));
    }
    let model = crate::plan::limits::task_model(&plan.task)?;
    let duration = plan.duration_s();
    let mut sim_task = plan.task.clone();
    sim_task.container.mass_kg *= s;
    // A measured motion's foot is held flat by the residual actuator, whose torque the
    // balance checks judge (see `balance`).
    let xml = task_mjcf_with(&sim_task, plan.measured_motion)?;
    let playback = PlaybackOptions {
        ankle_from_floor: !plan.measured_motion,
        ..PlaybackOptions::for_model(&model)
    };
    let (smp, mut tr) = samples::sample(plan, &xml, &playback, tol)?;
    if plan.box_contact_s.is_some() {
        // A measured box resting on (or sliding along) its surface is carried partly by it,
        // which the hands' measured torques do not know: the feedback share is the held lift's.
        let share = |fb: f64, tau: f64| if tau > 0.0 { (fb / tau).sqrt() } else { 0.0 };
        tr.feedback_share = std::array::from_fn(|j| share(smp.held_feedback2[j], smp.held_tau2[j]));
        tr.feedback_share_total =
            share(smp.held_feedback2.iter().sum(), smp.held_tau2.iter().sum());
    }

    let mut checks = vec![
        tracking::completed(&smp, &tr, duration),
        tracking::range_of_motion(plan, &model, tol)?,
    ];
    // Once a measured box touches its destination, the surface carries a share of it that the
    // markers do not give, while the motion's torques carry it all: the motion is judged
    // (tracking and balance) over the held lift, as its feedback share is.
    // A planned lift is judged whole, on the run as recorded.
    let held = plan
        .box_contact_s
        .map(|[_, b]| (b, tracking::until(&tr, b), smp.until(b)));
    let (held_until, held_tr, held_smp) = match &held {
        Some((b, t, s)) => (*b, t, s),
        None => (f64::INFINITY, &tr, &smp),
    };
    let (tracking_checks, rms_deg, max_deg) = tracking::tracking(held_tr, tol);
    checks.extend(tracking_checks);
    checks.extend(balance::balance(plan, &model, held_smp, tol, held_until));
    checks.extend(collisions::collisions(&smp, tol));
    let (dynamics_checks, dyn_rel, util) = dynamics::dynamics(plan, &model, &smp, tol)?;
    checks.extend(dynamics_checks);
    // A measured ground reaction (an imported lift with a force plate) adds its residuals;
    // without one the report is as before.
    let measured = ground_reaction::ground_reaction_with_simulation(plan, &model, &smp, tol);
    let ground_reaction = measured.map(|(c, figures)| {
        checks.extend(c);
        figures
    });

    let names = joint_names();
    let per_joint: Vec<(String, JointFigures)> = (0..JOINT_COUNT)
        .map(|j| {
            (
                names[j].to_string(),
                JointFigures {
                    tracking_rms_deg: rms_deg[j],
                    tracking_max_deg: max_deg[j],
                    tracking_max_at_s: tr.max_error_at_s[j],
                    feedback_share: tr.feedback_share[j],
                    peak_utilisation: util[j],
                    dynamics_rel_error: dyn_rel[j],
                },
            )
        })
        .collect();
    Ok(CheckReport {
        plan_path: plan.path.clone(),
        checks,
        per_joint,
        ground_reaction,
        tolerances: None,
    })
}

/// The joints' names, in the crate's order.
pub(super) fn joint_names() -> [&'static str; JOINT_COUNT] {
    std::array::from_fn(|j| JointId::ALL[j].name())
}

/// The joint with the largest value.
pub(super) fn argmax(v: &[f64; JOINT_COUNT]) -> usize {
    (0..JOINT_COUNT).fold(0, |b, j| if v[j] > v[b] { j } else { b })
}

/// A check that passes because the plan lacks the per-frame `field` it needs.
pub(super) fn skipped(name: &str, limit: f64, unit: &str, field: &str) -> Check {
    let mut c = Check::upper(
        name,
        0.0,
        limit,
        unit,
        format!("skipped: the plan's frames have no `{field}`"),
    );
    c.pass = true;
    c
}
