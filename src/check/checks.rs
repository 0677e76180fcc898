//! The measurements and checks of `liftsim check` (see the module notes of [`crate::check`]).

use crate::export::build_scene;
use crate::body::{JointId, JOINT_COUNT};
use crate::check::report::{Check, CheckReport, JointFigures};
use crate::check::tolerances::Tolerances;
use crate::error::{Error, Result};
use crate::export::{to_mjcf, FootMount, MjcfOptions};
use crate::plan::read::{interp, PlanInput};
use crate::sim::playback::{task_mjcf, track_mjcf_observed, PlaybackOptions, SimRow};
use crate::sim::Engine;
use std::cmp::Ordering::{Equal, Less};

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

/// One geometry pair's contacts over the run (besides heel/toe on the floor).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactRecord {
    /// The two geoms.
    pub geoms: (String, String),
    /// Whether every instant of it was expected (the container on its own resting surface in
    /// the start or end window).
    pub expected: bool,
    /// First and last time seen [s].
    pub first_s: f64,
    /// Last time seen [s].
    pub last_s: f64,
    /// Largest normal force [N] (of its unexpected instants, when not expected).
    pub max_force_n: f64,
    /// When that force occurred [s].
    pub max_force_at_s: f64,
    /// Largest penetration [m] (of its unexpected instants, when not expected).
    pub max_penetration_m: f64,
}

const FOOT: [&str; 2] = ["heel", "toe"];

/// How far in time [s] the simulated centre of pressure may lag or lead the plan's: a few
/// times the foot contacts' 4 ms time constant (see [`crate::export::mjcf`]).
pub const CONTACT_LAG_S: f64 = 0.01;

