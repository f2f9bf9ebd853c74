<?xml version="1.0"?>
<!-- Generated from atlas.model.yaml by tools/gen_robot_model.py. Do not edit. -->
<robot name="atlas" xmlns:drake="http://drake.mit.edu">
  <link name="l_clav">
    <inertial><origin xyz="0 0 -0.084" rpy="0 0 0"/><mass value="4.466"/><inertia ixx="0.011" ixy="0" ixz="0" iyy="0.009" iyz="0.004" izz="0.004"/></inertial>
    <visual name="l_clav_visual_0"><origin xyz="0 -0.07 -0.2" rpy="0 0 0"/><geometry><box size="0.11 0.12 0.16"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="l_clav_collision_0"><origin xyz="0 -0.07 -0.2" rpy="0 0 0"/><geometry><box size="0.11 0.12 0.16"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_foot">
    <inertial><origin xyz="0.027 0 -0.067" rpy="0 0 0"/><mass value="2.41"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/></inertial>
    <visual name="l_foot_visual_0"><origin xyz="0.041 0.002 -0.04145" rpy="0 0 0"/><geometry><box size="0.264 0.136 0.07"/></geometry><material name="foot"><color rgba="0.3 0.3 0.33 1.0"/></material></visual>
    <collision name="l_foot_sole_0"><origin xyz="-0.0876 0.066 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_foot_sole_1"><origin xyz="-0.0876 -0.0626 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_foot_sole_2"><origin xyz="0.1728 0.066 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_foot_sole_3"><origin xyz="0.1728 -0.0626 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_hand">
    <inertial><origin xyz="0.00016 -0.08159 2e-05" rpy="0 0 0"/><mass value="0.5839"/><inertia ixx="0.000388" ixy="0" ixz="0" iyy="0.000477" iyz="0" izz="0.000379"/></inertial>
    <visual name="l_hand_visual_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="l_hand_collision_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.045" length="0.06"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_larm">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3.248"/><inertia ixx="0.00265" ixy="0" ixz="0" iyy="0.00446" iyz="0" izz="0.00446"/></inertial>
    <visual name="l_larm_visual_0"><origin xyz="0 -0.06 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.055" length="0.18"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="l_larm_collision_0"><origin xyz="0 -0.06 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.055" length="0.12"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_lfarm">
    <inertial><origin xyz="0.00017 -0.02515 0.00163" rpy="0 0 0"/><mass value="0.648"/><inertia ixx="0.000764" ixy="0" ixz="0" iyy="0.000429" iyz="0" izz="0.000825"/></inertial>
    <visual name="l_lfarm_visual_0"><origin xyz="0 -0.03 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.048" length="0.1"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="l_lglut">
    <inertial><origin xyz="0.0133341 0.0170484 -0.0312052" rpy="0 0 0"/><mass value="0.898"/><inertia ixx="0.000691326" ixy="-2.24344e-05" ixz="2.50508e-06" iyy="0.00126856" iyz="0.000137862" izz="0.00106487"/></inertial>
    <visual name="l_lglut_visual_0"><origin xyz="0.02 0 -0.04" rpy="0 0 0"/><geometry><box size="0.1 0.06 0.1"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="l_lleg">
    <inertial><origin xyz="0.001 0 -0.187" rpy="0 0 0"/><mass value="4.515"/><inertia ixx="0.077" ixy="0" ixz="-0.003" iyy="0.076" iyz="0" izz="0.01"/></inertial>
    <visual name="l_lleg_visual_0"><origin xyz="0.02 0 -0.21" rpy="0 0 0"/><geometry><drake:capsule radius="0.06" length="0.34"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="l_lleg_collision_0"><origin xyz="0.02 0 -0.21" rpy="0 0 0"/><geometry><drake:capsule radius="0.055" length="0.3"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_scap">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3.899"/><inertia ixx="0.00319" ixy="0" ixz="0" iyy="0.00583" iyz="0" izz="0.00583"/></inertial>
    <visual name="l_scap_visual_0"><origin xyz="0 -0.09 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.065" length="0.22"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="l_scap_collision_0"><origin xyz="0 -0.09 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.065" length="0.16"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_talus">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.125"/><inertia ixx="1.01674e-05" ixy="0" ixz="0" iyy="8.42775e-06" iyz="0" izz="1.30101e-05"/></inertial>
    <visual name="l_talus_visual_0"><origin xyz="0 0 0" rpy="0 1.570796326795 0"/><geometry><cylinder radius="0.03" length="0.06"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="l_uarm">
    <inertial><origin xyz="0 0.065 0" rpy="0 0 0"/><mass value="4.386"/><inertia ixx="0.00656" ixy="0" ixz="0" iyy="0.00358" iyz="0" izz="0.00656"/></inertial>
    <visual name="l_uarm_visual_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="l_uarm_collision_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.06" length="0.1"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_ufarm">
    <inertial><origin xyz="0.00015 0.08296 0.00037" rpy="0 0 0"/><mass value="2.4798"/><inertia ixx="0.012731" ixy="0" ixz="0" iyy="0.002857" iyz="0" izz="0.011948"/></inertial>
    <visual name="l_ufarm_visual_0"><origin xyz="0 0.065 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.05" length="0.18"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="l_ufarm_collision_0"><origin xyz="0 0.065 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.05" length="0.12"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_uglut">
    <inertial><origin xyz="0.00529262 -0.00344732 0.00313046" rpy="0 0 0"/><mass value="1.959"/><inertia ixx="0.00074276" ixy="-3.7961e-08" ixz="-2.79549e-05" iyy="0.000688179" iyz="-3.2735e-08" izz="0.00041242"/></inertial>
    <visual name="l_uglut_visual_0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="l_uleg">
    <inertial><origin xyz="0 0 -0.21" rpy="0 0 0"/><mass value="8.204"/><inertia ixx="0.09" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.02"/></inertial>
    <visual name="l_uleg_visual_0"><origin xyz="-0.02 0 -0.19" rpy="0 0 0"/><geometry><drake:capsule radius="0.08" length="0.3"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="l_uleg_collision_0"><origin xyz="-0.02 0 -0.19" rpy="0 0 0"/><geometry><drake:capsule radius="0.075" length="0.28"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="ltorso">
    <inertial><origin xyz="-0.0112984 -3.15366e-06 0.0746835" rpy="0 0 0"/><mass value="2.27"/><inertia ixx="0.0039092" ixy="-5.0449e-08" ixz="-0.000342157" iyy="0.00341694" iyz="4.87119e-07" izz="0.00174492"/></inertial>
    <visual name="ltorso_visual_0"><origin xyz="0 0 0.08" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="mtorso">
    <inertial><origin xyz="-0.00816266 -0.0131245 0.0305974" rpy="0 0 0"/><mass value="0.799"/><inertia ixx="0.000454181" ixy="-6.10764e-05" ixz="3.94009e-05" iyy="0.000483282" iyz="5.27463e-05" izz="0.000444215"/></inertial>
    <visual name="mtorso_visual_0"><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="pelvis">
    <inertial><origin xyz="0.0111 0 0.0271" rpy="0 0 0"/><mass value="9.509"/><inertia ixx="0.1244" ixy="0.0008" ixz="-0.0007" iyy="0.0958" iyz="-0.0005" izz="0.1167"/></inertial>
    <visual name="pelvis_visual_0"><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><box size="0.26 0.34 0.2"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <visual name="pelvis_visual_1"><origin xyz="0 0 -0.05" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.07" length="0.3"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="pelvis_collision_0"><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><box size="0.28 0.36 0.22"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_clav">
    <inertial><origin xyz="0 0 -0.084" rpy="0 0 0"/><mass value="4.466"/><inertia ixx="0.011" ixy="0" ixz="0" iyy="0.009" iyz="0.004" izz="0.004"/></inertial>
    <visual name="r_clav_visual_0"><origin xyz="0 -0.07 -0.2" rpy="0 0 0"/><geometry><box size="0.11 0.12 0.16"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="r_clav_collision_0"><origin xyz="0 -0.07 -0.2" rpy="0 0 0"/><geometry><box size="0.11 0.12 0.16"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_foot">
    <inertial><origin xyz="0.027 0 -0.067" rpy="0 0 0"/><mass value="2.41"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/></inertial>
    <visual name="r_foot_visual_0"><origin xyz="0.041 -0.002 -0.04145" rpy="0 0 0"/><geometry><box size="0.264 0.136 0.07"/></geometry><material name="foot"><color rgba="0.3 0.3 0.33 1.0"/></material></visual>
    <collision name="r_foot_sole_0"><origin xyz="-0.0876 0.0626 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_foot_sole_1"><origin xyz="-0.0876 -0.066 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_foot_sole_2"><origin xyz="0.1728 0.0626 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_foot_sole_3"><origin xyz="0.1728 -0.066 -0.07645" rpy="0 0 0"/><geometry><sphere radius="0"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_hand">
    <inertial><origin xyz="0.00016 -0.08159 2e-05" rpy="0 0 0"/><mass value="0.5839"/><inertia ixx="0.000388" ixy="0" ixz="0" iyy="0.000477" iyz="0" izz="0.000379"/></inertial>
    <visual name="r_hand_visual_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="r_hand_collision_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.045" length="0.06"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_larm">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3.248"/><inertia ixx="0.00265" ixy="0" ixz="0" iyy="0.00446" iyz="0" izz="0.00446"/></inertial>
    <visual name="r_larm_visual_0"><origin xyz="0 -0.06 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.055" length="0.18"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="r_larm_collision_0"><origin xyz="0 -0.06 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.055" length="0.12"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_lfarm">
    <inertial><origin xyz="0.00017 -0.02515 0.00163" rpy="0 0 0"/><mass value="0.648"/><inertia ixx="0.000764" ixy="0" ixz="0" iyy="0.000429" iyz="0" izz="0.000825"/></inertial>
    <visual name="r_lfarm_visual_0"><origin xyz="0 -0.03 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.048" length="0.1"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="r_lglut">
    <inertial><origin xyz="0.0133341 -0.0170484 -0.0312052" rpy="0 0 0"/><mass value="0.898"/><inertia ixx="0.000691326" ixy="2.24344e-05" ixz="2.50508e-06" iyy="0.00126856" iyz="-0.000137862" izz="0.00106487"/></inertial>
    <visual name="r_lglut_visual_0"><origin xyz="0.02 0 -0.04" rpy="0 0 0"/><geometry><box size="0.1 0.06 0.1"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="r_lleg">
    <inertial><origin xyz="0.001 0 -0.187" rpy="0 0 0"/><mass value="4.515"/><inertia ixx="0.077" ixy="0" ixz="-0.003" iyy="0.076" iyz="0" izz="0.01"/></inertial>
    <visual name="r_lleg_visual_0"><origin xyz="0.02 0 -0.21" rpy="0 0 0"/><geometry><drake:capsule radius="0.06" length="0.34"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="r_lleg_collision_0"><origin xyz="0.02 0 -0.21" rpy="0 0 0"/><geometry><drake:capsule radius="0.055" length="0.3"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_scap">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="3.899"/><inertia ixx="0.00319" ixy="0" ixz="0" iyy="0.00583" iyz="0" izz="0.00583"/></inertial>
    <visual name="r_scap_visual_0"><origin xyz="0 -0.09 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.065" length="0.22"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="r_scap_collision_0"><origin xyz="0 -0.09 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.065" length="0.16"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_talus">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.125"/><inertia ixx="1.01674e-05" ixy="0" ixz="0" iyy="8.42775e-06" iyz="0" izz="1.30101e-05"/></inertial>
    <visual name="r_talus_visual_0"><origin xyz="0 0 0" rpy="0 1.570796326795 0"/><geometry><cylinder radius="0.03" length="0.06"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="r_uarm">
    <inertial><origin xyz="0 0.065 0" rpy="0 0 0"/><mass value="4.386"/><inertia ixx="0.00656" ixy="0" ixz="0" iyy="0.00358" iyz="0" izz="0.00656"/></inertial>
    <visual name="r_uarm_visual_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="r_uarm_collision_0"><origin xyz="0 -0.08 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.06" length="0.1"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_ufarm">
    <inertial><origin xyz="0.00015 0.08296 0.00037" rpy="0 0 0"/><mass value="2.4798"/><inertia ixx="0.012731" ixy="0" ixz="0" iyy="0.002857" iyz="0" izz="0.011948"/></inertial>
    <visual name="r_ufarm_visual_0"><origin xyz="0 0.065 0" rpy="1.570796326795 0 0"/><geometry><cylinder radius="0.05" length="0.18"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="r_ufarm_collision_0"><origin xyz="0 0.065 0" rpy="1.570796326795 0 0"/><geometry><drake:capsule radius="0.05" length="0.12"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_uglut">
    <inertial><origin xyz="0.00529262 0.00344732 0.00313046" rpy="0 0 0"/><mass value="1.959"/><inertia ixx="0.00074276" ixy="3.7961e-08" ixz="-2.79549e-05" iyy="0.000688179" iyz="3.2735e-08" izz="0.00041242"/></inertial>
    <visual name="r_uglut_visual_0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
  </link>
  <link name="r_uleg">
    <inertial><origin xyz="0 0 -0.21" rpy="0 0 0"/><mass value="8.204"/><inertia ixx="0.09" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.02"/></inertial>
    <visual name="r_uleg_visual_0"><origin xyz="-0.02 0 -0.19" rpy="0 0 0"/><geometry><drake:capsule radius="0.08" length="0.3"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <collision name="r_uleg_collision_0"><origin xyz="-0.02 0 -0.19" rpy="0 0 0"/><geometry><drake:capsule radius="0.075" length="0.28"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="utorso">
    <inertial><origin xyz="-0.0622 0.0023 0.3157" rpy="0 0 0"/><mass value="84.409"/><inertia ixx="1.577" ixy="-0.032" ixz="0.102" iyy="1.602" iyz="0.047" izz="0.565"/></inertial>
    <visual name="utorso_visual_0"><origin xyz="0.03 0 0.3" rpy="0 0 0"/><geometry><box size="0.3 0.42 0.46"/></geometry><material name="shell"><color rgba="0.82 0.82 0.84 1.0"/></material></visual>
    <visual name="utorso_visual_1"><origin xyz="-0.2 0 0.36" rpy="0 0 0"/><geometry><box size="0.22 0.48 0.56"/></geometry><material name="accent"><color rgba="0.18 0.32 0.58 1.0"/></material></visual>
    <visual name="utorso_visual_2"><origin xyz="0.13 0 0.52" rpy="0 0 0"/><geometry><box size="0.14 0.56 0.1"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <visual name="utorso_visual_3"><origin xyz="0.2546 0 0.58" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.12"/></geometry><material name="joint"><color rgba="0.22 0.22 0.25 1.0"/></material></visual>
    <collision name="utorso_collision_0"><origin xyz="-0.09 0 0.33" rpy="0 0 0"/><geometry><box size="0.52 0.46 0.6"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_situational_awareness_camera_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
  </link>
  <link name="l_situational_awareness_camera_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
  </link>
  <link name="head">
    <inertial><origin xyz="-0.075493 3.3383e-05 0.02774" rpy="0 0 0"/><mass value="1.4199"/><inertia ixx="0.0039688" ixy="-1.5797e-06" ixz="-0.00089293" iyy="0.0041178" iyz="-6.8415e-07" izz="0.0035243"/></inertial>
    <visual name="head_visual_0"><origin xyz="-0.07 0 0.055" rpy="0 0 0"/><geometry><box size="0.16 0.26 0.15"/></geometry><material name="sensor"><color rgba="0.08 0.08 0.08 1.0"/></material></visual>
    <visual name="head_visual_1"><origin xyz="0.012 0.035 -0.002" rpy="0 1.570796326795 0"/><geometry><cylinder radius="0.018" length="0.01"/></geometry><material name="lens"><color rgba="0.35 0.55 0.75 1.0"/></material></visual>
    <visual name="head_visual_2"><origin xyz="0.012 -0.035 -0.002" rpy="0 1.570796326795 0"/><geometry><cylinder radius="0.018" length="0.01"/></geometry><material name="lens"><color rgba="0.35 0.55 0.75 1.0"/></material></visual>
    <collision name="head_collision_0"><origin xyz="-0.07 0 0.055" rpy="0 0 0"/><geometry><box size="0.17 0.27 0.16"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="hokuyo_link">
    <inertial><origin xyz="0.012428 0.0004084 -0.0041835" rpy="0 0 0"/><mass value="0.057664"/><inertia ixx="3.7174e-05" ixy="4.9927e-08" ixz="1.1015e-05" iyy="4.2412e-05" iyz="-9.817e-09" izz="4.167e-05"/></inertial>
    <visual name="hokuyo_link_visual_0"><origin xyz="0.02 0 0" rpy="0 1.570796326795 0"/><geometry><cylinder radius="0.035" length="0.07"/></geometry><material name="sensor"><color rgba="0.08 0.08 0.08 1.0"/></material></visual>
  </link>
  <link name="head_hokuyo_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
  </link>
  <link name="left_camera_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="right_camera_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="center_top_led_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="center_bottom_led_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="left_led_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="right_led_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="l_hand_force_torque">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
    <visual name="l_hand_force_torque_visual_0"><origin xyz="0 0.06 0" rpy="0 0 0"/><geometry><box size="0.2 0.12 0.08"/></geometry><material name="gripper"><color rgba="0.85 0.45 0.1 1.0"/></material></visual>
    <collision name="l_hand_force_torque_collision_0"><origin xyz="0 0.06 0" rpy="0 0 0"/><geometry><box size="0.2 0.12 0.08"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_hand_force_torque">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
    <visual name="r_hand_force_torque_visual_0"><origin xyz="0 0.06 0" rpy="0 0 0"/><geometry><box size="0.2 0.12 0.08"/></geometry><material name="gripper"><color rgba="0.85 0.45 0.1 1.0"/></material></visual>
    <collision name="r_hand_force_torque_collision_0"><origin xyz="0 0.06 0" rpy="0 0 0"/><geometry><box size="0.2 0.12 0.08"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_finger_1">
    <inertial><origin xyz="0.01 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.00015" ixy="0" ixz="0" iyy="3.33e-05" iyz="0" izz="0.000123"/></inertial>
    <visual name="l_finger_1_visual_0"><origin xyz="0.01 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.12 0.06"/></geometry><material name="gripper"><color rgba="0.85 0.45 0.1 1.0"/></material></visual>
    <collision name="l_finger_1_collision_0"><origin xyz="0.01 -0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_1_collision_1"><origin xyz="0.01 -0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_1_collision_2"><origin xyz="0.01 0 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_1_collision_3"><origin xyz="0.01 0 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_1_collision_4"><origin xyz="0.01 0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_1_collision_5"><origin xyz="0.01 0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="l_finger_2">
    <inertial><origin xyz="-0.01 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.00015" ixy="0" ixz="0" iyy="3.33e-05" iyz="0" izz="0.000123"/></inertial>
    <visual name="l_finger_2_visual_0"><origin xyz="-0.01 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.12 0.06"/></geometry><material name="gripper"><color rgba="0.85 0.45 0.1 1.0"/></material></visual>
    <collision name="l_finger_2_collision_0"><origin xyz="-0.01 -0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_2_collision_1"><origin xyz="-0.01 -0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_2_collision_2"><origin xyz="-0.01 0 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_2_collision_3"><origin xyz="-0.01 0 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_2_collision_4"><origin xyz="-0.01 0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="l_finger_2_collision_5"><origin xyz="-0.01 0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_finger_1">
    <inertial><origin xyz="0.01 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.00015" ixy="0" ixz="0" iyy="3.33e-05" iyz="0" izz="0.000123"/></inertial>
    <visual name="r_finger_1_visual_0"><origin xyz="0.01 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.12 0.06"/></geometry><material name="gripper"><color rgba="0.85 0.45 0.1 1.0"/></material></visual>
    <collision name="r_finger_1_collision_0"><origin xyz="0.01 -0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_1_collision_1"><origin xyz="0.01 -0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_1_collision_2"><origin xyz="0.01 0 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_1_collision_3"><origin xyz="0.01 0 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_1_collision_4"><origin xyz="0.01 0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_1_collision_5"><origin xyz="0.01 0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <link name="r_finger_2">
    <inertial><origin xyz="-0.01 0 0" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="0.00015" ixy="0" ixz="0" iyy="3.33e-05" iyz="0" izz="0.000123"/></inertial>
    <visual name="r_finger_2_visual_0"><origin xyz="-0.01 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.12 0.06"/></geometry><material name="gripper"><color rgba="0.85 0.45 0.1 1.0"/></material></visual>
    <collision name="r_finger_2_collision_0"><origin xyz="-0.01 -0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_2_collision_1"><origin xyz="-0.01 -0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_2_collision_2"><origin xyz="-0.01 0 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_2_collision_3"><origin xyz="-0.01 0 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_2_collision_4"><origin xyz="-0.01 0.04 -0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
    <collision name="r_finger_2_collision_5"><origin xyz="-0.01 0.04 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><drake:proximity_properties><drake:mu_static value="1.0"/><drake:mu_dynamic value="1.0"/></drake:proximity_properties></collision>
  </link>
  <joint name="back_bkx" type="revolute">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="mtorso"/><child link="utorso"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-0.523599" upper="0.523599" velocity="12.0" effort="300.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="back_bky" type="revolute">
    <origin xyz="0 0 0.162" rpy="0 0 0"/>
    <parent link="ltorso"/><child link="mtorso"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-0.219388" upper="0.538783" velocity="9.0" effort="445.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="back_bkz" type="revolute">
    <origin xyz="-0.0125 0 0" rpy="0 0 0"/>
    <parent link="pelvis"/><child link="ltorso"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.663225" upper="0.663225" velocity="12.0" effort="106.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_elx" type="revolute">
    <origin xyz="0 -0.119 0.0092" rpy="0 0 0"/>
    <parent link="l_uarm"/><child link="l_larm"/>
    <axis xyz="-1.0 0 0"/>
    <limit lower="0" upper="2.35619" velocity="12.0" effort="112.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_ely" type="revolute">
    <origin xyz="0 -0.187 -0.016" rpy="0 0 0"/>
    <parent link="l_scap"/><child link="l_uarm"/>
    <axis xyz="0 -1.0 0"/>
    <limit lower="0" upper="3.14159" velocity="12.0" effort="63.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_shx" type="revolute">
    <origin xyz="0 -0.11 -0.245" rpy="0 0 0"/>
    <parent link="l_clav"/><child link="l_scap"/>
    <axis xyz="-1.0 0 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="12.0" effort="99.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_shz" type="revolute">
    <origin xyz="0.1406 0.2256 0.4776" rpy="0 0 -3.14159265359"/>
    <parent link="utorso"/><child link="l_clav"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-1.5708" upper="0.785398" velocity="12.0" effort="87.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_mwx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_ufarm"/><child link="l_lfarm"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-1.7628" upper="1.7628" velocity="10.0" effort="25.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_uwy" type="revolute">
    <origin xyz="0 -0.29955 -0.00921" rpy="-3.14159265359 -0.0 3.14159265359"/>
    <parent link="l_larm"/><child link="l_ufarm"/>
    <axis xyz="0 -1.0 0"/>
    <limit lower="-3.011" upper="3.011" velocity="10.0" effort="25.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_lwy" type="revolute">
    <origin xyz="0 0 0" rpy="-3.14159265359 -0.0 3.14159265359"/>
    <parent link="l_lfarm"/><child link="l_hand"/>
    <axis xyz="0 -1.0 0"/>
    <limit lower="-2.9671" upper="2.9671" velocity="10.0" effort="25.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_akx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_talus"/><child link="l_foot"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-0.8" upper="0.8" velocity="12.0" effort="360.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_aky" type="revolute">
    <origin xyz="0 0 -0.422" rpy="0 0 0"/>
    <parent link="l_lleg"/><child link="l_talus"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-1.0" upper="0.7" velocity="12.0" effort="740.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_hpx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_uglut"/><child link="l_lglut"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-0.523599" upper="0.523599" velocity="12.0" effort="530.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_hpy" type="revolute">
    <origin xyz="0.05 0.0225 -0.066" rpy="0 0 0"/>
    <parent link="l_lglut"/><child link="l_uleg"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-1.61234" upper="0.65764" velocity="12.0" effort="840.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_hpz" type="revolute">
    <origin xyz="0 0.089 0" rpy="0 0 0"/>
    <parent link="pelvis"/><child link="l_uglut"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.174358" upper="0.786794" velocity="12.0" effort="275.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_kny" type="revolute">
    <origin xyz="-0.05 0 -0.374" rpy="0 0 0"/>
    <parent link="l_uleg"/><child link="l_lleg"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="0" upper="2.35637" velocity="12.0" effort="890.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="neck_ay" type="revolute">
    <origin xyz="0.2546 0 0.6215" rpy="0 0 0"/>
    <parent link="utorso"/><child link="head"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-0.602139" upper="1.14319" velocity="6.28" effort="25.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_elx" type="revolute">
    <origin xyz="0 -0.119 0.0092" rpy="0 0 0"/>
    <parent link="r_uarm"/><child link="r_larm"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-2.35619" upper="0" velocity="12.0" effort="112.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_ely" type="revolute">
    <origin xyz="0 -0.187 -0.016" rpy="0 0 0"/>
    <parent link="r_scap"/><child link="r_uarm"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="0" upper="3.14159" velocity="12.0" effort="63.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_shx" type="revolute">
    <origin xyz="0 -0.11 -0.245" rpy="0 0 0"/>
    <parent link="r_clav"/><child link="r_scap"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="12.0" effort="99.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_shz" type="revolute">
    <origin xyz="0.1406 -0.2256 0.4776" rpy="0 0 0"/>
    <parent link="utorso"/><child link="r_clav"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.785398" upper="1.5708" velocity="12.0" effort="87.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_mwx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_ufarm"/><child link="r_lfarm"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-1.7628" upper="1.7628" velocity="10.0" effort="25.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_uwy" type="revolute">
    <origin xyz="0 -0.29955 -0.00921" rpy="0 0 0"/>
    <parent link="r_larm"/><child link="r_ufarm"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-3.011" upper="3.011" velocity="10.0" effort="25.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_lwy" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_lfarm"/><child link="r_hand"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-2.9671" upper="2.9671" velocity="10.0" effort="25.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_akx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_talus"/><child link="r_foot"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-0.8" upper="0.8" velocity="12.0" effort="360.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_aky" type="revolute">
    <origin xyz="0 0 -0.422" rpy="0 0 0"/>
    <parent link="r_lleg"/><child link="r_talus"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-1.0" upper="0.7" velocity="12.0" effort="740.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_hpx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_uglut"/><child link="r_lglut"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="-0.523599" upper="0.523599" velocity="12.0" effort="530.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_hpy" type="revolute">
    <origin xyz="0.05 -0.0225 -0.066" rpy="0 0 0"/>
    <parent link="r_lglut"/><child link="r_uleg"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="-1.61234" upper="0.65764" velocity="12.0" effort="840.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_hpz" type="revolute">
    <origin xyz="0 -0.089 0" rpy="0 0 0"/>
    <parent link="pelvis"/><child link="r_uglut"/>
    <axis xyz="0 0 1.0"/>
    <limit lower="-0.786794" upper="0.174358" velocity="12.0" effort="275.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_kny" type="revolute">
    <origin xyz="-0.05 0 -0.374" rpy="0 0 0"/>
    <parent link="r_uleg"/><child link="r_lleg"/>
    <axis xyz="0 1.0 0"/>
    <limit lower="0" upper="2.35637" velocity="12.0" effort="890.0"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_situational_awareness_camera_joint" type="fixed">
    <origin xyz="0.155 -0.121 0.785" rpy="0 0 -1.309"/>
    <parent link="utorso"/><child link="r_situational_awareness_camera_link"/>
  </joint>
  <joint name="l_situational_awareness_camera_joint" type="fixed">
    <origin xyz="0.155 0.121 0.785" rpy="0 0 1.309"/>
    <parent link="utorso"/><child link="l_situational_awareness_camera_link"/>
  </joint>
  <joint name="post_spindle_cal_yaw_joint" type="fixed">
    <origin xyz="-0.0446 0 0.088" rpy="0 0 0"/>
    <parent link="head"/><child link="hokuyo_link"/>
  </joint>
  <joint name="head_hokuyo_fixed_joint" type="fixed">
    <origin xyz="0.03 0 0.015" rpy="0 0 0"/>
    <parent link="hokuyo_link"/><child link="head_hokuyo_frame"/>
  </joint>
  <joint name="left_camera_frame_joint" type="fixed">
    <origin xyz="0 0.035 -0.002" rpy="0 0 0"/>
    <parent link="head"/><child link="left_camera_frame"/>
  </joint>
  <joint name="right_camera_frame_joint" type="fixed">
    <origin xyz="0 -0.035 -0.002" rpy="0 0 0"/>
    <parent link="head"/><child link="right_camera_frame"/>
  </joint>
  <joint name="center_top_led_frame_joint" type="fixed">
    <origin xyz="0.01125 0 0.0105" rpy="0 0 0"/>
    <parent link="head"/><child link="center_top_led_frame"/>
  </joint>
  <joint name="center_bottom_led_frame_joint" type="fixed">
    <origin xyz="0.01125 0 -0.0155" rpy="0 0 0"/>
    <parent link="head"/><child link="center_bottom_led_frame"/>
  </joint>
  <joint name="left_led_frame_joint" type="fixed">
    <origin xyz="-0.01443 0.07452 0.050346" rpy="0 -0.15 0.53"/>
    <parent link="head"/><child link="left_led_frame"/>
  </joint>
  <joint name="right_led_frame_joint" type="fixed">
    <origin xyz="-0.01443 -0.07452 0.050346" rpy="0 -0.15 -0.53"/>
    <parent link="head"/><child link="right_led_frame"/>
  </joint>
  <joint name="l_hand_force_torque_joint" type="fixed">
    <origin xyz="0 -0.1245 0" rpy="0 0 3.141592"/>
    <parent link="l_hand"/><child link="l_hand_force_torque"/>
  </joint>
  <joint name="r_hand_force_torque_joint" type="fixed">
    <origin xyz="0 -0.1245 0" rpy="0 0 3.141592"/>
    <parent link="r_hand"/><child link="r_hand_force_torque"/>
  </joint>
  <joint name="l_finger_1_joint" type="prismatic">
    <origin xyz="0.08 0.18 0" rpy="0 0 0"/>
    <parent link="l_hand_force_torque"/><child link="l_finger_1"/>
    <axis xyz="-1.0 0 0"/>
    <limit lower="0" upper="0.08" velocity="0.25" effort="80.0"/>
    <dynamics damping="2.0" friction="0"/>
  </joint>
  <joint name="l_finger_2_joint" type="prismatic">
    <origin xyz="-0.08 0.18 0" rpy="0 0 0"/>
    <parent link="l_hand_force_torque"/><child link="l_finger_2"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="0" upper="0.08" velocity="0.25" effort="80.0"/>
    <dynamics damping="2.0" friction="0"/>
  </joint>
  <joint name="r_finger_1_joint" type="prismatic">
    <origin xyz="0.08 0.18 0" rpy="0 0 0"/>
    <parent link="r_hand_force_torque"/><child link="r_finger_1"/>
    <axis xyz="-1.0 0 0"/>
    <limit lower="0" upper="0.08" velocity="0.25" effort="80.0"/>
    <dynamics damping="2.0" friction="0"/>
  </joint>
  <joint name="r_finger_2_joint" type="prismatic">
    <origin xyz="-0.08 0.18 0" rpy="0 0 0"/>
    <parent link="r_hand_force_torque"/><child link="r_finger_2"/>
    <axis xyz="1.0 0 0"/>
    <limit lower="0" upper="0.08" velocity="0.25" effort="80.0"/>
    <dynamics damping="2.0" friction="0"/>
  </joint>
  <transmission name="back_bkx_trans" type="SimpleTransmission"><joint name="back_bkx"/><actuator name="back_bkx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="back_bky_trans" type="SimpleTransmission"><joint name="back_bky"/><actuator name="back_bky_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="back_bkz_trans" type="SimpleTransmission"><joint name="back_bkz"/><actuator name="back_bkz_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_arm_elx_trans" type="SimpleTransmission"><joint name="l_arm_elx"/><actuator name="l_arm_elx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_arm_ely_trans" type="SimpleTransmission"><joint name="l_arm_ely"/><actuator name="l_arm_ely_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_arm_shx_trans" type="SimpleTransmission"><joint name="l_arm_shx"/><actuator name="l_arm_shx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_arm_shz_trans" type="SimpleTransmission"><joint name="l_arm_shz"/><actuator name="l_arm_shz_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_arm_mwx_trans" type="SimpleTransmission"><joint name="l_arm_mwx"/><actuator name="l_arm_mwx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_arm_uwy_trans" type="SimpleTransmission"><joint name="l_arm_uwy"/><actuator name="l_arm_uwy_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_arm_lwy_trans" type="SimpleTransmission"><joint name="l_arm_lwy"/><actuator name="l_arm_lwy_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_leg_akx_trans" type="SimpleTransmission"><joint name="l_leg_akx"/><actuator name="l_leg_akx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_leg_aky_trans" type="SimpleTransmission"><joint name="l_leg_aky"/><actuator name="l_leg_aky_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_leg_hpx_trans" type="SimpleTransmission"><joint name="l_leg_hpx"/><actuator name="l_leg_hpx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_leg_hpy_trans" type="SimpleTransmission"><joint name="l_leg_hpy"/><actuator name="l_leg_hpy_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_leg_hpz_trans" type="SimpleTransmission"><joint name="l_leg_hpz"/><actuator name="l_leg_hpz_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_leg_kny_trans" type="SimpleTransmission"><joint name="l_leg_kny"/><actuator name="l_leg_kny_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="neck_ay_trans" type="SimpleTransmission"><joint name="neck_ay"/><actuator name="neck_ay_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_arm_elx_trans" type="SimpleTransmission"><joint name="r_arm_elx"/><actuator name="r_arm_elx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_arm_ely_trans" type="SimpleTransmission"><joint name="r_arm_ely"/><actuator name="r_arm_ely_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_arm_shx_trans" type="SimpleTransmission"><joint name="r_arm_shx"/><actuator name="r_arm_shx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_arm_shz_trans" type="SimpleTransmission"><joint name="r_arm_shz"/><actuator name="r_arm_shz_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_arm_mwx_trans" type="SimpleTransmission"><joint name="r_arm_mwx"/><actuator name="r_arm_mwx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_arm_uwy_trans" type="SimpleTransmission"><joint name="r_arm_uwy"/><actuator name="r_arm_uwy_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_arm_lwy_trans" type="SimpleTransmission"><joint name="r_arm_lwy"/><actuator name="r_arm_lwy_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_leg_akx_trans" type="SimpleTransmission"><joint name="r_leg_akx"/><actuator name="r_leg_akx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_leg_aky_trans" type="SimpleTransmission"><joint name="r_leg_aky"/><actuator name="r_leg_aky_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_leg_hpx_trans" type="SimpleTransmission"><joint name="r_leg_hpx"/><actuator name="r_leg_hpx_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_leg_hpy_trans" type="SimpleTransmission"><joint name="r_leg_hpy"/><actuator name="r_leg_hpy_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_leg_hpz_trans" type="SimpleTransmission"><joint name="r_leg_hpz"/><actuator name="r_leg_hpz_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_leg_kny_trans" type="SimpleTransmission"><joint name="r_leg_kny"/><actuator name="r_leg_kny_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_finger_1_joint_trans" type="SimpleTransmission"><joint name="l_finger_1_joint"/><actuator name="l_finger_1_joint_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="l_finger_2_joint_trans" type="SimpleTransmission"><joint name="l_finger_2_joint"/><actuator name="l_finger_2_joint_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_finger_1_joint_trans" type="SimpleTransmission"><joint name="r_finger_1_joint"/><actuator name="r_finger_1_joint_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <transmission name="r_finger_2_joint_trans" type="SimpleTransmission"><joint name="r_finger_2_joint"/><actuator name="r_finger_2_joint_motor"/><mechanicalReduction>1</mechanicalReduction></transmission>
  <frame name="r_situational_awareness_camera_optical_frame" link="r_situational_awareness_camera_link" xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  <frame name="l_situational_awareness_camera_optical_frame" link="l_situational_awareness_camera_link" xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  <frame name="pre_spindle" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="pre_spindle_cal_x" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="pre_spindle_cal_y" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="pre_spindle_cal_z" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="pre_spindle_cal_roll" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="pre_spindle_cal_pitch" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="pre_spindle_cal_yaw" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="post_spindle" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="post_spindle_cal_x" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="post_spindle_cal_y" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="post_spindle_cal_z" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="post_spindle_cal_roll" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="post_spindle_cal_pitch" link="head" xyz="-0.0446 0 0.088" rpy="0 0 0"/>
  <frame name="left_camera_optical_frame" link="left_camera_frame" xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  <frame name="right_camera_optical_frame" link="right_camera_frame" xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  <frame name="left_palm" link="l_hand_force_torque" xyz="0 0 0" rpy="0 0 0"/>
  <frame name="right_palm" link="r_hand_force_torque" xyz="0 0 0" rpy="0 0 0"/>
  <frame name="l_hand_face" link="l_hand_force_torque" xyz="0 0.12 0" rpy="0 0 0"/>
  <frame name="l_hand_gripper" link="l_hand_force_torque" xyz="0 0.18 0" rpy="0 0 0"/>
  <frame name="l_hand_camera_link" link="l_hand_force_torque" xyz="-0.09892 0.01431 0" rpy="-1.57079 0 1.5708"/>
  <frame name="l_hand_camera_optical_frame" link="l_hand_force_torque" xyz="-0.09892 0.01431 0" rpy="-2.356188163382 -1.570787379356 0.785401836607"/>
  <frame name="r_hand_face" link="r_hand_force_torque" xyz="0 0.12 0" rpy="0 0 0"/>
  <frame name="r_hand_gripper" link="r_hand_force_torque" xyz="0 0.18 0" rpy="0 0 0"/>
  <frame name="r_hand_camera_link" link="r_hand_force_torque" xyz="0.09892 0.01431 0" rpy="1.57079 0 1.5708"/>
  <frame name="r_hand_camera_optical_frame" link="r_hand_force_torque" xyz="0.09892 0.01431 0" rpy="-0.785391836622 1.570787379356 0.785401836604"/>
  <frame name="l_foot_sole" link="l_foot" xyz="0.0426 0.0017 -0.07645" rpy="0 0 0"/>
  <frame name="r_foot_sole" link="r_foot" xyz="0.0426 -0.0017 -0.07645" rpy="0 0 0"/>
  <frame name="l_foot_toe" link="l_foot" xyz="0.1728 0.0017 -0.07645" rpy="0 0 0"/>
  <frame name="r_foot_toe" link="r_foot" xyz="0.1728 -0.0017 -0.07645" rpy="0 0 0"/>
  <frame name="l_palm" link="l_hand_force_torque" xyz="0 0.12 0" rpy="0 0 0"/>
  <frame name="l_grasp" link="l_hand_force_torque" xyz="0 0.18 0" rpy="0 0 0"/>
  <frame name="r_palm" link="r_hand_force_torque" xyz="0 0.12 0" rpy="0 0 0"/>
  <frame name="r_grasp" link="r_hand_force_torque" xyz="0 0.18 0" rpy="0 0 0"/>
  <frame name="lidar" link="head_hokuyo_frame" xyz="0 0 0" rpy="0 0 0"/>
  <drake:collision_filter_group name="core">
    <drake:member link="pelvis"/>
    <drake:member link="utorso"/>
    <drake:member link="ltorso"/>
    <drake:member link="mtorso"/>
    <drake:member link="head"/>
    <drake:member link="hokuyo_link"/>
    <drake:ignored_collision_filter_group name="core"/>
    <drake:ignored_collision_filter_group name="l_shoulder"/>
    <drake:ignored_collision_filter_group name="l_thigh"/>
    <drake:ignored_collision_filter_group name="r_shoulder"/>
    <drake:ignored_collision_filter_group name="r_thigh"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="l_shoulder">
    <drake:member link="l_clav"/>
    <drake:member link="l_scap"/>
    <drake:member link="l_uarm"/>
    <drake:ignored_collision_filter_group name="core"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="r_shoulder">
    <drake:member link="r_clav"/>
    <drake:member link="r_scap"/>
    <drake:member link="r_uarm"/>
    <drake:ignored_collision_filter_group name="core"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="l_arm">
    <drake:member link="l_clav"/>
    <drake:member link="l_scap"/>
    <drake:member link="l_uarm"/>
    <drake:member link="l_larm"/>
    <drake:member link="l_ufarm"/>
    <drake:member link="l_lfarm"/>
    <drake:member link="l_hand"/>
    <drake:member link="l_hand_force_torque"/>
    <drake:member link="l_finger_1"/>
    <drake:member link="l_finger_2"/>
    <drake:ignored_collision_filter_group name="l_arm"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="r_arm">
    <drake:member link="r_clav"/>
    <drake:member link="r_scap"/>
    <drake:member link="r_uarm"/>
    <drake:member link="r_larm"/>
    <drake:member link="r_ufarm"/>
    <drake:member link="r_lfarm"/>
    <drake:member link="r_hand"/>
    <drake:member link="r_hand_force_torque"/>
    <drake:member link="r_finger_1"/>
    <drake:member link="r_finger_2"/>
    <drake:ignored_collision_filter_group name="r_arm"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="l_thigh">
    <drake:member link="l_uglut"/>
    <drake:member link="l_lglut"/>
    <drake:member link="l_uleg"/>
    <drake:ignored_collision_filter_group name="core"/>
    <drake:ignored_collision_filter_group name="l_shin"/>
    <drake:ignored_collision_filter_group name="l_thigh"/>
    <drake:ignored_collision_filter_group name="r_thigh"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="r_thigh">
    <drake:member link="r_uglut"/>
    <drake:member link="r_lglut"/>
    <drake:member link="r_uleg"/>
    <drake:ignored_collision_filter_group name="core"/>
    <drake:ignored_collision_filter_group name="l_thigh"/>
    <drake:ignored_collision_filter_group name="r_shin"/>
    <drake:ignored_collision_filter_group name="r_thigh"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="l_shin">
    <drake:member link="l_lleg"/>
    <drake:member link="l_talus"/>
    <drake:member link="l_foot"/>
    <drake:ignored_collision_filter_group name="l_shin"/>
    <drake:ignored_collision_filter_group name="l_thigh"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="r_shin">
    <drake:member link="r_lleg"/>
    <drake:member link="r_talus"/>
    <drake:member link="r_foot"/>
    <drake:ignored_collision_filter_group name="r_shin"/>
    <drake:ignored_collision_filter_group name="r_thigh"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="feet">
    <drake:member link="l_foot"/>
    <drake:member link="r_foot"/>
    <drake:ignored_collision_filter_group name="feet"/>
  </drake:collision_filter_group>
</robot>
