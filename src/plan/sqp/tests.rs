//! The SQP solver on problems with known solutions, an infeasible one and an iteration limit.

use super::*;

/// A problem given by closures.
struct Closure<F: Fn(&[f64]) -> (f64, Vec<f64>, Vec<f64>, Vec<Vec<f64>>)> {
    n: usize,
    m: usize,
    f: F,
}

impl<F: Fn(&[f64]) -> (f64, Vec<f64>, Vec<f64>, Vec<Vec<f64>>)> NonlinearProgram for Closure<F> {
    fn variable_count(&self) -> usize {
        self.n
    }
    fn constraint_count(&self) -> usize {
        self.m
    }
    fn evaluate(&self, x: &[f64], with_gradients: bool) -> Evaluation {
        let (objective, objective_gradient, constraints, jacobian) = (self.f)(x);
        if with_gradients {
            Evaluation {
                objective,
                constraints,
                objective_gradient,
                jacobian: jacobian.concat(),
                residual_jacobian: Vec::new(),
            }
        } else {
            Evaluation {
                objective,
                constraints,
                ..Default::default()
            }
        }
    }
    fn constraint_name(&self, i: usize) -> String {
        format!("c{i}")
    }
}

#[test]
fn rosenbrock_unconstrained_reaches_one_one() {
    let p = Closure {
        n: 2,
        m: 0,
        f: |x: &[f64]| {
            let (a, b) = (x[0], x[1]);
            let f = (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2);
            let g = vec![
                -2.0 * (1.0 - a) - 400.0 * a * (b - a * a),
                200.0 * (b - a * a),
            ];
            (f, g, vec![], vec![])
        },
    };
    let r = solve_sqp(&p, &[-1.2, 1.0], &SqpSettings::default()).unwrap();
    assert_eq!(r.status, SqpStatus::Solved, "{r:?}");
    assert!(
        (r.x[0] - 1.0).abs() < 1e-4 && (r.x[1] - 1.0).abs() < 1e-4,
        "{:?}",
        r.x
    );
}

#[test]
fn hock_schittkowski_21_active_linear_constraint() {
    // min 0.01 x1^2 + x2^2 - 100 s.t. 10 x1 - x2 >= 10, 2 <= x1 <= 50, -50 <= x2 <= 50.
    // Optimum x = (2, 0), f = -99.96.
    let p = Closure {
        n: 2,
        m: 5,
        f: |x: &[f64]| {
            let f = 0.01 * x[0] * x[0] + x[1] * x[1] - 100.0;
            let g = vec![0.02 * x[0], 2.0 * x[1]];
            let c = vec![
                10.0 - 10.0 * x[0] + x[1],
                2.0 - x[0],
                x[0] - 50.0,
                -50.0 - x[1],
                x[1] - 50.0,
            ];
            let j = vec![
                vec![-10.0, 1.0],
                vec![-1.0, 0.0],
                vec![1.0, 0.0],
                vec![0.0, -1.0],
                vec![0.0, 1.0],
            ];
            (f, g, c, j)
        },
    };
    let r = solve_sqp(&p, &[-1.0, -1.0], &SqpSettings::default()).unwrap();
    assert_eq!(r.status, SqpStatus::Solved, "{r:?}");
    assert!((r.objective + 99.96).abs() < 1e-6, "{}", r.objective);
    assert!(
        (r.x[0] - 2.0).abs() < 1e-6 && r.x[1].abs() < 1e-6,
        "{:?}",
        r.x
    );
}

#[test]
fn nonlinear_constraint_on_the_circle() {
    // min x1 + x2 s.t. x1^2 + x2^2 <= 2: optimum (-1, -1), multiplier 1/2.
    let p = Closure {
        n: 2,
        m: 1,
        f: |x: &[f64]| {
            (
                x[0] + x[1],
                vec![1.0, 1.0],
                vec![x[0] * x[0] + x[1] * x[1] - 2.0],
                vec![vec![2.0 * x[0], 2.0 * x[1]]],
            )
        },
    };
    let r = solve_sqp(&p, &[0.5, 0.0], &SqpSettings::default()).unwrap();
    assert_eq!(r.status, SqpStatus::Solved, "{r:?}");
    assert!(
        (r.x[0] + 1.0).abs() < 1e-5 && (r.x[1] + 1.0).abs() < 1e-5,
        "{:?}",
        r.x
    );
    assert!((r.multipliers[0] - 0.5).abs() < 1e-3, "{:?}", r.multipliers);
}

#[test]
fn an_impossible_constraint_ends_infeasible_and_names_it() {
    // x^2 + 1 <= 0 cannot hold; x <= 3 can.
    let p = Closure {
        n: 1,
        m: 2,
        f: |x: &[f64]| {
            (
                (x[0] - 5.0).powi(2),
                vec![2.0 * (x[0] - 5.0)],
                vec![x[0] - 3.0, x[0] * x[0] + 1.0],
                vec![vec![1.0], vec![2.0 * x[0]]],
            )
        },
    };
    let r = solve_sqp(&p, &[2.0], &SqpSettings::default()).unwrap();
    match &r.status {
        SqpStatus::Infeasible {
            constraint,
            violation,
        } => {
            assert_eq!(constraint, "c1");
            assert!((violation - 1.0).abs() < 1e-3, "{violation}");
        }
        other => panic!("expected infeasible, got {other:?}"),
    }
}

