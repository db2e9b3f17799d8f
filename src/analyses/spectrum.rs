//! One-sided FFT amplitude spectrum of a sampled (acceleration) history, its peaks, and
//! their matching to computed natural frequencies.
//!
//! Processing (F. J. Harris, "On the use of windows for harmonic analysis with the discrete
//! Fourier transform", Proc. IEEE 66 (1978) 51–83, cited as "Harris78"):
//! 1. the mean is removed (so a static offset does not leak into the low bins);
//! 2. the N samples are multiplied by the symmetric Hann window
//!    w_i = ½ (1 − cos(2π i/(N − 1))), i = 0 … N−1 (Harris78, "Hanning" window);
//! 3. the windowed record is zero-padded to N_fft = the next power of two ≥ N and
//!    transformed with rustfft (X_k = Σ x_i w_i e^{−2πi ik/N_fft});
//! 4. the amplitude is |X_k| · 2/Σw_i for 0 < k < N_fft/2 and |X_k|/Σw_i at k = 0 and
//!    k = N_fft/2: dividing by Σw (= N × the coherent gain, Harris78 Table I: 0.50 for Hann)
//!    makes a sinusoid A sin(2π f t) on a bin show height A; zero padding only interpolates
//!    the spectrum and does not change that scaling.
//!
//! Frequencies are f_k = k/(N_fft Δt), k = 0 … N_fft/2. The bin spacing is 1/(N_fft Δt); the
//! record's Rayleigh resolution 1/(N Δt) is stored as [`AmplitudeSpectrum::resolution_hz`].

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use thiserror::Error;

/// Errors of [`amplitude_spectrum`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpectrumError {
    /// Fewer than four samples (the Hann window and the peak interpolation need more).
    #[error("{count} samples given, at least 4 are needed for an amplitude spectrum")]
    TooFewSamples {
        /// The number of samples given.
        count: usize,
    },
    /// The sampling interval is not a positive finite number.
    #[error("sampling interval dt = {value} must be positive and finite")]
    InvalidTimeStep {
        /// The rejected value.
        value: f64,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite ({value})")]
    NonFiniteSample {
        /// Index of the first offending sample.
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// One-sided amplitude spectrum in the physical units of the signal (module documentation,
/// steps 1–4).
#[derive(Debug, Clone, PartialEq)]
pub struct AmplitudeSpectrum {
    /// f_k = k/(N_fft Δt), k = 0 … N_fft/2, in Hz.
    pub frequencies_hz: Vec<f64>,
    /// Window-corrected one-sided amplitudes (step 4 of the module documentation).
    pub amplitudes: Vec<f64>,
    /// Rayleigh resolution of the record, 1/(N Δt) in Hz (N = number of samples before
    /// zero padding); the natural tolerance for [`match_to_modes`].
    pub resolution_hz: f64,
}

/// A spectral peak located by [`AmplitudeSpectrum::peaks`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralPeak {
    /// Interpolated peak frequency in Hz.
    pub frequency_hz: f64,
    /// Interpolated peak amplitude in the units of the signal.
    pub amplitude: f64,
}

/// Computes the one-sided, Hann-windowed, coherent-gain-corrected amplitude spectrum of
/// `samples` taken every `dt` seconds (module documentation, steps 1–4, after Harris78).
///
/// # Errors
/// [`SpectrumError::TooFewSamples`] for fewer than 4 samples,
/// [`SpectrumError::InvalidTimeStep`] for `dt` ≤ 0 or not finite,
/// [`SpectrumError::NonFiniteSample`] naming the first NaN or infinite sample.
pub fn amplitude_spectrum(samples: &[f64], dt: f64) -> Result<AmplitudeSpectrum, SpectrumError> {
    let n = samples.len();
    if n < 4 {
        return Err(SpectrumError::TooFewSamples { count: n });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SpectrumError::InvalidTimeStep { value: dt });
    }
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(SpectrumError::NonFiniteSample { index, value });
    }
    let mean = samples.iter().sum::<f64>() / n as f64;
    let n_fft = n.next_power_of_two();
    let denom = (n - 1) as f64;
    let mut window_sum = 0.0;
    let mut buffer = vec![Complex::new(0.0, 0.0); n_fft];
    for (i, (slot, &x)) in buffer.iter_mut().zip(samples).enumerate() {
        let w = 0.5 * (1.0 - (2.0 * std::f64::consts::PI * i as f64 / denom).cos());
        window_sum += w;
        *slot = Complex::new((x - mean) * w, 0.0);
    }
    FftPlanner::<f64>::new()
        .plan_fft_forward(n_fft)
        .process(&mut buffer);
    let half = n_fft / 2;
    let df = 1.0 / (n_fft as f64 * dt);
    let frequencies_hz = (0..=half).map(|k| k as f64 * df).collect();
    let amplitudes = buffer[..=half]
        .iter()
        .enumerate()
        .map(|(k, z)| {
            let one_sided = if k == 0 || k == half { 1.0 } else { 2.0 };
            one_sided * z.norm() / window_sum
        })
        .collect();
    Ok(AmplitudeSpectrum {
        frequencies_hz,
        amplitudes,
        resolution_hz: 1.0 / (n as f64 * dt),
    })
}

