//! The path definition (built once, immutable) and its per-thread workspace, which computes the
//! current path and its length at one configuration (OpenSim `GeometryPath::computePath` and
//! `calcLengthAfterPathComputation`).
//!
//! Length: L = Σ |pᵢ₊₁ − pᵢ| over consecutive current points (ground), except that a pair of
//! consecutive wrap points of the same wrap object contributes the stored surface length of the
//! second one (the first wrap point of a PathWrap stores 0).
//!
//! OpenSim caches every point's ground position the first time it is asked for in a state
//! (`Point::getLocationInGround`), and a wrap point moved by a later pass of the multi-wrap
//! iteration keeps its *first* cached ground position. Lengths, length changes, the lengthening
//! speed and force directions all use those cached positions, so with two or more PathWraps
//! OpenSim's length can differ from the geometry of its own final path by millimetres. This
//! crate reproduces that by default ([`PathDefinition::opensim_stale_wrap_cache`]); switch it off
//! for the self-consistent path.

use crate::error::PathError;
use crate::point::PathPoint;
use crate::wrap::{WrapAction, WrapMethod, WrapObject};
use nalgebra::{Isometry3, Vector3};

/// `PathWrap`: one wrap object applied to a range of the path.
#[derive(Clone, Debug, PartialEq)]
pub struct PathWrap {
    /// Index into [`PathDefinition::wrap_objects`].
    pub wrap_object: usize,
    /// Ellipsoid wrapping method (ignored by the other surfaces).
    pub method: WrapMethod,
    /// OpenSim `range` [start, end]: 1-based indices into the *full* PathPointSet (inactive
    /// points included); a value < 1 (default −1) means the first / last point.
    pub range: [i32; 2],
}

/// An immutable path: its points, the wrap objects it may use, and its PathWraps in order.
#[derive(Clone, Debug)]
pub struct PathDefinition {
    /// The PathPointSet in file order.
    pub points: Vec<PathPoint>,
    /// Wrap objects referred to by `path_wraps` (a model's objects may be shared by paths).
    pub wrap_objects: Vec<WrapObject>,
    /// The PathWrapSet in file order.
    pub path_wraps: Vec<PathWrap>,
    /// Reproduce OpenSim's stale ground-position cache of wrap points (module doc). Default
    /// true; it only matters for paths with two or more PathWraps.
    pub opensim_stale_wrap_cache: bool,
}

/// Spatial velocity of a body in ground.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyVelocity {
    /// Angular velocity ω, ground frame, rad/s.
    pub angular: Vector3<f64>,
    /// Velocity of the body origin, ground frame, m/s.
    pub linear: Vector3<f64>,
}

/// Where a current path point comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointOrigin {
    /// The PathPointSet entry with this index.
    Defined(usize),
    /// Tangent point `which` (0 = r1, 1 = r2) of the PathWrap with this index.
    Wrap {
        /// Index into [`PathDefinition::path_wraps`].
        path_wrap: usize,
        /// 0 for r1 (towards the path start), 1 for r2.
        which: usize,
    },
}

/// One point of the current (wrapped) path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentPoint {
    /// Origin of the point.
    pub origin: PointOrigin,
    /// Body it is fixed to (for a wrap point: the wrap object's body).
    pub body: usize,
    /// Location in that body's frame, m.
    pub local: Vector3<f64>,
    /// Location in ground, m.
    pub ground: Vector3<f64>,
}

impl PathDefinition {
    /// Checks and builds a definition (OpenSim's load-time checks: ranges inside the point set,
    /// known wrap objects, finite numbers, ≥ 2 points).
    pub fn new(
        points: Vec<PathPoint>,
        wrap_objects: Vec<WrapObject>,
        path_wraps: Vec<PathWrap>,
    ) -> Result<PathDefinition, PathError> {
        if points.len() < 2 {
            return Err(PathError::TooFewPoints(points.len()));
        }
        for (i, p) in points.iter().enumerate() {
            match p {
                PathPoint::Fixed { location, .. } => {
                    if !location.iter().all(|v| v.is_finite()) {
                        return Err(PathError::NonFinite(format!("path point {i} location")));
                    }
                }
                PathPoint::Conditional {
                    location, range, ..
                } => {
                    if !location.iter().all(|v| v.is_finite()) {
                        return Err(PathError::NonFinite(format!("path point {i} location")));
                    }
                    if !(range[0].is_finite() && range[1].is_finite()) {
                        return Err(PathError::BadConditionalRange {
                            point: i,
                            min: range[0],
                            max: range[1],
                        });
                    }
                }
                PathPoint::Moving { .. } => {}
            }
        }
        let def = PathDefinition {
            points,
            wrap_objects,
            path_wraps,
            opensim_stale_wrap_cache: true,
        };
        def.check_structure()?;
        Ok(def)
    }

