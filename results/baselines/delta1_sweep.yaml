# Regression baseline of the sweep sweeps/delta1.yaml: δ1 of the force reference on a wavy
# surface (5.24), a tenth of the circle. A sweep baseline holds its metrics per point.
#
# Tolerances as in wipe_circle.yaml: the runs are deterministic, a tolerance absorbs the
# slack a correct change may bring (solver accuracy, a contact a cycle apart). The bounds
# say what the physics requires: the waviness moves the reference surface by up to 5 mm
# at ṡ = 0.1 rad/s, and the force loop (4.29) lags it by about δ1, so the steady error
# grows with δ1 and stays far below the 3 N reference for δ1 ≤ 0.3 s.
sweep: ../../sweeps/delta1.yaml
points:
  delta1-0.03:
    phases.wipe.force.steady_mean_abs_error: {value: 0.008612, rel: 0.01, max: 0.05}
    phases.wipe.path_error_max_mm: {max: 0.4}
    solver_status.failed: {max: 0}
  delta1-0.1:
    phases.wipe.force.steady_mean_abs_error: {value: 0.02656, rel: 0.01, max: 0.1}
    solver_status.failed: {max: 0}
  delta1-0.3:
    phases.wipe.force.steady_mean_abs_error: {value: 0.07314, rel: 0.01, max: 0.3}
    solver_status.failed: {max: 0}
