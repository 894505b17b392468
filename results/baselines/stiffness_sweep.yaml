# Regression baseline of the sweep sweeps/stiffness.yaml: the true stiffness from 100 to
# 10,000 N/m, the declared K fixed at 1000 N/m against the stiffness estimated online with
# δ1 scheduled (issue 28's study). A sweep baseline holds its metrics per point.
#
# The bounds say what the study shows, whatever the stored values: fixed gains chatter on
# the stiff contact (complex poles of 4.27 at R = 0.1: 7 reversals, a peak of 5.9 N above
# the declared 5 N) and are sluggish on the soft one (R = 10: a pole near 1, 1.3 s to
# settle); the estimate makes R = 1 within a cycle of contact: no reversal, no
# overshoot, 0.1–0.5 s to settle, K̂ at the true stiffness. On the soft contacts the
# schedule's δ1 is the arm's (δ1 ≥ √(e / (K a_n)), stability.schedule: the 30 mm press-in
# of 100 N/m at the thesis' δ1 saturated the joints and overshot by 0.66 N).
# Tolerances: the runs are deterministic; 1 % (or 1e-6 absolute near 0) absorbs a solver's
# slack or a contact a cycle apart.
sweep: ../../sweeps/stiffness.yaml
points:
  K100,fixed:
    phases.wipe.force.settling_time: {value: 1.324, rel: 0.02, min: 1.0}
    phases.wipe.force.reversals: {max: 0}
  K100,estimated:
    phases.wipe.force.settling_time: {value: 0.464, rel: 0.02, max: 1.0}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: 2.979e-10, abs: 1.0e-5, min: -0.05, max: 0.05}
  K300,fixed:
    phases.wipe.force.settling_time: {value: 0.44, rel: 0.02, min: 0.3}
    phases.wipe.force.reversals: {max: 0}
  K300,estimated:
    phases.wipe.force.settling_time: {value: 0.248, rel: 0.05, max: 0.4}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: 9.255e-10, abs: 1.0e-5, min: -0.05, max: 0.05}
  K1000,fixed:
    phases.wipe.force.settling_time: {value: 0.128, rel: 0.05}
    phases.wipe.force.reversals: {max: 0}
  K1000,estimated:
    phases.wipe.force.settling_time: {value: 0.136, rel: 0.05, max: 0.2}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: -1.11e-16, abs: 1.0e-5, min: -0.05, max: 0.05}
  K3000,fixed:
    phases.wipe.force.overshoot: {value: 0.1884, rel: 0.02, min: 0.1}
    phases.wipe.force.reversals: {min: 1}
  K3000,estimated:
    phases.wipe.force.settling_time: {value: 0.124, rel: 0.05, max: 0.2}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: -2.951e-08, abs: 1.0e-5, min: -0.05, max: 0.05}
  K10000,fixed:
    phases.wipe.force.peak: {value: 5.874, rel: 0.01, min: 5.0}
    phases.wipe.force.reversals: {min: 3}
  K10000,estimated:
    phases.wipe.force.settling_time: {value: 0.108, rel: 0.05, max: 0.2}
    phases.wipe.force.peak: {value: 3.0, abs: 0.01, max: 5.0}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: -5.901e-07, abs: 1.0e-5, min: -0.05, max: 0.05}
