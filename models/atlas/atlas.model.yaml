# Atlas v5 (DRC Finals) parameter table: the single reviewable source of
# models/atlas/atlas.urdf. Regenerate with `python tools/gen_robot_model.py`.
#
# Kinematic and inertial figures (joint origins, axes, limits, link masses,
# inertias, frames) follow Drake's public Atlas model so that planning and
# control results carry over; geometry is our own, made of primitives.
#
# Conventions: lengths in m, angles in rad, masses in kg, inertias in kg m^2
# about the centre of mass expressed in the link frame; `xyz`/`rpy` are the
# pose of a child (joint, frame, shape) in its parent; `rpy` is fixed-axis
# roll-pitch-yaw as in URDF. Shapes: box [x, y, z], sphere r, cylinder and
# capsule {radius, length} along their z axis. A collision shape with
# `role: sole` is a contact point of a foot (a sphere of radius 0).
name: atlas

materials:
  shell: [0.82, 0.82, 0.84, 1.0]
  joint: [0.22, 0.22, 0.25, 1.0]
  accent: [0.18, 0.32, 0.58, 1.0]
  sensor: [0.08, 0.08, 0.08, 1.0]
  lens: [0.35, 0.55, 0.75, 1.0]
  gripper: [0.85, 0.45, 0.10, 1.0]
  foot: [0.30, 0.30, 0.33, 1.0]

# Contact properties given to every collision shape.
contact:
  mu_static: 1.0
  mu_dynamic: 1.0

