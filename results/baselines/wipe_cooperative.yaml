# Regression baseline of tasks/wipe_cooperative.yaml: wipe_circle's circle made by both arms
# (the surface free to move, the relative path shared by the joint-velocity minimisation).
# Ideal sensing, K = K_amb = 1000 N/m, δ1 = 0.03 s. A quarter circle.
#
# Tolerances as in wipe_circle.yaml.
task: ../../tasks/wipe_cooperative.yaml
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  phases.wipe.duration: {value: 15.904, abs: 0.008}
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 6.738e-10, abs: 1.0e-6, max: 0.001}
  # wipe_circle: 0.1147 (the frozen right arm)
  phases.wipe.force.error_rms: {value: 0.10769, rel: 0.01}
  phases.wipe.force.settling_time: {value: 0.124, abs: 0.008}
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  phases.wipe.force.steady_within_bounds: {min: 1}
  phases.wipe.path_error_max_mm: {value: 0.000186, abs: 0.0001, max: 0.4}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
