//! Unit tests of [`super`] (motion).

use super::*;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

const DURATIONS_S: [f64; 3] = [0.4, 1.3, 4.0];

fn random_motion(rng: &mut SmallRng, duration_s: f64, jerk_free_end: bool) -> Motion {
    let basis = MotionBasis::new(duration_s, jerk_free_end).unwrap();
    let initial = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
    let final_ = std::array::from_fn(|_| rng.random_range(-1.5..1.5));
    let params = (0..basis.param_count())
        .map(|_| rng.random_range(-1.0..1.0))
        .collect();
    Motion::new(basis, initial, final_, params).unwrap()
}

fn for_each_case(mut f: impl FnMut(&Motion)) {
    let mut rng = SmallRng::seed_from_u64(19940271);
    for jerk_free_end in [false, true] {
        for &duration in &DURATIONS_S {
            for _ in 0..20 {
                f(&random_motion(&mut rng, duration, jerk_free_end));
            }
        }
    }
}

/// Evaluates `sum_i a_i s^i` and its first three time derivatives.
fn eval_monomials(
    a: &[f64; MONOMIAL_COUNT],
    t_s: f64,
    duration_s: f64,
) -> [f64; DERIVATIVE_ORDERS] {
    let s = t_s / duration_s;
    let mut out = [0.0; DERIVATIVE_ORDERS];
    for (order, o) in out.iter_mut().enumerate() {
        let mut sum = 0.0;
        for (i, ai) in a.iter().enumerate().skip(order) {
            let falling: f64 = (0..order).map(|r| (i - r) as f64).product();
            sum += ai * falling * s.powi((i - order) as i32);
        }
        *o = sum / duration_s.powi(order as i32);
    }
    out
}

#[test]
fn parameter_counts() {
    let b = MotionBasis::new(1.0, false).unwrap();
    assert_eq!((b.params_per_joint(), b.param_count()), (4, 20));
    let b = MotionBasis::new(1.0, true).unwrap();
    assert_eq!((b.params_per_joint(), b.param_count()), (3, 15));
    assert_eq!(b.param_index(2, 1), 7);
}

#[test]
fn boundary_conditions_hold_for_random_params() {
    for_each_case(|m| {
        let t_end = m.basis().duration_s();
        let start = m.sample_at(0.0);
        let end = m.sample_at(t_end);
        for j in 0..JOINT_COUNT {
            assert!(
                (start[j].q - m.initial()[j]).abs() < 1e-12,
                "q(0) joint {j}"
            );
            assert!(start[j].qd.abs() < 1e-12, "qd(0) joint {j}");
            assert!((end[j].q - m.final_()[j]).abs() < 1e-12, "q(T) joint {j}");
            assert!(end[j].qd.abs() < 1e-12, "qd(T) joint {j}");
            assert!(end[j].qdd.abs() < 1e-12, "qdd(T) joint {j}");
            if m.basis().jerk_free_end() {
                assert!(end[j].qddd.abs() < 1e-12, "qddd(T) joint {j}");
            }
        }
    });
}

#[test]
fn unconstrained_end_derivatives_are_generic() {
    // The conditions are exactly the stated ones: qdd(0) and (without the option) qddd(T)
    // are free.
    let mut rng = SmallRng::seed_from_u64(7);
    let m = random_motion(&mut rng, 1.0, false);
    assert!(m.sample_at(0.0).iter().all(|x| x.qdd.abs() > 1e-6));
    assert!(m.jerk_at(1.0).iter().all(|x| x.abs() > 1e-6));
}

