// Thin adapter between handsim (Rust) and Simbody. No model semantics here: see design.md,
// "The C++ shim contract". Rust hands over flat arrays of numbers and indices; this file turns
// them into Simbody objects, realizes the system and hands back flat arrays.
//
// Flat layouts used throughout (all SI, radians):
//   transform (12 doubles): rotation matrix row-major R[0][0], R[0][1], ..., R[2][2], then the
//                           origin p[0..3]; X maps frame-B coordinates to frame-A: x_A = R x_B + p.
//   spatial vector (6):     angular part first (ω or torque), then linear part (v or force).
//   inertia (6):            Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the body origin, body axes.
// Mobilized-body indices are Simbody's: 0 = Ground, bodies 1.. in the order they were added.
// Every function that can reach Simbody code that throws is declared `-> Result` in the bridge,
// so cxx turns a C++ exception into a Rust `Err` carrying `what()`.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>

#include "rust/cxx.h"

namespace handsim {

// Codes shared with Rust, defined once as cxx shared enums in src/simbody/bridge.rs; the
// generated header handsim/src/simbody/bridge.rs.h gives their enumerators (these are opaque
// declarations with the same underlying types).
enum class MobilizerKind : std::uint8_t;
enum class IntegratorMethod : std::int32_t;
enum class Stage : std::int32_t;
enum class ContactForceKind : std::uint8_t;
enum class ContactShapeKind : std::uint8_t;

// Rust-owned table of functions (opaque to C++); defined by the bridge.
struct FunctionTable;
// Rust-owned force callback (opaque to C++); defined by the bridge
// (src/simbody/force_callback.rs).
struct ForceCallback;

// One multibody system: matter + forces + gravity. Mutable while being built; after
// `system_finalize` it is only ever used through const references (all per-use data lives in
// `SimbodyState`). Pimpl, so that this header (compiled into the cxx glue) needs no Simbody.
class SimbodySystem {
public:
    struct Impl;
    explicit SimbodySystem(std::unique_ptr<Impl> impl);
    ~SimbodySystem();
    std::unique_ptr<Impl> impl;
};

// A Simbody State for one SimbodySystem.
class SimbodyState {
public:
    struct Impl;
    explicit SimbodyState(std::unique_ptr<Impl> impl);
    ~SimbodyState();
    std::unique_ptr<Impl> impl;
};

// A Simbody integrator (RK-Merson, ...) and TimeStepper advancing states of one SimbodySystem.
// Holds a reference to the system, which must outlive it.
class SimbodyIntegrator {
public:
    struct Impl;
    explicit SimbodyIntegrator(std::unique_ptr<Impl> impl);
    ~SimbodyIntegrator();
    std::unique_ptr<Impl> impl;
};

// Simbody's version as "major.minor.patch", read from the linked library.
rust::String simbody_version();

// Rotation matrix (9, row-major) of body-fixed X-Y-Z rotations by angles (3, rad), computed by
// Simbody exactly as OpenSim builds frame orientations.
void body_xyz_rotation(rust::Slice<const double> angles, rust::Slice<double> out);

// ---- building ---------------------------------------------------------------------------------

// A new, empty system with uniform gravity `gravity` (3, m/s²) whose callback functions live in
// `table` (which must outlive the system).
std::unique_ptr<SimbodySystem> new_system(rust::Slice<const double> gravity,
                                          const FunctionTable& table);

// Adds a mobilized body of kind `kind`; returns its mobilized-body index. For FunctionBased:
// `nmobilities`, `axes` (18:
// six axes, 3 rotations then 3 translations), `functions` (6 table indices), `coord_counts`
// (6: how many mobilities each axis function reads) and `coord_indices` (their concatenation).
std::size_t system_add_body(SimbodySystem& sys, std::size_t parent, MobilizerKind kind,
                            bool reversed, double mass, rust::Slice<const double> com,
                            rust::Slice<const double> inertia_origin,
                            rust::Slice<const double> x_pf, rust::Slice<const double> x_bm,
                            std::int32_t nmobilities, rust::Slice<const double> axes,
                            rust::Slice<const std::size_t> functions,
                            rust::Slice<const std::uint32_t> coord_counts,
                            rust::Slice<const std::int32_t> coord_indices);

// Constraint::CoordinateCoupler over the coordinates (bodies[k], qs[k]); the residual function
// is table entry `function` of bodies.size() arguments. Returns the constraint's index.
std::size_t system_add_coupler(SimbodySystem& sys, rust::Slice<const std::size_t> bodies,
                               rust::Slice<const std::int32_t> qs, std::size_t function,
                               bool enabled);

// Constraint::Weld between frame F1 on body1 (x_b1f1) and F2 on body2 (x_b2f2).
std::size_t system_add_weld(SimbodySystem& sys, std::size_t body1,
                            rust::Slice<const double> x_b1f1, std::size_t body2,
                            rust::Slice<const double> x_b2f2, bool enabled);

// Constraint::Ball joining point p1 (body1 frame) and p2 (body2 frame).
std::size_t system_add_ball(SimbodySystem& sys, std::size_t body1, rust::Slice<const double> p1,
                            std::size_t body2, rust::Slice<const double> p2, bool enabled);

// Constraint::PrescribedMotion q(body, q) = f(t), f = table entry `function` (1 argument).
// Constraint::ConstantSpeed: mobility `u` of `body`'s mobilizer held at speed 0 (a lock of a
// coordinate whose speed is its time derivative).
std::size_t system_add_constant_speed(SimbodySystem& sys, std::size_t body, std::int32_t u,
                                      bool enabled);
std::size_t system_add_prescribed(SimbodySystem& sys, std::size_t body, std::int32_t q,
                                  std::size_t function, bool enabled);

// ---- contact (OpenSim's HuntCrossleyForce / ElasticFoundationForce) ---------------------------
//
// The system gets one GeneralContactSubsystem (created with the first contact force). Each
// contact force gets its own contact set there and one Simbody force element on that set.

// A contact force element of `kind` on a new contact set, with the friction model's transition
// velocity (m/s). Returns the contact force's index (0, 1, ... in the order added).
std::size_t system_add_contact_force(SimbodySystem& sys, ContactForceKind kind,
                                     double transition_velocity);

// Adds a surface of `shape` on mobilized body `body`, placed at x_bs (12: the surface frame in
// the body frame), to the contact set of contact force `force`. dims: Sphere [radius],
// Ellipsoid [3 semi-axes], others []. TriangleMesh: vertices (3 per vertex, m, surface frame)
// and faces (3 vertex indices per triangle); others take empty arrays. When has_parameters,
// parameters = [stiffness, dissipation, static, dynamic, viscous friction] go to the force
// element's setBodyParameters for this surface. Returns the surface's ContactSurfaceIndex.
std::size_t contact_force_add_surface(SimbodySystem& sys, std::size_t force, std::size_t body,
                                      ContactShapeKind shape, rust::Slice<const double> x_bs,
                                      rust::Slice<const double> dims,
                                      rust::Slice<const double> vertices,
                                      rust::Slice<const std::int32_t> faces, bool has_parameters,
                                      rust::Slice<const double> parameters);

std::size_t system_num_contact_forces(const SimbodySystem& sys);

// The spatial force each contact force element applies on every mobilized body (Ground
// included) at `st` (Force::calcForceContribution; the contact subsystem reports contacts from
// Stage::Dynamics, so `st` is realized to Dynamics first if it is below, with no Rust force
// callback active): out = 6 numbers (torque about the body origin, then force; in Ground) per mobilized body
// per contact force, force-major. Allocation-free after the first call on a state.
void contact_body_forces(const SimbodySystem& sys, SimbodyState& st, rust::Slice<double> out);

// realizeTopology, then a default state in Euler-angle mode realized to Stage::Model.
void system_finalize(SimbodySystem& sys);

// ---- queries on a finalized system ------------------------------------------------------------

std::size_t system_num_bodies(const SimbodySystem& sys);  // including Ground
std::size_t system_num_constraints(const SimbodySystem& sys);
std::size_t system_nq(const SimbodySystem& sys);
std::size_t system_nu(const SimbodySystem& sys);
// Per mobilized body (Ground included, 4 entries each): first q index, nq, first u index, nu.
void system_q_u_ranges(const SimbodySystem& sys, rust::Slice<std::size_t> out);

// ---- states -----------------------------------------------------------------------------------

std::unique_ptr<SimbodyState> new_state(const SimbodySystem& sys);
std::unique_ptr<SimbodyState> clone_state(const SimbodyState& st);
void state_get_q(const SimbodyState& st, rust::Slice<double> out);
void state_set_q(SimbodyState& st, rust::Slice<const double> q);
void state_get_u(const SimbodyState& st, rust::Slice<double> out);
void state_set_u(SimbodyState& st, rust::Slice<const double> u);
double state_get_time(const SimbodyState& st);
void state_set_time(SimbodyState& st, double t);
void state_get_q_err(const SimbodyState& st, rust::Slice<double> out);
std::size_t state_nq_err(const SimbodyState& st);

// Realize to `stage`.
void realize(const SimbodySystem& sys, SimbodyState& st, Stage stage);
void set_constraint_enabled(const SimbodySystem& sys, SimbodyState& st, std::size_t constraint,
                            bool enabled);
bool is_constraint_enabled(const SimbodySystem& sys, const SimbodyState& st,
                           std::size_t constraint);

// Transforms X_GB of all non-ground bodies (12 each). Needs Stage::Position.
void body_transforms(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out);
// Spatial velocities (ω, v of the body origin) in Ground of all non-ground bodies (6 each).
void body_velocities(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out);

void project_q(const SimbodySystem& sys, SimbodyState& st, double accuracy);
void project_u(const SimbodySystem& sys, SimbodyState& st, double accuracy);

// SimTK::Assembler with the given accuracy, system constraints hard (weight ∞), QValue goals
// (goal_bodies[k], goal_qs[k]) → goal_values[k] with goal_weights[k], lockQ on (lock_bodies,
// lock_qs), restrictQ on (restrict_bodies, restrict_qs) to [lo, hi], and the listed constraints
// disabled in the assembler's working copy. Updates q (and u) of `st`; returns the final goal.
double assemble(const SimbodySystem& sys, SimbodyState& st, double accuracy,
                rust::Slice<const std::size_t> goal_bodies, rust::Slice<const std::int32_t> goal_qs,
                rust::Slice<const double> goal_values, rust::Slice<const double> goal_weights,
                rust::Slice<const std::size_t> lock_bodies, rust::Slice<const std::int32_t> lock_qs,
                rust::Slice<const std::size_t> restrict_bodies,
                rust::Slice<const std::int32_t> restrict_qs, rust::Slice<const double> restrict_lo,
                rust::Slice<const double> restrict_hi,
                rust::Slice<const std::size_t> disabled_constraints);

// f = Jᵀ F: generalized forces (nu) from spatial forces on all non-ground bodies (6 each,
// torque then force, in Ground, applied at the body origin). Needs Stage::Position.
void jacobian_transpose(const SimbodySystem& sys, const SimbodyState& st,
                        rust::Slice<const double> body_forces, rust::Slice<double> out);

// Mass matrix M (nu × nu, row-major) of the whole system. Needs Stage::Position.
void mass_matrix(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out);

// Inverse dynamics of the tree with every constraint ignored (SimbodyMatterSubsystem::
// calcResidualForceIgnoringConstraints, what OpenSim's InverseDynamicsSolver calls): the mobility
// forces (nu) that, added to the forces applied at the state's last Dynamics realization (the
// Rust force, gravity, contact), produce the accelerations `udot` (nu). Needs Stage::Dynamics.
void residual_forces(const SimbodySystem& sys, const SimbodyState& st,
                     rust::Slice<const double> udot, rust::Slice<double> out);

// Generalized accelerations u̇ (nu). Needs Stage::Acceleration.
void state_get_udot(const SimbodyState& st, rust::Slice<double> out);

// Constraint `c`'s layout: out = [number of constrained bodies, number of constrained mobilities,
// mobilized-body index of the ancestor body A in which its body forces are expressed].
void constraint_layout(const SimbodySystem& sys, const SimbodyState& st, std::size_t c,
                       rust::Slice<std::size_t> out);

// The forces constraint `c` applies, from its multipliers (Constraint::
// calcConstraintForcesFromMultipliers): `bodies` gets the constrained bodies' mobilized-body
// indices, `body_forces` 6 per body (moment about the body origin, then force; expressed in
// the ancestor frame A), `mobility_forces` one per constrained mobility. All zero when the
// constraint is disabled. Needs Stage::Acceleration.
void constraint_forces(const SimbodySystem& sys, const SimbodyState& st, std::size_t c,
                       rust::Slice<std::size_t> bodies, rust::Slice<double> body_forces,
                       rust::Slice<double> mobility_forces);

// The reaction load each mobilizer applies to its outboard body
// (SimbodyMatterSubsystem::calcMobilizerReactionForces): 6 numbers per non-ground body in
// mobilized-body order, moment then force, at the body's mobilizer frame M origin, expressed
// in Ground. Needs Stage::Acceleration.
void mobilizer_reaction_forces(const SimbodySystem& sys, const SimbodyState& st,
                               rust::Slice<double> out);

// ---- forward dynamics (Rust forces through one Force::Custom) -------------------------------
//
// Every system carries one Force::Custom (added by new_system). Its calcForce calls the Rust
// ForceCallback that is *active* on the system, and adds nothing when none is. A callback is
// active only for the duration of a call that receives it (realize_with_force, the integrator
// functions below); the slot lives in the system, which is why a SimbodySystem must be used by
// one thread at a time (the Rust System is Send, not Sync). The callback receives t, q, u, the
// body transforms (12 per non-ground body) and spatial velocities (6 per non-ground body) and
// fills body forces (6 per non-ground body: torque, force; Ground frame; about the body origin)
// and mobility forces (nu), both zeroed before the call; it also receives the auxiliary states
// z and fills their derivatives zdot (see system_set_num_auxiliary).

// Auxiliary (Z) states owned by the Rust force: `nz` of them, allocated (initially 0) in the
// force subsystem by the custom force's realizeTopology; their derivatives come from the same
// callback (`z` in, `zdot` out, zdot zeroed before the call; 0 when no callback is active).
// Must be called before system_finalize.
void system_set_num_auxiliary(SimbodySystem& sys, std::size_t nz);
std::size_t system_num_auxiliary(const SimbodySystem& sys);
void state_get_z(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out);
void state_set_z(const SimbodySystem& sys, SimbodyState& st, rust::Slice<const double> z);
// ż of the auxiliary states. Needs Stage::Acceleration.
void state_get_zdot(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out);

// Drops every cached result at Stage::Dynamics and above, then realizes `stage` with `cb`
// active (so forces are always recomputed by this callback).
void realize_with_force(const SimbodySystem& sys, SimbodyState& st, Stage stage,
                        ForceCallback& cb);
// q̇ (nq). Needs Stage::Velocity.
void state_get_qdot(const SimbodyState& st, rust::Slice<double> out);
// Kinetic energy and potential energy of Simbody's own forces (gravity; the Rust force reports
// 0) in J: out = [kinetic, potential]. Needs Stage::Dynamics.
void system_energy(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out);

// A new integrator of class `method`. Settings that are NaN (or, for
// internal_step_limit, <= 0) are left at Simbody's defaults. `every_internal_step`: stepTo
// returns after every accepted internal step (Integrator::setReturnEveryInternalStep and
// TimeStepper::setReportAllSignificantStates), as OpenSim's Manager.
std::unique_ptr<SimbodyIntegrator> new_integrator(const SimbodySystem& sys,
                                                  IntegratorMethod method, double accuracy,
                                                  double constraint_tolerance, double min_step,
                                                  double max_step,
                                                  std::int32_t internal_step_limit,
                                                  double final_time, bool every_internal_step);
// TimeStepper::initialize from a copy of `st` (realizes it, so `cb` is called).
void integrator_initialize(const SimbodySystem& sys, SimbodyIntegrator& integ,
                           const SimbodyState& st, ForceCallback& cb);
// TimeStepper::stepTo(report_time) with `cb` active; returns the SuccessfulStepStatus code.
std::int32_t integrator_step_to(const SimbodySystem& sys, SimbodyIntegrator& integ,
                                double report_time, ForceCallback& cb);
// Copies the integrator's current state (Integrator::getState) into `st`.
void integrator_get_state(const SimbodyIntegrator& integ, SimbodyState& st);
double integrator_time(const SimbodyIntegrator& integ);
// out = [steps taken, steps attempted, realizations, projections, error-test failures,
// convergence failures] (6).
void integrator_counts(const SimbodyIntegrator& integ, rust::Slice<std::int64_t> out);
// out = [previous step size taken, actual initial step size, predicted next step size] (s).
void integrator_step_sizes(const SimbodyIntegrator& integ, rust::Slice<double> out);
// Whether the simulation is over, and if so its TerminationReason code (else -1).
std::int32_t integrator_termination(const SimbodyIntegrator& integ);
rust::String integrator_method_name(const SimbodyIntegrator& integ);

}  // namespace handsim
