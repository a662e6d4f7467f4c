#include "shim.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "SimTKcommon.h"
#include "Simbody.h"
#include "simbody/internal/AssemblyCondition_QValue.h"
#include "simmath/RungeKutta2Integrator.h"
#include "simmath/RungeKutta3Integrator.h"
#include "simmath/RungeKuttaFeldbergIntegrator.h"
#include "simmath/RungeKuttaMersonIntegrator.h"
#include "simmath/SemiExplicitEuler2Integrator.h"
#include "simmath/ExplicitEulerIntegrator.h"
#include "simmath/VerletIntegrator.h"
#include "simmath/CPodesIntegrator.h"
#include "simmath/TimeStepper.h"

// The cxx-generated declarations of the Rust side (FunctionTable, table_value, ...).
#include "handsim/src/simbody/bridge.rs.h"

namespace handsim {

using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::MobilizerQIndex;
using SimTK::Real;
using SimTK::Transform;
using SimTK::Vec3;

// ---- the two opaque classes -------------------------------------------------------------------

struct SimbodySystem::Impl {
    explicit Impl(const FunctionTable& t) : matter(system), forces(system), table(&t) {}
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter;
    SimTK::GeneralForceSubsystem forces;
    const FunctionTable* table;
    std::vector<SimTK::ConstraintIndex> constraints;
    SimTK::State default_state;
    bool finalized = false;
    // The Rust force callback active during the current call (see shim.h, "forward dynamics"),
    // and flat scratch arrays the custom force fills for it (no allocation per evaluation).
    // Mutable: written through const references, one thread at a time (System is not Sync).
    mutable ForceCallback* active_force = nullptr;
    mutable std::vector<double> f_q, f_u, f_x, f_v, f_body, f_mob, f_z, f_zdot;
    // Auxiliary (Z) states owned by the Rust force: how many, and where the force subsystem's
    // Z block starts (set when the custom force allocates them in realizeTopology).
    std::size_t num_z = 0;
    mutable int z_start = 0;
    // True while the Rust callback runs: a force model that realizes a state of this same
    // system from inside its callback would re-enter it (aliasing its `&mut`); refused.
    mutable bool in_callback = false;
    // Contact (created with the first contact force): one contact set and one force element
    // per contact force, as OpenSim's HuntCrossleyForce / ElasticFoundationForce build them.
    struct ContactForce {
        ContactForceKind kind;
        SimTK::ContactSetIndex set;
        SimTK::ForceIndex force;
    };
    std::unique_ptr<SimTK::GeneralContactSubsystem> contacts;
    std::vector<ContactForce> contact_forces;
};
SimbodySystem::SimbodySystem(std::unique_ptr<Impl> i) : impl(std::move(i)) {}
SimbodySystem::~SimbodySystem() = default;

struct SimbodyState::Impl {
    explicit Impl(const SimTK::State& s) : state(s) {}
    SimTK::State state;
    // Scratch for jacobian_transpose, so repeated calls do not allocate. Per state, hence per
    // thread; never part of the physics.
    SimTK::Vector_<SimTK::SpatialVec> scratch_forces;
    SimTK::Vector scratch_gen;
    // Scratch for contact_body_forces (Force::calcForceContribution resizes only once).
    SimTK::Vector_<SimTK::SpatialVec> contact_bodies;
    SimTK::Vector_<Vec3> contact_particles;
    SimTK::Vector contact_mobilities;
};
SimbodyState::SimbodyState(std::unique_ptr<Impl> i) : impl(std::move(i)) {}
SimbodyState::~SimbodyState() = default;

namespace {

// ---- helpers: flat arrays <-> Simbody types ---------------------------------------------------

void need(bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("handsim shim: ") + what);
}

void need_len(std::size_t got, std::size_t want, const char* what) {
    if (got != want)
        throw std::invalid_argument(std::string("handsim shim: ") + what + " has " +
                                    std::to_string(got) + " numbers, expected " +
                                    std::to_string(want));
}

Vec3 vec3(rust::Slice<const double> a, const char* what) {
    need_len(a.size(), 3, what);
    return Vec3(a[0], a[1], a[2]);
}

// 12 numbers (row-major rotation, then translation) -> Transform. The rotation is taken as
// given (Rust passes orthonormal matrices); Simbody's Rotation(Mat33) would re-orthogonalize.
Transform transform(rust::Slice<const double> a, const char* what) {
    need_len(a.size(), 12, what);
    SimTK::Mat33 m(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]);
    SimTK::Rotation r;
    r.setRotationFromMat33TrustMe(m);
    return Transform(r, Vec3(a[9], a[10], a[11]));
}

void put_transform(const Transform& x, double* out) {
    const SimTK::Rotation& r = x.R();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out[3 * i + j] = r[i][j];
    for (int i = 0; i < 3; ++i) out[9 + i] = x.p()[i];
}

const SimbodySystem::Impl& finalized(const SimbodySystem& sys) {
    need(sys.impl->finalized, "the system is not finalized");
    return *sys.impl;
}

const SimTK::State& at_stage(const SimTK::State& s, SimTK::Stage g, const char* what) {
    if (s.getSystemStage() < g)
        throw std::invalid_argument(std::string("handsim shim: ") + what +
                                    " needs a state realized to Stage::" + g.getName() +
                                    " but it is at Stage::" + s.getSystemStage().getName());
    return s;
}

// Simbody's level of a bridge stage code.
SimTK::Stage simtk_stage(Stage stage) {
    switch (stage) {
        case Stage::Model: return SimTK::Stage::Model;
        case Stage::Instance: return SimTK::Stage::Instance;
        case Stage::Time: return SimTK::Stage::Time;
        case Stage::Position: return SimTK::Stage::Position;
        case Stage::Velocity: return SimTK::Stage::Velocity;
        case Stage::Dynamics: return SimTK::Stage::Dynamics;
        case Stage::Acceleration: return SimTK::Stage::Acceleration;
        case Stage::Report: return SimTK::Stage::Report;
    }
    // A shared enum can carry any value of its underlying type.
    throw std::invalid_argument("handsim shim: invalid stage");
}

MobilizedBodyIndex mobod_index(const SimbodySystem& sys, std::size_t b) {
    need(b < static_cast<std::size_t>(sys.impl->matter.getNumBodies()),
         "mobilized body index out of range");
    return MobilizedBodyIndex(static_cast<int>(b));
}

SimTK::ConstraintIndex constraint_index(const SimbodySystem& sys, std::size_t c) {
    need(c < sys.impl->constraints.size(), "constraint index out of range");
    return sys.impl->constraints[c];
}

// ---- a SimTK::Function whose value and derivatives are computed in Rust -------------------------

