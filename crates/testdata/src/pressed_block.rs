//! A tiny task the tests write themselves: a 1 kg cube resting under gravity on a massless
//! plate welded to ground, elastic-foundation contact between the cube (a mesh) and a
//! half-space on the plate. Closed forms: with the cube's flat bottom face (area s²) pressed
//! `depth` into the half-space the contact force is k·s²·depth (every bottom triangle's
//! centroid at that depth), so [`PressedBlock::EQUILIBRIUM_DEPTH`] holds the cube still at
//! m·g; the massless plate passes the contact force on to its weld unchanged at every instant.
//!
//! Axes: gravity along −x, the cube slides along x (SliderJoint coordinate `height`, the
//! bottom face's height above the plate's surface), the half-space's outward normal is +x.

use std::path::{Path, PathBuf};

/// The pressed-block task's numbers.
pub struct PressedBlock;

impl PressedBlock {
    /// Cube mass, kg.
    pub const MASS: f64 = 1.0;
    /// Gravity, m/s².
    pub const GRAVITY: f64 = 9.80665;
    /// Cube edge, m.
    pub const EDGE: f64 = 0.02;
    /// Elastic foundation stiffness, N/m³.
    pub const STIFFNESS: f64 = 1e8;
    /// Depth at which k·s²·depth = m·g (m).
    pub const EQUILIBRIUM_DEPTH: f64 =
        Self::MASS * Self::GRAVITY / (Self::STIFFNESS * Self::EDGE * Self::EDGE);

    /// The weight m·g, N.
    pub fn weight() -> f64 {
        Self::MASS * Self::GRAVITY
    }
}

fn cube_obj(s: f64) -> String {
    let h = s / 2.0;
    let mut text = String::new();
    for x in [0.0, s] {
        for y in [-h, h] {
            for z in [-h, h] {
                text.push_str(&format!("v {x} {y} {z}\n"));
            }
        }
    }
    // Vertices: index 1 + 4·ix + 2·iy + iz; quads split in two, outward by construction.
    for f in [
        "1 2 4", "1 4 3", "5 7 8", "5 8 6", "1 5 6", "1 6 2", "3 4 8", "3 8 7", "1 3 7", "1 7 5",
        "2 6 8", "2 8 4",
    ] {
        text.push_str(&format!("f {f}\n"));
    }
    text
}

fn model_xml(cube: &Path, extra_mesh: bool) -> String {
    let g = PressedBlock::GRAVITY;
    let extra = if extra_mesh {
        format!(
            "<ContactMesh name=\"cube2\"><socket_frame>/bodyset/block</socket_frame>\
             <location>0 0.05 0</location><orientation>0 0 0</orientation>\
             <filename>{}</filename></ContactMesh>",
            cube.display()
        )
    } else {
        String::new()
    };
    format!(
        "<?xml version=\"1.0\"?><OpenSimDocument Version=\"40600\"><Model name=\"pressed_block\">\
         <gravity>-{g} 0 0</gravity>\
         <BodySet><objects>\
         <Body name=\"plate\"><mass>0</mass><mass_center>0 0 0</mass_center><inertia>0 0 0 0 0 0</inertia></Body>\
         <Body name=\"block\"><mass>{m}</mass><mass_center>0.01 0 0</mass_center><inertia>1e-4 1e-4 1e-4 0 0 0</inertia></Body>\
         </objects></BodySet>\
         <JointSet><objects>\
         <WeldJoint name=\"plate_weld\"><socket_parent_frame>/ground</socket_parent_frame>\
         <socket_child_frame>/bodyset/plate</socket_child_frame></WeldJoint>\
         <SliderJoint name=\"block_slider\"><socket_parent_frame>/ground</socket_parent_frame>\
         <socket_child_frame>/bodyset/block</socket_child_frame>\
         <coordinates><Coordinate name=\"height\"><range>-1 1</range></Coordinate></coordinates></SliderJoint>\
         </objects></JointSet>\
         <ContactGeometrySet><objects>\
         <ContactHalfSpace name=\"floor\"><socket_frame>/bodyset/plate</socket_frame>\
         <location>0 0 0</location><orientation>0 0 3.141592653589793</orientation></ContactHalfSpace>\
         <ContactMesh name=\"cube\"><socket_frame>/bodyset/block</socket_frame>\
         <location>0 0 0</location><orientation>0 0 0</orientation>\
         <filename>{}</filename></ContactMesh>{extra}\
         </objects></ContactGeometrySet>\
         </Model></OpenSimDocument>",
        cube.display(),
        m = PressedBlock::MASS,
    )
}

/// The task file: the pairwise contact family `pad` (`pairs_with = "floor"`), the weld
/// reaction `grip.up` and the contact normal `grip_contact` (group `all` = the cube),
/// objective −mean(grip.up) + mean|Δheight|, the cube starting at
/// [`PressedBlock::EQUILIBRIUM_DEPTH`]. `extra` is inserted after the contact edit.
fn task_toml(model: &Path, final_time: f64, extra: &str) -> String {
    format!(
        "schema = \"handsim-task-1\"\nname = \"pressed-block\"\nmodel = \"{}\"\n\
         [[edits]]\n[edits.add_elastic_foundation]\nname = \"pad\"\npairs_with = \"floor\"\n\
         [[edits.add_elastic_foundation.contacts]]\ngeometry = [\"floor\", \"cube\"]\n\
         stiffness = {}\ndissipation = 0.5\n\
         {extra}\
         [initial_posture]\nheight = {}\n\
         [simulation]\nfinal_time = {final_time}\naccuracy = 1e-7\n\
         [[outputs]]\nname = \"grip\"\n[outputs.weld_reaction]\njoint = \"plate_weld\"\n\
         expressed_in = \"plate\"\ncomponents = {{ up = [1, 0, 0], side = [0, 1, 0] }}\n\
         [[outputs]]\nname = \"grip_contact\"\n[outputs.contact_normal]\nforce = \"pad\"\n\
         against = \"floor\"\ngeometry = [\"cube\"]\ngroups = {{ all = [\"cube\"] }}\n\
         [objective]\nterms = [\n  {{ mean = {{ output = \"grip.up\", weight = -1.0 }} }},\n  \
         {{ mean_abs_change = {{ coordinate = \"height\", weight = 1.0 }} }},\n]\n",
        model.display(),
        PressedBlock::STIFFNESS,
        -PressedBlock::EQUILIBRIUM_DEPTH,
    )
}

/// Writes the pressed-block model, cube mesh and task into `dir` (created); returns the task
/// file. `extra_edits` is TOML inserted after the contact edit (more `[[edits]]`);
/// `extra_mesh` adds a second cube mesh `cube2` on the block.
pub fn write_pressed_block_task(
    dir: &Path,
    final_time: f64,
    extra_edits: &str,
    extra_mesh: bool,
) -> PathBuf {
    std::fs::create_dir_all(dir).expect("test folder");
    let cube = dir.join("cube.obj");
    std::fs::write(&cube, cube_obj(PressedBlock::EDGE)).expect("cube mesh");
    let model = dir.join("pressed_block.osim");
    std::fs::write(&model, model_xml(&cube, extra_mesh)).expect("model");
    let task = dir.join("pressed_block.toml");
    std::fs::write(&task, task_toml(&model, final_time, extra_edits)).expect("task");
    task
}
