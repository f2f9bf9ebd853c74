# Named postures of Atlas for posture plans (joint positions in rad; joints
# not named are free for the IK, which keeps the feet fixed and balances).
postures:
  nominal:
    l_arm_shz: -0.3
    l_arm_shx: -1.4
    l_arm_ely: 1.85
    l_arm_elx: 0.5
    r_arm_shz: 0.3
    r_arm_shx: 1.4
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
  arms_tucked:
    # Forearms folded up, hands before the chest: clear of stair treads,
    # handrails and block fields while walking on them (the nominal posture's
    # hands hang 0.3 m ahead of the pelvis, into the next stair). The
    # shoulders rolled in (shx 1.4) keep the elbows within the shoulders'
    # width, clear of a handrail. Folded further (elbows 2.8 and 2.0 rad) a
    # forearm presses on the chest: the arm never reaches its posture, its
    # integral action winds up and the robot, standing, rises and falls
    # within seconds (measured); at these angles it stands indefinitely.
    # The hands meet before the chest: the wrists give (to about mwx 1.5,
    # uwy 0.42, lwy 0.28) until the fingers rest on each other, and the
    # arms stay jammed so while the robot walks. The block-field walking is
    # tuned with them so: arms_folded below, whose hands stay clear, cost
    # the terrain trials three of their ten crossings (measured 2026-12-22).
    l_arm_shz: -0.3
    l_arm_shx: -1.4
    l_arm_ely: 2.6
    l_arm_elx: 1.9
    r_arm_shz: 0.3
    r_arm_shx: 1.4
    r_arm_ely: 2.6
    r_arm_elx: -1.9
  arms_folded:
    # arms_tucked with the wrists turned so the hands stay 3.7 cm apart and
    # clear of the chest: the stairs' posture. Jammed hands cost the sim's
    # contact solver about a fifth of its speed while climbing
    # (bench_controller's stairs_rtf 1.45x jammed, 1.9x with the arms'
    # collisions filtered); the stairs trials climb 10 of 10 either way.
    l_arm_shz: -0.3
    l_arm_shx: -1.4
    l_arm_ely: 2.6
    l_arm_elx: 1.9
    l_arm_uwy: 0.4
    l_arm_mwx: -1.6
    l_arm_lwy: 0.3
    r_arm_shz: 0.3
    r_arm_shx: 1.4
    r_arm_ely: 2.6
    r_arm_elx: -1.9
    r_arm_uwy: 0.4
    r_arm_mwx: 1.6
    r_arm_lwy: 0.3
  arms_down:
    # The arms hanging straight at the sides, rolled in: the robot 0.62 m
    # from its backpack to its chest and 0.84 m across (its outline from
    # above, planning/passage.py), so that turned sideways it passes a 0.9 m
    # door frame with 10 cm or more to spare (arms_tucked's hands before
    # the chest make it 0.77 m deep: 4 cm to spare beside a door open to 95
    # degrees, measured 2026-12-22). The back straight too: with the torso
    # turned (a reach for a door's handle leaves it at 0.65 rad) one
    # hanging hand comes down on a thigh and the robot falls (measured).
    # The wrists straight: left free, they stay where the last reach left
    # them (after a door's push, -2.9, -0.9 and -3.0 rad), and that hand,
    # turned across, came down on the thigh and held the arm up (measured:
    # 120-170 N); straight, each hand is 11 cm or more from its leg and the
    # robot 0.86 m across.
    back_bkz: 0.0
    back_bky: 0.0
    back_bkx: 0.0
    l_arm_shz: 0.0
    l_arm_shx: -1.5
    l_arm_ely: 0.0
    l_arm_elx: 0.0
    r_arm_shz: 0.0
    r_arm_shx: 1.5
    r_arm_ely: 0.0
    r_arm_elx: 0.0
    l_arm_uwy: 0.0
    l_arm_mwx: 0.0
    l_arm_lwy: 0.0
    r_arm_uwy: 0.0
    r_arm_mwx: 0.0
    r_arm_lwy: 0.0
