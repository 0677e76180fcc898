//! Prediction of the static start and end postures when a task does not give them: the hands at
//! the container's grip while it rests on its surface, feet flat with the centre of mass over
//! them, within range of motion, the container clear of the body, the least static effort (sum
//! of squared torque-to-strength ratios) plus discomfort (each angle's displacement from upright
//! standing over its range, squared), honouring the lift style's postural index. Also the fit
//! of a given posture to the task: the nearest posture that holds the box at rest. Solved by
//! the SQP.

use crate::body::{seg, BodyModel, JointId, JOINT_COUNT};
use crate::dynamics::scalar::V2;
use crate::dynamics::scalar::{Dual, Real};
use crate::dynamics::{dynamics, ChainState, HeldLoad, GRAVITY_M_S2};
use crate::error::Result;
use crate::plan::collision::{
    body_clearance_points, container_obstacles, obstacle_distances, signed_distance_to_box,
    signed_distance_to_slab, BoxPose, Slab,
};
use crate::plan::limits::JointLimits;
use crate::plan::problem::resting_foot_clearance_for_gap;
use crate::plan::problem::StrengthFunction;
use crate::plan::sqp::{solve_sqp, Evaluation, NonlinearProgram, SqpSettings, SqpStatus};
use crate::task::{Container, Style};

type P = Dual<JOINT_COUNT>;

/// Tolerance on the hands reaching the grip point [m]: horizontally within this either way;
/// vertically from the resting height up to twice this (never below it).
pub const GRIP_TOLERANCE_M: f64 = 0.005;
/// Clearance kept between the body and tables or shelves in predicted postures [m]: a little
/// more than the planner's 2 cm, so the motion does not start or end against its bound.
pub const BODY_CLEARANCE_M: f64 = 0.03;
/// Clearance kept between the container and the body's collision shapes in predicted
/// postures [m]: the planner's 2 cm, which the lift-off and set-down windows halve, so the
/// motion does not start or end against its bound.
pub const CONTAINER_CLEARANCE_M: f64 = 0.02;
/// Tolerance on the forearm angle matching the start posture's at the end [rad] (1 degree),
/// so that the container, level at lift-off, is level again when set down.
pub const FOREARM_MATCH_TOLERANCE_RAD: f64 = 0.0175;
/// Margin inside the range of motion kept by predicted postures [rad] (2 degrees).
pub const ROM_MARGIN_RAD: f64 = 0.035;
/// What a predicted posture prefers: how people stand ([`PosturePreference::Comfort`], the
/// default) or, where that cannot make the lift, the least effort alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosturePreference {
    /// Weight of [`discomfort`] beside the effort [-].
    pub discomfort_weight: f64,
    /// Least distance of the centre of mass from the heel and the toe tip [m].
    pub balance_margin_m: f64,
    /// Whether a free-style posture with the box low keeps the semi-squat that people lifting
    /// freely take ([`semi_squat_bound`]).
    pub semi_squat: bool,
}

impl PosturePreference {
    /// How people choose: effort plus discomfort ([`DISCOMFORT_WEIGHT`]), the centre of mass
    /// [`BALANCE_MARGIN_M`] inside the foot.
    pub const COMFORT: PosturePreference = PosturePreference {
        discomfort_weight: DISCOMFORT_WEIGHT,
        balance_margin_m: BALANCE_MARGIN_M,
        semi_squat: true,
    };
    /// The least effort, ties broken toward upright standing, the centre of mass
    /// [`EFFORT_BALANCE_MARGIN_M`] inside the foot: the fallback for a lift that the
    /// comfortable postures cannot make (a far reach, a short duration), where a person
    /// crouches to keep the load over the feet.
    pub const EFFORT: PosturePreference = PosturePreference {
        discomfort_weight: 1e-3,
        balance_margin_m: EFFORT_BALANCE_MARGIN_M,
        semi_squat: false,
    };
    /// This preference without the free style's semi-squat: where no semi-squat posture
    /// reaches the box, and for the via postures of starting guesses (they shape a path, not
    /// how the person stands).
    pub fn without_semi_squat(self) -> PosturePreference {
        PosturePreference {
            semi_squat: false,
            ..self
        }
    }
}

