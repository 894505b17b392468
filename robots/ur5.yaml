# Universal Robots UR5 from example-robot-data: one 6-joint arm, not redundant (a wipe
# with CLIK on 5 rows and the force on the sixth leaves it no freedom at all).
name: ur5
urdf:
  package: example-robot-data
  path: robots/ur_description/urdf/ur5_joint_limited_robot.urdf
arms:
  arm:
    joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint,
             wrist_1_joint, wrist_2_joint, wrist_3_joint]
    flange: tool0
    tool: {position: [0.0, 0.0, 0.08]}        # the 8 cm tool of (5.1) on the flange
    # The URDF has no acceleration limits and UR publishes none per joint: a choice, not a
    # datasheet. With half of it the arm cannot stop its approach at contact within these
    # limits, and having no redundancy it takes s̈ at the force-and-CLIK level to do so:
    # the path runs backwards for a moment (ṡ = −0.09, path_limits being lower).
    acceleration_limits: [10.0, 10.0, 10.0, 15.0, 15.0, 15.0]
