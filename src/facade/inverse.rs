//! The inverse analyses of a [`Simulator`]: OpenSim's InverseDynamicsTool and its
//! StaticOptimization analysis (run by AnalyzeTool) on a coordinates file, written in
//! OpenSim's layout.

use std::path::Path;

use super::error::Result;
use super::simulator::Simulator;
use crate::analyses::inverse_dynamics::inverse_dynamics as run_inverse_dynamics;
use crate::analyses::static_optimization::static_optimization as run_static_optimization;
use crate::analyses::{
    AnalysisError, CoordinateMotion, InverseDynamicsOptions, InverseDynamicsResults,
    StaticOptimizationOptions, StaticOptimizationResults,
};

impl Simulator {
    /// InverseDynamicsTool on a coordinates file (`.mot`/`.sto`): per frame the generalized
    /// forces (`<coord>_moment` / `<coord>_force`, multibody-tree order) that, with the forces
    /// not excluded and gravity, give the splined motion's accelerations, constraints ignored.
    /// [`InverseDynamicsResults::write`] writes OpenSim's file.
    pub fn inverse_dynamics(
        &self,
        coordinates: impl AsRef<Path>,
        options: &InverseDynamicsOptions,
    ) -> Result<InverseDynamicsResults> {
        let path = coordinates.as_ref();
        let table = handsim_storage::read_file(path).map_err(|e| AnalysisError::File {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Ok(run_inverse_dynamics(
            self.osim(),
            self.model(),
            &table,
            &path.display().to_string(),
            options,
        )?)
    }

    /// StaticOptimization over `motion` (read with [`Simulator::read_motion`], as AnalyzeTool
    /// reads it): per frame the actuator controls minimising Σ|x|ᵖ that produce the motion's
    /// accelerations. [`StaticOptimizationResults::write`] writes OpenSim's
    /// `<name>_StaticOptimization_activation.sto` and `_force.sto`.
    pub fn static_optimization(
        &self,
        motion: &CoordinateMotion,
        options: &StaticOptimizationOptions,
    ) -> Result<StaticOptimizationResults> {
        Ok(run_static_optimization(
            self.osim(),
            self.model(),
            motion,
            options,
        )?)
    }
}
