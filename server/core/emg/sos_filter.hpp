#pragma once
// A cascade of second-order sections (biquads), run sample by sample: the causal filters of the
// EMG chain. Direct form II transposed; state lives in the object (a copyable value).

#include <array>
#include <complex>
#include <vector>

namespace myofem {

/// y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x. A first-order section has
/// b2 = a2 = 0.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0;  ///< numerator (unitless)
  double a1 = 0, a2 = 0;          ///< denominator, a0 normalised to 1
};

class SosFilter {
 public:
  SosFilter() = default;
  explicit SosFilter(std::vector<Biquad> sections);

  /// Filters one sample. Does not allocate.
  double step(double x) {
    for (size_t k = 0; k < sections_.size(); ++k) {
      const Biquad& s = sections_[k];
      auto& z = state_[k];
      const double y = s.b0 * x + z[0];
      z[0] = s.b1 * x - s.a1 * y + z[1];
      z[1] = s.b2 * x - s.a2 * y;
      x = y;
    }
    return x;
  }
  /// Clears the filter memory (zero input history).
  void reset();

  const std::vector<Biquad>& sections() const { return sections_; }
  /// Complex frequency response at `f` (Hz) for sample rate `fs` (Hz).
  std::complex<double> response(double f, double fs) const;
  /// Poles of all sections (z plane).
  std::vector<std::complex<double>> poles() const;

 private:
  std::vector<Biquad> sections_;
  std::vector<std::array<double, 2>> state_;
};

}  // namespace myofem
