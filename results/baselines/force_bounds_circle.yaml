# Regression baseline of tasks/force_bounds_circle.yaml: SOTH1 (5.18) on Baxter, ideal
# sensing, force bounds 1–5 N at level 2 above a position reference along the normal at
# level 4 (depth 0, i.e. 0 N). A quarter of the circle (15.9 s of wipe instead of 63 s).
#
# Physics: the position reference pulls the tool out of the surface, the higher-priority
# bound stops it at the lower bound, so the force settles on 1 N from below and never
# leaves the bounds. How the tolerances were chosen: see wipe_circle.yaml (the run is
# deterministic; each comment names the spread against hqp-daqp, another strict
# backend, and against K_amb perturbed by 1e-6). Stored values: `forcectl check --update`.
task: ../../tasks/force_bounds_circle.yaml
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # (π/2) / ṡ_max + ṡ_max / s̈_max = 15.908 s: the path at its speed limit. ± 2 cycles.
  phases.wipe.duration: {value: 15.904, abs: 0.008}
  # On the lower bound to the solver's accuracy (hqp-daqp: 2e-9 N).
  phases.wipe.force.steady_mean: {value: 1.0, abs: 1.0e-6, min: 0.999999, max: 1.000001}
  # Bounds held (4.17) through the steady part: ≥ 1 N less 1 µN of solver slack
  # (0.99999991 seen), ≤ 5 N.
  phases.wipe.force.steady_min: {value: 0.99999991, abs: 1.0e-6, min: 0.999999}
  phases.wipe.force.steady_max: {max: 5.0}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # Reached from below, no overshoot: the peak is 1 N (hqp-daqp: 1.8e-9 N).
  phases.wipe.force.peak: {value: 1.0, abs: 1.0e-6, max: 1.01}
  contact_peak: {value: 1.0, abs: 1.0e-6, max: 1.01}
  # The mean is 1 N less the contact transient's deficit (∫(1 − f) dt ≈ 0.03 N·s over
  # 15.9 s): a 10 % slower transient lowers it by 2e-4 relative; hqp-daqp: 1.7e-5.
  # ± 1e-4 relative catches the first and is six times the second.
  phases.wipe.force.mean: {value: 0.998028, rel: 1.0e-4}
  # CLIK: 1.3e-7 m, hqp-daqp differs by 2.8e-8 m; ± 1e-7 m. Bound: 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 3.422e-05, abs: 0.0001, max: 0.4}
  # hqp-daqp differs by 6e-9 m: ± 1.5e-8 m.
  phases.wipe.path_error_rms_mm: {value: 5.098e-06, abs: 1.5e-05}
  # Limit margins: the start posture's left_e1 is 0.05 rad from its limit (± 1e-6 rad);
  # no joint beyond a limit, to the QP's feasibility slack (1e-6; 1e-13 seen).
  limits.position_min_margin: {value: 0.05, abs: 1.0e-6, min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  # ṡ within [0, ṡ_max] to 1e-9 rad/s (0 seen; hqp-daqp 1e-12).
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  # Every solve optimal.
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
