# Named postures of Atlas for posture plans (joint positions in rad; joints
# not named are free for the IK, which keeps the feet fixed and balances).
postures:
  nominal:
    l_arm_shz: -0.3
    l_arm_shx: -1.3
    l_arm_ely: 1.85
    l_arm_elx: 0.5
    r_arm_shz: 0.3
    r_arm_shx: 1.3
    r_arm_ely: 1.85
    r_arm_elx: -0.5
  hands_ready:
    l_arm_shz: -0.1
    l_arm_shx: -0.5
    l_arm_ely: 1.0
    l_arm_elx: 1.0
    r_arm_shz: 0.1
    r_arm_shx: 0.5
    r_arm_ely: 1.0
    r_arm_elx: -1.0
  look_down:
    neck_ay: 0.8
