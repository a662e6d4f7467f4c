//! The initial grasp posture: each finger closed onto a surface, joint by joint, proximal
//! first, until its segments press a target depth into it (the rule is written out in
//! `docs/design-notes.md`, "Initial grasp posture").
//!
//! For each finger: every closing joint starts at its open value (0 clamped into its range).
//! Then, proximal to distal, joint j moves its segment and every segment distal to it (the
//! distal joints still open) toward flexion until the deepest of those segments reaches the
//! target penetration: steps by conservative advancement (no point of the moving segments can
//! travel farther than `step × R`, R their largest distance from the joint's centre, so a step
//! of `0.8 |depth − target| / R` cannot jump over the target; at least 0.5°, at most 5°), then
//! bisection to the tolerance. A joint that reaches its range end without touching stays there
//! (`RangeEnd`); one whose segments are already deeper than the target at the open value opens
//! toward the start of its range instead (`TooDeepAtRangeStart` if even that is too deep).
//! Deterministic: no randomness, fixed order.

use handsim_osim::{ForceKind, Model as OsimModel};
use handsim_tasks::{AppliedTask, GraspPlan};

use super::contact_surface::{ContactSurface, SurfaceShape};
use super::grasp_report::{FingerReport, GraspReport, JointReport, JointStop, SegmentContact};
use super::penetration::penetration_depth;
use crate::facade::{Error, OpenOptions, Posture, Result, Simulator};
use crate::model::frames::{compose, in_base};
use crate::simbody::Transform;

/// Smallest step of the search (rad): 0.5°.
const MIN_STEP: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// Largest step of the search (rad): 5°.
const MAX_STEP: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Safety factor of the conservative step.
const STEP_SAFETY: f64 = 0.8;
/// Bisection stops when the bracket is this narrow (rad).
const MIN_BRACKET: f64 = 1e-7;

/// Solves the task's `[initial_posture] grasp` (if it has one) and writes the closed fingers
/// into it: `task.model`'s coordinate default values and `task.initial_posture`. The solver
/// builds its own kinematic [`Simulator`] from a copy of `task.model` without contact forces,
/// contact geometry and controllers (poses do not depend on them, and building Simbody's
/// contact meshes is the slow part of a build), so a caller builds its simulator after this
/// call, from the updated model. Returns the report (`None` without a grasp); call
/// [`GraspReport::check`] for a located error when a segment starts too deep.
pub fn solve_grasp(task: &mut AppliedTask) -> Result<Option<GraspReport>> {
    let Some(plan) = task.grasp.clone() else {
        return Ok(None);
    };
    let mut kinematic = task.model.clone();
    kinematic.forces.retain(|f| {
        !matches!(
            f.kind,
            ForceKind::ElasticFoundation(_) | ForceKind::HuntCrossley(_)
        )
    });
    kinematic.contact_geometry.clear();
    kinematic.controllers.clear();
    let sim = Simulator::from_osim(
        kinematic,
        format!("task {}", task.name),
        &OpenOptions::default(),
    )?;
    let report = solve(&sim, &task.model, &plan)?;
    report.apply_to(task);
    Ok(Some(report))
}

/// Solves `plan` on `sim` (whose typed model is the applied task's, contact geometry
/// included), starting from the model's default posture. Nothing is written back; see
/// [`GraspReport::apply_to`].
pub fn solve_grasp_with(sim: &Simulator, plan: &GraspPlan) -> Result<GraspReport> {
    solve(sim, sim.osim(), plan)
}

