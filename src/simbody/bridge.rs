//! The cxx bridge to the C++ shim in `cpp/`. Kept in its own file so ordinary Rust edits do not
//! rebuild C++. Flat layouts are documented in `cpp/shim.h`. Every function that can reach
//! Simbody code that may throw returns `Result`, so a C++ exception becomes an `Err` carrying its
//! `what()` text instead of aborting the process.

#[cxx::bridge(namespace = "handsim")]
pub(crate) mod ffi {
    // ---- codes shared with C++ -----------------------------------------------------------------
    //
    // cxx shared enums: this is their one definition; `cpp/shim.cpp` reads them from the
    // generated header `handsim/src/simbody/bridge.rs.h` (`cpp/shim.h` only declares them). In
    // Rust they are open integer newtypes, so the public API keeps its own closed enums
    // (`Mobilizer`, `IntegratorMethod`, `Stage`) and converts to these at the boundary.

    /// The mobilizer `system_add_body` creates.
    #[repr(u8)]
    enum MobilizerKind {
        /// `MobilizedBody::Weld` (0 mobilities).
        Weld,
        /// `MobilizedBody::Pin` (rotation about the mobilizer frames' common z).
        Pin,
        /// `MobilizedBody::Slider` (translation along x).
        Slider,
        /// `MobilizedBody::Universal` (rotations about x, then the new y).
        Universal,
        /// `MobilizedBody::Ball` (Euler-angle mode).
        Ball,
        /// `MobilizedBody::Free` (Euler-angle mode).
        Free,
        /// `MobilizedBody::FunctionBased` with Rust axis functions.
        FunctionBased,
    }

    /// The integrator class `new_integrator` creates.
    #[repr(i32)]
    enum IntegratorMethod {
        /// `RungeKuttaMersonIntegrator`.
        RungeKuttaMerson,
        /// `RungeKuttaFeldbergIntegrator`.
        RungeKuttaFeldberg,
        /// `SemiExplicitEuler2Integrator`.
        SemiExplicitEuler2,
        /// `RungeKutta3Integrator`.
        RungeKutta3,
        /// `RungeKutta2Integrator`.
        RungeKutta2,
        /// `ExplicitEulerIntegrator`.
        ExplicitEuler,
        /// `VerletIntegrator`.
        Verlet,
        /// `CPodesIntegrator` (BDF, Newton iterations), as OpenSim's `Manager` creates it.
        CPodes,
    }

    /// The `SimTK::Stage` a realize call reaches (the shim maps each to Simbody's level).
    #[repr(i32)]
    enum Stage {
        /// `Stage::Model`.
        Model,
        /// `Stage::Instance`.
        Instance,
        /// `Stage::Time`.
        Time,
        /// `Stage::Position`.
        Position,
        /// `Stage::Velocity`.
        Velocity,
        /// `Stage::Dynamics`.
        Dynamics,
        /// `Stage::Acceleration`.
        Acceleration,
        /// `Stage::Report`.
        Report,
    }

    /// The Simbody contact force element `system_add_contact_force` creates (each with its own
    /// contact set in the system's `GeneralContactSubsystem`, as OpenSim builds them).
    #[repr(u8)]
    enum ContactForceKind {
        /// `SimTK::HuntCrossleyForce` (point contacts).
        HuntCrossley,
        /// `SimTK::ElasticFoundationForce` (triangle-mesh contacts).
        ElasticFoundation,
    }

    /// The `SimTK::ContactGeometry` `contact_force_add_surface` creates.
    #[repr(u8)]
    enum ContactShapeKind {
        /// `ContactGeometry::HalfSpace` (x > 0 of its frame is inside).
        HalfSpace,
        /// `ContactGeometry::Sphere` (dims: radius).
        Sphere,
        /// `ContactGeometry::Ellipsoid` (dims: three semi-axis lengths).
        Ellipsoid,
        /// `ContactGeometry::TriangleMesh` (vertices and faces).
        TriangleMesh,
    }

    extern "Rust" {
        /// Rust-owned callback functions (see `function_table.rs`).
        type FunctionTable;
        /// Value of function `index` at `x`; NaN if it panics.
        fn table_value(t: &FunctionTable, index: usize, x: &[f64]) -> f64;
        /// Partial derivative of function `index` with respect to the arguments listed in
        /// `components` (one entry per order); NaN if it panics.
        fn table_derivative(t: &FunctionTable, index: usize, components: &[i32], x: &[f64]) -> f64;
        /// Highest derivative order function `index` supports.
        fn table_max_derivative_order(t: &FunctionTable, index: usize) -> i32;

        /// A Rust force model borrowed for one realize/integrate call (see `force_callback.rs`).
        type ForceCallback<'a>;
        /// Fills `body_forces` (6 per non-ground body), `mobility_forces` (nu) and `zdot`
        /// (auxiliary-state derivatives), all zeroed by the caller; false when the force model failed or panicked (its message is kept in
        /// `cb`).
        #[allow(clippy::too_many_arguments)]
        fn force_callback(
            cb: &mut ForceCallback,
            t: f64,
            q: &[f64],
            u: &[f64],
            transforms: &[f64],
            velocities: &[f64],
            z: &[f64],
            body_forces: &mut [f64],
            mobility_forces: &mut [f64],
            zdot: &mut [f64],
        ) -> bool;
    }

