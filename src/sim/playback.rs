//! Forward simulation of a plan in MuJoCo: the planned torques played as motor controls on the
//! free-standing body.
//!
//! **Model.** The MJCF of the plan's subject and task from the same generator as
//! `liftsim model --task` ([`build_scene`] and [`to_mjcf`] with the default options): the foot
//! free on heel and toe contacts (root joints `root_x`, `root_z`, `root_pitch`), contacts on,
//! the container fixed to the hands, the MJCF's time step (1 ms) and integrator
//! (`implicitfast`).
//!
//! **Initial state and settling.** The joints start at the plan's `q` and `qd` at t = 0 with
//! the root at 0 (heel and toe touching the floor). The foot contacts then settle for
//! [`PlaybackOptions::settle_s`] (0.3 s) without moving the joints: the motors apply the
//! torques that hold `q(0)` against gravity (MuJoCo's `mj_inverse` on a contact-free copy at
//! zero velocity and acceleration) and the joints are put back at `q(0)` with zero velocity
//! after every step, so only the foot moves on its contacts, to the equilibrium of the static
//! posture. After that the joint velocities are set to `qd(0)`, the root keeps its settled
//! pose, the root and the container's hinge start at rest, and the time is reset to 0.
//!
//! **Torque interpolation.** Between frames, each joint's torque is a piecewise cubic Hermite
//! curve through the plan's `tau` with slopes from second-order three-point finite differences
//! (one-sided three-point at the ends): C1, exact at the frames, no recomputation from the
//! plan's polynomials. The step from t to t + dt uses the torque at the step's midpoint
//! t + dt/2. The reference angles and velocities of the tracking run and of the error measures
//! are cubic Hermite curves through the frames' (`q`, `qd`) and (`qd`, `qdd`).
//!
//! **Contacts.** By default every contact of the MJCF is simulated; [`ContactSet::FootOnly`]
//! keeps only heel and toe on the floor, which isolates the plan's dynamics from its
//! collisions (a plan whose body or container hits the workstation tracks badly with all
//! contacts; the tracking run lists such contacts).
//!
//! **Two runs.** (a) Open loop: controls = planned torques; for each joint the first time
//! |q_sim - q_plan| exceeds 5 degrees. (b) Tracking: planned torques plus a weak joint-space PD
//! on (q_plan(t), qd_plan(t)) with the gains of [`PdGains::weak`], the ankle's angle measured
//! from the floor (the ankle's plus the free foot's pitch, as the plan's flat foot has it); per
//! joint the RMS and largest angle error (and when), and the feedback share (RMS feedback
//! torque / RMS planned torque). Controls are clamped to the motors' ranges (the joints' peak strengths), and the
//! applied, clamped value is what is recorded.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::body::{BodyModel, JointId, JOINT_COUNT};
use crate::error::{Error, Result};
use crate::export::build_scene;
use crate::export::{to_mjcf, MjcfOptions};
use crate::output::write_files_atomic;
use crate::plan::read::{PlanFrame, PlanInput};
use crate::sim::Engine;

/// Joint-space PD gains, per joint in liftsim's order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PdGains {
    /// Stiffness [N m/rad].
    pub kp: [f64; JOINT_COUNT],
    /// Damping [N m s/rad].
    pub kd: [f64; JOINT_COUNT],
}

impl PdGains {
    /// Fraction of a joint's peak strength per radian of error used as stiffness.
    pub const KP_PER_STRENGTH: f64 = 4.0;
    /// Damping time constant: kd = this x kp [s].
    pub const KD_OVER_KP_S: f64 = 0.1;