/// Least distance of a static posture's centre of mass from the heel and the toe tip [m]: the
/// toes, about a fifth of the foot's length (some 5 cm), carry little of the weight in quiet
/// standing, so a person holding still keeps the centre of mass over the sole behind the
/// metatarsal heads. It also leaves the lift room to start and stop: a given posture at the
/// very edge of the support tips the foot when the reach decelerates in simulation.
pub const BALANCE_MARGIN_M: f64 = 0.05;
/// The balance margin of [`PosturePreference::EFFORT`] [m]: a little more than the planner's
/// 2 cm on the centre of pressure.
pub const EFFORT_BALANCE_MARGIN_M: f64 = 0.03;
/// Squat: the least postural index ([`postural_index`]): the knee bends at least twice as far
/// as the trunk leans. Burgess-Limerick & Abernethy (1997) run the index from 0 (stoop) to 1
/// (full squat); liftsim splits it in thirds. People told to squat lift off at 0.65-0.76
/// (median 0.70) in the measured lifts of `data/measured/`.
pub const SQUAT_MIN_POSTURAL_INDEX: f64 = 2.0 / 3.0;
/// Stoop: the largest postural index, the lower third (the knees nearly straight, the trunk
/// bent).
pub const STOOP_MAX_POSTURAL_INDEX: f64 = 1.0 / 3.0;
/// Free style with the box on the floor: the least postural index of a predicted posture, the
/// middle of the semi-squat third. Left to choose, people lifting from the floor neither stoop
/// nor squat fully but semi-squat, the knees and the trunk both bent (Burgess-Limerick &
/// Abernethy 1997, "Qualitatively different modes of manual lifting", Int J Ind Ergon
/// 19:413-417; Burgess-Limerick, Abernethy, Neal & Kippers 1995, "Self-selected manual
/// lifting technique: functional consequences of the interjoint coordination", Human Factors
/// 37:395-411). Effort and discomfort alone predict a stoop there.
pub const FREE_FLOOR_MIN_POSTURAL_INDEX: f64 = 0.5;

/// The least postural index of a free-style posture for a box whose bottom rests
/// `box_bottom_height_m` [m] above the floor: [`FREE_FLOOR_MIN_POSTURAL_INDEX`] on the floor,
/// falling linearly to none with the bottom at the standing knee's height, above which people
/// reach the box without bending the knees. Linear in the height, so that the predicted
/// posture moves continuously with the task.
pub fn semi_squat_bound(model: &BodyModel, box_bottom_height_m: f64) -> f64 {
    let knee = ChainState::at_rest(model, &[0.0; JOINT_COUNT]).joint_m[JointId::Knee.index()].y;
    FREE_FLOOR_MIN_POSTURAL_INDEX * (1.0 - box_bottom_height_m / knee).clamp(0.0, 1.0)
}

/// Weight of the discomfort term, per joint, of each angle's displacement from upright
/// standing as a fraction of its range of motion, squared [-] (see [`discomfort`]).
pub const DISCOMFORT_WEIGHT: f64 = 4.0;

/// The postural index of Burgess-Limerick & Abernethy (1997), "Toward a quantitative
/// definition of manual lifting postures", Human Factors 39:141-148: knee flexion over the
/// sum of ankle, hip and lumbar flexion, all from upright standing. In liftsim's angles
/// (the hip lumps hip and lumbar flexion) it is `knee / (ankle + hip)`, which is also
/// `knee / (knee + trunk lean)`: 0 for straight knees, 1 for an upright trunk.
pub fn postural_index(q: &[f64; JOINT_COUNT]) -> f64 {
    let (a, k, h) = (
        q[JointId::Ankle.index()],
        q[JointId::Knee.index()],
        q[JointId::Hip.index()],
    );
    k / (a + h)
}

/// The discomfort of a posture, after Marler et al.'s joint-displacement measure (Abdel-Malek &
/// Arora 2013, Human Motion Simulation, eq. 3.13): the sum over joints of each angle's
/// displacement from upright standing as a fraction of the joint's range of motion, squared.
/// People do not crouch where they can stand: effort alone (the torque-to-strength ratios)
/// is nearly flat across postures that reach the same point, and picks a crouch.
pub fn discomfort(q: &[f64; JOINT_COUNT], limits: &[JointLimits; JOINT_COUNT]) -> f64 {
    (0..JOINT_COUNT)
        .map(|j| (q[j] / (limits[j].max_rad - limits[j].min_rad)).powi(2))
        .sum()
}

