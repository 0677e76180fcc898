//! The lifting problem as a nonlinear program over the motion's free parameters.
//!
//! Objective (Hsiang & Ayoub 1994, after Pedotti et al. 1978): the time integral of the sum over
//! joints of the squared muscular utilisation ratio (tau_j / S_j)^2, by the trapezoidal rule
//! over the task's frames. Constraints, each a named family evaluated at every frame: range of
//! motion; velocity, acceleration and jerk bounds; strength |tau_j| <= S_j; balance (centre of
//! pressure within heel-to-toe less a margin, or the paper's static criterion on the centre of
//! mass); container clearance from the floor, the origin and destination surfaces and their
//! front edges, and the shanks, thighs and trunk; the body clear of the tables and shelves.
//! All derivatives are exact: every quantity is computed with dual numbers seeded with the
//! motion's parameter sensitivities.

use crate::body::{BodyModel, JointId, JOINT_COUNT};
use crate::dynamics::scalar::{Dual, Real, V2};
use crate::dynamics::{chain_dynamics, dynamics, BoxPitch, Chain, HeldLoad, GRAVITY_M_S2};
use crate::error::{Error, Result};
use crate::plan::collision::{
    body_clearance_points, container_obstacles, level_box_slab_gap, obstacle_distances,
    signed_distance_to_box, signed_distance_to_slab, slab_deficit, BodyShape, BoxPose, Slab,
};
use crate::plan::limits::JointLimits;
use crate::plan::motion::{frame_times, BasisValues, MotionBasis, MAX_PARAMS_PER_JOINT};
use crate::plan::planner::ConstraintReport;
use crate::plan::sqp::{Evaluation, NonlinearProgram};
use crate::task::Container;

/// Largest number of free parameters (5 joints x 4).
pub const MAX_PARAMS: usize = JOINT_COUNT * MAX_PARAMS_PER_JOINT;

/// How far inside each joint's range the motion keeps [rad]: the SQP's feasibility tolerance
/// (1e-6 in these rows' units). An exact active-set solution sits on a bound to round-off,
/// either side of it, and MuJoCo's joint limit engages at the range itself, adding a torque the
/// plan does not have (`check`'s `dynamics.mj_inverse` then fails).
pub const RANGE_INSIDE_RAD: f64 = 1e-6;

/// Residuals per frame whose squares sum to its objective rate: the joints' utilisation
/// ratios, their discomforts and the box's jerk (x and z).
const RESIDUALS_PER_FRAME: usize = 2 * JOINT_COUNT + 2;
/// The number type of the planner's evaluations: values with derivatives by every parameter.
pub type D = Dual<MAX_PARAMS>;

/// Joint strength as the planner needs it.
pub trait StrengthFunction {
    /// Strength [N m] of `joint` at angle `theta` [rad] and velocity `omega` [rad/s] in the
    /// direction of `tau` [N m], with its partial derivatives by theta, omega and tau.
    fn strength_with_gradient(
        &self,
        joint: JointId,
        theta: f64,
        omega: f64,
        tau: f64,
    ) -> (f64, f64, f64, f64);
}

/// Which balance criterion constrains the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BalanceCriterion {
    /// Centre of pressure (from inverse dynamics) within the foot less a margin (default).
    #[default]
    CentreOfPressure,
    /// The paper's static criterion: the centre of mass over the foot less a margin.
    CentreOfMass,
}

/// Tuning of the problem, each default documented.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemSettings {
    /// Container clearance from surfaces, floor and legs [m] (default 0.02).
    pub clearance_m: f64,
    /// Share of T at the start and at the end during which the container may touch the surface
    /// it rests on (lift-off and set-down; default 0.1).
    pub contact_window_fraction: f64,
    /// Margin kept between the balance point and the heel or toe [m] (default 0.025: the
    /// check's 0.015 plus room for the realized centre of pressure's lag).
    pub balance_margin_m: f64,
    /// Balance criterion (default centre of pressure).
    pub balance: BalanceCriterion,
    /// Width of the smooth gates of the surface-height test [m] (default 0.005).
    pub gate_width_m: f64,
    /// Which terms the problem holds (default [`Phase::Full`]).
    pub phase: Phase,
    /// Weight of the discomfort rate in the objective [-]: per frame, the sum over joints of
    /// each angle's displacement from upright standing over its range of motion, squared
    /// (as [`crate::plan::posture::discomfort`]); 0 is the paper's objective alone.
    pub discomfort_weight: f64,
    /// Weight of the box's squared jerk in the objective [-]: per frame, the container
    /// centre's jerk over [`BOX_JERK_SCALE_M_S3`], squared; 0 is the paper's objective alone.
    pub box_jerk_weight: f64,
    /// Whether, in the lift-off and set-down windows, the box may come down no lower than the
    /// start or end posture holds it over its surface, less [`RESTING_CONTACT_TOLERANCE_M`]
    /// (default false: it may touch the surface anywhere in the windows). The planner holds
    /// it where a solved motion would otherwise sink back onto the surface it has left
    /// (`plan::strategy::resting`).
    pub hold_resting_height: bool,
    /// The largest L5/S1 compression [N] (single-extensor model with abdominal pressure),
    /// held at every frame as the family `back.compression`; `None` (default): not limited.
    pub back_compression_n: Option<f64>,
}

/// Scale of the back's compression rows [N].
const COMPRESSION_SCALE_N: f64 = 1000.0;

