//! A built Simbody system ([`System`], immutable and shareable) and its per-use [`State`].

use cxx::UniquePtr;

use super::bridge::ffi;
use super::contact::{ContactForceDescription, ContactForceKind, ContactShape};
use super::description::{
    shift_inertia_to_origin, BodyRef, ConstraintKind, CoordinateRef, Mobilizer,
    MultibodyDescription,
};
use super::error::{Context, SimbodyError};
use super::force::ForceModel;
use super::force_callback::{finish, ForceCallback};
use super::function_table::FunctionTable;

/// Simbody's computation stages, in order; realizing a stage realizes all earlier ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// Modelling choices (Euler angles) fixed.
    Model,
    /// Instance variables (constraint enable flags) fixed.
    Instance,
    /// Time fixed.
    Time,
    /// Positions: body transforms, position constraint errors.
    Position,
    /// Velocities: body spatial velocities, velocity constraint errors.
    Velocity,
    /// Forces known.
    Dynamics,
    /// Accelerations and constraint multipliers known.
    Acceleration,
    /// Reporting quantities.
    Report,
}

impl Stage {
    /// The code the shim receives (the bridge's shared enum).
    fn ffi(self) -> ffi::Stage {
        match self {
            Stage::Model => ffi::Stage::Model,
            Stage::Instance => ffi::Stage::Instance,
            Stage::Time => ffi::Stage::Time,
            Stage::Position => ffi::Stage::Position,
            Stage::Velocity => ffi::Stage::Velocity,
            Stage::Dynamics => ffi::Stage::Dynamics,
            Stage::Acceleration => ffi::Stage::Acceleration,
            Stage::Report => ffi::Stage::Report,
        }
    }
}

/// Where one mobilized body's coordinates and speeds sit in the system's q and u vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MobilityRange {
    /// Index of the first q of this body.
    pub first_q: usize,
    /// Number of q's.
    pub nq: usize,
    /// Index of the first u.
    pub first_u: usize,
    /// Number of u's.
    pub nu: usize,
}

/// The forces one constraint applies to the system, from Simbody's
/// `Constraint::calcConstraintForcesFromMultipliers` **negated**: Simbody (and therefore
/// OpenSim's reaction records, `Constraint::getRecordValues`, behaviour 17) reports them "opposite in sign
/// from applied forces"; here they are the loads the constraint *applies to* each body.
/// OpenSim's records are `-body_forces` (reordered force first, then moment), same frame, same
/// moment point.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintForces {
    /// The body whose frame A the body forces are expressed in (the constrained bodies'
    /// common ancestor; Ground when that is Ground).
    pub ancestor: BodyRef,
    /// The constrained bodies, in Simbody's constrained-body order (Weld/Ball: body1, body2).
    pub bodies: Vec<BodyRef>,
    /// Per constrained body: moment about the body origin (N·m), then force (N), both in A,
    /// applied *by* the constraint *to* the body.
    pub body_forces: Vec<[f64; 6]>,
    /// Generalized forces the constraint applies to the constrained mobilities (N·m or N).
    pub mobility_forces: Vec<f64>,
}

/// One coordinate the assembler should keep near a value (a `SimTK::QValue` goal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackedCoordinate {
    /// The coordinate.
    pub coordinate: CoordinateRef,
    /// Target value (rad or m); `None` = its value in the state when `assemble` is called
    /// (what OpenSim's `Model::assemble` does).
    pub value: Option<f64>,
    /// Goal weight (OpenSim uses 1).
    pub weight: f64,
}

/// A coordinate the assembler must keep within [min, max] (`Assembler::restrictQ`, OpenSim
/// clamped coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestrictedCoordinate {
    /// The coordinate.
    pub coordinate: CoordinateRef,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// What `System::assemble` solves, mirroring OpenSim's `AssemblySolver::setupGoals`: enabled
/// system constraints are hard (weight ∞), tracked coordinates are weighted goals, locked
/// coordinates are held fixed (`Assembler::lockQ`) and the constraints listed in
/// `disabled_constraints` (OpenSim: the locks of those coordinates) are disabled in the
/// assembler's working copy only.
#[derive(Clone, Debug, PartialEq)]
pub struct AssemblySpec {
    /// Assembler accuracy (OpenSim `assembly_accuracy`, default 1e-9).
    pub accuracy: f64,
    /// Weighted coordinate goals.
    pub tracked: Vec<TrackedCoordinate>,
    /// Coordinates held at their current value.
    pub locked: Vec<CoordinateRef>,
    /// Coordinates restricted to a range.
    pub restricted: Vec<RestrictedCoordinate>,
    /// Constraints disabled while assembling.
    pub disabled_constraints: Vec<usize>,
}

impl Default for AssemblySpec {
    fn default() -> AssemblySpec {
        AssemblySpec {
            accuracy: 1e-9,
            tracked: vec![],
            locked: vec![],
            restricted: vec![],
            disabled_constraints: vec![],
        }
    }
}

