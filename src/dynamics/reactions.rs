//! Reaction loads at a state: what each mobilizer (joint) and each constraint transmits, with
//! the model's forces and controls acting — the grip task reads the weld between the massless
//! dynamometer and the third metacarpal, the pinch task the weld constraint holding the thumb
//! tip.

use super::controls::ControlSource;
use super::forward::{Forward, InitialState, MuscleRecord};
use super::model_forces::{ForceWorkspace, ModelForces};
use crate::simbody::{ConstraintForces, SimbodyError, Stage, State as SimState};

impl Forward {
    /// A Simbody state of this simulator's system holding `state`.
    pub(crate) fn sim_state(&self, state: &InitialState) -> Result<SimState, SimbodyError> {
        let sys = self.system();
        let mut st = sys.default_state()?;
        st.set_time(state.time);
        st.set_q(&state.q)?;
        st.set_u(&state.u)?;
        sys.set_z(&mut st, &state.z)?;
        Ok(st)
    }

    /// `state` realized to accelerations with the force set and `controls`.
    fn realized_at_acceleration(
        &self,
        state: &InitialState,
        controls: &dyn ControlSource,
    ) -> Result<SimState, SimbodyError> {
        let mut st = self.sim_state(state)?;
        let mut ws = ForceWorkspace::new(self.model(), self.forces());
        let mut force = ModelForces {
            model: self.model(),
            forces: self.forces(),
            controls,
            workspace: &mut ws,
        };
        self.system()
            .realize_with_force(&mut st, Stage::Acceleration, &mut force)?;
        Ok(st)
    }
}

/// Reaction loads at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct Reactions {
    /// Per Simbody body (model body order): the load its mobilizer applies to it, at the
    /// origin of its mobilizer frame M (the joint's child frame for a joint that is not
    /// reversed): moment (N·m) then force (N), in Ground.
    pub mobilizers: Vec<[f64; 6]>,
    /// Per system constraint ([`crate::Model::constraints`] order): the forces it applies
    /// (zero if disabled).
    pub constraints: Vec<ConstraintForces>,
}

impl Forward {
    /// Realizes `state` to accelerations with the force set and `controls` and returns every
    /// mobilizer's and constraint's reaction load.
    pub fn reactions(
        &self,
        state: &InitialState,
        controls: &dyn ControlSource,
    ) -> Result<Reactions, SimbodyError> {
        let sys = self.system();
        let st = self.realized_at_acceleration(state, controls)?;
        let nb = sys.num_bodies();
        let mut flat = vec![0.0; 6 * nb];
        sys.mobilizer_reaction_forces(&st, &mut flat)?;
        let mobilizers = flat
            .chunks_exact(6)
            .map(|c| [c[0], c[1], c[2], c[3], c[4], c[5]])
            .collect();
        let constraints = (0..sys.num_constraints())
            .map(|c| sys.constraint_forces(&st, c))
            .collect::<Result<_, _>>()?;
        Ok(Reactions {
            mobilizers,
            constraints,
        })
    }
}

/// The time derivatives of a state, as the integrator sees them.
#[derive(Clone, Debug, PartialEq)]
pub struct StateDerivatives {
    /// q̇ in system layout.
    pub qdot: Vec<f64>,
    /// u̇ in system layout.
    pub udot: Vec<f64>,
    /// ż in [`crate::forces::ForceSet::state_names`] order.
    pub zdot: Vec<f64>,
}

impl Forward {
    /// q̇, u̇ and ż at `state` with the force set and `controls` (the equations of motion the
    /// integrator integrates, evaluated once).
    pub fn derivatives(
        &self,
        state: &InitialState,
        controls: &dyn ControlSource,
    ) -> Result<StateDerivatives, SimbodyError> {
        let sys = self.system();
        let st = self.realized_at_acceleration(state, controls)?;
        let mut d = StateDerivatives {
            qdot: vec![0.0; sys.nq()],
            udot: vec![0.0; sys.nu()],
            zdot: vec![0.0; sys.num_auxiliary()],
        };
        st.qdot(&mut d.qdot)?;
        st.udot(&mut d.udot)?;
        sys.zdot(&st, &mut d.zdot)?;
        Ok(d)
    }
}

impl Forward {
    /// Muscle outputs at `state` (one force evaluation), ForceSet muscle order.
    pub fn muscle_outputs(
        &self,
        state: &InitialState,
        controls: &dyn ControlSource,
    ) -> Result<Vec<MuscleRecord>, SimbodyError> {
        let mut st = self.sim_state(state)?;
        let mut ws = ForceWorkspace::new(self.model(), self.forces());
        self.evaluate_records(&mut st, controls, &mut ws)
    }
}

/// Re-expresses a spatial load (moment about point `from`, force; both in the same frame) as
/// the equivalent load about point `to`: M_to = M_from + (from − to) × F.
pub fn shift_load(load: [f64; 6], from: [f64; 3], to: [f64; 3]) -> [f64; 6] {
    let r = [from[0] - to[0], from[1] - to[1], from[2] - to[2]];
    let f = [load[3], load[4], load[5]];
    [
        load[0] + r[1] * f[2] - r[2] * f[1],
        load[1] + r[2] * f[0] - r[0] * f[2],
        load[2] + r[0] * f[1] - r[1] * f[0],
        f[0],
        f[1],
        f[2],
    ]
}
