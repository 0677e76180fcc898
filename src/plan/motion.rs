//! The motion generator: every joint angle is an 8th-order polynomial in time (Hsiang & Ayoub
//! 1994), with its boundary conditions eliminated analytically.
//!
//! # The polynomial
//!
//! On `0 <= t <= T` each joint angle `theta(t)` (rad) is a polynomial of degree 8 with
//!
//! ```text
//! theta(0) = theta_I,  theta(T) = theta_F,  theta'(0) = 0,  theta'(T) = 0,  theta''(T) = 0
//! ```
//!
//! and, with the option [`MotionBasis::jerk_free_end`], also `theta'''(T) = 0`. Five (six)
//! linear conditions on nine coefficients leave **four (three) free parameters per joint**,
//! 20 (15) for the five joints.
//!
//! # The basis
//!
//! In normalised time `s = t / T` in `[0, 1]`:
//!
//! ```text
//! theta(s) = theta_I + (theta_F - theta_I) h(s) + sum_k p_k phi_k(s)
//! ```
//!
//! - `h` is the lowest-degree polynomial that meets the boundary conditions with unit
//!   excursion: `h(s) = 6 s^2 - 8 s^3 + 3 s^4` (degree 4, `h' = 12 s (1-s)^2`), or with the
//!   option `h(s) = 10 s^2 - 20 s^3 + 15 s^4 - 4 s^5` (degree 5, `h' = 20 s (1-s)^3`).
//! - `phi_k(s) = c_k s^2 (1-s)^3 P_k^(6,4)(2s-1)`, `k = 0..3`, or with the option
//!   `phi_k(s) = c_k s^2 (1-s)^4 P_k^(8,4)(2s-1)`, `k = 0..2`, where `P_k^(a,b)` is the Jacobi
//!   polynomial of degree `k` (standard normalisation, evaluated from its explicit formula).
//!   The factor `s^2` makes `phi_k(0) = phi_k'(0) = 0`, the factor `(1-s)^3` (`(1-s)^4`) makes
//!   the value and first two (three) derivatives vanish at `s = 1`, so every parameter vector
//!   meets the boundary conditions exactly. The highest `phi_k`
//!   has degree exactly 8, so the total degree is 8 whenever its parameter is non-zero.
//! - **Normalisation:** `c_k > 0` is chosen so that `max |phi_k(s)| = 1` on `[0, 1]`. A
//!   parameter `p_k` (rad) is then the largest deviation, in rad, that this basis function alone
//!   adds to the minimum-degree blend: O(1) rad parameters mean O(1) rad deviations.
//!
//! Why this is well-conditioned: the monomials `s^i` are nearly linearly dependent on `[0, 1]`
//! (the Gram matrix of `1, s, ..., s^8` is the Hilbert matrix, condition number about 5e11), so
//! an optimiser working on raw polynomial coefficients sees a badly scaled problem. Here the
//! common envelope is absorbed into the orthogonality weight: with `x = 2s - 1`,
//! `(s^2 (1-s)^m)^2 = s^4 (1-s)^(2m)` is proportional to `(1-x)^(2m) (1+x)^4`, the Jacobi weight
//! for `alpha = 2m`, `beta = 4`. So `G_kl = integral_0^1 phi_k phi_l ds` is exactly diagonal, and
//! after the unit-max scaling its condition number is just the spread of the diagonal entries:
//! about 1.17 (about 1.09 with the jerk-free end), against about 3e4 (9e2) for the same envelope
//! times plain powers `s^k`, each scaled to unit max. Test `gram_matrix_is_well_conditioned`
//! prints these numbers and asserts that the Gram condition number is below 1.5.
//!
//! Values are evaluated in the factored form above (product rule), not from monomial
//! coefficients, so the boundary conditions hold to rounding at `t = 0` and `t = T`.
//!
//! # Outside `[0, T]`
//!
//! The motion is held: before `t = 0` the joint rests at `theta_I`, after `t = T` at `theta_F`,
//! with zero velocity, acceleration and jerk. At `t = 0` and `t = T` themselves the polynomial's
//! one-sided values are returned (without the option the jerk at `T` is generally non-zero).
//!
//! # Parameter layout
//!
//! The flat parameter vector of a [`Motion`] is joint-major: joint 0's (ankle's) `p_0..p_{n-1}`,
//! then joint 1's (knee's), and so on in the crate-wide joint order ankle, knee, hip, shoulder,
//! elbow; `n = params_per_joint()`. See [`MotionBasis::param_index`].