/// A Simbody multibody system built from a [`MultibodyDescription`]; immutable once built.
///
/// Body indices in this API are those of `MultibodyDescription::bodies` (Ground excluded);
/// Simbody's mobilized-body index is body index + 1. Output arrays are per body, in that order:
/// transforms 12 numbers each (row-major R_GB then origin p in Ground, m), spatial velocities
/// and forces 6 each (angular part first, expressed in Ground).
pub struct System {
    // Field order matters: the C++ system (which holds a pointer into `table`) drops first.
    raw: UniquePtr<ffi::SimbodySystem>,
    _table: Box<FunctionTable>,
    nq: usize,
    nu: usize,
    ranges: Vec<MobilityRange>,
    nconstraints: usize,
    ncontact: usize,
}

// SAFETY: the C++ system owns all its memory and refers to no thread-local data, and the callback
// table holds only `Send + Sync` functions, so moving a System to another thread is sound.
// It is deliberately NOT `Sync`: although Simbody keeps variables and the realization cache in the
// `SimTK::State`, some constraint implementations keep `mutable` scratch storage in the system
// itself (`Constraint::CoordinateCoupler` fills a `mutable Vector temp` on every error
// evaluation), so realizing two States of one System from two threads races. Threads each use a
// System of their own, built from the same description (see `handsim::model::State`).
unsafe impl Send for System {}

/// One Simbody `State` (q, u, time, constraint enable flags and the realization cache) of one
/// [`System`]. Each thread or simulation owns its own.
pub struct State {
    raw: UniquePtr<ffi::SimbodyState>,
    owner: usize,
}

// SAFETY: a SimTK::State is a self-contained value (it owns all its memory and refers to no
// thread-local data), so moving it to another thread is sound. It is not `Sync`: even const
// Simbody reads of a State may update lazily evaluated cache entries.
unsafe impl Send for State {}

impl Clone for State {
    fn clone(&self) -> State {
        State {
            raw: ffi::clone_state(self.raw_ref()),
            owner: self.owner,
        }
    }
}

impl State {
    fn raw_ref(&self) -> &ffi::SimbodyState {
        self.raw
            .as_ref()
            .expect("State always holds a Simbody state")
    }
    fn raw_mut(&mut self) -> std::pin::Pin<&mut ffi::SimbodyState> {
        self.raw.pin_mut()
    }

    /// Copies the generalized coordinates q (rad, m) into `out` (length nq).
    pub fn q(&self, out: &mut [f64]) -> Result<(), SimbodyError> {
        ffi::state_get_q(self.raw_ref(), out).context("State::q")
    }
    /// Sets all q (length nq); invalidates Stage::Position and later.
    pub fn set_q(&mut self, q: &[f64]) -> Result<(), SimbodyError> {
        ffi::state_set_q(self.raw_mut(), q).context("State::set_q")
    }
    /// Copies the generalized speeds u into `out` (length nu).
    pub fn u(&self, out: &mut [f64]) -> Result<(), SimbodyError> {
        ffi::state_get_u(self.raw_ref(), out).context("State::u")
    }
    /// Sets all u (length nu); invalidates Stage::Velocity and later.
    pub fn set_u(&mut self, u: &[f64]) -> Result<(), SimbodyError> {
        ffi::state_set_u(self.raw_mut(), u).context("State::set_u")
    }
    /// Time (s).
    pub fn time(&self) -> f64 {
        ffi::state_get_time(self.raw_ref())
    }
    /// Sets the time (s); invalidates Stage::Time and later.
    pub fn set_time(&mut self, t: f64) {
        ffi::state_set_time(self.raw_mut(), t)
    }
    /// Generalized accelerations u̇ (length nu); needs Stage::Acceleration.
    pub fn udot(&self, out: &mut [f64]) -> Result<(), SimbodyError> {
        ffi::state_get_udot(self.raw_ref(), out).context("State::udot")
    }
    /// Number of position-level constraint equations (holonomic errors) currently enabled.
    pub fn n_q_err(&self) -> usize {
        ffi::state_nq_err(self.raw_ref())
    }
    /// Position constraint errors (length [`State::n_q_err`]); needs Stage::Position.
    pub fn q_err(&self, out: &mut [f64]) -> Result<(), SimbodyError> {
        ffi::state_get_q_err(self.raw_ref(), out).context("State::q_err")
    }
}

/// Number of q (= number of u, except Euler mode is the only mode used) of a mobilizer type.
fn mobilizer_nq(m: &Mobilizer) -> usize {
    match m {
        Mobilizer::Weld => 0,
        Mobilizer::Pin | Mobilizer::Slider => 1,
        Mobilizer::Universal => 2,
        Mobilizer::Ball => 3,
        Mobilizer::Free => 6,
        Mobilizer::FunctionBased { nmobilities, .. } => *nmobilities,
    }
}

