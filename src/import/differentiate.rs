//! Angles, velocities, accelerations and jerks of sampled joint angles at any time, by local
//! polynomial interpolation: the polynomial of degree [`STENCIL`] - 1 through the [`STENCIL`]
//! samples nearest the time, differentiated there. Its weights come from Fornberg's recursion
//! (B. Fornberg 1988, "Generation of finite difference formulas on arbitrarily spaced grids",
//! Math. Comp. 51:699-706), so the samples need not be evenly spaced.
//!
//! Accuracy, for samples `h` apart of a smooth curve q: at a sample three or more from the
//! ends the stencil is centred (the 7-point central differences), with errors
//! `h^6 q^(7) / 140` (velocity), `h^6 q^(8) / 560` (acceleration) and `7 h^4 q^(7) / 120`
//! (jerk); between samples and near the ends, where the stencil is off-centre, the
//! velocity's error is of order `h^6`, the acceleration's `h^5` and the jerk's `h^4`. A
//! polynomial of degree 6 or less is reproduced exactly. On liftsim's default plan (60 frames,
//! h = 20 ms) exported as plan.sto and read back, the accelerations are within 5e-3 rad/s^2
//! and the torques within 0.04 N m (1.5e-4 of each joint's largest), the largest at the two
//! end frames; 5 points would leave 3 N m there. The price of the wider stencil is noise: the
//! k-th derivative amplifies noise by about `1/h^k` (a few times more at the ends), so filter
//! noisy data first ([`super::filter`]).

use crate::body::JOINT_COUNT;
use crate::plan::problem::FrameState;

/// Number of samples each local polynomial passes through (its degree is one less).
pub const STENCIL: usize = 7;

/// The weights of the samples at `x` [s] for the value and the first three derivatives of the
/// interpolating polynomial at `z` [s]: `w[k][i]` multiplies sample `i` in the k-th derivative
/// [1/s^k]. Fornberg's recursion, on times centred at `z` and scaled by `scale` [s] for
/// round-off.
fn fornberg_weights(z: f64, x: &[f64; STENCIL], scale: f64) -> [[f64; STENCIL]; 4] {
    let u: [f64; STENCIL] = std::array::from_fn(|i| (x[i] - z) / scale);
    let mut c = [[0.0; STENCIL]; 4];
    c[0][0] = 1.0;
    let mut c1 = 1.0;
    let mut c4 = u[0];
    for i in 1..STENCIL {
        let top = i.min(3);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = u[i];
        for j in 0..i {
            let c3 = u[i] - u[j];
            c2 *= c3;
            if j == i - 1 {
                for k in (1..=top).rev() {
                    c[k][i] = c1 * (k as f64 * c[k - 1][i - 1] - c5 * c[k][i - 1]) / c2;
                }
                c[0][i] = -c1 * c5 * c[0][i - 1] / c2;
            }
            for k in (1..=top).rev() {
                c[k][j] = (c4 * c[k][j] - k as f64 * c[k - 1][j]) / c3;
            }
            c[0][j] = c4 * c[0][j] / c3;
        }
        c1 = c2;
    }
    for (k, row) in c.iter_mut().enumerate() {
        let f = scale.powi(-(k as i32));
        row.iter_mut().for_each(|w| *w *= f);
    }
    c
}

/// Index of the first sample of the stencil for time `t`: the [`STENCIL`] samples nearest it,
/// centred on the nearest where the ends allow. `times` holds at least [`STENCIL`] samples.
fn stencil_start(times: &[f64], t: f64) -> usize {
    let n = times.len();
    let after = times.partition_point(|&x| x < t).min(n - 1);
    let nearest = if after > 0 && (t - times[after - 1]) <= (times[after] - t) {
        after - 1
    } else {
        after
    };
    nearest.saturating_sub(STENCIL / 2).min(n - STENCIL)
}

