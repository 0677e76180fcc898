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

/// One entry of the linked table (the paper's Table 1): a link from a candidate of the
/// previous stage to candidate `candidate` of this stage.
#[derive(Debug, Clone, PartialEq)]
pub struct DpNode {
    /// Index of this node's candidate among its stage's candidates.
    pub candidate: usize,
    /// The candidate's joint angles [rad] (theta[1..5] of Table 1).
    pub angles_rad: Posture,
    /// Least penalised objective of a path reaching this link [s]: `objective_s + penalty x
    /// violation`; infinite for a link that no path reaches below the incumbent's cost.
    pub cost: f64,
    /// The objective part of `cost`: the summed stage objectives [s].
    pub objective_s: f64,
    /// The violation part of `cost`: summed scaled constraint excess [-].
    pub violation: f64,
    /// Index of the node of the previous stage that gives `cost` (the link of Table 1); `None`
    /// for stage 0 and for unreached links.
    pub back: Option<usize>,
}

/// The linked table of one DP iteration: `stages[i]` holds stage `i`'s nodes. Stage 0 has one
/// node (the start posture); a node of stage `i >= 1` links candidate `a` of stage `i-1` to
/// candidate `b` of stage `i` and sits at index `a * n_i + b`, `n_i` being stage `i`'s
/// candidate count.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DpTable {
    /// Stage times [s].
    pub times_s: Vec<f64>,
    /// Nodes per stage.
    pub stages: Vec<Vec<DpNode>>,
}

impl DpTable {
    /// Index of the least-cost node of the last stage, if any node is reached.
    pub fn best_final(&self) -> Option<usize> {
        let last = self.stages.last()?;
        let mut best: Option<usize> = None;
        for (i, n) in last.iter().enumerate() {
            if n.cost.is_finite() && best.is_none_or(|b| n.cost < last[b].cost) {
                best = Some(i);
            }
        }
        best
    }

    /// The path [rad per stage] found by following the back-links from node `node` of the last
    /// stage down to stage 0; `None` if a link is missing.
    pub fn path_from(&self, node: usize) -> Option<Vec<Posture>> {
        let mut path = vec![[0.0; JOINT_COUNT]; self.stages.len()];
        let mut idx = node;
        for i in (0..self.stages.len()).rev() {
            let n = self.stages[i].get(idx)?;
            path[i] = n.angles_rad;
            if i > 0 {
                idx = n.back?;
            }
        }
        Some(path)
    }

    /// The best path [rad per stage], reconstructed from the back-links.
    pub fn best_path(&self) -> Option<Vec<Posture>> {
        self.path_from(self.best_final()?)
    }
}

/// The outcome of a DP solve.
#[derive(Debug, Clone, PartialEq)]
pub struct DpResult {
    /// How it ended (see the module documentation).
    pub status: SqpStatus,
    /// Motion parameters [rad] of the returned motion (fitted, or fitted and polished).
    pub x: Vec<f64>,
    /// Objective of the returned motion on the problem's frames [s] (comparable with the SQP's).
    pub objective: f64,
    /// Scaled constraint values of the returned motion, in the order of
    /// [`LiftProblem::rows`].
    pub constraints: Vec<f64>,
    /// DP iterations done.
    pub iterations: usize,
    /// SQP iterations of the polish (0 when the fit was feasible and no polish ran).
    pub polish_iterations: usize,
    /// Problem evaluations: stage states plus whole-motion evaluations (without the polish).
    pub evaluations: usize,
    /// Stage times [s].
    pub path_times_s: Vec<f64>,
    /// The best DP path: one posture per stage [rad].
    pub path: Vec<Posture>,
    /// The DP path's own objective, `sum_i rate_i w_i` over the stages [s].
    pub path_objective_s: f64,
    /// The DP path's summed scaled constraint excess (0 for a feasible path) [-].
    pub path_violation: f64,
    /// Objective of the fitted motion before any polish [s].
    pub fit_objective_s: f64,
    /// Largest scaled constraint value of the fitted motion before any polish [-].
    pub fit_max_constraint: f64,
    /// The linked table of the iteration that found the best path.
    pub table: DpTable,
}