/// The kind code the shim receives for a mobilizer (the bridge's shared enum).
fn mobilizer_kind(m: &Mobilizer) -> ffi::MobilizerKind {
    match m {
        Mobilizer::Weld => ffi::MobilizerKind::Weld,
        Mobilizer::Pin => ffi::MobilizerKind::Pin,
        Mobilizer::Slider => ffi::MobilizerKind::Slider,
        Mobilizer::Universal => ffi::MobilizerKind::Universal,
        Mobilizer::Ball => ffi::MobilizerKind::Ball,
        Mobilizer::Free => ffi::MobilizerKind::Free,
        Mobilizer::FunctionBased { .. } => ffi::MobilizerKind::FunctionBased,
    }
}

fn is_finite(a: &[f64]) -> bool {
    a.iter().all(|x| x.is_finite())
}

/// Adds contact force `i` and its surfaces to the system being built.
fn add_contact_force(
    raw: &mut UniquePtr<ffi::SimbodySystem>,
    i: usize,
    f: &ContactForceDescription,
    mobod: &dyn Fn(BodyRef, &str) -> Result<usize, SimbodyError>,
) -> Result<(), SimbodyError> {
    let what = format!("contact force {i} '{}'", f.name);
    let kind = match f.kind {
        ContactForceKind::HuntCrossley => ffi::ContactForceKind::HuntCrossley,
        ContactForceKind::ElasticFoundation => ffi::ContactForceKind::ElasticFoundation,
    };
    let index =
        ffi::system_add_contact_force(raw.pin_mut(), kind, f.transition_velocity).context(&what)?;
    debug_assert_eq!(index, i);
    let (mut vertices, mut faces) = (Vec::new(), Vec::new());
    for s in &f.surfaces {
        let what = format!("{what}, surface '{}'", s.name);
        let body = mobod(s.body, &what)?;
        let mut dims: Vec<f64> = vec![];
        vertices.clear();
        faces.clear();
        let shape = match &s.shape {
            ContactShape::HalfSpace => ffi::ContactShapeKind::HalfSpace,
            ContactShape::Sphere { radius } => {
                dims.push(*radius);
                ffi::ContactShapeKind::Sphere
            }
            ContactShape::Ellipsoid { radii } => {
                dims.extend_from_slice(radii);
                ffi::ContactShapeKind::Ellipsoid
            }
            ContactShape::TriangleMesh(m) => {
                vertices.extend(m.vertices.iter().flatten());
                for t in &m.triangles {
                    for &v in t {
                        faces.push(i32::try_from(v).map_err(|_| {
                            SimbodyError::new(format!("{what}: vertex index {v} too large"))
                        })?);
                    }
                }
                ffi::ContactShapeKind::TriangleMesh
            }
        };
        let params = s.material.map(|m| {
            [
                m.stiffness,
                m.dissipation,
                m.static_friction,
                m.dynamic_friction,
                m.viscous_friction,
            ]
        });
        let numbers_ok = is_finite(&dims)
            && is_finite(&vertices)
            && is_finite(&s.transform.flat())
            && params.is_none_or(|p| is_finite(&p));
        if !numbers_ok {
            return Err(SimbodyError::new(format!(
                "{what}: dimensions, vertices, placement or parameters are not finite"
            )));
        }
        ffi::contact_force_add_surface(
            raw.pin_mut(),
            index,
            body,
            shape,
            &s.transform.flat(),
            &dims,
            &vertices,
            &faces,
            params.is_some(),
            &params.unwrap_or_default(),
        )
        .context(&what)?;
    }
    Ok(())
}

impl System {
    /// Builds and realizes (topology, model) the system described by `desc`.
    ///
    /// Errors: a malformed description (parent after child, bad coordinate references,
    /// non-finite numbers, FunctionBased data of the wrong size) or any exception Simbody throws
    /// while constructing, with the body or constraint name in the message.
    pub fn build(desc: &MultibodyDescription) -> Result<System, SimbodyError> {
        System::build_with_auxiliary(desc, 0)
    }

