//! Broken legacy content gives located errors that say what is wrong (OpenSim 4.6 refuses the
//! same files; see `tests/reference/legacy/*.error.txt`, written by `tools/oracle/legacy.py`).

use std::path::Path;

use handsim_osim::{read, read_str, ErrorKind, ReadOptions};

#[test]
fn parent_body_naming_a_missing_body_is_a_located_error() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/legacy/bad_parent_body_30000.osim");
    let err = read(&path, &ReadOptions::default()).expect_err("the model is broken");
    let text = err.to_string();
    assert_eq!(err.kind, ErrorKind::Upgrade, "{text}");
    // <parent_body>humerus</parent_body> is on line 20 of the file.
    assert!(text.contains(":20:"), "{text}");
    assert!(
        text.contains("'humerus'") && text.contains("forearm"),
        "{text}"
    );
    // OpenSim refuses the same file for the same reason.
    let oracle = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference/legacy/bad_parent_body_30000.error.txt");
    let oracle = std::fs::read_to_string(oracle).expect("run tools/oracle/legacy.py");
    assert!(oracle.contains("bodyset/humerus"), "{oracle}");
}

#[test]
fn joint_without_parent_body_is_a_located_error() {
    let doc = "<OpenSimDocument Version=\"30000\">\n<Model name=\"m\"><BodySet><objects>\n\
               <Body name=\"ground\"><mass>0</mass></Body>\n\
               <Body name=\"b\"><mass>1</mass><Joint>\n<PinJoint name=\"j\"><location_in_parent>0 0 0</location_in_parent></PinJoint>\n\
               </Joint></Body></objects></BodySet></Model></OpenSimDocument>";
    let err = read_str(doc, "nopb.osim", &ReadOptions::default()).expect_err("no parent_body");
    let text = err.to_string();
    assert!(text.contains("nopb.osim:5:"), "{text}");
    assert!(text.contains("parent_body"), "{text}");
}

#[test]
fn pre_2_0_documents_are_rejected_naming_the_version() {
    for (doc, v) in [
        (
            "<OpenSimDocument Version=\"10600\"><Model name=\"m\"/></OpenSimDocument>",
            "10600",
        ),
        ("<Model name=\"m\"/>", "10500"),
    ] {
        let err = read_str(doc, "old.osim", &ReadOptions::default()).expect_err("too old");
        let text = err.to_string();
        assert!(text.contains(v) && text.contains("20000"), "{text}");
    }
}

#[test]
fn offsets_that_are_not_numbers_are_located_errors() {
    let doc = "<OpenSimDocument Version=\"30000\">\n<Model name=\"m\"><BodySet><objects>\n\
               <Body name=\"ground\"><mass>0</mass></Body>\n\
               <Body name=\"b\"><mass>1</mass><Joint><PinJoint name=\"j\"><parent_body>ground</parent_body>\n\
               <location_in_parent>0 zero 0</location_in_parent></PinJoint>\n\
               </Joint></Body></objects></BodySet></Model></OpenSimDocument>";
    let err = read_str(doc, "nan.osim", &ReadOptions::default()).expect_err("bad number");
    let text = err.to_string();
    assert!(
        text.contains("nan.osim:5:") && text.contains("location_in_parent"),
        "{text}"
    );
}
