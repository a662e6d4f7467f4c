//! Unit tests of the upgrade steps on tiny inline documents. Expected trees are written from
//! OpenSim's conversion code (`*::updateFromXMLNode`) and, where noted, checked against what
//! OpenSim 4.6 prints for our legacy models (`tests/reference/legacy/*.4x.osim`).

use super::*;
use crate::xml::parse;
use std::path::Path;

/// Parses `model_xml` (a `<Model>` element) and upgrades it from `version`.
fn up(model_xml: &str, version: u32) -> (Element, Vec<UpgradeNote>) {
    let mut m = parse(model_xml.as_bytes(), Path::new("t.osim"))
        .unwrap()
        .root;
    let notes = upgrade_model(&mut m, version).unwrap_or_else(|e| panic!("{e}"));
    (m, notes)
}

fn up_err(model_xml: &str, version: u32) -> UpgradeNote {
    let mut m = parse(model_xml.as_bytes(), Path::new("t.osim"))
        .unwrap()
        .root;
    upgrade_model(&mut m, version).expect_err("should fail")
}

/// Follows a `/`-separated chain of child tags (`tag` or `tag[name]`).
fn at<'a>(el: &'a Element, path: &str) -> &'a Element {
    let mut cur = el;
    for step in path.split('/') {
        let (tag, name) = match step.split_once('[') {
            Some((t, n)) => (t, Some(n.trim_end_matches(']'))),
            None => (step, None),
        };
        cur = cur
            .children
            .iter()
            .find(|c| c.name == tag && name.is_none_or(|n| c.name_attr() == n))
            .unwrap_or_else(|| panic!("no {step} under <{}> in {path}", cur.name));
    }
    cur
}

fn text<'a>(el: &'a Element, path: &str) -> &'a str {
    at(el, path).text.trim()
}

fn has(el: &Element, path: &str) -> bool {
    let (parent, last) = match path.rsplit_once('/') {
        Some((p, l)) => (at(el, p), l),
        None => (el, path),
    };
    let (tag, name) = match last.split_once('[') {
        Some((t, n)) => (t, Some(n.trim_end_matches(']'))),
        None => (last, None),
    };
    parent
        .children
        .iter()
        .any(|c| c.name == tag && name.is_none_or(|n| c.name_attr() == n))
}

const TWO_BODIES: &str = r#"<Model name="m"><BodySet><objects>
  <Body name="ground"><mass>0</mass><Joint/>
    <WrapObjectSet><objects><WrapSphere name="ws"><radius>0.1</radius></WrapSphere></objects></WrapObjectSet>
  </Body>
  <Body name="arm"><mass>2</mass>
    <inertia_xx>0.0123456789</inertia_xx><inertia_zz>3</inertia_zz><inertia_xy>-0.5</inertia_xy>
    <Joint><PinJoint name="shoulder"><parent_body>ground</parent_body>
      <location_in_parent>0 0.5 0</location_in_parent><orientation_in_parent>0.1 0 0</orientation_in_parent>
      <location>0 -0.0123456789 0</location><orientation>0 0 0</orientation>
      <CoordinateSet><objects><Coordinate name="q"><motion_type>rotational</motion_type><default_value>0.2</default_value></Coordinate></objects></CoordinateSet>
      <reverse>false</reverse>
    </PinJoint></Joint>
  </Body>
  <Body name="hand"><mass>1</mass>
    <Joint><WeldJoint name="wrist"><parent_body>arm</parent_body></WeldJoint></Joint>
  </Body>
</objects></BodySet></Model>"#;

