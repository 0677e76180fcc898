//! The paper's second solver: dynamic programming over candidate postures (Lee 1988, as
//! described by Hsiang & Ayoub 1994, section 5, "a cartoon animation approach").
//!
//! # The method
//!
//! 1. **Stages.** The lift `[0, T]` is divided into [`DpSettings::stages`] equally spaced
//!    stages (16 by default, `dt = T / 15`), coarser than the problem's frames. Stage 0 holds
//!    only the start posture and the last stage only the end posture; every stage in between
//!    holds [`DpSettings::candidates`] candidate postures (5 joint angles each, clipped to the
//!    range of motion).
//! 2. **Finite differences between linked candidates.** The state of interior stage `i` is
//!    taken from the candidates `a`, `b`, `c` linked at stages `i-1`, `i`, `i+1` by central
//!    differences: `qd = (c - a) / 2dt`, `qdd = (c - 2b + a) / dt^2`. Jerk needs a fourth
//!    posture: it is the third difference `(c - 3b + 3a - z) / dt^3` where `z` is the stage
//!    `i-2` candidate on the back-link of `(a, b)` (the paper's linked list; this makes the jerk,
//!    and only the jerk, depend on the best predecessor rather than on every predecessor).
//!    The ends follow the polynomial's boundary conditions: at `t = 0` the velocity is zero and
//!    the one-sided, second-order differences that use it give
//!    `qdd_0 = (4 q_1 - 3.5 q_0 - 0.5 q_2) / dt^2` and `qddd_0 = 1.5 (q_2 - 4 q_1 + 3 q_0) / dt^3`
//!    (stage 1 uses the same jerk, having no `z`); at `t = T` velocity and acceleration are
//!    zero and `qddd_T = 6 (q_T - q_{T-dt}) / dt^3` (zero with the jerk-free end).
//! 3. **Kinetics and constraints.** Each stage state goes through
//!    [`LiftProblem::state_terms`]: the objective rate `sum_j (tau_j / S_j)^2` and every scaled
//!    constraint value of a frame. A stage adds `rate x w_i` to the objective, with the
//!    trapezoidal weights `w_i = dt` (`dt / 2` at both ends), so the DP objective approximates
//!    the same integral as the SQP's, in s.
//! 4. **Infeasible links are penalised**, not excluded: a stage adds
//!    [`DpSettings::penalty`] times the sum of its scaled constraint values above
//!    [`DpSettings::tolerance`]. The DP therefore always has a best path (the least violating
//!    one while no feasible path exists), and a path is feasible when its violation is zero.
//! 5. **The linked table** (the paper's Table 1, [`DpTable`]). Because the central difference at
//!    stage `i` needs the candidates on both sides, the DP runs over *links*: a node of stage
//!    `i` is a pair (candidate `a` of stage `i-1`, candidate `b` of stage `i`), stored at index
//!    `a * n_i + b`. It records `b`'s angles, the least penalised objective of a path that reaches
//!    it (the stages `0..i-1`, whose differences the link fixes; the last stage's nodes include
//!    the last two stages), and the back-link to the node `(z, a)` of stage `i-1` that gives it.
//!    Following the back-links from the best node of the last stage reconstructs the path. Work
//!    per stage is `n^3` state evaluations; a link whose cost already reaches the best known
//!    total (the incumbent path's) is not extended, which is exact because stage costs are
//!    non-negative.
//! 6. **Iterations.** One DP over the current candidates is an iteration. Candidate 0 of every
//!    stage is always the best path so far (so the best never gets worse) and candidate 1 the
//!    posture of its fitted polynomial (below). The other candidates come, as in the paper, from
//!    one of two strategies.
//!    - **Variation of the optimum** (most iterations): candidates around the best path within
//!      a radius `r`, at three scales per iteration (`r`, `r/3`, `r/10`), of three kinds in
//!      turn, each built as a whole column (one posture per stage): (a) a smooth motion, the
//!      best path's fitted parameters each moved uniformly within `r` (so the column meets the
//!      boundary conditions); (b) independent postures, each joint moved uniformly within `r`
//!      tapered by `16 u^2 (1-u)^2`, `u = t/T`, towards the fixed ends; (c) the best path
//!      *retimed* joint by joint, joint `j` taken at `u + a_j sin(pi u) / pi` with
//!      `|a_j| <= 0.9 r / r_0` (which joint moves first is what a lift around a table edge
//!      hinges on). The radius starts at [`DpSettings::initial_radius_rad`] (`r_0`) and shrinks
//!      by [`DpSettings::radius_decay`] after every variation that does not improve the best
//!      path, down to [`DpSettings::min_radius_rad`].
//!    - **A new group of postures** (every [`DpSettings::new_group_every`]-th iteration): half
//!      the columns are motions with parameters drawn afresh in
//!      `+-` [`DpSettings::new_group_margin_rad`], half postures drawn uniformly, stage by
//!      stage, in the box spanned by the start, end and best-path angles widened by the same
//!      margin (always clipped to the range of motion).
//!
//!    The first iteration starts from the seeds it is given: the planner passes its via-point
//!    key frames (the postures it predicts for the box held in front of and above a table's
//!    edge, at their times, joined by [`key_frame_path`]) and the same starting motions it gives
//!    the SQP. Every seed is a candidate column, and the variations are drawn around the seed of
//!    least penalised DP cost. Randomness comes from a fixed-seed SplitMix64 generator
//!    ([`DpSettings::seed`]), and everything else is in a fixed order: the solver is
//!    deterministic.
//!
//! # From the path to the plan
//!
//! The best path is turned into motion parameters by a **least-squares fit** of the 8th-order
//! polynomial (which meets the boundary conditions for any parameters) to the path's interior
//! postures, joint by joint ([`fit_parameters`]): with
//! `theta(t) = blend(t) + sum_k p_k phi_k(t)` ([`MotionBasis::basis_at`]) the motion is linear
//! in its parameters, so the fit is a 4x4 (3x3 with the jerk-free end) normal-equation solve.
//! The fitted motion is evaluated on the problem's frames with [`NonlinearProgram::evaluate`],
//! so its objective and constraints are exactly comparable with the SQP's.
//!
//! **Polish.** A DP path is free at every stage, while the polynomial has four parameters per
//! joint, so the fit smooths the path and can break constraints the path met (on the
//! floor-to-table test lift the DP finds a feasible 16-stage path with an objective close to
//! the SQP's, but its fit violates clearance and balance by about one scaled unit). When the
//! fitted motion is not feasible, it is polished by at most
//! [`DpSettings::polish_iterations`] SQP iterations starting from it, and the polished motion
//! is returned if it is feasible (or less violating). [`DpResult`] reports the DP path's own
//! objective, the fitted motion's objective and worst constraint, and how many polish
//! iterations ran; the planner writes them into the plan's `status_detail`.
//!
//! # Status
//!
//! `Solved` when every constraint of the returned motion is within the tolerance;
//! `Infeasible` (naming the worst constraint of the returned motion) when the DP found a
//! feasible path but neither its fit nor the polish is feasible; `MaxIterations` when the
//! iterations ended without a feasible path (and neither the fit nor the polish is feasible).