impl DpResult {
    /// Largest scaled constraint value of the returned motion (<= tolerance when solved).
    pub fn max_constraint(&self) -> f64 {
        self.constraints
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The result in the SQP's form, for the planner (no multipliers; the iterations are the
    /// DP's plus the polish's).
    pub fn to_sqp_result(&self) -> SqpResult {
        SqpResult {
            status: self.status.clone(),
            x: self.x.clone(),
            objective: self.objective,
            constraints: self.constraints.clone(),
            multipliers: Vec::new(),
            iterations: self.iterations + self.polish_iterations,
            evaluations: self.evaluations,
        }
    }

    /// One line for reports: the DP path's objective, the fit's, and the polish.
    pub fn summary(&self) -> String {
        let polish = if self.polish_iterations > 0 {
            format!("polished by {} SQP iterations", self.polish_iterations)
        } else {
            "no polish".to_string()
        };
        format!(
            "dp: {} iterations, {} stages, path objective {:.4} s (violation {:.2e}), fitted motion {:.4} s (max constraint {:.2e}), {polish}",
            self.iterations,
            self.path.len(),
            self.path_objective_s,
            self.path_violation,
            self.fit_objective_s,
            self.fit_max_constraint
        )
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

fn combine(f: impl FnMut(usize) -> f64) -> Posture {
    std::array::from_fn(f)
}

/// Least-squares motion parameters [rad] whose polynomial passes closest to the interior
/// postures `path[1..len-1]` [rad] at `times_s` [s] (the ends are met exactly by every motion
/// of `basis`, which goes from `initial` to `final_` [rad]).
pub fn fit_parameters(
    basis: &MotionBasis,
    initial: &Posture,
    final_: &Posture,
    times_s: &[f64],
    path: &[Posture],
) -> Vec<f64> {
    let npj = basis.params_per_joint();
    let zeros = vec![0.0; npj];
    let interior = 1..path.len().saturating_sub(1);
    let values: Vec<_> = interior
        .clone()
        .map(|i| basis.basis_at(times_s[i]))
        .collect();
    let mut x = vec![0.0; basis.param_count()];
    for j in 0..JOINT_COUNT {
        let mut a = [[0.0; 4]; 4];
        let mut r = [0.0; 4];
        for (bv, i) in values.iter().zip(interior.clone()) {
            let off = path[i][j] - bv.joint(initial[j], final_[j], &zeros).q;
            for k in 0..npj {
                r[k] += bv.phi[0][k] * off;
                for l in 0..npj {
                    a[k][l] += bv.phi[0][k] * bv.phi[0][l];
                }
            }
        }
        // Cholesky of the (well-conditioned, symmetric positive definite) normal matrix; a
        // tiny ridge keeps it definite for fewer interior stages than parameters.
        let mut lo = [[0.0; 4]; 4];
        for k in 0..npj {
            for l in 0..=k {
                let mut s = a[k][l] + if k == l { 1e-12 } else { 0.0 };
                for m in 0..l {
                    s -= lo[k][m] * lo[l][m];
                }
                lo[k][l] = if k == l {
                    s.max(1e-300).sqrt()
                } else {
                    s / lo[l][l]
                };
            }
        }
        let mut y = [0.0; 4];
        for k in 0..npj {
            let s: f64 = (0..k).map(|m| lo[k][m] * y[m]).sum();
            y[k] = (r[k] - s) / lo[k][k];
        }
        for k in (0..npj).rev() {
            let s: f64 = (k + 1..npj)
                .map(|m| lo[m][k] * x[basis.param_index(j, m)])
                .sum();
            x[basis.param_index(j, k)] = (y[k] - s) / lo[k][k];
        }
    }
    x
}

/// A path through key frames: `initial` at 0, each `(posture [rad], time [s])` of `keys` (in
/// time order, strictly inside the lift), `final_` at the last of `times_s` [s]; between key
/// frames a cubic Hermite curve with Catmull-Rom tangents (zero at both ends), sampled at
/// `times_s`.
pub fn key_frame_path(
    initial: &Posture,
    final_: &Posture,
    keys: &[(Posture, f64)],
    times_s: &[f64],
) -> Vec<Posture> {
    let t_end = *times_s.last().unwrap_or(&0.0);
    let mut k: Vec<(Posture, f64)> = vec![(*initial, 0.0)];
    k.extend(keys.iter().filter(|(_, t)| *t > 0.0 && *t < t_end).copied());
    k.push((*final_, t_end));
    let m = k.len();
    let tangent = |i: usize| -> Posture {
        if i == 0 || i + 1 == m {
            [0.0; JOINT_COUNT]
        } else {
            combine(|j| (k[i + 1].0[j] - k[i - 1].0[j]) / (k[i + 1].1 - k[i - 1].1))
        }
    };
    times_s
        .iter()
        .map(|&t| {
            let i = (0..m - 1).find(|&i| t <= k[i + 1].1).unwrap_or(m - 2);
            let (t0, t1) = (k[i].1, k[i + 1].1);
            let h = t1 - t0;
            let u = ((t - t0) / h).clamp(0.0, 1.0);
            let (m0, m1) = (tangent(i), tangent(i + 1));
            let (h00, h10, h01, h11) = (
                2.0 * u * u * u - 3.0 * u * u + 1.0,
                u * u * u - 2.0 * u * u + u,
                -2.0 * u * u * u + 3.0 * u * u,
                u * u * u - u * u,
            );
            combine(|j| h00 * k[i].0[j] + h10 * h * m0[j] + h01 * k[i + 1].0[j] + h11 * h * m1[j])
        })
        .collect()
}

/// `path` (one posture [rad] per stage at `times_s` [s], equally spaced) retimed joint by
/// joint: joint j's angle at `u = t / T` becomes the path's at `u + a_j sin(pi u) / pi`
/// (linear interpolation between stages), a monotone warp of time for `|a_j| < 1` that keeps
/// both ends.
fn retimed(path: &[Posture], times_s: &[f64], a: &Posture) -> Vec<Posture> {
    let s = path.len();
    let t_end = times_s[s - 1];
    let pi = std::f64::consts::PI;
    times_s
        .iter()
        .map(|&t| {
            let u = t / t_end;
            combine(|j| {
                let w = (u + a[j] * (pi * u).sin() / pi).clamp(0.0, 1.0) * (s - 1) as f64;
                let i0 = (w.floor() as usize).min(s - 2);
                let f = w - i0 as f64;
                path[i0][j] * (1.0 - f) + path[i0 + 1][j] * f
            })
        })
        .collect()
}

/// The postures [rad] of the motion with parameters `x` at `times_s` [s].
fn postures_of(
    basis: &MotionBasis,
    initial: &Posture,
    final_: &Posture,
    x: &[f64],
    times_s: &[f64],
) -> Vec<Posture> {
    let npj = basis.params_per_joint();
    times_s
        .iter()
        .map(|&t| {
            let bv = basis.basis_at(t);
            combine(|j| {
                let p = &x[basis.param_index(j, 0)..basis.param_index(j, 0) + npj];
                bv.joint(initial[j], final_[j], p).q
            })
        })
        .collect()
}

struct Stager<'p, 'a> {
    problem: &'p LiftProblem<'a>,
    settings: &'p DpSettings,
    times: Vec<f64>,
    frame: Vec<usize>,
    weights: Vec<f64>,
    dt: f64,
    rom: [(f64, f64); JOINT_COUNT],
    jerk_free_end: bool,
    evaluations: Cell<usize>,
}

impl Stager<'_, '_> {
    /// Weighted objective [s] and violation [-] of stage `i` at the given state.
    fn state(&self, i: usize, q: Posture, qd: Posture, qdd: Posture, qddd: Posture) -> (f64, f64) {
        self.evaluations.set(self.evaluations.get() + 1);
        let (rate, c) = self
            .problem
            .state_terms(self.frame[i], self.times[i], [q, qd, qdd, qddd]);
        let tol = self.settings.tolerance;
        let mut v = 0.0;
        for &x in &c {
            if x.is_finite() {
                v += (x - tol).max(0.0);
            } else {
                v += 1e6;
            }
        }
        if rate.is_finite() {
            (rate * self.weights[i], v)
        } else {
            (0.0, v + 1e6)
        }
    }

    /// Cost of the link `(a, b) -> (b, c)`: interior stage `i` (posture `b`, `a` at `i-1`,
    /// `c` at `i+1`, `z` at `i-2` if `i >= 2`), plus stage 0 when `i == 1` and the last stage
    /// when `i + 1` is last. Returns (objective [s], violation [-]).
    fn link(
        &self,
        i: usize,
        z: Option<&Posture>,
        a: &Posture,
        b: &Posture,
        c: &Posture,
    ) -> (f64, f64) {
        let dt = self.dt;
        let (dt2, dt3) = (dt * dt, dt * dt * dt);
        let start_jerk = |q0: &Posture, q1: &Posture, q2: &Posture| {
            combine(|j| 1.5 * (q2[j] - 4.0 * q1[j] + 3.0 * q0[j]) / dt3)
        };
        let qd = combine(|j| (c[j] - a[j]) / (2.0 * dt));
        let qdd = combine(|j| (c[j] - 2.0 * b[j] + a[j]) / dt2);
        let qddd = match z {
            Some(z) => combine(|j| (c[j] - 3.0 * b[j] + 3.0 * a[j] - z[j]) / dt3),
            None => start_jerk(a, b, c),
        };
        let (mut o, mut v) = self.state(i, *b, qd, qdd, qddd);
        if i == 1 {
            let qdd0 = combine(|j| (4.0 * b[j] - 3.5 * a[j] - 0.5 * c[j]) / dt2);
            let (o0, v0) = self.state(0, *a, [0.0; JOINT_COUNT], qdd0, start_jerk(a, b, c));
            o += o0;
            v += v0;
        }
        let last = self.times.len() - 1;
        if i + 1 == last {
            let jerk = if self.jerk_free_end {
                [0.0; JOINT_COUNT]
            } else {
                combine(|j| 6.0 * (c[j] - b[j]) / dt3)
            };
            let zero = [0.0; JOINT_COUNT];
            let (o1, v1) = self.state(last, *c, zero, zero, jerk);
            o += o1;
            v += v1;
        }
        (o, v)
    }

    /// One DP over `cands` (stage 0 and the last stage with one candidate each). Links whose
    /// cost reaches `bound` are not extended.
    fn run(&self, cands: &[Vec<Posture>], bound: f64) -> DpTable {
        let s = cands.len();
        let n: Vec<usize> = cands.iter().map(Vec::len).collect();
        let penalty = self.settings.penalty;
        let mut stages: Vec<Vec<DpNode>> = Vec::with_capacity(s);
        let reached = |candidate: usize, angles_rad: Posture, back| DpNode {
            candidate,
            angles_rad,
            cost: 0.0,
            objective_s: 0.0,
            violation: 0.0,
            back,
        };
        stages.push(vec![reached(0, cands[0][0], None)]);
        stages.push(
            (0..n[1])
                .map(|b| reached(b, cands[1][b], Some(0)))
                .collect(),
        );
        for i in 1..s - 1 {
            let (np, ni, nn) = (n[i - 1], n[i], n[i + 1]);
            let prev = &stages[i];
            let mut next: Vec<DpNode> = (0..ni * nn)
                .map(|idx| DpNode {
                    candidate: idx % nn,
                    angles_rad: cands[i + 1][idx % nn],
                    cost: f64::INFINITY,
                    objective_s: f64::INFINITY,
                    violation: f64::INFINITY,
                    back: None,
                })
                .collect();
            for b in 0..ni {
                let mut order: Vec<usize> =
                    (0..np).filter(|&a| prev[a * ni + b].cost < bound).collect();
                order.sort_by(|&x, &y| prev[x * ni + b].cost.total_cmp(&prev[y * ni + b].cost));
                for c in 0..nn {
                    let target = b * nn + c;
                    let mut best = bound;
                    for &a in &order {
                        let node = &prev[a * ni + b];
                        if node.cost >= best {
                            break;
                        }
                        let z = if i >= 2 {
                            node.back.map(|bk| &cands[i - 2][bk / np])
                        } else {
                            None
                        };
                        let (o, v) =
                            self.link(i, z, &cands[i - 1][a], &cands[i][b], &cands[i + 1][c]);
                        let cost = node.cost + o + penalty * v;
                        if cost < best {
                            best = cost;
                            let t = &mut next[target];
                            t.cost = cost;
                            t.objective_s = node.objective_s + o;
                            t.violation = node.violation + v;
                            t.back = Some(a * ni + b);
                        }
                    }
                }
            }
            stages.push(next);
        }
        DpTable {
            times_s: self.times.clone(),
            stages,
        }
    }

    /// Objective [s] and violation [-] of a whole path (one posture per stage), the jerk from
    /// the path's own postures.
    fn path_cost(&self, path: &[Posture]) -> (f64, f64) {
        let (mut o, mut v) = (0.0, 0.0);
        for i in 1..path.len() - 1 {
            let z = if i >= 2 { Some(&path[i - 2]) } else { None };
            let (oi, vi) = self.link(i, z, &path[i - 1], &path[i], &path[i + 1]);
            o += oi;
            v += vi;
        }
        (o, v)
    }

    /// Prints the violated rows of every stage of `path` to standard error.
    fn report(&self, path: &[Posture]) {
        let last = path.len() - 1;
        for i in 0..=last {
            let dt = self.dt;
            let (a, b) = (if i > 0 { path[i - 1] } else { path[1] }, path[i]);
            let c = if i < last { path[i + 1] } else { path[i - 1] };
            let end = if i == last { 0.0 } else { 1.0 };
            let qd = combine(|j| end * (c[j] - a[j]) / (2.0 * dt));
            let qdd = combine(|j| end * (c[j] - 2.0 * b[j] + a[j]) / (dt * dt));
            let (rate, cv) = self.problem.state_terms(
                self.frame[i],
                self.times[i],
                [b, qd, qdd, [0.0; JOINT_COUNT]],
            );
            let (first, _) = self.problem.frame_rows(self.frame[i]);
            let bad: Vec<String> = cv
                .iter()
                .enumerate()
                .filter(|(_, &v)| v > self.settings.tolerance)
                .map(|(r, v)| format!("{} {v:.3}", self.problem.rows()[first + r].family))
                .collect();
            eprintln!(
                "  stage {i:2} t {:.3} rate {rate:.3} q {:?} {}",
                self.times[i],
                b.map(|v| (v.to_degrees() * 10.0).round() / 10.0),
                bad.join(", ")
            );
        }
    }

    fn clip(&self, q: Posture) -> Posture {
        combine(|j| q[j].clamp(self.rom[j].0, self.rom[j].1))
    }
}

/// The range of motion [rad] of each joint, read from frame 0's rows.
fn range_of_motion(problem: &LiftProblem) -> [(f64, f64); JOINT_COUNT] {
    let (first, count) = problem.frame_rows(0);
    let rows = &problem.rows()[first..first + count];
    let find = |fam: String, default: f64| {
        rows.iter()
            .find(|r| r.family == fam)
            .map_or(default, |r| r.limit)
    };
    combine_pairs(|j| {
        let name = JointId::ALL[j].name();
        (
            find(format!("range_of_motion.{name}.min"), -std::f64::consts::PI),
            find(format!("range_of_motion.{name}.max"), std::f64::consts::PI),
        )
    })
}

fn combine_pairs(f: impl Fn(usize) -> (f64, f64)) -> [(f64, f64); JOINT_COUNT] {
    std::array::from_fn(f)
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
