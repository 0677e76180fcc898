//! Sequential quadratic programming: an elastic QP per iteration (dense or Clarabel), a damped BFGS
//! Hessian of the Lagrangian (Powell's damping keeps it positive definite), and a backtracking
//! line search on the l1 merit function f + mu * sum(max(0, c)). Deterministic: no randomness,
//! no threads.

use crate::error::Result;
use crate::plan::sqp::problem::{Evaluation, NonlinearProgram};
use crate::plan::sqp::qp::{solve_elastic_qp, ActiveSet, ElasticQp};
use crate::plan::sqp::settings::SqpSettings;

/// How a solve ended. Never an error: the caller decides what to do with each outcome.
#[derive(Debug, Clone, PartialEq)]
pub enum SqpStatus {
    /// Feasible within tolerance and stationary: a local optimum.
    Solved,
    /// No feasible point was found; names the most violated constraint and its value.
    Infeasible {
        /// Name of the constraint violated most at the end.
        constraint: String,
        /// Its value (> 0, scaled units).
        violation: f64,
    },
    /// The iteration limit was reached first.
    MaxIterations,
    /// The problem could not be evaluated or a QP failed.
    NumericalError(String),
}

impl SqpStatus {
    /// `solved`, `infeasible`, `max_iterations` or `numerical_error`, as written in plans.
    pub fn name(&self) -> &'static str {
        match self {
            SqpStatus::Solved => "solved",
            SqpStatus::Infeasible { .. } => "infeasible",
            SqpStatus::MaxIterations => "max_iterations",
            SqpStatus::NumericalError(_) => "numerical_error",
        }
    }
}

/// The outcome of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct SqpResult {
    /// How it ended.
    pub status: SqpStatus,
    /// Final point.
    pub x: Vec<f64>,
    /// Objective at `x`.
    pub objective: f64,
    /// Constraint values at `x`.
    pub constraints: Vec<f64>,
    /// Multipliers of the constraints from the last QP.
    pub multipliers: Vec<f64>,
    /// Major iterations done.
    pub iterations: usize,
    /// Problem evaluations done (with and without gradients).
    pub evaluations: usize,
}

