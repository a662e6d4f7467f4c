//! OpenSim's `StepFunction` = `SimTK::Function::Step`: a quintic smooth step from `start_value`
//! at `transition_start_time` to `end_value` at `transition_end_time`, with zero first and second
//! derivatives at both ends.
//!
//! With `u = (x − x0)/(x1 − x0)` clamped to `[0, 1]` and `Δy = y1 − y0`:
//!
//! ```text
//! f    = y0 + Δy·(10u³ − 15u⁴ + 6u⁵)        (= y0 before the transition, y1 after it)
//! f'   = Δy/(x1−x0)   · 30u²(u−1)²
//! f''  = Δy/(x1−x0)²  · 60u(1 − 3u + 2u²)
//! f''' = Δy/(x1−x0)³  · (60 + 360u(u−1))
//! ```
//!
//! Derivatives of order above 3 are not available (NaN; Simbody throws).

/// A smooth step; see the module documentation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Step {
    /// `transition_start_time` x0.
    pub start_time: f64,
    /// `transition_end_time` x1 (≠ x0).
    pub end_time: f64,
    /// `start_value` y0.
    pub start_value: f64,
    /// `end_value` y1.
    pub end_value: f64,
}

impl Step {
    /// `1/(x1 − x0)` and its sign, as Simbody precomputes them.
    #[inline]
    fn ranges(&self) -> (f64, f64, f64) {
        let ooxr = 1.0 / (self.end_time - self.start_time);
        let sign = if ooxr > 0.0 {
            1.0
        } else if ooxr < 0.0 {
            -1.0
        } else {
            0.0
        };
        (self.end_value - self.start_value, ooxr, sign)
    }

    /// `u = (x − x0)/(x1 − x0)` clamped to `[0, 1]`.
    #[inline]
    fn adjusted(&self, ooxr: f64, t: f64) -> f64 {
        let u = (t - self.start_time) * ooxr;
        u.clamp(0.0, 1.0)
    }

    /// Value at `t`.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        let (yr, ooxr, sign) = self.ranges();
        if (t - self.start_time) * sign <= 0.0 {
            return self.start_value;
        }
        if (t - self.end_time) * sign >= 0.0 {
            return self.end_value;
        }
        if t.is_nan() {
            return f64::NAN;
        }
        let u = self.adjusted(ooxr, t);
        // stepAny(0, 1, x0, 1/(x1−x0), x) = stepUp(u)
        let f = u * u * u * (10.0 + u * (6.0 * u - 15.0));
        self.start_value + f * yr
    }

    /// Derivative of order 1 to 3 (0 gives the value, higher orders NaN).
    #[inline]
    pub fn derivative(&self, order: usize, t: f64) -> f64 {
        if order == 0 {
            return self.value(t);
        }
        if order > 3 {
            return f64::NAN;
        }
        let (yr, ooxr, sign) = self.ranges();
        if (t - self.start_time) * sign <= 0.0 || (t - self.end_time) * sign >= 0.0 {
            return 0.0 * self.start_value;
        }
        if t.is_nan() {
            return f64::NAN;
        }
        let u = self.adjusted(ooxr, t);
        match order {
            1 => {
                let xxm1 = u * (u - 1.0);
                ooxr * (30.0 * xxm1 * xxm1) * yr
            }
            2 => (ooxr * ooxr) * (60.0 * u * (1.0 + u * (2.0 * u - 3.0))) * yr,
            _ => (ooxr * ooxr * ooxr) * (60.0 + 360.0 * u * (u - 1.0)) * yr,
        }
    }
}