#[test]
fn derivatives_match_central_differences() {
    for_each_case(|m| {
        let t_end = m.basis().duration_s();
        let h = 1e-5 * t_end;
        for i in 1..20 {
            let t = t_end * i as f64 / 20.0;
            let (lo, mid, hi) = (m.sample_at(t - h), m.sample_at(t), m.sample_at(t + h));
            for j in 0..JOINT_COUNT {
                let (a, b, c) = (lo[j].as_array(), mid[j].as_array(), hi[j].as_array());
                for order in 1..DERIVATIVE_ORDERS {
                    let fd = (c[order - 1] - a[order - 1]) / (2.0 * h);
                    // derivatives of order n scale like T^-n
                    let tol =
                        1e-6 * (1.0 + b[order].abs()) * 100.0 / t_end.powi(order as i32).min(1.0);
                    assert!(
                        (fd - b[order]).abs() < tol,
                        "order {order} joint {j} t {t}: fd {fd} vs {}",
                        b[order]
                    );
                }
            }
        }
    });
}

#[test]
fn degree_is_exactly_eight_and_monomials_match_state() {
    for_each_case(|m| {
        let t_end = m.basis().duration_s();
        let coeffs = m.monomial_coefficients();
        let n = m.basis().params_per_joint();
        for (j, a) in coeffs.iter().enumerate() {
            // Only the highest basis function reaches s^8: a_8 = c * p_{n-1}.
            assert!(a[8].abs() > 1e-3 * m.joint_params(j)[n - 1].abs().max(1e-300));
            assert!(a[8] != 0.0);
        }
        for i in 0..=16 {
            let t = t_end * i as f64 / 16.0;
            let sample = m.sample_at(t);
            for j in 0..JOINT_COUNT {
                let mono = eval_monomials(&coeffs[j], t, t_end);
                let exact = sample[j].as_array();
                for order in 0..DERIVATIVE_ORDERS {
                    // rounding of the monomial sum: ~eps * sum_i |a_i| i^n / T^n
                    let size: f64 = coeffs[j]
                        .iter()
                        .enumerate()
                        .map(|(i, ai)| ai.abs() * (i as f64).powi(order as i32))
                        .sum();
                    let tol = 1e-13 * size / t_end.powi(order as i32) + 1e-12;
                    assert!(
                        (mono[order] - exact[order]).abs() < tol,
                        "order {order} joint {j} t {t} T {t_end}: {} vs {}",
                        mono[order],
                        exact[order]
                    );
                }
            }
        }
        let (q, qd, qdd) = m.state_at(0.37 * t_end);
        let jerk = m.jerk_at(0.37 * t_end);
        for j in 0..JOINT_COUNT {
            let mono = eval_monomials(&coeffs[j], 0.37 * t_end, t_end);
            assert!((mono[0] - q[j]).abs() < 1e-9 && (mono[1] - qd[j]).abs() < 1e-8);
            assert!((mono[2] - qdd[j]).abs() < 1e-7 * (1.0 + qdd[j].abs()));
            assert!((mono[3] - jerk[j]).abs() < 1e-7 * (1.0 + jerk[j].abs()));
        }
    });
}

#[test]
fn leading_coefficient_is_analytic() {
    // P_k^(a,b)(2s-1) has leading coefficient C(2k+a+b, k) in s, so s^2 (-s)^3 * 560 s^3 and
    // s^2 s^4 * 120 s^2 are the top terms of the raw phi_3 (a = 6) and phi_2 (a = 8).
    for (jerk_free_end, top, lead) in [(false, 3, -560.0), (true, 2, 120.0)] {
        let b = MotionBasis::new(1.0, jerk_free_end).unwrap();
        let mut p = vec![0.0; b.params_per_joint()];
        p[top] = 1.0;
        let a = b.joint_monomial_coefficients(0.0, 0.0, &p);
        assert!((a[8] - lead * b.basis_scales()[top]).abs() < 1e-9 * a[8].abs());
    }
}