/// The solver: kinematics from `sim`, contact geometry from `geometry_model` (same bodies).
fn solve(sim: &Simulator, geometry_model: &OsimModel, plan: &GraspPlan) -> Result<GraspReport> {
    let mut cache: Vec<Option<ContactSurface>> = vec![None; geometry_model.contact_geometry.len()];
    let mut surface = |g: usize| -> Result<ContactSurface> {
        if let Some(Some(s)) = cache.get(g) {
            return Ok(s.clone());
        }
        let s = ContactSurface::from_model(geometry_model, sim.model(), g)
            .map_err(|e| Error::Input(format!("{}: grasp: {e}", sim.label())))?;
        if let Some(slot) = cache.get_mut(g) {
            *slot = Some(s.clone());
        }
        Ok(s)
    };
    let against = surface(plan.against)?;
    let mut search = Search {
        sim: sim.clone(),
        posture: sim.posture()?,
        against,
        evaluations: 0,
    };
    let mut report = GraspReport::skeleton(plan);
    for finger in &plan.fingers {
        let segments: Vec<Vec<ContactSurface>> = finger
            .joints
            .iter()
            .map(|j| j.geometry.iter().map(|&g| surface(g)).collect())
            .collect::<Result<_>>()?;
        let coords: Vec<usize> = finger.joints.iter().map(|j| j.coordinate).collect();
        for &c in &coords {
            let open = search.open_value(c);
            search.posture.state().set_q(c, open);
        }
        let mut stops = Vec::new();
        for j in 0..coords.len() {
            let moved: Vec<&ContactSurface> = segments[j..].iter().flatten().collect();
            stops.push(search.close_joint(coords[j], &moved, plan)?);
        }
        report.fingers.push(FingerReport {
            name: finger.name.clone(),
            joints: finger
                .joints
                .iter()
                .zip(stops)
                .map(|(j, stop)| JointReport {
                    coordinate: j.coordinate,
                    coordinate_name: j.coordinate_name.clone(),
                    value: 0.0,
                    stop,
                    body: j.body.clone(),
                    geometry: Vec::new(),
                    penetration: 0.0,
                    contact: SegmentContact::NoContact,
                    location: j.location.clone(),
                })
                .collect(),
        });
    }
    // Final posture: assembled (constraints, if any touch these joints), then measured.
    search.posture.assemble()?;
    search.realize()?;
    for (finger, fr) in plan.fingers.iter().zip(&mut report.fingers) {
        for (j, jr) in finger.joints.iter().zip(&mut fr.joints) {
            let segs: Vec<ContactSurface> = j
                .geometry
                .iter()
                .map(|&g| surface(g))
                .collect::<Result<_>>()?;
            let refs: Vec<&ContactSurface> = segs.iter().collect();
            jr.penetration = search.depth_now(&refs)?;
            jr.geometry = segs.iter().map(|s| s.name.clone()).collect();
            jr.value = search.posture.state().q()[j.coordinate];
            jr.contact = if jr.penetration > plan.max_penetration {
                SegmentContact::TooDeep
            } else if jr.penetration >= -plan.tolerance {
                SegmentContact::Touching
            } else {
                SegmentContact::NoContact
            };
        }
    }
    report.evaluations = search.evaluations;
    Ok(report)
}

/// The search's state: one posture of the model and the grasped surface.
struct Search {
    sim: Simulator,
    posture: Posture,
    against: ContactSurface,
    evaluations: usize,
}

impl Search {
    /// 0 clamped into the coordinate's range.
    fn open_value(&self, c: usize) -> f64 {
        let [lo, hi] = self.sim.model().coordinates()[c].range;
        0.0_f64.clamp(lo.min(hi), hi.max(lo))
    }

    fn realize(&mut self) -> Result<()> {
        let sim = self.sim.clone();
        self.posture
            .state()
            .realize()
            .map_err(|e| sim.state_error(e))
    }

    /// Deepest penetration of `surfaces` into the grasped surface at the realized posture.
    fn depth_now(&mut self, surfaces: &[&ContactSurface]) -> Result<f64> {
        self.evaluations += 1;
        let state = self.posture.state();
        let x_a = self.against.pose(state);
        let mut deepest = f64::NEG_INFINITY;
        for s in surfaces {
            deepest = deepest.max(penetration_depth(s, &s.pose(state), &self.against, &x_a));
        }
        if deepest.is_nan() {
            return Err(Error::Input(format!(
                "{}: grasp: penetration into {:?} is not a number",
                self.sim.label(),
                self.against.name
            )));
        }
        Ok(deepest)
    }

