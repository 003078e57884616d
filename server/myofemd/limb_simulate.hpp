#pragma once
// `myofemd simulate --config LIMB.yaml`: an EMG recording through a limb's muscles, each on its
// channel, the joint isometric, driven by an angle file or free, as fast as the machine allows
// and bit-for-bit repeatable. Writes joint.csv (the joint and every muscle's load on the child,
// per step) and joint.sto (OpenSim's inverse-dynamics layout: time, <hinge>_moment).

#include <string>

namespace myofem::cli {

struct LimbSimulateOptions {
  std::string config, emg, out;
  std::string angle, angle_column;  ///< the driven mode's joint angle file and column
  double volts_per_unit = 0;        ///< of an EMG file in counts; 0: as the file is
  double step_s = 0;                ///< every muscle's step in place of its config's (0: keep)
};

/// @throws std::runtime_error naming the file, line and key for a bad config, an angle file
///   outside the joint's range or not covering the EMG, a channel the recording lacks.
void run_limb_simulate(const LimbSimulateOptions& options);

}  // namespace myofem::cli
