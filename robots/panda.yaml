# Franka Emika Panda from example-robot-data: a single 7-joint arm; fingers locked.
name: panda
urdf:
  package: example-robot-data
  path: robots/panda_description/urdf/panda.urdf
locked_joints: [panda_finger_joint1, panda_finger_joint2]
arms:
  arm:
    joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4,
             panda_joint5, panda_joint6, panda_joint7]
    flange: panda_link8
    tool: {position: [0.0, 0.0, 0.08]}        # the 8 cm tool of (5.1) on the flange
    # Franka's datasheet joint acceleration limits [rad/s²].
    acceleration_limits: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
