//! OpenSim's `Sine` function (`OpenSim/Common/Sine.h`).
//!
//! ```text
//! f(x)     = A·sin(ω·x + φ) + offset
//! f^(n)(x) = A·ωⁿ·sin(ω·x + φ + n·π/2)      (n >= 1)
//! ```
//!
//! `sin` and `pow` are the platform's libm functions, as in OpenSim.

/// A sinusoid; see the module documentation.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Sine {
    /// Amplitude A.
    pub amplitude: f64,
    /// Angular frequency ω (rad per unit of x).
    pub omega: f64,
    /// Phase φ (rad).
    pub phase: f64,
    /// Offset added to the value (not to derivatives).
    pub offset: f64,
}

impl Sine {
    /// Value at `t`.
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        self.amplitude * (self.omega * t + self.phase).sin() + self.offset
    }

    /// Derivative of order `order` (0 gives the value).
    #[inline]
    pub fn derivative(&self, order: usize, t: f64) -> f64 {
        if order == 0 {
            return self.value(t);
        }
        let n = order.min(i32::MAX as usize) as i32;
        self.amplitude
            * self.omega.powf(f64::from(n))
            * (self.omega * t + self.phase + f64::from(n) * std::f64::consts::PI / 2.0).sin()
    }
}