#[test]
fn sensitivities_equal_finite_differences() {
    let mut rng = SmallRng::seed_from_u64(42);
    for jerk_free_end in [false, true] {
        let m = random_motion(&mut rng, 1.3, jerk_free_end);
        let n = m.basis().params_per_joint();
        let eps = 1e-6;
        for &t in &[0.0, 0.21, 0.65, 1.1, 1.3] {
            let base = m.sample_at(t);
            let bv = m.basis_at(t);
            for idx in 0..m.basis().param_count() {
                let mut p = m.params().to_vec();
                p[idx] += eps;
                let mut pert = m.clone();
                pert.set_params(&p).unwrap();
                let s = pert.sample_at(t);
                let (joint, k) = (idx / n, idx % n);
                assert_eq!(m.basis().param_index(joint, k), idx);
                for j in 0..JOINT_COUNT {
                    let (a, b) = (base[j].as_array(), s[j].as_array());
                    for order in 0..DERIVATIVE_ORDERS {
                        let fd = (b[order] - a[order]) / eps;
                        let expected = if j == joint { bv.phi[order][k] } else { 0.0 };
                        let tol = 1e-6 * (1.0 + expected.abs() + a[order].abs());
                        assert!(
                            (fd - expected).abs() < tol,
                            "t {t} param {idx} joint {j} order {order}: {fd} vs {expected}"
                        );
                    }
                }
            }
        }
        // unused columns are zero
        if jerk_free_end {
            assert!(m.basis_at(0.5).phi.iter().all(|row| row[3] == 0.0));
        }
    }
}

#[test]
fn zero_params_give_the_minimum_degree_blend() {
    for jerk_free_end in [false, true] {
        let basis = MotionBasis::new(2.0, jerk_free_end).unwrap();
        let initial = [0.1, -0.2, 0.3, 0.9, 1.2];
        let final_ = [-0.05, 0.4, 1.1, 0.0, 1.6];
        let m = Motion::blend(basis, initial, final_).unwrap();
        assert_eq!(m.params(), vec![0.0; basis.param_count()].as_slice());
        for i in 0..=40 {
            let t = 2.0 * i as f64 / 40.0;
            let s: f64 = t / 2.0;
            let h = if jerk_free_end {
                10.0 * s.powi(2) - 20.0 * s.powi(3) + 15.0 * s.powi(4) - 4.0 * s.powi(5)
            } else {
                6.0 * s.powi(2) - 8.0 * s.powi(3) + 3.0 * s.powi(4)
            };
            let (q, _, _) = m.state_at(t);
            for j in 0..JOINT_COUNT {
                assert!((q[j] - (initial[j] + (final_[j] - initial[j]) * h)).abs() < 1e-14);
            }
        }
        let degree = if jerk_free_end { 5 } else { 4 };
        for a in m.monomial_coefficients() {
            assert!(a[degree] != 0.0);
            assert!(a[degree + 1..].iter().all(|&c| c == 0.0));
        }
    }
}

#[test]
fn invalid_duration_is_an_error() {
    for d in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match MotionBasis::new(d, false) {
            Err(Error::OutOfRange { field, .. }) => assert_eq!(field, "duration_s"),
            other => panic!("duration {d}: expected OutOfRange, got {other:?}"),
        }
    }
    let basis = MotionBasis::new(1.0, false).unwrap();
    assert!(Motion::new(basis, [0.0; 5], [0.0; 5], vec![0.0; 15]).is_err());
    assert!(Motion::new(
        basis,
        [f64::NAN, 0.0, 0.0, 0.0, 0.0],
        [0.0; 5],
        vec![0.0; 20]
    )
    .is_err());
    let mut m = Motion::blend(basis, [0.0; 5], [1.0; 5]).unwrap();
    let mut bad = vec![0.0; 20];
    bad[3] = f64::INFINITY;
    assert!(m.set_params(&bad).is_err());
    assert_eq!(m.params(), vec![0.0; 20].as_slice());
}