    /// The weak tracking gains: kp = 4 x peak strength [N m] per rad (a 1 degree error draws
    /// 7 % of the joint's peak strength; 820 to 1750 N m/rad for the default subject), kd =
    /// 0.1 s x kp. The stooped body is an unstable chain: its gravitational stiffness at the
    /// ankle is several hundred N m/rad and its fastest mode doubles an error in about 70 ms,
    /// so any weaker PD lets the integration error of a consistent plan grow into degrees
    /// (at 0.3 x strength per rad the paper's tasks drifted by 5 to 17 deg). At these gains a
    /// consistent plan draws 1 to 2 % of its torque from the feedback, while a plan whose
    /// torques are wrong by 20 % draws about as much as the error.
    pub fn weak(model: &BodyModel) -> PdGains {
        let kp: [f64; JOINT_COUNT] = std::array::from_fn(|j| {
            Self::KP_PER_STRENGTH * model.joint(JointId::ALL[j]).strength.effort_nm()
        });
        PdGains {
            kp,
            kd: kp.map(|k| Self::KD_OVER_KP_S * k),
        }
    }
}

/// Which contacts the simulation keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactSet {
    /// Every contact of the MJCF (foot-floor, container and body against the workstation,
    /// container against the body): the real check.
    #[default]
    All,
    /// Only heel and toe against the floor: the plan's dynamics alone, without collisions.
    FootOnly,
}

/// A contact other than heel/toe-floor seen during the tracking run.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactEvent {
    /// The two geoms.
    pub geoms: (String, String),
    /// First time it was active with a positive normal force [s].
    pub first_s: f64,
    /// Largest normal force [N].
    pub max_force_n: f64,
}

/// Options of [`simulate_plan_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaybackOptions {
    /// Settling time of the foot contacts before t = 0 [s].
    pub settle_s: f64,
    /// Open-loop deviation that counts as drift [rad].
    pub drift_limit_rad: f64,
    /// Gains of the tracking run.
    pub gains: PdGains,
    /// Contacts simulated.
    pub contacts: ContactSet,
    /// Whether the tracking PD holds the ankle's angle from the floor (the ankle's plus the
    /// free foot's pitch; default true), rather than from the foot. A measured motion's check
    /// holds the foot flat by the root residual instead ([`crate::export::MjcfOptions::root_residual`]),
    /// and its tolerances were derived with the ankle held to the foot.
    pub ankle_from_floor: bool,
}

impl PlaybackOptions {
    /// 0.3 s settling, 5 degrees drift limit, [`PdGains::weak`], every contact.
    pub fn for_model(model: &BodyModel) -> PlaybackOptions {
        PlaybackOptions {
            settle_s: 0.3,
            drift_limit_rad: 5f64.to_radians(),
            gains: PdGains::weak(model),
            contacts: ContactSet::All,
            ankle_from_floor: true,
        }
    }
}

/// One simulated instant. `tau_*` are the controls applied from `t_s` to the next row (the
/// last row's are those that would be applied at T).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimRow {
    /// Time [s].
    pub t_s: f64,
    /// Simulated joint angles [rad].
    pub q_sim: [f64; JOINT_COUNT],
    /// Planned joint angles at this time [rad].
    pub q_plan: [f64; JOINT_COUNT],
    /// Root x [m], z [m], pitch [rad].
    pub root: [f64; 3],
    /// Applied motor torque (planned + feedback, clamped to the motor range) [N m].
    pub tau_applied: [f64; JOINT_COUNT],
    /// Planned torque (interpolated) [N m].
    pub tau_plan: [f64; JOINT_COUNT],
    /// PD feedback torque (zero open loop) [N m].
    pub tau_feedback: [f64; JOINT_COUNT],
}

/// Result of the open-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopResult {
    /// Per joint, the first time |q_sim - q_plan| exceeded the drift limit, if it did [s].
    pub drift_s: [Option<f64>; JOINT_COUNT],
    /// When the simulation became non-finite or MuJoCo reset it, if it did [s].
    pub diverged_at_s: Option<f64>,
    /// How far the run went [s] (it stops once every joint has drifted).
    pub simulated_s: f64,
}

