#pragma once
// EMG recordings from files: CSV with a `time_s,<channel...>` header, or EDF, BDF and GDF
// through libbiosig. Uniformly sampled; NaN samples are counted and replaced by zero, never
// passed on.

#include <string>
#include <vector>

namespace myofem::io {

struct EmgRecording {
  std::string source;                     ///< file it came from
  double sample_rate_hz = 0;              ///< Hz
  double start_time_s = 0;                ///< time of the first sample (s)
  std::vector<std::string> channels;      ///< labels
  std::vector<std::vector<double>> data;  ///< per channel, signal units
  long nan_samples = 0;                   ///< NaN samples found (now zero)

  size_t sample_count() const { return data.empty() ? 0 : data.front().size(); }
  /// Index of channel `name`; @throws std::invalid_argument listing the channels.
  int channel(const std::string& name) const;
};

/// Reads a CSV recording: header `time_s,<names>`, then one row per sample with a number in
/// every cell ("nan" allowed: counted, set to 0). Times must increase strictly and evenly
/// (within 1% of the mean interval).
/// @throws std::runtime_error "FILE:LINE: what" for a missing or malformed header, a
/// non-numeric cell, a wrong cell count, non-monotonic, duplicate or uneven times, or no data.
EmgRecording read_emg_csv(const std::string& path);

/// Reads EDF, BDF or GDF through libbiosig (all channels at the file's sample rate). Channels
/// in a voltage unit (uV, mV, V) are returned in V; other units (e.g. ADC counts) as they are.
/// @throws std::runtime_error naming the file for unreadable or inconsistent files.
EmgRecording read_emg_biosig(const std::string& path);

/// By extension: .csv, else libbiosig (.edf, .bdf, .gdf).
EmgRecording read_emg(const std::string& path);

/// Writes a CSV recording (the format read_emg_csv reads). @throws std::runtime_error.
void write_emg_csv(const std::string& path, const EmgRecording& rec);

/// Writes EDF (European Data Format, 16-bit): 1 s data records (the last one padded with
/// zeros), each channel in uV scaled to its own peak, so the quantisation step is the peak /
/// 32767. @throws std::runtime_error for a sample rate that is not a whole number of Hz, an
/// empty recording, or a write failure.
void write_emg_edf(const std::string& path, const EmgRecording& rec);

}  // namespace myofem::io
