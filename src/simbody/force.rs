//! Rust-computed forces: the one `Force::Custom` every [`System`] carries calls a
//! [`ForceModel`] back while a call that was given one is running.
//!
//! Every call into Simbody that may evaluate forces takes the force model explicitly
//! ([`System::realize_with_force`], [`super::Integrator::initialize`],
//! [`super::Integrator::step_to`]); the shim makes it the system's *active* callback for the
//! duration of that call only and the custom force adds nothing outside such calls (so plain
//! [`System::realize`] sees gravity alone). Because the active slot lives in the system, a
//! [`System`] is used by one thread at a time — it is `Send`, not `Sync`.
//!
//! The callback is infallible across the boundary: a panic or an `Err` from the model, or a
//! non-finite force, is recorded (with the time) and the C++ side receives NaN forces; the Rust
//! call that was running returns that recorded error as `Err`, taking precedence over whatever
//! Simbody then reported.
//!
//! Muscle states (activation, fibre length) are Simbody auxiliary (Z) states: the custom force
//! allocates [`System::num_auxiliary`] of them in its `realizeTopology` and the same callback
//! that computes the loads returns their derivatives ([`ForceOutput::zdot`]), so Simbody's
//! error-controlled integrators treat z exactly like q and u (OpenSim does the same with its
//! muscles' state variables). No custom `Subsystem` or `Measure` is needed.

use std::panic::{catch_unwind, AssertUnwindSafe};

use super::bridge::ffi;
use super::error::{Context, SimbodyError};
use super::system::{Stage, State, System};

/// What a [`ForceModel`] sees at one evaluation: the state Simbody is evaluating (realized to
/// Stage::Velocity), flattened. Body arrays cover the non-ground bodies in
/// [`super::MultibodyDescription::bodies`] order.
#[derive(Clone, Copy, Debug)]
pub struct ForceInput<'a> {
    /// Time t (s).
    pub time: f64,
    /// Generalized coordinates q (rad, m), length nq.
    pub q: &'a [f64],
    /// Generalized speeds u (rad/s, m/s), length nu.
    pub u: &'a [f64],
    /// X_GB of every body, 12 numbers each (R_GB row-major, then origin in Ground, m), as
    /// [`System::body_transforms`].
    pub transforms: &'a [f64],
    /// Spatial velocity of every body, 6 numbers each (ω in rad/s, then the body origin's
    /// velocity in m/s, both in Ground), as [`System::body_velocities`].
    pub velocities: &'a [f64],
    /// The auxiliary states z (muscle activations, fibre lengths, ...; units the model's),
    /// length [`System::num_auxiliary`]; empty when the system has none.
    pub z: &'a [f64],
}

/// Where a [`ForceModel`] writes its loads. Both arrays are zero on entry; the model adds to
/// them. The system's equations of motion become M u̇ = Jᵀ(F_gravity + F) + τ + (constraint
/// forces) − (Coriolis terms), with F = `body_forces` and τ = `mobility_forces`.
#[derive(Debug)]
pub struct ForceOutput<'a> {
    /// Spatial force on every body, 6 numbers each: torque (N·m) then force (N), in Ground,
    /// the force acting at the body origin (use [`super::add_point_force`] for other points).
    pub body_forces: &'a mut [f64],
    /// Generalized force on every mobility (N·m for rotations, N for translations), length nu.
    pub mobility_forces: &'a mut [f64],
    /// Time derivatives ż of the auxiliary states (length [`System::num_auxiliary`]), which
    /// Simbody's integrator integrates under its error control together with q and u.
    pub zdot: &'a mut [f64],
}

/// A force computed in Rust (muscles, passive and coordinate forces, actuators).
///
/// `calc_force` may be called many times per integrator step (every stage evaluation of the
/// Runge–Kutta method, and on rejected trial steps), so it must depend only on its input (and
/// on data that does not change during a step); it must not keep state across calls that it
/// then uses to compute forces. Potential energy of these forces is reported to Simbody as 0.
pub trait ForceModel {
    /// Adds this model's loads at `input` into `out`. An `Err` aborts the running call.
    fn calc_force(
        &mut self,
        input: &ForceInput<'_>,
        out: &mut ForceOutput<'_>,
    ) -> Result<(), SimbodyError>;
}

