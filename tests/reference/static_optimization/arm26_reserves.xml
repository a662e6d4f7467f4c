<?xml version="1.0" encoding="UTF-8" ?>
<!-- Reserve actuators for the arm26 static optimisation reference: one CoordinateActuator per
     coordinate, 10 N·m per unit control, controls unbounded (OpenSim's default bounds). -->
<OpenSimDocument Version="40000">
	<ForceSet name="arm26_reserves">
		<objects>
			<CoordinateActuator name="shoulder_reserve"><coordinate>r_shoulder_elev</coordinate><optimal_force>10</optimal_force></CoordinateActuator>
			<CoordinateActuator name="elbow_reserve"><coordinate>r_elbow_flex</coordinate><optimal_force>10</optimal_force></CoordinateActuator>
		</objects>
		<groups />
	</ForceSet>
</OpenSimDocument>
