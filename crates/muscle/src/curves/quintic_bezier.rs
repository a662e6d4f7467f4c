//! Smooth segmented curves made of quintic Bézier "corner" segments (OpenSim's
//! `SmoothSegmentedFunction` + `SegmentedQuinticBezierToolkit`).
//!
//! A segment is the parametric curve `x(u) = Σᵢ C(5,i)(1−u)^{5−i}uⁱ Xᵢ`, `y(u)` likewise,
//! `u ∈ [0, 1]`. A *corner* joins `(x0, y0)` with slope `s0` to `(x1, y1)` with slope `s1`: with
//! `C` the intersection of the two tangent lines and `c ∈ [0, 1]` the *scaled* curviness
//! (`0.1 + 0.8·curviness`), the control points are
//! `P0 = (x0,y0)`, `P1 = P2 = P0 + c(C − P0)`, `P3 = P4 = P5 + c(C − P5)`, `P5 = (x1,y1)`.
//!
//! Evaluation at `x` inside `[x_first, x_last]` picks the segment with `X0 ≤ x < X5` (the last
//! segment when `x = x_last`), solves `x(u) = x` for `u` (Newton, residual
//! `|x(u) − x| ≤ 100·ε`, as OpenSim) and returns `y(u)`, `dy/dx = y′/x′` and
//! `d²y/dx² = (y″/x′ − y′x″/x′²)/x′`. Outside, the curve continues linearly with the end slope
//! (the second derivative is 0 there). A NaN argument gives NaN.
//!
//! Construction stores the control points and, per segment, the interpolating natural cubic
//! spline of u through 100 samples `(x(uᵢ), uᵢ)` that OpenSim also uses as the Newton starting
//! guess; evaluation allocates nothing.

use crate::MuscleError;
use std::sync::{Arc, Mutex, Weak};

/// OpenSim's Newton tolerance on `|x(u) − x|` (`UTOL = 100·ε`).
const U_TOLERANCE: f64 = 100.0 * f64::EPSILON;
/// OpenSim's Newton iteration cap for the inversion (`MAXITER`).
const NEWTON_ITERATIONS: usize = 20;
/// Samples per segment of the starting-guess spline u(x) (OpenSim: `NUM_SAMPLE_PTS = 100`).
const GUESS_SAMPLES: usize = 100;
/// Iteration cap of the bracketed fallback (bisection guarantees convergence well before).
const FALLBACK_ITERATIONS: usize = 200;

/// Value and first two derivatives of a curve at one abscissa.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSample {
    /// y(x).
    pub value: f64,
    /// dy/dx.
    pub d1: f64,
    /// d²y/dx².
    pub d2: f64,
}

/// One quintic Bézier segment: six x and six y control points.
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticBezierSegment {
    /// X control points X0..X5.
    pub x: [f64; 6],
    /// Y control points Y0..Y5.
    pub y: [f64; 6],
    /// Starting guess for the inversion: natural cubic spline of u through
    /// `(x(uᵢ), uᵢ)`, `uᵢ = i/99` (OpenSim fits the same interpolating spline); `None` if the
    /// samples are not increasing (then Newton starts at u = 0.5). Shared by every segment
    /// with the same x control points (see [`shared_guess`]).
    guess: Option<Arc<NaturalCubicSpline>>,
}

/// An interpolating natural cubic spline (second derivative 0 at both ends), used for the
/// starting guess u(x). Built once; evaluation allocates nothing.
///
/// The knot ordinates are `uᵢ = i/(n−1)`, recomputed on use (the same division gives the same
/// bits), and each knot's abscissa and second derivative sit side by side: one evaluation
/// reads a few adjacent cache lines instead of one line in each of several tables (with tens
/// of muscles the tables do not all stay in cache).
#[derive(Debug, Clone, PartialEq)]
struct NaturalCubicSpline {
    /// `BINS/(x[n−1] − x[0])`.
    bin_scale: f64,
    /// Interval lookup: `bins[b]` is the last knot at or before `x[0] + b·(x[n−1] − x[0])/BINS`,
    /// so finding the interval of t costs one multiplication and a step or two.
    bins: [u8; BINS],
    /// Per knot: `[x, second derivative]`, inline (no further pointer to chase).
    knots: [[f64; 2]; GUESS_SAMPLES],
}

