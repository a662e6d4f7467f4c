//! OpenSim's frame-to-frame assembly (`AssemblySolver::track`), which AnalyzeTool uses: a
//! small wrapper over [`State`] internals until `handsim::model` offers it.
//!
//! OpenSim keeps one `SimTK::Assembler` per model. Its first `Model::assemble` (in
//! `initSystem`) initialises it from the state; every later call only moves the goals (each
//! non-dependent, unlocked coordinate's target = its value in the state passed in) and runs the
//! optimiser from the Assembler's *internal* configuration, i.e. from the previous solution,
//! not from the q just set. The optimiser stops at `assembly_accuracy` on its cost, so the
//! result keeps independent coordinates only approximately at their targets (up to ~1e-5 rad
//! on ARMS) and depends on the history. [`Tracker::track`] reproduces that: start from the last
//! solution, goals at the given targets.
//!
//! Differences that remain: Simbody's `Assembler::assemble` (used here, a fresh Assembler per
//! call) also reverts to the start if it started feasible and the cost grew, which `track`
//! does not; and after assembly handsim projects u onto the velocity constraints (OpenSim's
//! `Model::assemble` leaves u as set). Neither changes q in practice.

use crate::model::{State, StateError};
use crate::simbody::{AssemblySpec, Stage};

/// OpenSim's projection accuracy (`projectU(1e-10)`).
const PROJECTION_ACCURACY: f64 = 1e-10;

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
    /// assembler starts from the previous solution. On return the state holds the solution,
    /// its speeds are the state's speeds projected onto the velocity constraints.
    pub fn track(&mut self, st: &mut State, targets: &[f64]) -> Result<(), StateError> {
        let model = std::sync::Arc::clone(st.model());
        if !model.has_constraint_set {
            // OpenSim only projects (no Assembler) when the ConstraintSet is empty.
            st.set_all_q(targets)?;
            st.assemble()?;
            self.internal_q = st.q().to_vec();
            return Ok(());
        }
        let mut spec = st.assembly.clone();
        for goal in &mut spec.tracked {
            let i = model
                .coordinates
                .iter()
                .position(|c| c.coordinate == goal.coordinate)
                .ok_or_else(|| {
                    StateError::Index("tracked coordinate missing from the model".into())
                })?;
            goal.value = Some(targets[i]);
        }
        // start from the previous solution (locked coordinates at their values in `targets`)
        let start: Vec<f64> = model
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if c.locked {
                    targets[i]
                } else {
                    self.internal_q[i]
                }
            })
            .collect();
        if Self::assemble_from(st, &start, &spec).is_err() {
            // OpenSim: when track() throws, Model::assemble re-initialises the assembler from
            // the state passed in (the targets) and assembles from there.
            st.set_all_q(targets)?;
            st.assemble()?;
        }
        self.internal_q = st.q().to_vec();
        Ok(())
    }

    /// Assembles `st` starting at `start` (typed-model order) towards the goals of `spec`,
    /// then projects u; reads the result back into the state's q/u.
    fn assemble_from(st: &mut State, start: &[f64], spec: &AssemblySpec) -> Result<(), StateError> {
        let model = std::sync::Arc::clone(st.model());
        st.set_all_q(start)?;
        st.sim.set_q(&st.q)?;
        st.sim.set_u(&st.u)?;
        st.dirty = false;
        st.system.assemble(&mut st.sim, spec)?;
        st.system.realize(&mut st.sim, Stage::Velocity)?;
        st.system.project_u(&mut st.sim, PROJECTION_ACCURACY)?;
        st.sim.q(&mut st.q)?;
        st.sim.u(&mut st.u)?;
        for (i, c) in model.coordinates.iter().enumerate() {
            st.cq[i] = st.q[c.q_index];
            st.cu[i] = st.u[c.u_index];
        }
        st.realized = false;
        st.coupling_valid.iter_mut().for_each(|v| *v = false);
        Ok(())
    }
}
