//! Planning a task end to end: the body, the postures (given or predicted), the problem, the
//! solver, and the resulting [`Plan`].

use std::time::Instant;

use crate::body::strength_curve::StrengthModel;
use crate::body::{BodyModel, JointId, JOINT_COUNT};
use crate::dynamics::HeldLoad;
use crate::error::{Error, Result};
use crate::plan::between_frames::{check_between_frames, checked_frames, BetweenFrames};
use crate::plan::collision::Slab;
use crate::plan::continuous_time::solve_in_continuous_time;
use crate::plan::diagnosis::{diagnose_solve, Cause, Diagnosis};
use crate::plan::dp::{solve_dp, DpResult, DpSettings};
use crate::plan::initial_guess::{motion_through, via_paths};
use crate::plan::limits::joint_limits;
use crate::plan::motion::Motion;
use crate::plan::motion::{MotionBasis, MONOMIAL_COUNT};
use crate::plan::posture::{
    describe_failure, fit_given_posture, predict_posture, predict_via_posture, PostureGoal,
    PosturePreference,
};
use crate::plan::problem::{
    FrameValues, LiftProblem, Phase, ProblemSettings, StrengthFunction, Surface,
};
use crate::plan::sqp::{SqpSettings, SqpStatus};
use crate::plan::two_phase::COARSE_FRAMES;
use crate::task::{Station, Task};

impl StrengthFunction for StrengthModel {
    fn strength_with_gradient(
        &self,
        joint: JointId,
        theta: f64,
        omega: f64,
        tau: f64,
    ) -> (f64, f64, f64, f64) {
        StrengthModel::strength_with_gradient(self, joint, theta, omega, tau)
    }
}

/// Joint angles [rad], in [`JointId::ALL`] order.
type Angles = [f64; JOINT_COUNT];

/// A starting guess: the motion's parameters [rad] and the via postures it passes, each with
/// its time [s].
type Guess = (Vec<f64>, Vec<(Angles, f64)>);

/// Which solver plans the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolverKind {
    /// Sequential quadratic programming (default).
    #[default]
    Sqp,
    /// Dynamic programming over candidate postures (Lee 1988; see [`crate::plan::dp`]).
    Dp,
}

impl SolverKind {
    /// Name as written in plans and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Sqp => "sqp",
            SolverKind::Dp => "dp",
        }
    }

    /// Parses a solver name.
    pub fn parse(s: &str) -> Result<SolverKind> {
        match s {
            "sqp" => Ok(SolverKind::Sqp),
            "dp" => Ok(SolverKind::Dp),
            other => Err(Error::out_of_range("--solver", other, "use sqp or dp")),
        }
    }
}

/// Options of a planning run, each default documented.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanOptions {
    /// Solver (default sqp).
    pub solver: SolverKind,
    /// SQP tuning.
    pub sqp: SqpSettings,
    /// DP tuning (used with [`SolverKind::Dp`]).
    pub dp: DpSettings,
    /// Constraint tuning.
    pub problem: ProblemSettings,
    /// Also require zero jerk at T (three free parameters per joint; default false).
    pub jerk_free_end: bool,
    /// Angle-only strength, as in the paper (default false: angle and velocity).
    pub static_strength: bool,
    /// Constant strength: each joint's strength is its peak (see
    /// [`StrengthModel::constant`]); default false. Overrides `static_strength`.
    pub constant_strength: bool,
}

impl PlanOptions {
    /// The strength model's name as plan.json records it: `constant`, `static` (angle only)
    /// or `angle_velocity`.
    pub fn strength_name(&self) -> &'static str {
        if self.constant_strength {
            "constant"
        } else if self.static_strength {
            "static"
        } else {
            "angle_velocity"
        }
    }
}

/// One constraint family's worst value over the motion.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintReport {
    /// Family name, e.g. `strength.knee.extension`.
    pub name: String,
    /// Worst (closest to or furthest past the limit) value [unit].
    pub worst: f64,
    /// The limit [unit].
    pub limit: f64,
    /// Unit of worst and limit.
    pub unit: &'static str,
    /// Upper (`value <= limit`) or lower bound.
    pub upper: bool,
    /// When the worst value occurs [s].
    pub at_t_s: f64,
    /// Whether the limit holds within the solver's tolerance.
    pub satisfied: bool,
}

