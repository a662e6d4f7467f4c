//! Shared code of the conformance tests: reading the OpenSim reference files written by
//! `tools/oracle/functions.py`, rebuilding each function from the parameters OpenSim held, and
//! comparing value, first and second derivative.
//!
//! Error measure: `|ours − opensim| / max(|opensim|, M)`, with `M` the largest magnitude of that
//! quantity (value, d1 or d2) over the case's samples (1 if all are zero). This is a relative
//! error that does not blow up where a quantity crosses zero; it is compared with
//! [`TOLERANCE`] = 1e-12. NaN must match NaN; where OpenSim threw (`"error"`) we must give NaN.
#![allow(dead_code)]

use handsim_functions::{Function, FunctionError};
use serde_json::Value;
use std::path::PathBuf;

/// Tolerance on the scaled error (see module docs): a few hundred ulps, far below anything a
/// simulation can see, far above what a different algorithm would give.
pub const TOLERANCE: f64 = 1e-12;

/// Path of a reference file in `tests/reference/functions/`.
pub fn reference_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference/functions")
        .join(name)
}

/// Loads a reference file; `None` with a loud message when it is missing.
pub fn load(name: &str) -> Option<Value> {
    let path = reference_path(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Some(serde_json::from_str(&text).expect("reference file is valid JSON")),
        Err(e) => {
            eprintln!(
                "SKIPPED: reference file {} not readable ({e}); run tools/oracle/functions.py",
                path.display()
            );
            None
        }
    }
}

/// A JSON number or one of the strings "NaN", "Infinity", "-Infinity"; "error" maps to NaN.
pub fn num(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().expect("number"),
        Value::String(s) => match s.as_str() {
            "NaN" | "error" => f64::NAN,
            "Infinity" => f64::INFINITY,
            "-Infinity" => f64::NEG_INFINITY,
            other => panic!("unexpected number string {other:?}"),
        },
        other => panic!("expected a number, got {other}"),
    }
}

fn nums(desc: &Value, key: &str) -> Vec<f64> {
    desc[key]
        .as_array()
        .unwrap_or_else(|| panic!("property {key} missing in {desc}"))
        .iter()
        .map(num)
        .collect()
}

fn one(desc: &Value, key: &str) -> f64 {
    let v = nums(desc, key);
    assert_eq!(v.len(), 1, "property {key} should have one value in {desc}");
    v[0]
}

/// Rebuilds a function from the description OpenSim gave (type and numeric properties).
pub fn build(desc: &Value) -> Result<Function, FunctionError> {
    let ty = desc["type"].as_str().expect("type");
    match ty {
        "Constant" => Ok(Function::constant(one(desc, "value"))),
        "LinearFunction" => {
            let c = nums(desc, "coefficients");
            assert_eq!(c.len(), 2, "LinearFunction with {} coefficients", c.len());
            Ok(Function::linear(c[0], c[1]))
        }
        "PolynomialFunction" => Function::polynomial(nums(desc, "coefficients")),
        "MultiplierFunction" => Ok(Function::multiplier(
            build(&desc["function"])?,
            one(desc, "scale"),
        )),
        "PiecewiseLinearFunction" => Function::piecewise_linear(nums(desc, "x"), nums(desc, "y")),
        "PiecewiseConstantFunction" => {
            Function::piecewise_constant(nums(desc, "x"), nums(desc, "y"))
        }
        "SimmSpline" | "NaturalCubicSpline" => {
            Function::simm_spline(nums(desc, "x"), nums(desc, "y"))
        }
        "GCVSpline" => Function::gcv_spline(
            one(desc, "half_order") as usize,
            one(desc, "error_variance"),
            nums(desc, "x"),
            nums(desc, "y"),
        ),
        "Sine" => Function::sine(
            one(desc, "amplitude"),
            one(desc, "omega"),
            one(desc, "phase"),
            one(desc, "offset"),
        ),
        "StepFunction" => Function::step(
            one(desc, "transition_start_time"),
            one(desc, "transition_end_time"),
            one(desc, "start_value"),
            one(desc, "end_value"),
        ),
        other => panic!("no builder for OpenSim type {other}"),
    }
}