use std::sync::OnceLock;

use crate::body::joint::JOINT_COUNT;
use crate::{Error, Result};

/// Free parameters per joint without the jerk-free end (with it there are one fewer).
pub const MAX_PARAMS_PER_JOINT: usize = 4;

/// Degree of every joint polynomial.
pub const POLYNOMIAL_DEGREE: usize = 8;

/// Number of monomial coefficients `a_0..a_8` of a joint polynomial.
pub const MONOMIAL_COUNT: usize = POLYNOMIAL_DEGREE + 1;

/// Number of time-derivative orders evaluated: value, velocity, acceleration, jerk.
pub const DERIVATIVE_ORDERS: usize = 4;

/// The shape of the motion, shared by all joints: the lift's duration and the end conditions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionBasis {
    /// Duration `T` of the lift, s (finite, > 0).
    duration_s: f64,
    /// Whether the jerk also vanishes at `t = T`.
    jerk_free_end: bool,
}

/// Values of the basis at one time, with their time derivatives.
///
/// `blend[n]` is `d^n h / dt^n` in 1/s^n (`h` itself is dimensionless). It is also the
/// sensitivity of `d^n theta / dt^n` to `theta_F` (and `-blend[n]`, plus 1 for `n = 0`, that to
/// `theta_I`).
///
/// `phi[n][k]` is `d^n phi_k / dt^n` in 1/s^n: the derivative of `d^n theta / dt^n`
/// (rad/s^n) with respect to the parameter `p_k` (rad). The motion is linear in the parameters,
/// so these are exact sensitivities. Entries with `k >= params_per_joint` are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BasisValues {
    /// `d^n h / dt^n` for `n = 0..3`, 1/s^n.
    pub blend: [f64; DERIVATIVE_ORDERS],
    /// `[derivative order n][parameter k]`: `d^n phi_k / dt^n`, 1/s^n.
    pub phi: [[f64; MAX_PARAMS_PER_JOINT]; DERIVATIVE_ORDERS],
    /// Number of meaningful parameter columns (4, or 3 with the jerk-free end).
    pub params_per_joint: usize,
}

/// One joint's angle and its first three time derivatives at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSample {
    /// Angle, rad.
    pub q: f64,
    /// Angular velocity, rad/s.
    pub qd: f64,
    /// Angular acceleration, rad/s^2.
    pub qdd: f64,
    /// Angular jerk, rad/s^3.
    pub qddd: f64,
}

impl JointSample {
    /// `[q, qd, qdd, qddd]` in rad, rad/s, rad/s^2, rad/s^3.
    pub fn as_array(&self) -> [f64; DERIVATIVE_ORDERS] {
        [self.q, self.qd, self.qdd, self.qddd]
    }
}

/// The motion of all five joints: boundary postures and the free parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Duration and end conditions.
    basis: MotionBasis,
    /// Joint angles at `t = 0`, rad, joint order.
    initial: [f64; JOINT_COUNT],
    /// Joint angles at `t = T`, rad, joint order.
    final_: [f64; JOINT_COUNT],
    /// Free parameters, rad, joint-major (see the module documentation).
    params: Vec<f64>,
}