/// Result of the tracking run.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingResult {
    /// Every simulated instant, 0 to T at the time step.
    pub rows: Vec<SimRow>,
    /// Per joint RMS angle error [rad].
    pub rms_error_rad: [f64; JOINT_COUNT],
    /// Per joint largest |angle error| [rad].
    pub max_error_rad: [f64; JOINT_COUNT],
    /// When each largest error occurred [s].
    pub max_error_at_s: [f64; JOINT_COUNT],
    /// Per joint RMS feedback torque / RMS planned torque [-].
    pub feedback_share: [f64; JOINT_COUNT],
    /// Over all joints: sqrt(sum of squared feedback) / sqrt(sum of squared planned torque).
    pub feedback_share_total: f64,
    /// When the simulation became non-finite or MuJoCo reset it, if it did [s].
    pub diverged_at_s: Option<f64>,
    /// Root pose at the end [m, m, rad].
    pub final_root: [f64; 3],
    /// Contacts other than heel/toe on the floor, in order of first occurrence.
    pub other_contacts: Vec<ContactEvent>,
}

/// Both runs of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// The plan file simulated.
    pub plan_path: PathBuf,
    /// Simulated duration T [s] (the plan's last frame).
    pub duration_s: f64,
    /// Integration time step [s].
    pub timestep_s: f64,
    /// The options used.
    pub options: PlaybackOptions,
    /// Root pose after settling, at t = 0 [m, m, rad].
    pub settled_root: [f64; 3],
    /// Run (a).
    pub open_loop: OpenLoopResult,
    /// Run (b).
    pub tracking: TrackingResult,
}

/// Called at every simulated instant with the row just recorded and the engine.
type Observer<'a> = &'a mut dyn FnMut(&SimRow, &Engine);

/// The plan's frames as interpolating curves (see the module notes).
#[derive(Debug, Clone)]
pub struct PlanTrack {
    frames: Vec<PlanFrame>,
    tau_slope: Vec<[f64; JOINT_COUNT]>,
}

fn hermite(y0: f64, m0: f64, y1: f64, m1: f64, h: f64, s: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * m0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * m1
}

impl PlanTrack {
    /// Builds the curves; `frames` must hold at least 3 frames with increasing times (as
    /// [`crate::plan::read::parse_plan`] guarantees).
    pub fn new(frames: &[PlanFrame]) -> Result<PlanTrack> {
        let n = frames.len();
        if n < 3 {
            return Err(Error::Invalid(format!(
                "a plan needs at least 3 frames to interpolate, it has {n}"
            )));
        }
        let h = |i: usize| frames[i + 1].t - frames[i].t;
        let secant = |i: usize, j: usize| (frames[i + 1].tau[j] - frames[i].tau[j]) / h(i);
        let tau_slope = (0..n)
            .map(|i| {
                std::array::from_fn(|j| {
                    if i == 0 {
                        let (h0, h1) = (h(0), h(1));
                        ((2.0 * h0 + h1) * secant(0, j) - h0 * secant(1, j)) / (h0 + h1)
                    } else if i == n - 1 {
                        let (h0, h1) = (h(n - 3), h(n - 2));
                        ((2.0 * h1 + h0) * secant(n - 2, j) - h1 * secant(n - 3, j)) / (h0 + h1)
                    } else {
                        let (h0, h1) = (h(i - 1), h(i));
                        (h1 * secant(i - 1, j) + h0 * secant(i, j)) / (h0 + h1)
                    }
                })
            })
            .collect();
        Ok(PlanTrack {
            frames: frames.to_vec(),
            tau_slope,
        })
    }

    /// The interval index and normalised position in it at time `t` (clamped to the frames).
    fn locate(&self, t: f64) -> (usize, f64, f64) {
        let n = self.frames.len();
        let t = t.clamp(self.frames[0].t, self.frames[n - 1].t);
        let i = self
            .frames
            .partition_point(|f| f.t <= t)
            .saturating_sub(1)
            .min(n - 2);
        let h = self.frames[i + 1].t - self.frames[i].t;
        (i, ((t - self.frames[i].t) / h).clamp(0.0, 1.0), h)
    }

