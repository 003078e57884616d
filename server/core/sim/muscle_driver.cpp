#include "sim/muscle_driver.hpp"

#include <stdexcept>
#include <string>

namespace myofem {
MuscleDriver::MuscleDriver(const MuscleDefinition& muscle, const SimulatorConfig& config,
                           const EmgFilterParams& emg, double sample_rate_hz)
    : sim_(muscle, config),
      chain_(emg, sample_rate_hz),
      schedule_(config.step, sample_rate_hz),
      driven_(muscle.moves()) {}

void MuscleDriver::begin_timeline(int64_t anchor_ns) {
  chain_.reset();
  excitation_ = 0;
  schedule_.begin(anchor_ns);
}

size_t MuscleDriver::feed_until_due(std::span<const double> samples, size_t next) {
  while (next < samples.size() && !step_due()) feed(static_cast<float>(samples[next++]));
  return next;
}

const MuscleOutputs& MuscleDriver::step() {
  if (driven_) sim_.set_motion(motion_.change_at(schedule_.due_end_ns()));
  schedule_.step_taken();
  return sim_.step(excitation_);
}

const MuscleOutputs& MuscleDriver::step_at(double motion) {
  sim_.set_motion(motion);
  schedule_.step_taken();
  return sim_.step(excitation_);
}

void MuscleDriver::skip_step() {
  if (driven_) sim_.set_motion(motion_.change_at(schedule_.due_end_ns()));
  schedule_.step_taken();
  sim_.skip(1);
}

void MuscleDriver::reset() {
  sim_.reset();
  chain_.reset();
  excitation_ = 0;
}

DriverState MuscleDriver::save() const {
  return {.simulator = sim_.save(),
          .chain = chain_,
          .excitation = excitation_,
          .schedule = schedule_,
          .motion = motion_};
}

void MuscleDriver::restore(const DriverState& s) {
  if (s.schedule.sample_rate_hz() != schedule_.sample_rate_hz() ||
      s.schedule.step_s() != schedule_.step_s())
    throw std::invalid_argument("MuscleDriver::restore: a state of a stream at " +
                                std::to_string(s.schedule.sample_rate_hz()) + " Hz stepped every " +
                                std::to_string(s.schedule.step_s()) + " s, this driver's is at " +
                                std::to_string(schedule_.sample_rate_hz()) + " Hz every " +
                                std::to_string(schedule_.step_s()) + " s");
  sim_.restore(s.simulator);
  chain_ = s.chain;
  excitation_ = s.excitation;
  schedule_ = s.schedule;
  motion_ = s.motion;
}

}  // namespace myofem
