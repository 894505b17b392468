# Regression baseline of the friction identification (ch. 6.2, 7.2.1): tasks/
# identify_friction.yaml in full (30 unloaded joint moves of both arms at 100 / 60 / 30 %
# of the velocity limits, torques with 0.5 % of τ_max noise, seed 0), then the fit of
# `forcectl identify-friction` (6.12), compared with the true friction the simulator used
# (robots/baxter_friction.yaml). About 30 s of wall time, run in full: `--set` can change
# the phases but not drop any, and the check runs it beside the wipes.
#
# Tolerances. The noise is seeded and the run deterministic, but a phase that ended one
# cycle apart would shift the noise against the motion, i.e. give another realisation; so
# what depends on the realisation is tested against bounds only, set from the spread over
# seeds 0–3 (and a run on hqp-daqp, whose trajectory differs): stored values are kept for
# what does not (the deadzone). The bounds are what a correct fit must meet.
task: ../../tasks/identify_friction.yaml
identify_friction:
  truth: ../../robots/baxter_friction.yaml
  excited: 0.015                # standard error < 1.5 % of the value: a 5 % error is > 3 σ
metrics:
  # Parameters against the truth: the worst excited one within 5 % (Table 7.1-level
  # accuracy). Seeds 0–3: 2.6, 3.0, 1.9, 3.3 %; hqp-daqp 2.4 %.
  identification.excited_max_rel_error: {max: 0.05}
  # At least half of the 56 parameters excited (35–36 over seeds 0–3; the wrist viscous
  # terms are not, at these speeds).
  identification.excited: {min: 28}
  # Every parameter's error against its own standard error: max |z| < 4 (seeds 0–3:
  # 2.1, 3.1, 2.5, 3.0). For 56 unbiased Gaussian estimates max |z| > 4 has a chance of
  # 0.4 %; a biased fit (wrong model, wrong accelerations) gives far more.
  identification.max_abs_z: {max: 4}
  # 2σ of (6.13): the torque noise is 0.5 % of τ_max, so 2σ = 1 % on every joint (± 5 %;
  # seeds 0–3: 0.989–1.009 %).
  identification.two_sigma_min: {min: 0.0095}
  identification.two_sigma_max: {max: 0.0105}
  # The weighted deadzone (6.16) averages the joints' 2σ: seeds 0–3 give 0.9988–1.0011 %,
  # a spread of 0.2 %; ± 1 % around the stored value is five times that.
  identification.deadzone_weighted: {value: 0.010011, rel: 0.01, min: 0.0095, max: 0.0105}
  # The moves themselves: no joint beyond a limit (1e-6 of the QP's feasibility slack;
  # 3e-13 seen), every solve optimal.
  limits.position_min_margin: {min: 0}
  limits.velocity_max_ratio: {max: 1.000001}
  limits.acceleration_max_ratio: {max: 1.000001}
  solver_status.hierarchy_not_honoured: {max: 0}
  solver_status.failed: {max: 0}
