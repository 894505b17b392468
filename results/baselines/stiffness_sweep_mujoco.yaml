# Regression baseline of the sweep sweeps/stiffness.yaml on the MuJoCo plant (drive ideal,
# the contact calibrated to the true K_amb, frictionless): the study of
# stiffness_sweep.yaml, whose kinematic runs it should match where the physics does not
# enter. It does: fixed gains chatter at 10,000 N/m (6 reversals, 5.8 N) and are sluggish
# at 100 N/m (1.32 s); the estimate settles without overshoot or reversal at every point.
# K̂ ends within 0.3 % of the true stiffness (on the kinematic plant to 1e-9): a tolerance
# of 1e-4 on it, the bounds 5 %.
sweep: ../../sweeps/stiffness.yaml
plant: mujoco
points:
  K100,fixed:
    phases.wipe.force.settling_time: {value: 1.324, rel: 0.02, min: 1.0}
    phases.wipe.force.reversals: {max: 0}
  K100,estimated:
    phases.wipe.force.settling_time: {value: 0.464, rel: 0.02, max: 1.0}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: -0.0017413, abs: 1.0e-4, min: -0.05, max: 0.05}
  K300,fixed:
    phases.wipe.force.settling_time: {value: 0.44, rel: 0.02, min: 0.3}
    phases.wipe.force.reversals: {max: 0}
  K300,estimated:
    phases.wipe.force.settling_time: {value: 0.248, rel: 0.05, max: 0.4}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: -0.0029168, abs: 1.0e-4, min: -0.05, max: 0.05}
  K1000,fixed:
    phases.wipe.force.settling_time: {value: 0.128, rel: 0.05}
    phases.wipe.force.reversals: {max: 0}
  K1000,estimated:
    phases.wipe.force.settling_time: {value: 0.136, rel: 0.05, max: 0.2}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: -0.0006733, abs: 1.0e-4, min: -0.05, max: 0.05}
  K3000,fixed:
    phases.wipe.force.overshoot: {value: 0.17546, rel: 0.02, min: 0.1}
    phases.wipe.force.reversals: {min: 1}
  K3000,estimated:
    phases.wipe.force.settling_time: {value: 0.124, rel: 0.05, max: 0.2}
    phases.wipe.force.overshoot: {max: 0.01}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: -0.0001194, abs: 1.0e-4, min: -0.05, max: 0.05}
  K10000,fixed:
    phases.wipe.force.peak: {value: 5.805, rel: 0.01, min: 5.0}
    phases.wipe.force.reversals: {min: 3}
  K10000,estimated:
    phases.wipe.force.settling_time: {value: 0.108, rel: 0.05, max: 0.2}
    phases.wipe.force.peak: {value: 3.0, abs: 0.01, max: 5.0}
    phases.wipe.force.reversals: {max: 0}
    phases.wipe.stiffness_estimate.final_error: {value: 0.0004331, abs: 1.0e-4, min: -0.05, max: 0.05}
