<?xml version="1.0"?>
<!--
  A modern passenger coach after the Manchester Benchmarks' vehicle 1 (S. Iwnicki, "Manchester
  Benchmarks for Rail Vehicle Simulation", Vehicle System Dynamics 30 (1998) 295-313), with
  yaw dampers, bump stops and anti-roll bars. Carbody, two bogies, four wheelsets.

  FROM THE BENCHMARK (as quoted by TTB-2D's TrainProp_Manchester_BenchMark.m, per side /
  per axlebox):
    carbody  mass 32 000 kg, pitch inertia Iyy 1.97e6 kg m^2, bogie centres at +-9.5 m
    bogie    mass 2 615 kg, pitch inertia Iyy 1 476 kg m^2, semi-wheelbase 1.28 m
    wheelset mass 1 813 kg
    primary   vertical 1.2e6 N/m and 4.0e3 N s/m per axlebox
    secondary vertical 4.3e5 N/m and 2.0e4 N s/m per side
  ASSUMED (values as widely quoted for the benchmark vehicle but not in the source above, or
  typical of a modern coach; change them for a real vehicle):
    inertias  carbody Ixx 5.68e4, Izz 1.97e6; bogie Ixx 1 722, Izz 3 067; wheelset
              Ixx = Izz 1 120, spin Iyy 112 kg m^2
    heights   carbody CoG 1.80 m, bogie CoG 0.60 m above the rail; wheel radius 0.46 m;
              secondary springs 0.20 m above the bogie CoG; primary on the axle line
    spacings  primary and secondary springs at y = +-1.0 m, yaw dampers at y = +-1.25 m
    primary   longitudinal 3.139e7 N/m, lateral 3.884e6 N/m per axlebox
    secondary longitudinal and lateral 1.603e5 N/m per side; lateral damper 3.2e4 N s/m per
              side; lateral bump stop 40 mm free play then 2.5e6 N/m; vertical bump stop
              60 mm free play then 5.0e6 N/m
    yaw dampers one per side and bogie, 4.0e5 N s/m behind end bushes of 6.0e6 N/m (a series,
              Maxwell, damper)
    anti-roll bar one per bogie, 2.0e6 N m/rad, links at +-1.0 m
  S1002 wheels, flange-back distance 1360 mm.
