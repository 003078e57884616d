#include "myofemd/emg_mvc.hpp"

#include <algorithm>
#include <stdexcept>

namespace myofem::cli {

double run_mvc(const io::RunConfig& cfg, const io::EmgRecording& rec,
               const std::vector<double>& emg, const std::string& channel) {
  double mvc = cfg.emg.mvc;
  if (cfg.calibrate_mvc) {
    const double fs = rec.sample_rate_hz;
    // The window in recording time, clipped to the recording.
    const auto index = [&](double t) {
      const double i = std::max(0.0, (t - rec.start_time_s) * fs);
      return static_cast<size_t>(std::min<double>(i, static_cast<double>(emg.size())));
    };
    const size_t begin = index(cfg.mvc_window_start_s), end = index(cfg.mvc_window_end_s);
    if (begin >= end)
      throw std::runtime_error(cfg.path + ": emg.mvc_window_s lies outside the recording " +
                               rec.source);
    mvc = calibrate_mvc(cfg.emg, fs, emg, begin, end);
  }
  if (!(mvc > 0))
    throw std::runtime_error(rec.source + ": channel '" + channel +
                             "' is flat: no MVC can be calibrated from it");
  return mvc;
}

}  // namespace myofem::cli