/// A planned lift.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The task, with predicted postures filled in.
    pub task: Task,
    /// Solver name.
    pub solver: String,
    /// Strength model: `angle_velocity`, `static` or `constant` ([`PlanOptions::strength_name`]).
    pub strength_model: String,
    /// `solved`, `infeasible`, `max_iterations` or `numerical_error`.
    pub status: String,
    /// For a failed plan: what failed (the binding constraint, for `infeasible`).
    pub status_detail: Option<String>,
    /// Objective: integral of the summed squared utilisation ratios plus the weighted
    /// discomfort rate and the weighted squared box jerk [s].
    pub objective: f64,
    /// The objective's share of each joint [s].
    pub objective_per_joint: [f64; JOINT_COUNT],
    /// Solver iterations.
    pub iterations: usize,
    /// Wall time of posture prediction and solve [s].
    pub solve_time_s: f64,
    /// For each joint the 9 coefficients a_0..a_8 of theta(s) = sum a_i s^i, s = t/T [rad].
    pub coefficients: [[f64; MONOMIAL_COUNT]; JOINT_COUNT],
    /// Per-frame values.
    pub frames: Vec<FrameValues>,
    /// Each constraint family with its worst value.
    pub constraints: Vec<ConstraintReport>,
    /// The motion's free parameters [rad] (see [`crate::plan::motion`]); empty for a plan that
    /// failed before its solve.
    pub parameters: Vec<f64>,
    /// The starting guess the returned SQP solve began from, as [`Plan::coefficients`] [rad]:
    /// other solvers can start from the same point. NaN for the DP solver, whose start is a
    /// table of postures, and for a plan that failed before its solve.
    pub start_coefficients: [[f64; MONOMIAL_COUNT]; JOINT_COUNT],
    /// What the planner changed in the task's given postures, in words (empty when nothing).
    pub posture_notes: Vec<String>,
    /// Weight of the discomfort rate in the objective [-] (0: the paper's objective alone).
    pub discomfort_weight: f64,
    /// Weight of the box's squared jerk in the objective [-] (0: the paper's objective alone;
    /// see [`crate::plan::problem::ProblemSettings::box_jerk_weight`]).
    pub box_jerk_weight: f64,
    /// Why the lift did not plan, for a plan that did not solve (see
    /// [`crate::plan::diagnosis`]); `None` for a solved plan.
    pub diagnosis: Option<Diagnosis>,
    /// The limits a solved plan passes between its frames (see
    /// [`crate::plan::between_frames`]); `None` when not checked (a plan that did not solve, of
    /// more than [`crate::plan::between_frames::MAX_CHECKED_FRAMES`] frames, or imported).
    pub between_frames: Option<BetweenFrames>,
}

impl Plan {
    /// Whether the plan solved with every constraint satisfied.
    pub fn is_solved(&self) -> bool {
        self.status == "solved"
    }
}

/// The task's surfaces (the floor, and the origin's and destination's tables or shelves),
/// each with its resting window, as the planner's problem and `liftsim import` evaluate them.
pub(crate) fn surfaces(task: &Task) -> Vec<Surface> {
    let c = &task.container;
    let slab = |st: &Station| Slab {
        x_front_m: st.front_edge_x_m(c),
        x_back_m: st.front_edge_x_m(c) + st.surface_depth_m,
        top_m: st.surface_height_m,
        bottom_m: st.surface_height_m - crate::export::scene::SURFACE_THICKNESS_M,
    };
    let mut out = vec![Surface {
        name: "floor".into(),
        slab: None,
        floor_top_m: crate::export::scene::LowerGround::of_task(task).map_or(0.0, |g| g.top_m),
        rests_at_start: if task.origin.is_floor() {
            Some(true)
        } else if task.destination.is_floor() {
            Some(false)
        } else {
            None
        },
    }];
    if task.origin.has_surface() {
        out.push(Surface {
            name: "origin_surface".into(),
            slab: Some(slab(&task.origin)),
            floor_top_m: 0.0,
            rests_at_start: Some(true),
        });
    }
    if task.destination.has_surface() {
        out.push(Surface {
            name: "destination_surface".into(),
            slab: Some(slab(&task.destination)),
            floor_top_m: 0.0,
            rests_at_start: Some(false),
        });
    }
    out
}