    /// As [`System::build`], with `num_auxiliary` auxiliary (Z) states owned by the Rust force
    /// (muscle activations, fibre lengths; initially 0), whose derivatives the force model
    /// returns (see `ForceOutput::zdot`).
    pub fn build_with_auxiliary(
        desc: &MultibodyDescription,
        num_auxiliary: usize,
    ) -> Result<System, SimbodyError> {
        let nb = desc.bodies.len();
        let mobod = |r: BodyRef, what: &str| -> Result<usize, SimbodyError> {
            match r {
                BodyRef::Ground => Ok(0),
                BodyRef::Body(j) if j < nb => Ok(j + 1),
                BodyRef::Body(j) => Err(SimbodyError::new(format!(
                    "{what}: body index {j} out of range ({nb} bodies)"
                ))),
            }
        };
        let coord = |c: CoordinateRef, what: &str| -> Result<(usize, i32), SimbodyError> {
            let body = desc.bodies.get(c.body).ok_or_else(|| {
                SimbodyError::new(format!("{what}: body index {} out of range", c.body))
            })?;
            let n = mobilizer_nq(&body.mobilizer);
            if c.mobility >= n {
                return Err(SimbodyError::new(format!(
                    "{what}: mobility {} of body '{}' out of range (its mobilizer has {n})",
                    c.mobility, body.name
                )));
            }
            Ok((c.body + 1, c.mobility as i32))
        };

        // 1. Every callback function into the table first: the table is never mutated once C++
        //    holds a pointer to it.
        let mut table = Box::new(FunctionTable { functions: vec![] });
        let mut axis_fns: Vec<[usize; 6]> = Vec::with_capacity(nb);
        for b in &desc.bodies {
            let mut idx = [0usize; 6];
            if let Mobilizer::FunctionBased { axes, .. } = &b.mobilizer {
                for (i, a) in axes.iter().enumerate() {
                    idx[i] = table.push(a.function.clone());
                }
            }
            axis_fns.push(idx);
        }
        let mut constraint_fns = Vec::with_capacity(desc.constraints.len());
        for c in &desc.constraints {
            constraint_fns.push(match &c.kind {
                ConstraintKind::CoordinateCoupler { residual, .. } => table.push(residual.clone()),
                ConstraintKind::PrescribedMotion { function, .. } => table.push(function.clone()),
                _ => usize::MAX,
            });
        }

        if !is_finite(&desc.gravity) {
            return Err(SimbodyError::new("gravity is not finite"));
        }
        let mut raw = ffi::new_system(&desc.gravity, &table).context("creating the system")?;

        // 2. Bodies in tree order.
        for (i, b) in desc.bodies.iter().enumerate() {
            let what = format!("body {i} '{}'", b.name);
            let parent = mobod(b.parent, &what)?;
            if parent > i {
                return Err(SimbodyError::new(format!(
                    "{what}: its parent (body {}) comes later; bodies must be in tree order",
                    parent - 1
                )));
            }
            let numbers_ok = b.mass.is_finite()
                && is_finite(&b.mass_center)
                && is_finite(&b.inertia)
                && is_finite(&b.x_pf.flat())
                && is_finite(&b.x_bm.flat());
            if !numbers_ok {
                return Err(SimbodyError::new(format!(
                    "{what}: mass properties or joint frames are not finite"
                )));
            }
            if b.mass < 0.0 {
                return Err(SimbodyError::new(format!(
                    "{what}: mass {} kg is negative",
                    b.mass
                )));
            }
            let inertia = shift_inertia_to_origin(b.inertia, b.mass, b.mass_center);
            let mut axes = [0.0; 18];
            let mut counts = [0u32; 6];
            let mut coords: Vec<i32> = vec![];
            let mut nmob = 0i32;
            if let Mobilizer::FunctionBased {
                nmobilities,
                axes: ax,
            } = &b.mobilizer
            {
                if !(1..=6).contains(nmobilities) {
                    return Err(SimbodyError::new(format!(
                        "{what}: a FunctionBased mobilizer needs 1 to 6 mobilities, got {nmobilities}"
                    )));
                }
                nmob = *nmobilities as i32;
                for (k, a) in ax.iter().enumerate() {
                    if !is_finite(&a.axis) || a.axis == [0.0; 3] {
                        return Err(SimbodyError::new(format!(
                            "{what}: axis {k} is zero or not finite"
                        )));
                    }
                    axes[3 * k..3 * k + 3].copy_from_slice(&a.axis);
                    counts[k] = a.coordinates.len() as u32;
                    for &c in &a.coordinates {
                        if c >= *nmobilities {
                            return Err(SimbodyError::new(format!(
                                "{what}: axis {k} reads mobility {c} of {nmobilities}"
                            )));
                        }
                        coords.push(c as i32);
                    }
                }
            }
            let index = ffi::system_add_body(
                raw.pin_mut(),
                parent,
                mobilizer_kind(&b.mobilizer),
                b.reversed,
                b.mass,
                &b.mass_center,
                &inertia,
                &b.x_pf.flat(),
                &b.x_bm.flat(),
                nmob,
                &axes,
                &axis_fns[i],
                &counts,
                &coords,
            )
            .context(&what)?;
            debug_assert_eq!(index, i + 1);
        }

        // 3. Constraints.
        for (i, c) in desc.constraints.iter().enumerate() {
            let what = format!("constraint {i} '{}'", c.name);
            let index = match &c.kind {
                ConstraintKind::CoordinateCoupler { coordinates, .. } => {
                    let mut bodies = Vec::with_capacity(coordinates.len());
                    let mut qs = Vec::with_capacity(coordinates.len());
                    for &k in coordinates {
                        let (b, q) = coord(k, &what)?;
                        bodies.push(b);
                        qs.push(q);
                    }
                    ffi::system_add_coupler(
                        raw.pin_mut(),
                        &bodies,
                        &qs,
                        constraint_fns[i],
                        c.enabled,
                    )
                }
                ConstraintKind::Weld {
                    body1,
                    frame1,
                    body2,
                    frame2,
                } => ffi::system_add_weld(
                    raw.pin_mut(),
                    mobod(*body1, &what)?,
                    &frame1.flat(),
                    mobod(*body2, &what)?,
                    &frame2.flat(),
                    c.enabled,
                ),
                ConstraintKind::Ball {
                    body1,
                    point1,
                    body2,
                    point2,
                } => ffi::system_add_ball(
                    raw.pin_mut(),
                    mobod(*body1, &what)?,
                    point1,
                    mobod(*body2, &what)?,
                    point2,
                    c.enabled,
                ),
                ConstraintKind::PrescribedMotion { coordinate, .. } => {
                    let (b, q) = coord(*coordinate, &what)?;
                    ffi::system_add_prescribed(raw.pin_mut(), b, q, constraint_fns[i], c.enabled)
                }
                ConstraintKind::ConstantSpeed { coordinate } => {
                    let (b, u) = coord(*coordinate, &what)?;
                    ffi::system_add_constant_speed(raw.pin_mut(), b, u, c.enabled)
                }
            }
            .context(&what)?;
            debug_assert_eq!(index, i);
        }

        // 4. Contact forces, each on its own contact set.
        for (i, f) in desc.contact_forces.iter().enumerate() {
            add_contact_force(&mut raw, i, f, &mobod)?;
        }

        // 5. Topology and default state.
        ffi::system_set_num_auxiliary(raw.pin_mut(), num_auxiliary).context("auxiliary states")?;
        ffi::system_finalize(raw.pin_mut()).context("realizing the topology")?;
        let sys = raw.as_ref().expect("just created");
        let nq = ffi::system_nq(sys).context("nq")?;
        let nu = ffi::system_nu(sys).context("nu")?;
        let mut flat = vec![0usize; 4 * (nb + 1)];
        ffi::system_q_u_ranges(sys, &mut flat).context("mobility ranges")?;
        let ranges = flat[4..]
            .chunks_exact(4)
            .map(|r| MobilityRange {
                first_q: r[0],
                nq: r[1],
                first_u: r[2],
                nu: r[3],
            })
            .collect();
        let nconstraints = ffi::system_num_constraints(sys);
        let ncontact = ffi::system_num_contact_forces(sys);
        debug_assert_eq!(ffi::system_num_bodies(sys), nb + 1);
        Ok(System {
            raw,
            _table: table,
            nq,
            nu,
            ranges,
            nconstraints,
            ncontact,
        })
    }

