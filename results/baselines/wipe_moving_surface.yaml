# Regression baseline of tasks/wipe_moving_surface.yaml: both arms in one problem, the
# right arm tilting the surface ±10° about its y axis (period 10 s) while the left arm
# wipes a 3 cm circle at 3 N, the force and CLIK rows in the moving surface frame. Ideal
# sensing, K = K_amb = 1000 N/m, δ1 = 0.03 s. A quarter circle.
#
# Tolerances as in wipe_circle.yaml. The still-frame J_Δ (relative_terms: false) leaves a
# steady |f − f_ref| of 0.046 N and a path error of 0.28 mm on the full circle: the bounds on
# those two are set to catch a loss of the relative terms.
task: ../../tasks/wipe_moving_surface.yaml
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  phases.wipe.duration: {value: 15.92, abs: 0.008}
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-5, min: 2.97, max: 3.03}
  # 4.3e-7 N: the relative terms' error, to the solver's accuracy; bound 0.005 N.
  phases.wipe.force.steady_mean_abs_error: {value: 4.295e-07, abs: 1.0e-5, max: 0.005}
  phases.wipe.force.error_rms: {value: 0.11306, rel: 0.01}
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  phases.wipe.force.peak: {value: 3.0000009, abs: 1.0e-5, max: 3.03}
  # every phase's contact: on this quarter circle the retract starts while the surface
  # still tilts towards the tool, the path gives way (ṡ < 0, the CLIK above path_limits)
  # and the tool is pressed to 10 N; the run's checks say so (contact_force, path_forward)
  contact_peak: {value: 10.001568, abs: 0.01}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # 0.29 µm in the moving frame; bound 0.05 mm (the still frame: 0.28 mm).
  phases.wipe.path_error_max_mm: {value: 0.0002793, abs: 0.0001, max: 0.05}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
