//! The point of a triangle closest to a point, and which feature of the triangle it lies on
//! (a vertex, an edge or the face), by the Voronoi-region tests of Ericson, *Real-Time
//! Collision Detection* §5.1.5. The feature picks the pseudonormal that signs a distance.

/// 3-vector helpers (plain arrays, SI).
pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub(crate) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
pub(crate) fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = norm(a);
    if n > 0.0 {
        scale(a, 1.0 / n)
    } else {
        [0.0; 3]
    }
}

/// Which part of a triangle `(a, b, c)` a closest point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Feature {
    /// Vertex 0, 1 or 2 (a, b, c).
    Vertex(usize),
    /// Edge between local vertices `(i, j)`, i < j: (0,1) = ab, (0,2) = ac, (1,2) = bc.
    Edge(usize, usize),
    /// The interior.
    Face,
}

/// The point of triangle `(a, b, c)` closest to `p`, and its feature.
pub(crate) fn closest_point_on_triangle(
    p: [f64; 3],
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
) -> ([f64; 3], Feature) {
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(p, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = sub(p, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (add(a, scale(ab, v)), Feature::Edge(0, 1));
    }
    let cp = sub(p, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (add(a, scale(ac, w)), Feature::Edge(0, 2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (add(b, scale(sub(c, b), w)), Feature::Edge(1, 2));
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (add(a, add(scale(ab, v), scale(ac, w))), Feature::Face)
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: [f64; 3] = [0.0, 0.0, 0.0];
    const B: [f64; 3] = [1.0, 0.0, 0.0];
    const C: [f64; 3] = [0.0, 1.0, 0.0];

    #[test]
    fn each_voronoi_region_gives_its_feature() {
        let cases = [
            ([0.2, 0.2, 1.0], [0.2, 0.2, 0.0], Feature::Face),
            ([-1.0, -1.0, 0.5], A, Feature::Vertex(0)),
            ([2.0, -0.5, 0.0], B, Feature::Vertex(1)),
            ([-0.5, 2.0, 0.0], C, Feature::Vertex(2)),
            ([0.5, -1.0, 0.3], [0.5, 0.0, 0.0], Feature::Edge(0, 1)),
            ([-1.0, 0.5, 0.3], [0.0, 0.5, 0.0], Feature::Edge(0, 2)),
            ([1.0, 1.0, 0.0], [0.5, 0.5, 0.0], Feature::Edge(1, 2)),
        ];
        for (p, q, f) in cases {
            let (c, feature) = closest_point_on_triangle(p, A, B, C);
            assert_eq!(feature, f, "{p:?}");
            assert!(norm(sub(c, q)) < 1e-15, "{p:?}: {c:?} vs {q:?}");
        }
    }
}