    fn sys(&self) -> &ffi::SimbodySystem {
        self.raw
            .as_ref()
            .expect("System always holds a Simbody system")
    }

    fn id(&self) -> usize {
        self.sys() as *const ffi::SimbodySystem as usize
    }

    fn check(&self, st: &State) -> Result<(), SimbodyError> {
        if st.owner == self.id() {
            Ok(())
        } else {
            Err(SimbodyError::new("the State belongs to another System"))
        }
    }

    /// Number of generalized coordinates q.
    pub fn nq(&self) -> usize {
        self.nq
    }
    /// Number of generalized speeds u.
    pub fn nu(&self) -> usize {
        self.nu
    }
    /// Number of bodies (Ground excluded).
    pub fn num_bodies(&self) -> usize {
        self.ranges.len()
    }
    /// Number of constraints.
    pub fn num_constraints(&self) -> usize {
        self.nconstraints
    }
    /// The q/u index ranges of body `body`'s mobilizer, or `None` if out of range.
    pub fn mobility_range(&self, body: usize) -> Option<MobilityRange> {
        self.ranges.get(body).copied()
    }
    /// Index of coordinate `c` in q, or `None` if it does not exist.
    pub fn q_index(&self, c: CoordinateRef) -> Option<usize> {
        let r = self.ranges.get(c.body)?;
        (c.mobility < r.nq).then_some(r.first_q + c.mobility)
    }
    /// Index in u of the speed paired with coordinate `c` (Euler-mode mobilizers have one u per
    /// q), or `None` if it does not exist.
    pub fn u_index(&self, c: CoordinateRef) -> Option<usize> {
        let r = self.ranges.get(c.body)?;
        (c.mobility < r.nu).then_some(r.first_u + c.mobility)
    }

    /// A new state with Simbody's defaults: q = 0, u = 0, t = 0, Euler angles for Ball/Free,
    /// constraints enabled as described; realized to Stage::Model.
    pub fn default_state(&self) -> Result<State, SimbodyError> {
        Ok(State {
            raw: ffi::new_state(self.sys()).context("default state")?,
            owner: self.id(),
        })
    }