// Holds only a pointer to the Rust-owned table and an index into it: no mutable data, so it is
// safe to evaluate from several threads at once (the Rust functions are Sync).
class RustFunction : public SimTK::Function {
public:
    RustFunction(const FunctionTable* table, std::size_t index, int nargs)
        : table_(table), index_(index), nargs_(nargs) {}

    Real calcValue(const SimTK::Vector& x) const override {
        Args a(x);
        return table_value(*table_, index_, a.slice());
    }

    Real calcDerivative(const SimTK::Array_<int>& components,
                        const SimTK::Vector& x) const override {
        Args a(x);
        std::array<std::int32_t, 8> c{};
        const std::size_t n = components.size();
        if (n > c.size()) return SimTK::NaN;
        for (std::size_t i = 0; i < n; ++i) c[i] = components[i];
        return table_derivative(*table_, index_, rust::Slice<const std::int32_t>(c.data(), n),
                                a.slice());
    }
    using SimTK::Function::calcDerivative;

    int getArgumentSize() const override { return nargs_; }
    int getMaxDerivativeOrder() const override {
        return static_cast<int>(table_max_derivative_order(*table_, index_));
    }
    RustFunction* clone() const override { return new RustFunction(*this); }

private:
    // The argument vector copied into contiguous storage (a Simbody Vector may be strided);
    // no allocation for up to 16 arguments.
    struct Args {
        explicit Args(const SimTK::Vector& x) : n(x.size()) {
            double* dst = buf.data();
            if (n > static_cast<int>(buf.size())) {
                heap.resize(n);
                dst = heap.data();
            }
            for (int i = 0; i < n; ++i) dst[i] = x[i];
            ptr = dst;
        }
        rust::Slice<const double> slice() const {
            return rust::Slice<const double>(ptr, static_cast<std::size_t>(n));
        }
        int n;
        std::array<double, 16> buf{};
        std::vector<double> heap;
        const double* ptr;
    };

    const FunctionTable* table_;
    std::size_t index_;
    int nargs_;
};

// ---- the one Force::Custom whose forces Rust computes ----------------------------------------

class RustForce : public SimTK::Force::Custom::Implementation {
public:
    explicit RustForce(const SimbodySystem::Impl* sys) : sys_(sys) {}

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<Vec3>&, SimTK::Vector& mobilityForces) const override {
        const SimbodySystem::Impl& S = *sys_;
        ForceCallback* cb = S.active_force;
        if (cb == nullptr) {
            // No Rust force: auxiliary states stay constant.
            if (S.num_z > 0) {
                SimTK::Vector& zdot = S.forces.updZDot(s);
                for (std::size_t i = 0; i < S.num_z; ++i) zdot[S.z_start + static_cast<int>(i)] = 0;
            }
            return;
        }
        // Before touching the scratch arrays, which the running callback is reading.
        need(!S.in_callback,
             "a force model realized a state of its own system from inside its callback");
        const int nb = S.matter.getNumBodies();
        const int nq = s.getNQ(), nu = s.getNU();
        S.f_q.resize(nq);
        S.f_u.resize(nu);
        S.f_x.resize(12 * static_cast<std::size_t>(nb - 1));
        S.f_v.resize(6 * static_cast<std::size_t>(nb - 1));
        S.f_body.assign(6 * static_cast<std::size_t>(nb - 1), 0.0);
        S.f_mob.assign(nu, 0.0);
        const int nz = static_cast<int>(S.num_z);
        S.f_z.resize(nz);
        S.f_zdot.assign(nz, 0.0);
        if (nz > 0) {
            const SimTK::Vector& z = S.forces.getZ(s);
            for (int i = 0; i < nz; ++i) S.f_z[i] = z[S.z_start + i];
        }
        for (int i = 0; i < nq; ++i) S.f_q[i] = s.getQ()[i];
        for (int i = 0; i < nu; ++i) S.f_u[i] = s.getU()[i];
        for (int b = 1; b < nb; ++b) {
            const MobilizedBody& m = S.matter.getMobilizedBody(MobilizedBodyIndex(b));
            put_transform(m.getBodyTransform(s), &S.f_x[12 * (b - 1)]);
            const SimTK::SpatialVec& v = m.getBodyVelocity(s);
            for (int i = 0; i < 3; ++i) {
                S.f_v[6 * (b - 1) + i] = v[0][i];
                S.f_v[6 * (b - 1) + 3 + i] = v[1][i];
            }
        }
        using CS = rust::Slice<const double>;
        using MS = rust::Slice<double>;
        S.in_callback = true;
        const bool ok = force_callback(*cb, s.getTime(), CS(S.f_q.data(), S.f_q.size()),
                                       CS(S.f_u.data(), S.f_u.size()),
                                       CS(S.f_x.data(), S.f_x.size()),
                                       CS(S.f_v.data(), S.f_v.size()),
                                       CS(S.f_z.data(), S.f_z.size()),
                                       MS(S.f_body.data(), S.f_body.size()),
                                       MS(S.f_mob.data(), S.f_mob.size()),
                                       MS(S.f_zdot.data(), S.f_zdot.size()));
        S.in_callback = false;
        if (!ok) {
            // The Rust side recorded the error; poison the forces so nothing silently goes on.
            std::fill(S.f_body.begin(), S.f_body.end(), SimTK::NaN);
            std::fill(S.f_mob.begin(), S.f_mob.end(), SimTK::NaN);
            std::fill(S.f_zdot.begin(), S.f_zdot.end(), SimTK::NaN);
        }
        if (nz > 0) {
            SimTK::Vector& zdot = S.forces.updZDot(s);
            for (int i = 0; i < nz; ++i) zdot[S.z_start + i] = S.f_zdot[i];
        }
        for (int b = 1; b < nb; ++b) {
            const double* f = &S.f_body[6 * (b - 1)];
            bodyForces[b] += SimTK::SpatialVec(Vec3(f[0], f[1], f[2]), Vec3(f[3], f[4], f[5]));
        }
        for (int i = 0; i < nu; ++i) mobilityForces[i] += S.f_mob[i];
    }

    Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }

    // Allocates the auxiliary states (initially 0) in the force subsystem.
    void realizeTopology(SimTK::State& s) const override {
        if (sys_->num_z == 0) return;
        const SimTK::Vector init(static_cast<int>(sys_->num_z), 0.0);
        sys_->z_start = static_cast<int>(sys_->forces.allocateZ(s, init));
    }

private:
    const SimbodySystem::Impl* sys_;
};

