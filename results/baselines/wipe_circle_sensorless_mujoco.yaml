# Regression baseline of tasks/wipe_circle_sensorless.yaml on the MuJoCo plant (drive
# ideal, the contact calibrated to K_amb = 1000 N/m, frictionless contact, the true
# friction acting on the engine): SOTH2 (5.26) on a force *estimated* by the momentum
# observer (ch. 6, K_o = 50 /s) from the engine's motor torques, 3 N reference. A quarter
# of the circle, as wipe_circle_sensorless.yaml.
#
# Only the steady part is stored: on MuJoCo the contact transient is not reproducible
# across strict backends (force error RMS 0.58 N with hqp against 0.098 N with hqp-daqp,
# settling 0.75 against 0.16 s, true peak 4.05 against 3.58 N; the engine's timestep halved
# keeps hqp's), so it is held by bounds only. Each comment names the spread against
# hqp-daqp and the timestep halved (0.5 ms). Stored values: `forcectl check --update`.
task: ../../tasks/wipe_circle_sensorless.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # The true force, steady: 2.9993 N (the observer's bias while moving, 0.7 mN; hqp-daqp
  # 9e-6 N apart, 0.5 ms 7e-5 N): ± 2e-4 N. Bound: within 3 % of 3 N.
  phases.wipe.force.true_steady_mean: {value: 2.999974, abs: 2.0e-4, min: 2.91, max: 3.09}
  phases.wipe.force.true_steady_mean_abs_error: {value: 0.000585, abs: 2.0e-4, max: 0.09}
  # The estimate's steady mean 3.00002 N (hqp-daqp 8e-7 N apart, 0.5 ms 2.6e-6 N): ± 1e-5 N.
  phases.wipe.force.steady_mean: {value: 3.0000594, abs: 1.0e-5, min: 2.97, max: 3.03}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # The transient, bounds only: the true force below the upper force bound (5 N) that the
  # estimate is held to (4.05 N seen); estimate − truth RMS below the 0.3 N that the
  # reproduction asks of the observer (0.112 N seen, hqp-daqp 0.054 N).
  phases.wipe.force.true_peak: {max: 5.0}
  phases.wipe.force.estimate_error_rms: {max: 0.3}
  # A quarter circle at the path's speed limit, give or take the transient's slowdown
  # (16.012 s; hqp-daqp 15.912, 0.5 ms 16.048): within 0.2 s.
  phases.wipe.duration: {value: 15.916, abs: 0.2}
  # CLIK: 0.66 µm (hqp-daqp 0.13 µm); bound 0.4 mm.
  phases.wipe.path_error_max_mm: {max: 0.4}
  limits.position_min_margin: {value: 0.05, abs: 1.0e-6, min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
