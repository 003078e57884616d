#include "sim/muscle_simulator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace myofem {

namespace {

std::variant<FirstOrderActivation, NeuralActivation> make_activation(const SimulatorConfig& c) {
  if (!(c.step > 0 && c.step <= 0.05))
    throw std::invalid_argument("sim.step = " + std::to_string(c.step) + ": accepted (0, 0.05] s");
  if (c.activation == ActivationModel::kNeural) return NeuralActivation(c.neural, 1.0 / c.step);
  return FirstOrderActivation(c.first_order, 1.0 / c.step);
}

PcgOptions solver_options(const SimulatorConfig& c) {
  PcgOptions o = c.pcg;
  if (!(c.refresh_lag_s >= 0))
    throw std::invalid_argument("refresh_lag_s = " + std::to_string(c.refresh_lag_s) +
                                ": must be >= 0 s");
  o.refresh_lag_solves =
      c.refresh_lag_s > 0
          ? std::max(1, static_cast<int>(std::ceil(c.refresh_lag_s / c.step - 1e-9)))
          : 0;
  return o;
}

// The model, with the fibers' couplings in its pattern; every attachment fixed.
std::unique_ptr<FemModel> build(const MuscleDefinition& d, const SimulatorConfig& c,
                                std::unique_ptr<EmbeddedFibers>* fibers) {
  validate_muscle_definition(d);
  *fibers = std::make_unique<EmbeddedFibers>(d.mesh, d.fibers.lines, c.hill, c.optimal_length_ratio,
                                             d.fibers.force_share);
  (*fibers)->set_axis(d.line_of_action);
  auto model = std::make_unique<FemModel>(d.mesh, d.tet_materials(), d.fixed_nodes(), c.fem,
                                          std::vector<SlidingNode>{}, (*fibers)->couplings());
  (*fibers)->bind(*model);
  return model;
}

}  // namespace

MuscleSimulator::MuscleSimulator(const MuscleDefinition& muscle, const SimulatorConfig& config)
    : config_(config),
      muscle_(muscle),
      fibers_(),
      model_(build(muscle_, config, &fibers_)),
      stepper_(std::make_unique<ImplicitEulerStepper>(
          *model_, make_linear_solver(config.solver, solver_options(config)), config.stepper)),
      activation_(make_activation(config)),
      state_(FemState::at_rest(*model_)),
      no_external_(Eigen::Matrix3Xd::Zero(3, model_->node_count())),
      rest_volume_(mesh_volume(model_->mesh(), model_->mesh().rest)) {
  const Attachment& insertion = muscle_.insertion();
  if (insertion.tied()) {
    tendon_ = std::make_unique<FreeTendon>(*model_, insertion.nodes, insertion.tendon.anchor,
                                           insertion.tendon.stiffness);
    fibers_and_tendon_ = std::make_unique<ForceFieldPair>(*fibers_, *tendon_);
  }
  rest_mtu_length_ = mtu_separation(model_->mesh().rest, tendon_end());
  // One step at rest with zero excitation factorises the preconditioner (and sizes every
  // workspace); pinned, it is where every run, and every run after reset(), starts from: no
  // 20 ms factorisation on the first step of a live stream, and the same start offline.
  step(0.0);
  stepper_->solver().pin_preconditioner();
  reset();
}

double MuscleSimulator::activate(double u) {
  return std::visit([u](auto& a) { return a.step(u); }, activation_);
}

const MuscleOutputs& MuscleSimulator::step(double excitation) {
  const double u = excitation < 0 ? 0 : (excitation > 1 ? 1 : excitation);
  double a = activate(u);
  if (override_ >= 0) a = override_ > 1 ? 1 : override_;
  fibers_->set_activation(a);
  drive_attachments();
  if (config_.fiber_jacobian) {
    ForceField* field = tendon_ ? static_cast<ForceField*>(fibers_and_tendon_.get())
                                : static_cast<ForceField*>(fibers_.get());
    out_.report = stepper_->step(config_.step, no_external_, &state_, field);
  } else {
    // Explicit fibers: their force at the start of the step, as an external load (a tendon
    // stays implicit: it is far stiffer than the belly).
    no_external_.setZero();
    fibers_->contribute(state_.x, state_.v, {.force = 1.0}, &no_external_, nullptr);
    out_.report = stepper_->step(config_.step, no_external_, &state_, tendon_.get());
    // Statistics at the end of the step (force_scale 0 adds nothing), then clear the load.
    fibers_->contribute(state_.x, state_.v, ForceScales{}, &no_external_, nullptr);
    no_external_.setZero();
  }
  time_ += config_.step;
  out_.time = time_;
  out_.excitation = u;
  out_.activation = a;
  if (!out_.report.ok) {
    // Diverged: back to rest, reported; the caller counts it.
    ++failures_;
    state_.set_rest(*model_);
    place_attachments();
  }
  out_.force_vector = tendon_ ? tendon_->force_on_muscle(state_.x)
                              : stepper_->reaction_sum(muscle_.insertion().nodes);
  out_.force = out_.force_vector.dot(muscle_.line_of_action);
  out_.contractile_force = fibers_->contractile_force();
  out_.axial_fiber_force = fibers_->axial_force();
  out_.fibers = fibers_->stats();
  out_.volume_ratio = mesh_volume(model_->mesh(), state_.x) / rest_volume_;
  out_.mtu_length = mtu_separation(state_.x, tendon_end());
  out_.mtu_velocity = mtu_separation(state_.v, anchor_velocity_);
  return out_;
}

