//! A one-unknown, one-residual Levenberg–Marquardt iteration with the step rules of the MINPACK
//! `lmdif` variant that OpenSim ships (`OpenSim/Common/Lmdif.cpp`) and WrapTorus calls.
//!
//! Written for m = n = 1 from the algorithm's description: forward-difference derivative with
//! a fixed step h = 1e-5, diagonal scaling from |J| (mode 1), trust region Δ (initially
//! `step_factor`·|D x₀|, or `step_factor` itself when that is ≤ 1e-4), the Levenberg parameter
//! found by MINPACK's `lmpar` safeguarded iteration, and the `ftol`/`xtol`/`gtol`/`maxfev`
//! termination tests. Which root is found from a given start depends on these rules, which is
//! why they are reproduced instead of calling a generic root finder.

/// Settings of one solve (the names of MINPACK's arguments).
#[derive(Clone, Copy, Debug)]
pub struct LmSettings {
    /// Relative reduction tolerance of the sum of squares.
    pub ftol: f64,
    /// Relative step tolerance.
    pub xtol: f64,
    /// Gradient (cosine) tolerance.
    pub gtol: f64,
    /// Maximum number of residual evaluations (not counting the Jacobian's).
    pub maxfev: usize,
    /// Initial trust-region factor.
    pub step_factor: f64,
}

const MACHEP: f64 = 1.2e-16;
const DWARF: f64 = 1.0e-38;
const JACOBIAN_STEP: f64 = 1e-5;

/// Minimises f(x)² from `x0`; returns the final x.
pub fn lm_solve_1d(f: impl Fn(f64) -> f64, x0: f64, s: &LmSettings) -> f64 {
    let mut x = x0;
    let mut fvec = f(x);
    let mut nfev = 1usize;
    let mut fnorm = fvec.abs();
    let mut par = 0.0f64;
    let mut iter = 1usize;
    let mut diag = 0.0f64;
    let mut delta = 0.0f64;
    let mut xnorm = 0.0f64;
    loop {
        // Outer loop: Jacobian by a forward difference.
        let fjac = (f(x + JACOBIAN_STEP) - fvec) / JACOBIAN_STEP;
        // 1×1 QR: R = −J (Householder sign convention), column norm |J|, Qᵀf = −f.
        let acnorm = fjac.abs();
        let rdiag = -fjac;
        if iter == 1 {
            diag = if acnorm == 0.0 { 1.0 } else { acnorm };
            xnorm = (diag * x).abs();
            delta = s.step_factor * xnorm;
            if delta.abs() <= 1e-4 {
                delta = s.step_factor;
            }
        }
        let qtf = if fjac != 0.0 { -fvec } else { fvec };
        // Scaled gradient norm.
        let mut gnorm = 0.0f64;
        if fnorm != 0.0 && acnorm != 0.0 {
            gnorm = (rdiag * (qtf / fnorm) / acnorm).abs();
        }
        if gnorm <= s.gtol {
            return x;
        }
        diag = diag.max(acnorm);
        // Inner loop.
        loop {
            let step = -lmpar_1d(rdiag, diag, qtf, delta, &mut par);
            let x_trial = x + step;
            let pnorm = (diag * step).abs();
            if iter == 1 {
                delta = delta.min(pnorm);
            }
            let f_trial = f(x_trial);
            nfev += 1;
            let fnorm1 = f_trial.abs();
            let mut actred = -1.0;
            if 0.1 * fnorm1 < fnorm {
                let t = fnorm1 / fnorm;
                actred = 1.0 - t * t;
            }
            let temp1 = (rdiag * step).abs() / fnorm;
            let temp2 = (par.sqrt() * pnorm) / fnorm;
            let prered = temp1 * temp1 + (temp2 * temp2) / 0.5;
            let dirder = -(temp1 * temp1 + temp2 * temp2);
            let ratio = if prered != 0.0 { actred / prered } else { 0.0 };
            if ratio <= 0.25 {
                let mut temp = if actred >= 0.0 {
                    0.5
                } else {
                    0.5 * dirder / (dirder + 0.5 * actred)
                };
                if 0.1 * fnorm1 >= fnorm || temp < 0.1 {
                    temp = 0.1;
                }
                delta = temp * delta.min(pnorm / 0.1);
                par /= temp;
            } else if par == 0.0 || ratio >= 0.75 {
                delta = pnorm / 0.5;
                par *= 0.5;
            }
            if ratio >= 0.0001 {
                x = x_trial;
                fvec = f_trial;
                xnorm = (diag * x).abs();
                fnorm = fnorm1;
                iter += 1;
            }
            let small_reduction = actred.abs() <= s.ftol && prered <= s.ftol && 0.5 * ratio <= 1.0;
            if small_reduction || delta <= s.xtol * xnorm {
                return x;
            }
            if nfev >= s.maxfev
                || (actred.abs() <= MACHEP && prered <= MACHEP && 0.5 * ratio <= 1.0)
                || delta <= MACHEP * xnorm
                || gnorm <= MACHEP
            {
                return x;
            }
            if ratio >= 0.0001 {
                break;
            }
        }
    }
}

