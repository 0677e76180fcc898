//! The linked table of the dynamic programme (the paper's Table 1) and the solver's result.

use super::*;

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
