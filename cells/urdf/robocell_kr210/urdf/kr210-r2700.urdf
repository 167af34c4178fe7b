<?xml version="1.0"?>
<robot name="kr210-r2700">
  <link name="base_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/base_link.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/base_link.stl"/></geometry></collision>
  </link>
  <link name="link1">
    <inertial><origin xyz="0.13999999999999999 0 0.405" rpy="0 0 0"/><mass value="352.44"/><inertia ixx="15.61088925" ixy="0" ixz="0" iyy="15.61088925" iyz="0" izz="21.586949999999998"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link1.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link1.stl"/></geometry></collision>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.5175 0 0" rpy="0 0 0"/><mass value="234.96"/><inertia ixx="5.686032" ixy="0" ixz="0" iyy="28.737565999999998" iyz="0" izz="28.737565999999998"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link2.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link2.stl"/></geometry></collision>
  </link>
  <link name="link3">
    <inertial><origin xyz="0.12 0 -0.041" rpy="0 0 0"/><mass value="181.56"/><inertia ixx="4.393752" ixy="0" ixz="0" iyy="11.639509000000002" iyz="0" izz="11.639509000000002"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link3.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link3.stl"/></geometry></collision>
  </link>
  <link name="link4">
    <inertial><origin xyz="0.6 0 0" rpy="0 0 0"/><mass value="48.059999999999995"/><inertia ixx="0.5406749999999999" ixy="0" ixz="0" iyy="3.5143874999999993" iyz="0" izz="3.5143874999999993"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link4.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link4.stl"/></geometry></collision>
  </link>
  <link name="link5">
    <inertial><origin xyz="0.08600000000000001 0 0" rpy="0 0 0"/><mass value="24.564"/><inertia ixx="0.17686079999999998" ixy="0" ixz="0" iyy="0.18305297500000003" iyz="0" izz="0.18305297500000003"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link5.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link5.stl"/></geometry></collision>
  </link>
  <link name="link6">
    <inertial><origin xyz="-0.03 0 0" rpy="0 0 0"/><mass value="12.816"/><inertia ixx="0.0519048" ixy="0" ixz="0" iyy="0.0297972" iyz="0" izz="0.0297972"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link6.stl"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://robocell_kr210/meshes/link6.stl"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="A1" type="revolute"><parent link="base_link"/><child link="link1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 -1.0"/><limit lower="-3.2288591161895095" upper="3.2288591161895095" effort="0" velocity="2.1467549799530254"/></joint>
  <joint name="A2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.35 0 0.675" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-2.443460952792061" upper="-0.08726646259971647" effort="0" velocity="2.007128639793479"/></joint>
  <joint name="A3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="1.15 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-2.0943951023931953" upper="2.705260340591211" effort="0" velocity="1.9547687622336491"/></joint>
  <joint name="A4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0 0 -0.041" rpy="0 0 0"/><axis xyz="-1.0 0 0"/><limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="0" velocity="3.12413936106985"/></joint>
  <joint name="A5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="1.2 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-2.181661564992912" upper="2.181661564992912" effort="0" velocity="3.001966313430247"/></joint>
  <joint name="A6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.215 0 0" rpy="0 0 0"/><axis xyz="-1.0 0 0"/><limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="0" velocity="3.822271061867582"/></joint>
  <joint name="tool0_joint" type="fixed"><parent link="link6"/><child link="tool0"/><origin xyz="0.25 0 0" rpy="0 0 0"/></joint>
</robot>
