//! `FunctionBasedBushingForce`: a six-component nonlinear spring–damper between two frames,
//! F (`socket_frame1`) and M (`socket_frame2`), as OpenSim 4.6 computes it
//! (`Simulation/Model/FunctionBasedBushingForce.cpp`, `TwoFrameLinker.h`). ARMS uses 16 of
//! them for its finger and thumb passive joint torques.
//!
//! With X_FM = X_GF⁻¹·X_GM (M's pose in F):
//! * deflection dq = [θx, θy, θz, δx, δy, δz]: the body-fixed X-Y-Z angles of R_FM (Simbody's
//!   `convertRotationToBodyFixedXYZ`, rad) and p_FM expressed in F (m);
//! * deflection rate dq̇ = [N(θ)·ω_FM expressed in M; the velocity of M's origin measured in F,
//!   expressed in F], with N the body-fixed XYZ kinematic matrix (singular at θy = ±90°);
//! * internal force f_i = −fun_i(dq_i) − d_i·dq̇_i (fun = `m_x_theta_x_function` ...
//!   `f_z_delta_z_function`; each sees only its own component; d = rotational_damping,
//!   translational_damping);
//! * loads in ground: moment on M m_M = R_GM·(Nᵀ·f[0..3]) (N·m), force on M F_M = R_GF·f[3..6]
//!   (N, at M's origin); on F: force −F_M and moment −(m_M + p_FM × F_M) (about F's origin).
//!
//! For a conservative bushing (no damping) with potential V(dq) = Σ ∫fun_i, these loads are the
//! generalized force −∂V/∂q on every coordinate (checked in the unit tests).

use handsim_functions::Function;
use handsim_osim::{FrameRef, FunctionBasedBushingForce as OsimBushing, Model as OsimModel};
use handsim_path::BodyVelocity;
use nalgebra::{Isometry3, Vector3};

use crate::model::{pose_index, Model};
use crate::simbody::{body_xyz_rotation, BodyRef};

/// A `FunctionBasedBushingForce` could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("FunctionBasedBushingForce '{force}': {message}")]
pub struct BushingError {
    /// The force's name.
    pub force: String,
    /// What is wrong.
    pub message: String,
}

type Mat3 = [[f64; 3]; 3];
type Vec3 = [f64; 3];

/// R·v.
fn mul(r: &Mat3, v: Vec3) -> Vec3 {
    [
        r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
        r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
        r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
    ]
}

/// Rᵀ·v.
fn mul_t(r: &Mat3, v: Vec3) -> Vec3 {
    [
        r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
        r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
        r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
    ]
}

/// A·B.
fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    r
}

/// Aᵀ·B.
fn mat_t_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[0][i] * b[0][j] + a[1][i] * b[1][j] + a[2][i] * b[2][j];
        }
    }
    r
}

fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn neg(a: Vec3) -> Vec3 {
    [-a[0], -a[1], -a[2]]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn to_vector(v: Vec3) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn from_vector(v: &Vector3<f64>) -> Vec3 {
    [v.x, v.y, v.z]
}

/// Simbody's `convertRotationToBodyFixedXYZ` (`convertThreeAxesBodyFixedRotationToThreeAngles`
/// for the forward-cyclical X-Y-Z sequence), including its gimbal-lock branch.
fn body_fixed_xyz(r: &Mat3) -> Vec3 {
    let sq = |x: f64| x * x;
    let rsum = ((sq(r[0][0]) + sq(r[0][1]) + sq(r[1][2]) + sq(r[2][2])) / 2.0).sqrt();
    let theta2 = r[0][2].atan2(rsum);
    let (theta1, theta3);
    if rsum > 4.0 * f64::EPSILON {
        theta1 = (-r[1][2]).atan2(r[2][2]);
        theta3 = (-r[0][1]).atan2(r[0][0]);
    } else if r[0][2] > 0.0 {
        let spos = r[1][0] + r[2][1];
        let cpos = r[1][1] + -r[2][0];
        theta1 = spos.atan2(cpos);
        theta3 = 0.0;
    } else {
        let sneg = r[2][1] + -r[1][0];
        let cneg = r[1][1] + r[2][0];
        theta1 = sneg.atan2(cneg);
        theta3 = 0.0;
    }
    [theta1, theta2, theta3]
}

/// Simbody's `calcNForBodyXYZInBodyFrame(q)`: q̇ = N·ω with ω expressed in the moving frame.
fn n_body_xyz(q: Vec3) -> Mat3 {
    let (s1, c1) = (q[1].sin(), q[1].cos());
    let (s2, c2) = (q[2].sin(), q[2].cos());
    let ooc1 = 1.0 / c1;
    let s2oc1 = s2 * ooc1;
    let c2oc1 = c2 * ooc1;
    [
        [c2oc1, -s2oc1, 0.0],
        [s2, c2, 0.0],
        [-s1 * c2oc1, s1 * s2oc1, 1.0],
    ]
}

/// What OpenSim's `getRecordValues` reports for a bushing: the loads on both frames, in
/// ground. Moments are about the origin of the frame they act on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BushingLoads {
    /// Force on frame 1 (F), N, ground frame.
    pub force_on_frame1: Vector3<f64>,
    /// Moment on frame 1 about F's origin, N·m, ground frame.
    pub moment_on_frame1: Vector3<f64>,
    /// Force on frame 2 (M), N, ground frame.
    pub force_on_frame2: Vector3<f64>,
    /// Moment on frame 2 about M's origin, N·m, ground frame.
    pub moment_on_frame2: Vector3<f64>,
}

impl BushingLoads {
    /// The 12 record values in OpenSim's order: force on F, moment on F, force on M, moment on
    /// M (each X, Y, Z).
    pub fn record_values(&self) -> [f64; 12] {
        let mut out = [0.0; 12];
        for (k, v) in [
            self.force_on_frame1,
            self.moment_on_frame1,
            self.force_on_frame2,
            self.moment_on_frame2,
        ]
        .iter()
        .enumerate()
        {
            out[3 * k..3 * k + 3].copy_from_slice(v.as_slice());
        }
        out
    }
}

/// A frame fixed in a base body: its pose index and its transform in that body.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Attachment {
    /// Pose index (0 = ground, Simbody body b → b + 1).
    pose: usize,
    /// Rotation R_BF of the frame in its base body.
    rotation: Mat3,
    /// Origin of the frame in the base body, m.
    origin: Vec3,
}

/// Where a frame sits, for [`FunctionBasedBushing::apply`]: its ground pose.
struct FramePose {
    rotation: Mat3,
    origin: Vec3,
    /// R_GB·p_BF: base-body origin to frame origin, in ground.
    offset: Vec3,
}

/// A built `FunctionBasedBushingForce`. Immutable, `Send + Sync`; evaluation does not
/// allocate.
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionBasedBushing {
    name: String,
    frame_names: [String; 2],
    frame1: Attachment,
    frame2: Attachment,
    functions: [Function; 6],
    damping: [f64; 6],
}

/// The base body (as a pose index) of `frame` and the frame's transform in it, composed
/// through PhysicalOffsetFrames as OpenSim's `findTransformInBaseFrame` does.
fn resolve(osim: &OsimModel, sim: &Model, frame: FrameRef) -> Result<(Attachment, String), String> {
    let mut chain = Vec::new();
    let mut f = frame;
    let name = match frame {
        FrameRef::Ground => osim.ground.name.clone(),
        FrameRef::Body(i) => osim
            .bodies
            .get(i)
            .map(|b| b.name.clone())
            .ok_or_else(|| format!("body index {i} out of range"))?,
        FrameRef::Offset(i) => osim
            .offset_frames
            .get(i)
            .map(|o| o.name.clone())
            .ok_or_else(|| format!("offset frame index {i} out of range"))?,
    };
    while let FrameRef::Offset(i) = f {
        let o = osim
            .offset_frames
            .get(i)
            .ok_or_else(|| format!("offset frame index {i} out of range"))?;
        if chain.len() > osim.offset_frames.len() {
            return Err(format!("frame '{name}': offset frames form a cycle"));
        }
        chain.push((body_xyz_rotation(o.orientation), o.translation));
        f = o.parent;
    }
    let pose = match f {
        FrameRef::Ground => pose_index(BodyRef::Ground),
        FrameRef::Body(i) => {
            let b = sim.body_of_osim(i).ok_or_else(|| {
                format!("frame '{name}': its body (index {i}) is not in the multibody system")
            })?;
            pose_index(BodyRef::Body(b))
        }
        FrameRef::Offset(_) => return Err(format!("frame '{name}': no base body")),
    };
    // X_BF = X_B,o1 · X_o1,o2 · … (outermost offset last).
    let mut rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut origin = [0.0; 3];
    for (r, p) in chain.iter().rev() {
        origin = add(origin, mul(&rotation, *p));
        rotation = mat_mul(&rotation, r);
    }
    Ok((
        Attachment {
            pose,
            rotation,
            origin,
        },
        name,
    ))
}