    fn eval(
        &self,
        t: f64,
        y: impl Fn(&PlanFrame) -> [f64; JOINT_COUNT],
        m: impl Fn(usize) -> [f64; JOINT_COUNT],
    ) -> [f64; JOINT_COUNT] {
        let (i, s, h) = self.locate(t);
        let (y0, y1, m0, m1) = (y(&self.frames[i]), y(&self.frames[i + 1]), m(i), m(i + 1));
        std::array::from_fn(|j| hermite(y0[j], m0[j], y1[j], m1[j], h, s))
    }

    /// Planned angles at `t` [rad].
    pub fn q(&self, t: f64) -> [f64; JOINT_COUNT] {
        self.eval(t, |f| f.q, |i| self.frames[i].qd)
    }

    /// Planned velocities at `t` [rad/s].
    pub fn qd(&self, t: f64) -> [f64; JOINT_COUNT] {
        self.eval(t, |f| f.qd, |i| self.frames[i].qdd)
    }

    /// Planned accelerations at `t` [rad/s^2], linear between frames.
    pub fn qdd(&self, t: f64) -> [f64; JOINT_COUNT] {
        let (i, s, _) = self.locate(t);
        let (a, b) = (self.frames[i].qdd, self.frames[i + 1].qdd);
        std::array::from_fn(|j| a[j] * (1.0 - s) + b[j] * s)
    }

    /// Planned torques at `t` [N m].
    pub fn tau(&self, t: f64) -> [f64; JOINT_COUNT] {
        self.eval(t, |f| f.tau, |i| self.tau_slope[i])
    }

    /// The box's pitch in the hands at `t`: pitch [rad] and rate [rad/s] cubic Hermite curves
    /// through the frames' (pitch, rate) and (rate, acceleration), the acceleration [rad/s^2]
    /// linear; zero where the frames have none (a level box).
    pub fn held_pitch(&self, t: f64) -> [f64; 3] {
        let (i, s, h) = self.locate(t);
        let (Some(a), Some(b)) = (self.frames[i].held_pitch, self.frames[i + 1].held_pitch) else {
            return [0.0; 3];
        };
        [
            hermite(a[0], a[1], b[0], b[1], h, s),
            hermite(a[1], a[2], b[1], b[2], h, s),
            a[2] * (1.0 - s) + b[2] * s,
        ]
    }
}

/// The plan's MJCF: free foot, contacts on, the task's container and surfaces, the container
/// on a free hinge at the grip so that it stays level as the planner assumes.
pub fn plan_mjcf(plan: &PlanInput) -> Result<String> {
    task_mjcf(&plan.task)
}

/// Simulates `plan` with [`PlaybackOptions::for_model`].
pub fn simulate_plan(plan: &PlanInput) -> Result<Simulation> {
    let model = crate::plan::limits::task_model(&plan.task)?;
    simulate_plan_with(plan, &PlaybackOptions::for_model(&model))
}

/// Simulates `plan`: open loop, then with the PD tracking term.
pub fn simulate_plan_with(plan: &PlanInput, options: &PlaybackOptions) -> Result<Simulation> {
    simulate_mjcf(plan, &plan_mjcf(plan)?, options)
}