/// Number of uniform lookup bins of the starting-guess spline.
const BINS: usize = 128;
/// `n − 1` of the knots as a float: the denominator of the knot ordinates `uᵢ = i/(n − 1)`.
const KNOT_LAST: f64 = (GUESS_SAMPLES - 1) as f64;
// every knot index must fit a lookup bin entry
const _: () = assert!(GUESS_SAMPLES <= 256);

impl NaturalCubicSpline {
    /// Knots `(x[i], i/(n−1))`, `n = GUESS_SAMPLES`; x must be strictly increasing, otherwise
    /// the spline degenerates to `None`.
    fn new(x: &[f64; GUESS_SAMPLES]) -> Option<Self> {
        let n = GUESS_SAMPLES;
        if x.windows(2).any(|w| !(w[1] > w[0])) {
            return None;
        }
        let last = KNOT_LAST;
        let y: Vec<f64> = (0..n).map(|i| i as f64 / last).collect();
        // tridiagonal system for the interior second derivatives (Thomas algorithm)
        let mut m = vec![0.0; n];
        let mut c = vec![0.0; n];
        let mut d = vec![0.0; n];
        for i in 1..n - 1 {
            let h0 = x[i] - x[i - 1];
            let h1 = x[i + 1] - x[i];
            let rhs = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
            let diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
            c[i] = h1 / diag;
            d[i] = (rhs - h0 * d[i - 1]) / diag;
        }
        for i in (1..n - 1).rev() {
            m[i] = d[i] - c[i] * m[i + 1];
        }
        let bin_scale = BINS as f64 / (x[n - 1] - x[0]);
        let mut bins = [0u8; BINS];
        let mut k = 0;
        for (b, slot) in bins.iter_mut().enumerate() {
            let start = x[0] + b as f64 / bin_scale;
            while k + 1 < n - 1 && x[k + 1] <= start {
                k += 1;
            }
            *slot = k as u8; // k ≤ n − 2 ≤ 254
        }
        let mut knots = [[0.0; 2]; GUESS_SAMPLES];
        for (k, (&x, &m)) in knots.iter_mut().zip(x.iter().zip(&m)) {
            *k = [x, m];
        }
        Some(Self {
            bin_scale,
            bins,
            knots,
        })
    }

    /// The interval `k ∈ [0, n−2]` with `x[k] ≤ t < x[k+1]` (end intervals extend outward).
    #[inline]
    fn interval(&self, t: f64) -> usize {
        let kn = &self.knots;
        let n = kn.len();
        let b = ((t - kn[0][0]) * self.bin_scale).max(0.0) as usize;
        let mut k = self.bins[b.min(BINS - 1)] as usize;
        // the bin is only a starting point: settle on the exact interval either way
        while k > 0 && kn[k][0] > t {
            k -= 1;
        }
        while k + 1 < n - 1 && kn[k + 1][0] <= t {
            k += 1;
        }
        k
    }

    #[inline]
    fn value(&self, t: f64) -> f64 {
        let k = self.interval(t);
        let [x0, m0] = self.knots[k];
        let [x1, m1] = self.knots[k + 1];
        let (y0, y1) = (k as f64 / KNOT_LAST, (k + 1) as f64 / KNOT_LAST);
        let h = x1 - x0;
        let a = (x1 - t) / h;
        let b = (t - x0) / h;
        a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * (h * h) / 6.0
    }
}

/// Starting-guess splines already built, by the bits of their segment's x control points.
/// Muscles of one model mostly share their (normalised) curves; one shared spline instead of
/// one per muscle keeps the tables of a whole muscle set in cache. Entries die with their
/// last segment.
static GUESS_SPLINES: Mutex<Vec<([u64; 6], Weak<NaturalCubicSpline>)>> = Mutex::new(Vec::new());

/// The starting-guess spline of a segment with x control points `x`: the spline through
/// `(x(uᵢ), uᵢ)`, shared with any live segment with the same control points (the same
/// numbers give the same spline, so sharing changes no result).
fn shared_guess(x: &[f64; 6]) -> Option<Arc<NaturalCubicSpline>> {
    let key = x.map(f64::to_bits);
    let build = || {
        let mut xs = [0.0; GUESS_SAMPLES];
        for (i, v) in xs.iter_mut().enumerate() {
            *v = bezier(x, i as f64 / (GUESS_SAMPLES - 1) as f64, 0);
        }
        NaturalCubicSpline::new(&xs).map(Arc::new)
    };
    // A poisoned lock only means another thread panicked mid-update of this cache; the
    // entries themselves stay valid, and building afresh is always correct.
    let Ok(mut cache) = GUESS_SPLINES.lock() else {
        return build();
    };
    if let Some(sp) = cache
        .iter()
        .find(|(k, _)| *k == key)
        .and_then(|(_, w)| w.upgrade())
    {
        return Some(sp);
    }
    let sp = build()?;
    cache.retain(|(k, w)| *k != key && w.strong_count() > 0);
    cache.push((key, Arc::downgrade(&sp)));
    Some(sp)
}

