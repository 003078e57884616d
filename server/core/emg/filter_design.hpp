#pragma once
// Digital filter design from order, cutoff and sample rate: Butterworth low- and high-pass by
// the bilinear transform with pre-warping (so the -3 dB point lands exactly on the cutoff), and
// a second-order notch (Bristow-Johnson's audio-EQ form).

#include <string>

#include "emg/sos_filter.hpp"

namespace myofem {

enum class FilterBand { kLowPass, kHighPass };

/// Butterworth filter of `order` (1..8) with -3 dB at `cutoff_hz`, as (order+1)/2 sections:
/// biquads with 1/Q = 2 sin((2k+1) pi / (2 order)) and, for odd orders, one first-order section.
/// @throws std::invalid_argument naming `what` unless 0 < cutoff < fs/2, fs > 0, 1 <= order <= 8.
SosFilter butterworth(FilterBand band, int order, double cutoff_hz, double sample_rate_hz,
                      const std::string& what = "filter");

/// Notch at `center_hz` with quality `q` (-3 dB bandwidth center/q), unity gain elsewhere.
/// @throws std::invalid_argument naming `what` unless 0 < center < fs/2 and q > 0.
SosFilter notch(double center_hz, double q, double sample_rate_hz,
                const std::string& what = "notch");

}  // namespace myofem
