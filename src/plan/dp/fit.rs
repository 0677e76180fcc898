//! Motions through postures: the least-squares polynomial through a path of postures, a path
//! through key frames, and the postures of a motion at given times.

use super::*;

pub(super) fn combine(f: impl FnMut(usize) -> f64) -> Posture {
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
pub(super) fn retimed(path: &[Posture], times_s: &[f64], a: &Posture) -> Vec<Posture> {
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
pub(super) fn postures_of(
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