/// The quintic Bézier polynomial `Σ C(5,i)(1−u)^{5−i}uⁱ pᵢ` (order 0) and its first and second
/// u-derivatives (orders 1, 2), in Bernstein form on the control-point differences:
/// `B′ = 5 Σ C(4,i)(1−u)^{4−i}uⁱ Δpᵢ`, `B″ = 20 Σ C(3,i)(1−u)^{3−i}uⁱ Δ²pᵢ`.
///
/// OpenSim expands the Bernstein weights in powers of u instead; where dy/du nearly vanishes
/// (the flat ends of the FV curve) that form loses ~1e-14 absolute to cancellation, which the
/// difference form avoids (checked against 40-digit arithmetic, see the crate's tests).
#[inline]
fn bezier(p: &[f64; 6], u: f64, order: usize) -> f64 {
    let v = 1.0 - u;
    match order {
        0 => {
            let (u2, v2) = (u * u, v * v);
            let (u3, v3) = (u2 * u, v2 * v);
            v3 * v2 * p[0]
                + 5.0 * v2 * v2 * u * p[1]
                + 10.0 * v3 * u2 * p[2]
                + 10.0 * v2 * u3 * p[3]
                + 5.0 * v * u2 * u2 * p[4]
                + u3 * u2 * p[5]
        }
        1 => {
            let (u2, v2) = (u * u, v * v);
            5.0 * (v2 * v2 * (p[1] - p[0])
                + 4.0 * v2 * v * u * (p[2] - p[1])
                + 6.0 * v2 * u2 * (p[3] - p[2])
                + 4.0 * v * u2 * u * (p[4] - p[3])
                + u2 * u2 * (p[5] - p[4]))
        }
        _ => {
            20.0 * (v * v * v * (p[2] - 2.0 * p[1] + p[0])
                + 3.0 * v * v * u * (p[3] - 2.0 * p[2] + p[1])
                + 3.0 * v * u * u * (p[4] - 2.0 * p[3] + p[2])
                + u * u * u * (p[5] - 2.0 * p[4] + p[3]))
        }
    }
}

impl QuinticBezierSegment {
    /// Builds a segment from explicit control points.
    pub fn new(x: [f64; 6], y: [f64; 6]) -> Self {
        Self {
            x,
            y,
            guess: shared_guess(&x),
        }
    }