/// The planner solves in two phases from each starting guess.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Phase {
    /// Geometry first: range of motion, derivative bounds and clearances, with the integral of
    /// the squared accelerations (each over its bound) as objective. It finds a smooth path
    /// around the workstation without weighing strength or balance against collisions.
    Kinematic,
    /// The whole problem: the utilisation objective and every constraint.
    #[default]
    Full,
    /// Every constraint, and the objective without the box's jerk: the paper's effort and the
    /// discomfort. A stepping stone to [`Phase::Full`] from where the jerk's pull toward a
    /// smooth box path leads the full solve to a locally infeasible point.
    WithoutBoxJerk,
}

impl ProblemSettings {
    /// Whether the objective holds the box's jerk (a positive [`Self::box_jerk_weight`]).
    pub fn has_box_jerk(&self) -> bool {
        self.box_jerk_weight > 0.0
    }
}

impl Default for ProblemSettings {
    fn default() -> Self {
        ProblemSettings {
            clearance_m: 0.02,
            contact_window_fraction: 0.1,
            balance_margin_m: 0.025,
            balance: BalanceCriterion::CentreOfPressure,
            gate_width_m: 0.005,
            phase: Phase::Full,
            discomfort_weight: DEFAULT_DISCOMFORT_WEIGHT,
            box_jerk_weight: DEFAULT_BOX_JERK_WEIGHT,
            back_compression_n: None,
            hold_resting_height: false,
        }
    }
}

/// The default weight of the discomfort rate in the lift's objective [-]
/// ([`ProblemSettings::discomfort_weight`]). Effort alone lets the arms work early and far
/// (the shoulder extended behind the trunk, the elbow curled long before the box must rise);
/// people keep the joints near upright standing while the legs and trunk do the work. 0.1 is
/// the weight that fits the calibration lifts of `data/measured/` best (VALIDATION.md); it adds
/// a few per cent to a lift's objective.
pub const DEFAULT_DISCOMFORT_WEIGHT: f64 = 0.1;

/// The default weight of the box's squared jerk in the lift's objective [-]
/// ([`ProblemSettings::box_jerk_weight`]). People move a load their hands carry along a
/// smooth path, its jerk small (Flash & Hogan 1985, J. Neurosci. 5:1688): they carry the box
/// toward the table while they rise, where effort alone pulls it against the trunk and reaches
/// out only at the end. 0.05 fits the calibration lifts of `data/measured/` (VALIDATION.md:
/// 0.03 and 0.05 meet every target there; 0.02 and 0.1 miss the elbow's by 2 %).
pub const DEFAULT_BOX_JERK_WEIGHT: f64 = 0.05;

/// The jerk that one unit of [`ProblemSettings::box_jerk_weight`] weighs as much as a joint at
/// its full strength [m/s^3]: g per second.
pub const BOX_JERK_SCALE_M_S3: f64 = GRAVITY_M_S2;

/// What a constraint row bounds, for reports: its family name, unit and limit.
#[derive(Debug, Clone, PartialEq)]
pub struct RowInfo {
    /// Family name, e.g. `strength.knee` or `clearance.destination_surface`.
    pub family: String,
    /// Frame index.
    pub frame: usize,
    /// Time of the frame [s].
    pub t_s: f64,
    /// The bound [unit].
    pub limit: f64,
    /// Whether the bound is an upper one (value <= limit) or a lower one.
    pub upper: bool,
    /// Scale: the row's value is (value - limit) / scale for upper bounds.
    pub scale: f64,
    /// Unit of value and limit.
    pub unit: &'static str,
}

impl RowInfo {
    /// The physical value of a row from its scaled constraint value `c`.
    pub fn value(&self, c: f64) -> f64 {
        if self.upper {
            self.limit + c * self.scale
        } else {
            self.limit - c * self.scale
        }
    }
}

/// The surfaces of the task, each with the window in which the container may rest on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// `floor`, `origin_surface` or `destination_surface`.
    pub name: String,
    /// The slab (the floor: unbounded in x, top `floor_top_m`).
    pub slab: Option<Slab>,
    /// The floor's top (no slab) [m]: 0, the floor the feet stand on, or the lower ground's
    /// where the box rests below the feet (a box beside a raised force plate: the ground
    /// plane of the MJCF the check simulates, `export::scene::LowerGround`). Unused for a slab.
    pub floor_top_m: f64,
    /// Resting window: the container starts here (`Some(true)`), ends here (`Some(false)`), or neither.
    pub rests_at_start: Option<bool>,
}

/// The lifting problem. Build with [`LiftProblem::new`]; evaluate through [`NonlinearProgram`].
pub struct LiftProblem<'a> {
    model: &'a BodyModel,
    load: HeldLoad,
    container: Container,
    basis: MotionBasis,
    initial: [f64; JOINT_COUNT],
    final_: [f64; JOINT_COUNT],
    limits: [JointLimits; JOINT_COUNT],
    strength: &'a dyn StrengthFunction,
    surfaces: Vec<Surface>,
    settings: ProblemSettings,
    times: Vec<f64>,
    weights: Vec<f64>,
    /// Times between the frames [s] at which the constraints hold too, without entering the
    /// objective (see [`LiftProblem::with_check_times`]); sorted, empty by default.
    check_times: Vec<f64>,
    /// The basis and its derivatives at each frame time, then at each check time.
    basis_values: Vec<BasisValues>,
    rows: Vec<RowInfo>,
    body_points: Vec<(usize, crate::body::Planar, f64, &'static str)>,
    obstacles: Vec<BodyShape>,
    /// Clearance of the box from the heel and toe in the lift-off and in the set-down window
    /// [m]: [`RESTING_FOOT_CLEARANCE_M`], or less where the task rests the box nearer the feet
    /// (its gap at the start or end posture, less 1 mm).
    foot_clearance_m: [f64; 2],
    /// The box's gap from the surface it rests on, at the start posture and at the end posture
    /// [m] (0 where it rests on none; never below 0): in the lift-off and set-down windows the
    /// box may come down to that height less [`RESTING_CONTACT_TOLERANCE_M`], not lower.
    resting_gap_m: [f64; 2],
    /// The box's prescribed pitch at each frame (a measured motion's, see
    /// [`LiftProblem::with_held_pitch`]); empty: level at every frame, as planned.
    held_pitch: Vec<BoxPitch>,
}