    /// Realizes `st` through `stage` (cheap when already realized).
    pub fn realize(&self, st: &mut State, stage: Stage) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::realize(self.sys(), st.raw_mut(), stage.ffi())
            .context(format_args!("realize to {stage:?}"))
    }

    /// Enables or disables constraint `c` in `st` (invalidates Stage::Instance).
    pub fn set_constraint_enabled(
        &self,
        st: &mut State,
        c: usize,
        enabled: bool,
    ) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::set_constraint_enabled(self.sys(), st.raw_mut(), c, enabled)
            .context(format_args!("enable constraint {c}"))
    }

    /// Whether constraint `c` is enabled in `st`.
    pub fn constraint_enabled(&self, st: &State, c: usize) -> Result<bool, SimbodyError> {
        self.check(st)?;
        ffi::is_constraint_enabled(self.sys(), st.raw_ref(), c)
            .context(format_args!("constraint {c}"))
    }

    /// Number of contact force elements (those of [`MultibodyDescription::contact_forces`]).
    pub fn num_contact_forces(&self) -> usize {
        self.ncontact
    }

    /// The spatial force every contact force element applies on every body at `st`
    /// (Simbody's `Force::calcForceContribution`). Simbody's contact subsystem gives its contacts
    /// from Stage::Dynamics on, so `st` is realized to Dynamics first if it is below (with no
    /// Rust force active: the custom force adds nothing there). `out` has 6·(num_bodies + 1) numbers per contact force, in contact-force order;
    /// within one force, Ground first, then the bodies in index order; each is the torque about
    /// the body origin then the force, in Ground (N·m, N). Allocation-free after the first call
    /// on a state.
    pub fn contact_body_forces(&self, st: &mut State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::contact_body_forces(self.sys(), st.raw_mut(), out).context("contact body forces")
    }

    /// X_GB of every body into `out` (12·num_bodies: R_GB row-major, then origin in Ground, m).
    /// Needs Stage::Position. Allocation-free.
    pub fn body_transforms(&self, st: &State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::body_transforms(self.sys(), st.raw_ref(), out).context("body transforms")
    }

    /// Spatial velocity of every body into `out` (6·num_bodies: ω (rad/s), then the velocity of
    /// the body origin (m/s), both in Ground). Needs Stage::Velocity. Allocation-free.
    pub fn body_velocities(&self, st: &State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::body_velocities(self.sys(), st.raw_ref(), out).context("body velocities")
    }

    /// Projects q onto the position constraint manifold (`System::projectQ`) to relative
    /// `accuracy` (OpenSim uses 1e-10).
    pub fn project_q(&self, st: &mut State, accuracy: f64) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::project_q(self.sys(), st.raw_mut(), accuracy).context("projectQ")
    }

    /// Projects u onto the velocity constraint manifold (`System::projectU`), a least-squares
    /// (mass-unweighted) correction, to relative `accuracy`.
    pub fn project_u(&self, st: &mut State, accuracy: f64) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::project_u(self.sys(), st.raw_mut(), accuracy).context("projectU")
    }

    /// Assembles `st` with a `SimTK::Assembler` as OpenSim's `AssemblySolver::assemble` does
    /// (see [`AssemblySpec`]); writes the assembled q (and u) into `st` and returns the final
    /// goal value. Fails with Simbody's message when the constraints cannot be satisfied.
    pub fn assemble(&self, st: &mut State, spec: &AssemblySpec) -> Result<f64, SimbodyError> {
        self.check(st)?;
        let mut q = vec![0.0; self.nq];
        st.q(&mut q)?;
        let conv = |c: CoordinateRef| -> Result<(usize, i32, usize), SimbodyError> {
            let qi = self.q_index(c).ok_or_else(|| {
                SimbodyError::new(format!("assemble: no coordinate {c:?} in this system"))
            })?;
            Ok((c.body + 1, c.mobility as i32, qi))
        };
        let (mut gb, mut gq, mut gv, mut gw) = (vec![], vec![], vec![], vec![]);
        for t in &spec.tracked {
            let (b, m, qi) = conv(t.coordinate)?;
            gb.push(b);
            gq.push(m);
            gv.push(t.value.unwrap_or(q[qi]));
            gw.push(t.weight);
        }
        let (mut lb, mut lq) = (vec![], vec![]);
        for &c in &spec.locked {
            let (b, m, _) = conv(c)?;
            lb.push(b);
            lq.push(m);
        }
        let (mut rb, mut rq, mut rlo, mut rhi) = (vec![], vec![], vec![], vec![]);
        for r in &spec.restricted {
            let (b, m, _) = conv(r.coordinate)?;
            rb.push(b);
            rq.push(m);
            rlo.push(r.min);
            rhi.push(r.max);
        }
        ffi::assemble(
            self.sys(),
            st.raw_mut(),
            spec.accuracy,
            &gb,
            &gq,
            &gv,
            &gw,
            &lb,
            &lq,
            &rb,
            &rq,
            &rlo,
            &rhi,
            &spec.disabled_constraints,
        )
        .context("assembly failed")
    }

    /// Generalized forces f = Jᵀ·F (length nu) of spatial forces F on the bodies
    /// (`body_forces`: 6·num_bodies, torque (N·m) then force (N) in Ground, the force applied at
    /// the body origin). Needs Stage::Position. Mobility forces are *not* included; add them.
    pub fn jacobian_transpose(
        &self,
        st: &State,
        body_forces: &[f64],
        out: &mut [f64],
    ) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::jacobian_transpose(self.sys(), st.raw_ref(), body_forces, out)
            .context("multiplyBySystemJacobianTranspose")
    }

    /// The forces constraint `c` applies in `st` (zero when disabled). Needs
    /// Stage::Acceleration (Simbody computes the multipliers there).
    pub fn constraint_forces(
        &self,
        st: &State,
        c: usize,
    ) -> Result<ConstraintForces, SimbodyError> {
        self.check(st)?;
        let what = format_args!("forces of constraint {c}");
        let mut layout = [0usize; 3];
        ffi::constraint_layout(self.sys(), st.raw_ref(), c, &mut layout).context(what)?;
        let [nb, nu, anc] = layout;
        let mut bodies = vec![0usize; nb];
        let mut flat = vec![0.0; 6 * nb];
        let mut mobility_forces = vec![0.0; nu];
        ffi::constraint_forces(
            self.sys(),
            st.raw_ref(),
            c,
            &mut bodies,
            &mut flat,
            &mut mobility_forces,
        )
        .context(format_args!("forces of constraint {c}"))?;
        let body_ref = |m: usize| {
            if m == 0 {
                BodyRef::Ground
            } else {
                BodyRef::Body(m - 1)
            }
        };
        Ok(ConstraintForces {
            ancestor: body_ref(anc),
            bodies: bodies.into_iter().map(body_ref).collect(),
            body_forces: flat
                .chunks_exact(6)
                .map(|f| [-f[0], -f[1], -f[2], -f[3], -f[4], -f[5]])
                .collect(),
            mobility_forces: mobility_forces.into_iter().map(|f| -f).collect(),
        })
    }

    /// The reaction load of every mobilizer on its outboard body
    /// (`calcMobilizerReactionForces`): 6 numbers per body (moment N·m, then force N) at the
    /// origin of the body's mobilizer frame M, in Ground; `out` has 6 × [`System::num_bodies`]
    /// entries. Needs Stage::Acceleration (realize with the forces that act).
    pub fn mobilizer_reaction_forces(
        &self,
        st: &State,
        out: &mut [f64],
    ) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::mobilizer_reaction_forces(self.sys(), st.raw_ref(), out)
            .context("calcMobilizerReactionForces")
    }

    /// The system mass matrix M (nu × nu, row-major, kg·m² / kg mixed by coordinate type) at
    /// the configuration of `st`. Needs Stage::Position.
    pub fn mass_matrix(&self, st: &State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::mass_matrix(self.sys(), st.raw_ref(), out).context("calcM")
    }

    /// Inverse dynamics ignoring every constraint (Simbody's
    /// `calcResidualForceIgnoringConstraints`, as OpenSim's InverseDynamicsSolver): the mobility
    /// forces (length nu, N·m or N) that, added to the forces of `st`'s last Dynamics
    /// realization (the Rust force, gravity, contact), give the accelerations `udot` (length nu).
    /// Needs Stage::Dynamics (e.g. [`System::realize_with_force`] to Dynamics).
    pub fn residual_forces(
        &self,
        st: &State,
        udot: &[f64],
        out: &mut [f64],
    ) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::residual_forces(self.sys(), st.raw_ref(), udot, out)
            .context("calcResidualForceIgnoringConstraints")
    }

    /// OpenSim's moment-arm coupling vector c for coordinate `c` (`MomentArmSolver`, behaviour 14):
    /// on a copy of `st` with the constraints `unlock` disabled (the coordinate's own lock), set
    /// u = e_i, realize Velocity, `projectU(1e-10)`, and return u / u_i in `out` (length nu).
    pub fn coupling_vector(
        &self,
        st: &State,
        c: CoordinateRef,
        unlock: &[usize],
        out: &mut [f64],
    ) -> Result<(), SimbodyError> {
        self.check(st)?;
        let ui = self
            .u_index(c)
            .ok_or_else(|| SimbodyError::new(format!("coupling_vector: no coordinate {c:?}")))?;
        if out.len() != self.nu {
            return Err(SimbodyError::new(format!(
                "coupling_vector: output has {} entries, nu = {}",
                out.len(),
                self.nu
            )));
        }
        let mut s = st.clone();
        for &k in unlock {
            self.set_constraint_enabled(&mut s, k, false)?;
        }
        out.fill(0.0);
        out[ui] = 1.0;
        s.set_u(out)?;
        self.realize(&mut s, Stage::Velocity)?;
        self.project_u(&mut s, 1e-10)?;
        s.u(out)?;
        let d = out[ui];
        out.iter_mut().for_each(|x| *x /= d);
        Ok(())
    }
}