    /// The index checks of [`PathDefinition::new`] (the fields are public, so every
    /// evaluation repeats them; they cost a pass over the points and wraps).
    fn check_structure(&self) -> Result<(), PathError> {
        let n = self.points.len() as i32;
        for (k, pw) in self.path_wraps.iter().enumerate() {
            if pw.wrap_object >= self.wrap_objects.len() {
                return Err(PathError::UnknownWrapObject {
                    path_wrap: k,
                    wrap_object: pw.wrap_object,
                    count: self.wrap_objects.len(),
                });
            }
            if pw.range[0] > n || pw.range[1] > n {
                return Err(PathError::BadRange {
                    path_wrap: k,
                    start: pw.range[0],
                    end: pw.range[1],
                    count: self.points.len(),
                });
            }
        }
        if self.points.is_empty() {
            return Err(PathError::TooFewPoints(0));
        }
        Ok(())
    }

    /// A fresh workspace sized for this path.
    pub fn workspace(&self) -> PathWorkspace {
        PathWorkspace::new(self)
    }

    /// Largest body index used (points and wrap objects).
    pub fn max_body(&self) -> usize {
        self.points
            .iter()
            .map(|p| p.body())
            .chain(self.wrap_objects.iter().map(|w| w.body))
            .max()
            .unwrap_or(0)
    }

    /// Largest coordinate index read by a point, if any.
    pub fn max_coordinate(&self) -> Option<usize> {
        self.points.iter().filter_map(|p| p.coordinate()).max()
    }

    pub(crate) fn check_inputs(
        &self,
        poses: &[Isometry3<f64>],
        q: &[f64],
    ) -> Result<(), PathError> {
        self.check_structure()?;
        let max_body = self.max_body();
        if max_body >= poses.len() {
            return Err(PathError::InputTooShort {
                what: "body poses",
                needed: max_body,
                given: poses.len(),
            });
        }
        if let Some(c) = self.max_coordinate() {
            if c >= q.len() {
                return Err(PathError::InputTooShort {
                    what: "coordinate values",
                    needed: c,
                    given: q.len(),
                });
            }
        }
        Ok(())
    }
}

/// An entry of the current path during the computation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Entry {
    /// PathPointSet index.
    Point(usize),
    /// (PathWrap index, 0 | 1).
    Wrap(usize, usize),
}

/// Per-PathWrap state of one evaluation.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct WrapState {
    /// Tangent points in the wrap object's *body* frame.
    pub r: [Vector3<f64>; 2],
    /// Surface length r1 → r2, m.
    pub surface_length: f64,
    /// OpenSim's cached ground positions of the two wrap points (first request wins).
    pub ground_cache: [Option<Vector3<f64>>; 2],
}

/// One remembered wrap of a segment: its end points' ground positions (the bits of the
/// inputs) and what the wrap object answered (tangent points already in the body frame).
#[derive(Clone, Debug)]
pub(crate) struct WrapMemo {
    pub g1: [u64; 3],
    pub g2: [u64; 3],
    pub action: WrapAction,
    pub result: Option<crate::wrap::WrapResult>,
}

/// Per-PathWrap memo of the wrap computations of the current and the previous pass of one
/// [`PathWorkspace::compute`]: a later pass often offers the same segment again (same ground
/// end points, same object pose), and the wrap is a pure function of those, so the stored
/// answer is the answer, bit for bit.
#[derive(Clone, Debug, Default)]
pub(crate) struct WrapMemoPasses {
    pub previous: Vec<WrapMemo>,
    pub current: Vec<WrapMemo>,
}

