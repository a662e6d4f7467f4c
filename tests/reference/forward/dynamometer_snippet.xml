<?xml version="1.0" encoding="UTF-8"?>
<!--
handsim model patch for the ARMS hand model (arms/Hand_Wrist_Model_for_development.osim): the grip
task's dynamometer, the pinch task's thumb-tip weld, and a small massive probe. Used by
tools/oracle/forward_reactions.py (reference reaction loads, tests/reference/forward/reactions.json).

How to apply (plain text, no XML rewrite; a Rust test does the same):
  for each section S in BodySet, JointSet, ConstraintSet (in that order):
    inner = the text between "<S>" and "</S>" of this file (first occurrence of each);
    in the model text, end = position of the first "</S>";
    pos = position of the last "</objects>" before end (the closing tag of S's <objects> list;
          earlier "</objects>" belong to nested sets such as a body's WrapObjectSet);
    insert inner at pos (i.e. the new objects become the last entries of S's list).
Never commit the patched model: it is written to a temporary file.

What it adds:
  dynamometer   massless body, WeldJoint "dynamometer_weld" to thirdmc at the MCP joint centre
                (the distal end of the third metacarpal; the same translation as _3MCP's thirdmc
                frame), rotated 20 deg about z; the child frame is offset 24 mm (dynamometer radius)
  pinch_body    massless body, WeldJoint "pinch_weld" to distal_thumb near the thumb tip, and held
                to ground by the WeldConstraint "pinch_hold" at the pose pinch_body has when
                deviation = flexion = 0, cmc_flexion = -15 deg, cmc_abduction = -20 deg,
                mp_flexion = 20 deg, ip_flexion = 40 deg (so wrist and thumb are immobile)
  probe         0.01 kg body with offset COM and full inertia, WeldJoint "probe_weld" to 3proxph
                (free finger DOF, so its weld carries a load that depends on the dynamics; the
                massless welds carry only what acts on their massless body)
-->
<HandsimModelPatch>
<BodySet>
				<Body name="dynamometer">
					<mass>0</mass>
					<mass_center>0 0 0</mass_center>
					<inertia>0 0 0 0 0 0</inertia>
				</Body>
				<Body name="pinch_body">
					<mass>0</mass>
					<mass_center>0 0 0</mass_center>
					<inertia>0 0 0 0 0 0</inertia>
				</Body>
				<Body name="probe">
					<mass>0.01</mass>
					<mass_center>0.002 0.001 0.003</mass_center>
					<inertia>1e-06 1.2e-06 8e-07 1e-07 -5e-08 2e-08</inertia>
				</Body>
</BodySet>
<JointSet>
				<WeldJoint name="dynamometer_weld">
					<socket_parent_frame>thirdmc_offset</socket_parent_frame>
					<socket_child_frame>dynamometer_offset</socket_child_frame>
					<frames>
						<PhysicalOffsetFrame name="thirdmc_offset">
							<socket_parent>/bodyset/thirdmc</socket_parent>
							<translation>0.00024 -0.02629 0.001778</translation>
							<orientation>0 0 0.3490658503988659</orientation>
						</PhysicalOffsetFrame>
						<PhysicalOffsetFrame name="dynamometer_offset">
							<socket_parent>/bodyset/dynamometer</socket_parent>
							<translation>0 0.024 0</translation>
							<orientation>0 0 0</orientation>
						</PhysicalOffsetFrame>
					</frames>
				</WeldJoint>
				<WeldJoint name="pinch_weld">
					<socket_parent_frame>distal_thumb_offset</socket_parent_frame>
					<socket_child_frame>pinch_body_offset</socket_child_frame>
					<frames>
						<PhysicalOffsetFrame name="distal_thumb_offset">
							<socket_parent>/bodyset/distal_thumb</socket_parent>
							<translation>0.011 -0.021 -0.009</translation>
							<orientation>0 0 0</orientation>
						</PhysicalOffsetFrame>
						<PhysicalOffsetFrame name="pinch_body_offset">
							<socket_parent>/bodyset/pinch_body</socket_parent>
							<translation>0 0 0</translation>
							<orientation>0 0 0</orientation>
						</PhysicalOffsetFrame>
					</frames>
				</WeldJoint>
				<WeldJoint name="probe_weld">
					<socket_parent_frame>3proxph_offset</socket_parent_frame>
					<socket_child_frame>probe_offset</socket_child_frame>
					<frames>
						<PhysicalOffsetFrame name="3proxph_offset">
							<socket_parent>/bodyset/3proxph</socket_parent>
							<translation>0.001 -0.026 0.004</translation>
							<orientation>0.1 -0.2 0.3</orientation>
						</PhysicalOffsetFrame>
						<PhysicalOffsetFrame name="probe_offset">
							<socket_parent>/bodyset/probe</socket_parent>
							<translation>-0.001 0.002 0</translation>
							<orientation>0 0 0</orientation>
						</PhysicalOffsetFrame>
					</frames>
				</WeldJoint>
</JointSet>
<ConstraintSet>
				<WeldConstraint name="pinch_hold">
					<socket_frame1>ground_pinch_frame</socket_frame1>
					<socket_frame2>/bodyset/pinch_body</socket_frame2>
					<frames>
						<PhysicalOffsetFrame name="ground_pinch_frame">
							<socket_parent>/ground</socket_parent>
							<translation>0.3458353550208414 -0.23242087425080563 0.14631694265027873</translation>
							<orientation>0.1463682385915286 0.2048768116974602 0.642306411209263</orientation>
						</PhysicalOffsetFrame>
					</frames>
				</WeldConstraint>
</ConstraintSet>
</HandsimModelPatch>