// Makes `cb` the active force callback of `sys` for the lifetime of this guard.
class ActiveForce {
public:
    ActiveForce(const SimbodySystem::Impl& sys, ForceCallback& cb) : sys_(sys) {
        need(sys_.active_force == nullptr, "a force callback is already active on this system");
        sys_.active_force = &cb;
    }
    ~ActiveForce() { sys_.active_force = nullptr; }
    ActiveForce(const ActiveForce&) = delete;
    ActiveForce& operator=(const ActiveForce&) = delete;

private:
    const SimbodySystem::Impl& sys_;
};

}  // namespace

struct SimbodyIntegrator::Impl {
    explicit Impl(const SimbodySystem::Impl& s) : sys(&s) {}
    const SimbodySystem::Impl* sys;
    std::unique_ptr<SimTK::Integrator> integ;
    std::unique_ptr<SimTK::TimeStepper> stepper;
    bool every_internal_step = false;
};
SimbodyIntegrator::SimbodyIntegrator(std::unique_ptr<Impl> i) : impl(std::move(i)) {}
SimbodyIntegrator::~SimbodyIntegrator() = default;

rust::String simbody_version() {
    int major = 0, minor = 0, build = 0;
    SimTK_version_SimTKcommon(&major, &minor, &build);
    return rust::String(std::to_string(major) + "." + std::to_string(minor) + "." +
                        std::to_string(build));
}

void body_xyz_rotation(rust::Slice<const double> angles, rust::Slice<double> out) {
    need_len(angles.size(), 3, "angles");
    need_len(out.size(), 9, "rotation buffer");
    const SimTK::Rotation r(SimTK::BodyRotationSequence, angles[0], SimTK::XAxis, angles[1],
                            SimTK::YAxis, angles[2], SimTK::ZAxis);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out[3 * i + j] = r[i][j];
}

// ---- building ---------------------------------------------------------------------------------

std::unique_ptr<SimbodySystem> new_system(rust::Slice<const double> gravity,
                                          const FunctionTable& table) {
    auto sys = std::make_unique<SimbodySystem>(std::make_unique<SimbodySystem::Impl>(table));
    // Direction and magnitude exactly as OpenSim's Model::createMultibodySystem computes them
    // (a direction is needed even for zero gravity).
    const Vec3 g = vec3(gravity, "gravity");
    const Real magnitude = g.norm();
    const SimTK::UnitVec3 direction =
        magnitude == 0 ? SimTK::UnitVec3(0, -1, 0) : SimTK::UnitVec3(g / magnitude);
    SimTK::Force::Gravity(sys->impl->forces, sys->impl->matter, direction, magnitude);
    // The one force Rust computes (inactive, i.e. zero, unless a callback is active).
    SimTK::Force::Custom(sys->impl->forces, new RustForce(sys->impl.get()));
    return sys;
}

std::size_t system_add_body(SimbodySystem& sys, std::size_t parent, MobilizerKind kind,
                            bool reversed, double mass, rust::Slice<const double> com,
                            rust::Slice<const double> inertia_origin,
                            rust::Slice<const double> x_pf, rust::Slice<const double> x_bm,
                            std::int32_t nmobilities, rust::Slice<const double> axes,
                            rust::Slice<const std::size_t> functions,
                            rust::Slice<const std::uint32_t> coord_counts,
                            rust::Slice<const std::int32_t> coord_indices) {
    need(!sys.impl->finalized, "cannot add a body to a finalized system");
    need_len(inertia_origin.size(), 6, "inertia");
    const auto& in = inertia_origin;
    SimTK::Body::Rigid body(SimTK::MassProperties(
        mass, vec3(com, "mass center"), SimTK::Inertia(in[0], in[1], in[2], in[3], in[4], in[5])));
    MobilizedBody& p = sys.impl->matter.updMobilizedBody(mobod_index(sys, parent));
    const Transform X_PF = transform(x_pf, "X_PF");
    const Transform X_BM = transform(x_bm, "X_BM");
    const MobilizedBody::Direction dir = reversed ? MobilizedBody::Reverse : MobilizedBody::Forward;
    switch (kind) {
        case MobilizerKind::Weld:
            return MobilizedBody::Weld(p, X_PF, body, X_BM).getMobilizedBodyIndex();
        case MobilizerKind::Pin:
            return MobilizedBody::Pin(p, X_PF, body, X_BM, dir).getMobilizedBodyIndex();
        case MobilizerKind::Slider:
            return MobilizedBody::Slider(p, X_PF, body, X_BM, dir).getMobilizedBodyIndex();
        case MobilizerKind::Universal:
            return MobilizedBody::Universal(p, X_PF, body, X_BM, dir).getMobilizedBodyIndex();
        case MobilizerKind::Ball:
            return MobilizedBody::Ball(p, X_PF, body, X_BM, dir).getMobilizedBodyIndex();
        case MobilizerKind::Free:
            return MobilizedBody::Free(p, X_PF, body, X_BM, dir).getMobilizedBodyIndex();
        case MobilizerKind::FunctionBased: break;
        // A shared enum can carry any value of its underlying type.
        default: need(false, "unknown mobilizer kind");
    }
    // FunctionBased: six axis functions, each reading a subset of the mobilities.
    need_len(axes.size(), 18, "FunctionBased axes");
    need_len(functions.size(), 6, "FunctionBased functions");
    need_len(coord_counts.size(), 6, "FunctionBased coordinate counts");
    std::vector<const SimTK::Function*> fs;
    std::vector<std::vector<int>> coords(6);
    std::vector<Vec3> ax;
    std::size_t k = 0;
    for (int i = 0; i < 6; ++i) {
        for (std::uint32_t j = 0; j < coord_counts[i]; ++j) {
            need(k < coord_indices.size(), "FunctionBased coordinate indices too short");
            need(coord_indices[k] >= 0 && coord_indices[k] < nmobilities,
                 "FunctionBased coordinate index out of range");
            coords[i].push_back(coord_indices[k++]);
        }
        ax.emplace_back(axes[3 * i], axes[3 * i + 1], axes[3 * i + 2]);
    }
    need(k == coord_indices.size(), "FunctionBased coordinate indices too long");
    for (int i = 0; i < 6; ++i)
        fs.push_back(new RustFunction(sys.impl->table, functions[i], static_cast<int>(coords[i].size())));
    // FunctionBased adopts (and later deletes) the Function objects.
    return MobilizedBody::FunctionBased(p, X_PF, body, X_BM, nmobilities, fs, coords, ax, dir)
        .getMobilizedBodyIndex();
}

static std::size_t add_constraint(SimbodySystem& sys, SimTK::Constraint& c, bool enabled) {
    if (!enabled) c.setDisabledByDefault(true);
    sys.impl->constraints.push_back(c.getConstraintIndex());
    return sys.impl->constraints.size() - 1;
}

