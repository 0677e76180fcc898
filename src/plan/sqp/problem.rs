//! A smooth nonlinear program as the SQP solver sees it: minimise f(x) subject to c_i(x) <= 0.
//! "A constraint is a function plus a bound, and it has a name" (after Drake): every c_i is
//! named so that a failed solve can say which constraint could not be met.

/// Values (and optionally first derivatives) of the objective and constraints at one point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Evaluation {
    /// Objective f(x).
    pub objective: f64,
    /// Constraint values c(x); feasible where every entry is <= 0.
    pub constraints: Vec<f64>,
    /// Gradient of f (empty when gradients were not asked for).
    pub objective_gradient: Vec<f64>,
    /// Jacobian of c, row-major: row `i` is `jacobian[i * n..(i + 1) * n]` for `n` variables
    /// (empty when gradients were not asked for); see [`Evaluation::jacobian_row`].
    pub jacobian: Vec<f64>,
    /// Optional least-squares structure of the objective, `f = sum_k r_k^2`: the Jacobian of
    /// the residuals `r`, row-major like `jacobian` (empty when the problem does not give it or
    /// gradients were not asked for). The solver then models the objective's curvature by
    /// Gauss-Newton, `2 J_r' J_r`, and learns only the rest by quasi-Newton updates.
    pub residual_jacobian: Vec<f64>,
}

impl Evaluation {
    /// Row `i` of the constraint Jacobian (needs gradients).
    pub fn jacobian_row(&self, i: usize) -> &[f64] {
        let n = self.objective_gradient.len();
        &self.jacobian[i * n..(i + 1) * n]
    }

    /// The Jacobian's rows in order (needs gradients).
    pub fn jacobian_rows(&self) -> std::slice::ChunksExact<'_, f64> {
        self.jacobian
            .chunks_exact(self.objective_gradient.len().max(1))
    }
}

/// What the SQP solver needs of a problem. Constraints should be scaled to comparable
/// magnitudes (e.g. divided by their limit) so that one tolerance fits all.
pub trait NonlinearProgram {
    /// Number of variables.
    fn variable_count(&self) -> usize;
    /// Number of inequality constraints c_i(x) <= 0.
    fn constraint_count(&self) -> usize;
    /// Evaluates at `x`; fills gradients and Jacobian when `with_gradients` is true. A point
    /// where the model cannot be evaluated should return non-finite values, not panic.
    fn evaluate(&self, x: &[f64], with_gradients: bool) -> Evaluation;
    /// Human-readable name of constraint `i` (e.g. `strength.knee at t = 0.40 s`).
    fn constraint_name(&self, i: usize) -> String;
}