/// The resting geom of a station: its surface slab, the floor, or none for a held station.
fn resting_geom(st: &crate::task::Station, slab: &'static str) -> Option<&'static str> {
    if st.has_surface() {
        Some(slab)
    } else if !st.held {
        Some("floor")
    } else {
        None
    }
}

#[derive(Default)]
struct Samples {
    t: Vec<f64>,
    root: Vec<[f64; 3]>,
    heel_n: Vec<f64>,
    toe_n: Vec<f64>,
    cop: Vec<Option<f64>>,
    com: Vec<[f64; 2]>,
    tau_applied: Vec<[f64; JOINT_COUNT]>,
    friction: (f64, f64),
    contacts: Vec<ContactRecord>,
}

/// Simulates and checks `plan` against `tol`.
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
    let xml = task_mjcf(&sim_task)?;
    let playback = PlaybackOptions::for_model(&model);

    let origin = resting_geom(&plan.task.origin, "origin_surface");
    let destination = resting_geom(&plan.task.destination, "destination_surface");
    let window = tol.resting_window * duration;
    let mut smp = Samples::default();
    let mut observe = |row: &SimRow, e: &Engine| {
        let t = row.t_s;
        let (mut heel, mut toe, mut moment) = (0.0, 0.0, 0.0);
        let (mut tangential, mut mu) = (0.0, 0.0_f64);
        for c in e.contacts() {
            let pair = [c.geom1.as_str(), c.geom2.as_str()];
            let foot = pair.iter().find(|g| FOOT.contains(g)).copied();
            if let (Some(f), true) = (foot, pair.contains(&"floor")) {
                let fn_ = c.normal_force_n.max(0.0);
                if f == "heel" {
                    heel += fn_;
                } else {
                    toe += fn_;
                }
                moment += fn_ * c.position_m[0];
                tangential += c.tangential_force_n.abs();
                mu = mu.max(c.friction_mu);
                continue;
            }
            if c.normal_force_n <= 0.0 && c.distance_m >= 0.0 {
                continue;
            }
            let expected = pair.contains(&"container")
                && ((t <= window && origin.is_some_and(|g| pair.contains(&g)))
                    || (t >= duration - window && destination.is_some_and(|g| pair.contains(&g))));
            let geoms = (c.geom1.clone(), c.geom2.clone());
            let rec = match smp.contacts.iter_mut().position(|r| r.geoms == geoms) {
                Some(i) => &mut smp.contacts[i],
                None => {
                    smp.contacts.push(ContactRecord {
                        geoms,
                        expected: true,
                        first_s: t,
                        last_s: t,
                        max_force_n: 0.0,
                        max_force_at_s: t,
                        max_penetration_m: 0.0,
                    });
                    smp.contacts.last_mut().expect("just pushed")
                }
            };
            rec.last_s = t;
            if !expected && rec.expected {
                // From now on report the unexpected instants only.
                rec.expected = false;
                rec.max_force_n = 0.0;
                rec.max_penetration_m = 0.0;
            }
            if expected && !rec.expected {
                continue;
            }
            if c.normal_force_n > rec.max_force_n {
                rec.max_force_n = c.normal_force_n;
                rec.max_force_at_s = t;
            }
            rec.max_penetration_m = rec.max_penetration_m.max(-c.distance_m);
        }
        let total = heel + toe;
        // The foot is one rigid body: it slides when its contacts together need more
        // friction than the cone gives. The sum of the tangential magnitudes bounds the
        // tangential force's magnitude from above, so this is on the safe side.
        if total > 1.0 && mu > 0.0 {
            let r = tangential / (mu * total);
            if r > smp.friction.0 {
                smp.friction = (r, t);
            }
        }
        smp.t.push(t);
        smp.root.push(row.root);
        smp.heel_n.push(heel);
        smp.toe_n.push(toe);
        smp.cop.push((total > 1.0).then(|| moment / total));
        let com = e.subtree_com("foot").unwrap_or([f64::NAN; 3]);
        smp.com.push([com[0], com[2]]);
        smp.tau_applied.push(row.tau_applied);
    };
    let (_settled, tr) = track_mjcf_observed(plan, &xml, &playback, &mut observe)?;

    let mut checks = Vec::new();
    let simulated = smp.t.last().copied().unwrap_or(0.0);
    checks.push(Check::lower(
        "simulation.completed",
        simulated,
        duration - 1e-9,
        "s",
        match tr.diverged_at_s {
            Some(t) => format!("the simulation diverged at {t:.3} s"),
            None => "simulated to T without divergence".into(),
        },
    ));

    let names: Vec<&str> = JointId::ALL.iter().map(|j| j.name()).collect();

    // Range of motion of the planned angles (the simulated ones follow them within the
    // tracking error, which the tracking checks bound; MuJoCo's joint limits are soft).
    let limits = crate::plan::limits::joint_limits(&model, Some(&plan.task))?;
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
    checks.push(Check::upper(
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
    ));

    // Tracking.
    let argmax =
        |v: &[f64; JOINT_COUNT]| (0..JOINT_COUNT).fold(0, |b, j| if v[j] > v[b] { j } else { b });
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

    // Balance.
    let frames = &plan.frames;
    let has_cop = frames.iter().all(|f| f.cop_x.is_some());
    if has_cop {
        let (mut worst, mut at) = (0.0_f64, 0.0);
        for (k, &t) in smp.t.iter().enumerate() {
            // Before the contacts have taken up the planned load, they carry the settled
            // static posture's.
            if t < CONTACT_LAG_S {
                continue;
            }
            // The nearest planned value within the contacts' lag: the plan's centre of
            // pressure may jump (at t = 0 the planned accelerations start at once), and the
            // soft contacts follow a jump within their time constant.
            let d = match smp.cop[k] {
                Some(c) => (-10..=10)
                    .map(|i| {
                        let tau = t + CONTACT_LAG_S * f64::from(i) / 10.0;
                        let p = interp(frames, tau, |f| f.cop_x.unwrap_or(f64::NAN));
                        (c - p).abs()
                    })
                    .fold(f64::INFINITY, f64::min),
                None => f64::INFINITY,
            };
            if !matches!(d.partial_cmp(&worst), Some(Less | Equal)) {
                worst = d;
                at = t;
            }
            if !d.is_finite() {
                break;
            }
        }
        checks.push(Check::upper(
            "balance.cop_vs_plan",
            worst,
            tol.cop_m,
            "m",
            format!("largest |simulated - planned centre of pressure| at {at:.3} s"),
        ));
    } else {
        checks.push(skipped("balance.cop_vs_plan", tol.cop_m, "m", "cop_x"));
    }
    let (heel_x, toe_x) = (model.foot.heel_x_m, model.foot.toe_x_m);
    let (mut margin, mut at, mut side) = (f64::INFINITY, 0.0, "heel");
    for (k, &t) in smp.t.iter().enumerate() {
        let (m, s) = match smp.cop[k] {
            Some(c) if c - heel_x <= toe_x - c => (c - heel_x, "heel"),
            Some(c) => (toe_x - c, "toe"),
            None => (f64::NEG_INFINITY, "no contact"),
        };
        if m < margin {
            (margin, at, side) = (m, t, s);
        }
    }
    checks.push(Check::lower(
        "balance.support_margin",
        margin,
        tol.support_margin_m,
        "m",
        format!("closest to the {side} edge at {at:.3} s (support x {heel_x:.3} to {toe_x:.3} m)"),
    ));
    let (mut fmin, mut at, mut which) = (f64::INFINITY, 0.0, "heel");
    for (k, &t) in smp.t.iter().enumerate() {
        for (f, w) in [(smp.heel_n[k], "heel"), (smp.toe_n[k], "toe")] {
            if f < fmin {
                (fmin, at, which) = (f, t, w);
            }
        }
    }
    checks.push(Check::lower(
        "balance.foot_force",
        fmin,
        tol.foot_force_n,
        "N",
        format!("smallest normal force: {which} at {at:.3} s"),
    ));
    let (fr, fr_at) = smp.friction;
    checks.push(Check::upper(
        "balance.friction_cone",
        fr,
        tol.friction_cone_fraction,
        "mu",
        format!(
            "largest foot tangential / (mu x normal) force, heel and toe together, at {fr_at:.3} s"
        ),
    ));
    let root_worst = |k: usize| {
        smp.root
            .iter()
            .zip(&smp.t)
            .map(|(r, &t)| (if k == 1 { r[1] } else { r[k].abs() }, t))
            .fold(
                (f64::NEG_INFINITY, 0.0),
                |b, v| if v.0 > b.0 { v } else { b },
            )
    };
    let (v, t) = root_worst(2);
    checks.push(Check::upper(
        "balance.tip",
        v.to_degrees(),
        tol.tip_deg,
        "deg",
        format!("largest |root pitch| at {t:.3} s"),
    ));
    let (v, t) = root_worst(1);
    checks.push(Check::upper(
        "balance.lift",
        v,
        tol.lift_m,
        "m",
        format!("largest root height at {t:.3} s"),
    ));
    let (v, t) = root_worst(0);
    checks.push(Check::upper(
        "balance.slip",
        v,
        tol.slip_m,
        "m",
        format!("largest |root x| at {t:.3} s"),
    ));
    if frames.iter().all(|f| f.com.is_some()) {
        let (mut worst, mut at) = (0.0_f64, 0.0);
        for (k, &t) in smp.t.iter().enumerate() {
            let px = interp(frames, t, |f| f.com.map_or(f64::NAN, |c| c[0]));
            let pz = interp(frames, t, |f| f.com.map_or(f64::NAN, |c| c[1]));
            let d = (smp.com[k][0] - px).hypot(smp.com[k][1] - pz);
            if !matches!(d.partial_cmp(&worst), Some(Less | Equal)) {
                (worst, at) = (d, t);
            }
        }
        checks.push(Check::upper(
            "balance.com_vs_plan",
            worst,
            tol.com_m,
            "m",
            format!("largest |simulated - planned centre of mass| at {at:.3} s"),
        ));
    } else {
        checks.push(skipped("balance.com_vs_plan", tol.com_m, "m", "com"));
    }

    // Collisions.
    let unexpected: Vec<&ContactRecord> = smp.contacts.iter().filter(|c| !c.expected).collect();
    let list = |recs: &[&ContactRecord]| {
        recs.iter()
            .map(|c| {
                format!(
                    "{}-{} {:.3}-{:.3} s, {:.1} N at {:.3} s, {:.1} mm deep",
                    c.geoms.0,
                    c.geoms.1,
                    c.first_s,
                    c.last_s,
                    c.max_force_n,
                    c.max_force_at_s,
                    1e3 * c.max_penetration_m
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let expected: Vec<&ContactRecord> = smp.contacts.iter().filter(|c| c.expected).collect();
    let detail = if unexpected.is_empty() {
        format!(
            "no unexpected contact{}",
            if expected.is_empty() {
                String::new()
            } else {
                format!(" (expected: {})", list(&expected))
            }
        )
    } else {
        format!("unexpected: {}", list(&unexpected))
    };
    let fmax = unexpected.iter().map(|c| c.max_force_n).fold(0.0, f64::max);
    let pmax = unexpected
        .iter()
        .map(|c| c.max_penetration_m)
        .fold(0.0, f64::max);
    checks.push(Check::upper(
        "collisions.force",
        fmax,
        tol.collision_force_n,
        "N",
        detail.clone(),
    ));
    checks.push(Check::upper(
        "collisions.penetration",
        pmax,
        tol.collision_penetration_m,
        "m",
        detail,
    ));

    // Dynamics consistency: mj_inverse on the plan's own model, foot welded, contacts off, the
    // box on its hinge held level (as planned).
    let scene = build_scene(model.clone(), Some(&plan.task));
    let fixed = to_mjcf(
        &scene,
        &MjcfOptions {
            foot: FootMount::Fixed,
            contacts: false,
            container_hinge: true,
            ..MjcfOptions::default()
        },
    );
    let mut engine = Engine::from_mjcf(&fixed)?;
    let mj: Vec<[f64; JOINT_COUNT]> = frames
        .iter()
        .map(|f| engine.inverse(&f.q, &f.qd, &f.qdd).0)
        .collect();
    let scale: [f64; JOINT_COUNT] =
        std::array::from_fn(|j| mj.iter().map(|t| t[j].abs()).fold(1.0, f64::max));
    let mut dyn_rel = [0.0_f64; JOINT_COUNT];
    let mut dyn_at = [0.0; JOINT_COUNT];
    for (f, m) in frames.iter().zip(&mj) {
        for j in 0..JOINT_COUNT {
            let e = (f.tau[j] - m[j]).abs() / scale[j];
            if e > dyn_rel[j] {
                (dyn_rel[j], dyn_at[j]) = (e, f.t);
            }
        }
    }
    let j = argmax(&dyn_rel);
    // Torques from an imported file are checked, not trusted: say whose they are.
    let whose = match plan.tau_source.as_deref() {
        Some("file") => "the imported file's tau (import.tau_source: file)",
        Some("inverse_dynamics") => "imported tau (liftsim's inverse dynamics of the motion)",
        _ => "plan tau",
    };
    checks.push(Check::upper(
        "dynamics.mj_inverse",
        dyn_rel[j],
        tol.dynamics_rel,
        "-",
        format!(
            "largest |mj_inverse - {whose}| / max |tau| (foot welded): {} at {:.3} s",
            names[j], dyn_at[j]
        ),
    ));
    let mut util = [f64::NAN; JOINT_COUNT];
    let mut util_at = [0.0; JOINT_COUNT];
    if frames.iter().all(|f| f.strength.is_some()) {
        util = [0.0; JOINT_COUNT];
        for (k, &t) in smp.t.iter().enumerate() {
            for j in 0..JOINT_COUNT {
                let s = interp(frames, t, |f| f.strength.map_or(f64::NAN, |s| s[j]));
                let u = smp.tau_applied[k][j].abs() / s;
                if !matches!(u.partial_cmp(&util[j]), Some(Less | Equal)) {
                    (util[j], util_at[j]) = (u, t);
                }
            }
        }
        let j = argmax(&util);
        checks.push(Check::upper(
            "dynamics.utilisation",
            util[j],
            tol.utilisation,
            "-",
            format!(
                "largest realized |tau| / strength: {} at {:.3} s",
                names[j], util_at[j]
            ),
        ));
    } else {
        checks.push(skipped(
            "dynamics.utilisation",
            tol.utilisation,
            "-",
            "strength",
        ));
    }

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
    })
}

fn skipped(name: &str, limit: f64, unit: &str, field: &str) -> Check {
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