/// The state (angle, velocity, acceleration, jerk per joint) at each time of `at` [s] of the
/// joint angles `q` [rad] sampled at `times` [s] (strictly increasing, at least [`STENCIL`]).
pub fn states_at(times: &[f64], q: &[[f64; JOINT_COUNT]], at: &[f64]) -> Vec<FrameState> {
    let scale = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    at.iter()
        .map(|&t| {
            let s = stencil_start(times, t);
            let x: [f64; STENCIL] = std::array::from_fn(|i| times[s + i]);
            let w = fornberg_weights(t, &x, scale);
            let mut state = [[0.0; JOINT_COUNT]; 4];
            for (k, wk) in w.iter().enumerate() {
                for j in 0..JOINT_COUNT {
                    state[k][j] = (0..STENCIL).map(|i| wk[i] * q[s + i][j]).sum();
                }
            }
            state
        })
        .collect()
}

/// Values sampled at `times` [s], read at `t` [s] by the local polynomial (values only).
pub fn values_at(times: &[f64], v: &[[f64; JOINT_COUNT]], at: &[f64]) -> Vec<[f64; JOINT_COUNT]> {
    states_at(times, v, at).into_iter().map(|s| s[0]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(c: &[f64], t: f64, d: usize) -> f64 {
        // d-th derivative of sum c_i t^i.
        c.iter()
            .enumerate()
            .filter(|(i, _)| *i >= d)
            .map(|(i, a)| {
                let f: f64 = (0..d).map(|m| (i - m) as f64).product();
                a * f * t.powi((i - d) as i32)
            })
            .sum()
    }

    #[test]
    fn sextics_are_exact_on_uneven_samples() {
        let c = [0.3, -1.2, 2.5, 0.7, -1.9, 0.4, -0.8];
        let times: Vec<f64> = (0..12)
            .map(|i| 0.1 * i as f64 + 0.013 * (i as f64).sin())
            .collect();
        let q: Vec<[f64; 5]> = times.iter().map(|&t| [poly(&c, t, 0); 5]).collect();
        let at = [0.0, 0.037, 0.55, 1.04, times[11]];
        for (t, s) in at.iter().zip(states_at(&times, &q, &at)) {
            for d in 0..4 {
                let want = poly(&c, *t, d);
                assert!(
                    (s[d][2] - want).abs() < 1e-8 * (1.0 + want.abs()),
                    "d{d} at {t}: {} vs {want}",
                    s[d][2]
                );
            }
        }
    }

    #[test]
    fn central_acceleration_converges_at_sixth_order() {
        // sin at samples h apart: halving h divides the centred acceleration error by 64.
        let err = |h: f64| {
            let times: Vec<f64> = (0..=(2.0 / h).round() as usize)
                .map(|i| i as f64 * h)
                .collect();
            let q: Vec<[f64; 5]> = times.iter().map(|&t| [t.sin(); 5]).collect();
            let s = states_at(&times, &q, &[1.0]);
            (s[0][2][0] + 1f64.sin()).abs()
        };
        let ratio = err(0.2) / err(0.1);
        assert!((ratio - 64.0).abs() < 3.0, "{ratio}");
        // The bound of the module notes: h^6 q^(8) / 560.
        let bound = 0.1f64.powi(6) * 1f64.sin() / 560.0;
        assert!(err(0.1) <= 1.01 * bound, "{} > {bound}", err(0.1));
    }

    #[test]
    fn stencils_stay_inside_the_samples() {
        let times: Vec<f64> = (0..10).map(|i| i as f64).collect();
        assert_eq!(stencil_start(&times, -1.0), 0);
        assert_eq!(stencil_start(&times, 0.0), 0);
        assert_eq!(stencil_start(&times, 4.0), 1);
        assert_eq!(stencil_start(&times, 4.6), 2);
        assert_eq!(stencil_start(&times, 9.0), 3);
        assert_eq!(stencil_start(&times, 12.0), 3);
    }
}