/// Applies no force (gravity and constraints only).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoForce;

impl ForceModel for NoForce {
    fn calc_force(
        &mut self,
        _input: &ForceInput<'_>,
        _out: &mut ForceOutput<'_>,
    ) -> Result<(), SimbodyError> {
        Ok(())
    }
}

impl<F> ForceModel for F
where
    F: FnMut(&ForceInput<'_>, &mut ForceOutput<'_>) -> Result<(), SimbodyError>,
{
    fn calc_force(
        &mut self,
        input: &ForceInput<'_>,
        out: &mut ForceOutput<'_>,
    ) -> Result<(), SimbodyError> {
        self(input, out)
    }
}

/// A force model borrowed for one call into Simbody, with the first error it produced.
pub(crate) struct ForceCallback<'a> {
    model: &'a mut dyn ForceModel,
    error: Option<SimbodyError>,
    calls: u64,
}

impl<'a> ForceCallback<'a> {
    /// Wraps `model` for one call.
    pub(crate) fn new(model: &'a mut dyn ForceModel) -> ForceCallback<'a> {
        ForceCallback {
            model,
            error: None,
            calls: 0,
        }
    }

    /// The error the model produced, if any (consumes the callback).
    pub(crate) fn into_error(self) -> Option<SimbodyError> {
        self.error
    }

    /// Number of evaluations so far.
    #[cfg(test)]
    pub(crate) fn calls(&self) -> u64 {
        self.calls
    }
}

/// Merges the outcome of an FFI call with the callback's recorded error: a force-model error
/// wins (it is the cause; Simbody's complaint about NaN forces is a consequence).
pub(crate) fn finish<T>(
    result: Result<T, SimbodyError>,
    cb: ForceCallback<'_>,
) -> Result<T, SimbodyError> {
    match (cb.into_error(), result) {
        (Some(e), _) => Err(e),
        (None, r) => r,
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Callback from the shim's custom force. Never unwinds into C++; returns false (and records
/// the error once) when the model panics, fails or produces non-finite loads.
#[allow(clippy::too_many_arguments)]
pub(crate) fn force_callback(
    cb: &mut ForceCallback<'_>,
    t: f64,
    q: &[f64],
    u: &[f64],
    transforms: &[f64],
    velocities: &[f64],
    z: &[f64],
    body_forces: &mut [f64],
    mobility_forces: &mut [f64],
    zdot: &mut [f64],
) -> bool {
    cb.calls += 1;
    if cb.error.is_some() {
        return false;
    }
    let input = ForceInput {
        time: t,
        q,
        u,
        transforms,
        velocities,
        z,
    };
    let model = &mut *cb.model;
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let mut out = ForceOutput {
            body_forces: &mut *body_forces,
            mobility_forces: &mut *mobility_forces,
            zdot: &mut *zdot,
        };
        model.calc_force(&input, &mut out)
    }));
    let error = match outcome {
        Ok(Ok(())) => {
            if body_forces
                .iter()
                .chain(mobility_forces.iter())
                .all(|x| x.is_finite())
            {
                return true;
            }
            format!("force model produced a non-finite force or state derivative at t = {t} s")
        }
        Ok(Err(e)) => format!("force model failed at t = {t} s: {}", e.message),
        Err(p) => format!("force model panicked at t = {t} s: {}", panic_message(&*p)),
    };
    cb.error = Some(SimbodyError::new(error));
    false
}

impl System {
    /// Realizes `st` through `stage` with `force` as the Rust force: cached results at
    /// Stage::Dynamics and above are dropped first, so forces (and, at Stage::Acceleration,
    /// u̇, q̇ and constraint multipliers) are recomputed with this model. Errors: a failing
    /// force model (its message, with the time) or Simbody's exception.
    pub fn realize_with_force(
        &self,
        st: &mut State,
        stage: Stage,
        force: &mut dyn ForceModel,
    ) -> Result<(), SimbodyError> {
        self.check_owner(st)?;
        let mut cb = ForceCallback::new(force);
        let r = ffi::realize_with_force(self.ffi(), st.ffi_mut(), stage as i32, &mut cb)
            .context(format_args!("realize to {stage:?} with forces"));
        finish(r, cb)
    }

