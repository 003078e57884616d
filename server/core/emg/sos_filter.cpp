#include "emg/sos_filter.hpp"

#include <cmath>
#include <numbers>

namespace myofem {

SosFilter::SosFilter(std::vector<Biquad> sections)
    : sections_(std::move(sections)), state_(sections_.size(), {0.0, 0.0}) {}

void SosFilter::reset() {
  for (auto& z : state_) z = {0.0, 0.0};
}

std::complex<double> SosFilter::response(double f, double fs) const {
  const std::complex<double> zi = std::polar(1.0, -2.0 * std::numbers::pi * f / fs);  // z^-1
  std::complex<double> h = 1.0;
  for (const Biquad& s : sections_)
    h *= (s.b0 + s.b1 * zi + s.b2 * zi * zi) / (1.0 + s.a1 * zi + s.a2 * zi * zi);
  return h;
}

std::vector<std::complex<double>> SosFilter::poles() const {
  std::vector<std::complex<double>> p;
  for (const Biquad& s : sections_) {
    if (s.a2 == 0.0) {
      p.emplace_back(-s.a1, 0.0);  // first order: z + a1 = 0
      continue;
    }
    // z^2 + a1 z + a2 = 0
    const std::complex<double> d = std::sqrt(std::complex<double>(s.a1 * s.a1 - 4 * s.a2, 0));
    p.push_back((-s.a1 + d) / 2.0);
    p.push_back((-s.a1 - d) / 2.0);
  }
  return p;
}

}  // namespace myofem
