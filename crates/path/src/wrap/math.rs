//! Small line/plane helpers shared by the wrap surfaces.
//!
//! They follow the arithmetic of OpenSim's `WrapMath` step by step (the same operations in the
//! same order), because the wrap heuristics branch on comparisons whose outcome can flip on the
//! last bit; e.g. a zero-length direction is detected with `|v| < f64::EPSILON`.

use nalgebra::Vector3;

/// Sign as OpenSim's `DSIGN`: `+1` for `a >= 0`, else `-1` (NaN gives `-1`).
#[inline]
pub fn dsign(a: f64) -> i32 {
    if a >= 0.0 {
        1
    } else {
        -1
    }
}

/// Unit vector of `v` (multiplying by the reciprocal norm) and the norm; the zero vector if
/// `|v| < f64::EPSILON`.
#[inline]
pub fn normalize_or_zero(v: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let mag = v.norm();
    if mag >= f64::EPSILON {
        (v * (1.0 / mag), mag)
    } else {
        (Vector3::zeros(), mag)
    }
}

/// Unit vector by division (`v / |v|`), as a SimTK `UnitVec3` built from a vector.
#[inline]
pub fn unit(v: &Vector3<f64>) -> Vector3<f64> {
    v / v.norm()
}

/// Closest point to `pt` on the line through `line_pt` with direction `line` (any length), and
/// the parameter `t` of that point in units of `|line|`.
///
/// A zero `line` gives `line_pt` and a non-finite `t`.
pub fn closest_point_on_line(
    pt: &Vector3<f64>,
    line_pt: &Vector3<f64>,
    line: &Vector3<f64>,
) -> (Vector3<f64>, f64) {
    let (v1, mag) = normalize_or_zero(&(pt - line_pt));
    let (v2, mag2) = normalize_or_zero(line);
    let t = v1.dot(&v2) * mag;
    let closest = line_pt + v2 * t;
    (closest, t / mag2)
}

/// Squared distance from `point` to the infinite line through `line_pt` along `line`.
#[inline]
pub fn distance_squared_point_to_line(
    point: &Vector3<f64>,
    line_pt: &Vector3<f64>,
    line: &Vector3<f64>,
) -> f64 {
    let to_line = line_pt - point;
    let n = line / line.norm();
    (to_line - n * to_line.dot(&n)).norm_squared()
}

/// Closest points between line `p1→p2` and line `p3→p4`.
#[derive(Clone, Copy, Debug)]
pub struct LineLineClosest {
    /// Point on the first line closest to the second.
    pub on_first: Vector3<f64>,
    /// Its parameter along `p1→p2` (0 at `p1`, 1 at `p2`).
    pub s: f64,
    /// Point on the second line closest to the first.
    pub on_second: Vector3<f64>,
    /// Its parameter along `p3→p4`.
    pub t: f64,
}

/// Closest points of two lines (OpenSim `WrapMath::IntersectLines`). Parallel lines
/// (|d1 × d2|² ≤ 2e-13) give NaN points and parameters.
pub fn intersect_lines(
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    p3: &Vector3<f64>,
    p4: &Vector3<f64>,
) -> LineLineClosest {
    let (vec1, mag1) = normalize_or_zero(&(p2 - p1));
    let (vec2, mag2) = normalize_or_zero(&(p4 - p3));
    let cross = vec1.cross(&vec2);
    let denom = cross.norm_squared();
    if denom.abs() <= 0.000_000_000_000_2 {
        let nan = Vector3::repeat(f64::NAN);
        return LineLineClosest {
            on_first: nan,
            s: f64::NAN,
            on_second: nan,
            t: f64::NAN,
        };
    }
    let d = p3 - p1;
    // det of the 3×3 matrix with rows (d, a, cross).
    let det = |a: &Vector3<f64>| det3(&d, a, &cross);
    let t = det(&vec1) / denom;
    let on_second = p3 + vec2 * t;
    let s = det(&vec2) / denom;
    let on_first = p1 + vec1 * s;
    LineLineClosest {
        on_first,
        s: s / mag1,
        on_second,
        t: t / mag2,
    }
}

/// Determinant of the matrix whose rows are `r0`, `r1`, `r2` (cofactor expansion on row 0).
fn det3(r0: &Vector3<f64>, r1: &Vector3<f64>, r2: &Vector3<f64>) -> f64 {
    r0[0] * (r1[1] * r2[2] - r1[2] * r2[1]) - r0[1] * (r1[0] * r2[2] - r1[2] * r2[0])
        + r0[2] * (r1[0] * r2[1] - r1[1] * r2[0])
}

/// Intersection of the segment `pt1→pt2` with the plane `n·x + d = 0` (`n` unit), accepting
/// parameters in [−1e-5, 1 + 1e-5]; `None` when nearly parallel (|Δ·n| < 1e-5) or outside.
pub fn intersect_segment_plane(
    pt1: &Vector3<f64>,
    pt2: &Vector3<f64>,
    n: &Vector3<f64>,
    d: f64,
) -> Option<Vector3<f64>> {
    const LINE_EPSILON: f64 = 0.00001;
    let v = pt2 - pt1;
    let dot = v.dot(n);
    if dot.abs() < LINE_EPSILON {
        return None;
    }
    let t = (-d - n[0] * pt1[0] - n[1] * pt1[1] - n[2] * pt1[2]) / dot;
    if !(-LINE_EPSILON..=1.0 + LINE_EPSILON).contains(&t) {
        return None;
    }
    Some(pt1 + v * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Exact geometry: tolerance 1e-15 m (a few ulps of unit-size values).
    #[test]
    fn skew_lines_closest_points() {
        let r = intersect_lines(
            &Vector3::new(-1.0, 0.0, 0.0),
            &Vector3::new(1.0, 0.0, 0.0),
            &Vector3::new(0.5, -1.0, 2.0),
            &Vector3::new(0.5, 3.0, 2.0),
        );
        assert!((r.on_first - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
        assert!((r.on_second - Vector3::new(0.5, 0.0, 2.0)).norm() < 1e-15);
        assert!((r.s - 0.75).abs() < 1e-15);
        assert!((r.t - 0.25).abs() < 1e-15);
    }

    #[test]
    fn parallel_lines_are_nan() {
        let r = intersect_lines(
            &Vector3::zeros(),
            &Vector3::x(),
            &Vector3::y(),
            &(Vector3::y() + Vector3::x()),
        );
        assert!(r.s.is_nan() && r.t.is_nan());
    }

    #[test]
    fn segment_plane() {
        let n = Vector3::z();
        let p = intersect_segment_plane(
            &Vector3::new(1.0, 2.0, -1.0),
            &Vector3::new(1.0, 2.0, 3.0),
            &n,
            -1.0,
        );
        assert!((p.unwrap() - Vector3::new(1.0, 2.0, 1.0)).norm() < 1e-15);
        assert!(intersect_segment_plane(
            &Vector3::new(0.0, 0.0, 2.0),
            &Vector3::new(0.0, 0.0, 3.0),
            &n,
            -1.0
        )
        .is_none());
    }
}