    /// Depth with coordinate `c` at `q`.
    fn depth_at(&mut self, c: usize, q: f64, surfaces: &[&ContactSurface]) -> Result<f64> {
        self.posture.state().set_q(c, q);
        self.realize()?;
        self.depth_now(surfaces)
    }

    /// The largest distance of the moving surfaces' points from the centre of coordinate `c`'s
    /// joint (its child frame's origin), at the realized posture (m).
    fn reach(&mut self, c: usize, surfaces: &[&ContactSurface]) -> f64 {
        let osim = self.sim.osim();
        let joint = &osim.joints[osim.coordinates[c].joint];
        let (base, x_bm) = in_base(osim, joint.child);
        let state = self.posture.state();
        let x_gm = match base {
            handsim_osim::FrameRef::Body(b) => match self.sim.model().body_of_osim(b) {
                Some(sb) => compose(&state.body_transform(sb), &x_bm),
                None => x_bm,
            },
            _ => x_bm,
        };
        let o = x_gm.translation;
        let dist = |p: [f64; 3]| {
            ((p[0] - o[0]).powi(2) + (p[1] - o[1]).powi(2) + (p[2] - o[2]).powi(2)).sqrt()
        };
        let mut r: f64 = 0.0;
        for s in surfaces {
            let x: Transform = s.pose(state);
            match s.shape {
                SurfaceShape::Sphere(radius) => r = r.max(dist(x.translation) + radius),
                _ => {
                    for &p in &s.samples {
                        r = r.max(dist(ContactSurface::to_ground(&x, p)));
                    }
                }
            }
        }
        r.max(1e-3)
    }

    /// Moves coordinate `c` from its current value until the deepest of `surfaces` is at the
    /// target; leaves it there.
    fn close_joint(
        &mut self,
        c: usize,
        surfaces: &[&ContactSurface],
        plan: &GraspPlan,
    ) -> Result<JointStop> {
        let (target, tol) = (plan.target_penetration, plan.tolerance);
        let [lo, hi] = self.sim.model().coordinates()[c].range;
        let (lo, hi) = (lo.min(hi), hi.max(lo));
        let start = self.posture.state().q()[c];
        let d0 = self.depth_at(c, start, surfaces)?;
        if (d0 - target).abs() <= tol {
            return Ok(JointStop::Touched);
        }
        // Close (toward hi) when short of the target, open (toward lo) when too deep.
        let closing = d0 < target;
        let (end, sign) = if closing { (hi, 1.0) } else { (lo, -1.0) };
        let reached = |d: f64| if closing { d >= target } else { d <= target };
        self.realize()?;
        let r = self.reach(c, surfaces);
        let (mut q_prev, mut d_prev) = (start, d0);
        let hit = loop {
            if (end - q_prev) * sign <= 0.0 {
                break None;
            }
            let step = (STEP_SAFETY * (d_prev - target).abs() / r).clamp(MIN_STEP, MAX_STEP);
            let q = if ((end - q_prev) * sign) <= step {
                end
            } else {
                q_prev + sign * step
            };
            let d = self.depth_at(c, q, surfaces)?;
            if (d - target).abs() <= tol {
                return Ok(JointStop::Touched);
            }
            if reached(d) {
                break Some((q, d));
            }
            (q_prev, d_prev) = (q, d);
        };
        let Some((mut q_hit, _)) = hit else {
            self.depth_at(c, end, surfaces)?;
            return Ok(if closing {
                JointStop::RangeEnd
            } else {
                JointStop::TooDeepAtRangeStart
            });
        };
        // Bisection between q_prev (not reached) and q_hit (reached).
        while (q_hit - q_prev).abs() > MIN_BRACKET {
            let q = 0.5 * (q_prev + q_hit);
            let d = self.depth_at(c, q, surfaces)?;
            if (d - target).abs() <= tol {
                return Ok(JointStop::Touched);
            }
            if reached(d) {
                q_hit = q;
            } else {
                q_prev = q;
            }
        }
        // The depth jumps here (a sample point enters): keep the touching side.
        self.depth_at(c, q_hit, surfaces)?;
        Ok(JointStop::Touched)
    }
}
