//! OpenSim's low-pass filtering of a coordinates file (AnalyzeTool
//! `lowpass_cutoff_frequency_for_coordinates`): `Storage::pad(n/2)` then `Storage::lowpassIIR`.
//!
//! * Padding by `p` points at each end reflects the signal about its end *values* (point
//!   symmetry, which keeps value and slope): `s[−i] = 2·s[0] − s[i]`,
//!   `s[n−1+i] = 2·s[n−1] − s[n−1−i]`, i = 1..p; the time column is padded the same way.
//! * The filter is a third-order Butterworth low-pass run forwards and then backwards (zero
//!   phase), with the bilinear transform pre-warped at the cut-off:
//!   `ω_a = tan(π·f_c·T)`, `d = (ω_a+1)(ω_a²+ω_a+1)`,
//!   `a = ω_a³/d·[1, 3, 3, 1]`, `b = [1, (3ω_a³+2ω_a²−2ω_a−3)/d, (3ω_a³−2ω_a²−2ω_a+3)/d,
//!   (ω_a−1)(ω_a²−ω_a+1)/d]`,
//!   `y_i = Σ_k a_k x_{i−k} − Σ_{k≥1} b_k y_{i−k}` for i ≥ 3, the first four outputs copied from
//!   the input (as OpenSim does). `T` = the smallest time step; `f_c ≥ f_s/2` is lowered to
//!   `0.49·f_s` as OpenSim does.
//!
//! The padded frames stay in the result (OpenSim keeps them in the states it analyses; its
//! time range then selects the original frames).

/// Pads every column (and the time column) by `n/2` points and filters the columns.
///
/// Fails for fewer than 4 frames after padding or for non-uniform sampling (OpenSim would
/// resample with a spline first; handsim does not reproduce that yet).
pub fn pad_and_filter(
    times: &[f64],
    columns: &[Vec<f64>],
    cutoff_hz: f64,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), String> {
    if !(cutoff_hz.is_finite() && cutoff_hz > 0.0) {
        return Err(format!(
            "low-pass cut-off frequency must be a positive number of Hz, got {cutoff_hz}"
        ));
    }
    let n = times.len();
    let pad = n / 2;
    let t = reflect_pad(times, pad);
    let size = t.len();
    if size < 4 {
        return Err(format!(
            "{n} frames: too few to low-pass filter (OpenSim needs at least 4 after padding)"
        ));
    }
    let dt_min = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let dt_avg = (t[size - 1] - t[0]) / (size - 1) as f64;
    if dt_min < f64::EPSILON {
        return Err("time step below machine epsilon: cannot filter".to_string());
    }
    if dt_avg - dt_min > f64::EPSILON {
        return Err(format!(
            "non-uniform sampling (smallest step {dt_min} s, mean {dt_avg} s): OpenSim resamples \
             before filtering, which handsim does not reproduce; resample the motion uniformly \
             or filter it beforehand"
        ));
    }
    let filtered = columns
        .iter()
        .map(|c| butterworth3_filtfilt(dt_min, cutoff_hz, &reflect_pad(c, pad)))
        .collect();
    Ok((t, filtered))
}

/// Point-symmetric reflection padding by `pad` points at each end (`pad < len`).
pub fn reflect_pad(s: &[f64], pad: usize) -> Vec<f64> {
    let n = s.len();
    if pad == 0 || n == 0 {
        return s.to_vec();
    }
    let pad = pad.min(n - 1);
    let mut out = Vec::with_capacity(n + 2 * pad);
    // before: 2·s0 − s[pad], …, 2·s0 − s[1]
    for j in (1..=pad).rev() {
        out.push(2.0 * s[0] - s[j]);
    }
    out.extend_from_slice(s);
    // after: 2·s_{n−1} − s[n−2], …
    for j in 0..pad {
        out.push(2.0 * s[n - 1] - s[n - 2 - j]);
    }
    out
}

/// Third-order Butterworth, forward then backward (see the module documentation).
pub fn butterworth3_filtfilt(dt: f64, cutoff_hz: f64, sig: &[f64]) -> Vec<f64> {
    let n = sig.len();
    let fs = 1.0 / dt;
    let fc = if cutoff_hz >= 0.5 * fs {
        0.49 * fs
    } else {
        cutoff_hz
    };
    let wc = 2.0 * std::f64::consts::PI * fc;
    let wa = (wc * dt / 2.0).tan();
    let wa2 = wa * wa;
    let wa3 = wa * wa * wa;
    let d = (wa + 1.0) * (wa * wa + wa + 1.0);
    let a = [wa3 / d, 3.0 * wa3 / d, 3.0 * wa3 / d, wa3 / d];
    let b = [
        1.0,
        (3.0 * wa3 + 2.0 * wa2 - 2.0 * wa - 3.0) / d,
        (3.0 * wa3 - 2.0 * wa2 - 2.0 * wa + 3.0) / d,
        (wa - 1.0) * (wa2 - wa + 1.0) / d,
    ];
    let pass = |x: &[f64]| -> Vec<f64> {
        let mut y = x.to_vec();
        for i in 3..n {
            y[i] = a[0] * x[i] + a[1] * x[i - 1] + a[2] * x[i - 2] + a[3] * x[i - 3]
                - b[1] * y[i - 1]
                - b[2] * y[i - 2]
                - b[3] * y[i - 3];
        }
        y
    };
    let mut once = pass(sig);
    once.reverse();
    let mut twice = pass(&once);
    twice.reverse();
    twice
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padding_keeps_value_and_slope() {
        // exact: a straight line is its own point reflection
        let s = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(
            reflect_pad(&s, 2),
            vec![-1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
        );
    }

    #[test]
    fn filter_passes_slow_and_stops_fast_signals() {
        // Tolerances: a 3rd-order Butterworth run twice has gain |H|² = 1/(1+(f/fc)^6)²:
        // at f = fc/10 that is 1 − 2e-6; at f = 10·fc it is 1e-12. Edge effects excluded.
        let dt = 0.001;
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * dt).collect();
        let slow: Vec<f64> = t
            .iter()
            .map(|&x| (2.0 * std::f64::consts::PI * 1.0 * x).sin())
            .collect();
        let fast: Vec<f64> = t
            .iter()
            .map(|&x| (2.0 * std::f64::consts::PI * 100.0 * x).sin())
            .collect();
        let fs = butterworth3_filtfilt(dt, 10.0, &slow);
        let ff = butterworth3_filtfilt(dt, 10.0, &fast);
        for k in 500..1500 {
            assert!((fs[k] - slow[k]).abs() < 1e-3, "slow at {k}");
            assert!(ff[k].abs() < 1e-3, "fast at {k}: {}", ff[k]);
        }
    }
}