use std::cell::Cell;

use crate::body::{JointId, JOINT_COUNT};
use crate::error::{Error, Result};
use crate::plan::motion::MotionBasis;
use crate::plan::problem::LiftProblem;
use crate::plan::sqp::{solve_sqp, NonlinearProgram, SqpResult, SqpSettings, SqpStatus};

mod fit;
mod stager;
mod table;

use fit::*;
pub use fit::{fit_parameters, key_frame_path};
use stager::*;
pub use table::{DpNode, DpResult, DpTable};

/// Five joint angles [rad], in the crate's joint order.
pub type Posture = [f64; JOINT_COUNT];

/// Tuning of the DP solver, each default documented. With the defaults the DP of the
/// floor-to-table test lift takes about 5 s (release build) and the polish about 1.5 s.
#[derive(Debug, Clone, PartialEq)]
pub struct DpSettings {
    /// Number of stages including the fixed start and end (default 16: 14 free stages, `dt = T/15`;
    /// at least 3).
    pub stages: usize,
    /// Candidate postures per free stage (default 12; at least 2). Work per iteration grows as
    /// its cube.
    pub candidates: usize,
    /// DP iterations (default 200; at least 1).
    pub iterations: usize,
    /// Radius of the first variation of the optimum [rad] (default 0.3).
    pub initial_radius_rad: f64,
    /// Factor applied to the radius after every variation that does not improve the best path
    /// (default 0.85; in (0, 1]).
    pub radius_decay: f64,
    /// Smallest radius [rad] (default 0.01).
    pub min_radius_rad: f64,
    /// Every this many iterations a new group of postures is drawn instead of varying the
    /// optimum (default 6; 0 never).
    pub new_group_every: usize,
    /// Margin [rad] by which the new group's box exceeds the start, end and best-path angles
    /// (default 0.35).
    pub new_group_margin_rad: f64,
    /// Largest scaled constraint value counted as satisfied (default 1e-6, as the SQP's).
    pub tolerance: f64,
    /// Penalty per unit of scaled constraint violation on a path [s] (default 1e3).
    pub penalty: f64,
    /// Largest number of SQP iterations of the polish, run only when the fitted motion is not
    /// feasible (default 500, the SQP's own budget; 0 never). The other SQP settings are the
    /// defaults, with the feasibility tolerance set to `tolerance`.
    pub polish_iterations: usize,
    /// Seed of the random generator (default 0x1988, the year of Lee's thesis).
    pub seed: u64,
    /// Print one line per iteration to standard error (default false).
    pub verbose: bool,
}

