#pragma once
// A thin RAII layer over the Cyclone DDS C API: the only code in myofem that calls dds_*.
//
// Set-up errors (a participant, topic, reader or writer that cannot be created) throw
// DdsError naming what failed; calls on the running path (write, take) return a status that the
// caller counts, and never throw.

#include <dds/dds.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace myofem::msgs {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// QoS profiles, named after their use (docs/wire-contract.md's topic table).
enum class QosProfile {
  kEmg,    ///< reliable, keep-last 256, volatile: EMG frames
  kState,  ///< reliable, keep-last 64, volatile: one MuscleState per step
  /// reliable, keep-last 8192, volatile: a state reader that must keep every one (a recorder,
  /// a test): DDS's own thread fills the history, so a reading thread starved for up to 8 s at
  /// 1 kHz steps (a busy machine) loses none, where 64 lose every state after the first 64 ms
  kStateKeepEvery,
  kMesh,         ///< best-effort, keep-last 1, volatile: surface frames (the latest is what counts)
  kLatched,      ///< reliable, keep-last 1, transient-local: topology, status, stream info
  kLatchedMany,  ///< reliable, keep-last 32, transient-local: the muscle list (one per daemon)
  kCommand,      ///< reliable, keep-last 32, volatile: commands and replies
};

/// Owns one DDS entity (dds_delete on destruction); move-only.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity();
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return e_; }
  explicit operator bool() const { return e_ > 0; }

 private:
  dds_entity_t e_ = 0;
};

struct DomainSettings {
  uint32_t domain_id = 0;
  /// Cyclone DDS XML config file; empty: CYCLONEDDS_URI or Cyclone's defaults.
  std::string config_file;
};

class Participant {
 public:
  /// Creates (once per process and domain) the domain with `settings.config_file` and a
  /// participant on it. @throws DdsError (a missing config file or a bad domain id named).
  explicit Participant(const DomainSettings& settings);
  /// Deletes the participant and, with the process's last Participant, the domains they
  /// created: Cyclone's threads are stopped before the process exits (left running, they raced
  /// OpenSSL's exit-time cleanup with DDS Security on and crashed).
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t get() const { return p_.get(); }

 private:
  Entity p_;
};

/// Maps a generated C type to its descriptor; specialised in topics.hpp.
template <typename T>
struct TopicTraits;

namespace detail {
dds_entity_t create_topic(const Participant& p, const dds_topic_descriptor_t* desc,
                          const std::string& name);
dds_entity_t create_writer(const Participant& p, dds_entity_t topic, QosProfile profile,
                           const std::string& name);
dds_entity_t create_reader(const Participant& p, dds_entity_t topic, QosProfile profile,
                           const std::string& name);
uint32_t matched_readers(dds_entity_t writer);
uint32_t matched_writers(dds_entity_t reader);
}  // namespace detail

/// A typed writer on its own topic.
template <typename T>
class Writer {
 public:
  Writer() = default;
  Writer(const Participant& p, const std::string& topic, QosProfile profile)
      : topic_(detail::create_topic(p, TopicTraits<T>::descriptor(), topic)),
        w_(detail::create_writer(p, topic_.get(), profile, topic)),
        name_(topic) {}
  /// Publishes `sample` (its sequences may point at the caller's buffers). Returns false when
  /// DDS refused it (the caller counts); never throws.
  bool write(const T& sample) { return dds_write(w_.get(), &sample) >= 0; }
  /// The same with an explicit source timestamp (ns since the epoch).
  bool write(const T& sample, int64_t source_time_ns) {
    return dds_write_ts(w_.get(), &sample, source_time_ns) >= 0;
  }
  uint32_t matched_readers() const { return detail::matched_readers(w_.get()); }
  /// Blocks until every matched reliable reader acknowledged all writes, or `timeout_ns`.
  bool wait_for_acks(int64_t timeout_ns) { return dds_wait_for_acks(w_.get(), timeout_ns) >= 0; }
  const std::string& topic() const { return name_; }
  explicit operator bool() const { return static_cast<bool>(w_); }

 private:
  Entity topic_, w_;
  std::string name_;
};

/// A typed reader on its own topic; take() hands loaned samples to a callback.
template <typename T>
class Reader {
 public:
  Reader() = default;
  Reader(const Participant& p, const std::string& topic, QosProfile profile)
      : topic_(detail::create_topic(p, TopicTraits<T>::descriptor(), topic)),
        r_(detail::create_reader(p, topic_.get(), profile, topic)),
        name_(topic) {}

  /// Takes up to `max` (<= 64) samples and calls f(const T&, const dds_sample_info_t&) for
  /// each valid one, in order. Returns the number of valid samples, or a negative DDS return
  /// code (counted by the caller). The samples are DDS's loans, valid during the call only.
  template <typename F>
  int take(F&& f, int max = 64) {
    void* buf[64] = {nullptr};
    dds_sample_info_t info[64];
    if (max > 64) max = 64;
    const dds_return_t n =
        dds_take(r_.get(), buf, info, static_cast<size_t>(max), static_cast<uint32_t>(max));
    if (n < 0) return n;
    int valid = 0;
    for (int i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      ++valid;
      f(*static_cast<const T*>(buf[i]), info[i]);
    }
    if (n > 0) dds_return_loan(r_.get(), buf, n);
    return valid;
  }
  uint32_t matched_writers() const { return detail::matched_writers(r_.get()); }
  dds_entity_t get() const { return r_.get(); }
  const std::string& topic() const { return name_; }

 private:
  Entity topic_, r_;
  std::string name_;
};

/// Waits for data on attached readers, a timeout, or wake() from another thread.
class WaitSet {
 public:
  explicit WaitSet(const Participant& p);
  /// Wakes on data available on `reader`. @throws DdsError.
  void attach(dds_entity_t reader);
  /// Blocks up to `timeout_ns`; returns the number of triggered conditions (0: timeout or
  /// wake), negative on a DDS error.
  int wait(int64_t timeout_ns);
  /// Makes the current or next wait() return (thread-safe).
  void wake();

 private:
  Entity ws_, guard_;
  std::vector<Entity> conditions_;
};

/// Points a generated sequence at `n` elements of the caller's buffer (not freed by DDS).
template <typename Seq, typename V>
void borrow(Seq& seq, V* data, size_t n) {
  seq._buffer = data;
  seq._length = static_cast<uint32_t>(n);
  seq._maximum = static_cast<uint32_t>(n);
  seq._release = false;
}

/// A generated string field pointing at `s` (which must outlive the write).
inline char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

}  // namespace myofem::msgs
