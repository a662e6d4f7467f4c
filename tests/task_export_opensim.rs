//! `handsim task export` (issue 11 item 6): OpenSim 4.6's ForwardTool run of an exported task
//! folder (`tools/oracle/task_export.py`, no script of ours in OpenSim's loop) against
//! handsim's run of the same `.osim` file. (Round trip through our reader and refusals:
//! `crates/tasks/tests/task_export_{analytic,errors}.rs`.)
//!
//! The frozen task `tests/reference/task_export/arms_grip.toml` (a copy of
//! `tasks/arms-grip.toml`, so tuning the shipped task does not invalidate the reference) with
//! the free controls of `arms_grip_controls.json` is exported (the `.osim` bytes must hash to
//! the file OpenSim ran, `arms_grip.summary.json`), the folder moved, its model read by
//! `Simulator::from_file` and run by the facade — its controls come only from the file's
//! PrescribedController — with the times, accuracy and step bounds of its ForwardTool setup, for
//! the piece OpenSim ran (0.02 s). Compared at OpenSim's (decimated) rows, ours interpolated
//! linearly in time:
//! * coordinates within issue 4's bounds (0.1° RMS, 0.5° max), activations 1e-3, fibre lengths
//!   1e-5 m (as `tests/forward_arms_opensim.rs`);
//! * the contact force records (forces and torques separately) within 1 % of the records'
//!   largest magnitude;
//! * the weld reaction of `dynamometer_weld` (OpenSim's JointReaction analysis: on the
//!   dynamometer, in thirdmc; ours: the facade's reaction, rotated into thirdmc) within 1 %;
//! * both grip series within 1 % of their scale, means within 1 %: the task's weld reading
//!   (reaction · the `grip` output's squeeze direction) and a contact reading (Σ over the
//!   proximal and intermediate skins of their contact record force · the squeeze direction in
//!   ground). The task runner's contact-normal output is computed from these same records, so
//!   the record comparison covers it; comparing `handsim task run`'s tables is one more call of
//!   `support::task_trajectory_check` with its `states.sto` / `forces.sto` / grip columns.

mod support {
    pub mod task_trajectory_check;
}

use std::path::{Path, PathBuf};

use handsim::Simulator;
use handsim_osim::{ForceKind, FrameRef};
use handsim_tasks::{apply_task, export_task, load_task, AppliedTask, ApplyOptions, ControlValues};
use handsim_testdata::repo_root;
use serde_json::Value;
use support::task_trajectory_check::{check_columns, check_series, check_states, Table};

