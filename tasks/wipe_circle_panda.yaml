# yaml-language-server: $schema=../schemas/task.schema.json
# SOTH2 (5.26) on a single arm: a Panda wipes a circle on a surface fixed on the table
# (as in ch. 7, where the surface is still). The table's normal points down, into it.
# Thesis parameters: K = K_amb = 1000 N/m, δ1 = 0.03 s, δ2 = Ts = 4 ms, bounds 1–5 N,
# reference 3 N, Kp = Kd = 50, Qp = 0.01, Qv = 1, ṡ_max = 0.1 rad/s.
robot: ../robots/panda.yaml
task_arm: arm
cycle_time: 0.004
solver: hqp
sensing: ideal
scene:
  # Surface frame 0.5 m ahead, 0.1 m above the base; rpy (0, 90°, 0) turns its x axis
  # (the normal) to point down.
  surface: {pose: {position: [0.5, 0.0, 0.1], rpy_deg: [0, 90, 0]}, stiffness: 1000}
  waviness: null
phases:
  - name: home          # tool 5 cm above the surface, pointing down
    joint_move:
      arm: [-0.0044, 0.2061, 0.0042, -2.4011, -0.0017, 2.6072, 0.5347]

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
