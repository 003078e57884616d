#pragma once
// The validation tests' muscle settings: config/paper.yaml's, without gravity (the paper's
// experiments are about the muscle's own forces), at a given step.

#include <string>

#include "setup/simulation_config.hpp"

namespace myofem::test {

inline SimulatorConfig paper_config_without_gravity(double step_s) {
  SimulatorConfig c =
      io::load_run_config(std::string(MYOFEM_SOURCE_DIR) + "/config/paper.yaml").sim;
  c.fem.gravity.setZero();
  c.step = step_s;
  return c;
}

}  // namespace myofem::test