/// Adds a point force to a spatial-force array (layout of [`System::jacobian_transpose`]):
/// force `force` (N, Ground) applied at `point` (m, body frame) of `body` adds torque
/// (R_GB·point) × force and the force itself. `transforms` is the output of
/// [`System::body_transforms`]. Forces on Ground are ignored (they do no work).
pub fn add_point_force(
    transforms: &[f64],
    body: BodyRef,
    point: [f64; 3],
    force: [f64; 3],
    body_forces: &mut [f64],
) {
    let BodyRef::Body(b) = body else {
        return;
    };
    let r = &transforms[12 * b..12 * b + 9];
    let p = [
        r[0] * point[0] + r[1] * point[1] + r[2] * point[2],
        r[3] * point[0] + r[4] * point[1] + r[5] * point[2],
        r[6] * point[0] + r[7] * point[1] + r[8] * point[2],
    ];
    let f = &mut body_forces[6 * b..6 * b + 6];
    f[0] += p[1] * force[2] - p[2] * force[1];
    f[1] += p[2] * force[0] - p[0] * force[2];
    f[2] += p[0] * force[1] - p[1] * force[0];
    f[3] += force[0];
    f[4] += force[1];
    f[5] += force[2];
}

/// Body `b`'s pose from a [`System::body_transforms`] array.
pub fn pose(transforms: &[f64], b: usize) -> super::Transform {
    let t = &transforms[12 * b..12 * b + 12];
    super::Transform {
        rotation: [[t[0], t[1], t[2]], [t[3], t[4], t[5]], [t[6], t[7], t[8]]],
        translation: [t[9], t[10], t[11]],
    }
}