std::size_t system_add_coupler(SimbodySystem& sys, rust::Slice<const std::size_t> bodies,
                               rust::Slice<const std::int32_t> qs, std::size_t function,
                               bool enabled) {
    need(!sys.impl->finalized, "cannot add a constraint to a finalized system");
    need_len(qs.size(), bodies.size(), "coupler coordinate list");
    SimTK::Array_<MobilizedBodyIndex> b;
    SimTK::Array_<MobilizerQIndex> q;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        b.push_back(mobod_index(sys, bodies[i]));
        q.push_back(MobilizerQIndex(qs[i]));
    }
    // The coupler adopts the function.
    SimTK::Constraint::CoordinateCoupler c(
        sys.impl->matter, new RustFunction(sys.impl->table, function, static_cast<int>(bodies.size())), b, q);
    return add_constraint(sys, c, enabled);
}

std::size_t system_add_weld(SimbodySystem& sys, std::size_t body1,
                            rust::Slice<const double> x_b1f1, std::size_t body2,
                            rust::Slice<const double> x_b2f2, bool enabled) {
    need(!sys.impl->finalized, "cannot add a constraint to a finalized system");
    SimTK::Constraint::Weld c(sys.impl->matter.updMobilizedBody(mobod_index(sys, body1)),
                              transform(x_b1f1, "weld frame 1"),
                              sys.impl->matter.updMobilizedBody(mobod_index(sys, body2)),
                              transform(x_b2f2, "weld frame 2"));
    return add_constraint(sys, c, enabled);
}

std::size_t system_add_ball(SimbodySystem& sys, std::size_t body1, rust::Slice<const double> p1,
                            std::size_t body2, rust::Slice<const double> p2, bool enabled) {
    need(!sys.impl->finalized, "cannot add a constraint to a finalized system");
    SimTK::Constraint::Ball c(sys.impl->matter.updMobilizedBody(mobod_index(sys, body1)),
                              vec3(p1, "ball point 1"),
                              sys.impl->matter.updMobilizedBody(mobod_index(sys, body2)),
                              vec3(p2, "ball point 2"));
    return add_constraint(sys, c, enabled);
}

std::size_t system_add_constant_speed(SimbodySystem& sys, std::size_t body, std::int32_t u,
                                      bool enabled) {
    need(!sys.impl->finalized, "cannot add a constraint to a finalized system");
    SimTK::Constraint::ConstantSpeed c(sys.impl->matter.updMobilizedBody(mobod_index(sys, body)),
                                       SimTK::MobilizerUIndex(u), 0.0);
    return add_constraint(sys, c, enabled);
}

std::size_t system_add_prescribed(SimbodySystem& sys, std::size_t body, std::int32_t q,
                                  std::size_t function, bool enabled) {
    need(!sys.impl->finalized, "cannot add a constraint to a finalized system");
    // PrescribedMotion adopts the function (of one argument, time).
    SimTK::Constraint::PrescribedMotion c(sys.impl->matter, new RustFunction(sys.impl->table, function, 1),
                                          mobod_index(sys, body), MobilizerQIndex(q));
    return add_constraint(sys, c, enabled);
}

// ---- contact ----------------------------------------------------------------------------------

std::size_t system_add_contact_force(SimbodySystem& sys, ContactForceKind kind,
                                     double transition_velocity) {
    SimbodySystem::Impl& S = *sys.impl;
    need(!S.finalized, "cannot add a contact force to a finalized system");
    need(std::isfinite(transition_velocity) && transition_velocity > 0,
         "the transition velocity must be finite and positive");
    if (!S.contacts) S.contacts = std::make_unique<SimTK::GeneralContactSubsystem>(S.system);
    const SimTK::ContactSetIndex set = S.contacts->createContactSet();
    SimTK::ForceIndex index;
    switch (kind) {
        case ContactForceKind::HuntCrossley: {
            SimTK::HuntCrossleyForce f(S.forces, *S.contacts, set);
            f.setTransitionVelocity(transition_velocity);
            index = f.getForceIndex();
            break;
        }
        case ContactForceKind::ElasticFoundation: {
            SimTK::ElasticFoundationForce f(S.forces, *S.contacts, set);
            f.setTransitionVelocity(transition_velocity);
            index = f.getForceIndex();
            break;
        }
        default: need(false, "unknown contact force kind");
    }
    S.contact_forces.push_back({kind, set, index});
    return S.contact_forces.size() - 1;
}

std::size_t contact_force_add_surface(SimbodySystem& sys, std::size_t force, std::size_t body,
                                      ContactShapeKind shape, rust::Slice<const double> x_bs,
                                      rust::Slice<const double> dims,
                                      rust::Slice<const double> vertices,
                                      rust::Slice<const std::int32_t> faces, bool has_parameters,
                                      rust::Slice<const double> parameters) {
    SimbodySystem::Impl& S = *sys.impl;
    need(!S.finalized, "cannot add a contact surface to a finalized system");
    need(force < S.contact_forces.size(), "contact force index out of range");
    const SimbodySystem::Impl::ContactForce& cf = S.contact_forces[force];
    const Transform X_BS = transform(x_bs, "X_BS");
    const MobilizedBody& mobod = S.matter.getMobilizedBody(mobod_index(sys, body));
    // addBody copies the geometry handle into the contact set.
    std::unique_ptr<SimTK::ContactGeometry> geom;
    switch (shape) {
        case ContactShapeKind::HalfSpace:
            geom = std::make_unique<SimTK::ContactGeometry::HalfSpace>();
            break;
        case ContactShapeKind::Sphere:
            need_len(dims.size(), 1, "sphere dimensions");
            geom = std::make_unique<SimTK::ContactGeometry::Sphere>(dims[0]);
            break;
        case ContactShapeKind::Ellipsoid:
            geom = std::make_unique<SimTK::ContactGeometry::Ellipsoid>(vec3(dims, "ellipsoid radii"));
            break;
        case ContactShapeKind::TriangleMesh: {
            need(vertices.size() % 3 == 0, "mesh vertices are not triples");
            need(faces.size() % 3 == 0, "mesh faces are not triangles");
            SimTK::Array_<Vec3> v;
            v.reserve(static_cast<unsigned>(vertices.size() / 3));
            for (std::size_t k = 0; k < vertices.size(); k += 3)
                v.push_back(Vec3(vertices[k], vertices[k + 1], vertices[k + 2]));
            SimTK::Array_<int> f;
            f.reserve(static_cast<unsigned>(faces.size()));
            for (std::size_t k = 0; k < faces.size(); ++k) {
                need(faces[k] >= 0 && static_cast<std::size_t>(faces[k]) < v.size(),
                     "mesh face vertex index out of range");
                f.push_back(faces[k]);
            }
            // Simbody checks the mesh here (closed manifold, ...) and throws its message.
            geom = std::make_unique<SimTK::ContactGeometry::TriangleMesh>(v, f);
            break;
        }
        default: need(false, "unknown contact shape kind");
    }
    S.contacts->addBody(cf.set, mobod, *geom, X_BS);
    const SimTK::ContactSurfaceIndex surface(S.contacts->getNumBodies(cf.set) - 1);
    if (has_parameters) {
        need_len(parameters.size(), 5, "contact parameters");
        const auto& p = parameters;
        SimTK::Force& f = S.forces.updForce(cf.force);
        if (cf.kind == ContactForceKind::HuntCrossley)
            SimTK::HuntCrossleyForce::updDowncast(f).setBodyParameters(surface, p[0], p[1], p[2],
                                                                        p[3], p[4]);
        else
            SimTK::ElasticFoundationForce::updDowncast(f).setBodyParameters(surface, p[0], p[1],
                                                                             p[2], p[3], p[4]);
    }
    return static_cast<std::size_t>(static_cast<int>(surface));
}