impl FunctionBasedBushing {
    /// Builds the bushing named `name` from the typed element; `osim` is the typed model (for
    /// the frames) and `sim` the built model (for the Simbody body numbering).
    pub fn new(
        name: &str,
        force: &OsimBushing,
        osim: &OsimModel,
        sim: &Model,
    ) -> Result<FunctionBasedBushing, BushingError> {
        let fail = |message: String| BushingError {
            force: name.to_string(),
            message,
        };
        let (frame1, name1) =
            resolve(osim, sim, force.frame1).map_err(|m| fail(format!("frame1: {m}")))?;
        let (frame2, name2) =
            resolve(osim, sim, force.frame2).map_err(|m| fail(format!("frame2: {m}")))?;
        let r = force.rotational_damping;
        let t = force.translational_damping;
        let damping = [r[0], r[1], r[2], t[0], t[1], t[2]];
        if let Some(d) = damping.iter().find(|d| !d.is_finite()) {
            return Err(fail(format!("damping value {d} is not finite")));
        }
        Ok(FunctionBasedBushing {
            name: name.to_string(),
            frame_names: [name1, name2],
            frame1,
            frame2,
            functions: force.functions.clone(),
            damping,
        })
    }

    /// The force's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Pose indices (0 = ground, Simbody body b → b + 1) of the base bodies of frame 1 and 2.
    pub fn pose_indices(&self) -> [usize; 2] {
        [self.frame1.pose, self.frame2.pose]
    }

    /// OpenSim's record labels: `<name>.<frame1>.force.X` … `<name>.<frame2>.torque.Z`.
    pub fn record_labels(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(12);
        for frame in &self.frame_names {
            for what in ["force", "torque"] {
                for axis in ["X", "Y", "Z"] {
                    out.push(format!("{}.{frame}.{what}.{axis}", self.name));
                }
            }
        }
        out
    }