impl Default for DpSettings {
    fn default() -> Self {
        DpSettings {
            stages: 16,
            candidates: 12,
            iterations: 200,
            initial_radius_rad: 0.3,
            radius_decay: 0.85,
            min_radius_rad: 0.01,
            new_group_every: 6,
            new_group_margin_rad: 0.35,
            tolerance: 1e-6,
            penalty: 1e3,
            polish_iterations: 500,
            seed: 0x1988,
            verbose: false,
        }
    }
}

impl DpSettings {
    /// Checks the counts and that every real setting is finite and in range.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &str, v: String, how: &str| {
            Err(Error::out_of_range(format!("dp.{name}"), v, how))
        };
        if self.stages < 3 {
            return bad("stages", self.stages.to_string(), "use at least 3 stages");
        }
        if self.candidates < 2 {
            return bad(
                "candidates",
                self.candidates.to_string(),
                "use at least 2 candidates",
            );
        }
        if self.iterations == 0 {
            return bad("iterations", "0".into(), "at least one iteration is needed");
        }
        for (name, v) in [
            ("initial_radius_rad", self.initial_radius_rad),
            ("min_radius_rad", self.min_radius_rad),
            ("tolerance", self.tolerance),
            ("penalty", self.penalty),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v.to_string(), "it must be a finite positive number");
            }
        }
        if !(self.new_group_margin_rad.is_finite() && self.new_group_margin_rad >= 0.0) {
            return bad(
                "new_group_margin_rad",
                self.new_group_margin_rad.to_string(),
                "it must be a finite number >= 0",
            );
        }
        if !(self.radius_decay > 0.0 && self.radius_decay <= 1.0) {
            return bad(
                "radius_decay",
                self.radius_decay.to_string(),
                "use a factor in (0, 1]",
            );
        }
        Ok(())
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a Weyl sequence through a bijective 64-bit mixer.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [-1, 1).
    fn symmetric(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }
}

/// A DP path with its cost and the table that found it.
#[derive(Clone)]
struct Found {
    path: Vec<Posture>,
    cost: f64,
    objective_s: f64,
    violation: f64,
    table: DpTable,
}

/// A motion evaluated on the problem's frames.
#[derive(Clone)]
struct Fitted {
    x: Vec<f64>,
    objective: f64,
    constraints: Vec<f64>,
    max_constraint: f64,
    /// `objective + penalty x sum of the constraint excess` [s].
    penalised: f64,
}

fn max_of(c: &[f64]) -> f64 {
    c.iter().copied().fold(f64::NEG_INFINITY, |m, v| {
        if v.is_nan() {
            f64::INFINITY
        } else {
            m.max(v)
        }
    })
}