#[test]
fn inertia_scalars_become_a_vec6_with_missing_moments_one() {
    // Missing inertia_yy → 1 (OpenSim's upgrade default), missing products → 0; numbers are
    // written with 6 significant digits as OpenSim's stream does.
    let (m, _) = up(TWO_BODIES, 30000);
    assert_eq!(
        text(&m, "BodySet/objects/Body[arm]/inertia"),
        "0.0123457 1 3 -0.5 0 0"
    );
    assert!(!has(&m, "BodySet/objects/Body[arm]/inertia_xx"));
    // A body without any scalar gets 1 1 1 0 0 0.
    assert_eq!(
        text(&m, "BodySet/objects/Body[hand]/inertia"),
        "1 1 1 0 0 0"
    );
}

#[test]
fn joints_move_out_of_bodies_and_ground_becomes_ground() {
    let (m, _) = up(TWO_BODIES, 30000);
    let tags: Vec<&str> = m.children.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(tags, ["Ground", "BodySet", "JointSet"]);
    assert_eq!(at(&m, "Ground").name_attr(), "ground");
    assert_eq!(
        text(&m, "Ground/WrapObjectSet/objects/WrapSphere[ws]/radius"),
        "0.1"
    );
    let bodies: Vec<&str> = at(&m, "BodySet/objects")
        .children
        .iter()
        .map(|b| b.name_attr())
        .collect();
    assert_eq!(bodies, ["arm", "hand"]);
    assert!(!has(&m, "BodySet/objects/Body[arm]/Joint"));
    let joints: Vec<&str> = at(&m, "JointSet/objects")
        .children
        .iter()
        .map(|j| j.name_attr())
        .collect();
    assert_eq!(joints, ["shoulder", "wrist"]);
}

#[test]
fn joint_offsets_become_offset_frames_always() {
    let (m, _) = up(TWO_BODIES, 30000);
    let j = at(&m, "JointSet/objects/PinJoint[shoulder]");
    assert_eq!(text(j, "socket_parent_frame"), "ground_offset");
    assert_eq!(text(j, "socket_child_frame"), "arm_offset");
    assert_eq!(
        text(j, "frames/PhysicalOffsetFrame[ground_offset]/socket_parent"),
        "../../../ground"
    );
    assert_eq!(
        text(j, "frames/PhysicalOffsetFrame[ground_offset]/translation"),
        "0 0.5 0"
    );
    assert_eq!(
        text(j, "frames/PhysicalOffsetFrame[ground_offset]/orientation"),
        "0.1 0 0"
    );
    assert_eq!(
        text(j, "frames/PhysicalOffsetFrame[arm_offset]/socket_parent"),
        "../../../bodyset/arm"
    );
    // 6 significant digits, as in OpenSim's print of finger3x_30000 (0.0123456789 → 0.0123457).
    assert_eq!(
        text(j, "frames/PhysicalOffsetFrame[arm_offset]/translation"),
        "0 -0.0123457 0"
    );
    for gone in [
        "location_in_parent",
        "orientation_in_parent",
        "location",
        "orientation",
        "reverse",
        "parent_body",
        "connectors",
        "CoordinateSet",
    ] {
        assert!(!has(j, gone), "{gone} left over");
    }
    assert_eq!(text(j, "coordinates/Coordinate[q]/default_value"), "0.2");
    assert!(!has(j, "coordinates/Coordinate[q]/motion_type"));
    // The weld has no offsets at all: both frames are still created, as identities.
    let w = at(&m, "JointSet/objects/WeldJoint[wrist]");
    assert_eq!(
        text(w, "frames/PhysicalOffsetFrame[arm_offset]/translation"),
        "0 0 0"
    );
    assert_eq!(
        text(w, "frames/PhysicalOffsetFrame[hand_offset]/orientation"),
        "0 0 0"
    );
    assert_eq!(text(w, "socket_parent_frame"), "arm_offset");
}

