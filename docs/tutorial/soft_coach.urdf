<?xml version="1.0"?>
<!--
  The seed paper's passenger coach (Table 1): carbody, two bogies, four wheelsets.

  Frames: the model frame is the track frame under the coach's centre at rest: x forward,
  y left, z up, z = 0 at the top of the rails. Every link frame is at the link's centre of mass.
  Heights: wheelset axles at the nominal rolling radius 0.430 m; primary springs on the axle
  line, 0.270 m below the bogie centre of gravity (bogie CoG 0.700 m); secondary springs
  0.100 m above the bogie CoG (0.800 m) and 1.100 m below the carbody CoG (1.900 m).
  Bogie centres at x = +-8.75 m, axles at +-1.35 m from the bogie centre; primary springs at
  y = +-0.813 m, secondary at y = +-0.978 m.

  Table 1 names its inertias loosely; this file uses exactly this mapping:
    carbody  Ixx (roll) 7.06e5, Iyy (pitch) 2.27e6, Izz (yaw) 2.08e6 kg m^2
    bogie    Ixx (roll) 2247,   Iyy (pitch) 2806,   Izz (yaw) 5045 kg m^2
             (pitch is Table 1's second entry for both bodies; yaw is the largest, as in
             every bogie; Table 1 prints the roll entry as "2,247")
    wheelset Ixx = Izz = 717 kg m^2; spin inertia Iyy = 120 kg m^2 (not in Table 1)
  Masses: carbody 42 400 kg, bogie 3 100 kg, wheelset 1 850 kg (total 56 000 kg).

  Suspension: each rail:suspension element is one spring-damper on one side, with Table 1's
  "half" values (Table 1 gives half of the per-bogie / per-axle values, i.e. one side):
    secondary kx 1.45e5, ky 2.05e5, kz 1.48e5 N/m; cx 3.43e5, cy 2.45e4, cz 3.16e4 N s/m
    primary   kx = ky = kz = 2.80e7 N/m; Table 1 gives primary damping only laterally,
              1.77e4 N s/m, and this file uses it in all three directions.
  Element axes are fixed in the parent body's frame. The parent of every element is the bogie,
  the body below: a wheelset spins, so it cannot carry element axes, and with the bogie as
  parent of the secondary the carbody's preload acts like a vertical spring (the carbody's roll
  then feels the usual gravitational destabilisation -m g h).

  rail:* elements are extensions in their own namespace: plain URDF parsers ignore them.