/// What the posture must achieve.
#[derive(Clone)]
pub struct PostureGoal<'a> {
    /// The body.
    pub model: &'a BodyModel,
    /// The container as held (its pitch in the hand matters only through the forearm angle).
    pub load: HeldLoad,
    /// Container size.
    pub container: Container,
    /// Where the container's centre rests `(x, z)` [m].
    pub container_centre_m: (f64, f64),
    /// Joint limits.
    pub limits: [JointLimits; JOINT_COUNT],
    /// Strength curves.
    pub strength: &'a dyn StrengthFunction,
    /// Style.
    pub style: Style,
    /// A forearm absolute angle to match [rad] (the end posture matches the start's).
    pub forearm_angle_rad: Option<f64>,
    /// Tables and shelves the body must keep clear of (it may be under them).
    pub slabs: Vec<Slab>,
    /// A given posture to stay nearest to [rad]: the objective is then the squared distance
    /// from it, and only the grip and the range of motion bind (see [`fit_given_posture`]).
    pub anchor: Option<[f64; JOINT_COUNT]>,
    /// What the prediction prefers (objective and balance margin).
    pub preference: PosturePreference,
    /// Hold the box within every joint's isometric strength (|tau| / S <= 1 with the static
    /// torques). The lift ends at rest (zero velocity and acceleration at T), so its end
    /// posture must: one that cannot makes the lift infeasible whatever the path, and saying
    /// so here costs milliseconds instead of a failed lift solve.
    pub within_strength: bool,
}

struct Names(Vec<String>);