/// `frames` equally spaced times from 0 to `duration_s` inclusive, s.
///
/// The first time is exactly 0 and the last exactly `duration_s`. Meant for `frames >= 2`;
/// `frames == 1` gives `[0.0]` and `frames == 0` an empty vector.
pub fn frame_times(duration_s: f64, frames: usize) -> Vec<f64> {
    match frames {
        0 => Vec::new(),
        1 => vec![0.0],
        _ => {
            let last = frames - 1;
            (0..frames)
                .map(|i| {
                    if i == last {
                        duration_s
                    } else {
                        duration_s * i as f64 / last as f64
                    }
                })
                .collect()
        }
    }
}

impl MotionBasis {
    /// A basis for a lift lasting `duration_s` (s). `jerk_free_end` adds `theta'''(T) = 0`.
    ///
    /// Errors with [`Error::OutOfRange`] (field `duration_s`) unless the duration is finite
    /// and greater than 0.
    pub fn new(duration_s: f64, jerk_free_end: bool) -> Result<Self> {
        if !(duration_s.is_finite() && duration_s > 0.0) {
            return Err(Error::out_of_range(
                "duration_s",
                format!("{duration_s} s"),
                "the lift duration must be a finite number of seconds greater than 0",
            ));
        }
        Ok(MotionBasis {
            duration_s,
            jerk_free_end,
        })
    }

    /// Duration `T` of the lift, s.
    pub fn duration_s(&self) -> f64 {
        self.duration_s
    }

    /// Whether the jerk also vanishes at `t = T`.
    pub fn jerk_free_end(&self) -> bool {
        self.jerk_free_end
    }

    /// Free parameters per joint: 4, or 3 with the jerk-free end.
    pub fn params_per_joint(&self) -> usize {
        if self.jerk_free_end {
            MAX_PARAMS_PER_JOINT - 1
        } else {
            MAX_PARAMS_PER_JOINT
        }
    }

    /// Free parameters of all five joints: 20, or 15 with the jerk-free end.
    pub fn param_count(&self) -> usize {
        self.params_per_joint() * JOINT_COUNT
    }

    /// Index of joint `joint`'s parameter `k` in the flat, joint-major parameter vector.
    pub fn param_index(&self, joint: usize, k: usize) -> usize {
        joint * self.params_per_joint() + k
    }

    /// The scale factors `c_k` of the basis functions (dimensionless), chosen so that
    /// `max |phi_k| = 1` on `[0, 1]`; only the first `params_per_joint()` are meaningful.
    pub fn basis_scales(&self) -> [f64; MAX_PARAMS_PER_JOINT] {
        tables(self.jerk_free_end).scale
    }

    /// Normalised time `s = t / T` (dimensionless) for a time `t` in s; not clamped.
    pub fn normalised_time(&self, t_s: f64) -> f64 {
        t_s / self.duration_s
    }

    /// The blend `h`, the basis functions `phi_k` and their time derivatives at time `t_s` (s).
    /// Outside `[0, T]` the motion is held (see the module documentation).
    pub fn basis_at(&self, t_s: f64) -> BasisValues {
        let n = self.params_per_joint();
        let mut values = BasisValues {
            blend: [0.0; DERIVATIVE_ORDERS],
            phi: [[0.0; MAX_PARAMS_PER_JOINT]; DERIVATIVE_ORDERS],
            params_per_joint: n,
        };
        let s = self.normalised_time(t_s);
        if s < 0.0 {
            return values;
        }
        if s > 1.0 {
            values.blend[0] = 1.0;
            return values;
        }
        let scale = tables(self.jerk_free_end).scale;
        let inv_t = 1.0 / self.duration_s;
        // d^n/dt^n = T^-n d^n/ds^n
        let chain = [1.0, inv_t, inv_t * inv_t, inv_t * inv_t * inv_t];
        let h = blend_s_derivatives(self.jerk_free_end, s);
        for order in 0..DERIVATIVE_ORDERS {
            values.blend[order] = h[order] * chain[order];
        }
        for (k, c) in scale.iter().enumerate().take(n) {
            let raw = raw_phi_s_derivatives(self.envelope_power(), k, s);
            for order in 0..DERIVATIVE_ORDERS {
                values.phi[order][k] = c * raw[order] * chain[order];
            }
        }
        values
    }

