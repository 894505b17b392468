# Regression baseline of tasks/force_bounds_circle.yaml on the MuJoCo plant (drive ideal,
# the contact calibrated to K_amb = 1000 N/m, frictionless): SOTH1 (5.18) on Baxter, ideal
# sensing, force bounds 1–5 N above a position reference along the normal (0 N). A
# quarter of the circle, as force_bounds_circle.yaml.
#
# Tolerances as in wipe_circle_mujoco.yaml: each comment names the spread against
# hqp-daqp and against the engine's timestep halved (0.5 ms). Stored values:
# `forcectl check --update`.
task: ../../tasks/force_bounds_circle.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # The path at its speed limit; ± 2 cycles (hqp-daqp and 0.5 ms: 0).
  phases.wipe.duration: {value: 15.904, abs: 0.008}
  # On the lower bound to 2e-9 N (hqp-daqp 2e-9 N apart, 0.5 ms 0).
  phases.wipe.force.steady_mean: {value: 1.0, abs: 1.0e-6, min: 0.999999, max: 1.000001}
  # Bounds held through the steady part: ≥ 1 N less 1 µN of slack (0.99999991 seen;
  # 0.5 ms 1.3e-8 N apart), ≤ 5 N.
  phases.wipe.force.steady_min: {value: 0.99999991, abs: 1.0e-6, min: 0.999999}
  phases.wipe.force.steady_max: {max: 5.0}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # Reached from below, no overshoot (1 N to 1e-9 N on every variant).
  phases.wipe.force.peak: {value: 1.0, abs: 1.0e-6, max: 1.01}
  contact_peak: {value: 1.0, abs: 1.0e-6, max: 1.01}
  # 1 N less the contact transient's deficit: hqp-daqp -1.7e-5, 0.5 ms 0 relative;
  # ± 1e-4 relative is six times the larger, and a 10 % slower transient moves it 2e-4.
  phases.wipe.force.mean: {value: 0.998028, rel: 1.0e-4}
  # CLIK: 34 nm (hqp-daqp 0.2 nm apart, 0.5 ms 0.01 nm); ± 1e-7 m. Bound: 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 3.425e-05, abs: 0.0001, max: 0.4}
  phases.wipe.path_error_rms_mm: {value: 5.1e-06, abs: 1.5e-05}
  limits.position_min_margin: {value: 0.05, abs: 1.0e-6, min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