#[test]
fn a_violation_that_stops_falling_ends_infeasible_without_waiting_for_the_limit() {
    // x1^2 + 1 <= 0 cannot hold, and its violation is least at x1 = 0; the objective -x0
    // keeps every step at the trust region's length, so only the stall test can end it (near
    // the least violation, within the test's share).
    let p = Closure {
        n: 2,
        m: 1,
        f: |x: &[f64]| {
            (
                -x[0],
                vec![-1.0, 0.0],
                vec![x[1] * x[1] + 1.0],
                vec![vec![0.0, 2.0 * x[1]]],
            )
        },
    };
    let settings = SqpSettings {
        max_iterations: 200,
        ..SqpSettings::default()
    };
    let r = solve_sqp(&p, &[0.0, 2.0], &settings).unwrap();
    assert!(
        matches!(&r.status, SqpStatus::Infeasible { constraint, violation }
            if constraint == "c0" && (violation - 1.0).abs() < 0.01),
        "{r:?}"
    );
    assert!(r.iterations <= 30, "{} iterations", r.iterations);
    let without = SqpSettings {
        stall_iterations: 0,
        ..settings
    };
    let r = solve_sqp(&p, &[0.0, 2.0], &without).unwrap();
    assert_eq!(r.status, SqpStatus::MaxIterations, "{r:?}");
}

#[test]
fn the_iteration_limit_is_a_status_not_a_crash() {
    let p = Closure {
        n: 2,
        m: 0,
        f: |x: &[f64]| {
            let (a, b) = (x[0], x[1]);
            (
                (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2),
                vec![
                    -2.0 * (1.0 - a) - 400.0 * a * (b - a * a),
                    200.0 * (b - a * a),
                ],
                vec![],
                vec![],
            )
        },
    };
    let r = solve_sqp(
        &p,
        &[-1.2, 1.0],
        &SqpSettings {
            max_iterations: 2,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(r.status, SqpStatus::MaxIterations);
    assert_eq!(r.iterations, 2);
}

#[test]
fn a_problem_that_cannot_be_evaluated_is_a_numerical_error_status() {
    let p = Closure {
        n: 1,
        m: 0,
        f: |_x: &[f64]| (f64::NAN, vec![0.0], vec![], vec![]),
    };
    let r = solve_sqp(&p, &[0.0], &SqpSettings::default()).unwrap();
    assert!(matches!(r.status, SqpStatus::NumericalError(_)));
    assert!(solve_sqp(
        &p,
        &[0.0],
        &SqpSettings {
            max_step: -1.0,
            ..Default::default()
        }
    )
    .is_err());
}

/// A badly scaled linear least-squares problem under a binding linear constraint, given with
/// its residuals' Jacobian: r_i = s_i (x_i - 1), s_i = 10^(i/3), i = 0..9, subject to
/// sum x_i <= 5. The optimum is analytic: x_i = 1 - lambda / (2 s_i^2) with lambda =
/// 5 / sum 1 / (2 s_i^2). The Gauss-Newton start is the exact Hessian, so the SQP takes Newton
/// steps from the first iteration; BFGS from the identity must learn the four decades of
/// curvature first.
#[test]
fn least_squares_structure_reaches_the_constrained_optimum_sooner() {
    const N: usize = 10;
    let scale = |i: usize| 10f64.powf(i as f64 / 3.0);
    struct LeastSquares<S: Fn(usize) -> f64> {
        structured: bool,
        scale: S,
    }
    impl<S: Fn(usize) -> f64> NonlinearProgram for LeastSquares<S> {
        fn variable_count(&self) -> usize {
            N
        }
        fn constraint_count(&self) -> usize {
            1
        }
        fn evaluate(&self, x: &[f64], with_gradients: bool) -> Evaluation {
            let r: Vec<f64> = (0..N).map(|i| (self.scale)(i) * (x[i] - 1.0)).collect();
            let mut e = Evaluation {
                objective: r.iter().map(|v| v * v).sum(),
                constraints: vec![x.iter().sum::<f64>() - 5.0],
                ..Default::default()
            };
            if with_gradients {
                e.objective_gradient = (0..N).map(|i| 2.0 * r[i] * (self.scale)(i)).collect();
                e.jacobian = vec![1.0; N];
                if self.structured {
                    let mut jr = vec![0.0; N * N];
                    for i in 0..N {
                        jr[i * N + i] = (self.scale)(i);
                    }
                    e.residual_jacobian = jr;
                }
            }
            e
        }
        fn constraint_name(&self, _i: usize) -> String {
            "sum".into()
        }
    }
    // A trust box wide enough for the Newton step (x_0 moves by about 3.9).
    let settings = SqpSettings {
        max_step: 10.0,
        ..SqpSettings::default()
    };
    let x0 = [0.0; N];
    let plain = LeastSquares {
        structured: false,
        scale,
    };
    let gn = LeastSquares {
        structured: true,
        scale,
    };
    let plain = solve_sqp(&plain, &x0, &settings).unwrap();
    let gn = solve_sqp(&gn, &x0, &settings).unwrap();
    let lambda = 5.0 / (0..N).map(|i| 0.5 / scale(i).powi(2)).sum::<f64>();
    for r in [&plain, &gn] {
        assert_eq!(r.status, SqpStatus::Solved, "{r:?}");
        for i in 0..N {
            let exact = 1.0 - lambda / (2.0 * scale(i).powi(2));
            assert!(
                (r.x[i] - exact).abs() < 1e-5,
                "x[{i}] {} vs {exact}: {r:?}",
                r.x[i]
            );
        }
    }
    assert!(
        gn.iterations <= 3 && gn.iterations < plain.iterations,
        "Gauss-Newton start: {} iterations, identity start: {}",
        gn.iterations,
        plain.iterations
    );
}