impl PostureGoal<'_> {
    /// The box's bottom above the floor where it rests [m] and the free style's least postural
    /// index there [-] ([`semi_squat_bound`]).
    pub fn semi_squat(&self) -> (f64, f64) {
        let bottom = self.container_centre_m.1 - 0.5 * self.container.height_m;
        (bottom, semi_squat_bound(self.model, bottom))
    }

    fn eval(&self, x: &[f64], names: Option<&mut Names>) -> Evaluation {
        let q: [P; JOINT_COUNT] = std::array::from_fn(|j| P::variable(x[j], j));
        let zero = [P::constant(0.0); JOINT_COUNT];
        let (d, chain) = dynamics(self.model, Some(&self.load), &q, &zero, &zero, GRAVITY_M_S2);
        let mut obj = P::constant(0.0);
        let mut residuals: Vec<P> = Vec::with_capacity(2 * JOINT_COUNT);
        let mut utilisation = [P::constant(0.0); JOINT_COUNT];
        for j in 0..JOINT_COUNT {
            let tau = d.tau[j];
            let (s, ds_dq, _, ds_dtau) =
                self.strength
                    .strength_with_gradient(JointId::ALL[j], q[j].v, 0.0, tau.v);
            let mut sd = P::constant(s);
            for i in 0..JOINT_COUNT {
                sd.d[i] = ds_dtau * tau.d[i] + if i == j { ds_dq } else { 0.0 };
            }
            let r = tau / sd;
            utilisation[j] = r;
            if let Some(a) = self.anchor {
                let r = (q[j] - P::constant(a[j])).scale(1.0 / ANCHOR_SCALE_RAD);
                obj += r * r;
                residuals.push(r);
                continue;
            }
            let l = &self.limits[j];
            let w = self.preference.discomfort_weight / (l.max_rad - l.min_rad).powi(2);
            let neutral = q[j].scale(w.sqrt());
            obj += r * r + neutral * neutral;
            residuals.extend([r, neutral]);
        }
        let mut c: Vec<P> = Vec::new();
        let mut n: Vec<String> = Vec::new();
        let mut push = |v: P, name: &str| {
            c.push(v);
            n.push(name.to_string());
        };
        if self.within_strength {
            for (j, &ratio) in utilisation.iter().enumerate() {
                let name = format!("strength.{}", JointId::ALL[j].name());
                push(ratio - P::constant(1.0), &name);
                push(-ratio - P::constant(1.0), &name);
            }
        }
        let grip = chain.point(seg::FOREARM, self.model.grip_in_forearm_m);
        // The hands reach the box's grip while it rests with its centre at the target.
        let (gx, gz) = self.container.grip_from_centre_m();
        let (tx, tz) = (
            self.container_centre_m.0 + gx,
            self.container_centre_m.1 + gz,
        );
        let tol = P::constant(GRIP_TOLERANCE_M);
        push((grip.x - P::constant(tx) - tol).scale(10.0), "grip.x.max");
        push((P::constant(tx) - grip.x - tol).scale(10.0), "grip.x.min");
        // Never below the resting height, so the box does not sink into its surface.
        push(
            (grip.z - P::constant(tz) - tol.scale(2.0)).scale(10.0),
            "grip.z.max",
        );
        // A fitted posture is moved into the middle of the band, so that a posture which
        // missed the box does not end with it pressed onto its surface.
        let floor_z = if self.anchor.is_some() {
            tz + GRIP_TOLERANCE_M
        } else {
            tz
        };
        push((P::constant(floor_z) - grip.z).scale(10.0), "grip.z.min");
        for j in 0..JOINT_COUNT {
            let l = &self.limits[j];
            push(
                q[j] - P::constant(l.max_rad - ROM_MARGIN_RAD),
                &format!("range_of_motion.{}.max", JointId::ALL[j].name()),
            );
            push(
                P::constant(l.min_rad + ROM_MARGIN_RAD) - q[j],
                &format!("range_of_motion.{}.min", JointId::ALL[j].name()),
            );
        }
        let f = &self.model.foot;
        let com = chain.centre_of_mass(self.model, Some(&self.load)).x;
        let margin = self.preference.balance_margin_m;
        push(
            (com - P::constant(f.toe_x_m - margin)).scale(10.0),
            "balance.centre_of_mass.toe",
        );
        push(
            (P::constant(f.heel_x_m + margin) - com).scale(10.0),
            "balance.centre_of_mass.heel",
        );
        // The container, level, held at its grip; clear of the body's collision shapes.
        let centre = chain.container_pose(&self.load).0;
        let (hw, hh) = (0.5 * self.container.width_m, 0.5 * self.container.height_m);
        let pose = BoxPose::new(centre, P::constant(0.0), hw, hh);
        let outline = pose.outline();
        // The heel and toe do not move with the posture: the box keeps the planner's resting
        // clearance from them (1 cm, or the task's own gap at the resting place less 1 mm),
        // so that the grip's tolerance does not set the box nearer the toes than the task does.
        let (rest_x, rest_z) = self.container_centre_m;
        for shape in container_obstacles(self.model, self.container.length_m) {
            let a = chain.point(shape.segment, shape.from);
            let b = chain.point(shape.segment, shape.to);
            let clearance = if shape.segment == seg::FOOT {
                let gap = signed_distance_to_box(
                    V2::constant(shape.from.x, shape.from.y),
                    V2::constant(rest_x, rest_z),
                    0.0,
                    hw,
                    hh,
                ) - shape.radius_m;
                resting_foot_clearance_for_gap(gap)
            } else {
                CONTAINER_CLEARANCE_M
            };
            let need = P::constant(shape.radius_m + clearance);
            let label = format!("clearance.{}", shape.name);
            obstacle_distances(&shape, a, b, &pose, &outline, |d| {
                push((need - d).scale(10.0), &label)
            });
        }
        for slab in &self.slabs {
            for (segment, local, radius, label) in body_clearance_points(self.model) {
                let d = signed_distance_to_slab(chain.point(segment, local), slab);
                push(
                    (P::constant(radius + BODY_CLEARANCE_M) - d).scale(10.0),
                    &format!("clearance.body.{label}"),
                );
            }
        }
        if let Some(phi) = self.forearm_angle_rad {
            let a = chain.angle[seg::FOREARM];
            push(
                a - P::constant(phi + FOREARM_MATCH_TOLERANCE_RAD),
                "forearm_angle.max",
            );
            push(
                P::constant(phi - FOREARM_MATCH_TOLERANCE_RAD) - a,
                "forearm_angle.min",
            );
        }
        // The postural index as a linear inequality: knee >= PI (ankle + hip) for a squat.
        let (ankle, knee, hip) = (
            q[JointId::Ankle.index()],
            q[JointId::Knee.index()],
            q[JointId::Hip.index()],
        );
        match if self.anchor.is_some() {
            Style::Free
        } else {
            self.style
        } {
            Style::Squat => push(
                (ankle + hip).scale(SQUAT_MIN_POSTURAL_INDEX) - knee,
                "style.squat.postural_index",
            ),
            Style::Stoop => push(
                knee - (ankle + hip).scale(STOOP_MAX_POSTURAL_INDEX),
                "style.stoop.postural_index",
            ),
            Style::Free if self.preference.semi_squat => {
                let (_, bound) = self.semi_squat();
                if bound > 0.0 {
                    push(
                        (ankle + hip).scale(bound) - knee,
                        "style.free.postural_index",
                    );
                }
            }
            Style::Free => {}
        }
        if let Some(names) = names {
            names.0 = n;
        }
        evaluation(&obj, &c, &residuals)
    }
}

