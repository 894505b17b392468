# Regression baseline of tasks/wipe_cooperative.yaml on the MuJoCo plant (drive ideal, the
# contact calibrated to K_amb = 1000 N/m, frictionless): wipe_circle's circle made by both
# arms, the surface box carried by the right arm's flange. Ideal sensing, K = K_amb,
# δ1 = 0.03 s. A quarter circle, as wipe_cooperative.yaml.
#
# Tolerances as in wipe_circle_mujoco.yaml: each comment names the spread against
# hqp-daqp and against the engine's timestep halved (0.5 ms). Stored values:
# `forcectl check --update`.
task: ../../tasks/wipe_cooperative.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  phases.wipe.duration: {value: 15.904, abs: 0.008}
  # 3 N to 5e-10 N (hqp-daqp 4e-11 N apart, 0.5 ms 9e-11 N).
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 4.877e-10, abs: 1.0e-6, max: 0.001}
  # hqp-daqp +0.30 %, 0.5 ms +0.02 %: ± 1 %.
  phases.wipe.force.error_rms: {value: 0.10754, rel: 0.01}
  # 0.120 s on every variant; ± 2 cycles.
  phases.wipe.force.settling_time: {value: 0.124, abs: 0.008}
  # The reference to 1e-9 N on every variant.
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # 0.18 µm (hqp-daqp 0.6 nm apart, 0.5 ms 0.3 nm): ± 1e-7 m. Bound: 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 0.0001844, abs: 0.0001, max: 0.4}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