double MuscleSimulator::axial_centroid(const std::vector<int>& nodes,
                                       const Eigen::Matrix3Xd& x) const {
  double sum = 0;
  for (int n : nodes) sum += x.col(n).dot(muscle_.line_of_action);
  return sum / static_cast<double>(nodes.size());
}

double MuscleSimulator::mtu_separation(const Eigen::Matrix3Xd& x,
                                       const Eigen::Vector3d& tendon_end) const {
  const double insertion = tendon_ ? tendon_end.dot(muscle_.line_of_action)
                                   : axial_centroid(muscle_.insertion().nodes, x);
  return insertion - axial_centroid(muscle_.origin().nodes, x);
}

Eigen::Vector3d MuscleSimulator::tendon_end() const {
  return tendon_ ? tendon_->anchor() : Eigen::Vector3d::Zero();
}

Eigen::Matrix3d MuscleSimulator::turn_of(const Attachment& a, double change) {
  if (a.kind != AttachmentKind::kRotation) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(change, a.joint_axis).toRotationMatrix();
}

Eigen::Vector3d MuscleSimulator::driven_position(const Attachment& a, const Eigen::Matrix3d& turn,
                                                 const Eigen::Vector3d& rest, double change) const {
  if (a.kind == AttachmentKind::kFixed) return rest;
  if (a.kind == AttachmentKind::kTranslation) return rest + change * muscle_.line_of_action;
  return a.joint_center + turn * (rest - a.joint_center);
}

void MuscleSimulator::place_tendon_anchor() {
  const Attachment& a = muscle_.insertion();
  tendon_->set_anchor(driven_position(a, turn_of(a, motion_), a.tendon.anchor, motion_));
}

void MuscleSimulator::drive_attachments() {
  const double h = config_.step;
  for (const Attachment& a : muscle_.attachments) {
    if (a.kind == AttachmentKind::kFixed) continue;
    if (a.tied()) continue;  // its anchor, below
    const Eigen::Matrix3d turn = turn_of(a, motion_);
    for (int n : a.nodes)
      state_.v.col(n) =
          (driven_position(a, turn, model_->mesh().rest.col(n), motion_) - state_.x.col(n)) / h;
  }
  if (tendon_) {
    const Eigen::Vector3d before = tendon_->anchor();
    place_tendon_anchor();
    anchor_velocity_ = (tendon_->anchor() - before) / h;
  }
}

void MuscleSimulator::place_attachments() {
  // A driven insertion away from rest: the whole unit stretched (or shortened) along the line
  // of action, each node by its axial place between the origin and the insertion, so the
  // muscle restarts smooth rather than with its insertion's elements crushed or torn (the state
  // after a failure at a long or short length). Free nodes only: the driven ones are placed
  // below, the fixed ones stay.
  bool slides = false;
  for (const Attachment& a : muscle_.attachments)
    slides |= a.kind == AttachmentKind::kTranslation && !a.tied();
  if (slides && motion_ != 0) {
    const Eigen::Vector3d& axis = muscle_.line_of_action;
    const double origin = axial_centroid(muscle_.origin().nodes, model_->mesh().rest);
    for (int n = 0; n < model_->node_count(); ++n) {
      if (model_->fixed_slot(n) >= 0) continue;  // held, or driven: placed below
      const double place = (model_->mesh().rest.col(n).dot(axis) - origin) / rest_mtu_length_;
      state_.x.col(n) += std::clamp(place, 0.0, 1.0) * motion_ * axis;
    }
  }
  for (const Attachment& a : muscle_.attachments) {
    if (a.kind == AttachmentKind::kFixed || a.tied()) continue;
    const Eigen::Matrix3d turn = turn_of(a, motion_);
    for (int n : a.nodes) {
      state_.x.col(n) = driven_position(a, turn, model_->mesh().rest.col(n), motion_);
      state_.v.col(n).setZero();
    }
  }
  if (tendon_) {
    place_tendon_anchor();  // the tied nodes are free: the belly restarts at rest, slack
    anchor_velocity_.setZero();
  }
}

SimulatorState MuscleSimulator::save() const {
  return {.fem = state_,
          .stepper = stepper_->memory(),
          .activation = activation_,
          .time = time_,
          .activation_override = override_,
          .motion = motion_,
          .failures = failures_,
          .outputs = out_};
}

void MuscleSimulator::restore(const SimulatorState& s) {
  if (s.fem.x.cols() != model_->node_count() || s.fem.v.cols() != model_->node_count())
    throw std::invalid_argument("MuscleSimulator::restore: a state of " +
                                std::to_string(s.fem.x.cols()) + " nodes, the muscle has " +
                                std::to_string(model_->node_count()));
  if (s.activation.index() != activation_.index())
    throw std::invalid_argument("MuscleSimulator::restore: a state of another activation model");
  stepper_->restore(s.stepper);
  state_ = s.fem;
  activation_ = s.activation;
  time_ = s.time;
  override_ = s.activation_override;
  motion_ = s.motion;
  failures_ = s.failures;
  out_ = s.outputs;
  if (tendon_) place_tendon_anchor();  // where the saved simulator's was: at motion_'s pose
}

void MuscleSimulator::reset() {
  state_.set_rest(*model_);
  std::visit([](auto& a) { a.reset(); }, activation_);
  stepper_->reset();
  time_ = 0;
  motion_ = 0;
  if (tendon_) tendon_->set_anchor(tendon_->rest_anchor());
  anchor_velocity_.setZero();
  out_ = {};
  out_.mtu_length = rest_mtu_length_;
}

}  // namespace myofem
