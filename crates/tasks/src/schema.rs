//! The `handsim-task-1` file format as serde types: exactly what a task file may contain, every
//! table with `deny_unknown_fields`, every name and number kept with its span so that later
//! checks (unknown muscle, bad unit) can say where it was written. Documented key by key in
//! `docs/task-format.md`; SI conversion and model checks happen when the task is applied.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use crate::quantity::{Number, Quantity};

/// The schema identifier a task file must declare (`schema = "handsim-task-1"`).
pub const SCHEMA: &str = "handsim-task-1";

/// A name (muscle, coordinate, body, geometry, output...) with where it was written.
pub type Name = Spanned<String>;

/// A 3-vector of quantities (each may carry its own unit).
pub type Vec3Q = [Spanned<Quantity>; 3];

/// A whole task file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// Must be [`SCHEMA`].
    pub schema: Spanned<String>,
    /// Another task file (relative to this one) whose content this file starts from.
    pub extends: Option<Spanned<String>>,
    /// Task name (default: the file stem).
    pub name: Option<String>,
    /// Free text.
    pub description: Option<String>,
    /// The base `.osim` model (see `docs/task-format.md` for how it is found).
    pub model: Option<Spanned<String>>,
    /// Named materials (for contact stiffness).
    pub materials: Option<BTreeMap<String, Spanned<MaterialSpec>>>,
    /// Model edits, applied in file order (a file that `extends` appends its own).
    pub edits: Option<Vec<Spanned<Edit>>>,
    /// Coordinate values at t = 0 (merged key by key over the extended file's), and the
    /// optional `grasp` key (the fingers closed onto a surface by the simulator).
    pub initial_posture: Option<PostureSpec>,
    /// Forward-simulation settings.
    pub simulation: Option<SimulationSpec>,
    /// Measured quantities (grip force...).
    pub outputs: Option<Vec<Spanned<OutputSpec>>>,
    /// The optimised controls.
    pub parameters: Option<ParametersSpec>,
    /// The objective function.
    pub objective: Option<ObjectiveSpec>,
    /// Optimiser settings.
    pub optimizer: Option<OptimizerSpec>,
}

/// `[initial_posture]`: `coordinate = value` entries plus an optional `grasp = { ... }` (so no
/// coordinate may be named `grasp`).
#[derive(Clone, Debug, Default)]
pub struct PostureSpec {
    /// Coordinate values (degrees for angles, metres for translations).
    pub coordinates: BTreeMap<Name, Spanned<Quantity>>,
    /// The grasp the simulator closes the fingers to (applied after the coordinates).
    pub grasp: Option<Spanned<GraspSpec>>,
}

impl<'de> Deserialize<'de> for PostureSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct PostureVisitor;
        impl<'de> serde::de::Visitor<'de> for PostureVisitor {
            type Value = PostureSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a table of coordinate values and an optional `grasp` table")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<PostureSpec, A::Error> {
                // Read key by key (not through an untagged enum) so every value keeps its span.
                let mut out = PostureSpec::default();
                while let Some(key) = map.next_key::<Name>()? {
                    if key.get_ref() == "grasp" {
                        if out.grasp.is_some() {
                            return Err(serde::de::Error::duplicate_field("grasp"));
                        }
                        out.grasp = Some(map.next_value()?);
                    } else {
                        let value = map.next_value()?;
                        out.coordinates.insert(key, value);
                    }
                }
                Ok(out)
            }
        }
        d.deserialize_map(PostureVisitor)
    }
}

/// `grasp = { against, fingers, target_penetration, tolerance, max_penetration }` in
/// `[initial_posture]`: close each finger's joints, proximal first, until its segments press
/// `target_penetration` into the `against` surface (the rule is in `docs/design-notes.md`,
/// "Initial grasp posture"; the root crate's `handsim::grasp::solve_grasp` applies it).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspSpec {
    /// The contact geometry the fingers close onto (e.g. the dynamometer surface).
    pub against: Name,
    /// The fingers, each a chain of coordinates from proximal to distal.
    pub fingers: Vec<Spanned<GraspFingerSpec>>,
    /// Penetration each closing joint stops at, m (default 0.5 mm).
    pub target_penetration: Option<Spanned<Quantity>>,
    /// How close to the target the search stops, m (default 0.05 mm).
    pub tolerance: Option<Spanned<Quantity>>,
    /// Deepest penetration accepted at the start, m (default 2 × target).
    pub max_penetration: Option<Spanned<Quantity>>,
}