/// Simulates `plan` on a given MJCF document (which must have liftsim's joints, motors in
/// joint order and the free foot's root joints), e.g. a modified [`plan_mjcf`].
pub fn simulate_mjcf(plan: &PlanInput, xml: &str, options: &PlaybackOptions) -> Result<Simulation> {
    let xml = xml.to_string();
    let track = PlanTrack::new(&plan.frames)?;
    let duration_s = plan.duration_s();

    let (mut engine, settled_root) = settled_engine(&xml, plan, options)?;
    let timestep_s = engine.timestep_s();
    let open = run(
        &mut engine,
        &track,
        duration_s,
        None,
        options.ankle_from_floor,
        Some(options.drift_limit_rad),
        None,
    );
    let mut drift_s = [None; JOINT_COUNT];
    for r in &open.rows {
        for j in 0..JOINT_COUNT {
            if drift_s[j].is_none() && (r.q_sim[j] - r.q_plan[j]).abs() > options.drift_limit_rad {
                drift_s[j] = Some(r.t_s);
            }
        }
    }
    if let Some(t) = open.diverged_at_s {
        for d in drift_s.iter_mut() {
            d.get_or_insert(t);
        }
    }
    let open_loop = OpenLoopResult {
        drift_s,
        diverged_at_s: open.diverged_at_s,
        simulated_s: open.rows.last().map_or(0.0, |r| r.t_s),
    };

    let (mut engine, _) = settled_engine(&xml, plan, options)?;
    let pd = run(
        &mut engine,
        &track,
        duration_s,
        Some(&options.gains),
        options.ankle_from_floor,
        None,
        None,
    );
    let tracking = tracking_result(pd);
    Ok(Simulation {
        plan_path: plan.path.clone(),
        duration_s,
        timestep_s,
        options: *options,
        settled_root,
        open_loop,
        tracking,
    })
}

/// Only the tracking run (b) of `plan` on a given MJCF document (as [`simulate_mjcf`]
/// requires), calling `observer` at every simulated instant with the row just recorded and the
/// engine (its contacts and derived quantities are those of the last step, or of the forward
/// pass at t = 0). Returns the settled root pose and the tracking result. This is what
/// `liftsim check` measures the realized foot contacts, centre of mass and collisions with.
pub fn track_mjcf_observed(
    plan: &PlanInput,
    xml: &str,
    options: &PlaybackOptions,
    observer: &mut dyn FnMut(&SimRow, &Engine),
) -> Result<([f64; 3], TrackingResult)> {
    let track = PlanTrack::new(&plan.frames)?;
    let (mut engine, settled_root) = settled_engine(xml, plan, options)?;
    let pd = run(
        &mut engine,
        &track,
        plan.duration_s(),
        Some(&options.gains),
        options.ankle_from_floor,
        None,
        Some(observer),
    );
    Ok((settled_root, tracking_result(pd)))
}

/// The playback's time step [s]. The tracking PD's damping is applied as an explicit torque,
/// and explicit velocity feedback is stable only while kd dt stays below about twice the
/// smallest effective inertia it drives. At 1 ms the weak gains' kd (0.1 s x 4 x the elbow's
/// peak strength, about 92 N m s/rad) exceeded that for the arms of a short, heavy man holding
/// a light box with the elbows nearly straight: the elbow's and the shoulder's feedback
/// alternated in sign from step to step, past 200 N m, while the angle error stayed at
/// 0.1 deg, and the check failed a plan it passes at 0.5 ms (tests/check.rs). The exported
/// models keep MuJoCo's usual 1 ms.
pub const PLAYBACK_TIMESTEP_S: f64 = 0.0005;

/// The plan's MJCF for a given task (e.g. the plan's task with a modified container, to
/// simulate a different load than planned): as [`plan_mjcf`].
pub fn task_mjcf(task: &crate::task::Task) -> Result<String> {
    task_mjcf_with(task, false)
}

/// As [`task_mjcf`], with the root residual actuator when `root_residual` is set (the check of
/// a measured motion, [`MjcfOptions::root_residual`]).
pub fn task_mjcf_with(task: &crate::task::Task, root_residual: bool) -> Result<String> {
    let model = crate::plan::limits::task_model(task)?;
    let scene = build_scene(model, Some(task));
    Ok(to_mjcf(
        &scene,
        &MjcfOptions {
            container_hinge: true,
            root_residual,
            timestep_s: PLAYBACK_TIMESTEP_S,
            ..MjcfOptions::default()
        },
    ))
}