    /// The corner segment from `(x0, y0)` with slope `dydx0` to `(x1, y1)` with slope `dydx1`;
    /// `c` is the scaled curviness (`0.1 + 0.8·curviness`), in `[0, 1]`.
    ///
    /// Errors (as OpenSim) if `c ∉ [0, 1]` or the tangent intersection does not form a
    /// C-shaped corner (the chord must be longer than both distances to the intersection).
    #[allow(clippy::too_many_arguments)]
    pub fn corner(
        curve: &'static str,
        x0: f64,
        y0: f64,
        dydx0: f64,
        x1: f64,
        y1: f64,
        dydx1: f64,
        c: f64,
    ) -> Result<Self, MuscleError> {
        if !(0.0..=1.0).contains(&c) {
            return Err(MuscleError::InvalidCurveParameter {
                curve,
                message: format!("scaled curviness {c} must be in [0, 1]"),
            });
        }
        // intersection of the two tangent lines (midpoint abscissa if nearly parallel)
        let xc = if (dydx0 - dydx1).abs() > f64::EPSILON.sqrt() {
            (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
        } else {
            (x1 + x0) / 2.0
        };
        let yc = (xc - x1) * dydx1 + y1;
        // the corner must be C-shaped: chord longer than both legs
        let leg0 = (xc - x0).powi(2) + (yc - y0).powi(2);
        let leg1 = (xc - x1).powi(2) + (yc - y1).powi(2);
        let chord = (x1 - x0).powi(2) + (y1 - y0).powi(2);
        if !(chord > leg0 && chord > leg1) {
            return Err(MuscleError::InvalidCurveParameter {
                curve,
                message: format!(
                    "the tangent lines at ({x0}, {y0}) slope {dydx0} and ({x1}, {y1}) slope \
                     {dydx1} do not form a C-shaped corner"
                ),
            });
        }
        let xm0 = x0 + c * (xc - x0);
        let ym0 = y0 + c * (yc - y0);
        let xm1 = x1 + c * (xc - x1);
        let ym1 = y1 + c * (yc - y1);
        Ok(Self::new(
            [x0, xm0, xm0, xm1, xm1, x1],
            [y0, ym0, ym0, ym1, ym1, y1],
        ))
    }

    /// Solves `x(u) = x` for `u ∈ [0, 1]` (x must lie in `[X0, X5]`): OpenSim's Newton
    /// iteration (spline starting guess, u clamped to [0, 1], stop at `|x(u) − x| ≤ 100ε`, at
    /// most 20 steps); where OpenSim would give up, a bracketed Newton/bisection finishes.
    fn solve_u(&self, x: f64) -> f64 {
        let mut u = match &self.guess {
            Some(g) => g.value(x).clamp(0.0, 1.0),
            None => 0.5,
        };
        let mut f = bezier(&self.x, u, 0) - x;
        let mut iter = 0;
        while f.abs() > U_TOLERANCE && iter < NEWTON_ITERATIONS {
            let df = bezier(&self.x, u, 1);
            if df.abs() > 0.0 {
                u = (u - f / df).clamp(0.0, 1.0);
                f = bezier(&self.x, u, 0) - x;
            } else {
                break;
            }
            iter += 1;
        }
        if f.abs() <= U_TOLERANCE {
            return u;
        }
        self.solve_u_bracketed(x)
    }

    /// Safeguarded Newton on `[0, 1]` (x(u) is non-decreasing on a valid corner).
    fn solve_u_bracketed(&self, x: f64) -> f64 {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let mut u = 0.5;
        for _ in 0..FALLBACK_ITERATIONS {
            let f = bezier(&self.x, u, 0) - x;
            if f.abs() <= U_TOLERANCE {
                break;
            }
            if f < 0.0 {
                lo = u;
            } else {
                hi = u;
            }
            let df = bezier(&self.x, u, 1);
            let un = u - f / df;
            u = if df > 0.0 && un > lo && un < hi {
                un
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= f64::EPSILON {
                break;
            }
        }
        u
    }

    /// Value and first two derivatives at parameter `u`.
    /// Derivatives up to `max_order` (0, 1 or 2) are computed; higher ones are left NaN.
    #[inline]
    fn sample_at_u(&self, u: f64, max_order: u8) -> CurveSample {
        let value = bezier(&self.y, u, 0);
        if max_order == 0 {
            return CurveSample {
                value,
                d1: f64::NAN,
                d2: f64::NAN,
            };
        }
        let dxdu = bezier(&self.x, u, 1);
        let dydu = bezier(&self.y, u, 1);
        let d1 = dydu / dxdu;
        if max_order == 1 {
            return CurveSample {
                value,
                d1,
                d2: f64::NAN,
            };
        }
        let d2xdu2 = bezier(&self.x, u, 2);
        let d2ydu2 = bezier(&self.y, u, 2);
        let inv = 1.0 / dxdu;
        CurveSample {
            value,
            d1,
            d2: (d2ydu2 * inv - dydu / (dxdu * dxdu) * d2xdu2) * inv,
        }
    }
}

/// A chain of quintic Bézier segments with linear extrapolation outside `[x0, x1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothSegmentedCurve {
    segments: Vec<QuinticBezierSegment>,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    dydx0: f64,
    dydx1: f64,
}

impl SmoothSegmentedCurve {
    /// A curve from its segments (ordered, contiguous), domain `[x0, x1]`, end values
    /// `y0`, `y1` and the extrapolation slopes `dydx0` (left) and `dydx1` (right).
    pub fn new(
        segments: Vec<QuinticBezierSegment>,
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
        (dydx0, dydx1): (f64, f64),
    ) -> Self {
        Self {
            segments,
            x0,
            x1,
            y0,
            y1,
            dydx0,
            dydx1,
        }
    }

    /// The segments.
    pub fn segments(&self) -> &[QuinticBezierSegment] {
        &self.segments
    }

    /// Domain `[x0, x1]` of the Bézier part.
    pub fn domain(&self) -> (f64, f64) {
        (self.x0, self.x1)
    }

    /// Value, slope and curvature at `x` (linear extrapolation outside the domain; NaN for NaN).
    pub fn sample(&self, x: f64) -> CurveSample {
        self.eval(x, 2)
    }