/// Reusable per-thread state and outputs of one path (no allocation after the first
/// evaluation of a given path).
#[derive(Clone, Debug)]
pub struct PathWorkspace {
    pub(crate) path: Vec<Entry>,
    pub(crate) wraps: Vec<WrapState>,
    pub(crate) order: Vec<usize>,
    pub(crate) results: Vec<WrapAction>,
    /// Per defined point: location in its body frame (valid for active points).
    pub(crate) local: Vec<Vector3<f64>>,
    /// Per defined point: ground position.
    pub(crate) ground: Vec<Vector3<f64>>,
    pub(crate) active: Vec<bool>,
    pub(crate) current: Vec<CurrentPoint>,
    /// Per current point: its body-frame location rotated into ground axes, R_B·r (m); the
    /// ground position is this plus the body origin, and the lengthening speed needs it too.
    pub(crate) rotated: Vec<Vector3<f64>>,
    /// Per defined point: R_B·r, as `rotated` (valid for active points).
    pub(crate) rotated_defined: Vec<Vector3<f64>>,
    pub(crate) length: f64,
    pub(crate) forces: Vec<crate::forces::PointForce>,
    pub(crate) generalized: Vec<crate::forces::GeneralizedForce>,
    pub(crate) computed: bool,
    /// Per PathWrap: wraps already computed in this evaluation (see [`WrapMemoPasses`]).
    pub(crate) memo: Vec<WrapMemoPasses>,
}

impl PathWorkspace {
    /// A workspace sized for `def`.
    pub fn new(def: &PathDefinition) -> PathWorkspace {
        let np = def.points.len();
        let nw = def.path_wraps.len();
        PathWorkspace {
            path: Vec::with_capacity(np + 2 * nw),
            wraps: vec![WrapState::default(); nw],
            order: (0..nw).collect(),
            results: vec![WrapAction::NoWrap; nw],
            local: vec![Vector3::zeros(); np],
            ground: vec![Vector3::zeros(); np],
            active: vec![false; np],
            current: Vec::with_capacity(np + 2 * nw),
            rotated: Vec::with_capacity(np + 2 * nw),
            rotated_defined: vec![Vector3::zeros(); np],
            length: f64::NAN,
            forces: Vec::with_capacity(np + 2 * nw),
            generalized: Vec::with_capacity(np),
            computed: false,
            // one entry per segment tried: at most (points + wrap points − 1) per pass
            memo: (0..nw)
                .map(|_| WrapMemoPasses {
                    previous: Vec::with_capacity(np + 2 * nw),
                    current: Vec::with_capacity(np + 2 * nw),
                })
                .collect(),
        }
    }

    /// Computes the current path and its length for body poses in ground (`poses[b]` maps body
    /// b's frame to ground) and coordinate values `q` (rad or m); returns the length (m).
    pub fn compute(
        &mut self,
        def: &PathDefinition,
        poses: &[Isometry3<f64>],
        q: &[f64],
    ) -> Result<f64, PathError> {
        def.check_inputs(poses, q)?;
        if self.wraps.len() != def.path_wraps.len() || self.local.len() != def.points.len() {
            *self = PathWorkspace::new(def);
        }
        self.computed = false;
        // Active points and their positions.
        self.path.clear();
        for (i, p) in def.points.iter().enumerate() {
            let act = p.is_active(q);
            self.active[i] = act;
            if act {
                let loc = p.location(q);
                self.local[i] = loc;
                // = (pose * loc) bit for bit: nalgebra's isometry rotates, then translates
                let pose = &poses[p.body()];
                let r = pose.rotation * loc;
                self.rotated_defined[i] = r;
                self.ground[i] = r + pose.translation.vector;
                self.path.push(Entry::Point(i));
            }
        }
        if self.path.is_empty() {
            return Err(PathError::TooFewActivePoints(0));
        }
        for w in self.wraps.iter_mut() {
            w.ground_cache = [None, None];
        }
        crate::wrap_iteration::apply_wrap_objects(self, def, poses);
        self.length = self.path_length(def, poses);
        // Publish the current path.
        self.current.clear();
        self.rotated.clear();
        for k in 0..self.path.len() {
            let e = self.path[k];
            let (origin, body, local, rotated, ground) = match e {
                Entry::Point(i) => (
                    PointOrigin::Defined(i),
                    def.points[i].body(),
                    self.local[i],
                    self.rotated_defined[i],
                    self.ground[i],
                ),
                Entry::Wrap(w, which) => {
                    let body = def.wrap_objects[def.path_wraps[w].wrap_object].body;
                    let local = self.wraps[w].r[which];
                    let pose = &poses[body];
                    let r = pose.rotation * local;
                    (
                        PointOrigin::Wrap {
                            path_wrap: w,
                            which,
                        },
                        body,
                        local,
                        r,
                        r + pose.translation.vector,
                    )
                }
            };
            self.rotated.push(rotated);
            self.current.push(CurrentPoint {
                origin,
                body,
                local,
                ground,
            });
        }
        self.computed = true;
        Ok(self.length)
    }

