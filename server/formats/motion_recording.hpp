#pragma once
// Recorded motion for driven attachments: a muscle-tendon length or a joint angle over time,
// from a CSV (`time_s,<columns>`, e.g. `time_s,mtu_length_m` or `time_s,angle_rad`) or an
// OpenSim storage file (.sto, .mot: a muscle's length from MuscleAnalysis, or a coordinate
// from inverse kinematics), one column picked by name. Uniformly sampled, on the EMG's clock.

#include <string>
#include <vector>

namespace myofem::io {

/// |motion value| beyond this, in the unit a driven attachment takes, is refused: 10 m of
/// muscle-tendon length, or 10 rad (over a turn and a half) of joint angle, is no body's. The
/// live motion topic's frames are checked against the same bound.
inline constexpr double kMaxMotionValue = 10.0;

/// What a motion column drives, which bounds its values (read_motion).
enum class MotionKind {
  /// not known to the caller (myofem-replay): the column's suffix says (`_m` a length, `_rad`
  /// or `_deg` an angle), else |value| <= kMaxMotionValue
  kAny,
  kLength,  ///< a muscle-tendon length (m): in (0, kMaxMotionValue]
  kAngle,   ///< a joint angle (rad, or degrees converted): |angle| <= kMaxMotionValue
};

struct MotionRecording {
  std::string source;          ///< the file
  std::string column;          ///< the column read
  std::vector<double> time_s;  ///< s, strictly increasing, evenly spaced
  std::vector<double> value;   ///< the column's values as the file has them
  std::vector<int> line;       ///< the file's line of each sample (for messages)
  /// The values are angles in degrees: an OpenSim file's `inDegrees=yes` (for its angle
  /// columns), or a CSV column named `*_deg`.
  bool in_degrees = false;

  double sample_interval_s() const {
    return (time_s.back() - time_s.front()) / static_cast<double>(time_s.size() - 1);
  }
  /// The rate a stream of these samples carries (Hz): what myofem-replay publishes and what
  /// `myofemd simulate` times the samples by, so the two agree to the bit.
  double sample_rate_hz() const { return 1.0 / sample_interval_s(); }
  /// The value in the unit a driven attachment takes (m, or rad for degrees), rounded to the
  /// wire's float32 as myofem-replay sends it.
  float wire_value(size_t i) const;
};

/// Reads `path`: .sto and .mot as OpenSim storage (header lines up to `endheader`, then a
/// labels line whose first label is `time`, then rows of numbers separated by tabs or spaces),
/// anything else as CSV (`time_s,<names>` then rows). `column` names the column; empty picks
/// the only one after time.
/// `kind` bounds the values (MotionKind).
/// @throws std::runtime_error "FILE:LINE: what" for a missing header or `endheader`, a storage
///   header's nRows or nColumns (datarows, datacolumns) that the rows or labels contradict, an
///   unknown column (listing those there are), a cell that is not a finite number, a value
///   beyond its kind's bounds (naming the column), a wrong cell count, times that do not
///   increase or are uneven (beyond 1 % of the mean interval), fewer than 2 samples, or a file
///   past kMaxRecordingFileBytes or kMaxRecordingSamples.
MotionRecording read_motion(const std::string& path, const std::string& column = "",
                            MotionKind kind = MotionKind::kAny);

}  // namespace myofem::io