/// Per-frame quantities of a motion, for plans and reports.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameValues {
    /// Time [s].
    pub t_s: f64,
    /// Angles [rad].
    pub q: [f64; JOINT_COUNT],
    /// Velocities [rad/s].
    pub qd: [f64; JOINT_COUNT],
    /// Accelerations [rad/s^2].
    pub qdd: [f64; JOINT_COUNT],
    /// Torques [N m].
    pub tau: [f64; JOINT_COUNT],
    /// Strength in the torque's direction [N m].
    pub strength: [f64; JOINT_COUNT],
    /// Whole-body centre of mass with the container [m].
    pub com: [f64; 2],
    /// Centre of pressure x [m].
    pub cop_x: f64,
    /// Container centre x, z [m] and pitch [rad].
    pub container: [f64; 3],
    /// The box's prescribed pitch [rad], rate [rad/s] and acceleration [rad/s^2] where the
    /// hands turn it (a measured motion's box, [`LiftProblem::with_held_pitch`]); `None` for a
    /// level box.
    pub held_pitch: Option<[f64; 3]>,
    /// The low back at L5/S1: extensor moment [N m], compression and shear [N] by both models.
    pub back: crate::back::BackFrame,
}

/// One frame's state: angles, velocities, accelerations and jerks [rad, rad/s, rad/s^2,
/// rad/s^3], each in [`JointId::ALL`] order.
pub type FrameState = [[f64; JOINT_COUNT]; 4];

/// A motion given frame by frame (not by the polynomial's parameters), evaluated by the
/// problem's own per-frame functions: see [`LiftProblem::evaluate_states`].
#[derive(Debug, Clone, PartialEq)]
pub struct StatesEvaluation {
    /// Per-frame values (torques from liftsim's inverse dynamics with the held container).
    pub frames: Vec<FrameValues>,
    /// Scaled constraint values, in the order of [`LiftProblem::rows`] (<= 0 satisfied) [-].
    pub constraints: Vec<f64>,
    /// The objective: trapezoidal integral of the summed squared utilisation ratios plus the
    /// weighted discomfort rate [s].
    pub objective: f64,
    /// The utilisation part of the objective per joint [s].
    pub objective_per_joint: [f64; JOINT_COUNT],
}

struct Sink<'s> {
    values: Vec<f64>,
    /// Row-major constraint Jacobian (filled only from numbers with derivatives).
    jac: Vec<f64>,
    n: usize,
    info: Option<&'s mut Vec<RowInfo>>,
}

impl Sink<'_> {
    #[allow(clippy::too_many_arguments)]
    fn push<T: Real>(
        &mut self,
        family: &dyn Fn() -> String,
        frame: usize,
        t: f64,
        value: T,
        limit: f64,
        upper: bool,
        scale: f64,
        unit: &'static str,
    ) {
        // The row is (value - limit) / scale or (limit - value) / scale, by the operations `T`
        // would do, on the value here and on the derivatives straight into the Jacobian.
        let k = 1.0 / scale;
        let v = value.value();
        self.values.push(if upper {
            (v - limit) * k
        } else {
            (limit - v) * k
        });
        let d = value.derivatives();
        if !d.is_empty() {
            self.push_jacobian_row(d, upper, k);
        }
        if let Some(info) = self.info.as_deref_mut() {
            info.push(RowInfo {
                family: family(),
                frame,
                t_s: t,
                limit,
                upper,
                scale,
                unit,
            });
        }
    }

    /// Appends the row `d * k` (`upper`) or `(0 - d) * k` of the first `n` derivatives `d`.
    /// Out of line: inlined at each of the many rows of a frame, it bloats the per-frame code
    /// of the dual numbers past the instruction cache (measured: 30 % slower).
    #[inline(never)]
    fn push_jacobian_row(&mut self, d: &[f64], upper: bool, k: f64) {
        let d = &d[..self.n];
        if upper {
            self.jac.extend(d.iter().map(|x| x * k));
        } else {
            self.jac.extend(d.iter().map(|x| (0.0 - x) * k));
        }
    }
}

/// How far the box may sink into the surface it rests on in the lift-off and set-down windows
/// [m]: contact within a millimetre counts as resting, so that a posture placing the box on the
/// surface to the solver's tolerance is not a collision.
pub const RESTING_CONTACT_TOLERANCE_M: f64 = 0.001;

/// Clearance of the container from the heel and toe in the lift-off and set-down windows [m]
/// where the task's resting box allows it: enough that the simulated box, a few millimetres off
/// its planned path, does not strike the toes as it leaves the floor.
pub const RESTING_FOOT_CLEARANCE_M: f64 = 0.01;

