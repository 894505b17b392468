# Regression baseline of tasks/wipe_circle_ur5.yaml on the MuJoCo plant (drive ideal, the
# contact calibrated to K_amb = 1000 N/m, frictionless): SOTH2 (5.26) on a UR5, a 6-joint
# arm that is not redundant, the surface box on the table, ideal sensing, 3 N, K = K_amb,
# δ1 = 0.03 s. A quarter circle, as wipe_circle_ur5.yaml.
#
# Tolerances as in wipe_circle_ur5.yaml and wipe_circle_mujoco.yaml: each comment names the
# spread against the engine's timestep halved (0.5 ms) and against hqp-daqp, which on this
# arm says hierarchy_not_honoured every cycle and gives another answer (its row weights
# differ: README, Solver backends), not numerical slack. Stored values:
# `forcectl check --update`.
task: ../../tasks/wipe_circle_ur5.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # The path at its speed limit; ± 2 cycles (hqp-daqp and 0.5 ms: 0).
  phases.wipe.duration: {value: 15.916, abs: 0.008}
  # 3 N to 7e-10 N (0.5 ms 4e-10 N apart): ± 1e-6 N; bound 1 %.
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 7.348e-10, abs: 1.0e-6, max: 0.001}
  # 0.5 ms +0.06 % (hqp-daqp -2.9 %, its other answer): ± 1 %, as on the kinematic plant.
  phases.wipe.force.error_rms: {value: 0.11427, rel: 0.01}
  # 0.128 s (0.5 ms: the same; hqp-daqp a cycle earlier); ± 2 cycles.
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  phases.wipe.force.peak: {value: 3.00000002, abs: 1.0e-6, max: 3.03}
  # No contact in the joint moves, no overshoot at contact (2e-8 N above the reference).
  contact_peak: {value: 3.00000002, abs: 1.0e-6, max: 3.03}
  phases.above.force_peak: {max: 0}
  phases.home.force_peak: {max: 0}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # 0.36 µm (0.5 ms 0.06 nm apart; hqp-daqp 22 nm): ± 1e-7 m. Bound: 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 0.0003643, abs: 0.0001, max: 0.4}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