fn evaluation(obj: &P, c: &[P], residuals: &[P]) -> Evaluation {
    Evaluation {
        objective: obj.v,
        constraints: c.iter().map(|v| v.v).collect(),
        objective_gradient: obj.d.to_vec(),
        jacobian: c.iter().flat_map(|v| v.d).collect(),
        residual_jacobian: residuals.iter().flat_map(|v| v.d).collect(),
    }
}

/// Scale of the angle differences in [`fit_given_posture`]'s objective [rad] (about 6 deg).
const ANCHOR_SCALE_RAD: f64 = 0.1;

/// How a given posture was fitted to the task (see [`fit_given_posture`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FittedPosture {
    /// The posture used [rad].
    pub q: [f64; JOINT_COUNT],
    /// What the given posture broke, in words (empty when it was used unchanged).
    pub broken: Vec<String>,
    /// The largest change of a joint angle [rad] and its joint (zero when nothing changed).
    pub largest_change: (f64, JointId),
    /// Solver outcome.
    pub status: SqpStatus,
}

/// A given posture that does not hold the box where it rests, balanced and clear of the body
/// and the workstation (measured angles are good to a few degrees, on segments whose
/// proportions are not the subject's), is moved to the nearest posture, in the least squares
/// of its angles, that does, within the range of motion: the constraints of a predicted
/// posture, without its style. A posture that meets them is returned unchanged.
pub fn fit_given_posture(goal: &PostureGoal, given: &[f64; JOINT_COUNT]) -> Result<FittedPosture> {
    let anchored = PostureGoal {
        anchor: Some(*given),
        ..goal.clone()
    };
    let mut names = Names(Vec::new());
    let at_given = anchored.eval(given, Some(&mut names));
    let mut broken: Vec<String> = Vec::new();
    for (v, name) in at_given.constraints.iter().zip(&names.0) {
        // The fit aims the grip GRIP_TOLERANCE_M above the resting height (the middle of the
        // band); a given posture within the band itself holds the box.
        let slack = if name == "grip.z.min" {
            10.0 * GRIP_TOLERANCE_M
        } else {
            0.0
        };
        if *v > slack + 1e-9 {
            let family = name.split('.').take(2).collect::<Vec<_>>().join(".");
            if !broken.contains(&family) {
                broken.push(family);
            }
        }
    }
    if broken.is_empty() {
        return Ok(FittedPosture {
            q: *given,
            broken,
            largest_change: (0.0, JointId::Ankle),
            status: SqpStatus::Solved,
        });
    }
    let settings = SqpSettings {
        max_iterations: 150,
        max_step: 0.3,
        ..SqpSettings::default()
    };
    let r = solve_sqp(&anchored, given, &settings)?;
    let q: [f64; JOINT_COUNT] = std::array::from_fn(|j| r.x[j]);
    let (j, d) = (0..JOINT_COUNT)
        .map(|j| (j, (q[j] - given[j]).abs()))
        .fold((0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
    Ok(FittedPosture {
        q,
        broken,
        largest_change: (d, JointId::ALL[j]),
        status: r.status,
    })
}

impl NonlinearProgram for PostureGoal<'_> {
    fn variable_count(&self) -> usize {
        JOINT_COUNT
    }
    fn constraint_count(&self) -> usize {
        let mut names = Names(Vec::new());
        self.eval(&[0.0; JOINT_COUNT], Some(&mut names));
        names.0.len()
    }
    fn evaluate(&self, x: &[f64], _with_gradients: bool) -> Evaluation {
        self.eval(x, None)
    }
    fn constraint_name(&self, i: usize) -> String {
        let mut names = Names(Vec::new());
        self.eval(&[0.0; JOINT_COUNT], Some(&mut names));
        format!("posture: {}", names.0.get(i).cloned().unwrap_or_default())
    }
}

/// The predicted posture [rad] and how the solve ended.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictedPosture {
    /// Joint angles [rad].
    pub q: [f64; JOINT_COUNT],
    /// Solver outcome.
    pub status: SqpStatus,
    /// Its objective: the static effort (sum of squared torque-to-strength ratios) plus the
    /// weighted discomfort [-].
    pub effort: f64,
}

