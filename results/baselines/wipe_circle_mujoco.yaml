# Regression baseline of tasks/wipe_circle.yaml on the MuJoCo plant (drive ideal, the
# contact calibrated to K_amb = 1000 N/m, frictionless): SOTH2 (5.26) on Baxter, ideal
# sensing, a 3 N force reference, K = K_amb, δ1 = 0.03 s. A quarter of the circle, as
# wipe_circle.yaml, whose kinematic run it should match where the physics does not enter.
#
# How the tolerances were chosen: the run is deterministic, so a tolerance only absorbs
# the numerical slack a correct change may bring. Its scale was measured by running the
# same point with another strict backend (hqp-daqp) and with the engine's timestep halved
# (0.5 ms): each comment names those two spreads. Bounds say what the physics requires
# whatever the stored value. Stored values: `forcectl check --update`.
task: ../../tasks/wipe_circle.yaml
plant: mujoco
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # (π/2) / ṡ_max + ṡ_max / s̈_max + a few cycles of ramp: the path at its speed limit.
  # ± 2 cycles (8 ms) of end detection; hqp-daqp and 0.5 ms: 0.
  phases.wipe.duration: {value: 15.916, abs: 0.008}
  # The engine's contact holds 3 N to 1.5e-9 N (hqp-daqp 3e-10 N apart, 0.5 ms 3e-11 N):
  # ± 1e-6 N; the bound is 1 % of the reference.
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  phases.wipe.force.steady_mean_abs_error: {value: 1.484e-09, abs: 1.0e-6, max: 0.001}
  # The contact transient averaged over the phase: hqp-daqp +0.31 %, 0.5 ms +0.02 %;
  # ± 1 % is three times the larger (a 10 % change of δ1 moves it by 3 %).
  phases.wipe.force.error_rms: {value: 0.11294, rel: 0.01}
  # 3 N minus the force when the wipe starts: hqp-daqp +0.27 %, 0.5 ms -0.001 %.
  phases.wipe.force.error_max: {value: 2.9534, rel: 0.01}
  # 0.128 s seen on every variant; ± 2 cycles.
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  # No overshoot: the peak is the reference to 1e-9 N on every variant; the bound 1 %.
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  phases.wipe.force.steady_within_bounds: {min: 1}
  # CLIK holds the path to 0.17 µm (hqp-daqp 0.5 nm apart, 0.5 ms 0.2 nm): ± 1e-7 m, as
  # on the kinematic plant. Bound: 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 0.0001746, abs: 0.0001, max: 0.4}
  phases.wipe.path_error_rms_mm: {value: 1.197e-05, abs: 1.5e-05}
  # Limit margins as on the kinematic plant (the drive ideal lands on its states).
  limits.position_min_margin: {value: 0.05, abs: 1.0e-6, min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  # Every solve optimal (the task's hqp is strict).
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