    /// Length of the last computed path, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The last computed path, start to end (wrap points inserted).
    pub fn current_path(&self) -> &[CurrentPoint] {
        &self.current
    }

    /// Surface length over PathWrap `k` in the last computed path, if it wraps (m).
    pub fn wrap_length(&self, k: usize) -> Option<f64> {
        self.path
            .contains(&Entry::Wrap(k, 1))
            .then(|| self.wraps[k].surface_length)
    }

    /// Body and body-frame location of a path entry.
    pub(crate) fn entry_body_local(&self, def: &PathDefinition, e: Entry) -> (usize, Vector3<f64>) {
        match e {
            Entry::Point(i) => (def.points[i].body(), self.local[i]),
            Entry::Wrap(w, which) => (
                def.wrap_objects[def.path_wraps[w].wrap_object].body,
                self.wraps[w].r[which],
            ),
        }
    }

    /// Wrap object index of an entry (None for defined points).
    pub(crate) fn entry_wrap_object(def: &PathDefinition, e: Entry) -> Option<usize> {
        match e {
            Entry::Point(_) => None,
            Entry::Wrap(w, _) => Some(def.path_wraps[w].wrap_object),
        }
    }

    /// Current ground position of an entry (m).
    pub(crate) fn fresh_ground(
        &self,
        def: &PathDefinition,
        poses: &[Isometry3<f64>],
        e: Entry,
    ) -> Vector3<f64> {
        match e {
            Entry::Point(i) => self.ground[i],
            Entry::Wrap(..) => {
                let (b, loc) = self.entry_body_local(def, e);
                (poses[b] * nalgebra::Point3::from(loc)).coords
            }
        }
    }

    /// Ground position of an entry as OpenSim's `getLocationInGround` returns it: for a wrap
    /// point, the value cached at the first request of this evaluation (module doc).
    pub(crate) fn seen_ground(
        &mut self,
        def: &PathDefinition,
        poses: &[Isometry3<f64>],
        e: Entry,
    ) -> Vector3<f64> {
        match e {
            Entry::Point(i) => self.ground[i],
            Entry::Wrap(w, which) => {
                if !def.opensim_stale_wrap_cache {
                    return self.fresh_ground(def, poses, e);
                }
                if let Some(g) = self.wraps[w].ground_cache[which] {
                    return g;
                }
                let g = self.fresh_ground(def, poses, e);
                self.wraps[w].ground_cache[which] = Some(g);
                g
            }
        }
    }

    /// OpenSim `calcLengthAfterPathComputation` over the current entries.
    pub(crate) fn path_length(&mut self, def: &PathDefinition, poses: &[Isometry3<f64>]) -> f64 {
        let mut length = 0.0;
        let mut prev = self.path[0];
        let mut prev_g = self.seen_ground(def, poses, prev);
        for k in 1..self.path.len() {
            let e = self.path[k];
            let g = self.seen_ground(def, poses, e);
            let wo_prev = Self::entry_wrap_object(def, prev);
            let wo = Self::entry_wrap_object(def, e);
            if wo_prev.is_some() && wo == wo_prev {
                if let Entry::Wrap(w, which) = e {
                    length += if which == 1 {
                        self.wraps[w].surface_length
                    } else {
                        0.0
                    };
                }
            } else {
                length += (prev_g - g).norm();
            }
            prev = e;
            prev_g = g;
        }
        length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definition is shared between threads; each thread owns a workspace.
    #[test]
    fn definition_is_send_sync_and_workspace_is_send() {
        fn send_sync<T: Send + Sync>() {}
        fn send<T: Send>() {}
        send_sync::<PathDefinition>();
        send::<PathWorkspace>();
    }
}
