# myofemd run: the paper's muscle, live over DDS, driven by channel 0 of the EMG stream "emg0"
# (what `myofem-replay` publishes the bundled recording as). Every key is optional except
# muscles; the values shown are the defaults unless marked.

daemon:
  mesh_rate_hz: 60          # SurfaceFrame_ per simulated second
  status_rate_hz: 2         # ServerStatus_ per wall second (and on every change of state)
  stale_timeout_s: 0.5      # no EMG this long: step on the wall clock with zero excitation
  max_lag_s: 0.1            # further behind real time than this: skip steps (deadline misses)
  max_gap_s: 1.0            # gaps up to this are filled with zeros; longer: a new timeline
  max_frame_samples: 4096   # per frame, all channels; larger frames are rejected
  queue_frames: 512         # EMG frames buffered per muscle
  deterministic: true       # live equals offline: a late preconditioner factor is waited for
                            # (counted: refresh_waits) and no step is skipped. false: real time,
                            # nothing waited for, lateness counted (late_refreshes, deadline_misses)
  realtime: false           # true: SCHED_FIFO step threads and mlockall when permitted. Off
                            # by default: on the project's shared 2-core VM it did not lower
                            # the latency tail and locked 530 MB (docs/performance.md, "Real time")
  log_level: info

dds:
  domain_id: 0
  config: cyclonedds-loopback.xml   # relative to this file; remove to use CYCLONEDDS_URI.
                                    # A lab network: cyclonedds-lab.xml (unicast) or
                                    # cyclonedds-lab-multicast.xml (docs/install.md)

muscles:
  - name: paper                     # topics rt/myofem/paper/...
    simulation: paper.yaml          # mesh, materials, fibers, activation, EMG filters
    emg_stream: emg0
    channel: 0
    channel_count: 1
    sample_rate_hz: 2000
    # The live step. paper.yaml's 1 ms costs 1.2-1.6 ms per step with the fibers on this
    # project's 2-core VM (docs/performance.md, "Real time"), more than real time allows; 2 ms keeps up
    # with a margin. Remove to step as paper.yaml does.
    step_s: 0.002
    # MVC: the bundled recording's own peak envelope over paper.yaml's emg.mvc_window_s, as
    # `myofemd simulate` calibrates it (a lab would record an MVC trial, or send SET_MVC).
    mvc_calibration: ../data/emg/sample_emg.csv
