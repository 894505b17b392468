# Regression baseline of tasks/wipe_circle_ur5.yaml: SOTH2 (5.26) on a UR5, a 6-joint arm
# that is not redundant, surface on the table, home postures from tool poses solved at
# compile time; ideal sensing, 3 N, K = K_amb = 1000 N/m, δ1 = 0.03 s. A quarter circle.
#
# The tolerances are those of wipe_circle_panda.yaml (the same stack, the same force loop,
# the same numerical slack); with no redundancy there is no null space for the lower
# levels, so the path and force rows alone decide every joint's motion.
task: ../../tasks/wipe_circle_ur5.yaml
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # (π/2) / ṡ_max + ṡ_max / s̈_max = 15.708 + 0.2 s: the path runs at its speed limit.
  phases.wipe.duration: {value: 15.916, abs: 0.008}
  # Ideal sensing, the exact stiffness: 3 N to the solver's accuracy; bound 1 %.
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 1.268e-09, abs: 1.0e-6, max: 0.001}
  phases.wipe.force.error_rms: {value: 0.11472, rel: 0.01}
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  # No contact in the joint moves (the first tool pose keeps the sweep clear of the plate)
  # and no overshoot at contact.
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  phases.above.force_peak: {max: 0}
  phases.home.force_peak: {max: 0}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # CLIK holds the path to well below a micrometre; bound 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 0.0003638, abs: 0.0001, max: 0.4}
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
