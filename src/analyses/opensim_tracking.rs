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