#[test]
fn reverse_true_swaps_parent_and_child_after_the_offsets() {
    let doc = TWO_BODIES.replace("<reverse>false</reverse>", "<reverse>true</reverse>");
    let (m, _) = up(&doc, 30000);
    let j = at(&m, "JointSet/objects/PinJoint[shoulder]");
    assert_eq!(text(j, "socket_parent_frame"), "arm_offset");
    assert_eq!(text(j, "socket_child_frame"), "ground_offset");
    // The frames keep their offsets: ground_offset is still 0.5 up in ground.
    assert_eq!(
        text(j, "frames/PhysicalOffsetFrame[ground_offset]/translation"),
        "0 0.5 0"
    );
}

#[test]
fn reverse_in_the_flat_socket_syntax_swaps_too() {
    let doc = r#"<Model name="m"><JointSet><objects><PinJoint name="j">
        <socket_parent_frame_connectee_name>a_offset</socket_parent_frame_connectee_name>
        <socket_child_frame_connectee_name>b_offset</socket_child_frame_connectee_name>
        <reverse>true</reverse></PinJoint></objects></JointSet></Model>"#;
    let (m, _) = up(doc, 30512);
    let j = at(&m, "JointSet/objects/PinJoint[j]");
    assert_eq!(text(j, "socket_parent_frame"), "b_offset");
    assert_eq!(text(j, "socket_child_frame"), "a_offset");
}

#[test]
fn missing_parent_body_is_a_located_error() {
    let doc = r#"<Model name="m"><BodySet><objects><Body name="a"><Joint>
<PinJoint name="j"><parent_body>nowhere</parent_body></PinJoint></Joint></Body></objects></BodySet></Model>"#;
    let e = up_err(doc, 30000);
    assert_eq!(e.pos.line, 2);
    assert!(
        e.message.contains("'nowhere'") && e.message.contains("PinJoint 'j'"),
        "{e}"
    );
}

const MUSCLE_3X: &str = r#"<Model name="m"><BodySet><objects>
  <Body name="ground"><mass>0</mass><Joint/></Body>
  <Body name="arm"><mass>1</mass><Joint><CustomJoint name="elbow"><parent_body>ground</parent_body>
    <CoordinateSet><objects><Coordinate name="flex"/></objects></CoordinateSet></CustomJoint></Joint></Body>
</objects></BodySet>
<ForceSet><objects>
  <Thelen2003Muscle name="m1"><isDisabled>true</isDisabled><min_control>0</min_control><max_control>1</max_control>
    <GeometryPath><PathPointSet><objects>
      <PathPoint name="p1"><location>0 0 0</location><body>ground</body></PathPoint>
      <ConditionalPathPoint name="p2"><location>0 1 0</location><body>arm</body><range>0 1</range><coordinate>flex</coordinate></ConditionalPathPoint>
      <MovingPathPoint name="p3"><body>arm</body><XAttachment><Constant><value>1</value></Constant></XAttachment><x_coordinate>flex</x_coordinate></MovingPathPoint>
      <PathPoint name="p4"><body>arm</body></PathPoint>
      <ConditionalPathPoint name="p5"><body>arm</body><coordinate>nosuch</coordinate></ConditionalPathPoint>
    </objects></PathPointSet>
    <PathWrapSet><objects><PathWrap><wrap_object>w</wrap_object></PathWrap><PathWrap><wrap_object>w2</wrap_object></PathWrap></objects></PathWrapSet></GeometryPath>
  </Thelen2003Muscle>
  <Millard2012EquilibriumMuscle name="m2"><min_control>0.02</min_control><max_control>0.9</max_control></Millard2012EquilibriumMuscle>
</objects></ForceSet></Model>"#;