fn degrees_map(q: &[f64; JOINT_COUNT]) -> std::collections::BTreeMap<String, f64> {
    JointId::ALL
        .iter()
        .map(|j| (j.name().to_string(), q[j.index()].to_degrees()))
        .collect()
}

fn given(map: &Option<std::collections::BTreeMap<String, f64>>) -> Option<[f64; JOINT_COUNT]> {
    let m = map.as_ref()?;
    Some(std::array::from_fn(|j| {
        m[JointId::ALL[j].name()].to_radians()
    }))
}

fn failed_plan(task: Task, options: &PlanOptions, diagnosis: Diagnosis, started: Instant) -> Plan {
    Plan {
        task,
        solver: options.solver.name().into(),
        strength_model: options.strength_name().into(),
        status: "infeasible".into(),
        status_detail: Some(diagnosis.summary.clone()),
        objective: f64::NAN,
        objective_per_joint: [f64::NAN; JOINT_COUNT],
        iterations: 0,
        solve_time_s: started.elapsed().as_secs_f64(),
        coefficients: [[f64::NAN; MONOMIAL_COUNT]; JOINT_COUNT],
        frames: Vec::new(),
        constraints: Vec::new(),
        parameters: Vec::new(),
        start_coefficients: [[f64::NAN; MONOMIAL_COUNT]; JOINT_COUNT],
        posture_notes: Vec::new(),
        discomfort_weight: options.problem.discomfort_weight,
        box_jerk_weight: options.problem.box_jerk_weight,
        diagnosis: Some(diagnosis),
        between_frames: None,
    }
}

/// The cause of a posture constraint family that no posture meets: the grip, the style and
/// the forearm's match are the posture's own; the others are limits the lift shares.
fn posture_cause(family: &str) -> Cause {
    match Cause::of_family(family) {
        Cause::Convergence | Cause::Speed => Cause::Posture,
        c => c,
    }
}

/// What a given posture broke, in words, from its posture constraint families.
fn describe_broken(families: &[String], balance_margin_m: f64) -> String {
    let balance = format!(
        "puts the centre of mass outside the feet (with a {:.0} cm margin)",
        100.0 * balance_margin_m
    );
    let words: Vec<&str> = families
        .iter()
        .map(|f| match f.split('.').next().unwrap_or("") {
            "grip" => "does not hold the box's grip where the box rests",
            "balance" => balance.as_str(),
            "clearance" => "brings the box or the body too near each other or the workstation",
            "range_of_motion" => "is at or past a joint's range of motion (2 degree margin)",
            "strength" => "cannot hold the box at rest within the joints' strength",
            _ => "breaks a posture constraint",
        })
        .collect();
    let mut unique: Vec<&str> = Vec::new();
    for w in words {
        if !unique.contains(&w) {
            unique.push(w);
        }
    }
    unique.join(" and ")
}

/// Plans `task`. Bad input is an `Err`; an impossible task is a plan whose status says so.
pub fn plan_task(task: &Task, options: &PlanOptions) -> Result<Plan> {
    plan_task_with_dp(task, options, &mut None)
}

/// [`plan_task`], also handing back the DP solver's full result (with its linked table) when
/// the solver is [`SolverKind::Dp`].
pub(crate) fn plan_task_with_dp(
    task: &Task,
    options: &PlanOptions,
    dp_out: &mut Option<DpResult>,
) -> Result<Plan> {
    let started = Instant::now();
    task.validate()?;
    let model = crate::plan::limits::task_model(task)?;
    if let Some(refusal) = crate::plan::workstation::workstation_problem(&model, task) {
        if refusal.contradiction {
            return Err(Error::Invalid(refusal.words));
        }
        let mut diagnosis = Diagnosis::from_words(Cause::Workstation, refusal.words);
        diagnosis.change = refusal.change;
        return Ok(failed_plan(task.clone(), options, diagnosis, started));
    }
    let plan = plan_with_postures(task, &model, options, dp_out, true, started)?;
    if plan.is_solved() || options.solver != SolverKind::Sqp || task.frames <= COARSE_FRAMES {
        return Ok(plan);
    }
    // Coarse to fine found no plan with either postures: search at the task's own frames, as
    // for a coarse task, so that no outcome is lost (slow for many frames, but only for a lift
    // that fails otherwise; failing both preferences first keeps the slow search from a lift
    // whose upright plan holds only between its coarse frames).
    let mut plan = plan_with_postures(task, &model, options, dp_out, false, started)?;
    plan.solve_time_s = started.elapsed().as_secs_f64();
    Ok(plan)
}

