# Regression baseline of tasks/petri_dish.yaml (§7.4): the right arm holds the dish (in the
# problem, `hold`), the left arm wipes a 1 cm radius circle at 3 N, torque limits on both
# arms in every phase. Ideal sensing, K = K_amb = 1000 N/m, δ1 = 0.03 s. One turn of the
# task's four.
#
# Tolerances as in wipe_circle.yaml; the torque bound is the limit itself (the rows are on
# the first level: the largest |τ|/τ_max is 1 while the arms move home).
task: ../../tasks/petri_dish.yaml
overrides:
  - phases.wipe.path.circle.turns=1
metrics:
  # 2π / ṡ_max + ṡ_max / s̈_max = 15.708 + 0.8 s
  phases.wipe.duration: {value: 16.52, abs: 0.008}
  # the acceptance: |f − 3 N| after the transient below 1 % of 3 N
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 1.749e-09, abs: 1.0e-6, max: 0.03}
  phases.wipe.force.error_rms: {value: 0.1113, rel: 0.01}
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # the acceptance: below 0.5 mm in the dish frame (0.31 µm)
  phases.wipe.path_error_max_mm: {value: 0.0001752, abs: 0.0001, max: 0.5}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.torque_max_ratio: {max: 1.000001}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