#[test]
fn path_points_get_frame_and_coordinate_sockets() {
    let (m, _) = up(MUSCLE_3X, 20500);
    let pts = at(
        &m,
        "ForceSet/objects/Thelen2003Muscle[m1]/GeometryPath/PathPointSet/objects",
    );
    assert_eq!(text(pts, "PathPoint[p1]/socket_parent_frame"), "/ground");
    assert_eq!(
        text(pts, "ConditionalPathPoint[p2]/socket_parent_frame"),
        "/bodyset/arm"
    );
    assert_eq!(
        text(pts, "ConditionalPathPoint[p2]/socket_coordinate"),
        "/jointset/elbow/flex"
    );
    assert!(!has(pts, "ConditionalPathPoint[p2]/coordinate"));
    assert!(!has(pts, "ConditionalPathPoint[p2]/body"));
    // < 30000: XAttachment → x_location; all three coordinate sockets, empty when unnamed.
    assert_eq!(
        text(pts, "MovingPathPoint[p3]/x_location/Constant/value"),
        "1"
    );
    assert_eq!(
        text(pts, "MovingPathPoint[p3]/socket_x_coordinate"),
        "/jointset/elbow/flex"
    );
    assert_eq!(text(pts, "MovingPathPoint[p3]/socket_y_coordinate"), "");
    assert_eq!(text(pts, "MovingPathPoint[p3]/socket_z_coordinate"), "");
    // A coordinate OpenSim cannot find keeps its bare name (the reader reports it).
    assert_eq!(
        text(pts, "ConditionalPathPoint[p5]/socket_coordinate"),
        "nosuch"
    );
}

#[test]
fn forces_muscles_and_names() {
    let (m, _) = up(MUSCLE_3X, 30000);
    let m1 = at(&m, "ForceSet/objects/Thelen2003Muscle[m1]");
    assert_eq!(text(m1, "appliesForce"), "false");
    assert!(!has(m1, "isDisabled"));
    // 30513: exactly 0 / 1 are dropped so the muscle's defaults apply; other values stay.
    assert!(!has(m1, "min_control") && !has(m1, "max_control"));
    let m2 = at(&m, "ForceSet/objects/Millard2012EquilibriumMuscle[m2]");
    assert_eq!(text(m2, "min_control"), "0.02");
    assert_eq!(text(m2, "max_control"), "0.9");
    // 40500: the path is named "path"; nameless components are named after their type.
    assert_eq!(at(m1, "GeometryPath").name_attr(), "path");
    let wraps: Vec<&str> = at(m1, "GeometryPath/PathWrapSet/objects")
        .children
        .iter()
        .map(|w| w.name_attr())
        .collect();
    // Duplicates are renamed as OpenSim does at finalize: the first keeps the name.
    assert_eq!(wraps, ["pathwrap", "pathwrap_0"]);
    assert_eq!(at(&m, "ForceSet").name_attr(), "forceset");
}

#[test]
fn muscles_of_2_x_get_a_geometry_path() {
    let doc = r#"<Model name="m"><ActuatorSet name=""><objects>
      <Schutte1993Muscle name="s"><MusclePointSet name=""><objects>
        <MusclePoint name="a"><body>ground</body></MusclePoint>
        <MuscleViaPoint name="b"><body>ground</body><coordinates>q</coordinates></MuscleViaPoint>
      </objects></MusclePointSet>
      <MuscleWrapSet><objects><MuscleWrap name="w"/></objects></MuscleWrapSet>
      <pennation_angle>0.1</pennation_angle></Schutte1993Muscle>
    </objects></ActuatorSet></Model>"#;
    let (m, _) = up(doc, 20001);
    let s = at(&m, "ForceSet/objects/Schutte1993Muscle_Deprecated[s]");
    assert_eq!(text(s, "pennation_angle_at_optimal"), "0.1");
    let p = at(s, "GeometryPath");
    assert_eq!(p.name_attr(), "path");
    assert_eq!(
        text(p, "PathPointSet/objects/PathPoint[a]/socket_parent_frame"),
        "/ground"
    );
    // ≤ 20001: a via point's `coordinates` is its `coordinate` (here not found → bare name).
    assert_eq!(
        text(
            p,
            "PathPointSet/objects/ConditionalPathPoint[b]/socket_coordinate"
        ),
        "q"
    );
    assert!(has(p, "PathWrapSet/objects/PathWrap"));
    assert!(!has(s, "MusclePointSet") && !has(s, "PathPointSet"));
}

