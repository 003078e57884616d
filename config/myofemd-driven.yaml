# myofemd run: the paper's muscle with its insertion driven by a muscle-tendon length
# (config/paper-driven.yaml), live over DDS: the EMG on rt/myofem/emg/emg0, the length on
# rt/myofem/paper/motion (`./scripts/demo --muscle driven`, or myofem-replay --motion FILE
# --muscle paper). As config/myofemd.yaml otherwise.

daemon:
  motion_wait_s: 0.02       # a step whose length sample has not come waits this long for it

dds:
  domain_id: 0
  config: cyclonedds-loopback.xml

muscles:
  - name: paper                     # topics rt/myofem/paper/... and rt/myofem/paper/motion
    simulation: paper-driven.yaml
    emg_stream: emg0
    channel: 0
    channel_count: 1
    sample_rate_hz: 2000
    motion_rate_hz: 100             # the length's samples per second
    # A moving muscle's preconditioner goes stale sooner (2.5 CG iterations a step against
    # 1.6 held, offline at 1 ms: 845 against 1112 steps/s): it runs live at 5 ms steps.
    step_s: 0.005
    mvc_calibration: ../data/emg/sample_emg.csv