    /// Evaluation up to derivative order `max_order` (higher orders NaN inside the domain).
    #[inline]
    fn eval(&self, x: f64, max_order: u8) -> CurveSample {
        if x < self.x0 {
            return CurveSample {
                value: self.y0 + self.dydx0 * (x - self.x0),
                d1: self.dydx0,
                d2: 0.0,
            };
        }
        if x > self.x1 {
            return CurveSample {
                value: self.y1 + self.dydx1 * (x - self.x1),
                d1: self.dydx1,
                d2: 0.0,
            };
        }
        if x.is_nan() {
            return CurveSample {
                value: f64::NAN,
                d1: f64::NAN,
                d2: f64::NAN,
            };
        }
        let n = self.segments.len();
        let seg = self
            .segments
            .iter()
            .find(|s| x >= s.x[0] && x < s.x[5])
            .unwrap_or(&self.segments[n - 1]);
        seg.sample_at_u(seg.solve_u(x), max_order)
    }

    /// y(x).
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        self.eval(x, 0).value
    }

    /// (y(x), dy/dx).
    #[inline]
    pub fn value_and_derivative(&self, x: f64) -> (f64, f64) {
        let s = self.eval(x, 1);
        (s.value, s.d1)
    }

    /// The derivative of order 0, 1 or 2 (OpenSim's `calcDerivative(x, order)`); `None` for
    /// other orders.
    pub fn derivative(&self, x: f64, order: usize) -> Option<f64> {
        let s = self.eval(x, order.min(2) as u8);
        match order {
            0 => Some(s.value),
            1 => Some(s.d1),
            2 => Some(s.d2),
            _ => None,
        }
    }
}

/// OpenSim's curviness scaling: `c = 0.1 + 0.8·curviness`.
#[inline]
pub fn scale_curviness(curviness: f64) -> f64 {
    0.1 + 0.8 * curviness
}

#[cfg(test)]
mod tests {
    use super::*;

    // Analytic: a corner with equal slopes on a straight line reproduces the line. Tolerance
    // 3e-14: the inversion stops at |x(u) − x| ≤ 100ε = 2.2e-14, and dy/dx = 1.
    #[test]
    fn straight_corner_is_a_line() {
        let s = QuinticBezierSegment::corner("test", 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.5);
        // parallel tangents ⇒ xC = midpoint; the corner is still valid and linear
        let s = s.unwrap();
        let c = SmoothSegmentedCurve::new(vec![s], (0.0, 1.0), (0.0, 1.0), (1.0, 1.0));
        for k in 0..=20 {
            let x = k as f64 / 20.0;
            let v = c.sample(x);
            assert!((v.value - x).abs() < 3e-14, "{x}: {v:?}");
            assert!((v.d1 - 1.0).abs() < 1e-12, "{x}: {v:?}");
        }
        assert_eq!(c.value(2.0), 2.0);
        assert_eq!(c.derivative(-1.0, 2), Some(0.0));
        assert!(c.value(f64::NAN).is_nan());
    }

    // The binned interval lookup must agree exactly with a binary search.
    #[test]
    fn spline_interval_lookup_is_exact() {
        let seg = QuinticBezierSegment::corner("t", 0.0, 0.0, 0.0, 1.0, 1.0, 3.0, 0.7).unwrap();
        let sp: &NaturalCubicSpline = seg.guess.as_ref().unwrap();
        let xs: Vec<f64> = sp.knots.iter().map(|k| k[0]).collect();
        let n = xs.len();
        let mut ts: Vec<f64> = xs.clone();
        ts.extend((0..=1000).map(|i| i as f64 / 1000.0));
        ts.extend(
            xs.iter()
                .map(|v| v - 1e-17)
                .chain(xs.iter().map(|v| v + 1e-17)),
        );
        for t in ts {
            let want = match xs.partition_point(|&v| v <= t) {
                0 => 0,
                p if p >= n => n - 2,
                p => p - 1,
            };
            assert_eq!(sp.interval(t), want, "t = {t}");
        }
    }

    #[test]
    fn bad_corner_is_an_error() {
        assert!(QuinticBezierSegment::corner("t", 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.5).is_ok());
        assert!(QuinticBezierSegment::corner("t", 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.5).is_err());
        // tangent intersection behind the start point
        assert!(QuinticBezierSegment::corner("t", 0.0, 0.0, -1.0, 1.0, 1.0, -1.0, 0.5).is_err());
    }
}
