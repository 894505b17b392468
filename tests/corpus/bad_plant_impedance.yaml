# defect: the contact's impedance out of range | line: 7 | expect: plant.mujoco.impedance, 0.9999, 1.5
robot: ../../robots/baxter.yaml
task_arm: left
cycle_time: 0.004
solver: hqp-proxsuite
sensing: ideal
plant: {mujoco: {impedance: 1.5}}
scene:
  surface:
    held_by: right
    stiffness: 1000
phases:
  - name: home
    joint_move:
      left:  [0.012, 0.1923, -1.0409, 1.0827, -0.2463, 1.3036, 0.6746]
      right: [0.5724, -0.4235, 1.206, 1.7253, -1.6928, 1.1226, -0.002]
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
