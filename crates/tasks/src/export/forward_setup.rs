//! The OpenSim 4.6 `ForwardTool` setup of an export: the model file beside it, the task's
//! `[simulation]` times and accuracy, muscles equilibrated at the start, and the analyses that
//! record what the task measures (`ForceReporter` with constraint forces; `JointReaction` of
//! the joints of `weld_reaction` outputs, on the child, in the output's frame).
//!
//! What ForwardTool can and cannot express (checked against OpenSim 4.6's `ForwardTool::run`):
//! it always integrates with the `Manager`'s default integrator, RK-Merson, setting only
//! `integrator_error_tolerance` (= the task's `accuracy`), `minimum_integrator_step_size`,
//! `maximum_integrator_step_size` and `maximum_number_of_integrator_steps`; there is no
//! property choosing another integrator, nor a report interval (results are recorded at
//! every integrator step). A task asking for either gets a note in the file.

use crate::sections::Simulation;

/// ForwardTool's minimum step (its default, written explicitly), s.
pub const MIN_STEP: f64 = 1e-8;
/// ForwardTool's maximum step (its default, written explicitly), s.
pub const MAX_STEP: f64 = 1.0;
/// Integrator step limit written: large, so no run of a task stops on it (Manager steps one
/// internal step at a time, so the limit never ends a run; the value only documents intent).
pub const STEP_LIMIT: i64 = 100_000_000;
/// Folder (relative to the setup) ForwardTool writes its results to.
pub const RESULTS_DIRECTORY: &str = "results";

/// A joint whose reaction the setup records (from a `weld_reaction` output).
pub(crate) struct ReactionRecord {
    /// Joint name.
    pub joint: String,
    /// Frame the reaction is expressed in, as JointReaction names it (`ground`, a body name or a
    /// component path).
    pub frame: String,
}

/// What ForwardTool cannot express of `sim` (sentences for the file and the README).
pub(crate) fn simulation_notes(sim: &Simulation) -> Vec<String> {
    let mut notes = Vec::new();
    if sim.integrator != "RungeKuttaMerson" {
        notes.push(format!(
            "the task asks for integrator {}; OpenSim 4.6's ForwardTool has no integrator \
             property and always uses RungeKuttaMerson, so this setup runs RungeKuttaMerson",
            sim.integrator
        ));
    }
    if let Some(dt) = sim.report_interval {
        notes.push(format!(
            "the task's report_interval ({dt} s) cannot be expressed: ForwardTool records every \
             integrator step"
        ));
    }
    notes
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace("--", "- -")
}

/// The setup document.
pub(crate) fn forward_setup_xml(
    name: &str,
    model_file: &str,
    sim: &Simulation,
    reactions: &[ReactionRecord],
    notes: &[String],
) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n");
    x.push_str(
        "<!-- Written by `handsim task export`: OpenSim 4.6 runs the task's forward experiment\n     \
         with `opensim-cmd run-tool <this file>` (paths are relative to this file's folder).\n     \
         Integrator: ForwardTool always uses RungeKuttaMerson (it has no integrator property). -->\n",
    );
    for n in notes {
        x.push_str(&format!("<!-- NOTE: {} -->\n", escape(n)));
    }
    x.push_str("<OpenSimDocument Version=\"40600\">\n");
    x.push_str(&format!("\t<ForwardTool name=\"{}\">\n", escape(name)));
    let prop = |x: &mut String, tag: &str, value: &str| {
        if value.is_empty() {
            x.push_str(&format!("\t\t<{tag} />\n"));
        } else {
            x.push_str(&format!("\t\t<{tag}>{value}</{tag}>\n"));
        }
    };
    prop(&mut x, "model_file", &escape(model_file));
    prop(&mut x, "replace_force_set", "false");
    prop(&mut x, "force_set_files", "");
    prop(&mut x, "results_directory", RESULTS_DIRECTORY);
    prop(&mut x, "output_precision", "16");
    prop(&mut x, "initial_time", &format!("{:e}", sim.initial_time));
    prop(&mut x, "final_time", &format!("{:e}", sim.final_time));
    prop(&mut x, "solve_for_equilibrium_for_auxiliary_states", "true");
    prop(
        &mut x,
        "maximum_number_of_integrator_steps",
        &STEP_LIMIT.to_string(),
    );
    prop(
        &mut x,
        "maximum_integrator_step_size",
        &format!("{MAX_STEP:e}"),
    );
    prop(
        &mut x,
        "minimum_integrator_step_size",
        &format!("{MIN_STEP:e}"),
    );
    prop(
        &mut x,
        "integrator_error_tolerance",
        &format!("{:e}", sim.accuracy),
    );
    x.push_str("\t\t<AnalysisSet name=\"Analyses\">\n\t\t\t<objects>\n");
    x.push_str(
        "\t\t\t\t<ForceReporter name=\"ForceReporter\">\n\
         \t\t\t\t\t<on>true</on>\n\
         \t\t\t\t\t<start_time>-Inf</start_time>\n\
         \t\t\t\t\t<end_time>Inf</end_time>\n\
         \t\t\t\t\t<step_interval>1</step_interval>\n\
         \t\t\t\t\t<in_degrees>true</in_degrees>\n\
         \t\t\t\t\t<include_constraint_forces>true</include_constraint_forces>\n\
         \t\t\t\t</ForceReporter>\n",
    );
    if !reactions.is_empty() {
        let joints: Vec<String> = reactions.iter().map(|r| escape(&r.joint)).collect();
        let frames: Vec<String> = reactions.iter().map(|r| escape(&r.frame)).collect();
        x.push_str(&format!(
            "\t\t\t\t<JointReaction name=\"JointReaction\">\n\
             \t\t\t\t\t<on>true</on>\n\
             \t\t\t\t\t<start_time>-Inf</start_time>\n\
             \t\t\t\t\t<end_time>Inf</end_time>\n\
             \t\t\t\t\t<step_interval>1</step_interval>\n\
             \t\t\t\t\t<in_degrees>true</in_degrees>\n\
             \t\t\t\t\t<forces_file />\n\
             \t\t\t\t\t<joint_names>{}</joint_names>\n\
             \t\t\t\t\t<apply_on_bodies>child</apply_on_bodies>\n\
             \t\t\t\t\t<express_in_frame>{}</express_in_frame>\n\
             \t\t\t\t</JointReaction>\n",
            joints.join(" "),
            frames.join(" ")
        ));
    }
    x.push_str("\t\t\t</objects>\n\t\t\t<groups />\n\t\t</AnalysisSet>\n");
    x.push_str("\t\t<ControllerSet name=\"Controllers\">\n\t\t\t<objects />\n\t\t\t<groups />\n\t\t</ControllerSet>\n");
    prop(&mut x, "external_loads_file", "");
    prop(&mut x, "states_file", "");
    x.push_str("\t</ForwardTool>\n</OpenSimDocument>\n");
    x
}
