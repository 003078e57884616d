# myofemd run hosting a limb (docs/limb.md): config/limb-paper.yaml's two paper muscles on one
# hinge, each on its channel of one EMG stream "emg0" of two channels (emg1 the flexor's, emg2
# the extensor's: what `myofem-replay` publishes data/emg/agonist_antagonist.csv as, a synthetic
# agonist-antagonist pattern from myofem-synth). It publishes rt/myofem/paper_pair/joint (the
# joint's angle and torque, each muscle's share), and each muscle on its own topics as a lone
# muscle would (rt/myofem/flexor/..., rt/myofem/extensor/...).

daemon:
  log_level: info

dds:
  domain_id: 0
  config: cyclonedds-loopback.xml

limbs:
  - limb: limb-paper.yaml          # bodies, hinge, mode (isometric here), muscles
    # name: paper_pair             # the <limb> of rt/myofem/<limb>/...: the limb config's name
    emg_stream: emg0
    channels: [emg1, emg2]         # the stream's channel labels, in its frames' order
    sample_rate_hz: 2000
    # motion_rate_hz: 100          # mode driven: the angle stream rt/myofem/<limb>/motion (rad)
    # The live step: two paper muscles take 2.0 ms a step on one core (docs/limb.md, "Speed");
    # 5 ms keeps up with a margin on this project's 2-core VM. Remove to step as paper.yaml does.
    step_s: 0.005
    # Each muscle's MVC: its channel's peak envelope in this recording over paper.yaml's
    # emg.mvc_window_s, as `myofemd simulate` calibrates it.
    mvc_calibration: ../data/emg/agonist_antagonist.csv