/// One finger of a `grasp`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspFingerSpec {
    /// The finger's name in reports (`index`, ...).
    pub name: Name,
    /// Its closing coordinates, proximal to distal (e.g. MCP, PIP, DIP flexion); each moves the
    /// body whose contact geometry is that segment's skin.
    pub coordinates: Vec<Name>,
}

/// Linear elastic constants of a contact material.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Young's modulus E (bare number: Pa).
    pub youngs_modulus: Spanned<Quantity>,
    /// Poisson's ratio ν.
    pub poissons_ratio: Spanned<Number>,
    /// Friction coefficient (informational; contact blocks set friction themselves).
    pub friction: Option<Number>,
}

/// One model edit: a table with exactly one of these keys.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Edit {
    /// Lock coordinates at their (initial-posture) value.
    Lock(Vec<Name>),
    /// Unlock coordinates.
    Unlock(Vec<Name>),
    /// Set coordinates' default values (degrees for angles, metres for translations).
    SetCoordinates(BTreeMap<Name, Spanned<Quantity>>),
    /// Remove muscles (and their controls) from the model.
    RemoveMuscles(Vec<Name>),
    /// Drive several muscles with one control.
    GroupControls(GroupControlsSpec),
    /// Hold controls (muscles or groups) at a constant value.
    FixControls(FixControlsSpec),
    /// `true`: each muscle's `default_activation` follows its control.
    DefaultActivationFromControls(bool),
    /// Multiply muscles' maximum isometric force.
    ScaleMaxIsometricForce(ScaleForceSpec),
    /// Recompute tendon slack lengths by McFarland et al. 2023 Eq. 1 at a posture.
    RecomputeTendonSlack(TendonSlackSpec),
    /// Add a rigid body (massless by default).
    AddBody(AddBodySpec),
    /// Add a `WeldJoint` from a parent frame to a new body.
    AddWeld(AddWeldSpec),
    /// Add a `WeldConstraint` between two frames.
    AddWeldConstraint(AddWeldConstraintSpec),
    /// Add one contact surface (a generated shape or a mesh file).
    AddContactGeometry(AddContactGeometrySpec),
    /// Add skin surfaces over phalanges (a cylinder or capsule per body, joint centre to joint
    /// centre).
    AddSkin(AddSkinSpec),
    /// Add an `ElasticFoundationForce` between contact surfaces.
    AddElasticFoundation(AddElasticFoundationSpec),
    /// Prescribe a coordinate as a function of time.
    Prescribe(PrescribeSpec),
}

/// `group_controls = { name, muscles }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupControlsSpec {
    /// The control's name (must not be a muscle name).
    pub name: Name,
    /// The muscles it drives.
    pub muscles: Vec<Name>,
}

/// `fix_controls = { value, controls }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixControlsSpec {
    /// The constant control value.
    pub value: Spanned<Number>,
    /// Muscle or group names.
    pub controls: Vec<Name>,
}

/// `scale_max_isometric_force = { muscles, factor }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScaleForceSpec {
    /// Muscle names (`["all"]` for every muscle).
    pub muscles: Vec<Name>,
    /// Factor (> 0).
    pub factor: Spanned<Number>,
}

/// `recompute_tendon_slack = { muscles, posture, divisor }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TendonSlackSpec {
    /// Muscle names (`["all"]` for every muscle).
    pub muscles: Vec<Name>,
    /// Coordinates that differ from 0 in the posture (others at 0).
    #[serde(default)]
    pub posture: BTreeMap<Name, Spanned<Quantity>>,
    /// The divisor of Eq. 1 (default 1.033).
    pub divisor: Option<Spanned<Number>>,
}

