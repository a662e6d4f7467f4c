//! Small 3-vector helpers for the task outputs (ground-frame forces, points, normals).

use crate::simbody::Transform;

/// A 3-vector.
pub(crate) type V3 = [f64; 3];

pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// R·v.
pub(crate) fn rotate(x: &Transform, v: V3) -> V3 {
    let r = &x.rotation;
    std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
}

/// Rᵀ·v.
pub(crate) fn rotate_back(x: &Transform, v: V3) -> V3 {
    let r = &x.rotation;
    std::array::from_fn(|i| r[0][i] * v[0] + r[1][i] * v[1] + r[2][i] * v[2])
}

/// X·p (a point).
pub(crate) fn apply(x: &Transform, p: V3) -> V3 {
    add(rotate(x, p), x.translation)
}

/// X⁻¹·p (a point).
pub(crate) fn apply_back(x: &Transform, p: V3) -> V3 {
    rotate_back(x, sub(p, x.translation))
}
