# myofemd run for a recording of your own, shown with the bundled real one
# (data/emg/real/biosppy_emg_1.edf, BioSPPy, BSD-3): the paper's muscle on EMG stream "emg0".
# A stream must come at the rate the muscle is told (sample_rate_hz: the recording's or the
# amplifier's), in volts (myofem-replay --volts-per-unit converts a file in ADC counts), and
# the MVC must come from the same units (mvc_calibration, with the same volts per unit).
# docs/clients.md, "Your own recording". Unset keys take myofemd.yaml's defaults.

dds:
  config: cyclonedds-loopback.xml

muscles:
  - name: paper
    simulation: paper.yaml
    emg_stream: emg0
    # The recording's rate: 1000 Hz (the paper's muscle is set for 2000 by default).
    sample_rate_hz: 1000
    step_s: 0.002                   # the live step (myofemd.yaml says why); simulate --step-s
    # The MVC: the recording's own peak envelope (paper.yaml calibrates over the whole of it;
    # this one's largest burst comes at 16 s). A lab calibrates from an MVC trial instead.
    mvc_calibration: ../data/emg/real/biosppy_emg_1.edf
    # The file is in 12-bit ADC counts ("adu") and states no gain: 7.985e-7 V per count is a
    # BITalino-style EMG sensor's (3.3 V over 4096 counts, gain 1009), an assumption that sets
    # only the scale (+-0.4 mV), not the excitation, which the MVC normalises.
    mvc_calibration_volts_per_unit: 7.985e-7
