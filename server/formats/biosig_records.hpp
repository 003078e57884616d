#pragma once
// The data records of EDF, BDF and GDF files, read by the project itself after
// parse_biosig_header has checked the header against the file: every offset below is inside the
// bytes the check counted. libbiosig read them before and was retired from it by fuzzing: left
// to detect the format it took an EDF with "ALPHA-TRACE-MEDICAL" in its data for an Alpha Trace
// file and crashed, and told the format, a GDF that passed the header check still made its
// sopen() fread a null FILE. The records are simple (Kemp et al. 1992 for EDF, BioSemi's 24-bit
// variant for BDF, Schloegl 2006 for GDF): per record, each signal's samples in turn.

#include <string>
#include <vector>

#include "formats/biosig_header.hpp"

namespace myofem::io {

/// Signals of one recording as a file holds them, before the project's sample checks.
struct SignalBlock {
  double sample_rate_hz = 0;                 ///< Hz (one rate: the header check ensured it)
  std::vector<std::string> labels;           ///< per signal
  std::vector<std::vector<double>> samples;  ///< per signal, in its unit; NaN: saturated
  std::vector<double> volts_per_unit;        ///< per signal; 0 when not a voltage
};

/// The data records of the EDF, BDF or GDF file `path` with the checked header `h`: each
/// signal's stored samples (h.scales[c].sample_type, little-endian) scaled linearly from its
/// digital to its physical range. A sample outside the digital range is NaN (saturated or
/// invalid, as libbiosig marks it), and so is a stored float NaN. @throws std::runtime_error
/// naming `path` when the file cannot be read (it changed since the check).
SignalBlock read_biosig_signals(const std::string& path, const BiosigHeader& h);

}  // namespace myofem::io
