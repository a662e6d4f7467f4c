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
    /// assembler from the state passed in, and so does this (assembles at `targets`). On return
    /// the state holds the solution.
    pub fn track(&mut self, st: &mut State, targets: &[f64]) -> Result<(), StateError> {
        let start = self.internal_q.clone();
        if st.assemble_from(&start, targets).is_err() {
            st.set_all_q(targets)?;
            st.assemble()?;
        }
        self.internal_q = st.q().to_vec();
        Ok(())
    }
}
