//! The export's `README.txt`: what the folder holds and how OpenSim runs it.

/// What the README tells.
pub(crate) struct ReadmeFacts<'a> {
    pub task: &'a str,
    pub tool_name: &'a str,
    pub model_file: &'a str,
    pub setup_file: &'a str,
    pub meshes: &'a [String],
    /// `(control, value, free?)`.
    pub controls: &'a [(String, f64, bool)],
    pub notes: &'a [String],
    pub initial_time: f64,
    pub final_time: f64,
    pub weld_joints: &'a [String],
}

/// The README text.
pub(crate) fn readme_text(f: &ReadmeFacts<'_>) -> String {
    let mut t = format!(
        "Task {task}, exported by `handsim task export` for OpenSim 4.6\n\
         ==========================================================\n\n\
         Files (the folder is self-contained; move it anywhere):\n\
         - {model}: the task's edited model. Initial posture = the coordinates' default values;\n  \
           locked and prescribed coordinates as the task sets them; each muscle's\n  \
           default_activation as the task sets it; the task's controls as the\n  \
           PrescribedController `task_controls` (one Constant function per muscle).\n\
         - {setup}: ForwardTool setup (t = {t0} .. {t1} s; RK-Merson at the task's\n  \
           accuracy; muscles equilibrated at the start; ForceReporter and JointReaction analyses).\n\
         - controls.json: the free controls' values (name -> value; `handsim task export TASK\n  \
           --controls controls.json` reads it back).\n\
         - contact meshes, referenced by relative file name (OpenSim opens ContactMesh files\n  \
           relative to the model file's folder): {meshes}\n\n\
         Run it with OpenSim's command-line tool (from any folder; ForwardTool resolves paths\n\
         relative to the setup file):\n\n    \
             opensim-cmd run-tool {setup}\n\n\
         or from Python (OpenSim 4.6 `opensim` package):\n\n    \
             import opensim as osim\n    \
             tool = osim.ForwardTool(\"{setup}\")   # loads {model}\n    \
             # tool.setFinalTime(0.02)           # a shorter piece\n    \
             tool.run()\n\n\
         Results go to results/: {name}_states.sto (states, rad), {name}_states_degrees.mot,\n\
         {name}_ForceReporter_forces.sto (every force's record values, contact forces and\n\
         constraint forces included)",
        task = f.task,
        model = f.model_file,
        setup = f.setup_file,
        t0 = f.initial_time,
        t1 = f.final_time,
        meshes = if f.meshes.is_empty() {
            "(none)".to_string()
        } else {
            f.meshes.join(", ")
        },
        name = f.tool_name,
    );
    if f.weld_joints.is_empty() {
        t.push_str(".\n");
    } else {
        t.push_str(&format!(
            " and {name}_JointReaction_ReactionLoads.sto (reaction of {joints} on the child,\n\
             in the frame the task's output names).\n",
            name = f.tool_name,
            joints = f.weld_joints.join(", ")
        ));
    }
    t.push_str(
        "\nOpenSim computes no contact-normal grip output: handsim derives it from the contact\n\
         force records of the ForceReporter table. Visual bone meshes keep the base model's\n\
         file names and are not copied (OpenSim may warn that it cannot find them; they do\n\
         not change the simulation).\n",
    );
    if !f.notes.is_empty() {
        t.push_str("\nNotes (what OpenSim's ForwardTool cannot express of this task):\n");
        for n in f.notes {
            t.push_str(&format!("- {n}\n"));
        }
    }
    t.push_str("\nControls (constant over the run):\n");
    for (name, v, free) in f.controls {
        t.push_str(&format!(
            "  {name:<12} {v}{}\n",
            if *free { "  (free)" } else { "  (fixed)" }
        ));
    }
    t
}
