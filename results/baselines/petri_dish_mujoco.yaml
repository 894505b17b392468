# Regression baseline of tasks/petri_dish.yaml (§7.4) on the MuJoCo plant (drive ideal, the
# contact calibrated to K_amb = 1000 N/m, frictionless): the right arm holds the dish (the
# surface box carried by its flange), the left arm wipes a 1 cm radius circle at 3 N,
# torque limits on both arms in every phase. Ideal sensing, K = K_amb, δ1 = 0.03 s. A
# quarter of one turn (petri_dish.yaml runs one whole turn).
#
# Tolerances as in wipe_circle_mujoco.yaml: each comment names the spread against
# hqp-daqp and against the engine's timestep halved (0.5 ms). Stored values:
# `forcectl check --update`.
task: ../../tasks/petri_dish.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # (π/2) / ṡ_max + ṡ_max / s̈_max; ± 2 cycles (hqp-daqp and 0.5 ms: 0).
  phases.wipe.duration: {value: 4.736, abs: 0.008}
  # |f − 3 N| after the transient: 3.5e-9 N (0.5 ms 6e-10 N apart); the bound 1 % of 3 N.
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 3.467e-09, abs: 1.0e-6, max: 0.03}
  # The transient over a 4.7 s phase: hqp-daqp +0.04 %, 0.5 ms +0.02 %: ± 1 %.
  phases.wipe.force.error_rms: {value: 0.20753, rel: 0.01}
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # 0.18 µm in the dish frame (hqp-daqp 0.07 nm apart, 0.5 ms 0.2 nm); bound 0.5 mm.
  phases.wipe.path_error_max_mm: {value: 0.0001757, abs: 0.0001, max: 0.5}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.torque_max_ratio: {max: 1.000001}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