/// Starting guesses [rad]: a squat, a stoop and a half-squat, each with the arms forward. The
/// best solved start wins, so the result does not hinge on one guess.
const GUESSES: [[f64; JOINT_COUNT]; 3] = [
    [0.35, 1.6, 1.4, 0.6, 0.3],
    [0.1, 0.2, 1.5, 0.8, 0.2],
    [0.25, 0.8, 1.0, 0.6, 0.6],
];

/// Whether `a` is a better prediction than `b` for `goal`: solved beats unsolved, then the
/// smaller effort, or between unsolved ones the smaller violation.
fn better(
    goal: &PostureGoal,
    a: &PredictedPosture,
    a_violation: f64,
    b: &PredictedPosture,
) -> bool {
    match (a.status == SqpStatus::Solved, b.status == SqpStatus::Solved) {
        (true, false) => true,
        (true, true) => a.effort < b.effort,
        (false, false) => {
            a_violation
                < goal
                    .eval(&b.q, None)
                    .constraints
                    .iter()
                    .copied()
                    .fold(f64::NEG_INFINITY, f64::max)
        }
        (false, true) => false,
    }
}

/// Optimality tolerance [-] (as [`SqpSettings::optimality_tolerance`]) of every predicted
/// posture, the end postures and the via postures of the starting guesses alike. Via postures
/// were once solved to 1e-3 only (they shape a guess, not the plan). Stopped that early, a via
/// posture sits where the solver's path from its guess ended, some thousandths of a degree from
/// the optimum, and that path depends on the strength anywhere it passes: the knee extensors'
/// deep-flexion strength past 90 degrees (`data/strength/kamon1981_knee_extension_by_angle.csv`)
/// changes no optimum of the default task (every joint stays below 90 degrees there), but its
/// squat guess starts at 92 degrees, so the via postures moved by about 0.002 degrees, and from
/// the guess through them the default lift's upright plan no longer solved (it fell back to
/// the least-effort postures). Solved to the optimum, the guesses depend on the task alone.
const POSTURE_OPTIMALITY: f64 = 1e-6;

fn solve_from(goal: &PostureGoal, start: &[f64; JOINT_COUNT]) -> Result<(PredictedPosture, f64)> {
    let settings = SqpSettings {
        max_iterations: 150,
        max_step: 0.3,
        optimality_tolerance: POSTURE_OPTIMALITY,
        ..SqpSettings::default()
    };
    let r = solve_sqp(goal, start, &settings)?;
    let violation = r.max_constraint();
    Ok((
        PredictedPosture {
            q: std::array::from_fn(|j| r.x[j]),
            status: r.status,
            effort: r.objective,
        },
        violation,
    ))
}

/// Predicts a posture for `goal`: the best of the solves from each of [`GUESSES`].
pub fn predict_posture(goal: &PostureGoal) -> Result<PredictedPosture> {
    let mut best: Option<PredictedPosture> = None;
    for g in GUESSES {
        let (cand, violation) = solve_from(goal, &g)?;
        if best
            .as_ref()
            .is_none_or(|b| better(goal, &cand, violation, b))
        {
            best = Some(cand);
        }
    }
    Ok(best.expect("at least one guess"))
}

