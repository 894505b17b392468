# yaml-language-server: $schema=../schemas/sweep.schema.json
# A surface whose stiffness changes along the path: the thesis' wipe (1000 N/m) crosses a
# patch of another stiffness halfway round (scene.soft_patch: its rim a 5 mm blend), with
# the declared K fixed at 1000 N/m against the stiffness estimated online and δ1
# scheduled (constraints.stiffness, stability.schedule). On the softer patch fixed gains
# are sluggish (R = 3.3 of 4.27), on the stiffer one they chatter (R = 0.33 at 3000 N/m);
# the estimate follows the patch within a fraction of a second either way.
task: ../tasks/wipe_circle.yaml
set:
  phases.wipe.path.circle.turns: 0.6   # in and out of the patch (s from 0.84 π to 1.16 π)
axes:
  - key: scene.soft_patch
    values: [{stiffness: 300}, {stiffness: 3000}]
    labels: [soft300, stiff3000]
  - key: gains
    sets:
      - {phases.wipe.force.stiffness: 1000, phases.wipe.force_bounds.stiffness: 1000}
      - phases.wipe.force.stiffness: &estimate {estimate: {guess: 1000, range: [50, 20000]}}
        phases.wipe.force_bounds.stiffness: *estimate
        phases.wipe.force.delta1: auto
        phases.wipe.force_bounds.delta1: auto
    labels: [fixed, estimated]
metrics:
  - phases.wipe.force.error_rms
  - phases.wipe.force.error_max
  - phases.wipe.force.peak
  - phases.wipe.force.reversals
  - phases.wipe.stiffness_estimate.catch_up_max
figures: [force_time, force_s]