/// `add_body = { name, mass, mass_center, inertia }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddBodySpec {
    /// New body name.
    pub name: Name,
    /// kg (default 0).
    pub mass: Option<Spanned<Number>>,
    /// m in the body frame (default 0).
    pub mass_center: Option<Vec3Q>,
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` kg·m² (default 0).
    pub inertia: Option<[Number; 6]>,
}

/// `add_weld = { name, parent, child, parent_location, parent_orientation, child_location,
/// child_orientation }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddWeldSpec {
    /// Joint name.
    pub name: Name,
    /// Parent body (or `ground`).
    pub parent: Name,
    /// Child body (must have no joint yet).
    pub child: Name,
    /// Parent frame origin in the parent body, m.
    pub parent_location: Option<Vec3Q>,
    /// Parent frame orientation, body-fixed X-Y-Z, degrees.
    pub parent_orientation: Option<Vec3Q>,
    /// Child frame origin in the child body, m.
    pub child_location: Option<Vec3Q>,
    /// Child frame orientation, degrees.
    pub child_orientation: Option<Vec3Q>,
}

/// `add_weld_constraint = { name, frame1, frame2, ... }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddWeldConstraintSpec {
    /// Constraint name.
    pub name: Name,
    /// First body (or `ground`).
    pub frame1: Name,
    /// Second body.
    pub frame2: Name,
    /// Offset frame on `frame1`: origin, m.
    pub frame1_location: Option<Vec3Q>,
    /// Offset frame on `frame1`: orientation, degrees.
    pub frame1_orientation: Option<Vec3Q>,
    /// `true`: place the `frame1` offset frame where `frame2` is at the initial posture (needs
    /// the simulator's kinematics).
    pub at_initial_posture: Option<Spanned<bool>>,
}

/// A frame axis name.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum AxisName {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

/// The surface of an `add_contact_geometry`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// A capped elliptical cylinder.
    EllipticalCylinder {
        /// Semi-axis along the axis after `axis` (cyclic x→y→z), m.
        semi_axis_a: Spanned<Quantity>,
        /// Semi-axis along the next one, m.
        semi_axis_b: Spanned<Quantity>,
        /// Length along `axis`, m.
        length: Spanned<Quantity>,
        /// Default z.
        axis: Option<AxisName>,
    },
    /// A capped circular cylinder.
    Cylinder {
        /// m.
        radius: Spanned<Quantity>,
        /// m.
        length: Spanned<Quantity>,
        /// Default z.
        axis: Option<AxisName>,
    },
    /// A capsule (length between hemisphere centres).
    Capsule {
        /// m.
        radius: Spanned<Quantity>,
        /// m.
        length: Spanned<Quantity>,
        /// Default z.
        axis: Option<AxisName>,
    },
    /// An analytic `ContactSphere`.
    Sphere {
        /// m.
        radius: Spanned<Quantity>,
    },
    /// A mesh file (`.stl`, `.obj`, `.vtp`), relative to the task file.
    File(Spanned<String>),
}

/// `add_contact_geometry = { name, body, location, orientation, shape, edge }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddContactGeometrySpec {
    /// Geometry name.
    pub name: Name,
    /// Body (or `ground`).
    pub body: Name,
    /// m (default 0).
    pub location: Option<Vec3Q>,
    /// Body-fixed X-Y-Z, degrees (default 0).
    pub orientation: Option<Vec3Q>,
    /// The surface.
    pub shape: Spanned<ShapeSpec>,
    /// Target triangle edge length of generated meshes, m (default 2 mm).
    pub edge: Option<Spanned<Quantity>>,
}

/// Skin shape.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SkinShape {
    /// Capped cylinder (default).
    Cylinder,
    /// Capsule (hemispherical ends).
    Capsule,
}

