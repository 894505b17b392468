# Regression baseline of the sweep sweeps/soft_patch.yaml: the thesis' wipe (1000 N/m)
# crosses a patch of 300 or 3000 N/m halfway round (a step at its rim), the declared K
# fixed at 1000 N/m against the stiffness estimated online with δ1 scheduled.
#
# The rim is a step of the force at a held depth (×0.3 in, ×3.3 out of the soft patch; ×3
# and ×1/3 for the stiff one), the same whatever the gains: both break the 5 N bound
# there, for a few cycles. What the estimate must do (issue 28): be back within 5 % of the
# true stiffness after each step (it relearns at a step no spring explains: 8 ms, two
# cycles, measured), and end at the surface's 1000 N/m.
sweep: ../../sweeps/soft_patch.yaml
points:
  soft300,fixed:
    phases.wipe.force.error_rms: {value: 0.2481, rel: 0.02}
  soft300,estimated:
    phases.wipe.force.error_rms: {value: 0.2476, rel: 0.02}
    phases.wipe.stiffness_estimate.catch_up_max: {value: 0.008, abs: 0.008, max: 1.0}
    phases.wipe.stiffness_estimate.final_error: {value: -5.068e-10, abs: 1.0e-5, min: -0.05, max: 0.05}
  stiff3000,fixed:
    phases.wipe.force.reversals: {min: 3}
  stiff3000,estimated:
    phases.wipe.force.reversals: {max: 2}
    phases.wipe.stiffness_estimate.catch_up_max: {value: 0.008, abs: 0.008, max: 1.0}
    phases.wipe.stiffness_estimate.final_error: {value: 1.927e-08, abs: 1.0e-5, min: -0.05, max: 0.05}