    /// One joint's angle and derivatives at `t_s` (s), for the boundary angles `initial_rad`,
    /// `final_rad` (rad) and the joint's `params` (rad, `params_per_joint()` values).
    ///
    /// # Panics
    /// If `params.len() != self.params_per_joint()`.
    pub fn joint_at(
        &self,
        t_s: f64,
        initial_rad: f64,
        final_rad: f64,
        params: &[f64],
    ) -> JointSample {
        self.basis_at(t_s).joint(initial_rad, final_rad, params)
    }

    /// The nine coefficients `a_0..a_8` (rad) of one joint's polynomial in **normalised time**
    /// `s = t / T`: `theta = sum_i a_i s^i` for `0 <= s <= 1`. Arguments as in
    /// [`MotionBasis::joint_at`].
    ///
    /// # Panics
    /// If `params.len() != self.params_per_joint()`.
    pub fn joint_monomial_coefficients(
        &self,
        initial_rad: f64,
        final_rad: f64,
        params: &[f64],
    ) -> [f64; MONOMIAL_COUNT] {
        check_joint_params(self.params_per_joint(), params);
        let tab = tables(self.jerk_free_end);
        let delta = final_rad - initial_rad;
        let mut a = [0.0; MONOMIAL_COUNT];
        a[0] = initial_rad;
        for (i, ai) in a.iter_mut().enumerate() {
            *ai += delta * tab.blend_monomials[i];
            for (p, phi) in params.iter().zip(&tab.phi_monomials) {
                *ai += p * phi[i];
            }
        }
        a
    }

    /// Exponent of the `(1-s)` envelope factor: 3, or 4 with the jerk-free end.
    fn envelope_power(&self) -> u32 {
        if self.jerk_free_end {
            4
        } else {
            3
        }
    }
}

impl BasisValues {
    /// One joint's angle and derivatives from these basis values, for the boundary angles
    /// `initial_rad`, `final_rad` (rad) and the joint's `params` (rad).
    ///
    /// # Panics
    /// If `params.len() != self.params_per_joint`.
    pub fn joint(&self, initial_rad: f64, final_rad: f64, params: &[f64]) -> JointSample {
        check_joint_params(self.params_per_joint, params);
        let delta = final_rad - initial_rad;
        let mut out = [0.0; DERIVATIVE_ORDERS];
        // Written as a convex blend so that h = 0 and h = 1 give the end angles exactly.
        out[0] = initial_rad * (1.0 - self.blend[0]) + final_rad * self.blend[0];
        for (o, b) in out.iter_mut().zip(&self.blend).skip(1) {
            *o = delta * b;
        }
        for (o, phi) in out.iter_mut().zip(&self.phi) {
            *o += params.iter().zip(phi).map(|(p, f)| p * f).sum::<f64>();
        }
        JointSample {
            q: out[0],
            qd: out[1],
            qdd: out[2],
            qddd: out[3],
        }
    }
}

impl Motion {
    /// A motion from the boundary postures `initial` (t = 0) and `final_` (t = T), rad in joint
    /// order, and the flat, joint-major parameter vector `params` (rad, `basis.param_count()`
    /// values).
    ///
    /// Errors with [`Error::OutOfRange`] on a wrong parameter count or a non-finite value.
    pub fn new(
        basis: MotionBasis,
        initial: [f64; JOINT_COUNT],
        final_: [f64; JOINT_COUNT],
        params: Vec<f64>,
    ) -> Result<Self> {
        check_finite("initial", &initial)?;
        check_finite("final", &final_)?;
        let mut motion = Motion {
            basis,
            initial,
            final_,
            params: Vec::new(),
        };
        motion.set_params(&params)?;
        Ok(motion)
    }

    /// The minimum-degree motion (all parameters zero) between the two postures (rad).
    ///
    /// Errors with [`Error::OutOfRange`] on a non-finite angle.
    pub fn blend(
        basis: MotionBasis,
        initial: [f64; JOINT_COUNT],
        final_: [f64; JOINT_COUNT],
    ) -> Result<Self> {
        Motion::new(basis, initial, final_, vec![0.0; basis.param_count()])
    }

