#pragma once
// The header of an EDF, BDF or GDF recording, parsed and checked before any data record is
// read (biosig_records.hpp): every field a reader walks by is checked against the bytes
// actually present. (libbiosig, which read these files before, believed what a header said: an
// EDF claiming more signals than it held crashed it.) Specs: EDF, Kemp et al. 1992
// (https://www.edfplus.info/specs/edf.html); BDF, BioSemi's 24-bit variant of it; GDF 1 and 2,
// Schloegl 2006 (arXiv cs/0608052).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace myofem::io {

struct BiosigHeader {
  enum class Format { kEdf, kBdf, kGdf1, kGdf2 };
  Format format = Format::kEdf;
  bool is_gdf() const { return format == Format::kGdf1 || format == Format::kGdf2; }
  int signals = 0;
  std::int64_t records = 0;                      ///< whole data records the file holds
  double record_seconds = 0;                     ///< duration of one data record (s), > 0
  std::uintmax_t header_bytes = 0;               ///< where the first data record starts
  std::uintmax_t record_bytes = 0;               ///< one data record, all signals
  std::vector<std::string> labels;               ///< per signal, trimmed
  std::vector<std::int64_t> samples_per_record;  ///< per signal
  /// Per signal: physical = (digital - digital_min) * gain + physical_min, in `unit`.
  struct Scale {
    double physical_min = 0, physical_max = 1, digital_min = 0, digital_max = 1;
    std::string unit;  ///< EDF/BDF/GDF 1's physical dimension, trimmed ("uV"); "" for GDF 2
    /// Volts per physical unit (from `unit`, or GDF 2's dimension code); 0: not a voltage
    /// (ADC counts, "adu", unknown).
    double volts_per_unit = 0;
    /// How a sample is stored, as a GDF type code (kGdfInt16 for EDF, kGdfInt24 for BDF).
    std::uint32_t sample_type = 0;
  };
  std::vector<Scale> scales;
};

/// GDF sample type codes (GDF 2, table 3) the readers accept; EDF is kGdfInt16, BDF kGdfInt24.
inline constexpr std::uint32_t kGdfInt8 = 1, kGdfUint8 = 2, kGdfInt16 = 3, kGdfUint16 = 4,
                               kGdfInt32 = 5, kGdfUint32 = 6, kGdfInt64 = 7, kGdfUint64 = 8,
                               kGdfFloat32 = 16, kGdfFloat64 = 17, kGdfInt24 = 255 + 24;

/// Bytes per sample of a GDF type code above, 0 for any other.
int biosig_sample_bytes(std::uint32_t sample_type);

/// Volts per unit of an EDF physical dimension ("uV" -> 1e-6, also "µV" in UTF-8 or Latin-1,
/// "nV", "mV", "V", "kV"), or 0 for any other unit (ADC counts, "adu", "").
double volts_per_unit(const std::string& unit);

/// Volts per unit of a GDF 2 physical dimension code (ISO/IEEE 11073-10101: volt is 4256, its
/// low 5 bits a decimal prefix, 19 micro), or 0 for a code that is not a voltage.
double volts_per_gdf_unit_code(std::uint16_t code);

/// Bytes of a file's start that parse_biosig_header needs to see: its fixed header and 256
/// per signal. At least 256; more once the fixed header names the signal count.
std::uintmax_t biosig_header_span(std::string_view first_256_bytes);

/// Parses and checks the header in `head` (the file's first bytes: all of them, or at least
/// biosig_header_span's) of a file of `file_bytes` bytes at `path`. Checks: the format's magic;
/// numeric fields that are numbers (finite) or integers in range; the header size the format
/// implies; 1..kMaxRecordingChannels signals; per signal a physical range that is not empty and
/// a digital range inside the format's sample width, minimum below maximum; the same number of
/// samples per record in every signal (one sample rate); a known GDF sample type; data records
/// the file's bytes hold (a header with -1, "unknown", gets the whole records present); at most
/// kMaxRecordingSamples samples.
/// @throws std::runtime_error naming `path` and the field ("PATH: EDF header field 'number of
///   data records' (bytes 236-243) = 'many': not an integer").
BiosigHeader parse_biosig_header(std::string_view head, std::uintmax_t file_bytes,
                                 const std::string& path);

/// Reads the header of `path` (after checked_file_size with kMaxRecordingFileBytes) and
/// parses it. @throws std::runtime_error as parse_biosig_header, or "cannot open".
BiosigHeader read_biosig_header(const std::string& path);

}  // namespace myofem::io