/// Loads the MJCF, sets q(0), qd(0), settles the foot contacts and resets the joints and the
/// time (see the module notes). Returns the engine and the settled root pose.
fn settled_engine(
    xml: &str,
    plan: &PlanInput,
    options: &PlaybackOptions,
) -> Result<(Engine, [f64; 3])> {
    let mut e = match options.contacts {
        ContactSet::All => Engine::from_mjcf(xml)?,
        ContactSet::FootOnly => Engine::from_mjcf_with_contacts_only(xml, &FOOT_GEOMS)?,
    };
    let f0 = plan.frames[0];
    // The box settles at its first pitch, at rest.
    let pitch0 = [f0.held_pitch.map_or(0.0, |p| p[0]), 0.0, 0.0];
    // The torques that hold q(0) still (gravity only), from MuJoCo's own inverse dynamics on a
    // contact-free copy: with no joint moving, the foot contacts then carry the static load.
    let mut still = Engine::from_mjcf_with_contacts_only(xml, &[])?;
    still.set_box_pitch(pitch0);
    let (hold, _) = still.inverse(&f0.q, &[0.0; JOINT_COUNT], &[0.0; JOINT_COUNT]);
    e.set_box_pitch(pitch0);
    e.set_state(&f0.q, &[0.0; JOINT_COUNT]);
    let steps = (options.settle_s / e.timestep_s()).round() as usize;
    for _ in 0..steps {
        e.set_ctrl(&hold);
        e.step();
        // The joints stay locked at q(0); only the root (the foot on its contacts) moves.
        e.set_joint_state(&f0.q, &[0.0; JOINT_COUNT]);
        if !e.state_is_finite() {
            return Err(Error::Mujoco(format!(
                "{}: the body diverged while its foot contacts settled at the plan's initial \
                 posture",
                plan.path.display()
            )));
        }
    }
    e.set_joint_state(&f0.q, &f0.qd);
    // The root and the container's hinge start at rest (the settling leaves the box turning
    // slowly on its frictionless hinge otherwise).
    e.stop_other_coordinates();
    e.set_time_s(0.0);
    e.forward();
    let root = e.root_pose().ok_or_else(|| {
        Error::Mujoco("the simulation model has no root joints (free foot expected)".into())
    })?;
    Ok((e, root))
}

/// The geoms of the foot-floor support.
const FOOT_GEOMS: [&str; 3] = ["floor", "heel", "toe"];

struct Pass {
    rows: Vec<SimRow>,
    diverged_at_s: Option<f64>,
    other_contacts: Vec<ContactEvent>,
}

