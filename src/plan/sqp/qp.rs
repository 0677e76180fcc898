//! The QP subproblem of one SQP iteration, solved by Clarabel (the only file that imports it).
//!
//! minimise 1/2 d'Bd + g'd + rho * sum(s)
//! subject to  J d - s <= -c,  s >= 0,  |d_j| <= max_step.
//! The elastic slacks `s` keep the QP feasible even when the linearised constraints are not;
//! a positive slack at the solution marks a constraint the step could not satisfy. Only rows
//! violated at the current point (c > 0) get a slack: d = 0 with s = c already satisfies every
//! row, so the QP stays feasible, and near a solution, where no row is violated, it has only
//! the step's n variables (a third of the KKT system or less).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
};

/// Rows with a scaled value above minus this get an elastic slack.
const ELASTIC_ROW_THRESHOLD: f64 = 1e-3;

/// QPs solved to a tolerance below this refine their linear solves.
const REFINE_BELOW_TOLERANCE: f64 = 1e-9;

/// Solution of one QP subproblem.
#[derive(Debug, Clone, PartialEq)]
pub struct QpStep {
    /// The step d.
    pub step: Vec<f64>,
    /// The elastic slack of each constraint row (>= 0).
    pub slack: Vec<f64>,
    /// Multiplier of each linearised constraint (>= 0).
    pub multipliers: Vec<f64>,
}

/// Why a QP subproblem gave no step.
#[derive(Debug, Clone, PartialEq)]
pub struct QpFailure(pub String);

/// Solves the elastic QP to `tolerance` (Clarabel's gap and feasibility tolerances). `hessian`
/// is dense n x n, row-major (symmetric, positive definite), `jacobian` has one row of length n
/// per constraint.
pub fn solve_elastic_qp(
    hessian: &[f64],
    gradient: &[f64],
    jacobian: &[&[f64]],
    constraints: &[f64],
    elastic_penalty: f64,
    max_step: f64,
    tolerance: f64,
) -> Result<QpStep, QpFailure> {
    let n = gradient.len();
    let m = constraints.len();
    // slack_of[i]: the column of row i's slack, for violated rows.
    let mut slack_of = vec![None; m];
    let mut ns = 0;
    for (i, &c) in constraints.iter().enumerate() {
        if c > -ELASTIC_ROW_THRESHOLD {
            slack_of[i] = Some(n + ns);
            ns += 1;
        }
    }
    let nz = n + ns;
    // P: upper triangle of blockdiag(B, 0).
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..n {
        for r in 0..=c {
            let v = hessian[r * n + c];
            if v != 0.0 {
                pi.push(r);
                pj.push(c);
                pv.push(v);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(nz, nz, pi, pj, pv);
    let mut q = gradient.to_vec();
    q.extend(std::iter::repeat_n(elastic_penalty, ns));
    // A z <= b rows: [J -I_s] (m), [0 -I] (ns), [I 0] (n), [-I 0] (n).
    let rows = m + ns + 2 * n;
    let (mut ai, mut aj, mut av) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::with_capacity(rows);
    for (i, row) in jacobian.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if v != 0.0 {
                ai.push(i);
                aj.push(j);
                av.push(v);
            }
        }
        if let Some(col) = slack_of[i] {
            ai.push(i);
            aj.push(col);
            av.push(-1.0);
        }
        b.push(-constraints[i]);
    }
    for k in 0..ns {
        ai.push(m + k);
        aj.push(n + k);
        av.push(-1.0);
        b.push(0.0);
    }
    for j in 0..n {
        ai.push(m + ns + j);
        aj.push(j);
        av.push(1.0);
        b.push(max_step);
        ai.push(m + ns + n + j);
        aj.push(j);
        av.push(-1.0);
        b.push(max_step);
    }
    let a = CscMatrix::new_from_triplets(rows, nz, ai, aj, av);
    let cones: [SupportedConeT<f64>; 1] = [NonnegativeConeT(rows)];
    // Near a solution tighter than Clarabel's defaults (1e-8): the merit line search needs
    // accurate steps there, where the predicted decrease is tiny.
    let settings = DefaultSettings {
        tol_gap_abs: tolerance,
        tol_gap_rel: tolerance,
        tol_feas: tolerance,
        tol_ktratio: 100.0 * tolerance,
        // Refining each linear solve costs a sixth of the QP's time and matters only for the
        // accurate steps near a solution.
        iterative_refinement_enable: tolerance < REFINE_BELOW_TOLERANCE,
        verbose: false,
        presolve_enable: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
        .map_err(|e| QpFailure(format!("QP set-up failed: {e}")))?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        other => {
            let why = match other {
                SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                    "its linearised constraints contradict each other"
                }
                SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                    "it is unbounded"
                }
                SolverStatus::MaxIterations | SolverStatus::MaxTime => {
                    "it did not converge in its iteration limit"
                }
                _ => "it ran into numerical trouble",
            };
            return Err(QpFailure(format!(
                "a quadratic subproblem of the solver failed: {why}"
            )));
        }
    }
    Ok(QpStep {
        step: sol.x[..n].to_vec(),
        slack: slack_of
            .iter()
            .map(|col| col.map_or(0.0, |c| sol.x[c].max(0.0)))
            .collect(),
        multipliers: sol.z[..m].iter().map(|z| z.max(0.0)).collect(),
    })
}
