#pragma once
// EMG recordings from files: CSV with a `time_s,<channel...>` header, or EDF, BDF and GDF
// (header checked by biosig_header.hpp, records read by biosig_records.hpp). Uniformly
// sampled; NaN samples (a dropout marker, or a sample outside its digital range: saturated) are
// counted and replaced by zero, never passed on; infinite and physically impossible samples are
// refused.

#include <string>
#include <vector>

namespace myofem::io {

/// A sample in a voltage unit beyond this (V) is refused: no biopotential amplifier's input
/// range reaches it (surface-EMG amplifiers span a few mV to 0.5 V, BioSemi's ActiveTwo
/// +-262 mV; general-purpose DAQ inputs +-10 V), so such a value is a unit or scale error.
inline constexpr double kMaxSampleVolts = 10.0;
/// A sample in another unit (ADC counts; a CSV, whose unit is not stated) beyond this is
/// refused: the full scale of a 32-bit converter, 2^31 counts. Any real recording in volts or
/// in counts passes; 1e30 does not.
inline constexpr double kMaxSampleCounts = 2147483648.0;

struct EmgRecording {
  std::string source;                     ///< file it came from
  double sample_rate_hz = 0;              ///< Hz
  double start_time_s = 0;                ///< time of the first sample (s)
  std::vector<std::string> channels;      ///< labels
  std::vector<std::vector<double>> data;  ///< per channel, signal units
  /// Per channel: "V" for a channel in volts (an EDF/BDF/GDF voltage unit, converted; or
  /// after to_volts); else the file's own unit ("adu"), "" where the file states none (CSV).
  std::vector<std::string> units;
  long nan_samples = 0;  ///< NaN samples found (now zero)

  size_t sample_count() const { return data.empty() ? 0 : data.front().size(); }
  /// Index of channel `name`; @throws std::invalid_argument listing the channels.
  int channel(const std::string& name) const;
};

/// Reads a CSV recording: header `time_s,<names>`, then one row per sample with a number in
/// every cell ("nan" allowed: counted, set to 0). Times must increase strictly and evenly
/// (within 1% of the mean interval).
/// @throws std::runtime_error "FILE:LINE: what" for a missing or malformed header, more than
/// kMaxRecordingChannels channels, a non-numeric cell, an infinite sample or one beyond
/// kMaxSampleCounts, a wrong cell count, non-monotonic, duplicate or uneven times, no data or
/// more than kMaxRecordingSamples; "FILE: N bytes: larger than any EMG recording" past
/// kMaxRecordingFileBytes (file_limits.hpp).
EmgRecording read_emg_csv(const std::string& path);

/// Reads EDF, BDF or GDF (all channels at the file's sample rate) once read_biosig_header has
/// checked the header against the file. Channels in a voltage unit (uV,
/// mV, V) are returned in V; other units (e.g. ADC counts) as they are.
/// @throws std::runtime_error naming the file: the header check's errors, unreadable data, or
/// "FILE: record R, channel C 'label': sample X V beyond any amplifier's range" (beyond
/// kMaxSampleVolts, or kMaxSampleCounts for other units).
EmgRecording read_emg_biosig(const std::string& path);

/// By extension: .csv, else EDF, BDF or GDF (.edf, .bdf, .gdf).
EmgRecording read_emg(const std::string& path);

/// Makes every channel volts: those not in volts (ADC counts, a CSV's unstated unit) are
/// multiplied by `volts_per_unit` (V per file unit, the amplifier's gain; one expression,
/// so the replay's wire values and an offline run of the same file are the same doubles).
/// @throws std::runtime_error naming the file for a factor that is not in (0, 1], when every
/// channel is in volts already (the factor would apply twice), or for a converted sample
/// beyond kMaxSampleVolts (the factor is wrong).
void to_volts(EmgRecording* rec, double volts_per_unit);

/// The channels of `rec` that are not in volts, as "1 'EMG' in 'adu'" phrases joined by ", ";
/// empty when every channel is.
std::string channels_not_in_volts(const EmgRecording& rec);

/// Writes a CSV recording (the format read_emg_csv reads). @throws std::runtime_error.
void write_emg_csv(const std::string& path, const EmgRecording& rec);

/// Writes EDF (European Data Format, 16-bit): data records of `samples_per_record` samples
/// (0: one second's), the last one padded with zeros, each channel in uV scaled to its own peak,
/// so the quantisation step is the peak / 32767. @throws std::runtime_error for 1 s records at a
/// sample rate that is not a whole number of Hz, an empty recording, or a write failure.
void write_emg_edf(const std::string& path, const EmgRecording& rec, int samples_per_record = 0);

}  // namespace myofem::io