impl AmplitudeSpectrum {
    /// Up to `count` local maxima (a_k > a_{k−1} and a_k ≥ a_{k+1}, DC and Nyquist bins
    /// excluded) whose height is at least `min_relative` × the largest amplitude, sorted by
    /// decreasing amplitude.
    ///
    /// Each peak is refined by fitting a parabola through the logarithms of the three bins
    /// around it (Gaussian interpolation; M. Gasior, J. L. Gonzalez, "Improving FFT frequency
    /// measurement resolution by parabolic and Gaussian spectrum interpolation", AIP Conf.
    /// Proc. 732 (2004) 276–285): with y_j = ln a_{k+j}, the offset is
    /// p = ½ (y₋₁ − y₁)/(y₋₁ − 2y₀ + y₁) bins and the height exp(y₀ − ¼ (y₋₁ − y₁) p). The
    /// Hann main lobe is close to a Gaussian, which removes most of the scalloping loss
    /// (up to 15 % for Hann without padding, Harris78 Table I). If a neighbour is zero the
    /// parabola is fitted to the amplitudes themselves.
    pub fn peaks(&self, count: usize, min_relative: f64) -> Vec<SpectralPeak> {
        let a = &self.amplitudes;
        if a.len() < 3 || self.frequencies_hz.len() != a.len() {
            return Vec::new();
        }
        let largest = a.iter().copied().fold(0.0, f64::max);
        let threshold = min_relative * largest;
        let df = self.frequencies_hz[1] - self.frequencies_hz[0];
        let mut found: Vec<SpectralPeak> = (1..a.len() - 1)
            .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= threshold && a[k] > 0.0)
            .map(|k| {
                let (p, height) = interpolate_peak(a[k - 1], a[k], a[k + 1]);
                SpectralPeak {
                    frequency_hz: self.frequencies_hz[k] + p * df,
                    amplitude: height,
                }
            })
            .collect();
        found.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
        found.truncate(count);
        found
    }
}

/// Offset (in bins) and height of the vertex of the parabola through (−1, l), (0, c), (1, r)
/// fitted on ln a when all three are positive, otherwise on a (Gasior–Gonzalez 2004).
fn interpolate_peak(l: f64, c: f64, r: f64) -> (f64, f64) {
    let vertex = |l: f64, c: f64, r: f64| {
        let curvature = l - 2.0 * c + r;
        if curvature >= 0.0 {
            (0.0, c)
        } else {
            let p = 0.5 * (l - r) / curvature;
            (p, c - 0.25 * (l - r) * p)
        }
    };
    if l > 0.0 && r > 0.0 {
        let (p, y) = vertex(l.ln(), c.ln(), r.ln());
        (p, y.exp())
    } else {
        vertex(l, c, r)
    }
}

