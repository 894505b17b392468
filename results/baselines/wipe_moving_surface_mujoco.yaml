# Regression baseline of tasks/wipe_moving_surface.yaml on the MuJoCo plant (drive ideal,
# the contact calibrated to K_amb = 1000 N/m, frictionless): the right arm tilting the
# surface box ±10° about its y axis (period 10 s) while the left arm wipes a 3 cm circle
# at 3 N. Ideal sensing, K = K_amb, δ1 = 0.03 s. A quarter circle, as
# wipe_moving_surface.yaml.
#
# Tolerances as in wipe_circle_mujoco.yaml: each comment names the spread against
# hqp-daqp and against the engine's timestep halved (0.5 ms). Stored values:
# `forcectl check --update`.
task: ../../tasks/wipe_moving_surface.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  phases.wipe.duration: {value: 15.916, abs: 0.008}
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-5, min: 2.97, max: 3.03}
  # 2.4e-7 N, the relative terms' error (the kinematic plant: 4.3e-7 N); hqp-daqp 1e-11 N
  # apart, 0.5 ms 3e-8 N: ± 1e-5 N; bound 0.005 N (the still frame: 0.046 N).
  phases.wipe.force.steady_mean_abs_error: {value: 2.362e-07, abs: 1.0e-5, max: 0.005}
  # hqp-daqp +0.31 %, 0.5 ms +0.02 %: ± 1 %.
  phases.wipe.force.error_rms: {value: 0.11294, rel: 0.01}
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  phases.wipe.force.peak: {value: 3.0000004, abs: 1.0e-5, max: 3.03}
  # The retract pressed while the surface still tilts towards the tool (as on the
  # kinematic plant, 10.0016 N there): 10.055 N; hqp-daqp 0.065 N apart, 0.5 ms 0.05 mN:
  # ± 0.2 N is three times the larger.
  contact_peak: {value: 10.055, abs: 0.2}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # 0.28 µm in the moving frame (hqp-daqp and 0.5 ms: 0.01 nm apart); bound 0.05 mm.
  phases.wipe.path_error_max_mm: {value: 0.0002794, abs: 0.0001, max: 0.05}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