#[test]
fn is_disabled_inverts_into_the_4x_flags() {
    let doc = r#"<Model name="m">
      <ConstraintSet><objects><CoordinateCouplerConstraint name="c"><isDisabled>true</isDisabled></CoordinateCouplerConstraint></objects></ConstraintSet>
      <ForceSet><objects><CoordinateLimitForce name="f"><isDisabled>FALSE</isDisabled></CoordinateLimitForce>
        <CoordinateActuator name="a"><isDisabled>maybe</isDisabled></CoordinateActuator></objects></ForceSet>
      <ControllerSet><objects><PrescribedController name="p"><isDisabled>true</isDisabled></PrescribedController></objects></ControllerSet>
      <ProbeSet><objects><SystemEnergyProbe name="e"><isDisabled>1</isDisabled></SystemEnergyProbe></objects></ProbeSet>
    </Model>"#;
    let (m, notes) = up(doc, 30000);
    assert_eq!(
        text(
            &m,
            "ConstraintSet/objects/CoordinateCouplerConstraint/isEnforced"
        ),
        "false"
    );
    assert_eq!(
        text(&m, "ForceSet/objects/CoordinateLimitForce/appliesForce"),
        "true"
    );
    assert_eq!(
        text(&m, "ForceSet/objects/CoordinateActuator/appliesForce"),
        "true"
    );
    assert_eq!(
        text(&m, "ControllerSet/objects/PrescribedController/enabled"),
        "false"
    );
    assert_eq!(
        text(&m, "ProbeSet/objects/SystemEnergyProbe/enabled"),
        "false"
    );
    assert!(
        notes.iter().any(|n| n.message.contains("'maybe'")),
        "{notes:?}"
    );
}

#[test]
fn contact_geometry_linkers_and_body_pairs() {
    let doc = r#"<Model name="m">
      <ConstraintSet><objects>
        <WeldConstraint name="w"><body_1>a</body_1><location_body_1>0 0 0</location_body_1>
          <body_2>b</body_2><location_body_2>0 0.1 0</location_body_2></WeldConstraint>
        <PointConstraint name="p"><body_1>ground</body_1><body_2>b</body_2><location_body_2>1 2 3</location_body_2></PointConstraint>
      </objects></ConstraintSet>
      <ContactGeometrySet><objects><ContactSphere name="s"><body_name>ground</body_name><radius>1</radius></ContactSphere>
        <ContactMesh name="cm"><body_name>b</body_name></ContactMesh></objects></ContactGeometrySet>
    </Model>"#;
    let (m, _) = up(doc, 30000);
    let w = at(&m, "ConstraintSet/objects/WeldConstraint[w]");
    // Identity side: the body itself; offset side: a new `<body>_offset` frame.
    assert_eq!(text(w, "socket_frame1"), "/bodyset/a");
    assert_eq!(text(w, "socket_frame2"), "b_offset");
    assert_eq!(
        text(w, "frames/PhysicalOffsetFrame[b_offset]/socket_parent"),
        "../../../bodyset/b"
    );
    assert_eq!(
        text(w, "frames/PhysicalOffsetFrame[b_offset]/translation"),
        "0 0.1 0"
    );
    assert!(!has(w, "frames/PhysicalOffsetFrame[a_offset]"));
    let p = at(&m, "ConstraintSet/objects/PointConstraint[p]");
    assert_eq!(text(p, "socket_body_1"), "/ground");
    assert_eq!(text(p, "socket_body_2"), "/bodyset/b");
    assert_eq!(text(p, "location_body_2"), "1 2 3");
    assert_eq!(
        text(&m, "ContactGeometrySet/objects/ContactSphere/socket_frame"),
        "/ground"
    );
    assert_eq!(
        text(&m, "ContactGeometrySet/objects/ContactMesh/socket_frame"),
        "/bodyset/b"
    );
}

