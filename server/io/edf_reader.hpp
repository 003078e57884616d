#pragma once
// EDF and BDF data records read by the project itself, after parse_biosig_header has checked
// the header against the file: every offset below is inside the bytes the check counted.
// libbiosig, left to detect the format, took an EDF with "ALPHA-TRACE-MEDICAL" in its first
// kilobyte of data for an Alpha Trace file and crashed (found by fuzzing); EDF and BDF are
// simple enough (Kemp et al. 1992; BioSemi's 24-bit variant) to need no library.

#include <string>
#include <vector>

#include "io/biosig_header.hpp"

namespace myofem::io {

/// Signals of one recording as a file holds them, before the project's sample checks.
struct SignalBlock {
  double sample_rate_hz = 0;                 ///< Hz (one rate: the header check ensured it)
  std::vector<std::string> labels;           ///< per signal
  std::vector<std::vector<double>> samples;  ///< per signal, in its unit; NaN: saturated
  std::vector<double> volts_per_unit;        ///< per signal; 0 when not a voltage
};

/// Volts per unit of an EDF physical dimension ("uV" -> 1e-6, also "µV" in UTF-8 or Latin-1,
/// "nV", "mV", "V", "kV"), or 0 for any other unit (ADC counts, "adu", "").
double volts_per_unit(const std::string& unit);

/// The data records of the EDF or BDF file `path` with the checked header `h`: each signal's
/// digital samples (16- or 24-bit little-endian two's complement) scaled linearly from its
/// digital to its physical range. A sample outside the digital range is NaN (saturated or
/// invalid, as libbiosig marks it). @throws std::runtime_error naming `path` when the file
/// cannot be read (it changed since the check).
SignalBlock read_edf_signals(const std::string& path, const BiosigHeader& h);

}  // namespace myofem::io