/// The heel and toe clearance of the box at rest in posture `q` [rad]: the smaller of
/// [`RESTING_FOOT_CLEARANCE_M`] and the box's gap from the heel and toe there less 1 mm (never
/// below 0).
fn resting_foot_clearance(
    model: &BodyModel,
    obstacles: &[BodyShape],
    load: &HeldLoad,
    container: &Container,
    q: &[f64; JOINT_COUNT],
) -> f64 {
    let (centre, pitch) = crate::dynamics::ChainState::at_rest(model, q).container_pose(load);
    let (hw, hh) = (0.5 * container.width_m, 0.5 * container.height_m);
    obstacles
        .iter()
        .filter(|s| s.segment == crate::body::seg::FOOT)
        .map(|s| {
            signed_distance_to_box(
                V2::constant(s.from.x, s.from.y),
                V2::constant(centre.x, centre.y),
                pitch,
                hw,
                hh,
            ) - s.radius_m
        })
        .map(resting_foot_clearance_for_gap)
        .fold(RESTING_FOOT_CLEARANCE_M, f64::min)
}

/// The gap [m] of the box held in posture `q` [rad] from the surface it rests on at the start
/// (`start`) or at the end: its lowest point over the floor, or its gap from a table's slab
/// while level; 0 where it rests on no surface or is pressed into it. A predicted posture
/// holds the box up to a centimetre above its surface (`posture::GRIP_TOLERANCE_M`): after
/// leaving it the box may not sink back below that height and strike it, as a plan did in a
/// 1,000-task study (8 mm back down 55 ms after lift-off; in MuJoCo the box met the floor
/// with 263 N and the heel lifted).
fn resting_gap(
    model: &BodyModel,
    load: &HeldLoad,
    container: &Container,
    surfaces: &[Surface],
    start: bool,
    q: &[f64; JOINT_COUNT],
) -> f64 {
    let Some(surface) = surfaces.iter().find(|s| s.rests_at_start == Some(start)) else {
        return 0.0;
    };
    let (centre, pitch) = crate::dynamics::ChainState::at_rest(model, q).container_pose(load);
    let (hw, hh) = (0.5 * container.width_m, 0.5 * container.height_m);
    let gap = match &surface.slab {
        None => BoxPose::new(V2::constant(centre.x, centre.y), pitch, hw, hh)
            .outline()
            .iter()
            .map(|p| p.z - surface.floor_top_m)
            .fold(f64::INFINITY, f64::min),
        Some(slab) if load.keep_level && load.held_pitch.angle_rad == 0.0 => {
            level_box_slab_gap(V2::constant(centre.x, centre.y), hw, hh, slab)
        }
        Some(_) => 0.0,
    };
    gap.max(0.0)
}

/// The heel or toe clearance a resting box keeps when its gap from them is `gap_m` [m]:
/// [`RESTING_FOOT_CLEARANCE_M`], or the gap less 1 mm where that is smaller (never below 0).
pub fn resting_foot_clearance_for_gap(gap_m: f64) -> f64 {
    RESTING_FOOT_CLEARANCE_M.min(gap_m - 0.001).max(0.0)
}

/// Scale of clearance rows [m].
const LENGTH_SCALE_M: f64 = 0.01;