/// Worst errors of one case.
#[derive(Debug, Default, Clone)]
pub struct CaseReport {
    /// Case label.
    pub label: String,
    /// OpenSim type.
    pub ty: String,
    /// Worst scaled error of value, d1, d2.
    pub worst: [f64; 3],
    /// Abscissa of the worst error of each quantity.
    pub worst_at: [f64; 3],
    /// Number of samples.
    pub samples: usize,
    /// Samples where all three quantities are bit-identical to OpenSim.
    pub identical: usize,
    /// NaN mismatches (descriptions).
    pub nan_mismatch: Vec<String>,
    /// Worst scaled error of the GCVSpline coefficients, if any.
    pub coefficient_error: Option<f64>,
}

impl CaseReport {
    /// Largest of the three worst errors.
    pub fn max(&self) -> f64 {
        self.worst.iter().cloned().fold(0.0, f64::max)
    }

    /// True when within tolerance and without NaN mismatches.
    pub fn ok(&self) -> bool {
        self.max() <= TOLERANCE
            && self.nan_mismatch.is_empty()
            && self.coefficient_error.is_none_or(|e| e <= TOLERANCE)
    }
}

/// Compares one recorded function with ours.
pub fn compare(label: &str, desc: &Value, samples: &[Value], f: &Function) -> CaseReport {
    let keys = ["value", "d1", "d2"];
    let mut rep = CaseReport {
        label: label.to_string(),
        ty: desc["type"].as_str().unwrap_or("?").to_string(),
        samples: samples.len(),
        ..Default::default()
    };
    // scale per quantity
    let mut scale = [0.0f64; 3];
    for s in samples {
        for (q, key) in keys.iter().enumerate() {
            let r = num(&s[key]);
            if r.is_finite() {
                scale[q] = scale[q].max(r.abs());
            }
        }
    }
    for s in scale.iter_mut() {
        if *s == 0.0 {
            *s = 1.0;
        }
    }
    for s in samples {
        let x = num(&s["x"]);
        let ours = [f.value1(x), f.d1(x), f.d2(x)];
        let mut all_same = true;
        for q in 0..3 {
            let r = num(&s[keys[q]]);
            let o = ours[q];
            if r.to_bits() != o.to_bits() {
                all_same = false;
            }
            if r.is_nan() || o.is_nan() {
                if r.is_nan() != o.is_nan() {
                    rep.nan_mismatch
                        .push(format!("{} at x = {x:e}: opensim {r}, ours {o}", keys[q]));
                }
                continue;
            }
            let err = if r == o {
                0.0
            } else {
                (o - r).abs() / r.abs().max(scale[q])
            };
            if err > rep.worst[q] {
                rep.worst[q] = err;
                rep.worst_at[q] = x;
            }
        }
        if all_same {
            rep.identical += 1;
        }
    }
    // GCVSpline: the fitted coefficients OpenSim wrote back
    if let Function::GcvSpline(g) = f {
        let reference = nums(desc, "coefficients");
        let cscale = reference
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let mut worst = 0.0f64;
        for (a, b) in g.coefficients.iter().zip(&reference) {
            worst = worst.max((a - b).abs() / cscale);
        }
        if g.coefficients.len() != reference.len() {
            worst = f64::INFINITY;
        }
        rep.coefficient_error = Some(worst);
    }
    rep
}

/// Prints a table of reports and returns the number of failures.
pub fn print_reports(title: &str, reports: &[CaseReport]) -> usize {
    println!("== {title}: scaled error |ours−OpenSim|/max(|OpenSim|, max over case), tolerance {TOLERANCE:e}");
    let mut failures = 0;
    for r in reports {
        let coeff = r
            .coefficient_error
            .map(|e| format!(" coeff {e:.1e}"))
            .unwrap_or_default();
        println!(
            "{} {:<70} {:<26} value {:.1e} (x={:?}) d1 {:.1e} (x={:?}) d2 {:.1e} (x={:?}){coeff}  bit-identical {}/{}",
            if r.ok() { "ok  " } else { "FAIL" },
            r.label,
            r.ty,
            r.worst[0],
            r.worst_at[0],
            r.worst[1],
            r.worst_at[1],
            r.worst[2],
            r.worst_at[2],
            r.identical,
            r.samples
        );
        for m in &r.nan_mismatch {
            println!("     NaN mismatch: {m}");
        }
        if !r.ok() {
            failures += 1;
        }
    }
    let worst = reports.iter().map(|r| r.max()).fold(0.0, f64::max);
    let identical: usize = reports.iter().map(|r| r.identical).sum();
    let samples: usize = reports.iter().map(|r| r.samples).sum();
    println!(
        "== {title}: {} cases, worst scaled error {worst:.2e}, bit-identical samples {identical}/{samples}, failures {failures}",
        reports.len()
    );
    failures
}