    /// Duration and end conditions.
    pub fn basis(&self) -> &MotionBasis {
        &self.basis
    }

    /// Joint angles at `t = 0`, rad, joint order.
    pub fn initial(&self) -> &[f64; JOINT_COUNT] {
        &self.initial
    }

    /// Joint angles at `t = T`, rad, joint order.
    pub fn final_(&self) -> &[f64; JOINT_COUNT] {
        &self.final_
    }

    /// The flat, joint-major parameter vector, rad.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The parameters of joint `joint` (index in joint order), rad.
    ///
    /// # Panics
    /// If `joint >= JOINT_COUNT`.
    pub fn joint_params(&self, joint: usize) -> &[f64] {
        let n = self.basis.params_per_joint();
        &self.params[joint * n..(joint + 1) * n]
    }

    /// Replaces the parameters (rad, flat and joint-major).
    ///
    /// Errors with [`Error::OutOfRange`] on a wrong count or a non-finite value; the motion is
    /// then unchanged.
    pub fn set_params(&mut self, params: &[f64]) -> Result<()> {
        let expected = self.basis.param_count();
        if params.len() != expected {
            return Err(Error::out_of_range(
                "params",
                format!("{} values", params.len()),
                format!(
                    "expected {expected} ({} per joint for {JOINT_COUNT} joints, joint-major)",
                    self.basis.params_per_joint()
                ),
            ));
        }
        check_finite("params", params)?;
        self.params.clear();
        self.params.extend_from_slice(params);
        Ok(())
    }

    /// The basis values at `t_s` (s); see [`BasisValues`] for their use as sensitivities.
    pub fn basis_at(&self, t_s: f64) -> BasisValues {
        self.basis.basis_at(t_s)
    }

    /// Angle and derivatives of joint `joint` (index in joint order) at `t_s` (s).
    ///
    /// # Panics
    /// If `joint >= JOINT_COUNT`.
    pub fn joint_at(&self, joint: usize, t_s: f64) -> JointSample {
        self.basis_at(t_s).joint(
            self.initial[joint],
            self.final_[joint],
            self.joint_params(joint),
        )
    }

    /// All joints' angle and derivatives at `t_s` (s), joint order.
    pub fn sample_at(&self, t_s: f64) -> [JointSample; JOINT_COUNT] {
        let b = self.basis_at(t_s);
        std::array::from_fn(|j| b.joint(self.initial[j], self.final_[j], self.joint_params(j)))
    }

    /// `(q, qd, qdd)` at `t_s` (s): rad, rad/s, rad/s^2, each in joint order.
    pub fn state_at(
        &self,
        t_s: f64,
    ) -> ([f64; JOINT_COUNT], [f64; JOINT_COUNT], [f64; JOINT_COUNT]) {
        let s = self.sample_at(t_s);
        (s.map(|x| x.q), s.map(|x| x.qd), s.map(|x| x.qdd))
    }

    /// Jerk at `t_s` (s), rad/s^3, joint order.
    pub fn jerk_at(&self, t_s: f64) -> [f64; JOINT_COUNT] {
        self.sample_at(t_s).map(|x| x.qddd)
    }

    /// For each joint (joint order) the coefficients `a_0..a_8` (rad) of its polynomial in
    /// **normalised time** `s = t / T`: `theta(t) = sum_i a_i (t/T)^i` for `0 <= t <= T`.
    /// Velocities follow as `sum_i i a_i s^(i-1) / T`, and so on.
    pub fn monomial_coefficients(&self) -> [[f64; MONOMIAL_COUNT]; JOINT_COUNT] {
        std::array::from_fn(|j| {
            self.basis.joint_monomial_coefficients(
                self.initial[j],
                self.final_[j],
                self.joint_params(j),
            )
        })
    }
}