/// A posture for a starting guess to pass through: the first of [`GUESSES`] whose solve
/// succeeds; else, as [`predict_posture`], the best of them. A guess needs a feasible posture
/// near the least effort, not the best of three local optima; but it is solved to the same
/// tolerance as an end posture ([`POSTURE_OPTIMALITY`]), so that it is that optimum and not
/// wherever the solver's path from the guess happened to stop.
pub fn predict_via_posture(goal: &PostureGoal) -> Result<PredictedPosture> {
    let mut best: Option<PredictedPosture> = None;
    for g in GUESSES {
        let (cand, violation) = solve_from(goal, &g)?;
        if cand.status == SqpStatus::Solved {
            return Ok(cand);
        }
        if best
            .as_ref()
            .is_none_or(|b| better(goal, &cand, violation, b))
        {
            best = Some(cand);
        }
    }
    Ok(best.expect("at least one guess"))
}

/// Why no posture was found, in words and physical units, from the solver's outcome (the
/// constraint it violated most at the end, as [`PostureGoal`] scales it: lengths x 10 [m],
/// angles as they are [rad]).
pub fn describe_failure(status: &SqpStatus) -> String {
    let SqpStatus::Infeasible {
        constraint,
        violation,
    } = status
    else {
        return match status {
            SqpStatus::MaxIterations => "the posture search did not settle".into(),
            SqpStatus::NumericalError(m) => format!("the posture search failed numerically ({m})"),
            _ => "the posture search did not succeed".into(),
        };
    };
    let name = constraint.trim_start_matches("posture: ");
    let metres = violation / 10.0;
    let degrees = violation.to_degrees();
    let parts: Vec<&str> = name.split('.').collect();
    match parts.as_slice() {
        ["grip", "x", "min"] => format!(
            "the hands fall {metres:.3} m short of the box's grip, the body balanced over the \
             feet: bring the box nearer"
        ),
        ["grip", "x", "max"] => format!(
            "the hands cannot come back {metres:.3} m to the box's grip without the box \
             meeting the body: move the box farther out"
        ),
        ["grip", "z", "max"] => format!(
            "the hands stay {metres:.3} m above the box's grip: raise the box or hold it \
             lower down"
        ),
        ["grip", "z", "min"] => format!(
            "the hands stay {metres:.3} m below the box's grip: lower the box or bring it nearer"
        ),
        ["balance", _, side] => format!(
            "the centre of mass would be {metres:.3} m past the {side} less the balance margin: \
             bring the box nearer or lighten it"
        ),
        ["range_of_motion", joint, bound] => format!(
            "the {joint} would pass its {} by {degrees:.1} deg: widen [limits.{joint}] if the \
             person can, or change the box's place",
            if *bound == "max" {
                "largest angle"
            } else {
                "smallest angle"
            }
        ),
        ["clearance", "body", part] => format!(
            "the {part} would come {metres:.3} m too near a table or shelf: move the surface or \
             the box"
        ),
        ["clearance", shape] => format!(
            "the box would come {metres:.3} m too near the {shape}: move the box farther out"
        ),
        ["style", "free", _] => {
            format!("the postural index would miss its bound by {degrees:.1} deg of knee flexion")
        }
        ["style", style, _] => format!(
            "no {style} posture reaches the box (the postural index misses its bound by \
             {degrees:.1} deg of knee flexion): use style = \"free\" or raise the box"
        ),
        ["strength", joint] => format!(
            "no posture holds the box there at rest within the {joint}'s strength (it would \
             need at least {:.0} % of it): lighten the load or bring the place nearer",
            100.0 * (1.0 + violation)
        ),
        ["forearm_angle", bound] => format!(
            "the forearm cannot come within {degrees:.1} deg of the via point's {} angle: \
             give the lift more room around the table's edge",
            if *bound == "max" {
                "largest"
            } else {
                "smallest"
            }
        ),
        _ => format!("no posture meets {name}"),
    }
}