/// `add_skin = { prefix, shape, edge, trim, segments }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddSkinSpec {
    /// Geometry names are `prefix + body` (default `skin_`).
    pub prefix: Option<String>,
    /// Default cylinder.
    pub shape: Option<SkinShape>,
    /// Target edge length, m (default 1.5 mm).
    pub edge: Option<Spanned<Quantity>>,
    /// Shortening at each end, m (default 0), so neighbouring skins do not touch at the joint.
    pub trim: Option<Spanned<Quantity>>,
    /// One per phalanx.
    pub segments: Vec<Spanned<SkinSegmentSpec>>,
}

/// One skin segment.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkinSegmentSpec {
    /// The phalanx body.
    pub body: Name,
    /// Skin radius, m.
    pub radius: Spanned<Quantity>,
    /// Distal end in the body frame, m; required for a body with no distal joint.
    pub tip: Option<Vec3Q>,
}

/// `add_elastic_foundation = { name, transition_velocity, contacts }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddElasticFoundationSpec {
    /// Force name.
    pub name: Name,
    /// m/s (default 0.01).
    pub transition_velocity: Option<Spanned<Number>>,
    /// One force per other geometry instead of one force for all: each `<name>_<geometry>`
    /// holds that geometry and this one (each with its block's parameters), so only the pairs
    /// with this surface are tested for contact and each body's record holds one contact.
    pub pairs_with: Option<Name>,
    /// Parameter blocks.
    pub contacts: Vec<Spanned<ContactBlockSpec>>,
}

/// Which modulus a layer uses.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ModulusName {
    /// E/(1−ν²).
    PlaneStrain,
    /// E(1−ν)/((1+ν)(1−2ν)).
    ConfinedCompression,
}

/// One `ContactParameters` block.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactBlockSpec {
    /// Geometry names.
    pub geometry: Vec<Name>,
    /// Stiffness N/m³ given directly (exclusive with `layers`).
    pub stiffness: Option<Spanned<Number>>,
    /// Layers in series: k = 1/Σ(h_i/M_i).
    pub layers: Option<Vec<LayerSpec>>,
    /// Modulus of the layers (default plane strain).
    pub modulus: Option<ModulusName>,
    /// s/m (default 0).
    pub dissipation: Option<Number>,
    /// Default 0.
    pub static_friction: Option<Number>,
    /// Default 0.
    pub dynamic_friction: Option<Number>,
    /// Default 0.
    pub viscous_friction: Option<Number>,
}

/// One layer of a contact block.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    /// A key of `[materials]`.
    pub material: Name,
    /// m.
    pub thickness: Spanned<Quantity>,
}

/// `prescribe = { coordinate, function }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrescribeSpec {
    /// The coordinate.
    pub coordinate: Name,
    /// q(t).
    pub function: Spanned<FunctionSpec>,
}

/// A function of time for `prescribe`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum FunctionSpec {
    /// A constant value (coordinate units: degrees for angles).
    Constant(Spanned<Quantity>),
    /// Linear interpolation between knots (times in s).
    PiecewiseLinear {
        /// s, increasing.
        times: Vec<Number>,
        /// Same length as `times`.
        values: Vec<Spanned<Quantity>>,
    },
}

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// s (default 0).
    pub initial_time: Option<Number>,
    /// s.
    pub final_time: Spanned<Number>,
    /// Integrator name (default `RungeKuttaMerson`).
    pub integrator: Option<Spanned<String>>,
    /// Integrator accuracy (default 1e-5).
    pub accuracy: Option<Spanned<Number>>,
    /// s; output sampling interval of the reported states (default: every step).
    pub report_interval: Option<Spanned<Number>>,
}

/// One `[[outputs]]` entry: a name plus exactly one kind.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Output name.
    pub name: Name,
    /// Reaction load of a joint on its child body.
    pub weld_reaction: Option<WeldReactionSpec>,
    /// Normal contact force on a set of surfaces.
    pub contact_normal: Option<ContactNormalSpec>,
    /// Force of a constraint on its second frame.
    pub constraint_force: Option<ConstraintForceSpec>,
}

