#include "myofemd/step_target.hpp"

#include <span>

namespace myofem::daemon {
namespace {

class MuscleTarget final : public StepTarget {
 public:
  explicit MuscleTarget(MuscleDriver& d) : d_(d) {}
  size_t sample_width() const override { return 1; }
  void begin_timeline(int64_t anchor_ns) override { d_.begin_timeline(anchor_ns); }
  void feed(const float* sample) override { d_.feed(*sample); }
  bool step_due() const override { return d_.step_due(); }
  int64_t due_end_ns() const override { return d_.due_end_ns(); }
  MotionTrack* motion() override { return d_.driven() ? &d_.motion() : nullptr; }
  void step() override { d_.step(); }
  void skip_step() override { d_.skip_step(); }
  void step_without_stream() override { d_.step_without_stream(); }
  void skip_without_stream(long steps) override { d_.skip_without_stream(steps); }
  void reset() override { d_.reset(); }
  void set_mvc(size_t, double mvc) override { d_.set_mvc(mvc); }
  void set_activation_override(double a) override { d_.set_activation_override(a); }
  size_t muscle_count() const override { return 1; }
  MuscleDriver& muscle(size_t) override { return d_; }
  const LimbDriver* limb() const override { return nullptr; }

 private:
  MuscleDriver& d_;
};

class LimbTarget final : public StepTarget {
 public:
  LimbTarget(LimbDriver& d, size_t width, bool driven) : d_(d), width_(width), driven_(driven) {}
  size_t sample_width() const override { return width_; }
  void begin_timeline(int64_t anchor_ns) override { d_.begin_timeline(anchor_ns); }
  void feed(const float* sample) override { d_.feed(std::span<const float>(sample, width_)); }
  bool step_due() const override { return d_.step_due(); }
  int64_t due_end_ns() const override { return d_.due_end_ns(); }
  MotionTrack* motion() override { return driven_ ? &d_.angle() : nullptr; }
  void step() override { d_.step(); }
  void skip_step() override { d_.skip_step(); }
  void step_without_stream() override { d_.step_without_stream(); }
  void skip_without_stream(long steps) override { d_.skip_without_stream(steps); }
  void reset() override { d_.reset(); }
  void set_mvc(size_t k, double mvc) override { d_.set_mvc(k, mvc); }
  void set_activation_override(double a) override { d_.set_activation_override(a); }
  size_t muscle_count() const override { return d_.muscle_count(); }
  MuscleDriver& muscle(size_t k) override { return d_.muscle(k); }
  const LimbDriver* limb() const override { return &d_; }

 private:
  LimbDriver& d_;
  size_t width_;
  bool driven_;
};

}  // namespace

std::unique_ptr<StepTarget> muscle_target(MuscleDriver& driver) {
  return std::make_unique<MuscleTarget>(driver);
}

std::unique_ptr<StepTarget> limb_target(LimbDriver& driver, size_t stream_channels, bool driven) {
  return std::make_unique<LimbTarget>(driver, stream_channels, driven);
}

}  // namespace myofem::daemon