#[test]
fn connector_syntaxes_of_4_0_betas() {
    // 30505: <connectors>; 30509: connector_*_connectee_name; 30515: socket_*_connectee_name.
    for (v, body) in [
        (30505, "<connectors><Connector_PhysicalFrame_ name=\"parent\"><connectee_name>../b</connectee_name></Connector_PhysicalFrame_></connectors>"),
        (30509, "<connector_parent_connectee_name>../b</connector_parent_connectee_name>"),
        (30515, "<socket_parent_connectee_name>../b</socket_parent_connectee_name>"),
        (30517, "<socket_parent>../b</socket_parent>"),
    ] {
        let doc = format!("<Model name=\"m\"><components><PhysicalOffsetFrame name=\"f\">{body}</PhysicalOffsetFrame></components></Model>");
        let (m, _) = up(&doc, v);
        assert_eq!(text(&m, "components/PhysicalOffsetFrame/socket_parent"), "../b", "version {v}");
    }
}

#[test]
fn frame_set_moves_into_components() {
    let doc = r#"<Model name="m"><FrameSet><objects><PhysicalOffsetFrame name="f"><socket_parent>/ground</socket_parent></PhysicalOffsetFrame></objects></FrameSet></Model>"#;
    let (m, _) = up(doc, 30511);
    assert!(!has(&m, "FrameSet"));
    assert_eq!(
        text(&m, "components/PhysicalOffsetFrame[f]/socket_parent"),
        "/ground"
    );
}

#[test]
fn type_renames_and_whitespace_names() {
    let doc = r#"<Model name="my model"><ForceSet><objects>
      <GeneralizedForce name="g"/><Torque name="t"/><Force name="f"/>
      <CoordinateLimitForce name=" lim it "/></objects></ForceSet>
      <ConstraintSet><objects><CoordinateCouplerConstraint name="c"><coupled_coordinates_function><natCubicSpline/></coupled_coordinates_function></CoordinateCouplerConstraint></objects></ConstraintSet></Model>"#;
    let (m, notes) = up(doc, 30000);
    let tags: Vec<&str> = at(&m, "ForceSet/objects")
        .children
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(
        tags,
        [
            "CoordinateActuator",
            "TorqueActuator",
            "PointActuator",
            "CoordinateLimitForce"
        ]
    );
    assert_eq!(m.name_attr(), "mymodel");
    assert!(has(&m, "ForceSet/objects/CoordinateLimitForce[limit]"));
    assert!(has(
        &m,
        "ConstraintSet/objects/CoordinateCouplerConstraint/coupled_coordinates_function/SimmSpline"
    ));
    assert_eq!(notes.len(), 2, "{notes:?}");
}