/// Plans `problem` by dynamic programming over candidate postures (see the module
/// documentation). The seeds are the first iteration's first candidates: `key_frames` are
/// paths given as postures [rad] at times [s] (e.g. the planner's via postures; interpolated by
/// [`key_frame_path`]), `motions` are parameter vectors [rad] (e.g. the planner's starting
/// guesses). With neither, the first iteration varies the minimum-degree blend (all
/// parameters zero).
pub fn solve_dp(
    problem: &LiftProblem,
    motions: &[Vec<f64>],
    key_frames: &[Vec<(Posture, f64)>],
    settings: &DpSettings,
) -> Result<DpResult> {
    settings.validate()?;
    let basis = *problem.basis();
    let (initial, final_) = problem.postures();
    let t_end = basis.duration_s();
    let s = settings.stages;
    let times = crate::plan::motion::frame_times(t_end, s);
    let frames = problem.times().len();
    let dt = t_end / (s - 1) as f64;
    let stager = Stager {
        problem,
        settings,
        frame: times
            .iter()
            .map(|&t| ((t / t_end) * (frames - 1) as f64).round() as usize)
            .map(|k| k.min(frames - 1))
            .collect(),
        weights: (0..s)
            .map(|i| if i == 0 || i + 1 == s { 0.5 * dt } else { dt })
            .collect(),
        times: times.clone(),
        dt,
        rom: range_of_motion(problem),
        jerk_free_end: basis.jerk_free_end(),
        evaluations: Cell::new(0),
    };
    let nc = settings.candidates;
    let tol = settings.tolerance;
    let mut rng = SplitMix64(settings.seed);
    let evaluations_full = Cell::new(0usize);
    let evaluate = |x: Vec<f64>| {
        evaluations_full.set(evaluations_full.get() + 1);
        let ev = problem.evaluate(&x, false);
        let excess: f64 = ev
            .constraints
            .iter()
            .map(|&c| {
                if c.is_finite() {
                    (c - tol).max(0.0)
                } else {
                    1e6
                }
            })
            .sum();
        let penalised = if ev.objective.is_finite() {
            ev.objective + settings.penalty * excess
        } else {
            f64::INFINITY
        };
        Fitted {
            max_constraint: max_of(&ev.constraints),
            x,
            objective: ev.objective,
            constraints: ev.constraints,
            penalised,
        }
    };
    let fit = |path: &[Posture]| fit_parameters(&basis, &initial, &final_, &times, path);
    let path_of = |x: &[f64]| postures_of(&basis, &initial, &final_, x, &times);

    // Seed paths: the key-frame paths, then the motions (the blend when there is neither).
    let mut seed_paths: Vec<Vec<Posture>> = key_frames
        .iter()
        .map(|k| key_frame_path(&initial, &final_, k, &times))
        .collect();
    let zero = [vec![0.0; basis.param_count()]];
    let motions = if motions.is_empty() && key_frames.is_empty() {
        &zero[..]
    } else {
        motions
    };
    seed_paths.extend(motions.iter().map(|x| path_of(x)));
    // The first iteration varies the seed path of least penalised DP cost.
    let mut first = 0;
    let mut first_cost = f64::INFINITY;
    for (k, p) in seed_paths.iter().enumerate() {
        let (o, v) = stager.path_cost(p);
        let cost = o + settings.penalty * v;
        if settings.verbose {
            eprintln!("dp seed {k}: path objective {o:.4} violation {v:.3e}");
        }
        if cost < first_cost {
            (first, first_cost) = (k, cost);
        }
    }
    let first_x = fit(&seed_paths[first]);

    // The best path by its own (DP) cost, with the parameters of its fit.
    let mut incumbent: Option<(Found, Vec<f64>)> = None;
    let mut radius = settings.initial_radius_rad;
    for it in 0..settings.iterations {
        let new_group =
            settings.new_group_every > 0 && it > 0 && it % settings.new_group_every == 0;
        // The centre of the variations: the best path and its fit; at first the best seed.
        let (centre_path, centre_x): (&[Posture], &[f64]) = match &incumbent {
            Some((b, x)) => (&b.path, x),
            None => (&seed_paths[first], &first_x),
        };
        // Fixed candidates: the best path and its fitted motion's path (at first: the seeds).
        let mut columns: Vec<Vec<Posture>> = match &incumbent {
            Some((b, x)) => vec![b.path.clone(), path_of(x)],
            None => seed_paths.clone(),
        };
        columns.truncate(nc);
        let (lo, hi) = {
            let mut lo = combine(|j| initial[j].min(final_[j]));
            let mut hi = combine(|j| initial[j].max(final_[j]));
            for q in centre_path {
                for j in 0..JOINT_COUNT {
                    lo[j] = lo[j].min(q[j]);
                    hi[j] = hi[j].max(q[j]);
                }
            }
            (
                combine(|j| lo[j] - settings.new_group_margin_rad),
                combine(|j| hi[j] + settings.new_group_margin_rad),
            )
        };
        while columns.len() < nc {
            let k = columns.len();
            // Three scales of variation within each iteration: r, r / 3 and r / 10.
            let r = radius * [1.0, 0.3, 0.1][(k / 3) % 3];
            let column: Vec<Posture> = if new_group {
                if k.is_multiple_of(2) {
                    // A new motion: parameters drawn afresh.
                    let x: Vec<f64> = (0..centre_x.len())
                        .map(|_| settings.new_group_margin_rad * rng.symmetric())
                        .collect();
                    path_of(&x)
                } else {
                    // New postures, stage by stage, anywhere in the box.
                    (0..s)
                        .map(|_| combine(|j| lo[j] + (hi[j] - lo[j]) * rng.unit()))
                        .collect()
                }
            } else {
                match k % 3 {
                    0 => {
                        // A whole motion: the centre's parameters varied, so the column is a
                        // smooth path that meets the boundary conditions.
                        let x: Vec<f64> =
                            centre_x.iter().map(|v| v + r * rng.symmetric()).collect();
                        path_of(&x)
                    }
                    1 => {
                        // Independent postures, stage by stage, tapered towards the ends.
                        (0..s)
                            .map(|i| {
                                let u = times[i] / t_end;
                                let taper = 16.0 * u * u * (1.0 - u) * (1.0 - u);
                                combine(|j| centre_path[i][j] + r * taper * rng.symmetric())
                            })
                            .collect()
                    }
                    _ => retimed(centre_path, &times, &{
                        let amp = 0.9 * (r / settings.initial_radius_rad).min(1.0);
                        combine(|_| amp * rng.symmetric())
                    }),
                }
            };
            columns.push(column);
        }
        let mut cands: Vec<Vec<Posture>> = Vec::with_capacity(s);
        cands.push(vec![initial]);
        for i in 1..s - 1 {
            cands.push(columns.iter().map(|c| stager.clip(c[i])).collect());
        }
        cands.push(vec![final_]);

        // Only links below the best path's cost are extended.
        let bound = incumbent.as_ref().map_or(f64::INFINITY, |(b, _)| b.cost);
        let table = stager.run(&cands, bound);
        let mut improved = false;
        if let Some(k) = table.best_final() {
            let n = &table.stages[s - 1][k];
            let found = Found {
                path: table
                    .path_from(k)
                    .expect("a reached node links back to the start"),
                cost: n.cost,
                objective_s: n.objective_s,
                violation: n.violation,
                table,
            };
            improved = incumbent.as_ref().is_none_or(|(b, _)| found.cost < b.cost);
            if improved {
                let x = fit(&found.path);
                incumbent = Some((found, x));
            }
        }
        if settings.verbose {
            let b = incumbent.as_ref().map(|(b, _)| b);
            eprintln!(
                "dp {it:3} {} r {radius:.3} path cost {:.4e} objective {:.4} s violation {:.3e} | evaluations {}",
                if new_group { "new " } else { "vary" },
                b.map_or(f64::NAN, |n| n.cost),
                b.map_or(f64::NAN, |n| n.objective_s),
                b.map_or(f64::NAN, |n| n.violation),
                stager.evaluations.get(),
            );
        }
        // The radius shrinks after every variation that does not improve the best path.
        if !improved && !new_group {
            radius = (radius * settings.radius_decay).max(settings.min_radius_rad);
        }
    }

    let (found, x) = incumbent.expect("the first iteration always reaches the end");
    let motion = evaluate(x);
    if settings.verbose {
        stager.report(&found.path);
        let mut fam: Vec<(String, f64)> = Vec::new();
        for (i, &c) in motion.constraints.iter().enumerate() {
            if c > tol {
                let name = &problem.rows()[i].family;
                match fam.iter_mut().find(|(n, _)| n == name) {
                    Some(e) => e.1 = e.1.max(c),
                    None => fam.push((name.clone(), c)),
                }
            }
        }
        eprintln!("  fitted motion violates {fam:?}");
    }
    let (fit_objective_s, fit_max_constraint) = (motion.objective, motion.max_constraint);
    let mut polish_iterations = 0;
    let chosen = if motion.max_constraint <= tol || settings.polish_iterations == 0 {
        motion
    } else {
        let sqp = SqpSettings {
            max_iterations: settings.polish_iterations,
            feasibility_tolerance: tol,
            ..SqpSettings::default()
        };
        let r = solve_sqp(problem, &motion.x, &sqp)?;
        polish_iterations = r.iterations;
        let polished = evaluate(r.x);
        if polished.max_constraint <= tol || polished.penalised < motion.penalised {
            polished
        } else {
            motion
        }
    };
    let status = if chosen.max_constraint <= tol {
        SqpStatus::Solved
    } else if found.violation == 0.0 {
        let worst = (0..chosen.constraints.len())
            .max_by(|&a, &b| chosen.constraints[a].total_cmp(&chosen.constraints[b]))
            .unwrap_or(0);
        SqpStatus::Infeasible {
            constraint: problem.constraint_name(worst),
            violation: chosen.constraints.get(worst).copied().unwrap_or(f64::NAN),
        }
    } else {
        SqpStatus::MaxIterations
    };
    Ok(DpResult {
        status,
        objective: chosen.objective,
        constraints: chosen.constraints,
        x: chosen.x,
        iterations: settings.iterations,
        polish_iterations,
        evaluations: stager.evaluations.get() + evaluations_full.get(),
        path_times_s: times,
        path: found.path,
        path_objective_s: found.objective_s,
        path_violation: found.violation,
        fit_objective_s,
        fit_max_constraint,
        table: found.table,
    })
}

#[cfg(test)]
mod tests;
