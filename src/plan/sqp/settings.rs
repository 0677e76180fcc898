//! Tuning of the SQP solver, each default documented where it is set.

use crate::error::{Error, Result};
use crate::plan::sqp::qp::QpMethod;

/// SQP settings. `Default` gives values that suit liftsim's scaled lifting problems.
#[derive(Debug, Clone, PartialEq)]
pub struct SqpSettings {
    /// Largest number of major iterations (default 500).
    pub max_iterations: usize,
    /// Tolerance of the first-order optimality test (default 1e-6): the Lagrangian gradient
    /// relative to 1 + |grad f|, and complementarity relative to 1 + |f|.
    pub optimality_tolerance: f64,
    /// Largest constraint value accepted as satisfied (default 1e-6, in scaled units).
    pub feasibility_tolerance: f64,
    /// Steps shorter than this (infinity norm) end the solve when feasible (default 1e-9).
    pub step_tolerance: f64,
    /// Penalty on the elastic slacks of the QP subproblem (default 1e3): large enough that the
    /// QP meets every linearised constraint it can, finite so that it always has a solution.
    pub elastic_penalty: f64,
    /// Box trust region on each step component (default 1.0, in the variables' units).
    pub max_step: f64,
    /// Armijo sufficient-decrease factor of the merit line search (default 1e-4).
    pub armijo: f64,
    /// Smallest line-search step before the iteration is declared stalled (default 1e-10).
    pub min_line_step: f64,
    /// Constraints below `-active_threshold` (scaled) are left out of the QP subproblem
    /// (default 0.25): far from their bounds, they cannot bind within one step, and leaving them
    /// out keeps the QP small. The merit line search still sees every constraint, so a step
    /// that would cross one is cut back and the next QP includes it.
    pub active_threshold: f64,
    /// Print one line per iteration and one per solve to standard error (default false; true
    /// when the environment variable `LIFTSIM_SQP_VERBOSE` is set, for diagnosing a solve).
    pub verbose: bool,
    /// Iterations [-] over which an infeasible solve at the largest merit penalty must reduce
    /// its summed violation by [`SqpSettings::stall_progress`], or end as infeasible (default
    /// 8). At that penalty every step minimises the violation first, so a run of iterations
    /// that cannot reduce it has reached a (local) minimum of the violation: the rest of such
    /// a solve would crawl along it to the same verdict. 0 turns the test off.
    pub stall_iterations: usize,
    /// Least relative reduction [-] of the summed violation over [`SqpSettings::stall_iterations`]
    /// iterations at the largest penalty (default 0.003; from 0 up to 1). The defaults were
    /// set on the 1,000-task study (`data/sweeps/population_1000.toml`): at 0.01 two lifts
    /// that plan were refused, at 0.003 none, and a fifth of the planning time was saved.
    pub stall_progress: f64,
    /// Method of the QP subproblems (default [`QpMethod::Dense`]; `LIFTSIM_QP=clarabel` in the
    /// environment selects Clarabel, to compare the two on any task).
    pub qp_method: QpMethod,
}

impl Default for SqpSettings {
    fn default() -> Self {
        SqpSettings {
            max_iterations: 500,
            optimality_tolerance: 1e-6,
            feasibility_tolerance: 1e-6,
            step_tolerance: 1e-9,
            elastic_penalty: 1e3,
            max_step: 1.0,
            armijo: 1e-4,
            min_line_step: 1e-10,
            active_threshold: 0.25,
            stall_iterations: 8,
            stall_progress: 0.003,
            verbose: std::env::var_os("LIFTSIM_SQP_VERBOSE").is_some(),
            qp_method: match std::env::var("LIFTSIM_QP").as_deref() {
                Ok("clarabel") => QpMethod::Clarabel,
                _ => QpMethod::Dense,
            },
        }
    }
}

impl SqpSettings {
    /// Checks that every setting is finite and positive.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("optimality_tolerance", self.optimality_tolerance),
            ("feasibility_tolerance", self.feasibility_tolerance),
            ("step_tolerance", self.step_tolerance),
            ("elastic_penalty", self.elastic_penalty),
            ("max_step", self.max_step),
            ("armijo", self.armijo),
            ("min_line_step", self.min_line_step),
            ("active_threshold", self.active_threshold),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::out_of_range(
                    format!("sqp.{name}"),
                    v.to_string(),
                    "it must be a finite positive number",
                ));
            }
        }
        if self.max_iterations == 0 {
            return Err(Error::out_of_range(
                "sqp.max_iterations",
                "0",
                "at least one iteration is needed",
            ));
        }
        if !(0.0..1.0).contains(&self.stall_progress) {
            return Err(Error::out_of_range(
                "sqp.stall_progress",
                self.stall_progress.to_string(),
                "use a share from 0 up to (not including) 1",
            ));
        }
        if self.armijo >= 0.5 {
            return Err(Error::out_of_range(
                "sqp.armijo",
                self.armijo.to_string(),
                "use a value below 0.5",
            ));
        }
        Ok(())
    }
}