-->
<robot name="mbench_coach" xmlns:rail="https://rapier-rail.org/urdf/1">
  <link name="track"/>
  <link name="carbody">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="32000"/>
      <inertia ixx="5.68e4" ixy="0" ixz="0" iyy="1.97e6" iyz="0" izz="1.97e6"/>
    </inertial>
    <collision name="shell">
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><box size="23.0 2.8 2.8"/></geometry>
    </collision>
  </link>
  <link name="bogie_front">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2615"/>
      <inertia ixx="1722" ixy="0" ixz="0" iyy="1476" iyz="0" izz="3067"/>
    </inertial>
    <collision name="frame">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="3.0 2.4 0.4"/></geometry>
    </collision>
  </link>
  <link name="bogie_rear">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2615"/>
      <inertia ixx="1722" ixy="0" ixz="0" iyy="1476" iyz="0" izz="3067"/>
    </inertial>
    <collision name="frame">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="3.0 2.4 0.4"/></geometry>
    </collision>
  </link>
  <link name="wheelset_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1813"/>
      <inertia ixx="1120" ixy="0" ixz="0" iyy="112" iyz="0" izz="1120"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
  </link>
  <link name="wheelset_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1813"/>
      <inertia ixx="1120" ixy="0" ixz="0" iyy="112" iyz="0" izz="1120"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
  </link>
  <link name="wheelset_3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1813"/>
      <inertia ixx="1120" ixy="0" ixz="0" iyy="112" iyz="0" izz="1120"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
  </link>
  <link name="wheelset_4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1813"/>
      <inertia ixx="1120" ixy="0" ixz="0" iyy="112" iyz="0" izz="1120"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.46" length="0.135"/></geometry>
    </collision>
  </link>

  <joint name="carbody_free" type="floating">
    <parent link="track"/>
    <child link="carbody"/>
    <origin xyz="0 0 1.8" rpy="0 0 0"/>
  </joint>
  <joint name="bogie_front_free" type="floating">
    <parent link="carbody"/>
    <child link="bogie_front"/>
    <origin xyz="9.5 0 -1.2" rpy="0 0 0"/>
  </joint>
  <joint name="bogie_rear_free" type="floating">
    <parent link="carbody"/>
    <child link="bogie_rear"/>
    <origin xyz="-9.5 0 -1.2" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_1_free" type="floating">
    <parent link="bogie_front"/>
    <child link="wheelset_1"/>
    <origin xyz="1.28 0 -0.14" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_2_free" type="floating">
    <parent link="bogie_front"/>
    <child link="wheelset_2"/>
    <origin xyz="-1.28 0 -0.14" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_3_free" type="floating">
    <parent link="bogie_rear"/>
    <child link="wheelset_3"/>
    <origin xyz="1.28 0 -0.14" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_4_free" type="floating">
    <parent link="bogie_rear"/>
    <child link="wheelset_4"/>
    <origin xyz="-1.28 0 -0.14" rpy="0 0 0"/>
  </joint>

  <!-- wheelsets: S1002, tread datums at +-0.750 m -->
  <rail:wheelset link="wheelset_1" nominal_rolling_radius="0.46" flange_back_distance="1.360" wheel_profile="S1002"/>
  <rail:wheelset link="wheelset_2" nominal_rolling_radius="0.46" flange_back_distance="1.360" wheel_profile="S1002"/>
  <rail:wheelset link="wheelset_3" nominal_rolling_radius="0.46" flange_back_distance="1.360" wheel_profile="S1002"/>
  <rail:wheelset link="wheelset_4" nominal_rolling_radius="0.46" flange_back_distance="1.360" wheel_profile="S1002"/>

  <!-- secondary suspension (bogie to carbody), per side: springs with bump stops, lateral damper -->
  <rail:suspension name="secondary_front_left" parent="bogie_front" child="carbody" xyz="0 1.0 0.2"
                   kx="1.603e5" ky="1.603e5" kz="4.3e5" cy="3.2e4" cz="2.0e4"
                   stop_y="0.04" kstop_y="2.5e6" stop_z="0.06" kstop_z="5.0e6"/>
  <rail:suspension name="secondary_front_right" parent="bogie_front" child="carbody" xyz="0 -1.0 0.2"
                   kx="1.603e5" ky="1.603e5" kz="4.3e5" cy="3.2e4" cz="2.0e4"
                   stop_y="0.04" kstop_y="2.5e6" stop_z="0.06" kstop_z="5.0e6"/>
  <rail:suspension name="secondary_rear_left" parent="bogie_rear" child="carbody" xyz="0 1.0 0.2"
                   kx="1.603e5" ky="1.603e5" kz="4.3e5" cy="3.2e4" cz="2.0e4"
                   stop_y="0.04" kstop_y="2.5e6" stop_z="0.06" kstop_z="5.0e6"/>
  <rail:suspension name="secondary_rear_right" parent="bogie_rear" child="carbody" xyz="0 -1.0 0.2"
                   kx="1.603e5" ky="1.603e5" kz="4.3e5" cy="3.2e4" cz="2.0e4"
                   stop_y="0.04" kstop_y="2.5e6" stop_z="0.06" kstop_z="5.0e6"/>
  <!-- yaw dampers (bogie to carbody), a damper behind its end bushes -->
  <rail:suspension name="yaw_damper_front_left" parent="bogie_front" child="carbody" xyz="0 1.25 0.2"
                   kx="0" ky="0" kz="0" cx="4.0e5" kseries_x="6.0e6"/>
  <rail:suspension name="yaw_damper_front_right" parent="bogie_front" child="carbody" xyz="0 -1.25 0.2"
                   kx="0" ky="0" kz="0" cx="4.0e5" kseries_x="6.0e6"/>
  <rail:suspension name="yaw_damper_rear_left" parent="bogie_rear" child="carbody" xyz="0 1.25 0.2"
                   kx="0" ky="0" kz="0" cx="4.0e5" kseries_x="6.0e6"/>
  <rail:suspension name="yaw_damper_rear_right" parent="bogie_rear" child="carbody" xyz="0 -1.25 0.2"
                   kx="0" ky="0" kz="0" cx="4.0e5" kseries_x="6.0e6"/>
  <!-- anti-roll bars, one per bogie -->
  <rail:anti_roll_bar name="anti_roll_front" parent="bogie_front" child="carbody" xyz="0 0 0.2"
                     half_span="1.0" roll_stiffness="2.0e6"/>
  <rail:anti_roll_bar name="anti_roll_rear" parent="bogie_rear" child="carbody" xyz="0 0 0.2"
                     half_span="1.0" roll_stiffness="2.0e6"/>
  <!-- primary suspension (bogie to wheelset), per axlebox, on the axle line -->
  <rail:suspension name="primary_1_left" parent="bogie_front" child="wheelset_1" xyz="1.28 1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
  <rail:suspension name="primary_1_right" parent="bogie_front" child="wheelset_1" xyz="1.28 -1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
  <rail:suspension name="primary_2_left" parent="bogie_front" child="wheelset_2" xyz="-1.28 1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
  <rail:suspension name="primary_2_right" parent="bogie_front" child="wheelset_2" xyz="-1.28 -1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
  <rail:suspension name="primary_3_left" parent="bogie_rear" child="wheelset_3" xyz="1.28 1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
  <rail:suspension name="primary_3_right" parent="bogie_rear" child="wheelset_3" xyz="1.28 -1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
  <rail:suspension name="primary_4_left" parent="bogie_rear" child="wheelset_4" xyz="-1.28 1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
  <rail:suspension name="primary_4_right" parent="bogie_rear" child="wheelset_4" xyz="-1.28 -1.0 -0.14"
                   kx="3.139e7" ky="3.884e6" kz="1.2e6" cz="4.0e3"/>
</robot>