    /// Number of auxiliary (Z) states the Rust force owns (declared in the description).
    pub fn num_auxiliary(&self) -> usize {
        ffi::system_num_auxiliary(self.ffi())
    }

    /// Copies the auxiliary states z of `st` into `out` (length [`System::num_auxiliary`]).
    pub fn z(&self, st: &State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check_owner(st)?;
        ffi::state_get_z(self.ffi(), st.ffi(), out).context("z")
    }

    /// Sets the auxiliary states z of `st` (length [`System::num_auxiliary`]); invalidates
    /// Stage::Dynamics and later.
    pub fn set_z(&self, st: &mut State, z: &[f64]) -> Result<(), SimbodyError> {
        self.check_owner(st)?;
        ffi::state_set_z(self.ffi(), st.ffi_mut(), z).context("set z")
    }

    /// ż of the auxiliary states (length [`System::num_auxiliary`]); needs
    /// Stage::Acceleration.
    pub fn zdot(&self, st: &State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check_owner(st)?;
        ffi::state_get_zdot(self.ffi(), st.ffi(), out).context("zdot")
    }

    /// Kinetic energy and potential energy (J) of `st`, `[kinetic, potential]`. The potential
    /// energy is gravity's (m g·h of each body's mass centre, h along −gravity from Ground's
    /// origin); Rust forces contribute 0. Needs Stage::Dynamics.
    pub fn energy(&self, st: &State) -> Result<[f64; 2], SimbodyError> {
        self.check_owner(st)?;
        let mut e = [0.0; 2];
        ffi::system_energy(self.ffi(), st.ffi(), &mut e).context("energy")?;
        Ok(e)
    }
}

impl State {
    /// Time derivatives of the generalized coordinates q̇ (length nq); needs Stage::Velocity.
    pub fn qdot(&self, out: &mut [f64]) -> Result<(), SimbodyError> {
        ffi::state_get_qdot(self.ffi(), out).context("State::qdot")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One evaluation on a one-body, one-mobility system at time `t`.
    fn call(cb: &mut ForceCallback<'_>, t: f64) -> bool {
        let (mut bf, mut mf) = ([0.0; 6], [0.0; 1]);
        force_callback(
            cb,
            t,
            &[0.0],
            &[0.0],
            &[0.0; 12],
            &[0.0; 6],
            &[],
            &mut bf,
            &mut mf,
            &mut [],
        )
    }

    #[test]
    fn panics_and_errors_are_recorded_not_unwound() {
        let mut panicky = |_: &ForceInput<'_>,
                           _: &mut ForceOutput<'_>|
         -> Result<(), SimbodyError> { panic!("boom") };
        let mut cb = ForceCallback::new(&mut panicky);
        assert!(!call(&mut cb, 0.5));
        // Once failed, it stays failed without calling the model again.
        assert!(!call(&mut cb, 0.6));
        assert_eq!(cb.calls(), 2);
        let e = cb.into_error().expect("recorded");
        assert!(
            e.message.contains("panicked at t = 0.5 s: boom"),
            "{}",
            e.message
        );

        let mut nan = |_: &ForceInput<'_>, out: &mut ForceOutput<'_>| -> Result<(), SimbodyError> {
            out.mobility_forces[0] = f64::NAN;
            Ok(())
        };
        let mut cb = ForceCallback::new(&mut nan);
        assert!(!call(&mut cb, 1.0));
        assert!(cb.into_error().unwrap().message.contains("non-finite"));

        let mut fine = NoForce;
        let mut cb = ForceCallback::new(&mut fine);
        assert!(call(&mut cb, 1.0));
        assert!(cb.into_error().is_none());
    }
}