/// Integrates from the engine's state at t = 0 to `duration_s`. With `stop_at_drift`, stops
/// once every joint has deviated by more than that [rad].
fn run(
    e: &mut Engine,
    track: &PlanTrack,
    duration_s: f64,
    gains: Option<&PdGains>,
    ankle_from_floor: bool,
    stop_at_drift: Option<f64>,
    mut observer: Option<Observer>,
) -> Pass {
    let dt = e.timestep_s();
    let steps = (duration_s / dt).round() as usize;
    let ranges: [Option<[f64; 2]>; JOINT_COUNT] =
        std::array::from_fn(|j| e.ctrl_range(JointId::ALL[j]));
    let mut rows = Vec::with_capacity(steps + 1);
    let mut drifted = [false; JOINT_COUNT];
    let mut diverged_at_s = None;
    let mut other_contacts: Vec<ContactEvent> = Vec::new();
    for k in 0..=steps {
        let t = (k as f64 * dt).min(duration_s);
        let q = e.joint_angles();
        let qd = e.joint_velocities();
        let q_plan = track.q(t);
        let tau_plan = track.tau((t + 0.5 * dt).min(duration_s));
        let tau_feedback: [f64; JOINT_COUNT] = match gains {
            Some(g) => {
                let qd_plan = track.qd(t);
                let (q_fb, qd_fb) = if ankle_from_floor {
                    world_shank(e, q, qd)
                } else {
                    (q, qd)
                };
                std::array::from_fn(|j| {
                    g.kp[j] * (q_plan[j] - q_fb[j]) + g.kd[j] * (qd_plan[j] - qd_fb[j])
                })
            }
            None => [0.0; JOINT_COUNT],
        };
        let tau_applied: [f64; JOINT_COUNT] = std::array::from_fn(|j| {
            let u = tau_plan[j] + tau_feedback[j];
            match ranges[j] {
                Some([lo, hi]) => u.clamp(lo, hi),
                None => u,
            }
        });
        rows.push(SimRow {
            t_s: t,
            q_sim: q,
            q_plan,
            root: e.root_pose().unwrap_or([0.0; 3]),
            tau_applied,
            tau_plan,
            tau_feedback,
        });
        if let Some(obs) = observer.as_mut() {
            obs(rows.last().expect("just pushed"), e);
        }
        if let Some(limit) = stop_at_drift {
            for j in 0..JOINT_COUNT {
                drifted[j] |= (q[j] - q_plan[j]).abs() > limit;
            }
            if drifted.iter().all(|d| *d) {
                break;
            }
        }
        if gains.is_some() {
            for c in e.contacts() {
                let foot = FOOT_GEOMS.contains(&c.geom1.as_str())
                    && FOOT_GEOMS.contains(&c.geom2.as_str());
                if foot || c.normal_force_n <= 0.0 {
                    continue;
                }
                let pair = (c.geom1, c.geom2);
                match other_contacts.iter_mut().find(|o| o.geoms == pair) {
                    Some(o) => o.max_force_n = o.max_force_n.max(c.normal_force_n),
                    None => other_contacts.push(ContactEvent {
                        geoms: pair,
                        first_s: t,
                        max_force_n: c.normal_force_n,
                    }),
                }
            }
        }
        if k == steps {
            break;
        }
        e.set_ctrl(&tau_applied);
        e.set_planned_acceleration(Some(track.qdd((t + 0.5 * dt).min(duration_s))));
        e.set_box_pitch(track.held_pitch((t + 0.5 * dt).min(duration_s)));
        e.step();
        // MuJoCo resets the data (time back to 0) when the state becomes unstable.
        if !e.state_is_finite() || e.time_s() < t + 0.5 * dt {
            diverged_at_s = Some(t + dt);
            break;
        }
    }
    Pass {
        rows,
        diverged_at_s,
        other_contacts,
    }
}

/// The angles and rates the tracking PD compares with the plan's [rad, rad/s]: the joints', with
/// the ankle's measured from the floor rather than from the foot (the ankle's plus the free
/// foot's pitch, about the same axis). The plan's foot lies flat, so its ankle angle is the
/// shank's inclination in the world, which gravity acts on; on its soft contacts the
/// simulated foot rocks by tenths of a degree with the ankle's torque, and a PD that held the
/// ankle to the foot would tilt the whole body by as much. Standing, gravity takes nearly as
/// much stiffness from the ankle (about 750 N m/rad for the default subject) as its PD gives
/// (about 1,000), so that tilt drew a tracking torque several times its own gravity moment: a
/// consistent 2 s free-style lift onto a waist-high table drew 27 % of its ankle torque from
/// the feedback and failed the check.
fn world_shank(
    e: &Engine,
    q: [f64; JOINT_COUNT],
    qd: [f64; JOINT_COUNT],
) -> ([f64; JOINT_COUNT], [f64; JOINT_COUNT]) {
    let (mut q, mut qd) = (q, qd);
    if let (Some(pose), Some(rate)) = (e.root_pose(), e.root_velocity()) {
        let a = JointId::Ankle.index();
        q[a] += pose[2];
        qd[a] += rate[2];
    }
    (q, qd)
}