    fn frame_pose(a: &Attachment, poses: &[Isometry3<f64>]) -> FramePose {
        let pose = &poses[a.pose];
        let m = pose.rotation.to_rotation_matrix();
        let m = m.matrix();
        let body_rotation = [
            [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
            [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
            [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        ];
        let offset = mul(&body_rotation, a.origin);
        let t = &pose.translation.vector;
        FramePose {
            rotation: mat_mul(&body_rotation, &a.rotation),
            origin: add([t.x, t.y, t.z], offset),
            offset,
        }
    }

    /// The deflection [θx, θy, θz (rad), δx, δy, δz (m)] at the body poses `poses` (indexed
    /// by pose index).
    pub fn deflection(&self, poses: &[Isometry3<f64>]) -> [f64; 6] {
        let f = Self::frame_pose(&self.frame1, poses);
        let m = Self::frame_pose(&self.frame2, poses);
        let (angles, p_fm, _) = Self::relative(&f, &m);
        [angles[0], angles[1], angles[2], p_fm[0], p_fm[1], p_fm[2]]
    }

    /// (body-fixed XYZ angles of R_FM, p_FM in F, R_FM).
    fn relative(f: &FramePose, m: &FramePose) -> (Vec3, Vec3, Mat3) {
        let r_fm = mat_t_mul(&f.rotation, &m.rotation);
        let p_fm = mul_t(&f.rotation, sub(m.origin, f.origin));
        (body_fixed_xyz(&r_fm), p_fm, r_fm)
    }

    /// The loads at the given poses and velocities (both indexed by pose index) without
    /// applying them.
    pub fn loads(&self, poses: &[Isometry3<f64>], velocities: &[BodyVelocity]) -> BushingLoads {
        self.evaluate(poses, velocities).0
    }

    fn evaluate(
        &self,
        poses: &[Isometry3<f64>],
        velocities: &[BodyVelocity],
    ) -> (BushingLoads, FramePose, FramePose) {
        let f = Self::frame_pose(&self.frame1, poses);
        let m = Self::frame_pose(&self.frame2, poses);
        let (angles, p_fm, r_fm) = Self::relative(&f, &m);

        // Relative spatial velocity of M in F, expressed in F (TwoFrameLinker).
        let v1 = &velocities[self.frame1.pose];
        let v2 = &velocities[self.frame2.pose];
        let (w1, w2) = (from_vector(&v1.angular), from_vector(&v2.angular));
        let v_gf = add(from_vector(&v1.linear), cross(w1, f.offset));
        let v_gm = add(from_vector(&v2.linear), cross(w2, m.offset));
        let p_fm_g = mul(&f.rotation, p_fm);
        let w_fm_g = sub(w2, w1);
        let v_fm_g = sub(v_gm, v_gf);
        let w_fm_f = mul_t(&f.rotation, w_fm_g);
        let v_fm_f = mul_t(&f.rotation, sub(v_fm_g, cross(w1, p_fm_g)));

        // Deflection rates.
        let w_fm_m = mul_t(&r_fm, w_fm_f);
        let n = n_body_xyz(angles);
        let rate_rot = mul(&n, w_fm_m);
        let rate = [
            rate_rot[0],
            rate_rot[1],
            rate_rot[2],
            v_fm_f[0],
            v_fm_f[1],
            v_fm_f[2],
        ];
        let dq = [angles[0], angles[1], angles[2], p_fm[0], p_fm[1], p_fm[2]];

        // Internal generalized force: stiffness + damping.
        let mut gen = [0.0; 6];
        for i in 0..6 {
            let fk = -self.functions[i].value1(dq[i]);
            let fv = -self.damping[i] * rate[i];
            gen[i] = fk + fv;
        }

        // Loads on the frames, in ground.
        let m_m = mul(&m.rotation, mul_t(&n, [gen[0], gen[1], gen[2]]));
        let f_m = mul(&f.rotation, [gen[3], gen[4], gen[5]]);
        let loads = BushingLoads {
            force_on_frame1: to_vector(neg(f_m)),
            moment_on_frame1: to_vector(neg(add(m_m, cross(p_fm_g, f_m)))),
            force_on_frame2: to_vector(f_m),
            moment_on_frame2: to_vector(m_m),
        };
        (loads, f, m)
    }

    /// Evaluates the bushing at `poses`/`velocities` (indexed by pose index: ground 0, Simbody
    /// body b → b + 1) and adds its loads to `body_forces` (6 numbers per Simbody body:
    /// torque about the body origin, then force, both in ground; pose index p → slot p − 1;
    /// loads on ground are dropped). Returns the record values.
    pub fn apply(
        &self,
        poses: &[Isometry3<f64>],
        velocities: &[BodyVelocity],
        body_forces: &mut [f64],
    ) -> BushingLoads {
        let (loads, f, m) = self.evaluate(poses, velocities);
        for (a, pose, force, moment) in [
            (
                &self.frame2,
                &m,
                loads.force_on_frame2,
                loads.moment_on_frame2,
            ),
            (
                &self.frame1,
                &f,
                loads.force_on_frame1,
                loads.moment_on_frame1,
            ),
        ] {
            if a.pose == 0 {
                continue;
            }
            let force = from_vector(&force);
            // Shift the moment from the frame origin to the body origin.
            let torque = add(from_vector(&moment), cross(pose.offset, force));
            let slot = &mut body_forces[6 * (a.pose - 1)..6 * a.pose];
            for k in 0..3 {
                slot[k] += torque[k];
                slot[3 + k] += force[k];
            }
        }
        loads
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Translation3, UnitQuaternion};

    fn iso(angles: Vec3, p: Vec3) -> Isometry3<f64> {
        let r = body_xyz_rotation(angles);
        let m = nalgebra::Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        );
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
        )
    }

    fn bushing(functions: [Function; 6], damping: [f64; 6]) -> FunctionBasedBushing {
        FunctionBasedBushing {
            name: "b".into(),
            frame_names: ["f".into(), "m".into()],
            frame1: Attachment {
                pose: 1,
                rotation: body_xyz_rotation([0.2, -0.1, 0.3]),
                origin: [0.01, 0.02, -0.03],
            },
            frame2: Attachment {
                pose: 2,
                rotation: body_xyz_rotation([-0.3, 0.25, 0.1]),
                origin: [-0.02, 0.01, 0.04],
            },
            functions,
            damping,
        }
    }

    fn nonlinear() -> [Function; 6] {
        [
            Function::polynomial(vec![3.0, 0.0, 2.0, 0.0]).unwrap(),
            Function::linear(1.5, 0.0),
            Function::polynomial(vec![1.0, 0.5, 0.0]).unwrap(),
            Function::linear(400.0, 0.0),
            Function::polynomial(vec![2e4, 0.0, 300.0, 0.0]).unwrap(),
            Function::linear(250.0, 0.0),
        ]
    }

    /// Poses of a 2-body "system" parameterised by 12 numbers (6 per body: XYZ angles and
    /// origin), ground at index 0.
    fn poses(x: &[f64; 12]) -> Vec<Isometry3<f64>> {
        vec![
            Isometry3::identity(),
            iso([x[0], x[1], x[2]], [x[3], x[4], x[5]]),
            iso([x[6], x[7], x[8]], [x[9], x[10], x[11]]),
        ]
    }

    #[test]
    fn conservative_bushing_force_is_minus_gradient_of_potential() {
        let b = bushing(nonlinear(), [0.0; 6]);
        let x = [
            0.1, 0.2, -0.1, 0.0, 0.01, 0.0, 0.3, -0.05, 0.2, 0.01, 0.0, -0.02,
        ];
        let p = poses(&x);
        let vel = vec![BodyVelocity::default(); 3];
        let mut body_forces = vec![0.0; 12];
        b.apply(&p, &vel, &mut body_forces);
        // Perturb body 2 by a small rotation about a ground axis (and a translation), then
        // compare the virtual work with the potential change.
        let h = 1e-6;
        for axis in 0..6 {
            let perturb = |s: f64| {
                let mut q = p.clone();
                let mut d = [0.0; 6];
                d[axis] = s;
                let rot = UnitQuaternion::from_scaled_axis(Vector3::new(d[0], d[1], d[2]));
                let pos = q[2].translation.vector;
                q[2] = Isometry3::from_parts(
                    Translation3::from(pos + Vector3::new(d[3], d[4], d[5])),
                    rot * q[2].rotation,
                );
                q
            };
            let v = |q: &[Isometry3<f64>]| {
                let dq = b.deflection(q);
                let c = [
                    0.75 * dq[0].powi(4) + dq[0] * dq[0],
                    0.75 * dq[1] * dq[1],
                    dq[2].powi(3) / 3.0 + 0.25 * dq[2] * dq[2],
                    200.0 * dq[3] * dq[3],
                    5e3 * dq[4].powi(4) + 150.0 * dq[4] * dq[4],
                    125.0 * dq[5] * dq[5],
                ];
                c.iter().sum::<f64>()
            };
            let dv = (v(&perturb(h)) - v(&perturb(-h))) / (2.0 * h);
            // Rotating body 2 about its own origin / translating it: generalized force is the
            // torque about the body origin (axis 0..3) or the force (axis 3..6).
            let gen = body_forces[6 + axis];
            assert!(
                (gen + dv).abs() < 1e-6 * (1.0 + dv.abs()),
                "axis {axis}: generalized {gen} vs −dV {}",
                -dv
            );
        }
    }

    #[test]
    fn loads_balance_and_damping_dissipates() {
        let b = bushing(nonlinear(), [0.2, 0.3, 0.1, 5.0, 7.0, 3.0]);
        let x = [
            0.1, 0.2, -0.1, 0.0, 0.01, 0.0, 0.3, -0.05, 0.2, 0.01, 0.0, -0.02,
        ];
        let p = poses(&x);
        let vel = vec![
            BodyVelocity::default(),
            BodyVelocity {
                angular: Vector3::new(0.3, -0.2, 0.5),
                linear: Vector3::new(0.01, 0.02, -0.01),
            },
            BodyVelocity {
                angular: Vector3::new(-0.4, 0.1, 0.2),
                linear: Vector3::new(-0.02, 0.0, 0.03),
            },
        ];
        let mut body_forces = vec![0.0; 12];
        let loads = b.apply(&p, &vel, &mut body_forces);
        // Internal force: the two body loads cancel (force and moment about ground origin).
        for k in 0..3 {
            assert!((body_forces[3 + k] + body_forces[9 + k]).abs() < 1e-12);
        }
        let moment_about_origin = |slot: usize| {
            let t = Vector3::new(
                body_forces[6 * slot],
                body_forces[6 * slot + 1],
                body_forces[6 * slot + 2],
            );
            let f = Vector3::new(
                body_forces[6 * slot + 3],
                body_forces[6 * slot + 4],
                body_forces[6 * slot + 5],
            );
            t + p[slot + 1].translation.vector.cross(&f)
        };
        assert!((moment_about_origin(0) + moment_about_origin(1)).norm() < 1e-12);
        assert_eq!(
            loads.record_values()[6..9],
            *loads.force_on_frame2.as_slice()
        );
        // Damping-only bushing: power of the loads on the bodies is ≤ 0.
        let zero: [Function; 6] = std::array::from_fn(|_| Function::constant(0.0));
        let d = bushing(zero, [0.2, 0.3, 0.1, 5.0, 7.0, 3.0]);
        let mut bf = vec![0.0; 12];
        d.apply(&p, &vel, &mut bf);
        let power: f64 = (0..2)
            .map(|s| {
                let v = &vel[s + 1];
                v.angular
                    .dot(&Vector3::new(bf[6 * s], bf[6 * s + 1], bf[6 * s + 2]))
                    + v.linear
                        .dot(&Vector3::new(bf[6 * s + 3], bf[6 * s + 4], bf[6 * s + 5]))
            })
            .sum();
        assert!(power < 0.0, "damping power {power}");
    }

    #[test]
    fn loads_on_ground_are_dropped() {
        let mut b = bushing(nonlinear(), [0.0; 6]);
        b.frame1.pose = 0;
        let x = [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3, -0.05, 0.2, 0.01, 0.0, -0.02,
        ];
        let p = poses(&x);
        let vel = vec![BodyVelocity::default(); 3];
        let mut body_forces = vec![0.0; 12];
        let loads = b.apply(&p, &vel, &mut body_forces);
        // Slot 0 (pose 1) untouched; slot 1 (pose 2) gets the load on frame 2, with the moment
        // shifted from the frame origin to the body origin.
        assert!(body_forces[..6].iter().all(|&v| v == 0.0));
        let f = loads.force_on_frame2;
        assert_eq!(body_forces[9..12], *f.as_slice());
        let offset = p[2].rotation * Vector3::new(-0.02, 0.01, 0.04);
        let torque = loads.moment_on_frame2 + offset.cross(&f);
        for k in 0..3 {
            assert!((body_forces[6 + k] - torque[k]).abs() < 1e-15);
        }
        assert!(loads.force_on_frame1.norm() > 0.0);
    }

    #[test]
    fn body_fixed_xyz_inverts_simbody_rotation() {
        for a in [[0.1, 0.2, 0.3], [-1.0, 0.5, 2.5], [0.3, -1.2, -0.7]] {
            let r = body_xyz_rotation(a);
            let b = body_fixed_xyz(&r);
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-14, "{a:?} vs {b:?}");
            }
        }
        // Gimbal lock: θy = 90°.
        let r = body_xyz_rotation([0.3, std::f64::consts::FRAC_PI_2, 0.0]);
        let b = body_fixed_xyz(&r);
        assert!((b[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
        assert!(b.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn send_sync() {
        fn check<T: Send + Sync>() {}
        check::<FunctionBasedBushing>();
    }
}