fn check_joint_params(expected: usize, params: &[f64]) {
    assert_eq!(
        params.len(),
        expected,
        "a joint of this motion basis takes {expected} parameters, got {}",
        params.len()
    );
}

fn check_finite(field: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::out_of_range(
            format!("{field}[{i}]"),
            format!("{} rad", values[i]),
            "joint angles and motion parameters must be finite numbers of radians",
        )),
    }
}

// ---------------------------------------------------------------------------------------------
// The basis in normalised time s; all derivatives here are with respect to s.

/// `[h, h', h'', h''']` of the minimum-degree blend.
fn blend_s_derivatives(jerk_free_end: bool, s: f64) -> [f64; DERIVATIVE_ORDERS] {
    let u = 1.0 - s;
    if jerk_free_end {
        // h = 10 s^2 - 20 s^3 + 15 s^4 - 4 s^5, h' = 20 s u^3
        [
            s * s * (10.0 + s * (-20.0 + s * (15.0 - 4.0 * s))),
            20.0 * s * u * u * u,
            20.0 * u * u * (1.0 - 4.0 * s),
            120.0 * u * (2.0 * s - 1.0),
        ]
    } else {
        // h = 6 s^2 - 8 s^3 + 3 s^4, h' = 12 s u^2
        [
            s * s * (6.0 + s * (-8.0 + 3.0 * s)),
            12.0 * s * u * u,
            12.0 * u * (1.0 - 3.0 * s),
            72.0 * s - 48.0,
        ]
    }
}

/// `[f, f', f'', f''']` of the unscaled `f = s^2 (1-s)^m P_k^(2m,4)(2s-1)`, `m >= 3`, `k <= 3`.
fn raw_phi_s_derivatives(m: u32, k: usize, s: f64) -> [f64; DERIVATIVE_ORDERS] {
    let u = 1.0 - s;
    let mf = f64::from(m);
    let s2 = [s * s, 2.0 * s, 2.0, 0.0];
    let um = [
        u.powi(m as i32),
        -mf * u.powi(m as i32 - 1),
        mf * (mf - 1.0) * u.powi(m as i32 - 2),
        -mf * (mf - 1.0) * (mf - 2.0) * u.powi(m as i32 - 3),
    ];
    let c = shifted_jacobi_monomials(2 * m as usize, JACOBI_BETA, k);
    // value and s-derivatives of the (at most cubic) sum_i c_i s^i, by Horner
    let jacobi = [
        ((c[3] * s + c[2]) * s + c[1]) * s + c[0],
        (3.0 * c[3] * s + 2.0 * c[2]) * s + c[1],
        6.0 * c[3] * s + 2.0 * c[2],
        6.0 * c[3],
    ];
    leibniz(&leibniz(&s2, &um), &jacobi)
}

/// Jacobi parameter `beta` of the basis: the squared envelope factor `s^4` is `((1+x)/2)^4`.
const JACOBI_BETA: usize = 4;

/// Coefficients of `s^0..s^3` of the shifted Jacobi polynomial `P_k^(alpha,beta)(2s-1)`,
/// `k <= 3`, from the explicit formula
/// `P_k^(a,b)(2s-1) = sum_j C(k+a, k-j) C(k+b, j) (s-1)^j s^(k-j)`.
fn shifted_jacobi_monomials(alpha: usize, beta: usize, k: usize) -> [f64; 4] {
    assert!(k <= 3, "basis index {k} > 3");
    let mut c = [0.0; 4];
    for j in 0..=k {
        let w = binomial(k + alpha, k - j) * binomial(k + beta, j);
        // (s-1)^j = sum_i C(j,i) (-1)^(j-i) s^i
        for i in 0..=j {
            let sign = if (j - i) % 2 == 0 { 1.0 } else { -1.0 };
            c[k - j + i] += sign * w * binomial(j, i);
        }
    }
    c
}