links:
  l_clav:
    mass: 4.466
    com: [0, 0, -0.084]
    inertia: {ixx: 0.011, iyy: 0.009, izz: 0.004, ixy: 0, ixz: 0, iyz: 0.004}
    visual:
      - {box: [0.11, 0.12, 0.16], xyz: [0.0, -0.07, -0.2], material: joint}
    collision:
      - {box: [0.11, 0.12, 0.16], xyz: [0.0, -0.07, -0.2]}
  l_foot:
    mass: 2.41
    com: [0.027, 0, -0.067]
    inertia: {ixx: 0.002, iyy: 0.007, izz: 0.008, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.264, 0.136, 0.07], xyz: [0.041, 0.002, -0.04145], material: foot}
    collision:
      - {sphere: 0, xyz: [-0.0876, 0.066, -0.07645], role: sole}
      - {sphere: 0, xyz: [-0.0876, -0.0626, -0.07645], role: sole}
      - {sphere: 0, xyz: [0.1728, 0.066, -0.07645], role: sole}
      - {sphere: 0, xyz: [0.1728, -0.0626, -0.07645], role: sole}
  l_hand:
    mass: 0.5839
    com: [0.00016, -0.08159, 2.0e-05]
    inertia: {ixx: 0.000388, iyy: 0.000477, izz: 0.000379, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.045, length: 0.08}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0], material: joint}
    collision:
      - {capsule: {radius: 0.045, length: 0.06}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0]}
  l_larm:
    mass: 3.248
    com: [0, 0, 0]
    inertia: {ixx: 0.00265, iyy: 0.00446, izz: 0.00446, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.055, length: 0.18}, xyz: [0, -0.06, 0], rpy: [1.5707963267948966, 0, 0], material: shell}
    collision:
      - {capsule: {radius: 0.055, length: 0.12}, xyz: [0, -0.06, 0], rpy: [1.5707963267948966, 0, 0]}
  l_lfarm:
    mass: 0.648
    com: [0.00017, -0.02515, 0.00163]
    inertia: {ixx: 0.000764, iyy: 0.000429, izz: 0.000825, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.048, length: 0.1}, xyz: [0, -0.03, 0], rpy: [1.5707963267948966, 0, 0], material: joint}
  l_lglut:
    mass: 0.898
    com: [0.0133341, 0.0170484, -0.0312052]
    inertia: {ixx: 0.000691326, iyy: 0.00126856, izz: 0.00106487, ixy: -2.24344e-05, ixz: 2.50508e-06, iyz: 0.000137862}
    visual:
      - {box: [0.1, 0.06, 0.1], xyz: [0.02, 0, -0.04], material: joint}
  l_lleg:
    mass: 4.515
    com: [0.001, 0, -0.187]
    inertia: {ixx: 0.077, iyy: 0.076, izz: 0.01, ixy: 0, ixz: -0.003, iyz: 0}
    visual:
      - {capsule: {radius: 0.06, length: 0.34}, xyz: [0.02, 0, -0.21], material: shell}
    collision:
      - {capsule: {radius: 0.055, length: 0.3}, xyz: [0.02, 0, -0.21]}
  l_scap:
    mass: 3.899
    com: [0, 0, 0]
    inertia: {ixx: 0.00319, iyy: 0.00583, izz: 0.00583, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.065, length: 0.22}, xyz: [0, -0.09, 0], rpy: [1.5707963267948966, 0, 0], material: shell}
    collision:
      - {capsule: {radius: 0.065, length: 0.16}, xyz: [0, -0.09, 0], rpy: [1.5707963267948966, 0, 0]}
  l_talus:
    mass: 0.125
    com: [0, 0, 0]
    inertia: {ixx: 1.01674e-05, iyy: 8.42775e-06, izz: 1.30101e-05, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.03, length: 0.06}, xyz: [0, 0, 0], rpy: [0, 1.5707963267948966, 0], material: joint}
  l_uarm:
    mass: 4.386
    com: [0, 0.065, 0]
    inertia: {ixx: 0.00656, iyy: 0.00358, izz: 0.00656, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.06, length: 0.16}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0], material: joint}
    collision:
      - {capsule: {radius: 0.06, length: 0.1}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0]}
  l_ufarm:
    mass: 2.4798
    com: [0.00015, 0.08296, 0.00037]
    inertia: {ixx: 0.012731, iyy: 0.002857, izz: 0.011948, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.05, length: 0.18}, xyz: [0, 0.065, 0], rpy: [1.5707963267948966, 0, 0], material: shell}
    collision:
      - {capsule: {radius: 0.05, length: 0.12}, xyz: [0, 0.065, 0], rpy: [1.5707963267948966, 0, 0]}
  l_uglut:
    mass: 1.959
    com: [0.00529262, -0.00344732, 0.00313046]
    inertia: {ixx: 0.00074276, iyy: 0.000688179, izz: 0.00041242, ixy: -3.79607e-08, ixz: -2.79549e-05, iyz: -3.2735e-08}
    visual:
      - {sphere: 0.05, xyz: [0, 0, 0], material: joint}
  l_uleg:
    mass: 8.204
    com: [0, 0, -0.21]
    inertia: {ixx: 0.09, iyy: 0.09, izz: 0.02, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {capsule: {radius: 0.08, length: 0.3}, xyz: [-0.02, 0, -0.19], material: shell}
    collision:
      - {capsule: {radius: 0.075, length: 0.28}, xyz: [-0.02, 0, -0.19]}
  ltorso:
    mass: 2.27
    com: [-0.0112984, -3.15366e-06, 0.0746835]
    inertia: {ixx: 0.0039092, iyy: 0.00341694, izz: 0.00174492, ixy: -5.04491e-08, ixz: -0.000342157, iyz: 4.87119e-07}
    visual:
      - {cylinder: {radius: 0.055, length: 0.12}, xyz: [0, 0, 0.08], material: joint}
  mtorso:
    mass: 0.799
    com: [-0.00816266, -0.0131245, 0.0305974]
    inertia: {ixx: 0.000454181, iyy: 0.000483282, izz: 0.000444215, ixy: -6.10764e-05, ixz: 3.94009e-05, iyz: 5.27463e-05}
    visual:
      - {sphere: 0.05, xyz: [0, 0, 0.02], material: joint}
  pelvis:
    mass: 9.509
    com: [0.0111, 0, 0.0271]
    inertia: {ixx: 0.1244, iyy: 0.0958, izz: 0.1167, ixy: 0.0008, ixz: -0.0007, iyz: -0.0005}
    visual:
      - {box: [0.26, 0.34, 0.2], xyz: [0.0, 0, -0.01], material: shell}
      - {cylinder: {radius: 0.07, length: 0.3}, xyz: [0, 0, -0.05], rpy: [1.5707963267948966, 0, 0], material: joint}
    collision:
      - {box: [0.28, 0.36, 0.22], xyz: [0.0, 0, -0.01]}
  r_clav:
    mass: 4.466
    com: [0, 0, -0.084]
    inertia: {ixx: 0.011, iyy: 0.009, izz: 0.004, ixy: 0, ixz: 0, iyz: 0.004}
    visual:
      - {box: [0.11, 0.12, 0.16], xyz: [0.0, -0.07, -0.2], material: joint}
    collision:
      - {box: [0.11, 0.12, 0.16], xyz: [0.0, -0.07, -0.2]}
  r_foot:
    mass: 2.41
    com: [0.027, 0, -0.067]
    inertia: {ixx: 0.002, iyy: 0.007, izz: 0.008, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.264, 0.136, 0.07], xyz: [0.041, -0.002, -0.04145], material: foot}
    collision:
      - {sphere: 0, xyz: [-0.0876, 0.0626, -0.07645], role: sole}
      - {sphere: 0, xyz: [-0.0876, -0.066, -0.07645], role: sole}
      - {sphere: 0, xyz: [0.1728, 0.0626, -0.07645], role: sole}
      - {sphere: 0, xyz: [0.1728, -0.066, -0.07645], role: sole}
  r_hand:
    mass: 0.5839
    com: [0.00016, -0.08159, 2.0e-05]
    inertia: {ixx: 0.000388, iyy: 0.000477, izz: 0.000379, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.045, length: 0.08}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0], material: joint}
    collision:
      - {capsule: {radius: 0.045, length: 0.06}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0]}
  r_larm:
    mass: 3.248
    com: [0, 0, 0]
    inertia: {ixx: 0.00265, iyy: 0.00446, izz: 0.00446, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.055, length: 0.18}, xyz: [0, -0.06, 0], rpy: [1.5707963267948966, 0, 0], material: shell}
    collision:
      - {capsule: {radius: 0.055, length: 0.12}, xyz: [0, -0.06, 0], rpy: [1.5707963267948966, 0, 0]}
  r_lfarm:
    mass: 0.648
    com: [0.00017, -0.02515, 0.00163]
    inertia: {ixx: 0.000764, iyy: 0.000429, izz: 0.000825, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.048, length: 0.1}, xyz: [0, -0.03, 0], rpy: [1.5707963267948966, 0, 0], material: joint}
  r_lglut:
    mass: 0.898
    com: [0.0133341, -0.0170484, -0.0312052]
    inertia: {ixx: 0.000691326, iyy: 0.00126856, izz: 0.00106487, ixy: 2.24344e-05, ixz: 2.50508e-06, iyz: -0.000137862}
    visual:
      - {box: [0.1, 0.06, 0.1], xyz: [0.02, 0, -0.04], material: joint}
  r_lleg:
    mass: 4.515
    com: [0.001, 0, -0.187]
    inertia: {ixx: 0.077, iyy: 0.076, izz: 0.01, ixy: 0, ixz: -0.003, iyz: 0}
    visual:
      - {capsule: {radius: 0.06, length: 0.34}, xyz: [0.02, 0, -0.21], material: shell}
    collision:
      - {capsule: {radius: 0.055, length: 0.3}, xyz: [0.02, 0, -0.21]}
  r_scap:
    mass: 3.899
    com: [0, 0, 0]
    inertia: {ixx: 0.00319, iyy: 0.00583, izz: 0.00583, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.065, length: 0.22}, xyz: [0, -0.09, 0], rpy: [1.5707963267948966, 0, 0], material: shell}
    collision:
      - {capsule: {radius: 0.065, length: 0.16}, xyz: [0, -0.09, 0], rpy: [1.5707963267948966, 0, 0]}
  r_talus:
    mass: 0.125
    com: [0, 0, 0]
    inertia: {ixx: 1.01674e-05, iyy: 8.42775e-06, izz: 1.30101e-05, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.03, length: 0.06}, xyz: [0, 0, 0], rpy: [0, 1.5707963267948966, 0], material: joint}
  r_uarm:
    mass: 4.386
    com: [0, 0.065, 0]
    inertia: {ixx: 0.00656, iyy: 0.00358, izz: 0.00656, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.06, length: 0.16}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0], material: joint}
    collision:
      - {capsule: {radius: 0.06, length: 0.1}, xyz: [0, -0.08, 0], rpy: [1.5707963267948966, 0, 0]}
  r_ufarm:
    mass: 2.4798
    com: [0.00015, 0.08296, 0.00037]
    inertia: {ixx: 0.012731, iyy: 0.002857, izz: 0.011948, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {cylinder: {radius: 0.05, length: 0.18}, xyz: [0, 0.065, 0], rpy: [1.5707963267948966, 0, 0], material: shell}
    collision:
      - {capsule: {radius: 0.05, length: 0.12}, xyz: [0, 0.065, 0], rpy: [1.5707963267948966, 0, 0]}
  r_uglut:
    mass: 1.959
    com: [0.00529262, 0.00344732, 0.00313046]
    inertia: {ixx: 0.00074276, iyy: 0.000688179, izz: 0.00041242, ixy: 3.79607e-08, ixz: -2.79549e-05, iyz: 3.2735e-08}
    visual:
      - {sphere: 0.05, xyz: [0, 0, 0], material: joint}
  r_uleg:
    mass: 8.204
    com: [0, 0, -0.21]
    inertia: {ixx: 0.09, iyy: 0.09, izz: 0.02, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {capsule: {radius: 0.08, length: 0.3}, xyz: [-0.02, 0, -0.19], material: shell}
    collision:
      - {capsule: {radius: 0.075, length: 0.28}, xyz: [-0.02, 0, -0.19]}
  utorso:
    mass: 84.409
    com: [-0.0622, 0.0023, 0.3157]
    inertia: {ixx: 1.577, iyy: 1.602, izz: 0.565, ixy: -0.032, ixz: 0.102, iyz: 0.047}
    visual:
      - {box: [0.3, 0.42, 0.46], xyz: [0.03, 0, 0.3], material: shell}
      - {box: [0.22, 0.48, 0.56], xyz: [-0.2, 0, 0.36], material: accent}
      - {box: [0.14, 0.56, 0.1], xyz: [0.13, 0, 0.52], material: joint}
      - {cylinder: {radius: 0.04, length: 0.12}, xyz: [0.2546, 0, 0.58], material: joint}
    collision:
      - {box: [0.52, 0.46, 0.6], xyz: [-0.09, 0, 0.33]}
  r_situational_awareness_camera_link:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 1.0e-05, iyy: 1.0e-05, izz: 1.0e-05, ixy: 0, ixz: 0, iyz: 0}
  l_situational_awareness_camera_link:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 1.0e-05, iyy: 1.0e-05, izz: 1.0e-05, ixy: 0, ixz: 0, iyz: 0}
  head:
    mass: 1.4199
    com: [-0.075493, 3.3383e-05, 0.02774]
    inertia: {ixx: 0.0039688, iyy: 0.0041178, izz: 0.0035243, ixy: -1.5797e-06, ixz: -0.00089293, iyz: -6.8415e-07}
    visual:
      - {box: [0.16, 0.26, 0.15], xyz: [-0.07, 0, 0.055], material: sensor}
      - {cylinder: {radius: 0.018, length: 0.01}, xyz: [0.012, 0.035, -0.002], rpy: [0, 1.5707963267948966, 0], material: lens}
      - {cylinder: {radius: 0.018, length: 0.01}, xyz: [0.012, -0.035, -0.002], rpy: [0, 1.5707963267948966, 0], material: lens}
    collision:
      - {box: [0.17, 0.27, 0.16], xyz: [-0.07, 0, 0.055]}
  hokuyo_link:
    mass: 0.057664
    com: [0.012428, 0.0004084, -0.0041835]
    inertia: {ixx: 3.7174e-05, iyy: 4.2412e-05, izz: 4.167e-05, ixy: 4.9927e-08, ixz: 1.1015e-05, iyz: -9.8165e-09}
    visual:
      - {cylinder: {radius: 0.035, length: 0.07}, xyz: [0.02, 0, 0.0], rpy: [0, 1.5707963267948966, 0], material: sensor}
  head_hokuyo_frame:
    mass: 0.01
    com: [0, 0, 0]
    inertia: {ixx: 1.0e-05, iyy: 1.0e-05, izz: 1.0e-05, ixy: 0, ixz: 0, iyz: 0}
  left_camera_frame:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.001, izz: 0.001, ixy: 0, ixz: 0, iyz: 0}
  right_camera_frame:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.001, izz: 0.001, ixy: 0, ixz: 0, iyz: 0}
  center_top_led_frame:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.001, izz: 0.001, ixy: 0, ixz: 0, iyz: 0}
  center_bottom_led_frame:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.001, izz: 0.001, ixy: 0, ixz: 0, iyz: 0}
  left_led_frame:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.001, izz: 0.001, ixy: 0, ixz: 0, iyz: 0}
  right_led_frame:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.001, izz: 0.001, ixy: 0, ixz: 0, iyz: 0}
  l_hand_force_torque:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 1.0e-05, iyy: 1.0e-05, izz: 1.0e-05, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.2, 0.12, 0.08], xyz: [0, 0.06, 0], material: gripper}
    collision:
      - {box: [0.2, 0.12, 0.08], xyz: [0, 0.06, 0]}
  r_hand_force_torque:
    mass: 0.1
    com: [0, 0, 0]
    inertia: {ixx: 1.0e-05, iyy: 1.0e-05, izz: 1.0e-05, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.2, 0.12, 0.08], xyz: [0, 0.06, 0], material: gripper}
    collision:
      - {box: [0.2, 0.12, 0.08], xyz: [0, 0.06, 0]}
  l_finger_1:
    mass: 0.1
    com: [0.01, 0, 0]
    inertia: {ixx: 0.00015, iyy: 3.33e-05, izz: 0.000123, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.02, 0.12, 0.06], xyz: [0.01, 0, 0], material: gripper}
    # Finger pads: six spheres whose surfaces lie on the inner face (x = 0).
    collision:
      - {sphere: 0.01, xyz: [0.01, -0.04, -0.02]}
      - {sphere: 0.01, xyz: [0.01, -0.04, 0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.0, -0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.0, 0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.04, -0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.04, 0.02]}
  l_finger_2:
    mass: 0.1
    com: [-0.01, 0, 0]
    inertia: {ixx: 0.00015, iyy: 3.33e-05, izz: 0.000123, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.02, 0.12, 0.06], xyz: [-0.01, 0, 0], material: gripper}
    # Finger pads: six spheres whose surfaces lie on the inner face (x = 0).
    collision:
      - {sphere: 0.01, xyz: [-0.01, -0.04, -0.02]}
      - {sphere: 0.01, xyz: [-0.01, -0.04, 0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.0, -0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.0, 0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.04, -0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.04, 0.02]}
  r_finger_1:
    mass: 0.1
    com: [0.01, 0, 0]
    inertia: {ixx: 0.00015, iyy: 3.33e-05, izz: 0.000123, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.02, 0.12, 0.06], xyz: [0.01, 0, 0], material: gripper}
    # Finger pads: six spheres whose surfaces lie on the inner face (x = 0).
    collision:
      - {sphere: 0.01, xyz: [0.01, -0.04, -0.02]}
      - {sphere: 0.01, xyz: [0.01, -0.04, 0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.0, -0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.0, 0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.04, -0.02]}
      - {sphere: 0.01, xyz: [0.01, 0.04, 0.02]}
  r_finger_2:
    mass: 0.1
    com: [-0.01, 0, 0]
    inertia: {ixx: 0.00015, iyy: 3.33e-05, izz: 0.000123, ixy: 0, ixz: 0, iyz: 0}
    visual:
      - {box: [0.02, 0.12, 0.06], xyz: [-0.01, 0, 0], material: gripper}
    # Finger pads: six spheres whose surfaces lie on the inner face (x = 0).
    collision:
      - {sphere: 0.01, xyz: [-0.01, -0.04, -0.02]}
      - {sphere: 0.01, xyz: [-0.01, -0.04, 0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.0, -0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.0, 0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.04, -0.02]}
      - {sphere: 0.01, xyz: [-0.01, 0.04, 0.02]}

