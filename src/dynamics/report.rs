//! OpenSim-readable tables of a forward run: the states table (Manager's `getStatesTable`
//! labels: `/jointset/<joint>/<coord>/value|speed`, `/forceset/<muscle>/activation|fiber_length`)
//! and OpenSim's ForceReporter forces table (every force's values, labelled as OpenSim does).

use handsim_osim::Model as OsimModel;
use handsim_storage::{coordinate_speed_path, coordinate_value_path, Table};

use super::forward::{ForwardResult, ForwardRow};
use crate::forces::ForceSet;
use crate::Model;

/// The state labels in OpenSim's order: every coordinate's value and speed (coordinate order),
/// then the muscle states.
pub fn state_labels(osim: &OsimModel, model: &Model, forces: &ForceSet) -> Vec<String> {
    let mut labels = Vec::new();
    for c in model.coordinates() {
        let joint = &osim.joints[c.joint].name;
        labels.push(coordinate_value_path(joint, &c.name));
        labels.push(coordinate_speed_path(joint, &c.name));
    }
    labels.extend(forces.state_names().iter().cloned());
    labels
}

/// The values of `row` in [`state_labels`] order: each coordinate's value and speed, then the
/// muscle states.
pub fn state_values(row: &ForwardRow) -> Vec<f64> {
    let mut v = Vec::with_capacity(2 * row.q.len() + row.z.len());
    for (q, u) in row.q.iter().zip(&row.u) {
        v.push(*q);
        v.push(*u);
    }
    v.extend_from_slice(&row.z);
    v
}

/// The states table of `result` (radians, `inDegrees=no`).
pub fn states_table(
    osim: &OsimModel,
    model: &Model,
    forces: &ForceSet,
    result: &ForwardResult,
) -> Table {
    let mut t = Table::new("states", state_labels(osim, model, forces));
    for r in &result.rows {
        // Lengths match by construction.
        let _ = t.push_row(r.time, &state_values(r));
    }
    t
}

/// OpenSim's ForceReporter table of `result`: per recorded row every force's values in ForceSet
/// order ([`ForceSet::report_labels`]: muscle tendon forces, limit forces and their potential
/// energy, bushing loads, ...); empty if forces were not recorded.
pub fn forces_table(osim: &OsimModel, forces: &ForceSet, result: &ForwardResult) -> Table {
    let labels = forces.report_labels(osim);
    let n = labels.len();
    let mut t = Table::new("forces", labels);
    for r in &result.rows {
        if r.forces.len() == n {
            // Lengths checked.
            let _ = t.push_row(r.time, &r.forces);
        }
    }
    t
}