std::size_t system_num_contact_forces(const SimbodySystem& sys) {
    return sys.impl->contact_forces.size();
}

void contact_body_forces(const SimbodySystem& sys, SimbodyState& st, rust::Slice<double> out) {
    const SimbodySystem::Impl& S = finalized(sys);
    const int nb = S.matter.getNumBodies();
    need_len(out.size(), 6 * static_cast<std::size_t>(nb) * S.contact_forces.size(),
             "contact body force buffer");
    SimTK::State& s = st.impl->state;
    // GeneralContactSubsystem hands out its contacts from Stage::Dynamics on. Realizing here
    // runs the custom force with no active callback, so the Rust force adds nothing; a state
    // realized with a callback already is left as it is.
    if (s.getSystemStage() < SimTK::Stage::Dynamics) S.system.realize(s, SimTK::Stage::Dynamics);
    SimbodyState::Impl& I = *st.impl;
    std::size_t k = 0;
    for (const auto& cf : S.contact_forces) {
        S.forces.getForce(cf.force).calcForceContribution(s, I.contact_bodies,
                                                          I.contact_particles,
                                                          I.contact_mobilities);
        for (int b = 0; b < nb; ++b) {
            const SimTK::SpatialVec& F = I.contact_bodies[b];
            for (int i = 0; i < 3; ++i) out[k + i] = F[0][i];
            for (int i = 0; i < 3; ++i) out[k + 3 + i] = F[1][i];
            k += 6;
        }
    }
}

void system_finalize(SimbodySystem& sys) {
    need(!sys.impl->finalized, "the system is already finalized");
    sys.impl->system.realizeTopology();
    SimTK::State s = sys.impl->system.getDefaultState();
    // As OpenSim's Model::initializeState: Ball and Free use body-fixed XYZ Euler angles.
    sys.impl->matter.setUseEulerAngles(s, true);
    sys.impl->system.realizeModel(s);
    sys.impl->default_state = s;
    sys.impl->finalized = true;
}

// ---- queries ----------------------------------------------------------------------------------

std::size_t system_num_bodies(const SimbodySystem& sys) { return sys.impl->matter.getNumBodies(); }
std::size_t system_num_constraints(const SimbodySystem& sys) { return sys.impl->constraints.size(); }
std::size_t system_nq(const SimbodySystem& sys) { return finalized(sys).default_state.getNQ(); }
std::size_t system_nu(const SimbodySystem& sys) { return finalized(sys).default_state.getNU(); }

void system_q_u_ranges(const SimbodySystem& sys, rust::Slice<std::size_t> out) {
    const int nb = finalized(sys).matter.getNumBodies();
    need_len(out.size(), 4 * static_cast<std::size_t>(nb), "q/u range buffer");
    const SimTK::State& s = sys.impl->default_state;
    for (int b = 0; b < nb; ++b) {
        const MobilizedBody& m = sys.impl->matter.getMobilizedBody(MobilizedBodyIndex(b));
        out[4 * b + 0] = m.getFirstQIndex(s);
        out[4 * b + 1] = m.getNumQ(s);
        out[4 * b + 2] = m.getFirstUIndex(s);
        out[4 * b + 3] = m.getNumU(s);
    }
}

// ---- states -----------------------------------------------------------------------------------

std::unique_ptr<SimbodyState> new_state(const SimbodySystem& sys) {
    return std::make_unique<SimbodyState>(
        std::make_unique<SimbodyState::Impl>(finalized(sys).default_state));
}
std::unique_ptr<SimbodyState> clone_state(const SimbodyState& st) {
    return std::make_unique<SimbodyState>(std::make_unique<SimbodyState::Impl>(st.impl->state));
}

void state_get_q(const SimbodyState& st, rust::Slice<double> out) {
    const SimTK::Vector& q = st.impl->state.getQ();
    need_len(out.size(), q.size(), "q buffer");
    for (int i = 0; i < q.size(); ++i) out[i] = q[i];
}
void state_set_q(SimbodyState& st, rust::Slice<const double> q) {
    need_len(q.size(), st.impl->state.getNQ(), "q");
    SimTK::Vector& d = st.impl->state.updQ();
    for (int i = 0; i < d.size(); ++i) d[i] = q[i];
}
void state_get_u(const SimbodyState& st, rust::Slice<double> out) {
    const SimTK::Vector& u = st.impl->state.getU();
    need_len(out.size(), u.size(), "u buffer");
    for (int i = 0; i < u.size(); ++i) out[i] = u[i];
}
void state_set_u(SimbodyState& st, rust::Slice<const double> u) {
    need_len(u.size(), st.impl->state.getNU(), "u");
    SimTK::Vector& d = st.impl->state.updU();
    for (int i = 0; i < d.size(); ++i) d[i] = u[i];
}
double state_get_time(const SimbodyState& st) { return st.impl->state.getTime(); }
void state_set_time(SimbodyState& st, double t) { st.impl->state.setTime(t); }
std::size_t state_nq_err(const SimbodyState& st) { return st.impl->state.getNQErr(); }
void state_get_q_err(const SimbodyState& st, rust::Slice<double> out) {
    const SimTK::Vector& e = st.impl->state.getQErr();
    need_len(out.size(), e.size(), "qerr buffer");
    for (int i = 0; i < e.size(); ++i) out[i] = e[i];
}

void realize(const SimbodySystem& sys, SimbodyState& st, Stage stage) {
    finalized(sys).system.realize(st.impl->state, simtk_stage(stage));
}

