#include "limb/limb_driver.hpp"

#include <algorithm>
#include <stdexcept>

namespace myofem {

LimbDriver::LimbDriver(const LimbDefinition& limb, double sample_rate_hz, int channels)
    : limb_(limb), channels_(channels) {
  validate_limb(limb_, channels);
  for (size_t k = 0; k < limb_.muscles.size(); ++k) {
    muscles_.push_back(std::make_unique<MuscleDriver>(
        muscle_in_limb(limb_, k), limb_.muscles[k].config, limb_.muscles[k].emg, sample_rate_hz));
    std::vector<size_t> child;
    for (size_t a = 0; a < limb_.muscles[k].body_of_attachment.size(); ++a)
      if (limb_.muscles[k].body_of_attachment[a] == limb_.hinge.child) child.push_back(a);
    on_child_.push_back(std::move(child));
  }
  loads_.resize(muscles_.size());
  torques_.resize(muscles_.size());
  stepped_ok_.resize(muscles_.size());
}

void LimbDriver::begin_timeline(int64_t anchor_ns) {
  for (auto& m : muscles_) m->begin_timeline(anchor_ns);
}

void LimbDriver::feed(std::span<const float> sample) {
  for (size_t k = 0; k < muscles_.size(); ++k)
    muscles_[k]->feed(sample[static_cast<size_t>(limb_.muscles[k].emg_channel)]);
}

void LimbDriver::set_free(const BodyInertia& child, const Eigen::Vector3d& gravity) {
  joint_.emplace(limb_.hinge, child, gravity);
  joint_->set_state({angle_now_, 0.0});
}

void LimbDriver::step_muscle(size_t k, bool on_stream) {
  MuscleDriver& driver = *muscles_[k];
  if (!on_stream) driver.simulator().set_motion(angle_now_);
  const MuscleOutputs& o = on_stream ? driver.step_at(angle_now_) : driver.step_without_stream();
  stepped_ok_[k] = o.report.ok ? 1 : 0;
  const MuscleSimulator& sim = driver.simulator();
  const MuscleDefinition& d = sim.muscle();
  AttachmentLoad& load = loads_[k];
  load = AttachmentLoad{};
  for (size_t a : on_child_[k]) {
    const std::vector<int>& nodes = d.attachments[a].nodes;
    // A tied attachment (the insertion) loads the bone through its tendon's strands.
    const AttachmentLoad part =
        d.attachments[a].tied()
            ? tendon_load(*sim.tendon(), sim.state().x, limb_.hinge)
            : attachment_load(sim.state().x,
                              sim.reactions().middleCols(d.fixed_column(a),
                                                         static_cast<Eigen::Index>(nodes.size())),
                              nodes, limb_.hinge);
    load.force += part.force;
    load.torque += part.torque;
  }
  const double magnitude = load.force.norm();
  load.moment_arm = magnitude > 0 ? load.torque / magnitude : 0.0;
  torques_[k] = load.torque;
}

const JointOutputs& LimbDriver::step() { return step_all(/*on_stream=*/true); }

const JointOutputs& LimbDriver::step_without_stream() { return step_all(/*on_stream=*/false); }

double LimbDriver::driven_angle() {
  const double a = angle_.change_at(due_end_ns());
  const Hinge& h = limb_.hinge;
  at_limit_ = a <= h.min_angle || a >= h.max_angle;
  return std::clamp(a, h.min_angle, h.max_angle);
}

void LimbDriver::skip_step() {
  if (!joint_) angle_now_ = driven_angle();
  for (auto& m : muscles_) {
    m->skip_step();  // its own (empty) track's motion: the limb's angle replaces it
    m->simulator().set_motion(angle_now_);
  }
  out_.angle = angle_now_;
}

void LimbDriver::skip_without_stream(long steps) {
  for (auto& m : muscles_) m->skip_without_stream(steps);
}

void LimbDriver::reset() {
  for (auto& m : muscles_) m->reset();
  angle_now_ = 0;
  at_limit_ = false;
  if (joint_) joint_->set_state({0.0, 0.0});
  out_ = JointOutputs{};
  for (AttachmentLoad& l : loads_) l = AttachmentLoad{};
  for (double& t : torques_) t = 0;
}

const JointOutputs& LimbDriver::step_all(bool on_stream) {
  const double h = limb_.muscles.front().config.step;
  const double angle_before = angle_now_;
  // Free: the joint first, under the muscles' torque of the last step (staggered); else the
  // angle track's for the step's end, as a driven muscle's own track would give it (outside
  // the stream's timeline there is no step end on its clock: the angle holds).
  if (joint_) {
    joint_->step(h, out_.net_torque + external_torque_);
    angle_now_ = joint_->state().angle;
    at_limit_ = joint_->at_limit();
  } else if (on_stream) {
    angle_now_ = driven_angle();
  }
  tasks_->run(static_cast<int>(muscles_.size()),
              [this, on_stream](int k) { step_muscle(static_cast<size_t>(k), on_stream); });
  // Reduced in muscle order, whatever the threads.
  out_.ok = true;
  out_.net_torque = 0;
  for (size_t k = 0; k < muscles_.size(); ++k) {
    out_.ok = out_.ok && stepped_ok_[k] != 0;
    out_.net_torque += torques_[k];
  }
  out_.time = muscles_.front()->simulator().outputs().time;
  out_.angle = angle_now_;
  out_.at_limit = at_limit_;
  out_.angular_velocity = joint_ ? joint_->state().velocity : (out_.angle - angle_before) / h;
  out_.co_contraction = co_contraction_index(torques_);
  return out_;
}

LimbState LimbDriver::save() const {
  LimbState state;
  for (const auto& m : muscles_) state.muscles.push_back(m->save());
  state.angle = angle_;
  state.free = joint_.has_value();
  if (joint_) state.joint = joint_->state();
  state.external_torque = external_torque_;
  state.outputs = out_;
  return state;
}

void LimbDriver::restore(const LimbState& state) {
  if (state.muscles.size() != muscles_.size())
    throw std::invalid_argument("LimbDriver::restore: a state of " +
                                std::to_string(state.muscles.size()) + " muscles, the limb has " +
                                std::to_string(muscles_.size()));
  if (state.free != joint_.has_value())
    throw std::invalid_argument(std::string("LimbDriver::restore: a state of a ") +
                                (state.free ? "free" : "held or driven") +
                                " joint, the limb's is " + (joint_ ? "free" : "not") +
                                " (set_free first)");
  for (size_t k = 0; k < muscles_.size(); ++k) muscles_[k]->restore(state.muscles[k]);
  angle_ = state.angle;
  if (joint_) joint_->set_state(state.joint);
  external_torque_ = state.external_torque;
  out_ = state.outputs;
  angle_now_ = out_.angle;
  at_limit_ = out_.at_limit;
}

}  // namespace myofem