#[test]
fn basis_functions_have_unit_max() {
    for jerk_free_end in [false, true] {
        let b = MotionBasis::new(1.0, jerk_free_end).unwrap();
        let n = b.params_per_joint();
        let mut max = [0.0f64; MAX_PARAMS_PER_JOINT];
        for i in 0..=100_000 {
            let v = b.basis_at(i as f64 / 100_000.0);
            for (m, f) in max.iter_mut().zip(&v.phi[0]).take(n) {
                *m = m.max(f.abs());
            }
        }
        for (k, m) in max.iter().enumerate().take(n) {
            assert!(*m <= 1.0 + 1e-12 && *m > 1.0 - 1e-8, "phi_{k} max {m}");
        }
    }
}

/// Gram matrix `integral_0^1 f_k f_l ds` by composite Simpson; condition number from the
/// symmetric eigenvalues.
fn gram_condition(n: usize, f: impl Fn(usize, f64) -> f64) -> f64 {
    const INTERVALS: usize = 4000;
    let mut g = nalgebra::DMatrix::<f64>::zeros(n, n);
    for i in 0..=INTERVALS {
        let s = i as f64 / INTERVALS as f64;
        let w = if i == 0 || i == INTERVALS {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let w = w / (3.0 * INTERVALS as f64);
        let v: Vec<f64> = (0..n).map(|k| f(k, s)).collect();
        for k in 0..n {
            for l in 0..n {
                g[(k, l)] += w * v[k] * v[l];
            }
        }
    }
    let e = nalgebra::SymmetricEigen::new(g).eigenvalues;
    e.max() / e.min()
}

#[test]
fn gram_matrix_is_well_conditioned() {
    for jerk_free_end in [false, true] {
        let b = MotionBasis::new(1.0, jerk_free_end).unwrap();
        let n = b.params_per_joint();
        let cond = gram_condition(n, |k, s| b.basis_at(s).phi[0][k]);
        // For comparison: the same envelope times plain powers s^k, each scaled to unit max.
        let m = b.envelope_power() as i32;
        let power = |k: usize, s: f64| s * s * (1.0 - s).powi(m) * s.powi(k as i32);
        let power_max: Vec<f64> = (0..n)
            .map(|k| {
                (0..=10_000)
                    .map(|i| power(k, i as f64 / 1e4))
                    .fold(0.0, f64::max)
            })
            .collect();
        let cond_power = gram_condition(n, |k, s| power(k, s) / power_max[k]);
        println!(
            "jerk_free_end={jerk_free_end}: Gram condition number {cond:.2} (Jacobi), {cond_power:.1} (plain powers)"
        );
        // measured: 1.17 (4 per joint), 1.09 (3 per joint, jerk-free end); the Gram matrix is
        // diagonal (Jacobi orthogonality), so this is the spread of its diagonal entries.
        assert!(cond < 1.5, "condition number {cond}");
        assert!(cond < cond_power);
    }
}

#[test]
fn motion_is_held_outside_the_interval() {
    let basis = MotionBasis::new(1.0, false).unwrap();
    let params: Vec<f64> = (0..20).map(|i| 0.1 * i as f64 - 1.0).collect();
    let m = Motion::new(basis, [0.1; 5], [0.7; 5], params).unwrap();
    for (t, q) in [(-0.5, 0.1), (1.5, 0.7)] {
        for x in m.sample_at(t) {
            assert_eq!(x.as_array(), [q, 0.0, 0.0, 0.0]);
        }
    }
}

#[test]
fn frame_times_are_equally_spaced_and_inclusive() {
    let t = frame_times(1.7, 6);
    assert_eq!(t.len(), 6);
    assert_eq!(t[0], 0.0);
    assert_eq!(t[5], 1.7);
    for w in t.windows(2) {
        assert!((w[1] - w[0] - 0.34).abs() < 1e-15);
    }
    assert_eq!(frame_times(3.0, 2), vec![0.0, 3.0]);
    assert_eq!(frame_times(3.0, 1), vec![0.0]);
    assert!(frame_times(3.0, 0).is_empty());
}
