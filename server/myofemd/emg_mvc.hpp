#pragma once
// A run config's MVC for one channel of a recording: its emg.mvc, or calibrated as the peak of
// the envelope over emg.mvc_window_s (clipped to the recording). One rule for a muscle's
// `simulate` and for each muscle of a limb.

#include <string>
#include <vector>

#include "formats/emg_recording.hpp"
#include "setup/simulation_config.hpp"

namespace myofem::cli {

/// @param samples the channel's samples; @param channel its label, for messages.
/// @throws std::runtime_error "CONFIG: emg.mvc_window_s lies outside the recording EMG" or
///   "EMG: channel 'C' is flat: no MVC can be calibrated from it".
double run_mvc(const io::RunConfig& config, const io::EmgRecording& recording,
               const std::vector<double>& samples, const std::string& channel);

}  // namespace myofem::cli