/// MINPACK `lmpar` for n = 1: the Levenberg parameter `par` for trust radius `delta` with
/// R = `r`, scaling `d` and Qᵀf = `qtb`; returns x solving (R² + par d²) x = R qtb (the step is
/// −x).
fn lmpar_1d(r: f64, d: f64, qtb: f64, delta: f64, par: &mut f64) -> f64 {
    let singular = r == 0.0;
    // Gauss–Newton direction.
    let mut x = if singular { 0.0 } else { qtb / r };
    let mut dxnorm = (d * x).abs();
    let mut fp = dxnorm - delta;
    if fp <= 0.1 * delta {
        *par = 0.0;
        return x;
    }
    let mut parl = 0.0;
    if !singular {
        let w = d * ((d * x) / dxnorm) / r;
        let t = w.abs();
        parl = ((fp / delta) / t) / t;
    }
    let gnorm = (r * qtb / d).abs();
    let mut paru = gnorm / delta;
    if paru == 0.0 {
        paru = DWARF / delta.min(0.1);
    }
    *par = par.max(parl).min(paru);
    if *par == 0.0 {
        *par = gnorm / dxnorm;
    }
    let mut iter = 0;
    loop {
        iter += 1;
        if *par == 0.0 {
            *par = DWARF.max(0.001 * paru);
        }
        let (xx, sdiag) = qrsolv_1d(r, par.sqrt() * d, qtb);
        x = xx;
        dxnorm = (d * x).abs();
        let fp_old = fp;
        fp = dxnorm - delta;
        if fp.abs() <= 0.1 * delta || (parl == 0.0 && fp <= fp_old && fp_old < 0.0) || iter == 10 {
            return x;
        }
        let w = d * ((d * x) / dxnorm) / sdiag;
        let t = w.abs();
        let parc = ((fp / delta) / t) / t;
        if fp > 0.0 {
            parl = parl.max(*par);
        }
        if fp < 0.0 {
            paru = paru.min(*par);
        }
        *par = parl.max(*par + parc);
    }
}

/// MINPACK `qrsolv` for n = 1: solves (r² + dd²) x = r qtb with one Givens rotation that
/// eliminates `dd` against `r`; returns x and the rotated diagonal (|·| = sqrt(r² + dd²)).
fn qrsolv_1d(r: f64, dd: f64, qtb: f64) -> (f64, f64) {
    let mut rkk = r;
    let mut wa = qtb;
    if dd != 0.0 {
        let (sin, cos) = if rkk.abs() < dd.abs() {
            let cotan = rkk / dd;
            let sin = 0.5 / (0.25 + 0.25 * cotan * cotan).sqrt();
            (sin, sin * cotan)
        } else {
            let tan = dd / rkk;
            let cos = 0.5 / (0.25 + 0.25 * tan * tan).sqrt();
            (cos * tan, cos)
        };
        rkk = cos * rkk + sin * dd;
        wa *= cos;
    }
    let sdiag = rkk;
    let x = if sdiag == 0.0 { 0.0 } else { wa / sdiag };
    (x, sdiag)
}

#[cfg(test)]
mod tests {
    use super::*;

    // A smooth root: the final Newton-like steps leave an error far below the 1e-9 tolerance.
    #[test]
    fn finds_sqrt2() {
        let s = LmSettings {
            ftol: 1e-4,
            xtol: 1e-4,
            gtol: 0.0,
            maxfev: 500,
            step_factor: 0.2,
        };
        let x = lm_solve_1d(|x| x * x - 2.0, 1.0, &s);
        assert!((x - 2f64.sqrt()).abs() < 1e-9, "{x}");
    }
}