    unsafe extern "C++" {
        include!("shim.h");

        type SimbodySystem;
        type SimbodyState;
        type SimbodyIntegrator;

        fn simbody_version() -> String;
        fn body_xyz_rotation(angles: &[f64], out: &mut [f64]) -> Result<()>;

        fn new_system(gravity: &[f64], table: &FunctionTable) -> Result<UniquePtr<SimbodySystem>>;
        #[allow(clippy::too_many_arguments)]
        fn system_add_body(
            sys: Pin<&mut SimbodySystem>,
            parent: usize,
            kind: MobilizerKind,
            reversed: bool,
            mass: f64,
            com: &[f64],
            inertia_origin: &[f64],
            x_pf: &[f64],
            x_bm: &[f64],
            nmobilities: i32,
            axes: &[f64],
            functions: &[usize],
            coord_counts: &[u32],
            coord_indices: &[i32],
        ) -> Result<usize>;
        fn system_add_coupler(
            sys: Pin<&mut SimbodySystem>,
            bodies: &[usize],
            qs: &[i32],
            function: usize,
            enabled: bool,
        ) -> Result<usize>;
        fn system_add_weld(
            sys: Pin<&mut SimbodySystem>,
            body1: usize,
            x_b1f1: &[f64],
            body2: usize,
            x_b2f2: &[f64],
            enabled: bool,
        ) -> Result<usize>;
        fn system_add_ball(
            sys: Pin<&mut SimbodySystem>,
            body1: usize,
            p1: &[f64],
            body2: usize,
            p2: &[f64],
            enabled: bool,
        ) -> Result<usize>;
        fn system_add_prescribed(
            sys: Pin<&mut SimbodySystem>,
            body: usize,
            q: i32,
            function: usize,
            enabled: bool,
        ) -> Result<usize>;
        fn system_add_constant_speed(
            sys: Pin<&mut SimbodySystem>,
            body: usize,
            u: i32,
            enabled: bool,
        ) -> Result<usize>;
        fn system_add_contact_force(
            sys: Pin<&mut SimbodySystem>,
            kind: ContactForceKind,
            transition_velocity: f64,
        ) -> Result<usize>;
        #[allow(clippy::too_many_arguments)]
        fn contact_force_add_surface(
            sys: Pin<&mut SimbodySystem>,
            force: usize,
            body: usize,
            shape: ContactShapeKind,
            x_bs: &[f64],
            dims: &[f64],
            vertices: &[f64],
            faces: &[i32],
            has_parameters: bool,
            parameters: &[f64],
        ) -> Result<usize>;
        fn system_num_contact_forces(sys: &SimbodySystem) -> usize;
        fn contact_body_forces(
            sys: &SimbodySystem,
            st: Pin<&mut SimbodyState>,
            out: &mut [f64],
        ) -> Result<()>;
        fn system_finalize(sys: Pin<&mut SimbodySystem>) -> Result<()>;

        fn system_num_bodies(sys: &SimbodySystem) -> usize;
        fn system_num_constraints(sys: &SimbodySystem) -> usize;
        fn system_nq(sys: &SimbodySystem) -> Result<usize>;
        fn system_nu(sys: &SimbodySystem) -> Result<usize>;
        fn system_q_u_ranges(sys: &SimbodySystem, out: &mut [usize]) -> Result<()>;

        fn new_state(sys: &SimbodySystem) -> Result<UniquePtr<SimbodyState>>;
        fn clone_state(st: &SimbodyState) -> UniquePtr<SimbodyState>;
        fn state_get_q(st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn state_set_q(st: Pin<&mut SimbodyState>, q: &[f64]) -> Result<()>;
        fn state_get_u(st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn state_set_u(st: Pin<&mut SimbodyState>, u: &[f64]) -> Result<()>;
        fn state_get_time(st: &SimbodyState) -> f64;
        fn state_set_time(st: Pin<&mut SimbodyState>, t: f64);
        fn state_nq_err(st: &SimbodyState) -> usize;
        fn state_get_q_err(st: &SimbodyState, out: &mut [f64]) -> Result<()>;

        fn realize(sys: &SimbodySystem, st: Pin<&mut SimbodyState>, stage: Stage) -> Result<()>;
        fn set_constraint_enabled(
            sys: &SimbodySystem,
            st: Pin<&mut SimbodyState>,
            constraint: usize,
            enabled: bool,
        ) -> Result<()>;
        fn is_constraint_enabled(
            sys: &SimbodySystem,
            st: &SimbodyState,
            constraint: usize,
        ) -> Result<bool>;
        fn body_transforms(sys: &SimbodySystem, st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn body_velocities(sys: &SimbodySystem, st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn project_q(sys: &SimbodySystem, st: Pin<&mut SimbodyState>, accuracy: f64) -> Result<()>;
        fn project_u(sys: &SimbodySystem, st: Pin<&mut SimbodyState>, accuracy: f64) -> Result<()>;
        #[allow(clippy::too_many_arguments)]
        fn assemble(
            sys: &SimbodySystem,
            st: Pin<&mut SimbodyState>,
            accuracy: f64,
            goal_bodies: &[usize],
            goal_qs: &[i32],
            goal_values: &[f64],
            goal_weights: &[f64],
            lock_bodies: &[usize],
            lock_qs: &[i32],
            restrict_bodies: &[usize],
            restrict_qs: &[i32],
            restrict_lo: &[f64],
            restrict_hi: &[f64],
            disabled_constraints: &[usize],
        ) -> Result<f64>;
        fn jacobian_transpose(
            sys: &SimbodySystem,
            st: &SimbodyState,
            body_forces: &[f64],
            out: &mut [f64],
        ) -> Result<()>;
        fn state_get_udot(st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn residual_forces(
            sys: &SimbodySystem,
            st: &SimbodyState,
            udot: &[f64],
            out: &mut [f64],
        ) -> Result<()>;
        fn constraint_layout(
            sys: &SimbodySystem,
            st: &SimbodyState,
            c: usize,
            out: &mut [usize],
        ) -> Result<()>;
        fn constraint_forces(
            sys: &SimbodySystem,
            st: &SimbodyState,
            c: usize,
            bodies: &mut [usize],
            body_forces: &mut [f64],
            mobility_forces: &mut [f64],
        ) -> Result<()>;
        fn mobilizer_reaction_forces(
            sys: &SimbodySystem,
            st: &SimbodyState,
            out: &mut [f64],
        ) -> Result<()>;
        fn mass_matrix(sys: &SimbodySystem, st: &SimbodyState, out: &mut [f64]) -> Result<()>;

        fn system_set_num_auxiliary(sys: Pin<&mut SimbodySystem>, nz: usize) -> Result<()>;
        fn system_num_auxiliary(sys: &SimbodySystem) -> usize;
        fn state_get_z(sys: &SimbodySystem, st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn state_set_z(sys: &SimbodySystem, st: Pin<&mut SimbodyState>, z: &[f64]) -> Result<()>;
        fn state_get_zdot(sys: &SimbodySystem, st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn realize_with_force(
            sys: &SimbodySystem,
            st: Pin<&mut SimbodyState>,
            stage: Stage,
            cb: &mut ForceCallback,
        ) -> Result<()>;
        fn state_get_qdot(st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        fn system_energy(sys: &SimbodySystem, st: &SimbodyState, out: &mut [f64]) -> Result<()>;
        #[allow(clippy::too_many_arguments)]
        fn new_integrator(
            sys: &SimbodySystem,
            method: IntegratorMethod,
            accuracy: f64,
            constraint_tolerance: f64,
            min_step: f64,
            max_step: f64,
            internal_step_limit: i32,
            final_time: f64,
            every_internal_step: bool,
        ) -> Result<UniquePtr<SimbodyIntegrator>>;
        fn integrator_initialize(
            sys: &SimbodySystem,
            integ: Pin<&mut SimbodyIntegrator>,
            st: &SimbodyState,
            cb: &mut ForceCallback,
        ) -> Result<()>;
        fn integrator_step_to(
            sys: &SimbodySystem,
            integ: Pin<&mut SimbodyIntegrator>,
            report_time: f64,
            cb: &mut ForceCallback,
        ) -> Result<i32>;
        fn integrator_get_state(
            integ: &SimbodyIntegrator,
            st: Pin<&mut SimbodyState>,
        ) -> Result<()>;
        fn integrator_time(integ: &SimbodyIntegrator) -> f64;
        fn integrator_counts(integ: &SimbodyIntegrator, out: &mut [i64]) -> Result<()>;
        fn integrator_step_sizes(integ: &SimbodyIntegrator, out: &mut [f64]) -> Result<()>;
        fn integrator_termination(integ: &SimbodyIntegrator) -> i32;
        fn integrator_method_name(integ: &SimbodyIntegrator) -> String;
    }
}

// cxx requires every `extern "Rust"` type and function of the bridge to be nameable from the
// module that holds `ffi` (its generated glue refers to `super::FunctionTable`,
// `super::force_callback`, ...), so these two imports are the edges cxx forces from the bridge
// to Rust code. They are the only ones: `force_callback.rs` and `function_table.rs` never use
// the bridge, so the modules of `simbody` stay acyclic.
pub(crate) use super::force_callback::{force_callback, ForceCallback};
pub(crate) use super::function_table::{
    table_derivative, table_max_derivative_order, table_value, FunctionTable,
};
