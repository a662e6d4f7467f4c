//! OpenSim's frame-to-frame assembly (`AssemblySolver::track`), which AnalyzeTool uses.
//!
//! OpenSim keeps one `SimTK::Assembler` per model. Its first `Model::assemble` (in
//! `initSystem`) initialises it from the state; every later call only moves the goals (each
//! non-dependent, unlocked coordinate's target = its value in the state passed in) and runs the
//! optimiser from the Assembler's *internal* configuration, i.e. from the previous solution,
//! not from the q just set. The optimiser stops at `assembly_accuracy` on its cost, so the
//! result keeps independent coordinates only approximately at their targets (up to ~1e-5 rad
//! on ARMS) and depends on the history. [`Tracker::track`] reproduces that with
//! [`State::assemble_from`]: start from the last solution, goals at the given targets.
//!
//! Measured on the ARMS sweep: every frame after the first matches OpenSim's AnalyzeTool to
//! rounding (lengths ≤ 1e-13 m). The first frame differs by up to 2e-7 m: its first-sweep step
//! is a long jump from the default posture, after which Simbody 3.7 (linked here) and 3.9
//! (inside OpenSim 4.6) stop their optimisers at different points; solving that step or the
//! initial assembly more tightly (1e-13) does not bring it closer to OpenSim's 1e-9 solution.

use crate::model::{State, StateError};

/// The configuration OpenSim's Assembler carries from one `Model::assemble` to the next.
#[derive(Clone, Debug)]
pub struct Tracker {
    /// Coordinate values (typed-model order) of the last solution.
    internal_q: Vec<f64>,
}

impl Tracker {
    /// OpenSim's `initSystem`: the state's current q assembled from scratch (normally the
    /// defaults of a new state).
    pub fn init(st: &mut State) -> Result<Tracker, StateError> {
        st.assemble()?;
        Ok(Tracker {
            internal_q: st.q().to_vec(),
        })
    }

    /// Makes `q` the configuration the next [`Tracker::track`] starts from.
    pub fn reset(&mut self, q: &[f64]) {
        self.internal_q = q.to_vec();
    }

    /// OpenSim's `Model::assemble` on a state whose coordinates were set to `targets`
    /// (typed-model order; entries of dependent or locked coordinates are not goals): the
    /// assembler starts from the previous solution. If that fails, OpenSim re-initialises the
    /// assembler from the state passed in, and so does this (assembles at `targets`). If that
    /// fails too, OpenSim relaxes the constraints into weighted goals (weight 20) and takes
    /// that solution; handsim cannot relax them, and instead retries from the previous
    /// solution with a looser accuracy ([`RELAXED_ACCURACIES`]), which accepts a comparable
    /// constraint error. Returns the accuracy that succeeded if it was a relaxed one. On
    /// success the state holds the solution.
    pub fn track(&mut self, st: &mut State, targets: &[f64]) -> Result<Option<f64>, StateError> {
        let start = self.internal_q.clone();
        let mut relaxed = None;
        if st.assemble_from(&start, targets).is_err() {
            st.set_all_q(targets)?;
            if let Err(e) = st.assemble() {
                let nominal = st.model().assembly_accuracy();
                let mut last = Err(e);
                for &a in RELAXED_ACCURACIES {
                    st.set_assembly_accuracy(a);
                    last = st.assemble_from(&start, targets);
                    if last.is_ok() {
                        relaxed = Some(a);
                        break;
                    }
                }
                st.set_assembly_accuracy(nominal);
                last?;
            }
        }
        self.internal_q = st.q().to_vec();
        Ok(relaxed)
    }
}

/// Assembler accuracies tried, in order, when an assembly fails at the model's accuracy
/// (Simbody's constraint tolerance is a tenth of the accuracy: 1e-8, 1e-6).
pub const RELAXED_ACCURACIES: &[f64] = &[1e-7, 1e-5];

/// `q` (typed-model order) with every locked coordinate at its lock value. OpenSim's
/// `Coordinate::setValue` refuses to move a locked coordinate, so the states AnalyzeTool forms
/// keep it at the value `initSystem` locked it at (its `default_value`), whatever the motion's
/// column says (behaviour 62).
pub(crate) fn with_lock_values(model: &crate::Model, mut q: Vec<f64>) -> Vec<f64> {
    for (i, c) in model.coordinates().iter().enumerate() {
        if c.locked {
            q[i] = c.default_value;
        }
    }
    q
}

/// The configuration of every analysed frame of `motion` as AnalyzeTool gives it to its
/// analyses (typed-model coordinate order): `passes − 1` tracking sweeps over every frame of
/// the file (padding included) produce the targets, and a last sweep over the analysed frames
/// tracks them (see [`crate::analyses::analyze_tool`]). Locked coordinates stay at their lock
/// value (`default_value`) as OpenSim's `Coordinate::setValue` keeps them. A frame whose
/// assembly fails keeps its targets (dependent coordinates from the previous solution) and is
/// named in the warnings.
pub(crate) fn tracked_configurations(
    model: &std::sync::Arc<crate::Model>,
    motion: &super::coordinate_motion::CoordinateMotion,
    passes: usize,
) -> Result<(Vec<Vec<f64>>, Vec<String>), StateError> {
    let mut st = State::new(std::sync::Arc::clone(model))?;
    let mut tracker = Tracker::init(&mut st)?;
    let mut warnings = Vec::new();
    let fallback = |targets: &[f64], previous: &[f64]| -> Vec<f64> {
        model
            .coordinates()
            .iter()
            .enumerate()
            .map(|(i, c)| if c.dependent { previous[i] } else { targets[i] })
            .collect()
    };
    let lock_values = |q: Vec<f64>| with_lock_values(model, q);
    let ns = motion.num_sweep_frames();
    let mut sweep: Vec<Vec<f64>> = (0..ns)
        .map(|k| lock_values(motion.sweep_q_frame(k).to_vec()))
        .collect();
    for _ in 1..passes.max(1) {
        for (k, target) in sweep.iter_mut().enumerate() {
            st.set_time(motion.sweep_times[k]);
            st.set_all_u(motion.sweep_u_frame(k))?;
            let previous = st.q().to_vec();
            match tracker.track(&mut st, target) {
                Ok(_) => *target = st.q().to_vec(),
                Err(_) => {
                    let q = fallback(target, &previous);
                    st.set_all_q(&q)?;
                    tracker.reset(&q);
                    *target = q;
                }
            }
        }
    }
    let mut out = Vec::with_capacity(motion.num_frames());
    for k in 0..motion.num_frames() {
        let time = motion.times[k];
        let target = &sweep[motion.sweep_offset + k];
        st.set_time(time);
        st.set_all_u(motion.u_frame(k))?;
        let previous = st.q().to_vec();
        match tracker.track(&mut st, target) {
            Ok(Some(a)) => warnings.push(format!(
                "frame {k} (t = {time} s): assembled only at the relaxed accuracy {a:e}"
            )),
            Ok(None) => {}
            Err(e) => {
                let q = fallback(target, &previous);
                st.set_all_q(&q)?;
                tracker.reset(&q);
                warnings.push(format!(
                    "frame {k} (t = {time} s): assembly failed, constraints not satisfied \
                     there: {}",
                    e.to_string().lines().last().unwrap_or_default()
                ));
            }
        }
        out.push(st.q().to_vec());
    }
    Ok((out, warnings))
}