void set_constraint_enabled(const SimbodySystem& sys, SimbodyState& st, std::size_t constraint,
                            bool enabled) {
    const SimTK::Constraint& c =
        finalized(sys).matter.getConstraint(constraint_index(sys, constraint));
    if (enabled)
        c.enable(st.impl->state);
    else
        c.disable(st.impl->state);
}
bool is_constraint_enabled(const SimbodySystem& sys, const SimbodyState& st,
                           std::size_t constraint) {
    return !finalized(sys).matter.getConstraint(constraint_index(sys, constraint))
                .isDisabled(st.impl->state);
}

void body_transforms(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out) {
    const int nb = finalized(sys).matter.getNumBodies();
    need_len(out.size(), 12 * static_cast<std::size_t>(nb - 1), "transform buffer");
    at_stage(st.impl->state, SimTK::Stage::Position, "body_transforms");
    for (int b = 1; b < nb; ++b)
        put_transform(sys.impl->matter.getMobilizedBody(MobilizedBodyIndex(b)).getBodyTransform(st.impl->state),
                      &out[12 * (b - 1)]);
}

void body_velocities(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out) {
    const int nb = finalized(sys).matter.getNumBodies();
    need_len(out.size(), 6 * static_cast<std::size_t>(nb - 1), "velocity buffer");
    at_stage(st.impl->state, SimTK::Stage::Velocity, "body_velocities");
    for (int b = 1; b < nb; ++b) {
        const SimTK::SpatialVec& v =
            sys.impl->matter.getMobilizedBody(MobilizedBodyIndex(b)).getBodyVelocity(st.impl->state);
        for (int i = 0; i < 3; ++i) {
            out[6 * (b - 1) + i] = v[0][i];
            out[6 * (b - 1) + 3 + i] = v[1][i];
        }
    }
}

void project_q(const SimbodySystem& sys, SimbodyState& st, double accuracy) {
    finalized(sys).system.projectQ(st.impl->state, accuracy);
}
void project_u(const SimbodySystem& sys, SimbodyState& st, double accuracy) {
    finalized(sys).system.projectU(st.impl->state, accuracy);
}

double assemble(const SimbodySystem& sys, SimbodyState& st, double accuracy,
                rust::Slice<const std::size_t> goal_bodies, rust::Slice<const std::int32_t> goal_qs,
                rust::Slice<const double> goal_values, rust::Slice<const double> goal_weights,
                rust::Slice<const std::size_t> lock_bodies, rust::Slice<const std::int32_t> lock_qs,
                rust::Slice<const std::size_t> restrict_bodies,
                rust::Slice<const std::int32_t> restrict_qs, rust::Slice<const double> restrict_lo,
                rust::Slice<const double> restrict_hi,
                rust::Slice<const std::size_t> disabled_constraints) {
    finalized(sys);
    need_len(goal_qs.size(), goal_bodies.size(), "goal q list");
    need_len(goal_values.size(), goal_bodies.size(), "goal values");
    need_len(goal_weights.size(), goal_bodies.size(), "goal weights");
    need_len(lock_qs.size(), lock_bodies.size(), "lock q list");
    need_len(restrict_qs.size(), restrict_bodies.size(), "restrict q list");
    need_len(restrict_lo.size(), restrict_bodies.size(), "restrict lower bounds");
    need_len(restrict_hi.size(), restrict_bodies.size(), "restrict upper bounds");
    // Working copy: constraints disabled here stay enabled in the caller's state.
    SimTK::State s = st.impl->state;
    for (std::size_t c : disabled_constraints)
        sys.impl->matter.getConstraint(constraint_index(sys, c)).disable(s);
    sys.impl->system.realize(s, SimTK::Stage::Position);

    SimTK::Assembler a(sys.impl->system);
    a.setAccuracy(accuracy);
    a.setSystemConstraintsWeight(SimTK::Infinity);
    for (std::size_t i = 0; i < restrict_bodies.size(); ++i)
        a.restrictQ(mobod_index(sys, restrict_bodies[i]), MobilizerQIndex(restrict_qs[i]),
                    restrict_lo[i], restrict_hi[i]);
    for (std::size_t i = 0; i < lock_bodies.size(); ++i)
        a.lockQ(mobod_index(sys, lock_bodies[i]), MobilizerQIndex(lock_qs[i]));
    for (std::size_t i = 0; i < goal_bodies.size(); ++i)
        a.adoptAssemblyGoal(new SimTK::QValue(mobod_index(sys, goal_bodies[i]),
                                              MobilizerQIndex(goal_qs[i]), goal_values[i]),
                            goal_weights[i]);
    a.initialize(s);
    const double goal = a.assemble();
    a.updateFromInternalState(s);
    st.impl->state.updQ() = s.getQ();
    st.impl->state.updU() = s.getU();
    return goal;
}

void jacobian_transpose(const SimbodySystem& sys, const SimbodyState& st,
                        rust::Slice<const double> body_forces, rust::Slice<double> out) {
    const int nb = finalized(sys).matter.getNumBodies();
    need_len(body_forces.size(), 6 * static_cast<std::size_t>(nb - 1), "body force array");
    need_len(out.size(), st.impl->state.getNU(), "generalized force buffer");
    at_stage(st.impl->state, SimTK::Stage::Position, "jacobian_transpose");
    SimTK::Vector_<SimTK::SpatialVec>& F = st.impl->scratch_forces;
    F.resize(nb);
    F[0] = SimTK::SpatialVec(Vec3(0), Vec3(0));
    for (int b = 1; b < nb; ++b) {
        const double* f = &body_forces[6 * (b - 1)];
        F[b] = SimTK::SpatialVec(Vec3(f[0], f[1], f[2]), Vec3(f[3], f[4], f[5]));
    }
    SimTK::Vector& g = st.impl->scratch_gen;
    sys.impl->matter.multiplyBySystemJacobianTranspose(st.impl->state, F, g);
    for (int i = 0; i < g.size(); ++i) out[i] = g[i];
}

void mass_matrix(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out) {
    const SimbodySystem::Impl& S = finalized(sys);
    const int nu = st.impl->state.getNU();
    need_len(out.size(), static_cast<std::size_t>(nu) * nu, "mass matrix buffer");
    at_stage(st.impl->state, SimTK::Stage::Position, "mass_matrix");
    SimTK::Matrix M;
    S.matter.calcM(st.impl->state, M);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nu; ++j) out[static_cast<std::size_t>(i) * nu + j] = M(i, j);
}

