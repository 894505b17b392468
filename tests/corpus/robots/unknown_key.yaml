# defect: unknown key colour | line: 3
name: baxter
colour: red
urdf:
  package: example-robot-data
  path: robots/baxter_description/urdf/baxter.urdf
locked_joints:
  [head_pan, l_gripper_l_finger_joint, l_gripper_r_finger_joint,
   r_gripper_l_finger_joint, r_gripper_r_finger_joint]
arms:
  left:
    joints: [left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2]
    flange: left_hand_link
    tool: {position: [0.0, 0.0, 0.08]}        # the 8 cm tool of (5.1)
    # The URDF has no acceleration limits. Shoulder/elbow 3 rad/s², wrist 8 rad/s²:
    # with the URDF's 1.5 / 4 rad/s this gives max(qd_max/qdd_max) = 0.5 s, near FRIDA's 0.583 s (§7).
    acceleration_limits: [3.0, 3.0, 3.0, 3.0, 8.0, 8.0, 8.0]
  right:
    joints: [right_s0, right_s1, right_e0, right_e1, right_w0, right_w1, right_w2]
    flange: right_hand_link
    tool: {position: [0.0, 0.0, 0.08]}
    acceleration_limits: [3.0, 3.0, 3.0, 3.0, 8.0, 8.0, 8.0]