#[test]
fn defaults_fill_only_what_an_object_lacks() {
    let doc = r#"<Model name="m">
      <defaults>
        <CoordinateLimitForce name="default"><transition>4</transition><upper_limit>10</upper_limit><isDisabled>true</isDisabled></CoordinateLimitForce>
        <MusclePoint name="default"><location>9 9 9</location></MusclePoint>
        <TransformAxis name="default"><function><Constant><value>7</value></Constant></function><axis>0 1 0</axis></TransformAxis>
        <CoordinateLimitForce name="second"><transition>99</transition></CoordinateLimitForce>
      </defaults>
      <BodySet><objects><Body name="b"><Joint><CustomJoint name="j"><parent_body>ground</parent_body><SpatialTransform>
        <TransformAxis name="rotation1"><Constant name="function"><value>1</value></Constant></TransformAxis>
      </SpatialTransform></CustomJoint></Joint></Body></objects></BodySet>
      <ForceSet><objects>
        <CoordinateLimitForce name="a"><upper_limit>20</upper_limit></CoordinateLimitForce>
        <CoordinateLimitForce name="b"><isDisabled>false</isDisabled></CoordinateLimitForce>
        <Thelen2003Muscle name="t"><GeometryPath><PathPointSet><objects><MusclePoint name="p"><body>ground</body></MusclePoint></objects></PathPointSet></GeometryPath></Thelen2003Muscle>
      </objects></ForceSet></Model>"#;
    let (m, notes) = up(doc, 30000);
    let a = at(&m, "ForceSet/objects/CoordinateLimitForce[a]");
    assert_eq!(text(a, "upper_limit"), "20");
    assert_eq!(text(a, "transition"), "4");
    // The default's isDisabled was upgraded too: a inherits appliesForce=false, b keeps its own.
    assert_eq!(text(a, "appliesForce"), "false");
    let b = at(&m, "ForceSet/objects/CoordinateLimitForce[b]");
    assert_eq!(text(b, "appliesForce"), "true");
    assert_eq!(text(b, "upper_limit"), "10");
    assert_eq!(
        b.children.iter().filter(|c| c.name == "transition").count(),
        1
    );
    // A default under an old type name is never found by OpenSim.
    let p = at(
        &m,
        "ForceSet/objects/Thelen2003Muscle/GeometryPath/PathPointSet/objects/PathPoint[p]",
    );
    assert!(!has(p, "location"));
    // `<Constant name="function">` is the function property: no `<function>` is added.
    let ax = at(
        &m,
        "JointSet/objects/CustomJoint/SpatialTransform/TransformAxis[rotation1]",
    );
    assert!(!has(ax, "function"));
    assert_eq!(text(ax, "axis"), "0 1 0");
    assert!(!has(&m, "defaults"));
    assert_eq!(notes.len(), 2, "{notes:?}");
}

#[test]
fn defaults_apply_in_current_documents_too() {
    // OpenSim prints the <defaults> block back and omits values that came from it.
    let doc = r#"<Model name="m"><defaults><Body name="default"><mass>0.5</mass></Body></defaults>
      <BodySet><objects><Body name="b"><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet></Model>"#;
    let (m, _) = up(doc, 40600);
    assert_eq!(text(&m, "BodySet/objects/Body[b]/mass"), "0.5");
    assert_eq!(text(&m, "BodySet/objects/Body[b]/inertia"), "1 1 1 0 0 0");
}

#[test]
fn current_documents_without_defaults_are_untouched() {
    let doc = r#"<Model name="a b"><ForceSet><objects><Force name="x"><isDisabled>true</isDisabled></Force></objects></ForceSet></Model>"#;
    let original = parse(doc.as_bytes(), Path::new("t.osim")).unwrap().root;
    let (m, notes) = up(doc, 40600);
    assert_eq!(m, original);
    assert!(notes.is_empty());
}

#[test]
fn geometry_path_named_path_below_40500() {
    let doc = r#"<Model name="m"><ForceSet><objects><PathActuator name="a"><GeometryPath name="geometrypath"/></PathActuator>
      <Ligament name="l"><GeometryPath/></Ligament></objects></ForceSet></Model>"#;
    let (m, _) = up(doc, 40000);
    assert_eq!(
        at(&m, "ForceSet/objects/PathActuator/GeometryPath").name_attr(),
        "path"
    );
    assert_eq!(
        at(&m, "ForceSet/objects/Ligament/GeometryPath").name_attr(),
        "path"
    );
    // 4.0 files are not 3.x: nothing else changes (no names are invented, for instance).
    let (m, _) = up(
        r#"<Model name="m"><ForceSet><objects><PathActuator name="a"/></objects></ForceSet></Model>"#,
        40000,
    );
    assert!(at(&m, "ForceSet").attr("name").is_none());
}

