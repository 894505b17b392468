# Regression baseline of tasks/wipe_circle.yaml: SOTH2 (5.26) on Baxter, ideal sensing, a
# 3 N force reference, K = K_amb = 1000 N/m, δ1 = 0.03 s. A quarter of the circle (the wipe
# takes 15.9 s instead of 63 s; the force transient and the limits are all in it).
#
# How the tolerances were chosen: the run is deterministic (a rerun gives the same
# numbers to the last bit), so a tolerance only has to absorb numerical slack that a
# correct change may bring (solver accuracy, a contact detected a cycle apart). Its scale
# was measured by running the same point with another strict backend (hqp-daqp) and with
# K_amb perturbed by 1e-6: each comment names that spread. Bounds say what the physics
# requires whatever the stored value. Stored values: `forcectl check --update`.
task: ../../tasks/wipe_circle.yaml
overrides:
  - phases.wipe.path.circle.turns=0.25
metrics:
  # (π/2) / ṡ_max + ṡ_max / s̈_max = 15.708 + 0.2 s (+ a few cycles of ramp): the path is
  # run at its speed limit. ± 2 cycles (8 ms) of end detection; hqp-daqp: 0.
  phases.wipe.duration: {value: 15.92, abs: 0.008}
  # Ideal sensing and the exact stiffness: (4.19) leaves no steady error, so 3 N to the
  # solver's accuracy. hqp-daqp differs by 5e-9 N; ± 1e-6 N is 200 times that and far
  # inside the 2 % (0.06 N) settling band; the bound is 1 % of the reference.
  phases.wipe.force.steady_mean: {value: 3.0, abs: 1.0e-6, min: 2.97, max: 3.03}
  # "near 0": 5e-9 N seen; the bound, 1 mN, is 0.03 % of the reference.
  phases.wipe.force.steady_mean_abs_error: {value: 1.396e-09, abs: 1.0e-6, max: 0.001}
  # The RMS is the contact transient (first order, δ1 plus two cycles of delay), averaged
  # over the phase. hqp-daqp: +0.3 %; 1 % is three times that, while a 10 % change of
  # δ1 moves it by 3 % (∫e² = e0² (2 Ts + δ1/2), as measured).
  phases.wipe.force.error_rms: {value: 0.11306, rel: 0.01}
  # 3 N minus the force when the wipe starts (contact detected while moving): one cycle
  # earlier or later moves it by K_amb·v·Ts ≈ 5 mN (0.2 %); hqp-daqp: 0.27 %.
  phases.wipe.force.error_max: {value: 2.9534, rel: 0.01}
  # δ1·ln(e0 / 0.06 N) = 0.117 s plus the cycle of delay of (4.24–4.25) and the sampling of
  # the 2 % band (0.128 s seen); ± 2 cycles (8 ms).
  phases.wipe.force.settling_time: {value: 0.128, abs: 0.008}
  # A first-order response does not overshoot: the peak is the reference. hqp-daqp:
  # 1.5e-9 N; the bound allows 1 %.
  phases.wipe.force.peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  contact_peak: {value: 3.0, abs: 1.0e-6, max: 3.03}
  # The whole steady part inside the force bounds 1–5 N of level 2.
  phases.wipe.force.steady_within_bounds: {min: 1}
  # CLIK (4.52–4.56) holds the path to a fraction of a micrometre (2.9e-7 m); hqp-daqp
  # differs by 3.4e-8 m: ± 1e-7 m is three times that. Bound: 0.4 mm.
  phases.wipe.path_error_max_mm: {value: 0.000174, abs: 0.0001, max: 0.4}
  # hqp-daqp differs by 5e-9 m: ± 1.5e-8 m.
  phases.wipe.path_error_rms_mm: {value: 1.205e-05, abs: 1.5e-05}
  # Limit margins. The smallest position margin is the start posture's (left_e1 at 0,
  # 0.05 rad from its limit): ± 1e-6 rad; no joint beyond its limit. The joint move runs
  # one joint at its velocity and acceleration limits (ratio 1): the bounds allow the QP's
  # feasibility slack, 1e-6 (1e-12 seen, hqp-daqp 4e-10).
  limits.position_min_margin: {value: 0.05, abs: 1.0e-6, min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  # ṡ bounds (4.67–4.70): the path never runs backwards and never above ṡ_max, to 1e-9
  # rad/s (the solver's slack: 1e-11 seen, hqp-daqp -5e-12).
  limits.sd_min: {min: -1.0e-9}
  limits.sd_max_excess: {max: 1.0e-9}
  # Every solve optimal: hqp-proxsuite is strict and verified, it reports no other status.
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