joints:
  back_bkx:
    type: revolute
    parent: mtorso
    child: utorso
    xyz: [0, 0, 0.05]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -0.523599
    upper: 0.523599
    velocity: 12.0
    effort: 300.0
    damping: 0.1
  back_bky:
    type: revolute
    parent: ltorso
    child: mtorso
    xyz: [0, 0, 0.162]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -0.219388
    upper: 0.538783
    velocity: 9.0
    effort: 445.0
    damping: 0.1
  back_bkz:
    type: revolute
    parent: pelvis
    child: ltorso
    xyz: [-0.0125, 0, 0]
    rpy: [0, 0, 0]
    axis: [0, 0, 1.0]
    lower: -0.663225
    upper: 0.663225
    velocity: 12.0
    effort: 106.0
    damping: 0.1
  l_arm_elx:
    type: revolute
    parent: l_uarm
    child: l_larm
    xyz: [0, -0.119, 0.0092]
    rpy: [0, 0, 0]
    axis: [-1.0, 0, 0]
    lower: 0
    upper: 2.35619
    velocity: 12.0
    effort: 112.0
    damping: 0.1
  l_arm_ely:
    type: revolute
    parent: l_scap
    child: l_uarm
    xyz: [0, -0.187, -0.016]
    rpy: [0, 0, 0]
    axis: [0, -1.0, 0]
    lower: 0
    upper: 3.14159
    velocity: 12.0
    effort: 63.0
    damping: 0.1
  l_arm_shx:
    type: revolute
    parent: l_clav
    child: l_scap
    xyz: [0, -0.11, -0.245]
    rpy: [0, 0, 0]
    axis: [-1.0, 0, 0]
    lower: -1.5708
    upper: 1.5708
    velocity: 12.0
    effort: 99.0
    damping: 0.1
  l_arm_shz:
    type: revolute
    parent: utorso
    child: l_clav
    xyz: [0.1406, 0.2256, 0.4776]
    rpy: [0, 0, 3.14159265359]
    axis: [0, 0, 1.0]
    lower: -1.5708
    upper: 0.785398
    velocity: 12.0
    effort: 87.0
    damping: 0.1
  l_arm_mwx:
    type: revolute
    parent: l_ufarm
    child: l_lfarm
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -1.7628
    upper: 1.7628
    velocity: 10.0
    effort: 25.0
    damping: 0.1
  l_arm_uwy:
    type: revolute
    parent: l_larm
    child: l_ufarm
    xyz: [0, -0.29955, -0.00921]
    rpy: [0, 3.14159265359, 0]
    axis: [0, -1.0, 0]
    lower: -3.011
    upper: 3.011
    velocity: 10.0
    effort: 25.0
    damping: 0.1
  l_arm_lwy:
    type: revolute
    parent: l_lfarm
    child: l_hand
    xyz: [0, 0, 0]
    rpy: [0, 3.14159265359, 0]
    axis: [0, -1.0, 0]
    lower: -2.9671
    upper: 2.9671
    velocity: 10.0
    effort: 25.0
    damping: 0.1
  l_leg_akx:
    type: revolute
    parent: l_talus
    child: l_foot
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -0.8
    upper: 0.8
    velocity: 12.0
    effort: 360.0
    damping: 0.1
  l_leg_aky:
    type: revolute
    parent: l_lleg
    child: l_talus
    xyz: [0, 0, -0.422]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -1.0
    upper: 0.7
    velocity: 12.0
    effort: 740.0
    damping: 0.1
  l_leg_hpx:
    type: revolute
    parent: l_uglut
    child: l_lglut
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -0.523599
    upper: 0.523599
    velocity: 12.0
    effort: 530.0
    damping: 0.1
  l_leg_hpy:
    type: revolute
    parent: l_lglut
    child: l_uleg
    xyz: [0.05, 0.0225, -0.066]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -1.61234
    upper: 0.65764
    velocity: 12.0
    effort: 840.0
    damping: 0.1
  l_leg_hpz:
    type: revolute
    parent: pelvis
    child: l_uglut
    xyz: [0, 0.089, 0]
    rpy: [0, 0, 0]
    axis: [0, 0, 1.0]
    lower: -0.174358
    upper: 0.786794
    velocity: 12.0
    effort: 275.0
    damping: 0.1
  l_leg_kny:
    type: revolute
    parent: l_uleg
    child: l_lleg
    xyz: [-0.05, 0, -0.374]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: 0
    upper: 2.35637
    velocity: 12.0
    effort: 890.0
    damping: 0.1
  neck_ay:
    type: revolute
    parent: utorso
    child: head
    xyz: [0.2546, 0, 0.6215]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -0.602139
    upper: 1.14319
    velocity: 6.28
    effort: 25.0
    damping: 0.1
  r_arm_elx:
    type: revolute
    parent: r_uarm
    child: r_larm
    xyz: [0, -0.119, 0.0092]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -2.35619
    upper: 0
    velocity: 12.0
    effort: 112.0
    damping: 0.1
  r_arm_ely:
    type: revolute
    parent: r_scap
    child: r_uarm
    xyz: [0, -0.187, -0.016]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: 0
    upper: 3.14159
    velocity: 12.0
    effort: 63.0
    damping: 0.1
  r_arm_shx:
    type: revolute
    parent: r_clav
    child: r_scap
    xyz: [0, -0.11, -0.245]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -1.5708
    upper: 1.5708
    velocity: 12.0
    effort: 99.0
    damping: 0.1
  r_arm_shz:
    type: revolute
    parent: utorso
    child: r_clav
    xyz: [0.1406, -0.2256, 0.4776]
    rpy: [0, 0, 0]
    axis: [0, 0, 1.0]
    lower: -0.785398
    upper: 1.5708
    velocity: 12.0
    effort: 87.0
    damping: 0.1
  r_arm_mwx:
    type: revolute
    parent: r_ufarm
    child: r_lfarm
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -1.7628
    upper: 1.7628
    velocity: 10.0
    effort: 25.0
    damping: 0.1
  r_arm_uwy:
    type: revolute
    parent: r_larm
    child: r_ufarm
    xyz: [0, -0.29955, -0.00921]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -3.011
    upper: 3.011
    velocity: 10.0
    effort: 25.0
    damping: 0.1
  r_arm_lwy:
    type: revolute
    parent: r_lfarm
    child: r_hand
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -2.9671
    upper: 2.9671
    velocity: 10.0
    effort: 25.0
    damping: 0.1
  r_leg_akx:
    type: revolute
    parent: r_talus
    child: r_foot
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -0.8
    upper: 0.8
    velocity: 12.0
    effort: 360.0
    damping: 0.1
  r_leg_aky:
    type: revolute
    parent: r_lleg
    child: r_talus
    xyz: [0, 0, -0.422]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -1.0
    upper: 0.7
    velocity: 12.0
    effort: 740.0
    damping: 0.1
  r_leg_hpx:
    type: revolute
    parent: r_uglut
    child: r_lglut
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: -0.523599
    upper: 0.523599
    velocity: 12.0
    effort: 530.0
    damping: 0.1
  r_leg_hpy:
    type: revolute
    parent: r_lglut
    child: r_uleg
    xyz: [0.05, -0.0225, -0.066]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: -1.61234
    upper: 0.65764
    velocity: 12.0
    effort: 840.0
    damping: 0.1
  r_leg_hpz:
    type: revolute
    parent: pelvis
    child: r_uglut
    xyz: [0, -0.089, 0]
    rpy: [0, 0, 0]
    axis: [0, 0, 1.0]
    lower: -0.786794
    upper: 0.174358
    velocity: 12.0
    effort: 275.0
    damping: 0.1
  r_leg_kny:
    type: revolute
    parent: r_uleg
    child: r_lleg
    xyz: [-0.05, 0, -0.374]
    rpy: [0, 0, 0]
    axis: [0, 1.0, 0]
    lower: 0
    upper: 2.35637
    velocity: 12.0
    effort: 890.0
    damping: 0.1
  r_situational_awareness_camera_joint:
    type: fixed
    parent: utorso
    child: r_situational_awareness_camera_link
    xyz: [0.155, -0.121, 0.785]
    rpy: [0, 0, -1.309]
  l_situational_awareness_camera_joint:
    type: fixed
    parent: utorso
    child: l_situational_awareness_camera_link
    xyz: [0.155, 0.121, 0.785]
    rpy: [0, 0, 1.309]
  post_spindle_cal_yaw_joint:
    type: fixed
    parent: post_spindle_cal_pitch
    child: hokuyo_link
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  head_hokuyo_fixed_joint:
    type: fixed
    parent: hokuyo_link
    child: head_hokuyo_frame
    xyz: [0.03, 0, 0.015]
    rpy: [0, 0, 0]
  left_camera_frame_joint:
    type: fixed
    parent: head
    child: left_camera_frame
    xyz: [0, 0.035, -0.002]
    rpy: [0, 0, 0]
  right_camera_frame_joint:
    type: fixed
    parent: head
    child: right_camera_frame
    xyz: [0, -0.035, -0.002]
    rpy: [0, 0, 0]
  center_top_led_frame_joint:
    type: fixed
    parent: head
    child: center_top_led_frame
    xyz: [0.01125, 0, 0.0105]
    rpy: [0, 0, 0]
  center_bottom_led_frame_joint:
    type: fixed
    parent: head
    child: center_bottom_led_frame
    xyz: [0.01125, 0, -0.0155]
    rpy: [0, 0, 0]
  left_led_frame_joint:
    type: fixed
    parent: head
    child: left_led_frame
    xyz: [-0.01443, 0.07452, 0.050346]
    rpy: [0, -0.15, 0.53]
  right_led_frame_joint:
    type: fixed
    parent: head
    child: right_led_frame
    xyz: [-0.01443, -0.07452, 0.050346]
    rpy: [0, -0.15, -0.53]
  l_hand_force_torque_joint:
    type: fixed
    parent: l_hand
    child: l_hand_force_torque
    xyz: [0, -0.1245, 0]
    rpy: [0, 0, 3.141592]
  r_hand_force_torque_joint:
    type: fixed
    parent: r_hand
    child: r_hand_force_torque
    xyz: [0, -0.1245, 0]
    rpy: [0, 0, 3.141592]
  l_finger_1_joint:
    type: prismatic
    parent: l_hand_force_torque
    child: l_finger_1
    xyz: [0.08, 0.18, 0]
    rpy: [0, 0, 0]
    axis: [-1.0, 0, 0]
    lower: 0
    upper: 0.08
    velocity: 0.25
    effort: 80
    damping: 2.0
  l_finger_2_joint:
    type: prismatic
    parent: l_hand_force_torque
    child: l_finger_2
    xyz: [-0.08, 0.18, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: 0
    upper: 0.08
    velocity: 0.25
    effort: 80
    damping: 2.0
  r_finger_1_joint:
    type: prismatic
    parent: r_hand_force_torque
    child: r_finger_1
    xyz: [0.08, 0.18, 0]
    rpy: [0, 0, 0]
    axis: [-1.0, 0, 0]
    lower: 0
    upper: 0.08
    velocity: 0.25
    effort: 80
    damping: 2.0
  r_finger_2_joint:
    type: prismatic
    parent: r_hand_force_torque
    child: r_finger_2
    xyz: [-0.08, 0.18, 0]
    rpy: [0, 0, 0]
    axis: [1.0, 0, 0]
    lower: 0
    upper: 0.08
    velocity: 0.25
    effort: 80
    damping: 2.0

frames:
  r_situational_awareness_camera_optical_frame:
    parent: r_situational_awareness_camera_link
    xyz: [0, 0, 0]
    rpy: [-1.5708, 0, -1.5708]
  l_situational_awareness_camera_optical_frame:
    parent: l_situational_awareness_camera_link
    xyz: [0, 0, 0]
    rpy: [-1.5708, 0, -1.5708]
  pre_spindle:
    parent: head
    xyz: [-0.0446, 0, 0.088]
    rpy: [0, 0, 0]
  pre_spindle_cal_x:
    parent: pre_spindle
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  pre_spindle_cal_y:
    parent: pre_spindle_cal_x
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  pre_spindle_cal_z:
    parent: pre_spindle_cal_y
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  pre_spindle_cal_roll:
    parent: pre_spindle_cal_z
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  pre_spindle_cal_pitch:
    parent: pre_spindle_cal_roll
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  pre_spindle_cal_yaw:
    parent: pre_spindle_cal_pitch
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  post_spindle:
    parent: pre_spindle_cal_yaw
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  post_spindle_cal_x:
    parent: post_spindle
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  post_spindle_cal_y:
    parent: post_spindle_cal_x
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  post_spindle_cal_z:
    parent: post_spindle_cal_y
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  post_spindle_cal_roll:
    parent: post_spindle_cal_z
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  post_spindle_cal_pitch:
    parent: post_spindle_cal_roll
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  left_camera_optical_frame:
    parent: left_camera_frame
    xyz: [0, 0, 0]
    rpy: [-1.5708, 0, -1.5708]
  right_camera_optical_frame:
    parent: right_camera_frame
    xyz: [0, 0, 0]
    rpy: [-1.5708, 0, -1.5708]
  left_palm:
    parent: l_hand_force_torque
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  right_palm:
    parent: r_hand_force_torque
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  l_hand_face:
    parent: l_hand_force_torque
    xyz: [0, 0.12, 0]
    rpy: [0, 0, 0]
  l_hand_gripper:
    parent: l_hand_force_torque
    xyz: [0, 0.18, 0]
    rpy: [0, 0, 0]
  l_hand_camera_link:
    parent: l_hand_force_torque
    xyz: [-0.09892, 0.01431, 0]
    rpy: [-1.57079, 0, 1.5708]
  l_hand_camera_optical_frame:
    parent: l_hand_camera_link
    xyz: [0, 0, 0]
    rpy: [-1.57079, 0, -1.57079]
  r_hand_face:
    parent: r_hand_force_torque
    xyz: [0, 0.12, 0]
    rpy: [0, 0, 0]
  r_hand_gripper:
    parent: r_hand_force_torque
    xyz: [0, 0.18, 0]
    rpy: [0, 0, 0]
  r_hand_camera_link:
    parent: r_hand_force_torque
    xyz: [0.09892, 0.01431, 0]
    rpy: [1.57079, 0, 1.5708]
  r_hand_camera_optical_frame:
    parent: r_hand_camera_link
    xyz: [0, 0, 0]
    rpy: [-1.57079, 0, -1.57079]
  l_foot_sole:
    parent: l_foot
    xyz: [0.0426, 0.0017, -0.07645]
    rpy: [0, 0, 0]
  r_foot_sole:
    parent: r_foot
    xyz: [0.0426, -0.0017, -0.07645]
    rpy: [0, 0, 0]
  l_foot_toe:
    parent: l_foot
    xyz: [0.1728, 0.0017, -0.07645]
    rpy: [0, 0, 0]
  r_foot_toe:
    parent: r_foot
    xyz: [0.1728, -0.0017, -0.07645]
    rpy: [0, 0, 0]
  # Gripper frames: +y points out of the palm toward the object, the
  # fingers close along x.
  l_palm:
    parent: l_hand_force_torque
    xyz: [0, 0.12, 0]
    rpy: [0, 0, 0]
  l_grasp:
    parent: l_hand_force_torque
    xyz: [0, 0.18, 0]
    rpy: [0, 0, 0]
  # Gripper frames: +y points out of the palm toward the object, the
  # fingers close along x.
  r_palm:
    parent: r_hand_force_torque
    xyz: [0, 0.12, 0]
    rpy: [0, 0, 0]
  r_grasp:
    parent: r_hand_force_torque
    xyz: [0, 0.18, 0]
    rpy: [0, 0, 0]
  # MultiSense SL: LIDAR scan frame, origin on the spinning axis.
  lidar:
    parent: head_hokuyo_frame
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]