/// Which end posture a plan's failure implicates: the start posture for a limit broken in the
/// first half of the lift, the end posture for one in the second half, and for a posture that
/// could not be found, the one named; the end posture where nothing says (its balance over a
/// far table is what upright postures most often cannot hold).
fn implicated_posture(plan: &Plan) -> EndOfLift {
    let Some(d) = &plan.diagnosis else {
        return EndOfLift::End;
    };
    if let Some(limit) = d.limits.first() {
        return if limit.at_t_s < 0.5 * plan.task.duration_s {
            EndOfLift::Start
        } else {
            EndOfLift::End
        };
    }
    if d.posture == Some("start") {
        EndOfLift::Start
    } else {
        EndOfLift::End
    }
}

/// The start or the end of a lift.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EndOfLift {
    Start,
    End,
}

impl EndOfLift {
    fn other(self) -> EndOfLift {
        match self {
            EndOfLift::Start => EndOfLift::End,
            EndOfLift::End => EndOfLift::Start,
        }
    }
    fn name(self) -> &'static str {
        match self {
            EndOfLift::Start => "start",
            EndOfLift::End => "end",
        }
    }
}

/// What each end posture of a lift prefers.
#[derive(Debug, Clone, Copy, PartialEq)]
struct EndPreferences {
    start: PosturePreference,
    end: PosturePreference,
}

impl EndPreferences {
    const COMFORT: EndPreferences = EndPreferences {
        start: PosturePreference::COMFORT,
        end: PosturePreference::COMFORT,
    };
    const EFFORT: EndPreferences = EndPreferences {
        start: PosturePreference::EFFORT,
        end: PosturePreference::EFFORT,
    };
    /// The upright postures with one of them the least effort's.
    fn effort_at(which: EndOfLift) -> EndPreferences {
        match which {
            EndOfLift::Start => EndPreferences {
                start: PosturePreference::EFFORT,
                end: PosturePreference::COMFORT,
            },
            EndOfLift::End => EndPreferences {
                start: PosturePreference::COMFORT,
                end: PosturePreference::EFFORT,
            },
        }
    }
    /// The via postures of the starting guesses lie on the way to the destination: they
    /// prefer what the end posture prefers.
    fn via(self) -> PosturePreference {
        self.end
    }
}

/// Plans a validated task and its model with the preferred postures; if they cannot make the
/// lift, with the least-effort posture in place of the one that the failure implicates (the
/// other kept, so that a far table does not turn the start into a crouch); and only if that
/// fails too, with both least-effort postures. `coarse_to_fine` as for
/// [`plan_with_preference`].
fn plan_with_postures(
    task: &Task,
    model: &BodyModel,
    options: &PlanOptions,
    dp_out: &mut Option<DpResult>,
    coarse_to_fine: bool,
    started: Instant,
) -> Result<Plan> {
    let preferred = plan_with_preference(
        task,
        model,
        options,
        dp_out,
        EndPreferences::COMFORT,
        coarse_to_fine,
    )?;
    let given = task.posture.as_ref();
    let predicts = given.is_none_or(|p| p.initial_deg.is_none() || p.final_deg.is_none());
    // A given posture that the upright preference moved (its balance margin is the wider one)
    // may stand unmoved within the least-effort margin.
    let moved_given = !preferred.posture_notes.is_empty();
    if preferred.is_solved() || !(predicts || moved_given) {
        return Ok(preferred);
    }
    let why = preferred
        .status_detail
        .clone()
        .unwrap_or_else(|| preferred.status.clone());
    // People stand upright where they can; where that cannot make the lift, they crouch to
    // keep the load over their feet at the end of the lift that needs it.
    let which = implicated_posture(&preferred);
    let other = which.other();
    // A limit broken mid-lift may belong to either end: the other posture is tried alone
    // too before both change.
    let attempts = [
        (EndPreferences::effort_at(which), Some(which)),
        (EndPreferences::effort_at(other), Some(other)),
        (EndPreferences::EFFORT, None),
    ];
    for (preferences, changed) in attempts {
        let mut dp_effort = None;
        let mut plan = plan_with_preference(
            task,
            model,
            options,
            &mut dp_effort,
            preferences,
            coarse_to_fine,
        )?;
        if !plan.is_solved() {
            continue;
        }
        plan.posture_notes.push(match changed {
            Some(w) => format!(
                "the upright {} posture people prefer could not make this lift ({why}); it was planned with the least-effort {} posture instead, the {} posture kept",
                w.name(),
                w.name(),
                w.other().name()
            ),
            None => format!(
                "the upright postures people prefer could not make this lift ({why}), nor with only the {} posture changed; it was planned with the least-effort postures at both ends instead",
                which.name()
            ),
        });
        plan.solve_time_s = started.elapsed().as_secs_f64();
        *dp_out = dp_effort;
        return Ok(plan);
    }
    let mut plan = preferred;
    plan.solve_time_s = started.elapsed().as_secs_f64();
    Ok(plan)
}

