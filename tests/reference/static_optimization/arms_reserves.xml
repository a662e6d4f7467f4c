<?xml version="1.0" encoding="UTF-8" ?>
<!-- Reserve torque actuators for the ARMS hand-opening static optimisation (reference/tasks.md
     section 3): at most 0.1 N·m (optimal_force 0.1, controls in [-1, 1]) on PIP and DIP of the
     four fingers, thumb CMC flexion and abduction, and the coupled ring/little CMC flexion. -->
<OpenSimDocument Version="40000">
	<ForceSet name="arms_reserves">
		<objects>
			<CoordinateActuator name="2pm_reserve"><coordinate>2pm_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="2md_reserve"><coordinate>2md_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="3pm_reserve"><coordinate>3pm_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="3md_reserve"><coordinate>3md_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="4pm_reserve"><coordinate>4pm_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="4md_reserve"><coordinate>4md_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="5pm_reserve"><coordinate>5pm_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="5md_reserve"><coordinate>5md_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="cmc_flexion_reserve"><coordinate>cmc_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="cmc_abduction_reserve"><coordinate>cmc_abduction</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
			<CoordinateActuator name="4cmc_reserve"><coordinate>4cmc_flexion</coordinate><optimal_force>0.1</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>
		</objects>
		<groups />
	</ForceSet>
</OpenSimDocument>
