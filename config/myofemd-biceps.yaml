# myofemd run: the bundled real biceps (config/biceps.yaml: 5 687 tets, 100 Laplace fibers),
# live over DDS, driven by channel 0 of the EMG stream "emg0" (`./scripts/demo --muscle biceps`).
# As config/myofemd.yaml otherwise.

daemon:
  mesh_rate_hz: 30          # a 5 687-tet surface: half the paper muscle's rate is plenty to watch

dds:
  domain_id: 0
  config: cyclonedds-loopback.xml

muscles:
  - name: biceps                    # topics rt/myofem/biceps/...
    simulation: biceps.yaml
    emg_stream: emg0
    channel: 0
    channel_count: 1
    sample_rate_hz: 2000
    # The live step. Offline on this project's 2-core VM the biceps takes 10.1 ms per 10 ms step
    # (6.6 CG iterations; 2.8 ms per 1 ms step): 10 ms is the shortest step near real time
    # (README, "Your own muscle"). Where a step runs late the daemon skips and counts it.
    step_s: 0.01
    mvc_calibration: ../data/emg/sample_emg.csv