/// [`plan_task_with_dp`] with the given posture preference, for a validated task and its
/// model. With `coarse_to_fine`, the SQP solver plans a task of many frames coarse to fine
/// ([`solve_coarse_to_fine`]); otherwise at its own frames only.
fn plan_with_preference(
    task: &Task,
    model: &BodyModel,
    options: &PlanOptions,
    dp_out: &mut Option<DpResult>,
    preferences: EndPreferences,
    coarse_to_fine: bool,
) -> Result<Plan> {
    let started = Instant::now();
    let strength = StrengthModel::new(&task.subject)?
        .with_static_only(options.static_strength)
        .with_constant(options.constant_strength);
    let limits = joint_limits(model, Some(task))?;
    let basis = MotionBasis::new(task.duration_s, options.jerk_free_end)?;
    // The hands keep the box level, as people do between a floor and a table.
    let load = HeldLoad::level(model, &task.container);
    let posture = task.posture.clone().unwrap_or_default();
    let mut resolved = task.clone();
    // The plan records the grip it was made with, whatever the defaults become.
    resolved.container = task.container.with_explicit_grip();
    let goal_at = |container_centre_m: (f64, f64), style, preference| PostureGoal {
        model,
        load,
        container: task.container,
        container_centre_m,
        limits,
        strength: &strength,
        style,
        forearm_angle_rad: None,
        slabs: surfaces(task).into_iter().filter_map(|s| s.slab).collect(),
        anchor: None,
        preference,
        within_strength: false,
    };
    let mut posture_notes: Vec<String> = Vec::new();

    // Each end posture: given, or predicted with the hands at the container resting there.
    let mut end_posture = |deg: &Option<std::collections::BTreeMap<String, f64>>,
                           station: &Station,
                           style,
                           which: &str,
                           place: &str|
     -> Result<std::result::Result<[f64; JOINT_COUNT], (Cause, String)>> {
        let preference = if which == "end" {
            preferences.end
        } else {
            preferences.start
        };
        let goal = PostureGoal {
            within_strength: which == "end",
            ..goal_at(
                station.container_centre_m(&task.container),
                style,
                preference,
            )
        };
        if let Some(q) = given(deg) {
            let fit = fit_given_posture(&goal, &q)?;
            if fit.broken.is_empty() {
                return Ok(Ok(q));
            }
            let what = describe_broken(&fit.broken, preference.balance_margin_m);
            if fit.status != SqpStatus::Solved {
                return Ok(Err((
                    posture_cause(&fit.broken[0]),
                    format!(
                        "the given {which} posture {what} at the {place}, and no posture within \
                         the range of motion near it does better: give a posture whose hands \
                         reach the box's grip with the body balanced over the feet"
                    ),
                )));
            }
            let joint = fit.largest_change.1;
            posture_notes.push(format!(
                "the given {which} posture {what} at the {place}; it was moved to the nearest \
                 posture that holds the box there, balanced and clear (largest change: {joint} \
                 {:+.1} deg)",
                (fit.q[joint.index()] - q[joint.index()]).to_degrees()
            ));
            return Ok(Ok(fit.q));
        }
        let mut p = predict_posture(&goal)?;
        let semi_squat_applies = goal.style == crate::task::Style::Free
            && goal.preference.semi_squat
            && goal.semi_squat().1 > 0.0;
        if p.status != SqpStatus::Solved && semi_squat_applies {
            // The semi-squat is how people choose, not a limit of the body: where it cannot
            // reach the box, the posture is predicted without it, and the plan says so.
            let free = PostureGoal {
                preference: preference.without_semi_squat(),
                ..goal.clone()
            };
            let unstyled = predict_posture(&free)?;
            if unstyled.status == SqpStatus::Solved {
                let (bottom, bound) = goal.semi_squat();
                posture_notes.push(format!(
                    "the semi-squat {which} posture that people lifting freely take with the \
                     box's bottom {bottom:.2} m up (postural index at least {bound:.2}) cannot \
                     reach the container at the {place} ({}); the {which} posture was \
                     predicted without it",
                    describe_failure(&p.status)
                ));
                p = unstyled;
            }
        }
        Ok(if p.status == SqpStatus::Solved {
            Ok(p.q)
        } else {
            let cause = match &p.status {
                SqpStatus::Infeasible { constraint, .. } => {
                    posture_cause(constraint.trim_start_matches("posture: "))
                }
                _ => Cause::Posture,
            };
            Err((
                cause,
                format!(
                    "no {which} posture reaches the container at the {place}: {}",
                    describe_failure(&p.status)
                ),
            ))
        })
    };
    let initial = match end_posture(
        &posture.initial_deg,
        &task.origin,
        posture.style,
        "start",
        "origin",
    )? {
        Ok(q) => q,
        Err((cause, detail)) => {
            return Ok(failed_plan(
                resolved,
                options,
                Diagnosis::of_posture(cause, detail, "start"),
                started,
            ))
        }
    };
    let final_ = match end_posture(
        &posture.final_deg,
        &task.destination,
        crate::task::Style::Free,
        "end",
        "destination",
    )? {
        Ok(q) => q,
        Err((cause, detail)) => {
            return Ok(failed_plan(
                resolved,
                options,
                Diagnosis::of_posture(cause, detail, "end"),
                started,
            ))
        }
    };
    resolved.posture = Some(crate::task::Posture {
        initial_deg: Some(degrees_map(&initial)),
        final_deg: Some(degrees_map(&final_)),
        style: posture.style,
    });

    let problem_with = |frames: usize, settings: ProblemSettings| {
        LiftProblem::new(
            model,
            load,
            task.container,
            basis,
            frames,
            initial,
            final_,
            limits,
            &strength,
            surfaces(task),
            settings,
        )
    };
    // The task's back limit joins whatever settings each variant of the problem takes.
    let problem_with = |frames: usize, settings: ProblemSettings| {
        problem_with(
            frames,
            ProblemSettings {
                back_compression_n: task.back_compression_limit_n(),
                ..settings
            },
        )
    };
    let problem = problem_with(task.frames, options.problem.clone());
    // Starting guesses: motions through via postures that carry the box around the table's
    // front edge (a local method cannot find its way around it from a path that cuts through
    // it), then the plain blend of the two postures. A guess is made only when the solver
    // asks for it (the first usually solves), and each via posture is predicted once (the
    // paths share points).
    let paths = via_paths(task, options.problem.clearance_m);
    let mut memo: Vec<((f64, f64), Option<Angles>)> = Vec::new();
    let mut via_posture = |centre: (f64, f64)| {
        if let Some((_, q)) = memo.iter().find(|(c, _)| *c == centre) {
            return Ok(*q);
        }
        let p = predict_via_posture(&goal_at(
            centre,
            crate::task::Style::Free,
            preferences.via().without_semi_squat(),
        ))?;
        let q = (p.status == SqpStatus::Solved).then_some(p.q);
        memo.push((centre, q));
        Result::Ok(q)
    };
    let mut next_path = 0;
    let mut blend_made = false;
    let mut next_guess = || -> Result<Option<Guess>> {
        while next_path < paths.len() {
            let points = &paths[next_path];
            next_path += 1;
            let mut via = Vec::new();
            for v in points.iter() {
                if let Some(q) = via_posture(v.centre_m)? {
                    via.push((q, v.t_s));
                }
            }
            if !via.is_empty() {
                return Ok(Some((motion_through(&basis, &initial, &final_, &via), via)));
            }
        }
        if blend_made {
            return Ok(None);
        }
        blend_made = true;
        Ok(Some((vec![0.0; basis.param_count()], Vec::new())))
    };
    // The DP solver replaces the SQP loop: it starts from every guess.
    let dp_run = match options.solver {
        SolverKind::Sqp => None,
        SolverKind::Dp => {
            let (mut guesses, mut key_frames) = (Vec::new(), Vec::new());
            while let Some((x, via)) = next_guess()? {
                guesses.push(x);
                if !via.is_empty() {
                    key_frames.push(via);
                }
            }
            Some(solve_dp(&problem, &guesses, &key_frames, &options.dp)?)
        }
    };
    // The SQP's plan holds its limits between its frames too (the DP's stays on its grid of
    // postures, as the paper's method has it, and reports what it passes there).
    let fine = checked_frames(task.frames).map(|n| problem_with(n, options.problem.clone()));
    let (result, start, sqp_iterations, check_times) = match &dp_run {
        Some(dp) => (dp.to_sqp_result(), None, None, Vec::new()),
        None => {
            // Geometry first, then the whole problem, from each guess in turn (coarse to fine
            // for a task with many frames).
            let variant = |frames: usize, phase: Phase, times: &[f64]| {
                problem_with(
                    frames,
                    ProblemSettings {
                        phase,
                        ..options.problem.clone()
                    },
                )
                .with_check_times(times)
            };
            let full = |times: &[f64]| {
                problem_with(task.frames, options.problem.clone()).with_check_times(times)
            };
            let mut guess = || Ok(next_guess()?.map(|(x, _)| x));
            let (r, x0, total, times) = solve_in_continuous_time(
                &full,
                &variant,
                task.frames,
                fine.as_ref(),
                coarse_to_fine,
                &mut guess,
                &options.sqp,
            )?;
            (r, Some(x0), Some(total), times)
        }
    };
    let problem = if check_times.is_empty() {
        problem
    } else {
        problem.with_check_times(&check_times)
    };
    let constraints =
        problem.constraint_report(&result.constraints, options.sqp.feasibility_tolerance);
    let between_frames = fine
        .filter(|_| result.status == SqpStatus::Solved)
        .map(|fine| BetweenFrames {
            held_at_s: check_times,
            ..check_between_frames(&fine, &result.x)
        });
    let motion = Motion::new(basis, initial, final_, result.x.clone())?;
    let (status, detail, binding) = match &result.status {
        SqpStatus::Solved => ("solved", None, None),
        SqpStatus::Infeasible { constraint, .. } => {
            let family = constraint.split(" at t = ").next().unwrap_or(constraint);
            ("infeasible", None, Some(family.to_string()))
        }
        SqpStatus::MaxIterations => (
            "max_iterations",
            Some(format!("{} iterations", result.iterations)),
            None,
        ),
        SqpStatus::NumericalError(m) => ("numerical_error", Some(m.clone()), None),
    };
    let mut plan = Plan {
        task: resolved,
        solver: options.solver.name().into(),
        strength_model: options.strength_name().into(),
        status: status.into(),
        status_detail: match &dp_run {
            Some(r) => Some(match detail {
                Some(d) => format!("{d}; {}", r.summary()),
                None => r.summary(),
            }),
            None => detail,
        },
        objective: result.objective,
        objective_per_joint: problem.objective_per_joint(&result.x),
        // Every SQP iteration of every phase and guess (the DP reports its own count).
        iterations: sqp_iterations.unwrap_or(result.iterations),
        solve_time_s: started.elapsed().as_secs_f64(),
        coefficients: motion.monomial_coefficients(),
        frames: problem.frames(&result.x),
        constraints,
        parameters: result.x.clone(),
        start_coefficients: match start {
            Some(x0) => Motion::new(basis, initial, final_, x0)?.monomial_coefficients(),
            None => [[f64::NAN; MONOMIAL_COUNT]; JOINT_COUNT],
        },
        posture_notes,
        discomfort_weight: options.problem.discomfort_weight,
        box_jerk_weight: options.problem.box_jerk_weight,
        diagnosis: None,
        between_frames,
    };
    if !plan.is_solved() {
        let diagnosis = diagnose_solve(&plan, binding.as_deref());
        if let Some(family) = &binding {
            let words = match diagnosis.limits.first() {
                Some(l) if &l.constraint == family => format!(": {}", l.words),
                _ => String::new(),
            };
            let d = format!("cannot satisfy {family}{words}");
            plan.status_detail = Some(match &dp_run {
                Some(r) => format!("{d}; {}", r.summary()),
                None => d,
            });
        }
        plan.diagnosis = Some(diagnosis);
    }
    *dp_out = dp_run;
    Ok(plan)
}