# Self-collision filters: pairs of groups (or a group with itself) that never
# collide. Members are links.
collision_filter_groups:
  core: [pelvis, utorso, ltorso, mtorso, head, hokuyo_link]
  l_shoulder: [l_clav, l_scap, l_uarm]
  r_shoulder: [r_clav, r_scap, r_uarm]
  l_arm: [l_clav, l_scap, l_uarm, l_larm, l_ufarm, l_lfarm, l_hand, l_hand_force_torque, l_finger_1, l_finger_2]
  r_arm: [r_clav, r_scap, r_uarm, r_larm, r_ufarm, r_lfarm, r_hand, r_hand_force_torque, r_finger_1, r_finger_2]
  l_thigh: [l_uglut, l_lglut, l_uleg]
  r_thigh: [r_uglut, r_lglut, r_uleg]
  l_shin: [l_lleg, l_talus, l_foot]
  r_shin: [r_lleg, r_talus, r_foot]
  feet: [l_foot, r_foot]
collision_filters:
  - [core, core]
  - [core, l_shoulder]
  - [core, r_shoulder]
  - [l_arm, l_arm]
  - [r_arm, r_arm]
  - [core, l_thigh]
  - [core, r_thigh]
  - [l_thigh, l_thigh]
  - [r_thigh, r_thigh]
  - [l_thigh, r_thigh]
  - [l_thigh, l_shin]
  - [r_thigh, r_shin]
  - [l_shin, l_shin]
  - [r_shin, r_shin]
  - [feet, feet]