const ARMS: &str = "arms/Hand_Wrist_Model_for_development.osim";

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsim_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn applied(task: &Path, mesh_folder: &Path) -> AppliedTask {
    let t = load_task(task).unwrap_or_else(|e| panic!("{e}"));
    apply_task(
        &t,
        &ApplyOptions {
            mesh_folder: mesh_folder.to_path_buf(),
            kinematics: None,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// FNV-1a 64 of `bytes`, as `tools/oracle/task_export.py` writes it.
fn fnv1a64(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The number in `<tag>…</tag>` of an XML text.
fn xml_number(xml: &str, tag: &str) -> f64 {
    let open = format!("<{tag}>");
    let a = xml.find(&open).unwrap_or_else(|| panic!("no <{tag}>")) + open.len();
    let b = a + xml[a..].find('<').unwrap();
    xml[a..b].trim().parse().unwrap()
}

/// The body frame name a contact record of geometry `g` is labelled with (None if the model
/// has no such geometry).
fn geometry_body(model: &handsim_osim::Model, g: &str) -> Option<String> {
    let geom = model.contact_geometry.iter().find(|c| c.name == g)?;
    Some(match geom.frame {
        FrameRef::Ground => "ground".into(),
        FrameRef::Body(b) => model.bodies[b].name.clone(),
        FrameRef::Offset(o) => model.offset_frames[o].name.clone(),
    })
}

/// The grip task's `grip_contact` geometries (proximal and intermediate skins; the frozen task
/// has the middle finger's).
const GRIP_SKINS: [&str; 8] = [
    "skin_2proxph",
    "skin_2midph",
    "skin_3proxph",
    "skin_3midph",
    "skin_4proxph",
    "skin_4midph",
    "skin_5proxph",
    "skin_5midph",
];

#[test]
fn exported_arms_grip_runs_in_handsim_as_in_opensim() {
    if handsim_testdata::shared_model(ARMS).is_none() {
        eprintln!("SKIP: ARMS model not found (set HANDSIM_SHARED_MODELS); test not run");
        return;
    }
    let refdir = repo_root().join("tests/reference/task_export");
    let summary_path = refdir.join("arms_grip.summary.json");
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(&summary_path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; run tools/oracle/task_export.py (expensive) and commit its output",
                summary_path.display()
            )
        }))
        .unwrap();
    let dir = scratch("task_export_conformance");
    let out = dir.join("export");
    let task = applied(&refdir.join("arms_grip.toml"), &out);
    let json = std::fs::read_to_string(refdir.join("arms_grip_controls.json")).unwrap();
    let values = ControlValues::from_json(&json, "arms_grip_controls.json").unwrap();
    let export = export_task(&task, &values, &out).unwrap();
    let written = fnv1a64(&std::fs::read(&export.model_file).unwrap());
    assert_eq!(
        written,
        summary["generator"]["exported_model_fnv1a64"]
            .as_str()
            .unwrap(),
        "the export is not the file OpenSim ran: rerun tools/oracle/task_export.py"
    );

    // Run the moved folder's model with the settings of its ForwardTool setup.
    let moved = dir.join("moved");
    std::fs::rename(&out, &moved).unwrap();
    let model_file = moved.join(export.model_file.file_name().unwrap());
    let setup =
        std::fs::read_to_string(moved.join(export.setup_file.file_name().unwrap())).unwrap();
    let final_time = summary["run"]["final_time"].as_f64().unwrap();
    let sim = Simulator::from_file(&model_file).unwrap_or_else(|e| panic!("{e}"));
    let started = std::time::Instant::now();
    let traj = sim
        .forward()
        .initial_time(xml_number(&setup, "initial_time"))
        .final_time(final_time)
        .accuracy(xml_number(&setup, "integrator_error_tolerance"))
        .min_step(xml_number(&setup, "minimum_integrator_step_size"))
        .max_step(xml_number(&setup, "maximum_integrator_step_size"))
        .record_reactions(true)
        .run()
        .unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "arms_grip export: handsim {} steps in {:.1} s wall; OpenSim {} steps ({} s wall)",
        traj.stats().steps,
        started.elapsed().as_secs_f64(),
        summary["run"]["steps_taken"],
        summary["timing_not_reproducible"]["wall_time_s"]
    );

    // States: issue 4's bounds.
    let states = Table::from_storage(&traj.states_table().unwrap());
    let os_states = Table::read(&refdir.join("arms_grip.states.sto"));
    check_states("arms_grip export", &states, &os_states);

    // Contact records, forces and torques separately, within 1 %.
    let forces = Table::from_storage(&traj.forces_table().unwrap());
    let os_forces = Table::read(&refdir.join("arms_grip.forces.sto"));
    let osim = sim.osim();
    let contact: Vec<String> = osim
        .forces
        .iter()
        .filter(|f| matches!(f.kind, ForceKind::ElasticFoundation(_)))
        .map(|f| format!("{}.", f.name))
        .collect();
    for what in [".force.", ".torque."] {
        let (rel, label, scale) = check_columns(
            &format!("contact records ({what})"),
            &forces,
            &os_forces,
            |l| contact.iter().any(|p| l.starts_with(p.as_str())) && l.contains(what),
            0.01,
        );
        eprintln!("contact records {what}: worst {rel:.3e} of scale {scale:.3e} ({label})");
    }

    // Weld reaction on the dynamometer in thirdmc, and the two grip series.
    let thirdmc = sim.model().body_index("thirdmc").unwrap();
    let grip = task.outputs.iter().find(|o| o.name == "grip").unwrap();
    let squeeze = grip.components[0].1;
    let mut st = handsim::State::new(sim.model().clone()).unwrap();
    let mut weld_rows = Vec::new();
    let (mut weld_grip, mut contact_grip) = (Vec::new(), Vec::new());
    let skin_labels: Vec<[String; 3]> = GRIP_SKINS
        .iter()
        .filter_map(|g| geometry_body(osim, g))
        .flat_map(|body| {
            contact
                .iter()
                .map(move |p| ["X", "Y", "Z"].map(|a| format!("{p}{body}.force.{a}")))
        })
        .filter(|l| forces.labels.contains(&l[0]))
        .collect();
    assert!(!skin_labels.is_empty(), "no skin contact records");
    let contact_at = |table: &Table, k: usize, dir_g: [f64; 3]| -> f64 {
        skin_labels
            .iter()
            .filter_map(|l| {
                let js: Vec<usize> = l
                    .iter()
                    .filter_map(|x| table.labels.iter().position(|y| y == x))
                    .collect();
                (js.len() == 3)
                    .then(|| (0..3).map(|i| table.rows[k][js[i]] * dir_g[i]).sum::<f64>())
            })
            .sum()
    };
    let mut dirs_g = Vec::new();
    for (k, row) in traj.rows().iter().enumerate() {
        st.set_all_q(&row.q).unwrap();
        st.realize().unwrap();
        let r = st.body_transform(thirdmc).rotation; // R_G,thirdmc
        let load = traj.joint_reaction("dynamometer_weld", k).unwrap();
        let f_g = [load[3], load[4], load[5]];
        let f_b: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| r[i][j] * f_g[i]).sum());
        weld_grip.push((0..3).map(|i| f_b[i] * squeeze[i]).sum::<f64>());
        let d_g: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| r[i][j] * squeeze[j]).sum());
        contact_grip.push(contact_at(&forces, k, d_g));
        dirs_g.push(d_g);
        weld_rows.push(f_b.to_vec());
    }
    let times = traj.times();
    let weld = Table {
        labels: ["fx", "fy", "fz"]
            .map(|a| format!("dynamometer_weld_on_dynamometer_in_thirdmc_{a}"))
            .to_vec(),
        times: times.clone(),
        rows: weld_rows,
    };
    let os_reactions = Table::read(&refdir.join("arms_grip.reactions.sto"));
    let (rel, label, scale) = check_columns(
        "weld reaction",
        &weld,
        &os_reactions,
        |l| l.starts_with("dynamometer_weld_on_dynamometer_in_thirdmc_f"),
        0.01,
    );
    eprintln!("weld reaction: worst {rel:.3e} of scale {scale:.3e} N ({label})");
    let os_weld: Vec<f64> = (0..os_reactions.times.len())
        .map(|k| {
            (0..3)
                .map(|i| {
                    os_reactions.rows[k][os_reactions
                        .labels
                        .iter()
                        .position(|l| *l == weld.labels[i])
                        .unwrap()]
                        * squeeze[i]
                })
                .sum()
        })
        .collect();
    let (rel, ours, theirs) = check_series(
        "grip (weld)",
        (&times, &weld_grip),
        (&os_reactions.times, &os_weld),
        0.01,
    );
    eprintln!("grip (weld): max |Δ| {rel:.3e} of scale; mean {ours:.4} N vs OpenSim {theirs:.4} N");
    // OpenSim's contact grip with our squeeze direction in ground at its times (the rotations
    // agree to the coordinates' bound).
    let os_contact: Vec<f64> = os_forces
        .times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let d: [f64; 3] = std::array::from_fn(|i| {
                let ys: Vec<f64> = dirs_g.iter().map(|d| d[i]).collect();
                support::task_trajectory_check::interp(&times, &ys, t)
            });
            contact_at(&os_forces, k, d)
        })
        .collect();
    let (rel, ours, theirs) = check_series(
        "grip (contact)",
        (&times, &contact_grip),
        (&os_forces.times, &os_contact),
        0.01,
    );
    eprintln!(
        "grip (contact records · squeeze): max |Δ| {rel:.3e} of scale; mean {ours:.4} N vs \
         OpenSim {theirs:.4} N"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