/// Derivatives 0..3 of a product from those of its factors (Leibniz rule).
fn leibniz(f: &[f64; DERIVATIVE_ORDERS], g: &[f64; DERIVATIVE_ORDERS]) -> [f64; DERIVATIVE_ORDERS] {
    [
        f[0] * g[0],
        f[1] * g[0] + f[0] * g[1],
        f[2] * g[0] + 2.0 * f[1] * g[1] + f[0] * g[2],
        f[3] * g[0] + 3.0 * f[2] * g[1] + 3.0 * f[1] * g[2] + f[0] * g[3],
    ]
}

/// Scale factors and monomial coefficients (in s) of one variant of the basis.
struct Tables {
    /// `c_k` with `max |c_k f_k| = 1` on `[0, 1]`; zero for unused `k`.
    scale: [f64; MAX_PARAMS_PER_JOINT],
    /// Coefficients of `s^0..s^8` in `h`.
    blend_monomials: [f64; MONOMIAL_COUNT],
    /// Coefficients of `s^0..s^8` in the scaled `phi_k`; zero rows for unused `k`.
    phi_monomials: [[f64; MONOMIAL_COUNT]; MAX_PARAMS_PER_JOINT],
}

fn tables(jerk_free_end: bool) -> &'static Tables {
    static TABLES: OnceLock<[Tables; 2]> = OnceLock::new();
    &TABLES.get_or_init(|| [build_tables(false), build_tables(true)])[usize::from(jerk_free_end)]
}

fn build_tables(jerk_free_end: bool) -> Tables {
    let (m, n, blend) = if jerk_free_end {
        (
            4u32,
            MAX_PARAMS_PER_JOINT - 1,
            vec![0.0, 0.0, 10.0, -20.0, 15.0, -4.0],
        )
    } else {
        (3u32, MAX_PARAMS_PER_JOINT, vec![0.0, 0.0, 6.0, -8.0, 3.0])
    };
    let mut t = Tables {
        scale: [0.0; MAX_PARAMS_PER_JOINT],
        blend_monomials: [0.0; MONOMIAL_COUNT],
        phi_monomials: [[0.0; MONOMIAL_COUNT]; MAX_PARAMS_PER_JOINT],
    };
    t.blend_monomials[..blend.len()].copy_from_slice(&blend);
    // (1-s)^m
    let envelope: Vec<f64> = (0..=m as usize)
        .map(|j| {
            if j % 2 == 0 {
                binomial(m as usize, j)
            } else {
                -binomial(m as usize, j)
            }
        })
        .collect();
    for k in 0..n {
        t.scale[k] = 1.0 / max_abs_on_unit_interval(|s| raw_phi_s_derivatives(m, k, s));
        let jacobi = &shifted_jacobi_monomials(2 * m as usize, JACOBI_BETA, k)[..=k];
        let poly = poly_mul(&poly_mul(&[0.0, 0.0, 1.0], &envelope), jacobi);
        assert!(poly.len() <= MONOMIAL_COUNT);
        for (i, c) in poly.iter().enumerate() {
            t.phi_monomials[k][i] = t.scale[k] * c;
        }
    }
    t
}

/// `max |f(s)|` on `[0, 1]` for a smooth `f` given as `[f, f', ...]`: a fine grid, then
/// bisection on every sign change of `f'`.
fn max_abs_on_unit_interval(f: impl Fn(f64) -> [f64; DERIVATIVE_ORDERS]) -> f64 {
    const INTERVALS: usize = 1024;
    let at = |i: usize| i as f64 / INTERVALS as f64;
    let mut best = (0..=INTERVALS)
        .map(|i| f(at(i))[0].abs())
        .fold(0.0, f64::max);
    for i in 0..INTERVALS {
        let (mut lo, mut hi) = (at(i), at(i + 1));
        let (dlo, dhi) = (f(lo)[1], f(hi)[1]);
        if dlo * dhi >= 0.0 {
            continue;
        }
        let lo_positive = dlo > 0.0;
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if (f(mid)[1] > 0.0) == lo_positive {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        best = best.max(f(lo)[0].abs()).max(f(hi)[0].abs());
    }
    best
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

#[cfg(test)]
mod tests;
