//! The optional zero-phase low-pass of `liftsim import --filter-hz F`: a 2nd-order Butterworth
//! (the `biquad` crate's low-pass with Q = 1/sqrt(2): the bilinear transform, pre-warped at the
//! cutoff) run forward, then backward over the result, as biomechanics filters marker and
//! joint-angle data (Winter 2009, section 3.4.4). Forward and backward cancel each other's
//! phase; the gain is the single pass's squared, `1 / (1 + (tan(pi f / fs) / tan(pi F / fs))^4)`
//! at frequency f for sampling rate fs: 1/2 at the cutoff F (no correction of F for the second
//! pass is made).
//!
//! The ends: the straight line through the first and last samples is taken out before
//! filtering and put back after (a zero-phase low-pass passes a straight line unchanged, so
//! this changes nothing inside the signal and leaves no start-up transient at the ends); the
//! rest, zero at both ends, is extended at each end by its point reflection about the end
//! (`-r_k`, as MATLAB's and SciPy's `filtfilt` extend a signal) over [`padding`] samples, and
//! each pass starts at rest.
//!
//! The reflection flips the curvature at each end, so the filtered acceleration there is pulled
//! toward zero: a trial should start and end at rest, as measured trials do. liftsim's default
//! plan, which starts from rest already accelerating (1.9 rad/s^2 at the ankle), filtered at
//! 6 Hz keeps its torques within 0.5 % of each joint's largest beyond 0.16 s from either end,
//! but moves them by up to 60 % at the end frames.

use biquad::{Biquad, Coefficients, DirectForm2Transposed, Type, Q_BUTTERWORTH_F64};

use crate::error::{Error, Result};

/// The samples of reflection added at each end: one period of the cutoff (`fs / F`) or 9,
/// whichever is more, within the signal's own length less one.
pub fn padding(n: usize, sample_hz: f64, cutoff_hz: f64) -> usize {
    let period = (sample_hz / cutoff_hz).ceil() as usize;
    period.max(9).min(n.saturating_sub(1))
}

/// The filter's coefficients for a cutoff `cutoff_hz` at sampling rate `sample_hz` [Hz]; bad
/// input when the cutoff is not positive or not below half the sampling rate.
fn coefficients(sample_hz: f64, cutoff_hz: f64) -> Result<Coefficients<f64>> {
    let nyquist = 0.5 * sample_hz;
    if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < nyquist) {
        return Err(Error::out_of_range(
            "--filter-hz",
            format!("{cutoff_hz} Hz"),
            format!(
                "give a cutoff above 0 and below half the motion's sampling rate ({nyquist:.1} Hz)"
            ),
        ));
    }
    Coefficients::from_normalized_params(Type::LowPass, cutoff_hz / nyquist, Q_BUTTERWORTH_F64)
        .map_err(|e| Error::Invalid(format!("--filter-hz {cutoff_hz}: {e:?}")))
}

/// One pass over `x`, from rest.
fn pass(c: Coefficients<f64>, x: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut f = DirectForm2Transposed::<f64>::new(c);
    x.map(|v| f.run(v)).collect()
}

/// `x`, sampled evenly at `sample_hz` [Hz], low-passed at `cutoff_hz` [Hz] forward and backward.
pub fn zero_phase_low_pass(x: &[f64], sample_hz: f64, cutoff_hz: f64) -> Result<Vec<f64>> {
    let c = coefficients(sample_hz, cutoff_hz)?;
    let n = x.len();
    if n < 3 {
        return Ok(x.to_vec());
    }
    let line = |i: usize| x[0] + (x[n - 1] - x[0]) * i as f64 / (n - 1) as f64;
    let r: Vec<f64> = (0..n).map(|i| x[i] - line(i)).collect();
    let pad = padding(n, sample_hz, cutoff_hz);
    let mut ext = Vec::with_capacity(n + 2 * pad);
    ext.extend((1..=pad).rev().map(|k| -r[k]));
    ext.extend_from_slice(&r);
    ext.extend((1..=pad).map(|k| -r[n - 1 - k]));
    let forward = pass(c, ext.into_iter());
    let mut y = pass(c, forward.into_iter().rev());
    y.reverse();
    Ok((0..n).map(|i| y[pad + i] + line(i)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The forward-backward gain of the analytic response at `f` [Hz].
    fn gain(f: f64, fs: f64, fc: f64) -> f64 {
        let pi = std::f64::consts::PI;
        1.0 / (1.0 + ((pi * f / fs).tan() / (pi * fc / fs).tan()).powi(4))
    }

    #[test]
    fn a_sine_keeps_its_phase_and_takes_the_analytic_gain() {
        let (fs, fc) = (100.0, 6.0);
        for f in [1.0, 3.0, 6.0, 10.0] {
            let n = 2000;
            let x: Vec<f64> = (0..n)
                .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin())
                .collect();
            let y = zero_phase_low_pass(&x, fs, fc).unwrap();
            // Away from the ends: y = gain x, in phase.
            let g = gain(f, fs, fc);
            let worst = (500..1500)
                .map(|i| (y[i] - g * x[i]).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-6, "{f} Hz: gain {g}, error {worst}");
        }
        assert!((gain(fc, fs, fc) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn straight_lines_pass_unchanged_to_the_ends() {
        let x: Vec<f64> = (0..50).map(|i| 0.3 - 0.02 * i as f64).collect();
        let y = zero_phase_low_pass(&x, 100.0, 5.0).unwrap();
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-12, "{a} {b}");
        }
    }

    #[test]
    fn cutoffs_beyond_nyquist_are_bad_input() {
        for fc in [0.0, -1.0, 50.0, 80.0, f64::NAN] {
            let e = zero_phase_low_pass(&[0.0, 1.0, 2.0], 100.0, fc).unwrap_err();
            assert!(e.to_string().contains("--filter-hz"), "{e}");
        }
    }
}
