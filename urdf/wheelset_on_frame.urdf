<?xml version="1.0"?>
<!--
  One wheelset sprung laterally and in yaw to a frame, for the closed-form test of the linear
  running model (tests/stability.rs): the frame is held (it moves at constant speed along
  straight track), the wheelset has the coach's mass and yaw inertia (1850 kg, 717 kg m^2).
  Two elements on the axle line at y = +-0.8 m, each kx 1.0e6 N/m (yaw stiffness
  2 kx b^2 = 1.28e6 N m/rad), ky 2.0e6 N/m (lateral 4.0e6 N/m), kz 1.0e6 N/m; no damping.
-->
<robot name="wheelset_on_frame" xmlns:rail="https://rapier-rail.org/urdf/1">
  <link name="track"/>
  <link name="frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1000"/>
      <inertia ixx="500" ixy="0" ixz="0" iyy="500" iyz="0" izz="500"/>
    </inertial>
  </link>
  <joint name="frame_free" type="floating">
    <parent link="track"/>
    <child link="frame"/>
    <origin xyz="0 0 0.93" rpy="0 0 0"/>
  </joint>
  <link name="wheelset">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1850"/>
      <inertia ixx="717" ixy="0" ixz="0" iyy="120" iyz="0" izz="717"/>
    </inertial>
  </link>
  <joint name="wheelset_free" type="floating">
    <parent link="frame"/>
    <child link="wheelset"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
  </joint>
  <rail:wheelset link="wheelset" nominal_rolling_radius="0.43" flange_back_distance="1.360" wheel_profile="S1002"/>
  <rail:suspension name="guide_left" parent="frame" child="wheelset" xyz="0 0.8 -0.5"
                   kx="1.0e6" ky="2.0e6" kz="1.0e6"/>
  <rail:suspension name="guide_right" parent="frame" child="wheelset" xyz="0 -0.8 -0.5"
                   kx="1.0e6" ky="2.0e6" kz="1.0e6"/>
</robot>