impl SqpResult {
    /// Largest constraint value (<= 0 when feasible).
    pub fn max_constraint(&self) -> f64 {
        self.constraints
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

fn violation(c: &[f64]) -> f64 {
    c.iter().map(|v| v.max(0.0)).sum()
}

fn max_violation(c: &[f64]) -> (usize, f64) {
    c.iter().enumerate().fold(
        (0, f64::NEG_INFINITY),
        |acc, (i, &v)| if v > acc.1 { (i, v) } else { acc },
    )
}

fn finite(e: &Evaluation) -> bool {
    e.objective.is_finite() && e.constraints.iter().all(|v| v.is_finite())
}

fn lagrangian_gradient(e: &Evaluation, lambda: &[f64]) -> Vec<f64> {
    let mut g = e.objective_gradient.clone();
    for (row, &l) in e.jacobian_rows().zip(lambda) {
        if l != 0.0 {
            for (gj, rj) in g.iter_mut().zip(row) {
                *gj += l * rj;
            }
        }
    }
    g
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A dense symmetric n x n matrix, row-major.
#[derive(Clone)]
struct Dense {
    n: usize,
    v: Vec<f64>,
}

impl Dense {
    fn identity(n: usize, scale: f64) -> Dense {
        let mut v = vec![0.0; n * n];
        for i in 0..n {
            v[i * n + i] = scale;
        }
        Dense { n, v }
    }

    fn times(&self, x: &[f64]) -> Vec<f64> {
        self.v
            .chunks_exact(self.n.max(1))
            .map(|row| dot(row, x))
            .collect()
    }

    fn max_diagonal(&self) -> f64 {
        (0..self.n).fold(0.0, |m, i| m.max(self.v[i * self.n + i]))
    }

    /// Powell-damped BFGS update with step `s` and curvature `y` (stays positive definite).
    fn damped_bfgs(&mut self, s: &[f64], y: &[f64]) {
        let bs = self.times(s);
        let sbs = dot(s, &bs);
        if sbs <= 1e-300 {
            return;
        }
        let sy = dot(s, y);
        let theta = if sy >= 0.2 * sbs {
            1.0
        } else {
            0.8 * sbs / (sbs - sy)
        };
        let r: Vec<f64> = y
            .iter()
            .zip(&bs)
            .map(|(yi, bsi)| theta * yi + (1.0 - theta) * bsi)
            .collect();
        let sr = dot(s, &r);
        if sr <= 1e-300 {
            return;
        }
        let n = self.n;
        for i in 0..n {
            for j in 0..n {
                self.v[i * n + j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
            }
        }
    }
}

/// The Gauss-Newton curvature `2 J_r' J_r` of a least-squares objective, or `None` when the
/// evaluation does not give its residuals' Jacobian.
fn gauss_newton(e: &Evaluation) -> Option<Dense> {
    let n = e.objective_gradient.len();
    if e.residual_jacobian.is_empty() || n == 0 {
        return None;
    }
    let mut g = Dense::identity(n, 0.0);
    for row in e.residual_jacobian.chunks_exact(n) {
        for i in 0..n {
            let ri = 2.0 * row[i];
            if ri != 0.0 {
                for j in i..n {
                    g.v[i * n + j] += ri * row[j];
                }
            }
        }
    }
    for i in 0..n {
        for j in 0..i {
            g.v[i * n + j] = g.v[j * n + i];
        }
    }
    Some(g)
}

/// The model of the Lagrangian's Hessian: damped BFGS. For a least-squares objective it starts
/// from the Gauss-Newton curvature `2 J_r' J_r` at the start point (nearly the whole Hessian
/// of the objective, so the first steps are near Newton steps, where an identity start would
/// take about one iteration per variable to learn the scales); otherwise from the identity,
/// rescaled at the first update to the problem's curvature (Shanno and Phua 1978). BFGS then
/// corrects the start both ways: the residuals' own curvature and the constraints'.
struct Curvature {
    matrix: Dense,
    /// Whether no update has been made yet.
    fresh: bool,
    /// Whether the start came from the residuals (it is then kept, not rescaled).
    structured: bool,
}

/// Regularisation of a Gauss-Newton start, relative to its largest diagonal entry: it only
/// keeps positive the directions the residuals do not see (relative to each direction's own
/// curvature it would distort a badly scaled problem).
const GAUSS_NEWTON_FLOOR: f64 = 1e-10;

impl Curvature {
    fn new(e: &Evaluation) -> Curvature {
        let n = e.objective_gradient.len();
        match gauss_newton(e) {
            Some(mut g) => {
                let floor = GAUSS_NEWTON_FLOOR * g.max_diagonal().max(1e-12);
                for i in 0..n {
                    g.v[i * n + i] += floor;
                }
                Curvature {
                    matrix: g,
                    fresh: true,
                    structured: true,
                }
            }
            None => Curvature {
                matrix: Dense::identity(n, 1.0),
                fresh: true,
                structured: false,
            },
        }
    }

    /// Updates the model for step `s` and Lagrangian-gradient change `y`.
    fn update(&mut self, s: &[f64], y: &[f64]) {
        let sy = dot(s, y);
        if self.fresh && !self.structured && sy > 1e-12 * dot(s, s) {
            // Bounded, so that a nearly linear first step cannot collapse it.
            self.matrix = Dense::identity(s.len(), (dot(y, y) / sy).clamp(1e-2, 1e4));
        }
        self.matrix.damped_bfgs(s, y);
        self.fresh = false;
    }
}

/// Stationarity accepted as optimal when the line search can no longer improve a feasible
/// point: the merit function cannot resolve finer progress there.
const STALL_STATIONARITY: f64 = 1e-3;

/// The QP keeps the rows a step this many times the last one could reach (first order): steps
/// rarely grow faster between iterations, and a row left out that the step crosses still
/// counts in the line search, which cuts the step back, and enters the next QP.
const ACTIVE_REACH_FACTOR: f64 = 3.0;
/// Least reach of that test (in the variables' units), so that a tiny step does not blind the
/// next QP to rows just beyond it.
const ACTIVE_REACH_FLOOR: f64 = 1e-4;

/// A line-search step below this share of the QP step counts as short.
const SHORT_STEP: f64 = 0.05;
/// After this many short steps in a row, the Hessian model restarts from Gauss-Newton.
const SHORT_STEP_RUN: usize = 3;

/// The QP's tolerance far from a solution (Clarabel's gap and feasibility tolerances).
const QP_TOLERANCE_FAR: f64 = 1e-7;
/// The QP's tolerance near a solution.
const QP_TOLERANCE_NEAR: f64 = 1e-11;
/// The next QP's tolerance as a share of the last step's length: a step need only be as exact
/// as it is small.
const QP_TOLERANCE_SHARE: f64 = 1e-4;

/// Minimises `problem` from `x0`.
pub fn solve_sqp(
    problem: &dyn NonlinearProgram,
    x0: &[f64],
    settings: &SqpSettings,
) -> Result<SqpResult> {
    settings.validate()?;
    let mut x = x0.to_vec();
    let mut evaluations = 1;
    let mut ev = problem.evaluate(&x, true);
    let mut lambda = vec![0.0; problem.constraint_count()];
    let started = std::time::Instant::now();
    let done = |status, x: Vec<f64>, ev: &Evaluation, lambda: Vec<f64>, it, evals| {
        if settings.verbose {
            eprintln!(
                "solve: {status:?} after {it} iterations, {evals} evaluations, {:.2} ms",
                1e3 * started.elapsed().as_secs_f64()
            );
        }
        SqpResult {
            status,
            x,
            objective: ev.objective,
            constraints: ev.constraints.clone(),
            multipliers: lambda,
            iterations: it,
            evaluations: evals,
        }
    };
    if !finite(&ev) {
        return Ok(done(
            SqpStatus::NumericalError("the problem cannot be evaluated at the start point".into()),
            x,
            &ev,
            lambda,
            0,
            evaluations,
        ));
    }
    let mut curvature = Curvature::new(&ev);
    let mut b = curvature.matrix.clone();
    let mut mu: f64 = 1.0;
    let mut fresh_hessian = true;
    let mut short_steps = 0;
    // How far (Euclidean) the next step may plausibly reach: a few times the last one.
    let mut reach = f64::INFINITY;
    // The QP's tolerance, loose while the steps are long (they need not be exact) and tight
    // when they are short: near a solution, where the line search must resolve tiny predicted
    // decreases, and where no step reduces an infeasibility, which a short step must show.
    let mut qp_tolerance = QP_TOLERANCE_FAR;
    // The last QP's active set, in the problem's constraint indices.
    let mut last_active = ActiveSet::default();
    // The least summed violation reached by each iteration, for the stall test.
    let mut least_violation: Vec<f64> = Vec::new();
    for it in 1..=settings.max_iterations {
        // The QP sees only the constraints near their bounds: within the threshold, and near
        // enough that a step of the plausible reach could meet them by the linearisation.
        let active: Vec<usize> = (0..ev.constraints.len())
            .filter(|&i| ev.constraints[i] >= -settings.active_threshold)
            .filter(|&i| {
                let row = ev.jacobian_row(i);
                // A row no step can change (e.g. at a fixed end posture) only poisons the
                // QP's multipliers; its value still counts for feasibility.
                row.iter().any(|g| *g != 0.0)
                    && ev.constraints[i] + reach * dot(row, row).sqrt() >= 0.0
            })
            .collect();
        let rows: Vec<&[f64]> = active.iter().map(|&i| ev.jacobian_row(i)).collect();
        let values: Vec<f64> = active.iter().map(|&i| ev.constraints[i]).collect();
        let tolerance = qp_tolerance;
        // The last QP's active set, in this QP's rows: its warm start.
        let mut position = vec![usize::MAX; ev.constraints.len()];
        for (k, &i) in active.iter().enumerate() {
            position[i] = k;
        }
        let local = |rows: &[usize]| -> Vec<usize> {
            rows.iter()
                .map(|&i| position[i])
                .filter(|&k| k != usize::MAX)
                .collect()
        };
        let warm = ActiveSet {
            binding: local(&last_active.binding),
            slacked: local(&last_active.slacked),
            on_box: last_active.on_box.clone(),
        };
        let qp_at = |b: &Dense, c: &[f64], warm: &ActiveSet| {
            solve_elastic_qp(
                &ElasticQp {
                    hessian: &b.v,
                    gradient: &ev.objective_gradient,
                    jacobian: &rows,
                    constraints: c,
                    elastic_penalty: settings.elastic_penalty,
                    max_step: settings.max_step,
                },
                tolerance,
                settings.qp_method,
                Some(warm),
            )
        };
        let qp_started = std::time::Instant::now();
        let qp = match qp_at(&b, &values, &warm) {
            Ok(q) => q,
            Err(_) => {
                // A badly scaled quasi-Newton matrix is the usual cause: restart it once.
                curvature = Curvature::new(&ev);
                b = curvature.matrix.clone();
                match qp_at(&b, &values, &warm) {
                    Ok(q) => q,
                    Err(e) => {
                        return Ok(done(
                            SqpStatus::NumericalError(e.0),
                            x,
                            &ev,
                            lambda,
                            it,
                            evaluations,
                        ))
                    }
                }
            }
        };
        let qp_ms = 1e3 * qp_started.elapsed().as_secs_f64();
        last_active = ActiveSet {
            binding: qp.active.binding.iter().map(|&k| active[k]).collect(),
            slacked: qp.active.slacked.iter().map(|&k| active[k]).collect(),
            on_box: qp.active.on_box.clone(),
        };
        lambda = vec![0.0; ev.constraints.len()];
        for (k, &i) in active.iter().enumerate() {
            lambda[i] = qp.multipliers[k];
        }
        let d = qp.step;
        reach = ACTIVE_REACH_FACTOR * dot(&d, &d).sqrt() + ACTIVE_REACH_FLOOR;
        let (worst_i, worst) = max_violation(&ev.constraints);
        let feasible = worst <= settings.feasibility_tolerance;
        let bd = b.times(&d);
        // First-order optimality with the QP's multipliers: the Lagrangian's gradient and
        // complementarity, both independent of the quasi-Newton matrix.
        let grad_l = lagrangian_gradient(&ev, &lambda);
        let g_scale = 1.0
            + ev.objective_gradient
                .iter()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
        let stationarity = grad_l.iter().fold(0.0_f64, |m, v| m.max(v.abs())) / g_scale;
        let complementarity = lambda
            .iter()
            .zip(&ev.constraints)
            .fold(0.0_f64, |m, (l, c)| m.max((l * c).abs()))
            / (1.0 + ev.objective.abs());
        let step_norm = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let x_norm = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let kkt = stationarity <= settings.optimality_tolerance
            && complementarity <= settings.optimality_tolerance;
        qp_tolerance = (QP_TOLERANCE_SHARE * step_norm).clamp(QP_TOLERANCE_NEAR, QP_TOLERANCE_FAR);
        if settings.verbose {
            let (li, lv) =
                lambda
                    .iter()
                    .enumerate()
                    .fold((0, 0.0), |a, (i, &v)| if v > a.1 { (i, v) } else { a });
            eprintln!(
                "it {it} f {:.8} viol {worst:.2e} stat {stationarity:.2e} compl {complementarity:.2e} step {step_norm:.2e} mu {mu:.1} active {} qp {qp_ms:.2} ms lambda_max {lv:.2e} at {}",
                ev.objective,
                active.len(),
                problem.constraint_name(li)
            );
        }
        if feasible && (kkt || step_norm <= settings.step_tolerance * (1.0 + x_norm)) {
            return Ok(done(SqpStatus::Solved, x, &ev, lambda, it - 1, evaluations));
        }
        if !feasible && step_norm <= settings.step_tolerance * (1.0 + x_norm) {
            // No step reduces the violation: a (local) infeasibility.
            let status = SqpStatus::Infeasible {
                constraint: problem.constraint_name(worst_i),
                violation: worst,
            };
            return Ok(done(status, x, &ev, lambda, it - 1, evaluations));
        }
        // The window counts only iterations at the largest penalty.
        if mu < settings.elastic_penalty {
            least_violation.clear();
        }
        let summed = violation(&ev.constraints);
        let least = least_violation
            .last()
            .map_or(summed, |l: &f64| l.min(summed));
        least_violation.push(least);
        let k = settings.stall_iterations;
        if !feasible
            && k > 0
            && least_violation.len() > k
            && least
                > (1.0 - settings.stall_progress) * least_violation[least_violation.len() - 1 - k]
        {
            // At the largest penalty for `k` iterations without reducing the violation: a
            // (local) minimum of the violation, as a step too short to move would show later.
            let status = SqpStatus::Infeasible {
                constraint: problem.constraint_name(worst_i),
                violation: worst,
            };
            return Ok(done(status, x, &ev, lambda, it - 1, evaluations));
        }
        // The merit penalty must exceed the multipliers for the step to be a descent
        // direction. While the linearised constraints are consistent (no elastic slack), let it
        // also fall back toward them: a penalty left high from early, inconsistent iterations
        // makes the line search reject good steps along curved constraints.
        let lam_max = lambda.iter().fold(0.0_f64, |m, v| m.max(*v));
        let target = 1.5 * lam_max + 1e-3;
        let elastic = qp.slack.iter().any(|s| *s > 1e-9);
        mu = if elastic {
            mu.max(target)
        } else {
            target.max(0.5 * mu)
        }
        .min(settings.elastic_penalty);
        let merit = |e: &Evaluation| e.objective + mu * violation(&e.constraints);
        let phi0 = merit(&ev);
        let lin_violation: f64 = ev
            .constraints
            .iter()
            .zip(ev.jacobian_rows())
            .map(|(c, row)| (c + dot(row, &d)).max(0.0))
            .sum();
        let descent =
            dot(&ev.objective_gradient, &d) + mu * (lin_violation - violation(&ev.constraints));
        let descent = descent.min(-0.5 * dot(&d, &bd));
        let mut alpha = 1.0;
        let mut tried_correction = false;
        let trial = loop {
            let xt: Vec<f64> = x.iter().zip(&d).map(|(xi, di)| xi + alpha * di).collect();
            let et = problem.evaluate(&xt, false);
            evaluations += 1;
            if finite(&et) && merit(&et) <= phi0 + settings.armijo * alpha * descent {
                break Some(xt);
            }
            if !tried_correction
                && finite(&et)
                && violation(&et.constraints) > violation(&ev.constraints)
            {
                // Second-order correction (against the Maratos effect), when the step was
                // rejected for the violation it added: re-solve the QP with the constraints'
                // curvature along d, c(x + d) - J d, in place of c(x).
                tried_correction = true;
                let shifted: Vec<f64> = active
                    .iter()
                    .map(|&i| et.constraints[i] - dot(ev.jacobian_row(i), &d))
                    .collect();
                if let Ok(corr) = qp_at(&b, &shifted, &qp.active) {
                    let xc: Vec<f64> = x.iter().zip(&corr.step).map(|(xi, di)| xi + di).collect();
                    let ec = problem.evaluate(&xc, false);
                    evaluations += 1;
                    if finite(&ec) && merit(&ec) <= phi0 + settings.armijo * descent {
                        break Some(xc);
                    }
                }
            }
            alpha *= 0.5;
            if alpha < settings.min_line_step {
                break None;
            }
        };
        if settings.verbose {
            eprintln!(
                "   alpha {alpha} soc {tried_correction} descent {descent:.3e} summed violation {summed:.4e}"
            );
        }
        let Some(x_new) = trial else {
            if !fresh_hessian {
                // The quasi-Newton model has gone stale along curved constraints: restart it
                // and try again from the same point.
                curvature = Curvature::new(&ev);
                b = curvature.matrix.clone();
                fresh_hessian = true;
                continue;
            }
            let status = if feasible && stationarity <= STALL_STATIONARITY {
                // Feasible and stationary up to what the merit function can resolve.
                SqpStatus::Solved
            } else if feasible {
                SqpStatus::NumericalError(format!(
                    "the line search stalled at a feasible point (stationarity {stationarity:.1e})"
                ))
            } else {
                SqpStatus::Infeasible {
                    constraint: problem.constraint_name(worst_i),
                    violation: worst,
                }
            };
            return Ok(done(status, x, &ev, lambda, it, evaluations));
        };
        fresh_hessian = false;
        let ev_new = problem.evaluate(&x_new, true);
        evaluations += 1;
        if !finite(&ev_new) {
            return Ok(done(
                SqpStatus::NumericalError(
                    "the problem cannot be evaluated at an accepted point".into(),
                ),
                x,
                &ev,
                lambda,
                it,
                evaluations,
            ));
        }
        let s: Vec<f64> = x_new.iter().zip(&x).map(|(a, b)| a - b).collect();
        // `grad_l` is the Lagrangian's gradient at the old point with these multipliers.
        let g_new = lagrangian_gradient(&ev_new, &lambda);
        let y: Vec<f64> = g_new.iter().zip(&grad_l).map(|(a, b)| a - b).collect();
        short_steps = if alpha < SHORT_STEP {
            short_steps + 1
        } else {
            0
        };
        if curvature.structured && short_steps >= SHORT_STEP_RUN {
            // A run of short steps: the quasi-Newton model has drifted from the curvature
            // (damped updates along curved constraints). Start it again from the Gauss-Newton
            // term at the new point, which costs nothing to form.
            curvature = Curvature::new(&ev_new);
            short_steps = 0;
        } else {
            curvature.update(&s, &y);
        }
        b = curvature.matrix.clone();
        x = x_new;
        ev = ev_new;
    }
    let it = settings.max_iterations;
    Ok(done(
        SqpStatus::MaxIterations,
        x,
        &ev,
        lambda,
        it,
        evaluations,
    ))
}