fn tracking_result(pass: Pass) -> TrackingResult {
    let rows = pass.rows;
    let n = rows.len().max(1) as f64;
    let mut rms = [0.0; JOINT_COUNT];
    let mut max = [0.0; JOINT_COUNT];
    let mut at = [0.0; JOINT_COUNT];
    let mut fb2 = [0.0; JOINT_COUNT];
    let mut tau2 = [0.0; JOINT_COUNT];
    for r in &rows {
        for j in 0..JOINT_COUNT {
            let err = r.q_sim[j] - r.q_plan[j];
            rms[j] += err * err;
            if err.abs() > max[j] {
                max[j] = err.abs();
                at[j] = r.t_s;
            }
            fb2[j] += r.tau_feedback[j].powi(2);
            tau2[j] += r.tau_plan[j].powi(2);
        }
    }
    let share = |fb: f64, tau: f64| {
        if tau > 0.0 {
            (fb / tau).sqrt()
        } else if fb > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    };
    let feedback_share = std::array::from_fn(|j| share(fb2[j], tau2[j]));
    let feedback_share_total = share(fb2.iter().sum(), tau2.iter().sum());
    let final_root = rows.last().map_or([0.0; 3], |r| r.root);
    TrackingResult {
        rms_error_rad: rms.map(|s| (s / n).sqrt()),
        max_error_rad: max,
        max_error_at_s: at,
        feedback_share,
        feedback_share_total,
        diverged_at_s: pass.diverged_at_s,
        final_root,
        other_contacts: pass.other_contacts,
        rows,
    }
}

/// `sim.csv` of the tracking run: time, simulated and planned angles, root pose, and the
/// applied, planned and feedback torques, SI units named in the header.
pub fn sim_csv(sim: &Simulation) -> String {
    let names: Vec<&str> = JointId::ALL.iter().map(|j| j.name()).collect();
    let mut head = vec!["t_s".to_string()];
    for (group, unit) in [("q_sim", "rad"), ("q_plan", "rad")] {
        head.extend(names.iter().map(|n| format!("{group}_{n}_{unit}")));
    }
    head.extend(["root_x_m", "root_z_m", "root_pitch_rad"].map(String::from));
    for group in ["tau_applied", "tau_plan", "tau_feedback"] {
        head.extend(names.iter().map(|n| format!("{group}_{n}_nm")));
    }
    let mut s = head.join(",");
    s.push('\n');
    for r in &sim.tracking.rows {
        let mut row = vec![r.t_s];
        row.extend_from_slice(&r.q_sim);
        row.extend_from_slice(&r.q_plan);
        row.extend_from_slice(&r.root);
        row.extend_from_slice(&r.tau_applied);
        row.extend_from_slice(&r.tau_plan);
        row.extend_from_slice(&r.tau_feedback);
        let cells: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// `sim.sto`: OpenSim storage of the tracking run's simulated joint angles in degrees.
pub fn sim_sto(sim: &Simulation) -> String {
    let rows = &sim.tracking.rows;
    let mut s = String::new();
    let _ = writeln!(s, "liftsim simulation");
    let _ = writeln!(s, "version=1");
    let _ = writeln!(s, "nRows={}", rows.len());
    let _ = writeln!(s, "nColumns={}", 1 + JOINT_COUNT);
    let _ = writeln!(s, "inDegrees=yes");
    let _ = writeln!(s, "endheader");
    let names: Vec<&str> = JointId::ALL.iter().map(|j| j.name()).collect();
    let _ = writeln!(s, "time\t{}", names.join("\t"));
    for r in rows {
        let q: Vec<String> = r
            .q_sim
            .iter()
            .map(|v| format!("{:.10}", v.to_degrees()))
            .collect();
        let _ = writeln!(s, "{:.10}\t{}", r.t_s, q.join("\t"));
    }
    s
}

/// Writes `sim.csv` and `sim.sto` into `dir`; returns their paths.
pub fn write_simulation(sim: &Simulation, dir: &Path) -> Result<Vec<PathBuf>> {
    write_files_atomic(dir, &[("sim.csv", sim_csv(sim)), ("sim.sto", sim_sto(sim))])
}