void residual_forces(const SimbodySystem& sys, const SimbodyState& st,
                     rust::Slice<const double> udot, rust::Slice<double> out) {
    const SimbodySystem::Impl& S = finalized(sys);
    const SimTK::State& state = st.impl->state;
    const int nu = state.getNU();
    need_len(udot.size(), static_cast<std::size_t>(nu), "udot");
    need_len(out.size(), static_cast<std::size_t>(nu), "residual buffer");
    at_stage(state, SimTK::Stage::Dynamics, "residual_forces");
    SimTK::Vector a(nu);
    for (int i = 0; i < nu; ++i) a[i] = udot[i];
    SimTK::Vector tau;
    S.matter.calcResidualForceIgnoringConstraints(
        state, S.system.getMobilityForces(state, SimTK::Stage::Dynamics),
        S.system.getRigidBodyForces(state, SimTK::Stage::Dynamics), a, tau);
    for (int i = 0; i < nu; ++i) out[i] = tau[i];
}

void state_get_udot(const SimbodyState& st, rust::Slice<double> out) {
    at_stage(st.impl->state, SimTK::Stage::Acceleration, "udot");
    const SimTK::Vector& a = st.impl->state.getUDot();
    need_len(out.size(), a.size(), "udot buffer");
    for (int i = 0; i < a.size(); ++i) out[i] = a[i];
}

void constraint_layout(const SimbodySystem& sys, const SimbodyState& st, std::size_t c,
                       rust::Slice<std::size_t> out) {
    const SimTK::Constraint& k = finalized(sys).matter.getConstraint(constraint_index(sys, c));
    need_len(out.size(), 3, "layout buffer");
    at_stage(st.impl->state, SimTK::Stage::Model, "constraint_layout");
    out[0] = k.getNumConstrainedBodies();
    out[1] = k.getNumConstrainedU(st.impl->state);
    out[2] = k.getNumConstrainedBodies() > 0
                 ? static_cast<std::size_t>(k.getAncestorMobilizedBody().getMobilizedBodyIndex())
                 : 0;
}

void constraint_forces(const SimbodySystem& sys, const SimbodyState& st, std::size_t c,
                       rust::Slice<std::size_t> bodies, rust::Slice<double> body_forces,
                       rust::Slice<double> mobility_forces) {
    const SimTK::Constraint& k = finalized(sys).matter.getConstraint(constraint_index(sys, c));
    const SimTK::State& s = st.impl->state;
    const int nb = k.getNumConstrainedBodies();
    const int nu = k.getNumConstrainedU(s);
    need_len(bodies.size(), nb, "constrained body buffer");
    need_len(body_forces.size(), 6 * static_cast<std::size_t>(nb), "constraint body forces");
    need_len(mobility_forces.size(), nu, "constraint mobility forces");
    for (int b = 0; b < nb; ++b)
        bodies[b] = k.getMobilizedBodyFromConstrainedBody(SimTK::ConstrainedBodyIndex(b))
                        .getMobilizedBodyIndex();
    for (double& x : body_forces) x = 0;
    for (double& x : mobility_forces) x = 0;
    if (k.isDisabled(s)) return;
    at_stage(s, SimTK::Stage::Acceleration, "constraint_forces");
    SimTK::Vector_<SimTK::SpatialVec> F;
    SimTK::Vector m;
    k.calcConstraintForcesFromMultipliers(s, k.getMultipliersAsVector(s), F, m);
    need_len(F.size(), nb, "Simbody constraint body forces");
    need_len(m.size(), nu, "Simbody constraint mobility forces");
    for (int b = 0; b < nb; ++b)
        for (int i = 0; i < 3; ++i) {
            body_forces[6 * b + i] = F[b][0][i];
            body_forces[6 * b + 3 + i] = F[b][1][i];
        }
    for (int i = 0; i < nu; ++i) mobility_forces[i] = m[i];
}

void mobilizer_reaction_forces(const SimbodySystem& sys, const SimbodyState& st,
                               rust::Slice<double> out) {
    const SimTK::SimbodyMatterSubsystem& matter = finalized(sys).matter;
    const SimTK::State& s = st.impl->state;
    const int nb = matter.getNumBodies();  // ground included
    need_len(out.size(), 6 * static_cast<std::size_t>(nb - 1), "reaction force buffer");
    at_stage(s, SimTK::Stage::Acceleration, "mobilizer_reaction_forces");
    SimTK::Vector_<SimTK::SpatialVec> F;
    matter.calcMobilizerReactionForces(s, F);
    need_len(F.size(), nb, "Simbody reaction forces");
    for (int b = 1; b < nb; ++b)
        for (int i = 0; i < 3; ++i) {
            out[6 * (b - 1) + i] = F[b][0][i];
            out[6 * (b - 1) + 3 + i] = F[b][1][i];
        }
}

// ---- forward dynamics -----------------------------------------------------------------------

void system_set_num_auxiliary(SimbodySystem& sys, std::size_t nz) {
    need(!sys.impl->finalized, "auxiliary states must be declared before finalizing");
    sys.impl->num_z = nz;
}

std::size_t system_num_auxiliary(const SimbodySystem& sys) { return sys.impl->num_z; }

// The Rust force's block of the state's Z (indices are the force subsystem's, offset into the
// global Z by the subsystem's start).
static int z_global_start(const SimbodySystem::Impl& S, const SimTK::State& s) {
    return static_cast<int>(s.getZStart(S.forces.getMySubsystemIndex())) + S.z_start;
}

void state_get_z(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out) {
    const SimbodySystem::Impl& S = finalized(sys);
    need_len(out.size(), S.num_z, "z buffer");
    const SimTK::State& s = st.impl->state;
    const int z0 = z_global_start(S, s);
    for (std::size_t i = 0; i < S.num_z; ++i) out[i] = s.getZ()[z0 + static_cast<int>(i)];
}

void state_set_z(const SimbodySystem& sys, SimbodyState& st, rust::Slice<const double> z) {
    const SimbodySystem::Impl& S = finalized(sys);
    need_len(z.size(), S.num_z, "z");
    SimTK::State& s = st.impl->state;
    const int z0 = z_global_start(S, s);
    SimTK::Vector& d = s.updZ();
    for (std::size_t i = 0; i < S.num_z; ++i) d[z0 + static_cast<int>(i)] = z[i];
}

void state_get_zdot(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out) {
    const SimbodySystem::Impl& S = finalized(sys);
    need_len(out.size(), S.num_z, "zdot buffer");
    const SimTK::State& s = at_stage(st.impl->state, SimTK::Stage::Acceleration, "zdot");
    const int z0 = z_global_start(S, s);
    for (std::size_t i = 0; i < S.num_z; ++i) out[i] = s.getZDot()[z0 + static_cast<int>(i)];
}

