# Regression baseline of tasks/wipe_circle_panda.yaml on the MuJoCo plant (drive ideal, the
# contact calibrated to K_amb = 1000 N/m, frictionless): SOTH2 (5.26) on a Panda, the
# surface box on the table, ideal sensing, a 3 N force reference, K = K_amb, δ1 = 0.03 s.
# A quarter of the circle, as wipe_circle_panda.yaml.
#
# Tolerances as in wipe_circle_mujoco.yaml: each comment names the spread against
# hqp-daqp and against the engine's timestep halved (0.5 ms). Stored values:
# `forcectl check --update`.
task: ../../tasks/wipe_circle_panda.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # The path at its speed limit; ± 2 cycles (hqp-daqp and 0.5 ms: 0).
  phases.wipe.duration: {value: 15.92, abs: 0.008}
  # 3 N to 1.7e-9 N (hqp-daqp 4e-11 N apart, 0.5 ms 9e-10 N): ± 1e-6 N; bound 1 %.
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 1.717e-09, abs: 1.0e-6, max: 0.001}
  # hqp-daqp +0.41 %, 0.5 ms +0.08 %: ± 1 % is twice the larger.
  phases.wipe.force.error_rms: {value: 0.11576, rel: 0.01}
  # hqp-daqp +0.34 %, 0.5 ms -0.0005 %.
  phases.wipe.force.error_max: {value: 2.9767, rel: 0.01}
  # 0.128 s on every variant; ± 2 cycles.
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  # The reference to 1e-9 N on every variant; the bound 1 %.
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # 0.48 µm (hqp-daqp 1.5 nm apart, 0.5 ms 0.8 nm): ± 1e-7 m. Bound: 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 0.0004752, abs: 0.0001, max: 0.4}
  # 32 nm (hqp-daqp 0.04 nm apart): ± 1.5e-8 m.
  phases.wipe.path_error_rms_mm: {value: 3.21e-05, abs: 1.5e-05}
  # The start posture's panda_joint4 0.05 rad from its limit (± 1e-6 rad).
  limits.position_min_margin: {value: 0.05, abs: 1.0e-6, min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
