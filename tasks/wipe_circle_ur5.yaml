# yaml-language-server: $schema=../schemas/task.schema.json
# SOTH2 (5.26) on a UR5, a 6-joint arm that is not redundant: it wipes a circle on a
# surface fixed on the table (as in ch. 7, where the surface is still). The table's normal
# points down, into it. The home posture is not written out: a tool pose 5 cm above the
# surface, perpendicular to it, solved by inverse kinematics when the task is compiled.
# Thesis parameters: K = K_amb = 1000 N/m, δ1 = 0.03 s, δ2 = Ts = 4 ms, bounds 1–5 N,
# reference 3 N, Kp = Kd = 50, Qp = 0.01, Qv = 1, ṡ_max = 0.1 rad/s.
robot: ../robots/ur5.yaml
task_arm: arm
cycle_time: 0.004
solver: hqp
sensing: ideal
scene:
  # Surface frame 0.4 m ahead and 0.2 m to the left, 0.1 m above the base; rpy (0, 90°, 0) turns its x axis
  # (the normal) to point down.
  surface: {pose: {position: [0.4, 0.2, 0.1], rpy_deg: [0, 90, 0]}, stiffness: 1000}
  waviness: null
phases:
  # 1. two tool poses, solved when the task is compiled: 25 cm above the surface, so
  #    that the move from the start posture (the arm stretched out) clears the plate,
  #    then 5 cm above its origin, pointing down, into it.
  - name: above
    tool_pose: {frame: surface, position: [-0.25, 0, 0]}
  - name: home
    tool_pose: {frame: surface, position: [-0.05, 0, 0]}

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

  - name: wipe
    path: {frame: surface, circle: {radius: 0.05, turns: 1}}
    stack:
      - [joint_limits]
      - [force_bounds: {lower: 1, upper: 5, delta1: 0.03}, clik: {rows: [y, z, rx, ry, rz]}]
      - [path_limits: {sd_max: 0.1, sdd_max: 0.5}]
      - [force: {reference: 3, delta1: 0.03}]
      - [path_tracking: {qp: 0.01, qv: 1}]
      - [min_joint_velocity]
    until: path_done

  - name: retract
    path: {frame: surface, segment: {by: [-0.05, 0, 0]}}
    stack:
      - [joint_limits]
      - [clik]
      - [path_limits: {sd_max: 0.02, sdd_max: 0.1}]
      - [path_tracking: {qp: 0.01, qv: 1}]
      - [min_joint_velocity]
    until: path_done
