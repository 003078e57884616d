#pragma once
// The dashboard bridge's DDS side: follows rt/myofem/muscles, subscribes to each muscle's
// state, surface mesh, topology and status, and to the joint of each limb they belong to, and
// keeps the Hub up to date. Runs on its own
// thread, so a slow browser never delays a DDS take (and DDS history never fills).

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "clients/dashboard/hub.hpp"
#include "msgs/topics.hpp"

namespace myofem::dashboard {

class DdsFeed {
 public:
  /// `notify` is called (from the feed's thread) after new data reached the hub, at most once
  /// per `coalesce_ns`. @throws msgs::DdsError when the participant or a reader cannot be made.
  DdsFeed(const msgs::DomainSettings& domain, Hub& hub, std::function<void()> notify,
          int64_t coalesce_ns = 4'000'000);
  ~DdsFeed();

  /// Takes and forwards until `stop` is set (then wake()).
  void run(const std::atomic<bool>& stop);
  /// Makes run() look at `stop` now (thread-safe).
  void wake();

  /// Samples that failed the bridge's checks and were dropped (inconsistent sizes).
  uint64_t dropped() const { return dropped_.load(); }

 private:
  struct Watched;
  struct WatchedLimb;
  bool take_all();
  void follow(const msgs::HostedMuscle& h, const std::string& daemon);

  msgs::Participant participant_;
  msgs::WaitSet waitset_;
  msgs::Reader<msgs::MuscleInfo> info_;
  Hub& hub_;
  std::function<void()> notify_;
  int64_t coalesce_ns_;
  std::map<std::string, std::unique_ptr<Watched>> muscles_;
  std::map<std::string, std::unique_ptr<WatchedLimb>> limbs_;
  std::vector<uint8_t> scratch_;
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace myofem::dashboard