/// The rotation matrix of body-fixed X-Y-Z rotations by `angles` (rad), computed by Simbody's
/// `Rotation(BodyRotationSequence, a0, XAxis, a1, YAxis, a2, ZAxis)` — the way OpenSim turns a
/// frame's `orientation` into a rotation, so joint frames match OpenSim bit for bit.
pub fn body_xyz_rotation(angles: [f64; 3]) -> [[f64; 3]; 3] {
    let mut m = [0.0; 9];
    // Only fails on wrong slice lengths, which cannot happen here.
    ffi::body_xyz_rotation(&angles, &mut m).expect("fixed-size arrays");
    [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]
}

// ---- forward dynamics: the Rust force and its auxiliary states -------------------------------

impl System {
    /// Realizes `st` through `stage` with `force` as the Rust force: cached results at
    /// Stage::Dynamics and above are dropped first, so forces (and, at Stage::Acceleration,
    /// u̇, q̇ and constraint multipliers) are recomputed with this model. Errors: a failing
    /// force model (its message, with the time) or Simbody's exception.
    pub fn realize_with_force(
        &self,
        st: &mut State,
        stage: Stage,
        force: &mut dyn ForceModel,
    ) -> Result<(), SimbodyError> {
        self.check(st)?;
        let mut cb = ForceCallback::new(force);
        let r = ffi::realize_with_force(self.sys(), st.raw_mut(), stage.ffi(), &mut cb)
            .context(format_args!("realize to {stage:?} with forces"));
        finish(r, cb)
    }

    /// Number of auxiliary (Z) states the Rust force owns (declared in the description).
    pub fn num_auxiliary(&self) -> usize {
        ffi::system_num_auxiliary(self.sys())
    }

    /// Copies the auxiliary states z of `st` into `out` (length [`System::num_auxiliary`]).
    pub fn z(&self, st: &State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::state_get_z(self.sys(), st.raw_ref(), out).context("z")
    }

    /// Sets the auxiliary states z of `st` (length [`System::num_auxiliary`]); invalidates
    /// Stage::Dynamics and later.
    pub fn set_z(&self, st: &mut State, z: &[f64]) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::state_set_z(self.sys(), st.raw_mut(), z).context("set z")
    }

    /// ż of the auxiliary states (length [`System::num_auxiliary`]); needs
    /// Stage::Acceleration.
    pub fn zdot(&self, st: &State, out: &mut [f64]) -> Result<(), SimbodyError> {
        self.check(st)?;
        ffi::state_get_zdot(self.sys(), st.raw_ref(), out).context("zdot")
    }

    /// Kinetic energy and potential energy (J) of `st`, `[kinetic, potential]`. The potential
    /// energy is gravity's (m g·h of each body's mass centre, h along −gravity from Ground's
    /// origin); Rust forces contribute 0. Needs Stage::Dynamics.
    pub fn energy(&self, st: &State) -> Result<[f64; 2], SimbodyError> {
        self.check(st)?;
        let mut e = [0.0; 2];
        ffi::system_energy(self.sys(), st.raw_ref(), &mut e).context("energy")?;
        Ok(e)
    }
}

impl State {
    /// Time derivatives of the generalized coordinates q̇ (length nq); needs Stage::Velocity.
    pub fn qdot(&self, out: &mut [f64]) -> Result<(), SimbodyError> {
        ffi::state_get_qdot(self.raw_ref(), out).context("State::qdot")
    }
}

// Crate-internal access to the FFI handles for the integrator (`integrator.rs`), which lives
// beside this one.
impl System {
    pub(crate) fn ffi(&self) -> &ffi::SimbodySystem {
        self.sys()
    }
    pub(crate) fn check_owner(&self, st: &State) -> Result<(), SimbodyError> {
        self.check(st)
    }
}

impl State {
    pub(crate) fn ffi(&self) -> &ffi::SimbodyState {
        self.raw_ref()
    }
    pub(crate) fn ffi_mut(&mut self) -> std::pin::Pin<&mut ffi::SimbodyState> {
        self.raw_mut()
    }
}