/// `weld_reaction = { joint, expressed_in, rotate_about, rotation, components }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeldReactionSpec {
    /// The joint.
    pub joint: Name,
    /// Body the components are expressed in (default: the joint's parent body).
    pub expressed_in: Option<Name>,
    /// Axis (in `expressed_in`) the directions are rotated about (default `[0, 0, 1]`).
    pub rotate_about: Option<[Number; 3]>,
    /// Rotation angle, degrees (default 0).
    pub rotation: Option<Spanned<Quantity>>,
    /// Named directions (unit vectors in `expressed_in` before the rotation).
    pub components: BTreeMap<Name, [Number; 3]>,
}

/// `contact_normal = { force, against, geometry, groups }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactNormalSpec {
    /// The contact force.
    pub force: Name,
    /// The instrumented surface.
    pub against: Name,
    /// Surfaces whose normal force is summed.
    pub geometry: Vec<Name>,
    /// Named subsets reported separately (e.g. per digit).
    #[serde(default)]
    pub groups: BTreeMap<Name, Vec<Name>>,
}

/// `constraint_force = { constraint, expressed_in, components }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintForceSpec {
    /// The constraint.
    pub constraint: Name,
    /// Body or `ground` (default ground).
    pub expressed_in: Option<Name>,
    /// Named directions.
    pub components: BTreeMap<Name, [Number; 3]>,
}

/// `[parameters]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParametersSpec {
    /// Control names (muscles or groups) that the optimiser sets.
    pub controls: Vec<Name>,
    /// Lower bound (default 0).
    pub lower: Option<Spanned<Number>>,
    /// Upper bound (default 1).
    pub upper: Option<Spanned<Number>>,
    /// Start point: `uniform` (random in the bounds, default) or `midpoint`.
    pub start: Option<Spanned<String>>,
}

/// `[objective]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveSpec {
    /// Terms, summed.
    pub terms: Vec<Spanned<TermSpec>>,
}

/// One objective term.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TermSpec {
    /// `weight · mean(output)`.
    Mean {
        /// `output` or `output.component`.
        output: Name,
        /// Weight.
        weight: Number,
    },
    /// `weight · mean|q − q0|` in degrees.
    MeanAbsChange {
        /// The coordinate.
        coordinate: Name,
        /// Weight per degree.
        weight: Number,
    },
    /// `penalty` for each off-axis component whose |mean| exceeds `ratio · |mean axial|`.
    OffAxisPenalty {
        /// The axial component.
        axial: Name,
        /// The off-axis components.
        off_axis: Vec<Name>,
        /// Ratio (e.g. 0.17).
        ratio: Number,
        /// Penalty per component.
        penalty: Number,
    },
    /// `weight · mean|q − q0|` (degrees) when `max|q − q0|` reaches `threshold`.
    ExcursionPenalty {
        /// The coordinate.
        coordinate: Name,
        /// Degrees.
        threshold: Spanned<Quantity>,
        /// Weight per degree.
        weight: Number,
    },
}

/// `[optimizer]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizerSpec {
    /// `simulated_annealing` or `cmaes`.
    pub method: Spanned<String>,
    /// `mcfarland2023` (SA only) or `default`.
    pub preset: Option<Spanned<String>>,
    /// Independent runs (default 1).
    pub runs: Option<u32>,
    /// How many best runs to summarise (default all).
    pub report_best: Option<u32>,
    /// Seed of the first run (default 1).
    pub seed: Option<u64>,
    /// SA `FunctionTolerance` / CMA-ES `tol_fun`.
    pub function_tolerance: Option<Number>,
    /// SA `StallIterLimit`.
    pub stall_iteration_limit: Option<u64>,
    /// Evaluation budget per run.
    pub max_function_evaluations: Option<u64>,
    /// SA `InitialTemperature`.
    pub initial_temperature: Option<Number>,
    /// SA `ReannealInterval`.
    pub reanneal_interval: Option<u64>,
    /// CMA-ES initial step (in control units).
    pub initial_step: Option<Number>,
    /// CMA-ES population.
    pub population: Option<usize>,
}
