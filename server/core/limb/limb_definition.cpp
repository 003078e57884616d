#include "limb/limb_definition.hpp"

#include <algorithm>
#include <stdexcept>

namespace myofem {

void validate_limb(const LimbDefinition& limb, int channels) {
  const std::string where = "limb '" + limb.name + "': ";
  for (size_t i = 0; i < limb.bodies.size(); ++i)
    if (limb.bodies[i].empty() || std::find(limb.bodies.begin(), limb.bodies.begin() + i,
                                            limb.bodies[i]) != limb.bodies.begin() + i)
      throw std::invalid_argument(where + "body '" + limb.bodies[i] +
                                  "': each body needs a name of its own");
  const auto known = [&](const std::string& b) {
    return std::find(limb.bodies.begin(), limb.bodies.end(), b) != limb.bodies.end();
  };
  try {
    validate_hinge(limb.hinge);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + e.what());
  }
  for (const std::string* b : {&limb.hinge.parent, &limb.hinge.child})
    if (!known(*b))
      throw std::invalid_argument(where + "hinge '" + limb.hinge.name + "': body '" + *b +
                                  "' is not one of the limb's bodies");
  if (limb.muscles.empty()) throw std::invalid_argument(where + "a limb needs a muscle");
  for (const LimbMuscle& m : limb.muscles) {
    const std::string at = where + "muscle '" + m.muscle.name + "': ";
    if (m.body_of_attachment.size() != m.muscle.attachments.size())
      throw std::invalid_argument(at + "each attachment needs a body (" +
                                  std::to_string(m.muscle.attachments.size()) + " attachments, " +
                                  std::to_string(m.body_of_attachment.size()) + " bodies)");
    for (size_t a = 0; a < m.body_of_attachment.size(); ++a)
      if (!known(m.body_of_attachment[a]))
        throw std::invalid_argument(at + "attachment '" + m.muscle.attachments[a].name +
                                    "': body '" + m.body_of_attachment[a] +
                                    "' is not one of the limb's bodies");
    if (m.body_of_attachment.size() < 2 || m.body_of_attachment[1] != limb.hinge.child ||
        m.body_of_attachment[0] == limb.hinge.child)
      throw std::invalid_argument(at + "its insertion must be on the hinge's child '" +
                                  limb.hinge.child +
                                  "' and its origin not: it must cross the joint");
    if (m.emg_channel < 0 || m.emg_channel >= channels)
      throw std::invalid_argument(at + "EMG channel " + std::to_string(m.emg_channel) +
                                  ": the stream has channels 0 to " + std::to_string(channels - 1));
    if (m.config.step != limb.muscles.front().config.step)
      throw std::invalid_argument(at + "step " + std::to_string(m.config.step) + " s, muscle '" +
                                  limb.muscles.front().muscle.name + "' " +
                                  std::to_string(limb.muscles.front().config.step) +
                                  " s: a limb's muscles step on one clock");
  }
}

MuscleDefinition muscle_in_limb(const LimbDefinition& limb, size_t k) {
  const LimbMuscle& m = limb.muscles.at(k);
  MuscleDefinition d = m.muscle;
  for (size_t a = 0; a < d.attachments.size(); ++a) {
    Attachment& at = d.attachments[a];
    if (m.body_of_attachment[a] == limb.hinge.child) {
      at.kind = AttachmentKind::kRotation;
      at.joint_axis = limb.hinge.axis;
      at.joint_center = limb.hinge.centre;
    } else {
      at.kind = AttachmentKind::kFixed;
    }
  }
  return d;
}

}  // namespace myofem