/// Matches each peak to the nearest modal frequency.
///
/// Rule: for peak i the mode j minimizing |f_peak − f_j| is chosen, and accepted
/// (`Some(j)`) only if |f_peak − f_j| ≤ `tolerance_hz`; otherwise (or when no finite modal
/// frequency is given) the entry is `None`. The natural tolerance is one Rayleigh resolution
/// cell, [`AmplitudeSpectrum::resolution_hz`] = 1/(N Δt): two spectral lines closer than that
/// cannot be separated by a record of length N Δt, so a mode farther than one cell from a
/// peak is not the line that produced it. Several peaks may match the same mode.
pub fn match_to_modes(
    peaks: &[SpectralPeak],
    modal_frequencies_hz: &[f64],
    tolerance_hz: f64,
) -> Vec<Option<usize>> {
    peaks
        .iter()
        .map(|peak| {
            modal_frequencies_hz
                .iter()
                .enumerate()
                .filter(|(_, f)| f.is_finite())
                .map(|(j, f)| (j, (peak.frequency_hz - f).abs()))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .filter(|&(_, distance)| distance <= tolerance_hz)
                .map(|(j, _)| j)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn two_tone(offset: f64) -> (Vec<f64>, f64) {
        let dt = 0.02;
        let n = (60.0 / dt) as usize;
        let samples = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                offset + (2.0 * PI * 0.325 * t).sin() + 0.3 * (2.0 * PI * 1.207 * t).sin()
            })
            .collect();
        (samples, dt)
    }

    #[test]
    fn two_tone_frequencies_and_amplitudes_are_recovered() {
        // Reference: the signal's own definition; a sinusoid A sin(2πft) must give height A
        // at f after the coherent-gain correction (Harris78 Table I).
        let (samples, dt) = two_tone(5.0);
        let spectrum = amplitude_spectrum(&samples, dt).expect("valid input");
        assert_eq!(spectrum.frequencies_hz.len(), 4096 / 2 + 1);
        let bin = spectrum.frequencies_hz[1] - spectrum.frequencies_hz[0];
        let peaks = spectrum.peaks(2, 0.1);
        assert_eq!(peaks.len(), 2);
        for (peak, (f, a)) in peaks.iter().zip([(0.325, 1.0), (1.207, 0.3)]) {
            println!("peak {peak:?} (bin {bin} Hz) for {f} Hz, amplitude {a}");
            assert!((peak.frequency_hz - f).abs() < bin, "{peak:?} vs {f} Hz");
            assert!(
                (peak.amplitude / a - 1.0).abs() < 0.05,
                "{peak:?} vs amplitude {a}"
            );
        }
        // The removed mean of 5.0 leaves the DC bin far below the tones.
        assert!(spectrum.amplitudes[0] < 0.05);
    }

    #[test]
    fn bad_inputs_are_rejected_with_the_value() {
        assert_eq!(
            amplitude_spectrum(&[1.0, 2.0, 3.0], 0.1),
            Err(SpectrumError::TooFewSamples { count: 3 })
        );
        assert_eq!(
            amplitude_spectrum(&[1.0; 8], 0.0),
            Err(SpectrumError::InvalidTimeStep { value: 0.0 })
        );
        assert!(matches!(
            amplitude_spectrum(&[1.0; 8], f64::NAN),
            Err(SpectrumError::InvalidTimeStep { .. })
        ));
        let e = amplitude_spectrum(&[0.0, 1.0, f64::INFINITY, 2.0], 0.1).expect_err("must fail");
        assert!(matches!(e, SpectrumError::NonFiniteSample { index: 2, .. }));
        assert!(e.to_string().contains("sample 2"));
    }

    #[test]
    fn peaks_are_matched_to_the_nearest_mode_within_the_resolution() {
        let (samples, dt) = two_tone(0.0);
        let spectrum = amplitude_spectrum(&samples, dt).expect("valid input");
        let peaks = spectrum.peaks(2, 0.1);
        // 0.325 Hz is 0.005 Hz from 0.33 Hz and 1.207 Hz is 0.007 Hz from 1.2 Hz, both inside
        // one Rayleigh cell 1/60 Hz; 0.9 Hz attracts no peak.
        let matched = match_to_modes(&peaks, &[0.33, 0.9, 1.2], spectrum.resolution_hz);
        assert_eq!(matched, vec![Some(0), Some(2)]);
        let far = match_to_modes(&peaks, &[0.5, 1.5], spectrum.resolution_hz);
        assert_eq!(far, vec![None, None]);
        assert_eq!(match_to_modes(&peaks, &[], 1.0), vec![None, None]);
    }
}
