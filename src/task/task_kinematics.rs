//! [`SimulatorKinematics`]: the simulator's answer to what applying a task needs
//! ([`handsim_tasks::TaskKinematics`]): muscle-tendon lengths at a posture (McFarland 2023
//! Eq. 1, `recompute_tendon_slack`) and a frame's pose in ground (`add_weld_constraint` with
//! `at_initial_posture`). Each question builds the model being edited as a [`Simulator`] and
//! poses it: edits are applied once, so this cost is paid once per task, not per run.

use handsim_osim::{FrameRef, Model as OsimModel};
use handsim_tasks::TaskKinematics;

use crate::analyses::body_kinematics::body_fixed_xyz;
use crate::facade::{OpenOptions, Posture, Simulator};
use crate::model::frames::{compose, in_base};

/// [`TaskKinematics`] computed by building the edited model with the simulator.
#[derive(Clone, Debug, Default)]
pub struct SimulatorKinematics {
    /// How the edited models are built.
    pub options: OpenOptions,
}

impl SimulatorKinematics {
    /// The edited model at `posture` (other coordinates at their default values), assembled.
    fn posed(
        &self,
        model: &OsimModel,
        posture: &handsim_tasks::Posture,
    ) -> Result<Posture, String> {
        let sim = Simulator::from_osim(model.clone(), model.name.clone(), &self.options)
            .map_err(|e| e.to_string())?;
        let mut p = sim.posture().map_err(|e| e.to_string())?;
        for &(c, v) in posture {
            let name = &model
                .coordinates
                .get(c)
                .ok_or_else(|| format!("coordinate index {c} out of range"))?
                .name;
            p.set(name, v).map_err(|e| e.to_string())?;
        }
        p.assemble().map_err(|e| e.to_string())?;
        Ok(p)
    }
}

impl TaskKinematics for SimulatorKinematics {
    fn muscle_tendon_lengths(
        &self,
        model: &OsimModel,
        posture: &handsim_tasks::Posture,
        muscles: &[usize],
    ) -> Result<Vec<f64>, String> {
        let mut p = self.posed(model, posture)?;
        muscles
            .iter()
            .map(|&m| {
                let name = &model
                    .forces
                    .get(m)
                    .ok_or_else(|| format!("force index {m} out of range"))?
                    .name;
                p.path_length(name).map_err(|e| e.to_string())
            })
            .collect()
    }

    fn frame_pose_in_ground(
        &self,
        model: &OsimModel,
        posture: &handsim_tasks::Posture,
        frame: FrameRef,
    ) -> Result<([f64; 3], [f64; 3]), String> {
        let mut p = self.posed(model, posture)?;
        let (base, x_bf) = in_base(model, frame);
        let x_gb = match base {
            FrameRef::Body(b) => {
                let sim_body = p
                    .state()
                    .model()
                    .body_of_osim(b)
                    .ok_or_else(|| format!("body index {b} is not in the multibody system"))?;
                p.state().realize().map_err(|e| e.to_string())?;
                p.state().body_transform(sim_body)
            }
            _ => crate::simbody::Transform::IDENTITY,
        };
        let x_gf = compose(&x_gb, &x_bf);
        Ok((x_gf.translation, body_fixed_xyz(&x_gf.rotation)))
    }
}
