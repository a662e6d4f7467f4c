//! The forward-dynamics conformance check shared by the muscle tests (`muscle_forward_opensim`,
//! `thelen_forward_opensim`): one OpenSim reference variant (as written by
//! `tools/oracle/muscle_forward.py`'s `run_variant`) against a prepared handsim run.
//!
//! 1. **Equations** — at every state OpenSim recorded, q̇, u̇ and the muscle-state rates equal
//!    OpenSim's to 1e-9 relative (+1e-9 absolute), and every muscle output (tendon, active,
//!    passive fibre force, fibre length and velocity, activation, path length) likewise.
//! 2. **Trajectory** — handsim's own run, interpolated at OpenSim's row times, within 1e-4 of
//!    each state's range (+1e-9 absolute); step counts within 10 %.

use handsim::dynamics::report::{state_labels, state_values};
use handsim::dynamics::{InitialState, PreparedRun};
use handsim_testdata::nums;
use serde_json::Value;

fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= abs + rel * a.abs().max(b.abs())
}

/// Cubic Lagrange interpolation of `ys` (sampled at increasing `ts`) at `t`.
fn interpolate(ts: &[f64], ys: &[f64], t: f64) -> f64 {
    let n = ts.len();
    let k = ts.partition_point(|&x| x < t).clamp(1, n - 1);
    let lo = k.saturating_sub(2).min(n.saturating_sub(4));
    let hi = (lo + 4).min(n);
    let mut sum = 0.0;
    for i in lo..hi {
        let mut w = 1.0;
        for j in lo..hi {
            if i != j {
                w *= (t - ts[j]) / (ts[i] - ts[j]);
            }
        }
        sum += w * ys[i];
    }
    sum
}

