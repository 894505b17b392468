# yaml-language-server: $schema=../schemas/sweep.schema.json
# δ1 of the force reference on a wavy surface (cf. Fig. 5.8–5.17): the smaller δ1, the
# faster the force loop (4.29) and the smaller the force error the waviness (5.24) causes.
task: ../tasks/wipe_circle.yaml
set:
  phases.wipe.path.circle.turns: 0.1
  scene.waviness: {amplitude: 0.005, k: 2}
axes:
  - key: phases.wipe.force.delta1
    values: [0.03, 0.1, 0.3]
    labels: [delta1-0.03, delta1-0.1, delta1-0.3]
metrics: [phases.wipe.force.steady_mean_abs_error, phases.wipe.force.error_max]
figures: [force_time, force_s]