-->
<robot name="coach" xmlns:rail="https://rapier-rail.org/urdf/1">
  <!-- root link without inertial: the track reference frame -->
  <link name="track"/>

  <link name="carbody">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="42400"/>
      <inertia ixx="7.06e5" ixy="0" ixz="0" iyy="2.27e6" iyz="0" izz="2.08e6"/>
    </inertial>
    <collision name="shell">
      <origin xyz="0 0 0.6" rpy="0 0 0"/>
      <geometry><box size="24.5 2.9 2.9"/></geometry>
    </collision>
  </link>
  <link name="bogie_front">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3100"/>
      <inertia ixx="2247" ixy="0" ixz="0" iyy="2806" iyz="0" izz="5045"/>
    </inertial>
    <collision name="frame">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="3.2 2.2 0.5"/></geometry>
    </collision>
  </link>
  <link name="bogie_rear">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3100"/>
      <inertia ixx="2247" ixy="0" ixz="0" iyy="2806" iyz="0" izz="5045"/>
    </inertial>
    <collision name="frame">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="3.2 2.2 0.5"/></geometry>
    </collision>
  </link>
  <link name="wheelset_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1850"/>
      <inertia ixx="717" ixy="0" ixz="0" iyy="120" iyz="0" izz="717"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
  </link>
  <link name="wheelset_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1850"/>
      <inertia ixx="717" ixy="0" ixz="0" iyy="120" iyz="0" izz="717"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
  </link>
  <link name="wheelset_3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1850"/>
      <inertia ixx="717" ixy="0" ixz="0" iyy="120" iyz="0" izz="717"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
  </link>
  <link name="wheelset_4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1850"/>
      <inertia ixx="717" ixy="0" ixz="0" iyy="120" iyz="0" izz="717"/>
    </inertial>
    <collision name="axle">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="2.0"/></geometry>
    </collision>
    <collision name="wheel_left">
      <origin xyz="0 0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
    <collision name="wheel_right">
      <origin xyz="0 -0.7475 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.43" length="0.135"/></geometry>
    </collision>
  </link>

  <joint name="carbody_free" type="floating">
    <parent link="track"/>
    <child link="carbody"/>
    <origin xyz="0 0 1.9" rpy="0 0 0"/>
  </joint>
  <joint name="bogie_front_free" type="floating">
    <parent link="carbody"/>
    <child link="bogie_front"/>
    <origin xyz="8.75 0 -1.2" rpy="0 0 0"/>
  </joint>
  <joint name="bogie_rear_free" type="floating">
    <parent link="carbody"/>
    <child link="bogie_rear"/>
    <origin xyz="-8.75 0 -1.2" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_1_free" type="floating">
    <parent link="bogie_front"/>
    <child link="wheelset_1"/>
    <origin xyz="1.35 0 -0.27" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_2_free" type="floating">
    <parent link="bogie_front"/>
    <child link="wheelset_2"/>
    <origin xyz="-1.35 0 -0.27" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_3_free" type="floating">
    <parent link="bogie_rear"/>
    <child link="wheelset_3"/>
    <origin xyz="1.35 0 -0.27" rpy="0 0 0"/>
  </joint>
  <joint name="wheelset_4_free" type="floating">
    <parent link="bogie_rear"/>
    <child link="wheelset_4"/>
    <origin xyz="-1.35 0 -0.27" rpy="0 0 0"/>
  </joint>

  <!-- wheelsets: S1002 wheels, 1360 mm flange-back distance, tread datums at +-0.750 m -->
  <rail:wheelset link="wheelset_1" nominal_rolling_radius="0.43" flange_back_distance="1.360" tread_datum_from_flange_back="0.070" wheel_profile="S1002"/>
  <rail:wheelset link="wheelset_2" nominal_rolling_radius="0.43" flange_back_distance="1.360" tread_datum_from_flange_back="0.070" wheel_profile="S1002"/>
  <rail:wheelset link="wheelset_3" nominal_rolling_radius="0.43" flange_back_distance="1.360" tread_datum_from_flange_back="0.070" wheel_profile="S1002"/>
  <rail:wheelset link="wheelset_4" nominal_rolling_radius="0.43" flange_back_distance="1.360" tread_datum_from_flange_back="0.070" wheel_profile="S1002"/>

  <!-- secondary suspension: bogie (parent) to carbody, one element per side -->
  <rail:suspension name="secondary_front_left" parent="bogie_front" child="carbody" xyz="0 0.978 0.1"
                   kx="1.45e5" ky="2.05e5" kz="1.48e5" cx="3.43e5" cy="24500" cz="31600"/>
  <rail:suspension name="secondary_front_right" parent="bogie_front" child="carbody" xyz="0 -0.978 0.1"
                   kx="1.45e5" ky="2.05e5" kz="1.48e5" cx="3.43e5" cy="24500" cz="31600"/>
  <rail:suspension name="secondary_rear_left" parent="bogie_rear" child="carbody" xyz="0 0.978 0.1"
                   kx="1.45e5" ky="2.05e5" kz="1.48e5" cx="3.43e5" cy="24500" cz="31600"/>
  <rail:suspension name="secondary_rear_right" parent="bogie_rear" child="carbody" xyz="0 -0.978 0.1"
                   kx="1.45e5" ky="2.05e5" kz="1.48e5" cx="3.43e5" cy="24500" cz="31600"/>
  <!-- primary suspension: bogie (parent) to wheelset, on the axle line -->
  <rail:suspension name="primary_1_left" parent="bogie_front" child="wheelset_1" xyz="1.35 0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
  <rail:suspension name="primary_1_right" parent="bogie_front" child="wheelset_1" xyz="1.35 -0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
  <rail:suspension name="primary_2_left" parent="bogie_front" child="wheelset_2" xyz="-1.35 0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
  <rail:suspension name="primary_2_right" parent="bogie_front" child="wheelset_2" xyz="-1.35 -0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
  <rail:suspension name="primary_3_left" parent="bogie_rear" child="wheelset_3" xyz="1.35 0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
  <rail:suspension name="primary_3_right" parent="bogie_rear" child="wheelset_3" xyz="1.35 -0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
  <rail:suspension name="primary_4_left" parent="bogie_rear" child="wheelset_4" xyz="-1.35 0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
  <rail:suspension name="primary_4_right" parent="bogie_rear" child="wheelset_4" xyz="-1.35 -0.813 -0.27"
                   kx="5e6" ky="5e6" kz="2.8e7" cx="17700" cy="17700" cz="17700"/>
</robot>
