# Regression baseline of tasks/wipe_circle_sensorless.yaml: SOTH2 (5.26) on a force
# *estimated* from simulated joint torques (ch. 6: momentum observer, K_o = 50 /s, the true
# friction known, no torque noise), 3 N reference. A quarter of the circle (15.9 s of wipe
# instead of 63 s).
#
# What matters is the true force: the controller holds the estimate at 3 N as exactly as
# the ideal sensor, and the true force must be within a few % of 3 N (the thesis' aim for
# the sensorless wipe, ch. 7). How the tolerances were chosen: see wipe_circle.yaml (the
# run is deterministic; each comment names the spread against hqp-daqp, another strict
# backend, and against K_amb perturbed by 1e-6). Stored values: `forcectl check --update`.
task: ../../tasks/wipe_circle_sensorless.yaml
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # The true force, steady: 3.0002 N. Bound: within 3 % of 3 N. Stored ± 1e-5 N: the
  # residual 0.2 mN is the observer's bias while moving; hqp-daqp moves it by 9e-9 N.
  phases.wipe.force.true_steady_mean: {value: 3.000245, abs: 1.0e-5, min: 2.91, max: 3.09}
  phases.wipe.force.true_steady_mean_abs_error: {value: 0.0002449, abs: 1.0e-5, max: 0.09}
  # The estimate is held at 3 N as with ideal sensing (hqp-daqp: 5e-9 N).
  phases.wipe.force.steady_mean: {value: 3.0000004, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 6.753e-07, abs: 1.0e-6, max: 0.001}
  # Estimate − truth over the wipe: the observer's first-order lag (1/K_o = 20 ms) at
  # contact, then the small bias. hqp-daqp: +0.25 % (RMS), +0.26 % (max); ± 1 %.
  phases.wipe.force.estimate_error_rms: {value: 0.043545, rel: 0.01}
  phases.wipe.force.estimate_error_max: {value: 0.8155, rel: 0.01}
  # The lagging estimate lets the true force overshoot at contact (3.31 N true, 3.20 N
  # estimated); hqp-daqp: +0.02 %; ± 1 %. Bound: the true force stays below the upper
  # force bound (5 N) that the estimate is held to.
  phases.wipe.force.true_peak: {value: 3.312, rel: 0.01, max: 5.0}
  phases.wipe.force.peak: {value: 3.2, rel: 0.01, max: 5.0}
  # Force transient, as in wipe_circle.yaml (hqp-daqp: +0.36 %): ± 1 %; settling ± 2 cycles.
  phases.wipe.force.error_rms: {value: 0.1021, rel: 0.01}
  phases.wipe.force.settling_time: {value: 0.152, abs: 0.008}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # Path, limits, ṡ and solver statuses as in wipe_circle.yaml (hqp-daqp: 3.4e-8 m).
  phases.wipe.duration: {value: 15.916, abs: 0.008}
  phases.wipe.path_error_max_mm: {value: 0.0001694, abs: 0.0001, max: 0.4}
  limits.position_min_margin: {value: 0.05, abs: 1.0e-6, min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
