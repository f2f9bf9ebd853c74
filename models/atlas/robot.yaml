# Atlas v5 as the rest of drake-director sees it. Generic code reads robot
# names only from this file; another robot is added by writing its own.
name: atlas
model: atlas.urdf
base_link: pelvis
torso_link: utorso
postures: postures.yaml
footstep_patterns: footstep_patterns.yaml
floating_base: true

joint_groups:
  back: [back_bkz, back_bky, back_bkx]
  neck: [neck_ay]
  left_arm: [l_arm_shz, l_arm_shx, l_arm_ely, l_arm_elx, l_arm_uwy, l_arm_mwx, l_arm_lwy]
  right_arm: [r_arm_shz, r_arm_shx, r_arm_ely, r_arm_elx, r_arm_uwy, r_arm_mwx, r_arm_lwy]
  left_leg: [l_leg_hpz, l_leg_hpx, l_leg_hpy, l_leg_kny, l_leg_aky, l_leg_akx]
  right_leg: [r_leg_hpz, r_leg_hpx, r_leg_hpy, r_leg_kny, r_leg_aky, r_leg_akx]
  left_gripper: [l_finger_1_joint, l_finger_2_joint]
  right_gripper: [r_finger_1_joint, r_finger_2_joint]

# Gains of the joint-level position interface (PD with effort limits).
pd_gains:
  back: {kp: 5000.0, kd: 100.0}
  neck: {kp: 100.0, kd: 3.0}
  left_arm: {kp: 1500.0, kd: 30.0}
  right_arm: {kp: 1500.0, kd: 30.0}
  left_leg: {kp: 5000.0, kd: 100.0}
  right_leg: {kp: 5000.0, kd: 100.0}
  # The fingers' gains stay soft: in arms_tucked the hands meet and the
  # fingers rest on each other while the robot walks, and stiffer (kp 8000)
  # they turned two terrain crossings into falls (bisected, 2026-12-25). A
  # closed gripper adds its grip_gains (hands, below) instead.
  left_gripper: {kp: 2000.0, kd: 20.0}
  right_gripper: {kp: 2000.0, kd: 20.0}

# Slightly crouched stance with the arms down and forward, as on the DRC field.
nominal_posture:
  joints:
    back_bky: 0.05
    l_arm_shz: -0.3
    l_arm_shx: -1.3
    l_arm_ely: 1.85
    l_arm_elx: 0.5
    r_arm_shz: 0.3
    r_arm_shx: 1.3
    r_arm_ely: 1.85
    r_arm_elx: -0.5
    l_leg_hpy: -0.49
    l_leg_kny: 1.0
    l_leg_aky: -0.51
    r_leg_hpy: -0.49
    r_leg_kny: 1.0
    r_leg_aky: -0.51

hands:
  left:
    link: l_hand
    palm_frame: l_palm
    grasp_frame: l_grasp
    gripper_joints: [l_finger_1_joint, l_finger_2_joint]
    gripper_open: 0.0
    gripper_closed: 0.08
    grip_gains: {kp: 6000.0, kd: 20.0}  # closed: kp 8000, kd 40 in all, to the 80 N limit (atlas.urdf)
  right:
    link: r_hand
    palm_frame: r_palm
    grasp_frame: r_grasp
    gripper_joints: [r_finger_1_joint, r_finger_2_joint]
    gripper_open: 0.0
    gripper_closed: 0.08
    grip_gains: {kp: 6000.0, kd: 20.0}  # closed: kp 8000, kd 40 in all, to the 80 N limit (atlas.urdf)

feet:
  left:
    link: l_foot
    sole_frame: l_foot_sole
    sole_points:
      - [-0.0876, 0.066, -0.07645]
      - [-0.0876, -0.0626, -0.07645]
      - [0.1728, 0.066, -0.07645]
      - [0.1728, -0.0626, -0.07645]
  right:
    link: r_foot
    sole_frame: r_foot_sole
    sole_points:
      - [-0.0876, 0.0626, -0.07645]
      - [-0.0876, -0.066, -0.07645]
      - [0.1728, 0.0626, -0.07645]
      - [0.1728, -0.066, -0.07645]

# The MultiSense head: its left eye is the rendered camera, the right eye a
# frame only (not simulated), and the spinning LIDAR.
sensors:
  head_camera: {frame: left_camera_optical_frame, type: camera}
  head_camera_right: {frame: right_camera_optical_frame, type: frame}
  lidar: {frame: lidar, type: lidar}

channels:
  state: EST_ROBOT_STATE
  command: ROBOT_JOINT_COMMAND
  sim_status: SIM_STATUS
  plan: COMMITTED_ROBOT_PLAN
  plan_status: PLAN_STATUS
  gripper: GRIPPER_COMMAND
  stop: STOP_COMMAND
  footsteps: COMMITTED_FOOTSTEP_PLAN
  planner_request: PLANNER_REQUEST
  planner_response: PLANNER_RESPONSE
