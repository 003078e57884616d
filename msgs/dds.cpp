#include "msgs/dds.hpp"

#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

namespace myofem::msgs {
namespace {

std::string message(const std::string& what, dds_return_t rc) {
  return what + ": " + dds_strretcode(rc);
}

dds_entity_t check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

Qos make_qos(QosProfile profile) {
  Qos q(dds_create_qos());
  // The default 100 ms blocking time is never reached with keep-last histories; it bounds a
  // writer's wait should resource limits ever be hit.
  const dds_duration_t block = DDS_MSECS(100);
  switch (profile) {
    case QosProfile::kEmg:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, block);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 256);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::kState:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, block);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 64);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::kStateKeepEvery:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, block);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 8192);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::kMesh:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      break;
    case QosProfile::kLatched:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, block);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case QosProfile::kLatchedMany:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, block);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 32);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
    case QosProfile::kCommand:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, block);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 32);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      break;
  }
  return q;
}

}  // namespace

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error(message(what, rc)), code_(rc) {}

Entity::~Entity() {
  if (e_ > 0) dds_delete(e_);
}

Entity& Entity::operator=(Entity&& o) noexcept {
  if (this != &o) {
    if (e_ > 0) dds_delete(e_);
    e_ = std::exchange(o.e_, 0);
  }
  return *this;
}

namespace {

// The domains Participants created, deleted with the process's last Participant (tests run
// several in one process, sharing a domain).
struct CreatedDomains {
  std::mutex mutex;
  int live_participants = 0;
  std::vector<dds_entity_t> domains;
};
CreatedDomains& created_domains() {
  static CreatedDomains d;
  return d;
}

}  // namespace

Participant::~Participant() {
  p_ = Entity();
  CreatedDomains& c = created_domains();
  std::lock_guard lock(c.mutex);
  if (--c.live_participants > 0) return;
  for (const dds_entity_t d : c.domains) dds_delete(d);
  c.domains.clear();
}

Participant::Participant(const DomainSettings& s) {
  if (s.domain_id > 230)
    throw DdsError("dds.domain_id = " + std::to_string(s.domain_id) + ": accepted 0..230",
                   DDS_RETCODE_BAD_PARAMETER);
  if (!s.config_file.empty()) {
    if (!std::filesystem::exists(s.config_file))
      throw DdsError("dds.config " + s.config_file + ": no such file", DDS_RETCODE_BAD_PARAMETER);
    const std::string uri = "file://" + std::filesystem::absolute(s.config_file).string();
    // The domain is created once per process; a second participant (tests run peers in one
    // process) finds it there and gets PRECONDITION_NOT_MET, which is fine.
    CreatedDomains& c = created_domains();
    std::lock_guard lock(c.mutex);
    const dds_entity_t d = dds_create_domain(s.domain_id, uri.c_str());
    if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET)
      throw DdsError("DDS domain " + std::to_string(s.domain_id) + " with " + s.config_file, d);
    if (d > 0) c.domains.push_back(d);
  }
  p_ = Entity(check(dds_create_participant(s.domain_id, nullptr, nullptr),
                    "DDS participant on domain " + std::to_string(s.domain_id)));
  CreatedDomains& c = created_domains();
  std::lock_guard lock(c.mutex);
  ++c.live_participants;
}

namespace detail {

dds_entity_t create_topic(const Participant& p, const dds_topic_descriptor_t* desc,
                          const std::string& name) {
  return check(dds_create_topic(p.get(), desc, name.c_str(), nullptr, nullptr),
               "DDS topic " + name);
}

dds_entity_t create_writer(const Participant& p, dds_entity_t topic, QosProfile profile,
                           const std::string& name) {
  const Qos q = make_qos(profile);
  return check(dds_create_writer(p.get(), topic, q.get(), nullptr), "DDS writer on " + name);
}

dds_entity_t create_reader(const Participant& p, dds_entity_t topic, QosProfile profile,
                           const std::string& name) {
  const Qos q = make_qos(profile);
  return check(dds_create_reader(p.get(), topic, q.get(), nullptr), "DDS reader on " + name);
}

uint32_t matched_readers(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  return dds_get_publication_matched_status(writer, &st) < 0 ? 0 : st.current_count;
}

uint32_t matched_writers(dds_entity_t reader) {
  dds_subscription_matched_status_t st{};
  return dds_get_subscription_matched_status(reader, &st) < 0 ? 0 : st.current_count;
}

}  // namespace detail

WaitSet::WaitSet(const Participant& p)
    : ws_(check(dds_create_waitset(p.get()), "DDS waitset")),
      guard_(check(dds_create_guardcondition(p.get()), "DDS guard condition")) {
  check(dds_waitset_attach(ws_.get(), guard_.get(), 0), "attach guard condition");
}

void WaitSet::attach(dds_entity_t reader) {
  Entity rc(check(dds_create_readcondition(reader, DDS_ANY_STATE), "DDS read condition"));
  check(dds_waitset_attach(ws_.get(), rc.get(), reader), "attach read condition");
  conditions_.push_back(std::move(rc));
}

int WaitSet::wait(int64_t timeout_ns) {
  dds_attach_t triggered[8];
  const dds_return_t n = dds_waitset_wait(ws_.get(), triggered, 8, timeout_ns);
  bool woken = false;
  if (dds_read_guardcondition(guard_.get(), &woken) >= 0 && woken)
    dds_set_guardcondition(guard_.get(), false);
  return n;
}

void WaitSet::wake() { dds_set_guardcondition(guard_.get(), true); }

}  // namespace myofem::msgs
