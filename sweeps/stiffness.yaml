# yaml-language-server: $schema=../schemas/sweep.schema.json
# A contact nobody measured (cf. 5.13–5.16): the true stiffness from 100 to 10,000 N/m
# under the thesis' gains with the declared K fixed at 1000 N/m, against the same task
# with the stiffness estimated online and δ1 scheduled inside the force loop's
# well-behaved region (4.27) for the estimate's interval (constraints.stiffness,
# stability.schedule). Fixed gains chatter on a stiff contact (R = K/K_amb small:
# complex poles) and are sluggish on a soft one (R large: a pole near 1); the estimate
# makes R = 1 within a few cycles of contact.
task: ../tasks/wipe_circle.yaml
set:
  phases.wipe.path.circle.turns: 0.1
axes:
  - key: scene.surface.stiffness
    values: [100, 300, 1000, 3000, 10000]
    labels: [K100, K300, K1000, K3000, K10000]
  - key: gains
    sets:
      - {phases.wipe.force.stiffness: 1000, phases.wipe.force_bounds.stiffness: 1000}
      # the estimate starts where the fixed gains stay, at the declared 1000 N/m, knowing
      # only that the contact lies within [50, 20000] N/m
      - phases.wipe.force.stiffness: &estimate {estimate: {guess: 1000, range: [50, 20000]}}
        phases.wipe.force_bounds.stiffness: *estimate
        phases.wipe.force.delta1: auto
        phases.wipe.force_bounds.delta1: auto
    labels: [fixed, estimated]
metrics:
  - phases.wipe.force.settling_time
  - phases.wipe.force.overshoot
  - phases.wipe.force.peak
  - phases.wipe.force.reversals
  - phases.wipe.force.steady_mean_abs_error
  - phases.wipe.stiffness_estimate.final_error
figures: [force_time]