impl<'a> LiftProblem<'a> {
    /// The problem of moving from `initial` to `final_` [rad] in `duration_s` over `frames`
    /// frames, with the container held as `load` and the task's `surfaces`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &'a BodyModel,
        load: HeldLoad,
        container: Container,
        basis: MotionBasis,
        frames: usize,
        initial: [f64; JOINT_COUNT],
        final_: [f64; JOINT_COUNT],
        limits: [JointLimits; JOINT_COUNT],
        strength: &'a dyn StrengthFunction,
        surfaces: Vec<Surface>,
        settings: ProblemSettings,
    ) -> LiftProblem<'a> {
        let resting_gap_m = [
            resting_gap(model, &load, &container, &surfaces, true, &initial),
            resting_gap(model, &load, &container, &surfaces, false, &final_),
        ];
        let times = frame_times(basis.duration_s(), frames);
        let dt = basis.duration_s() / (frames - 1) as f64;
        let weights = (0..frames)
            .map(|k| {
                if k == 0 || k + 1 == frames {
                    0.5 * dt
                } else {
                    dt
                }
            })
            .collect();
        let obstacles = container_obstacles(model, container.length_m);
        let basis_values = times.iter().map(|&t| basis.basis_at(t)).collect();
        let mut p = LiftProblem {
            model,
            load,
            container,
            basis,
            initial,
            final_,
            limits,
            strength,
            surfaces,
            settings,
            times,
            weights,
            check_times: Vec::new(),
            basis_values,
            rows: Vec::new(),
            body_points: body_clearance_points(model),
            foot_clearance_m: [
                resting_foot_clearance(model, &obstacles, &load, &container, &initial),
                resting_foot_clearance(model, &obstacles, &load, &container, &final_),
            ],
            resting_gap_m,
            obstacles,
            held_pitch: Vec::new(),
        };
        p.describe_rows();
        p
    }

    /// Fills [`LiftProblem::rows`] from one evaluation.
    fn describe_rows(&mut self) {
        let mut rows = Vec::new();
        let x0 = vec![0.0; self.basis.param_count()];
        self.run::<f64>(&x0, Some(&mut rows));
        self.rows = rows;
    }

    /// The same problem with its constraints held at `times` [s] as well as at its frames: a
    /// check time adds one frame's constraint rows (after the frames' rows, in the order of
    /// `times`) and nothing to the objective. How a plan holds its limits between its frames
    /// ([`crate::plan::continuous_time`]). Times outside the lift are left out, and all of them
    /// for a problem with a measured box pitch ([`LiftProblem::with_held_pitch`]), which is
    /// known at its frames only.
    pub fn with_check_times(mut self, times: &[f64]) -> Self {
        let t_end = self.basis.duration_s();
        let mut times: Vec<f64> = times
            .iter()
            .copied()
            .filter(|t| (0.0..=t_end).contains(t) && self.held_pitch.is_empty())
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        if times == self.check_times {
            // The same rows: every search phase asks for its problem this way, most with none.
            return self;
        }
        self.basis_values.truncate(self.times.len());
        self.basis_values
            .extend(times.iter().map(|&t| self.basis.basis_at(t)));
        self.check_times = times;
        self.describe_rows();
        self
    }

    /// The check times [s] whose constraints hold besides the frames' (see
    /// [`LiftProblem::with_check_times`]).
    pub fn check_times(&self) -> &[f64] {
        &self.check_times
    }

    /// The same problem with the box held by the hands at a prescribed pitch at each frame,
    /// one per frame time: how a measured motion's box turns in the hands (`liftsim import`).
    /// The planner's own problems keep the box level. An error unless there is one pitch per
    /// frame and the load is held by the hands.
    pub fn with_held_pitch(mut self, pitch: Vec<BoxPitch>) -> Result<Self> {
        if pitch.len() != self.times.len() || !self.load.keep_level {
            return Err(Error::Invalid(format!(
                "{} box pitches given for a problem of {} frames{}",
                pitch.len(),
                self.times.len(),
                if self.load.keep_level {
                    ""
                } else {
                    " whose box is welded to the forearm"
                }
            )));
        }
        self.held_pitch = pitch;
        Ok(self)
    }

    /// The load at frame `k`: the problem's, with that frame's prescribed box pitch if any.
    fn load_at(&self, k: usize) -> HeldLoad {
        match self.held_pitch.get(k) {
            Some(p) => self.load.with_held_pitch(*p),
            None => self.load,
        }
    }

    /// Description of every constraint row, in order.
    pub fn rows(&self) -> &[RowInfo] {
        &self.rows
    }

    /// The problem's settings.
    pub fn settings(&self) -> &ProblemSettings {
        &self.settings
    }

    /// The frame times [s].
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The motion basis.
    pub fn basis(&self) -> &MotionBasis {
        &self.basis
    }

    /// Start and end postures [rad].
    pub fn postures(&self) -> ([f64; JOINT_COUNT], [f64; JOINT_COUNT]) {
        (self.initial, self.final_)
    }

    /// The objective's share of each joint at `x`: integral of (tau_j / S_j)^2 dt [s].
    pub fn objective_per_joint(&self, x: &[f64]) -> [f64; JOINT_COUNT] {
        self.utilisation_per_joint(&self.frames(x))
    }

    /// Integral of (tau_j / S_j)^2 dt [s] over `frames` (one per frame time), per joint.
    fn utilisation_per_joint(&self, frames: &[FrameValues]) -> [f64; JOINT_COUNT] {
        let mut per = [0.0; JOINT_COUNT];
        for (k, f) in frames.iter().enumerate() {
            for j in 0..JOINT_COUNT {
                per[j] += self.weights[k] * (f.tau[j] / f.strength[j]).powi(2);
            }
        }
        per
    }

    /// Angles, velocities, accelerations and jerks at frame `k`, seeded (for numbers with
    /// derivatives) with their sensitivities to the parameters.
    fn seeded<T: Real>(&self, x: &[f64], k: usize) -> [[T; JOINT_COUNT]; 4] {
        let bv = &self.basis_values[k];
        let npj = self.basis.params_per_joint();
        let states: [[f64; 4]; JOINT_COUNT] = std::array::from_fn(|j| {
            let first = self.basis.param_index(j, 0);
            bv.joint(self.initial[j], self.final_[j], &x[first..first + npj])
                .as_array()
        });
        std::array::from_fn(|n| {
            std::array::from_fn(|j| {
                let mut d = [0.0; MAX_PARAMS];
                for k in 0..npj {
                    d[self.basis.param_index(j, k)] = bv.phi[n][k];
                }
                T::with_derivatives(states[j][n], &d)
            })
        })
    }

    fn strength_of<T: Real>(&self, j: usize, q: T, qd: T, tau: T) -> T {
        let (s, ds_dq, ds_dw, ds_dtau) = self.strength.strength_with_gradient(
            JointId::ALL[j],
            q.value(),
            qd.value(),
            tau.value(),
        );
        T::chained(s, &[(ds_dq, q), (ds_dw, qd), (ds_dtau, tau)])
    }

    /// Values of every frame at `x` (no derivatives).
    pub fn frames(&self, x: &[f64]) -> Vec<FrameValues> {
        self.times
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let [q, qd, qdd, _] = self.seeded::<f64>(x, k);
                self.frame_values(k, t, q, qd, qdd)
            })
            .collect()
    }

    /// One frame's values at time `t` [s] from its angles, velocities and accelerations [rad,
    /// rad/s, rad/s^2]: the polynomial's frames and frames given one by one share it.
    fn frame_values(
        &self,
        k: usize,
        t: f64,
        q: [f64; JOINT_COUNT],
        qd: [f64; JOINT_COUNT],
        qdd: [f64; JOINT_COUNT],
    ) -> FrameValues {
        let load = self.load_at(k);
        let (dynm, chain) = dynamics(self.model, Some(&load), &q, &qd, &qdd, GRAVITY_M_S2);
        let strength: [f64; JOINT_COUNT] =
            std::array::from_fn(|j| self.strength_of(j, q[j], qd[j], dynm.tau[j]));
        let com = chain.centre_of_mass(self.model, Some(&load));
        let (c, pitch) = chain.container_pose(&load);
        let wrenches =
            crate::dynamics::body_wrenches(self.model, Some(&load), &chain, GRAVITY_M_S2);
        let l5s1 = crate::dynamics::l5s1_loads_from(self.model, &chain, &wrenches, GRAVITY_M_S2);
        let back = crate::back::frame_of(crate::back::embedded_models(), &l5s1);
        FrameValues {
            t_s: t,
            q,
            qd,
            qdd,
            tau: dynm.tau,
            strength,
            com: [com.x, com.z],
            cop_x: dynm.cop_x(),
            container: [c.x, c.z, pitch],
            held_pitch: self
                .held_pitch
                .get(k)
                .map(|p| [p.angle_rad, p.rate_rad_s, p.acceleration_rad_s2]),
            back,
        }
    }

    /// A motion given as one state per frame time ([`LiftProblem::times`]), evaluated by the
    /// same per-frame functions as the polynomial's: its frames, its scaled constraint rows
    /// (in the order of [`LiftProblem::rows`]) and its objective. For motions that come from
    /// elsewhere (`liftsim import`). An error when `states` does not hold one state per frame.
    pub fn evaluate_states(&self, states: &[FrameState]) -> Result<StatesEvaluation> {
        if states.len() != self.times.len() {
            return Err(Error::Invalid(format!(
                "{} states given for a problem of {} frames",
                states.len(),
                self.times.len()
            )));
        }
        let mut sink = Sink {
            values: Vec::with_capacity(self.rows.len()),
            jac: Vec::new(),
            n: 0,
            info: None,
        };
        let mut objective = 0.0;
        let mut residual_jacobian = Vec::new();
        let mut frames = Vec::with_capacity(states.len());
        for (k, state) in states.iter().enumerate() {
            self.accumulate_frame(&mut sink, k, *state, &mut objective, &mut residual_jacobian);
            let [q, qd, qdd, _] = *state;
            frames.push(self.frame_values(k, self.times[k], q, qd, qdd));
        }
        Ok(StatesEvaluation {
            objective_per_joint: self.utilisation_per_joint(&frames),
            frames,
            constraints: sink.values,
            objective,
        })
    }

    /// Each constraint family's worst value over the frames, from the scaled constraint values
    /// `values` (in the order of [`LiftProblem::rows`]); a family is satisfied when every one of
    /// its rows is at most `tolerance` (scaled) [-].
    pub fn constraint_report(&self, values: &[f64], tolerance: f64) -> Vec<ConstraintReport> {
        let mut constraints: Vec<ConstraintReport> = Vec::new();
        // Each family's worst row is the one nearest (or furthest past) its own limit, in the
        // rows' scaled margins: a family's rows may have different limits (the destination's
        // clearance while the box is carried, and its resting contact at the set-down), and
        // the extreme value over them would pair one row's value with another's limit.
        let mut nearest: Vec<f64> = Vec::new();
        for (row, &c) in self.rows.iter().zip(values) {
            match constraints.iter().position(|r| r.name == row.family) {
                Some(i) => {
                    let r = &mut constraints[i];
                    if c > nearest[i] {
                        nearest[i] = c;
                        r.worst = row.value(c);
                        r.at_t_s = row.t_s;
                        r.limit = row.limit;
                    }
                    r.satisfied &= c <= tolerance;
                }
                None => constraints.push(ConstraintReport {
                    name: row.family.clone(),
                    worst: row.value(c),
                    limit: row.limit,
                    unit: row.unit,
                    upper: row.upper,
                    at_t_s: row.t_s,
                    satisfied: c <= tolerance,
                }),
            }
            if nearest.len() < constraints.len() {
                nearest.push(c);
            }
        }
        constraints
    }

    /// Evaluates at `x` in the number type `T`: with derivatives for [`D`], values only for
    /// `f64` (a line search needs no more, at a twentieth of the cost).
    fn run<T: Real>(&self, x: &[f64], info: Option<&mut Vec<RowInfo>>) -> Evaluation {
        let n = self.basis.param_count();
        // Sized once: the Jacobians are the bulk of an evaluation's output.
        let width = if T::constant(0.0).derivatives().is_empty() {
            0
        } else {
            n
        };
        let mut sink = Sink {
            values: Vec::with_capacity(self.rows.len()),
            jac: Vec::with_capacity(self.rows.len() * width),
            n,
            info,
        };
        let mut objective = T::constant(0.0);
        let mut residual_jacobian =
            Vec::with_capacity(self.times.len() * RESIDUALS_PER_FRAME * width);
        for k in 0..self.times.len() {
            let state = self.seeded::<T>(x, k);
            self.accumulate_frame(&mut sink, k, state, &mut objective, &mut residual_jacobian);
        }
        let frames = self.times.len();
        for (i, &t) in self.check_times.iter().enumerate() {
            let state = self.seeded::<T>(x, frames + i);
            self.frame_terms(&mut sink, frames + i, t, state);
        }
        let d = objective.derivatives();
        Evaluation {
            objective: objective.value(),
            constraints: sink.values,
            objective_gradient: if d.is_empty() {
                Vec::new()
            } else {
                d[..n].to_vec()
            },
            jacobian: sink.jac,
            residual_jacobian,
        }
    }

    /// Frame `k` at `state`: pushes its constraint rows into `sink`, adds its trapezoid-weighted
    /// squared residuals to `objective` and their derivatives (for numbers that carry them) to
    /// `residual_jacobian`. The one per-frame step of every evaluation.
    fn accumulate_frame<T: Real>(
        &self,
        sink: &mut Sink,
        k: usize,
        state: [[T; JOINT_COUNT]; 4],
        objective: &mut T,
        residual_jacobian: &mut Vec<f64>,
    ) {
        let residuals = self.frame_terms(sink, k, self.times[k], state);
        let root_w = self.weights[k].sqrt();
        for r in residuals {
            let r = r.scale(root_w);
            *objective += r * r;
            let d = r.derivatives();
            if !d.is_empty() {
                residual_jacobian.extend_from_slice(&d[..sink.n]);
            }
        }
    }

    /// The objective's rate `sum_j (tau_j / S_j)^2` [-] and the scaled values of frame `k`'s
    /// constraint rows (in the order of [`LiftProblem::rows`] for that frame) at an arbitrary
    /// state: angles, velocities, accelerations and jerks [rad, /s, /s^2, /s^3] at time `t` [s].
    /// For solvers that search over states rather than parameters.
    pub fn state_terms(&self, k: usize, t: f64, state: [[f64; JOINT_COUNT]; 4]) -> (f64, Vec<f64>) {
        let mut sink = Sink {
            values: Vec::new(),
            jac: Vec::new(),
            n: 0,
            info: None,
        };
        let residuals = self.frame_terms(&mut sink, k, t, state);
        (residuals.iter().map(|r| r * r).sum(), sink.values)
    }

    /// Index of frame `k`'s first row in [`LiftProblem::rows`] and the number of rows a frame
    /// has (check times, [`LiftProblem::with_check_times`], count as frames after the last).
    pub fn frame_rows(&self, k: usize) -> (usize, usize) {
        let per = self.rows.len() / (self.times.len() + self.check_times.len());
        (k * per, per)
    }

    /// Pushes frame `k`'s constraint rows into `sink` and returns the residuals whose squares
    /// sum to its objective rate: each joint's utilisation ratio tau_j / S_j (or, in the
    /// kinematic phase, its acceleration over the bound), each joint's weighted discomfort and
    /// the box's weighted jerk.
    fn frame_terms<T: Real>(
        &self,
        sink: &mut Sink,
        k: usize,
        t: f64,
        state: [[T; JOINT_COUNT]; 4],
    ) -> [T; RESIDUALS_PER_FRAME] {
        let [q, qd, qdd, qddd] = state;
        let load = self.load_at(k);
        let mut residuals = [T::constant(0.0); RESIDUALS_PER_FRAME];
        let st = &self.settings;
        let foot = &self.model.foot;
        let (hw, hh) = (0.5 * self.container.width_m, 0.5 * self.container.height_m);
        let t_end = self.basis.duration_s();
        let window = st.contact_window_fraction * t_end;
        for j in 0..JOINT_COUNT {
            let l = &self.limits[j];
            let name = JointId::ALL[j].name();
            sink.push(
                &|| format!("range_of_motion.{name}.max"),
                k,
                t,
                q[j],
                l.max_rad - RANGE_INSIDE_RAD,
                true,
                1.0,
                "rad",
            );
            sink.push(
                &|| format!("range_of_motion.{name}.min"),
                k,
                t,
                q[j],
                l.min_rad + RANGE_INSIDE_RAD,
                false,
                1.0,
                "rad",
            );
            for (fam, v, b, unit) in [
                ("velocity", qd[j], l.velocity_rad_s, "rad/s"),
                ("acceleration", qdd[j], l.acceleration_rad_s2, "rad/s^2"),
                ("jerk", qddd[j], l.jerk_rad_s3, "rad/s^3"),
            ] {
                sink.push(&|| format!("{fam}.{name}.max"), k, t, v, b, true, b, unit);
                sink.push(&|| format!("{fam}.{name}.min"), k, t, v, -b, false, b, unit);
            }
        }
        let chain = Chain::new(self.model, &q, &qd, &qdd);
        let dynm = chain_dynamics(self.model, Some(&load), &chain, GRAVITY_M_S2);
        if st.phase == Phase::Kinematic {
            for j in 0..JOINT_COUNT {
                residuals[j] = qdd[j].scale(1.0 / self.limits[j].acceleration_rad_s2);
            }
        } else {
            if st.has_box_jerk() && st.phase == Phase::Full {
                let jerk = chain.container_jerk(self.model, &load, &qddd);
                let k = st.box_jerk_weight.sqrt() / BOX_JERK_SCALE_M_S3;
                residuals[2 * JOINT_COUNT] = jerk.x.scale(k);
                residuals[2 * JOINT_COUNT + 1] = jerk.z.scale(k);
            }
            for j in 0..JOINT_COUNT {
                let name = JointId::ALL[j].name();
                let s = self.strength_of(j, q[j], qd[j], dynm.tau[j]);
                let r = dynm.tau[j] / s;
                residuals[j] = r;
                let l = &self.limits[j];
                residuals[JOINT_COUNT + j] =
                    q[j].scale(st.discomfort_weight.sqrt() / (l.max_rad - l.min_rad));
                sink.push(
                    &|| format!("strength.{name}.flexion"),
                    k,
                    t,
                    r,
                    1.0,
                    true,
                    1.0,
                    "tau/S",
                );
                sink.push(
                    &|| format!("strength.{name}.extension"),
                    k,
                    t,
                    r,
                    -1.0,
                    false,
                    1.0,
                    "tau/S",
                );
            }
            if let Some(limit) = st.back_compression_n {
                // The same loads as the torques', from the chain's bodies.
                let w =
                    crate::dynamics::body_wrenches(self.model, Some(&load), &chain, GRAVITY_M_S2);
                let l5s1 = crate::dynamics::l5s1_loads_from(self.model, &chain, &w, GRAVITY_M_S2);
                let disc = crate::back::embedded_models().single_extensor_iap(&l5s1);
                sink.push(
                    &|| "back.compression".to_string(),
                    k,
                    t,
                    disc.compression,
                    limit,
                    true,
                    COMPRESSION_SCALE_N,
                    "N",
                );
            }
            let foot_len = foot.toe_x_m - foot.heel_x_m;
            let (balance_x, family) = match st.balance {
                BalanceCriterion::CentreOfPressure => (dynm.cop_x(), "balance.centre_of_pressure"),
                BalanceCriterion::CentreOfMass => (
                    chain.centre_of_mass(self.model, Some(&load)).x,
                    "balance.centre_of_mass",
                ),
            };
            sink.push(
                &|| format!("{family}.toe"),
                k,
                t,
                balance_x,
                foot.toe_x_m - st.balance_margin_m,
                true,
                foot_len,
                "m",
            );
            sink.push(
                &|| format!("{family}.heel"),
                k,
                t,
                balance_x,
                foot.heel_x_m + st.balance_margin_m,
                false,
                foot_len,
                "m",
            );
        }

        let (centre, pitch) = chain.container_pose(&load);
        let pose = BoxPose::new(centre, pitch, hw, hh);
        let outline = pose.outline();
        for surface in &self.surfaces {
            let resting = match surface.rests_at_start {
                Some(true) => t <= window,
                Some(false) => t >= t_end - window,
                None => false,
            };
            let clearance = if resting && st.hold_resting_height {
                self.resting_gap_m[usize::from(t > 0.5 * t_end)] - RESTING_CONTACT_TOLERANCE_M
            } else if resting {
                -RESTING_CONTACT_TOLERANCE_M
            } else {
                st.clearance_m
            };
            let sname = surface.name.as_str();
            match &surface.slab {
                None => {
                    for p in &outline {
                        sink.push(
                            &|| format!("clearance.{sname}"),
                            k,
                            t,
                            p.z - T::constant(surface.floor_top_m),
                            clearance,
                            false,
                            LENGTH_SCALE_M,
                            "m",
                        );
                    }
                }
                Some(slab) if load.keep_level && load.held_pitch.angle_rad == 0.0 => {
                    let gap = level_box_slab_gap(centre, hw, hh, slab);
                    sink.push(
                        &|| format!("clearance.{sname}"),
                        k,
                        t,
                        gap,
                        clearance,
                        false,
                        LENGTH_SCALE_M,
                        "m",
                    );
                }
                Some(slab) => {
                    for p in &outline {
                        let deficit = slab_deficit(*p, slab, clearance, st.gate_width_m);
                        sink.push(
                            &|| format!("clearance.{sname}"),
                            k,
                            t,
                            -deficit,
                            0.0,
                            false,
                            LENGTH_SCALE_M,
                            "m",
                        );
                    }
                    for (x, z) in slab.front_corners() {
                        let d = pose.signed_distance(V2::constant(x, z));
                        sink.push(
                            &|| format!("clearance.{sname}.front_edge"),
                            k,
                            t,
                            d,
                            clearance,
                            false,
                            LENGTH_SCALE_M,
                            "m",
                        );
                    }
                }
            }
        }
        // The body clear of the tables and shelves (it may pass under them).
        for surface in &self.surfaces {
            let Some(slab) = &surface.slab else { continue };
            let sname = surface.name.as_str();
            for (segment, local, radius, label) in &self.body_points {
                let d = signed_distance_to_slab(chain.point(*segment, *local), slab);
                sink.push(
                    &|| format!("clearance.body.{label}.{sname}"),
                    k,
                    t,
                    d,
                    radius + st.clearance_m,
                    false,
                    LENGTH_SCALE_M,
                    "m",
                );
            }
        }
        // The container clear of the body's collision shapes (those of the MJCF). In the
        // lift-off and set-down windows, where the task itself may put the box near the body,
        // half the clearance, and from the heel and toe [`RESTING_FOOT_CLEARANCE_M`] or the
        // smaller gap the task gives where the box rests (see `foot_clearance_m`).
        let near_rest = t <= window || t >= t_end - window;
        for shape in &self.obstacles {
            let a = chain.point(shape.segment, shape.from);
            let b = chain.point(shape.segment, shape.to);
            let clearance = match (near_rest, shape.segment == crate::body::seg::FOOT) {
                (false, _) => st.clearance_m,
                (true, false) => 0.5 * st.clearance_m,
                (true, true) if t <= window => self.foot_clearance_m[0],
                (true, true) => self.foot_clearance_m[1],
            };
            let need = shape.radius_m + clearance;
            let name = shape.name;
            obstacle_distances(shape, a, b, &pose, &outline, |d| {
                sink.push(
                    &|| format!("clearance.{name}"),
                    k,
                    t,
                    d,
                    need,
                    false,
                    LENGTH_SCALE_M,
                    "m",
                )
            });
        }
        residuals
    }
}

impl NonlinearProgram for LiftProblem<'_> {
    fn variable_count(&self) -> usize {
        self.basis.param_count()
    }

    fn constraint_count(&self) -> usize {
        self.rows.len()
    }

    fn evaluate(&self, x: &[f64], with_gradients: bool) -> Evaluation {
        if with_gradients {
            self.run::<D>(x, None)
        } else {
            self.run::<f64>(x, None)
        }
    }

    fn constraint_name(&self, i: usize) -> String {
        let r = &self.rows[i];
        format!("{} at t = {:.3} s", r.family, r.t_s)
    }
}
