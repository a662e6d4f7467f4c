//! The value the optimiser minimises, from the task's objective terms, and the wrist drift.
//!
//! Every "mean" is a time average over the recorded rows, ∫x dt / (t_end − t_0) by the
//! trapezoid rule: the integrator's rows are not evenly spaced, and a time average does not
//! depend on where it stepped (evenly spaced rows give the plain mean of the trapezoid rule).
//! Angles enter in degrees, as the authors wrote the weights.

use handsim_tasks::{OutputRef, Term};

use super::outputs::OutputSeries;

/// The objective of a run that failed (integration error, non-finite value): far above any
/// objective a completed grip or pinch run reaches (|grip| of a few hundred N, posture terms of
/// a few thousand), so the optimiser moves away from it without stopping.
pub const FAILED_RUN_OBJECTIVE: f64 = 1.0e6;

/// Time average of `values` over `times` (trapezoid rule); the value itself for one row, NaN
/// for none.
pub fn time_mean(times: &[f64], values: &[f64]) -> f64 {
    let n = times.len().min(values.len());
    match n {
        0 => f64::NAN,
        1 => values[0],
        _ => {
            let span = times[n - 1] - times[0];
            if span <= 0.0 {
                return values[..n].iter().sum::<f64>() / n as f64;
            }
            let area: f64 = (1..n)
                .map(|i| 0.5 * (values[i] + values[i - 1]) * (times[i] - times[i - 1]))
                .sum();
            area / span
        }
    }
}

/// A coordinate's values at every row (rad or m), by typed-model index.
pub type CoordinateSeries<'a> = &'a dyn Fn(usize) -> Option<Vec<f64>>;

fn output_values<'a>(outputs: &'a [OutputSeries], r: &OutputRef) -> &'a [f64] {
    outputs
        .get(r.output)
        .and_then(|o| o.columns.get(r.component))
        .map_or(&[], |c| c.1.as_slice())
}

/// |q − q0| in degrees at every row.
fn change_deg(coordinate: Option<Vec<f64>>, reference: f64) -> Vec<f64> {
    coordinate
        .unwrap_or_default()
        .iter()
        .map(|q| (q - reference).abs().to_degrees())
        .collect()
}

/// The value of each term (their sum is the objective).
pub fn term_values(
    terms: &[Term],
    times: &[f64],
    outputs: &[OutputSeries],
    coordinate: CoordinateSeries<'_>,
) -> Vec<f64> {
    terms
        .iter()
        .map(|t| match t {
            Term::Mean { output, weight } => {
                weight * time_mean(times, output_values(outputs, output))
            }
            Term::MeanAbsChange {
                coordinate: c,
                reference,
                weight,
            } => weight * time_mean(times, &change_deg(coordinate(*c), *reference)),
            Term::OffAxisPenalty {
                axial,
                off_axis,
                ratio,
                penalty,
            } => {
                let a = time_mean(times, output_values(outputs, axial)).abs();
                let over = off_axis
                    .iter()
                    .filter(|r| time_mean(times, output_values(outputs, r)).abs() > ratio * a)
                    .count();
                penalty * over as f64
            }
            Term::ExcursionPenalty {
                coordinate: c,
                reference,
                threshold,
                weight,
            } => {
                let d = change_deg(coordinate(*c), *reference);
                let max = d.iter().copied().fold(0.0, f64::max);
                if max >= threshold.to_degrees() {
                    weight * time_mean(times, &d)
                } else {
                    0.0
                }
            }
        })
        .collect()
}

/// The coordinates whose drift is reported: those the posture terms name (typed-model index,
/// q0), in term order, without repeats.
pub fn drift_coordinates(terms: &[Term]) -> Vec<(usize, f64)> {
    let mut out: Vec<(usize, f64)> = Vec::new();
    for t in terms {
        if let Term::MeanAbsChange {
            coordinate,
            reference,
            ..
        }
        | Term::ExcursionPenalty {
            coordinate,
            reference,
            ..
        } = t
        {
            if !out.iter().any(|(c, _)| c == coordinate) {
                out.push((*coordinate, *reference));
            }
        }
    }
    out
}

/// max |q − q0| over the rows, degrees (0 for no rows).
pub fn max_drift_deg(values: &[f64], reference: f64) -> f64 {
    values
        .iter()
        .map(|q| (q - reference).abs().to_degrees())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_mean_weights_by_duration() {
        // x = t on [0, 1] sampled unevenly: the average is 1/2 whatever the sampling.
        let t = [0.0, 0.1, 0.15, 0.7, 1.0];
        assert!((time_mean(&t, &t) - 0.5).abs() < 1e-15);
        assert_eq!(time_mean(&[0.3], &[2.0]), 2.0);
        assert!(time_mean(&[], &[]).is_nan());
    }
}
