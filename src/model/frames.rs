//! Frames of the typed model expressed in their base body (OpenSim `findTransformInBaseFrame`).

use handsim_osim::{FrameRef, Model as OsimModel};

use crate::simbody::{body_xyz_rotation, Transform};

/// X_AC = X_AB · X_BC: R = R_AB·R_BC, p = p_AB + R_AB·p_BC.
pub(crate) fn compose(a: &Transform, b: &Transform) -> Transform {
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a.rotation[i][0] * b.rotation[0][j]
                + a.rotation[i][1] * b.rotation[1][j]
                + a.rotation[i][2] * b.rotation[2][j];
        }
    }
    Transform {
        rotation: r,
        translation: apply(a, b.translation),
    }
}

/// x_A = X_AB · x_B.
pub(crate) fn apply(x: &Transform, p: [f64; 3]) -> [f64; 3] {
    let r = &x.rotation;
    let t = &x.translation;
    [
        t[0] + r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2],
        t[1] + r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2],
        t[2] + r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2],
    ]
}

/// The base frame of `frame` (Ground or a body) and the transform X_BF of `frame` in it,
/// composed through the chain of PhysicalOffsetFrames; each offset's rotation is Simbody's
/// body-fixed X-Y-Z rotation of its `orientation`, as OpenSim builds it.
pub(crate) fn in_base(model: &OsimModel, frame: FrameRef) -> (FrameRef, Transform) {
    let mut chain = Vec::new();
    let mut f = frame;
    for _ in 0..=model.offset_frames.len() {
        match f {
            FrameRef::Offset(i) => match model.offset_frames.get(i) {
                Some(o) => {
                    chain.push(Transform {
                        rotation: body_xyz_rotation(o.orientation),
                        translation: o.translation,
                    });
                    f = o.parent;
                }
                None => break,
            },
            _ => break,
        }
    }
    let base = match f {
        FrameRef::Offset(_) => FrameRef::Ground,
        other => other,
    };
    let mut x = Transform::IDENTITY;
    for t in chain.iter().rev() {
        x = compose(&x, t);
    }
    (base, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_and_apply_agree() {
        let a = Transform {
            rotation: body_xyz_rotation([0.1, 0.2, 0.3]),
            translation: [1.0, 2.0, 3.0],
        };
        let b = Transform {
            rotation: body_xyz_rotation([-0.4, 0.5, 0.6]),
            translation: [0.3, -0.2, 0.1],
        };
        let p = [0.7, 0.8, -0.9];
        let lhs = apply(&compose(&a, &b), p);
        let rhs = apply(&a, apply(&b, p));
        for k in 0..3 {
            assert!((lhs[k] - rhs[k]).abs() < 1e-15);
        }
    }
}