/// Checks variant `name` (its reference `v`) against `run`; panics on the first mismatch and
/// prints the worst errors.
pub fn check_variant(name: &str, v: &Value, run: &PreparedRun) {
    let coords = run.model.coordinates();
    let labels = state_labels(&run.osim, &run.model, &run.forces);
    let os_labels: Vec<String> = v["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        {
            let mut a = labels.clone();
            a.sort();
            a
        },
        {
            let mut b = os_labels.clone();
            b.sort();
            b
        },
        "{name}: state variables"
    );
    let col = |l: &str| os_labels.iter().position(|x| x == l).unwrap();
    let times = nums(&v["times"]);
    let rows: Vec<Vec<f64>> = v["states"].as_array().unwrap().iter().map(nums).collect();

    // ---- 1. equations at OpenSim's states ---------------------------------------------
    let d_labels: Vec<&str> = v["derivative_labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    let mut worst_d = (0.0f64, String::new());
    let mut worst_m = (0.0f64, String::new());
    for (k, row) in rows.iter().enumerate() {
        let mut st: InitialState = run.initial.clone();
        st.time = times[k];
        for c in coords {
            let joint = &run.osim.joints[c.joint].name;
            st.q[c.q_index] = row[col(&format!("/jointset/{joint}/{}/value", c.name))];
            st.u[c.u_index] = row[col(&format!("/jointset/{joint}/{}/speed", c.name))];
        }
        for (i, n) in run.forces.state_names().iter().enumerate() {
            st.z[i] = row[col(n)];
        }
        let d = run.forward.derivatives(&st, &run.controls).unwrap();
        let os_d = nums(&v["derivatives"][k]);
        for (j, l) in d_labels.iter().enumerate() {
            let ours = if let Some(c) = coords
                .iter()
                .find(|c| l.ends_with(&format!("/{}/value", c.name)))
            {
                d.qdot[c.q_index]
            } else if let Some(c) = coords
                .iter()
                .find(|c| l.ends_with(&format!("/{}/speed", c.name)))
            {
                d.udot[c.u_index]
            } else {
                let i = run
                    .forces
                    .state_names()
                    .iter()
                    .position(|n| n == l)
                    .unwrap();
                d.zdot[i]
            };
            let err = (ours - os_d[j]).abs() / os_d[j].abs().max(1.0);
            if err > worst_d.0 {
                worst_d = (err, format!("d/dt {l} at row {k}"));
            }
            assert!(
                close(ours, os_d[j], 1e-9, 1e-9),
                "{name}: d/dt {l} at OpenSim row {k} (t = {} s): handsim {ours}, OpenSim {}",
                times[k],
                os_d[j]
            );
        }
        // muscle outputs at that state: one recorded evaluation (a reference with an empty
        // `muscles` object records none: OpenSim cannot report them for Delp1990)
        let ws_outputs = run.forward.muscle_outputs(&st, &run.controls).unwrap();
        let recorded = v["muscles"].as_object().is_none_or(|o| !o.is_empty());
        for (mi, m) in run.forces.muscles().iter().enumerate() {
            if !recorded {
                break;
            }
            let o = &v["muscles"][&m.name];
            let r = ws_outputs[mi];
            for (key, ours) in [
                ("tendon_force", r.tendon_force),
                ("active_fiber_force", r.active_fiber_force),
                ("passive_fiber_force", r.passive_fiber_force),
                ("fiber_length", r.fiber_length),
                ("fiber_velocity", r.fiber_velocity),
                ("activation", r.activation),
                ("length", r.path_length),
            ] {
                let os = o[key][k].as_f64().unwrap();
                let err = (ours - os).abs() / os.abs().max(1.0);
                if err > worst_m.0 {
                    worst_m = (err, format!("{} {key} at row {k}", m.name));
                }
                assert!(
                    close(ours, os, 1e-9, 1e-9),
                    "{name}: {} {key} at OpenSim row {k}: handsim {ours}, OpenSim {os}",
                    m.name
                );
            }
        }
    }

    // ---- 2. trajectory ----------------------------------------------------------------
    let result = run
        .forward
        .run(&run.initial, &run.controls, &run.options, &mut |_| {})
        .unwrap();
    let (ours_steps, os_steps) = (result.rows.len() - 1, times.len() - 1);
    assert!(
        (ours_steps as f64 - os_steps as f64).abs() <= 0.1 * os_steps as f64,
        "{name}: handsim took {ours_steps} steps, OpenSim {os_steps}"
    );
    let ts: Vec<f64> = result.rows.iter().map(|r| r.time).collect();
    let mut worst_traj = (0.0f64, String::new());
    for (li, l) in labels.iter().enumerate() {
        let series: Vec<f64> = result.rows.iter().map(|r| state_values(r)[li]).collect();
        let j = col(l);
        let os: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        let range = os.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - os.iter().cloned().fold(f64::INFINITY, f64::min);
        for (k, &t) in times.iter().enumerate() {
            let ours = interpolate(&ts, &series, t);
            let err = (ours - os[k]).abs() / range.max(1e-12);
            if err > worst_traj.0 {
                worst_traj = (err, format!("{l} at t = {t} s"));
            }
            assert!(
                (ours - os[k]).abs() <= 1e-9 + 1e-4 * range,
                "{name}: {l} at t = {t} s: handsim {ours}, OpenSim {} (range {range})",
                os[k]
            );
        }
    }
    eprintln!(
        "{name}: steps handsim {ours_steps} / OpenSim {os_steps}; worst derivative {:e} \
         rel ({}); worst muscle output {:e} rel ({}); worst trajectory {:e} of range ({})",
        worst_d.0, worst_d.1, worst_m.0, worst_m.1, worst_traj.0, worst_traj.1
    );
    eprintln!(
        "{name}: steps handsim {ours_steps} / OpenSim {os_steps}; worst derivative {:e} \
         rel ({}); worst muscle output {:e} rel ({}); worst trajectory {:e} of range ({})",
        worst_d.0, worst_d.1, worst_m.0, worst_m.1, worst_traj.0, worst_traj.1
    );
}
