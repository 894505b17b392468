# yaml-language-server: $schema=../schemas/task.schema.json
# Friction identification run (ch. 6.2, 7.2.1): unloaded joint moves of both Baxter arms
# between ten postures spread over 15–85 % of every joint's range, visited three times at
# 100 %, 60 % and 30 % of the velocity limits, so that each joint swings both ways many
# times at several speeds (the time-synchronised planner also runs the joints with shorter
# travel slower). No contact:
# the surface is placed far away. The log holds joint state and measured joint torques
# (`effort`); `forcectl identify-friction` fits (6.12) to it.
# The postures are not checked for collisions between the arms: on a real robot, check
# them before running.
robot: ../robots/baxter.yaml
task_arm: left
cycle_time: 0.004
sensing:
  mode: observer
  torque_noise: 0.005           # 0.5 % of each joint's max torque
  contact_threshold: 1000       # no contact phase here
scene:
  surface: {pose: {position: [5.0, 0.0, 0.0]}, stiffness: 1000}   # out of reach
phases:
  - name: sweep1
    speed: 1.0
    joint_move:
      left:  [-0.783, -1.146, -1.258, 0.5, -1.725, -0.436, -2.014]
      right: [-0.676, -1.197, -1.558, 0.533, -1.746, -0.798, -1.583]
  - name: sweep2
    speed: 1.0
    joint_move:
      left:  [0.853, 0.276, 2.011, 2.076, 1.649, 1.465, 1.251]
      right: [0.666, 0.306, 1.081, 1.753, 1.544, 1.158, 1.938]
  - name: sweep3
    speed: 1.0
    joint_move:
      left:  [-0.27, -0.862, -0.614, 0.909, -1.09, -0.285, -0.424]
      right: [-0.503, -0.936, -1.096, 1.158, -0.95, -0.241, -0.24]
  - name: sweep4
    speed: 1.0
    joint_move:
      left:  [0.346, -0.053, 0.747, 1.654, 0.212, 0.652, 0.619]
      right: [0.543, -0.301, 0.707, 1.363, 0.502, 0.524, 0.269]
  - name: sweep5
    speed: 1.0
    joint_move:
      left:  [-0.508, -1.25, -0.754, 0.789, -1.121, -0.39, -1.051]
      right: [-0.871, -1.219, -1.476, 0.709, -1.618, -0.197, -1.503]
  - name: sweep6
    speed: 1.0
    joint_move:
      left:  [0.774, -0.013, 1.587, 1.887, 0.863, 1.197, 1.659]
      right: [0.901, 0.124, 0.875, 1.686, 1.642, 1.025, 0.911]
  - name: sweep7
    speed: 1.0
    joint_move:
      left:  [0.039, -0.637, -0.237, 1.098, -0.393, -0.074, -0.758]
      right: [0.035, -0.726, -0.259, 1.075, -0.06, -0.2, -0.431]
  - name: sweep8
    speed: 1.0
    joint_move:
      left:  [-0.086, -0.583, 0.762, 1.485, 0.236, 0.459, 0.671]
      right: [0.085, -0.344, 0.485, 1.356, 0.325, 0.6, 0.706]
  - name: sweep9
    speed: 1.0
    joint_move:
      left:  [-1.191, -1.287, -2.138, 0.592, -1.531, -1.021, -1.915]
      right: [-0.849, -1.668, -1.707, 0.609, -1.823, -0.705, -2.103]
  - name: sweep10
    speed: 1.0
    joint_move:
      left:  [0.857, 0.338, 1.519, 2.019, 2.141, 1.404, 1.679]
      right: [0.897, 0.568, 1.778, 2.218, 1.851, 1.373, 2.141]
  - name: sweep11
    speed: 0.6
    joint_move:
      left:  [0.857, 0.338, 1.519, 2.019, 2.141, 1.404, 1.679]
      right: [0.897, 0.568, 1.778, 2.218, 1.851, 1.373, 2.141]
  - name: sweep12
    speed: 0.6
    joint_move:
      left:  [-1.191, -1.287, -2.138, 0.592, -1.531, -1.021, -1.915]
      right: [-0.849, -1.668, -1.707, 0.609, -1.823, -0.705, -2.103]
  - name: sweep13
    speed: 0.6
    joint_move:
      left:  [-0.086, -0.583, 0.762, 1.485, 0.236, 0.459, 0.671]
      right: [0.085, -0.344, 0.485, 1.356, 0.325, 0.6, 0.706]
  - name: sweep14
    speed: 0.6
    joint_move:
      left:  [0.039, -0.637, -0.237, 1.098, -0.393, -0.074, -0.758]
      right: [0.035, -0.726, -0.259, 1.075, -0.06, -0.2, -0.431]
  - name: sweep15
    speed: 0.6
    joint_move:
      left:  [0.774, -0.013, 1.587, 1.887, 0.863, 1.197, 1.659]
      right: [0.901, 0.124, 0.875, 1.686, 1.642, 1.025, 0.911]
  - name: sweep16
    speed: 0.6
    joint_move:
      left:  [-0.508, -1.25, -0.754, 0.789, -1.121, -0.39, -1.051]
      right: [-0.871, -1.219, -1.476, 0.709, -1.618, -0.197, -1.503]
  - name: sweep17
    speed: 0.6
    joint_move:
      left:  [0.346, -0.053, 0.747, 1.654, 0.212, 0.652, 0.619]
      right: [0.543, -0.301, 0.707, 1.363, 0.502, 0.524, 0.269]
  - name: sweep18
    speed: 0.6
    joint_move:
      left:  [-0.27, -0.862, -0.614, 0.909, -1.09, -0.285, -0.424]
      right: [-0.503, -0.936, -1.096, 1.158, -0.95, -0.241, -0.24]
  - name: sweep19
    speed: 0.6
    joint_move:
      left:  [0.853, 0.276, 2.011, 2.076, 1.649, 1.465, 1.251]
      right: [0.666, 0.306, 1.081, 1.753, 1.544, 1.158, 1.938]
  - name: sweep20
    speed: 0.6
    joint_move:
      left:  [-0.783, -1.146, -1.258, 0.5, -1.725, -0.436, -2.014]
      right: [-0.676, -1.197, -1.558, 0.533, -1.746, -0.798, -1.583]
  - name: sweep21
    speed: 0.3
    joint_move:
      left:  [-0.783, -1.146, -1.258, 0.5, -1.725, -0.436, -2.014]
      right: [-0.676, -1.197, -1.558, 0.533, -1.746, -0.798, -1.583]
  - name: sweep22
    speed: 0.3
    joint_move:
      left:  [0.853, 0.276, 2.011, 2.076, 1.649, 1.465, 1.251]
      right: [0.666, 0.306, 1.081, 1.753, 1.544, 1.158, 1.938]
  - name: sweep23
    speed: 0.3
    joint_move:
      left:  [-0.27, -0.862, -0.614, 0.909, -1.09, -0.285, -0.424]
      right: [-0.503, -0.936, -1.096, 1.158, -0.95, -0.241, -0.24]
  - name: sweep24
    speed: 0.3
    joint_move:
      left:  [0.346, -0.053, 0.747, 1.654, 0.212, 0.652, 0.619]
      right: [0.543, -0.301, 0.707, 1.363, 0.502, 0.524, 0.269]
  - name: sweep25
    speed: 0.3
    joint_move:
      left:  [-0.508, -1.25, -0.754, 0.789, -1.121, -0.39, -1.051]
      right: [-0.871, -1.219, -1.476, 0.709, -1.618, -0.197, -1.503]
  - name: sweep26
    speed: 0.3
    joint_move:
      left:  [0.774, -0.013, 1.587, 1.887, 0.863, 1.197, 1.659]
      right: [0.901, 0.124, 0.875, 1.686, 1.642, 1.025, 0.911]
  - name: sweep27
    speed: 0.3
    joint_move:
      left:  [0.039, -0.637, -0.237, 1.098, -0.393, -0.074, -0.758]
      right: [0.035, -0.726, -0.259, 1.075, -0.06, -0.2, -0.431]
  - name: sweep28
    speed: 0.3
    joint_move:
      left:  [-0.086, -0.583, 0.762, 1.485, 0.236, 0.459, 0.671]
      right: [0.085, -0.344, 0.485, 1.356, 0.325, 0.6, 0.706]
  - name: sweep29
    speed: 0.3
    joint_move:
      left:  [-1.191, -1.287, -2.138, 0.592, -1.531, -1.021, -1.915]
      right: [-0.849, -1.668, -1.707, 0.609, -1.823, -0.705, -2.103]
  - name: sweep30
    speed: 0.3
    joint_move:
      left:  [0.857, 0.338, 1.519, 2.019, 2.141, 1.404, 1.679]
      right: [0.897, 0.568, 1.778, 2.218, 1.851, 1.373, 2.141]