void realize_with_force(const SimbodySystem& sys, SimbodyState& st, Stage stage,
                        ForceCallback& cb) {
    const SimTK::Stage level = simtk_stage(stage);
    const SimbodySystem::Impl& S = finalized(sys);
    ActiveForce guard(S, cb);
    st.impl->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    S.system.realize(st.impl->state, level);
}

void state_get_qdot(const SimbodyState& st, rust::Slice<double> out) {
    at_stage(st.impl->state, SimTK::Stage::Velocity, "qdot");
    const SimTK::Vector& a = st.impl->state.getQDot();
    need_len(out.size(), a.size(), "qdot buffer");
    for (int i = 0; i < a.size(); ++i) out[i] = a[i];
}

void system_energy(const SimbodySystem& sys, const SimbodyState& st, rust::Slice<double> out) {
    const SimbodySystem::Impl& S = finalized(sys);
    need_len(out.size(), 2, "energy buffer");
    at_stage(st.impl->state, SimTK::Stage::Dynamics, "energy");
    out[0] = S.system.calcKineticEnergy(st.impl->state);
    out[1] = S.system.calcPotentialEnergy(st.impl->state);
}

std::unique_ptr<SimbodyIntegrator> new_integrator(const SimbodySystem& sys,
                                                  IntegratorMethod method, double accuracy,
                                                  double constraint_tolerance, double min_step,
                                                  double max_step,
                                                  std::int32_t internal_step_limit,
                                                  double final_time, bool every_internal_step) {
    const SimbodySystem::Impl& S = finalized(sys);
    auto out = std::make_unique<SimbodyIntegrator>(std::make_unique<SimbodyIntegrator::Impl>(S));
    SimbodyIntegrator::Impl& I = *out->impl;
    using M = IntegratorMethod;
    switch (method) {
        case M::RungeKuttaMerson:
            I.integ.reset(new SimTK::RungeKuttaMersonIntegrator(S.system));
            break;
        case M::RungeKuttaFeldberg:
            I.integ.reset(new SimTK::RungeKuttaFeldbergIntegrator(S.system));
            break;
        case M::SemiExplicitEuler2:
            I.integ.reset(new SimTK::SemiExplicitEuler2Integrator(S.system));
            break;
        case M::RungeKutta3: I.integ.reset(new SimTK::RungeKutta3Integrator(S.system)); break;
        case M::RungeKutta2: I.integ.reset(new SimTK::RungeKutta2Integrator(S.system)); break;
        case M::ExplicitEuler: I.integ.reset(new SimTK::ExplicitEulerIntegrator(S.system)); break;
        case M::Verlet: I.integ.reset(new SimTK::VerletIntegrator(S.system)); break;
        // OpenSim 4.6's Manager: `new CPodesIntegrator(sys)`, i.e. BDF with Newton iterations
        // (Simbody picks Newton for BDF), default order limit and CPodes' own settings.
        case M::CPodes: I.integ.reset(new SimTK::CPodesIntegrator(S.system)); break;
        // A shared enum can carry any value of its underlying type.
        default: need(false, "unknown integrator method");
    }
    // Order as OpenSim's Manager: accuracy first (it does not touch the constraint tolerance,
    // whose default is accuracy/10 until set explicitly).
    if (!std::isnan(accuracy)) I.integ->setAccuracy(accuracy);
    if (!std::isnan(constraint_tolerance)) I.integ->setConstraintTolerance(constraint_tolerance);
    if (!std::isnan(min_step)) I.integ->setMinimumStepSize(min_step);
    if (!std::isnan(max_step)) I.integ->setMaximumStepSize(max_step);
    if (internal_step_limit > 0) I.integ->setInternalStepLimit(internal_step_limit);
    if (!std::isnan(final_time)) I.integ->setFinalTime(final_time);
    I.integ->setReturnEveryInternalStep(every_internal_step);
    I.every_internal_step = every_internal_step;
    return out;
}

void integrator_initialize(const SimbodySystem& sys, SimbodyIntegrator& integ,
                           const SimbodyState& st, ForceCallback& cb) {
    const SimbodySystem::Impl& S = finalized(sys);
    need(integ.impl->sys == &S, "the integrator belongs to another system");
    ActiveForce guard(S, cb);
    SimbodyIntegrator::Impl& I = *integ.impl;
    I.stepper.reset(new SimTK::TimeStepper(S.system, *I.integ));
    I.stepper->setReportAllSignificantStates(I.every_internal_step);
    SimTK::State s = st.impl->state;
    s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
    I.stepper->initialize(s);
}

std::int32_t integrator_step_to(const SimbodySystem& sys, SimbodyIntegrator& integ,
                                double report_time, ForceCallback& cb) {
    const SimbodySystem::Impl& S = finalized(sys);
    need(integ.impl->sys == &S, "the integrator belongs to another system");
    need(integ.impl->stepper != nullptr, "the integrator is not initialized");
    ActiveForce guard(S, cb);
    return static_cast<std::int32_t>(integ.impl->stepper->stepTo(report_time));
}

void integrator_get_state(const SimbodyIntegrator& integ, SimbodyState& st) {
    need(integ.impl->stepper != nullptr, "the integrator is not initialized");
    st.impl->state = integ.impl->integ->getState();
}

double integrator_time(const SimbodyIntegrator& integ) {
    return integ.impl->stepper ? integ.impl->integ->getTime() : SimTK::NaN;
}

void integrator_counts(const SimbodyIntegrator& integ, rust::Slice<std::int64_t> out) {
    need_len(out.size(), 6, "integrator count buffer");
    const SimTK::Integrator& i = *integ.impl->integ;
    out[0] = i.getNumStepsTaken();
    out[1] = i.getNumStepsAttempted();
    out[2] = i.getNumRealizations();
    out[3] = i.getNumProjections();
    out[4] = i.getNumErrorTestFailures();
    out[5] = i.getNumConvergenceTestFailures();
}

void integrator_step_sizes(const SimbodyIntegrator& integ, rust::Slice<double> out) {
    need_len(out.size(), 3, "integrator step size buffer");
    need(integ.impl->stepper != nullptr, "the integrator is not initialized");
    const SimTK::Integrator& i = *integ.impl->integ;
    out[0] = i.getPreviousStepSizeTaken();
    out[1] = i.getActualInitialStepSizeTaken();
    out[2] = i.getPredictedNextStepSize();
}

std::int32_t integrator_termination(const SimbodyIntegrator& integ) {
    const SimTK::Integrator& i = *integ.impl->integ;
    if (!integ.impl->stepper || !i.isSimulationOver()) return -1;
    return static_cast<std::int32_t>(i.getTerminationReason());
}

rust::String integrator_method_name(const SimbodyIntegrator& integ) {
    return rust::String(integ.impl->integ->getMethodName());
}

}  // namespace handsim
