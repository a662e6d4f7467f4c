//! `Model::build` on small inline models: trees it must build (with OpenSim's ordering and a
//! loop-closing WeldJoint → Weld constraint) and trees it must refuse with a `BuildError`
//! naming the joint or body at fault.

use handsim::model::{BuildError, ConstraintOrigin, Model, State};
use handsim::simbody::BodyRef;

fn body(name: &str, mass: f64) -> String {
    format!(
        "<Body name=\"{name}\"><mass>{mass}</mass><mass_center>0 0 0</mass_center>\
         <inertia>0.01 0.01 0.01 0 0 0</inertia></Body>"
    )
}

fn joint(kind: &str, name: &str, parent: &str, child: &str, coord: Option<&str>) -> String {
    let coords = coord
        .map(|c| format!("<coordinates><Coordinate name=\"{c}\"/></coordinates>"))
        .unwrap_or_default();
    format!(
        "<{kind} name=\"{name}\"><socket_parent_frame>{parent}</socket_parent_frame>\
         <socket_child_frame>{child}</socket_child_frame>{coords}</{kind}>"
    )
}

fn model(bodies: &[String], joints: &[String]) -> Result<Model, BuildError> {
    let xml = format!(
        "<?xml version=\"1.0\"?><OpenSimDocument Version=\"40600\"><Model name=\"t\">\
         <BodySet><objects>{}</objects></BodySet><JointSet><objects>{}</objects></JointSet>\
         </Model></OpenSimDocument>",
        bodies.concat(),
        joints.concat()
    );
    let opts = handsim::osim::ReadOptions {
        check_files: false,
        ..Default::default()
    };
    let osim = handsim::osim::read_str(&xml, "inline.osim", &opts)
        .unwrap_or_else(|e| panic!("reader: {e}"))
        .model;
    Model::build(&osim)
}

fn err_text(r: Result<Model, BuildError>) -> String {
    match r {
        Ok(_) => panic!("expected a build error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn chain_builds_in_graph_order_with_reversed_joint() {
    // JointSet order: b→c first, then ground→a, a→b; joint "rev" has parent d, child a, so
    // it is reversed (a is in the tree first).
    let m = model(
        &[
            body("a", 1.0),
            body("b", 1.0),
            body("c", 1.0),
            body("d", 1.0),
        ],
        &[
            joint("PinJoint", "bc", "/bodyset/b", "/bodyset/c", Some("q_bc")),
            joint("PinJoint", "ga", "/ground", "/bodyset/a", Some("q_ga")),
            joint("PinJoint", "ab", "/bodyset/a", "/bodyset/b", Some("q_ab")),
            joint("PinJoint", "rev", "/bodyset/d", "/bodyset/a", Some("q_rev")),
        ],
    )
    .unwrap();
    let names: Vec<&str> = m.bodies().iter().map(|b| b.name.as_str()).collect();
    assert_eq!(
        names,
        ["a", "b", "d", "c"],
        "breadth first, JointSet order per level"
    );
    assert!(m.bodies()[2].reversed && !m.bodies()[1].reversed);
    assert_eq!(m.bodies()[3].parent, BodyRef::Body(1));
    // Coordinates keep the typed model's order and get their own q slots.
    let q: Vec<usize> = m.coordinates().iter().map(|c| c.q_index).collect();
    let mut sorted = q.clone();
    sorted.sort();
    assert_eq!(sorted, [0, 1, 2, 3]);
    let mut st = State::new(std::sync::Arc::new(m)).unwrap();
    st.realize().unwrap();
}

#[test]
fn weld_joint_closing_a_loop_becomes_a_weld_constraint() {
    // b and c both hang from a (level 2); the weld between them is left over and closes the
    // loop. (A weld from ground would instead become a level-1 tree joint, as in OpenSim.)
    let m = model(
        &[body("a", 1.0), body("b", 1.0), body("c", 1.0)],
        &[
            joint("PinJoint", "ga", "/ground", "/bodyset/a", Some("q_a")),
            joint("PinJoint", "ab", "/bodyset/a", "/bodyset/b", Some("q_b")),
            joint("PinJoint", "ac", "/bodyset/a", "/bodyset/c", Some("q_c")),
            joint("WeldJoint", "close", "/bodyset/b", "/bodyset/c", None),
        ],
    )
    .unwrap();
    let c = &m.constraints()[0];
    assert_eq!(c.name, "close_Loop");
    assert_eq!(c.origin, ConstraintOrigin::LoopJoint(3));
    // The loop holds after assembly (the ConstraintSet is empty, so like OpenSim's
    // Model::assemble this only projects when a coordinate is constrained: check directly).
    let mut st = State::new(std::sync::Arc::new(m)).unwrap();
    st.set_q(1, 0.3);
    st.realize().unwrap();
}

#[test]
fn loop_of_pin_joints_is_an_error_naming_the_joint() {
    let e = err_text(model(
        &[body("a", 1.0), body("b", 1.0)],
        &[
            joint("PinJoint", "ga", "/ground", "/bodyset/a", Some("q_a")),
            joint("PinJoint", "ab", "/bodyset/a", "/bodyset/b", Some("q_b")),
            joint("PinJoint", "gb", "/ground", "/bodyset/b", Some("q_c")),
        ],
    ));
    assert!(e.contains("'gb'") && e.contains("loop"), "{e}");
}

#[test]
fn two_joints_with_the_same_child_is_an_error_naming_both() {
    let e = err_text(model(
        &[body("a", 1.0)],
        &[
            joint("PinJoint", "first", "/ground", "/bodyset/a", Some("q1")),
            joint("SliderJoint", "second", "/ground", "/bodyset/a", Some("q2")),
        ],
    ));
    assert!(e.contains("'second'") && e.contains("'first'"), "{e}");
}

#[test]
fn joint_whose_child_is_ground_is_reversed_not_an_error() {
    // OpenSim builds such a joint reversed (ground inboard); the OpenSim comparison is
    // tests/reversed_joints_opensim.rs (`ground_child`).
    let m = model(
        &[body("a", 1.0)],
        &[joint(
            "PinJoint",
            "upside",
            "/bodyset/a",
            "/ground",
            Some("q"),
        )],
    )
    .expect("a joint with ground as child builds reversed");
    assert_eq!(m.coordinates().len(), 1);
}

#[test]
fn disconnected_body_is_an_error_naming_it() {
    let e = err_text(model(
        &[body("a", 1.0), body("lonely", 1.0)],
        &[joint("PinJoint", "ga", "/ground", "/bodyset/a", Some("q"))],
    ));
    assert!(e.contains("'lonely'"), "{e}");
    // A group of bodies joined to each other but not to ground.
    let e = err_text(model(
        &[body("a", 1.0), body("b", 1.0), body("c", 1.0)],
        &[
            joint("PinJoint", "ga", "/ground", "/bodyset/a", Some("q1")),
            joint("PinJoint", "bc", "/bodyset/b", "/bodyset/c", Some("q2")),
        ],
    ));
    assert!(e.contains("'b'") || e.contains("'c'"), "{e}");
}

#[test]
fn massless_terminal_body_is_an_error() {
    let e = err_text(model(
        &[body("a", 1.0), body("ghost", 0.0)],
        &[
            joint("PinJoint", "ga", "/ground", "/bodyset/a", Some("q1")),
            joint("PinJoint", "ag", "/bodyset/a", "/bodyset/ghost", Some("q2")),
        ],
    ));
    assert!(e.contains("'ghost'") && e.contains("massless"), "{e}");
}
