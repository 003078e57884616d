#include "fem/solve/linear_solver.hpp"

#include <stdexcept>

#include "fem/solve/cholmod_solver.hpp"
#include "fem/solve/pcg_solver.hpp"

namespace myofem {

std::unique_ptr<LinearSolver> make_linear_solver(SolverKind kind, const PcgOptions& options) {
  if (!(options.tolerance > 0)) throw std::invalid_argument("solver.tolerance must be > 0");
  if (options.max_iterations < 1) throw std::invalid_argument("solver.max_iterations must be >= 1");
  if (options.refresh_iterations < 1)
    throw std::invalid_argument("solver.refresh_iterations must be >= 1");
  const double growth = options.two_level.refresh_growth;
  if (!(options.two_level.strength >= 0) || options.two_level.hops < 1 ||
      !(growth == 0 || growth >= 1))
    throw std::invalid_argument(
        "pcg-two-level: strength must be >= 0, hops >= 1 and refresh_growth 0 or >= 1");
  switch (kind) {
    case SolverKind::kCholmod:
      return std::make_unique<CholmodSolver>();
    case SolverKind::kPcgJacobi:
      return std::make_unique<PcgSolver>(Preconditioner::kBlockJacobi, options);
    case SolverKind::kPcgFactor:
      return std::make_unique<PcgSolver>(Preconditioner::kFactor, options);
    case SolverKind::kPcgTwoLevel:
      return std::make_unique<PcgSolver>(Preconditioner::kTwoLevel, options);
  }
  throw std::invalid_argument("unknown solver kind");
}

std::string to_string(SolverKind kind) {
  switch (kind) {
    case SolverKind::kCholmod:
      return "cholmod";
    case SolverKind::kPcgJacobi:
      return "pcg-jacobi";
    case SolverKind::kPcgFactor:
      return "pcg-factor";
    case SolverKind::kPcgTwoLevel:
      return "pcg-two-level";
  }
  return "?";
}

SolverKind solver_kind_from_string(const std::string& name) {
  for (SolverKind k : {SolverKind::kCholmod, SolverKind::kPcgJacobi, SolverKind::kPcgFactor,
                       SolverKind::kPcgTwoLevel}) {
    if (to_string(k) == name) return k;
  }
  throw std::invalid_argument("unknown solver '" + name +
                              "': accepted are cholmod, pcg-jacobi, pcg-factor, pcg-two-level");
}

}  // namespace myofem