#[test]
fn actuator_lists_become_socket_actuators() {
    let doc = r#"<Model name="m"><ForceSet><objects>
      <CoordinateActuator name="a"/><CoordinateLimitForce name="clf"/><Millard2012EquilibriumMuscle name="m"/>
    </objects></ForceSet><ControllerSet><objects>
      <PrescribedController name="p1"><actuator_list>m a</actuator_list></PrescribedController>
      <PrescribedController name="p2"><actuator_list>all</actuator_list></PrescribedController>
      <ToyReflexController name="r"><actuator_list>a ghost</actuator_list></ToyReflexController>
    </objects></ControllerSet></Model>"#;
    let (m, notes) = up(doc, 40000);
    let c = at(&m, "ControllerSet/objects");
    assert_eq!(
        text(c, "PrescribedController[p1]/socket_actuators"),
        "/forceset/m /forceset/a"
    );
    assert_eq!(
        text(c, "PrescribedController[p2]/socket_actuators"),
        "/forceset/a /forceset/m"
    );
    assert_eq!(
        text(c, "ToyReflexController[r]/socket_actuators"),
        "/forceset/a"
    );
    assert!(
        notes.iter().any(|n| n.message.contains("'ghost'")),
        "{notes:?}"
    );
    // A PrescribedController naming a missing actuator fails in OpenSim: here too.
    let bad = doc.replace(
        "<actuator_list>m a</actuator_list>",
        "<actuator_list>m ghost</actuator_list>",
    );
    let e = up_err(&bad, 40000);
    assert!(
        e.message.contains("'ghost'") && e.message.contains("p1"),
        "{e}"
    );
}

#[test]
fn versions_before_2_0_are_rejected() {
    let e = up_err(r#"<Model name="m"/>"#, 10600);
    assert!(
        e.message.contains("10600") && e.message.contains("20000"),
        "{e}"
    );
}

#[test]
fn dynamics_engine_wrapper_is_lifted_with_a_warning() {
    let doc = r#"<Model name="m"><DynamicsEngine><SimbodyEngine><BodySet><objects/></BodySet></SimbodyEngine></DynamicsEngine></Model>"#;
    let (m, notes) = up(doc, 20000);
    assert!(has(&m, "BodySet") && !has(&m, "DynamicsEngine"));
    assert_eq!(notes.len(), 1);
}

#[test]
fn markers_and_prescribed_forces() {
    let doc = r#"<Model name="m"><MarkerSet><objects><Marker name="k"><body>b</body><location>1 2 3</location></Marker></objects></MarkerSet>
      <ForceSet><objects><PrescribedForce name="pf"><body>ground</body></PrescribedForce></objects></ForceSet></Model>"#;
    let (m, _) = up(doc, 30000);
    assert_eq!(
        text(&m, "MarkerSet/objects/Marker/socket_parent_frame"),
        "/bodyset/b"
    );
    assert_eq!(
        text(&m, "ForceSet/objects/PrescribedForce/socket_frame"),
        "/ground"
    );
}

#[test]
fn contact_parameter_geometry_names_are_kept() {
    // Regression: the 4.0-beta `<geometry>` list of components must not swallow the
    // `<geometry>` name list of HuntCrossleyForce contact parameters (found on OpenSim's
    // WalkerModel.osim, Version 30000).
    let doc = r#"<Model name="m"><ForceSet><objects><HuntCrossleyForce name="h">
      <HuntCrossleyForce::ContactParametersSet name="contact_parameters"><objects>
        <HuntCrossleyForce::ContactParameters><geometry>a b</geometry></HuntCrossleyForce::ContactParameters>
      </objects></HuntCrossleyForce::ContactParametersSet></HuntCrossleyForce></objects></ForceSet></Model>"#;
    let (m, _) = up(doc, 30000);
    assert_eq!(
        text(
            &m,
            "ForceSet/objects/HuntCrossleyForce/HuntCrossleyForce::ContactParametersSet/objects/HuntCrossleyForce::ContactParameters/geometry"
        ),
        "a b"
    );
}
