# yaml-language-server: $schema=../schemas/task.schema.json
# wipe_circle's circle, made by both arms: the wipe phase names both, so the surface is
# free to move and the relative path (a 5 cm circle in the surface frame at 3 N, SOTH2) is
# shared between them, each arm's share chosen by the joint-velocity minimisation at the
# bottom of the stack. Compare the smallest joint position margin and the force error with
# wipe_circle's, where the right arm is frozen.
robot: ../robots/baxter.yaml
task_arm: left
cycle_time: 0.004
solver: hqp
sensing: ideal
scene:
  # The surface frame is the right tool frame: its x axis is the normal (into the surface),
  # the path lies in its y–z plane (§5.1.1).
  surface: {held_by: right, stiffness: 1000}   # K_amb [N/m]
  waviness: null                               # or {amplitude: 0.005, k: 2}, eq. 5.24
phases:
  # 1. joint move of both arms, time-synchronised (§5.1.2): the right arm presents the
  #    surface 0.7 m ahead, the left tool stops 5 cm before it, perpendicular to it.
  - name: home
    joint_move:
      left:  [0.012, 0.1923, -1.0409, 1.0827, -0.2463, 1.3036, 0.6746]
      right: [0.5724, -0.4235, 1.206, 1.7253, -1.6928, 1.1226, -0.002]

  # 2. approach along a segment aimed 1 cm past the surface, so contact happens while
  #    moving (§5.1.3); stack (5.9).
  - name: approach
    path: {frame: surface, segment: {to: surface, overshoot: 0.01}}
    stack:
      - [joint_limits]
      - [clik]
      - [path_limits: {sd_max: 0.02, sdd_max: 0.1}]
      - [path_tracking: {qp: 0.01, qv: 1}]
      - [min_joint_velocity]
    until: contact
    timeout: 20

  # 3. circle on the surface with force control, stack SOTH2 (5.26).
  - name: wipe
    path: {frame: surface, circle: {radius: 0.05, turns: 1}}
    arms: [left, right]
    stack:
      - [joint_limits]
      - [force_bounds: {lower: 1, upper: 5, delta1: 0.03}, clik: {rows: [y, z, rx, ry, rz]}]
      - [path_limits: {sd_max: 0.1, sdd_max: 0.5}]
      - [force: {reference: 3, delta1: 0.03}]
      - [path_tracking: {qp: 0.01, qv: 1}]
      - [min_joint_velocity]
    until: path_done

  # 4. retract 5 cm along the normal, like the approach.
  - name: retract
    path: {frame: surface, segment: {by: [-0.05, 0, 0]}}
    stack:
      - [joint_limits]
      - [clik]
      - [path_limits: {sd_max: 0.02, sdd_max: 0.1}]
      - [path_tracking: {qp: 0.01, qv: 1}]
      - [min_joint_velocity]
    until: path_done
