// myofem-monitor: a live terminal view of every muscle on the DDS domain (found through
// rt/myofem/muscles): activation, force, contractile strain, real-time factor, deadline
// misses, rejected frames by reason, state, and a sparkline of the last seconds of force; and
// of every limb they belong to: its joint's angle, net torque, each muscle's share, the
// co-contraction index.
// Plain ANSI text, so it works over ssh; --once prints one snapshot for scripts.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "clients/common/client_options.hpp"
#include "common/build_info.hpp"
#include "msgs/topics.hpp"

namespace myofem::clients {
namespace {

volatile std::sig_atomic_t g_stop = 0;

struct Watched {
  Watched(const msgs::Participant& p, const msgs::MuscleInfo& m, const msgs::HostedMuscle& h)
      : daemon(m.daemon),
        stream(h.emg_stream),
        tets(h.tetrahedra),
        step_s(h.step_s),
        states(p, msgs::state_topic(h.name), msgs::QosProfile::kState),
        status(p, msgs::status_topic(h.name), msgs::QosProfile::kLatched) {}
  std::string daemon, stream;
  uint32_t tets = 0;
  double step_s = 0;
  msgs::Reader<msgs::MuscleState> states;
  msgs::Reader<msgs::ServerStatus> status;
  msgs::MuscleState last{};
  bool have_state = false, have_status = false;
  msgs::ServerStatus st{};
  std::string last_error;
  std::deque<double> force;  // one value per display period
  double period_peak = -1e300;
  uint64_t states_seen = 0;
};

// A limb's joint (rt/myofem/<limb>/joint): the latest JointState_, its strings copied out.
struct WatchedLimb {
  WatchedLimb(const msgs::Participant& p, const std::string& limb)
      : joint(p, msgs::joint_topic(limb), msgs::QosProfile::kState) {}
  msgs::Reader<msgs::JointState> joint;
  bool have_joint = false;
  std::string hinge;
  double angle = 0, net = 0, co_contraction = 0;
  bool at_limit = false;
  std::vector<std::pair<std::string, double>> torques;  // each muscle's, N m
};

void take_joint(WatchedLimb& l) {
  while (l.joint.take([&](const msgs::JointState& j, const dds_sample_info_t&) {
    l.have_joint = true;
    l.hinge = j.joint ? j.joint : "";
    l.angle = j.angle_rad;
    l.net = j.net_torque_n_m;
    l.co_contraction = j.co_contraction;
    l.at_limit = j.at_limit;
    l.torques.clear();
    for (uint32_t k = 0; k < j.muscles._length; ++k)
      l.torques.emplace_back(j.muscles._buffer[k].name ? j.muscles._buffer[k].name : "",
                             j.muscles._buffer[k].torque_n_m);
  }) > 0) {
  }
}

std::string sparkline(const std::deque<double>& v, bool ascii) {
  static const char* kBars[] = {"\u2581", "\u2582", "\u2583", "\u2584",
                                "\u2585", "\u2586", "\u2587", "\u2588"};
  static const char kAscii[] = "_.-=+*#@";
  if (v.empty()) return "";
  const double hi = std::max(1.0, *std::max_element(v.begin(), v.end()));
  std::string out;
  for (double x : v) {
    const int i = std::clamp(static_cast<int>(std::max(0.0, x) / hi * 7.999), 0, 7);
    out += ascii ? std::string(1, kAscii[i]) : kBars[i];
  }
  return out;
}

std::string rejected_detail(const msgs::RejectCounts& r) {
  std::string s;
  const auto add = [&](const char* name, uint64_t n) {
    if (n) s += std::string(s.empty() ? "" : " ") + name + "=" + std::to_string(n);
  };
  add("non_finite", r.non_finite);
  add("channel_count", r.channel_count);
  add("sample_rate", r.sample_rate);
  add("too_large", r.too_large);
  add("empty", r.empty);
  add("seq", r.seq_not_increasing);
  add("time", r.time_not_increasing);
  add("queue_full", r.queue_full);
  add("out_of_range", r.out_of_range);
  return s.empty() ? "none" : s;
}

void render(const std::map<std::string, std::unique_ptr<Watched>>& muscles,
            const std::map<std::string, std::unique_ptr<WatchedLimb>>& limbs, bool ascii,
            bool clear) {
  if (clear) std::printf("\033[H\033[2J");
  std::printf("myofem-monitor: %zu muscle(s)\n", muscles.size());
  std::printf("%-12s %-9s %6s %6s %8s %8s %6s %7s %8s %9s  %s\n", "muscle", "state", "u", "a",
              "force_N", "eps_c", "V/V0", "rt_x", "misses", "rejected", "force, last seconds");
  for (const auto& [name, w] : muscles) {
    const char* state = w->have_status ? msgs::run_state_name(w->st.state) : "?";
    if (w->have_state) {
      std::printf("%-12s %-9s %6.3f %6.3f %8.1f %8.4f %6.4f %7.2f %8llu %9llu  %s\n", name.c_str(),
                  state, w->last.excitation, w->last.activation, w->last.force_n,
                  w->last.ce_strain_mean, w->last.volume_ratio,
                  w->have_status ? w->st.real_time_factor : 0.0,
                  static_cast<unsigned long long>(w->st.deadline_misses),
                  static_cast<unsigned long long>(msgs::rejected_total(w->st.rejected)),
                  sparkline(w->force, ascii).c_str());
    } else {
      std::printf("%-12s %-9s %6s %6s %8s %8s %6s %7.2f %8llu %9llu\n", name.c_str(), state, "-",
                  "-", "-", "-", "-", w->have_status ? w->st.real_time_factor : 0.0,
                  static_cast<unsigned long long>(w->st.deadline_misses),
                  static_cast<unsigned long long>(msgs::rejected_total(w->st.rejected)));
    }
  }
  for (const auto& [name, w] : muscles) {
    std::printf("  %s: daemon %s, %u tets, step %.1f ms, EMG stream '%s'; rejected: %s; steps %llu",
                name.c_str(), w->daemon.c_str(), w->tets, w->step_s * 1e3, w->stream.c_str(),
                rejected_detail(w->st.rejected).c_str(),
                static_cast<unsigned long long>(w->st.steps));
    if (w->st.frames_lost)
      std::printf("; EMG frames lost %llu", static_cast<unsigned long long>(w->st.frames_lost));
    // Whether live still equals offline: deterministic (factors waited for), or real time with
    // the late factors that made it leave.
    if (w->have_status)
      std::printf(w->st.deterministic ? "; deterministic, %llu refresh waits"
                                      : "; real time, %llu late refreshes",
                  static_cast<unsigned long long>(w->st.deterministic ? w->st.refresh_waits
                                                                      : w->st.late_refreshes));
    // A driven muscle's motion stream: the muscle-tendon length and what the stream did.
    if (w->st.motion_frames_accepted > 0 || w->st.motion_holds > 0) {
      if (w->have_state) std::printf("; length %.4f m", w->last.mtu_length_m);
      std::printf("; motion frames %llu, rejected: %s, steps held %llu%s",
                  static_cast<unsigned long long>(w->st.motion_frames_accepted),
                  rejected_detail(w->st.motion_rejected).c_str(),
                  static_cast<unsigned long long>(w->st.motion_holds),
                  w->st.motion_stale ? " (motion-stale)" : "");
    }
    if (!w->last_error.empty()) std::printf("; last error: %s", w->last_error.c_str());
    std::printf("\n");
  }
  for (const auto& [name, l] : limbs) {
    if (!l->have_joint) {
      std::printf("limb %s: no joint state yet\n", name.c_str());
      continue;
    }
    std::printf("limb %s, joint '%s': angle %.1f deg%s, net torque %.2f N m (", name.c_str(),
                l->hinge.c_str(), l->angle * 180 / M_PI, l->at_limit ? " (at its limit)" : "",
                l->net);
    for (size_t k = 0; k < l->torques.size(); ++k)
      std::printf("%s%s %.2f", k ? ", " : "", l->torques[k].first.c_str(), l->torques[k].second);
    std::printf("), co-contraction %.2f\n", l->co_contraction);
  }
  std::fflush(stdout);
}

int run(const msgs::DomainSettings& domain, bool once, double wait_s, double history_s,
        bool ascii) {
  msgs::Participant p(resolve_domain(domain));
  msgs::Reader<msgs::MuscleInfo> info(p, msgs::muscles_topic(), msgs::QosProfile::kLatchedMany);
  std::map<std::string, std::unique_ptr<Watched>> muscles;
  std::map<std::string, std::unique_ptr<WatchedLimb>> limbs;
  const double period = 0.1;  // s between refreshes
  const size_t history = static_cast<size_t>(history_s / period);
  const int64_t start = monotonic_ns();
  int64_t next = start;
  bool clear_screen = !once;
  for (;;) {
    info.take([&](const msgs::MuscleInfo& m, const dds_sample_info_t&) {
      for (uint32_t i = 0; i < m.muscles._length; ++i) {
        const msgs::HostedMuscle& h = m.muscles._buffer[i];
        auto& w = muscles[h.name];
        if (!w) {
          w = std::make_unique<Watched>(p, m, h);
        }
        if (h.limb && msgs::valid_name(h.limb) && !limbs.count(h.limb))
          limbs[h.limb] = std::make_unique<WatchedLimb>(p, h.limb);
      }
    });
    for (auto& [name, w] : muscles) {
      while (w->states.take([&](const msgs::MuscleState& s, const dds_sample_info_t&) {
        w->last = s;
        w->have_state = true;
        ++w->states_seen;
        w->period_peak = std::max(w->period_peak, s.force_n);
      }) > 0) {
      }
      w->status.take([&](const msgs::ServerStatus& s, const dds_sample_info_t&) {
        w->st = s;
        w->last_error = s.last_error ? s.last_error : "";
        w->st.muscle = nullptr;
        w->st.last_error = nullptr;
        w->have_status = true;
      });
    }
    for (auto& [name, l] : limbs) take_joint(*l);
    const int64_t now = monotonic_ns();
    if (now >= next) {
      next += static_cast<int64_t>(period * 1e9);
      for (auto& [name, w] : muscles) {
        if (w->period_peak > -1e300) w->force.push_back(w->period_peak);
        w->period_peak = -1e300;
        while (w->force.size() > history) w->force.pop_front();
      }
      if (once) {
        bool complete = !muscles.empty();
        for (auto& [name, w] : muscles) complete = complete && w->have_status;
        const bool timed_out = static_cast<double>(now - start) * 1e-9 > wait_s;
        if (complete || timed_out) {
          if (muscles.empty()) {
            std::fprintf(stderr, "myofem-monitor: no muscle on DDS domain %u within %.1f s\n",
                         domain.domain_id, wait_s);
            return 1;
          }
          // A moment more for the states of running muscles.
          sleep_until_ns(monotonic_ns() + 200'000'000);
          for (auto& [name, w] : muscles)
            while (w->states.take([&](const msgs::MuscleState& s, const dds_sample_info_t&) {
              w->last = s;
              w->have_state = true;
            }) > 0) {
            }
          for (auto& [name, l] : limbs) take_joint(*l);
          render(muscles, limbs, ascii, false);
          return 0;
        }
      } else {
        render(muscles, limbs, ascii, clear_screen);
      }
    }
    if (g_stop) return 0;
    sleep_until_ns(std::min(next, monotonic_ns() + 20'000'000));
  }
}

}  // namespace
}  // namespace myofem::clients

int main(int argc, char** argv) {
  myofem::msgs::DomainSettings domain;
  bool once = false, ascii = false;
  double wait_s = 5, history_s = 10;
  CLI::App app{"myofem-monitor: live terminal view of the muscles on the DDS domain"};
  app.set_version_flag("--version", myofem::version_text("myofem-monitor"));
  app.add_flag("--once", once, "Print one snapshot and exit (1 if no muscle is seen)");
  app.add_option("--wait", wait_s, "--once: seconds to wait for the muscles")
      ->capture_default_str();
  app.add_option("--history", history_s, "Seconds of force in the sparkline")
      ->capture_default_str();
  app.add_flag("--ascii", ascii, "ASCII sparkline (no UTF-8 block characters)");
  myofem::clients::add_domain_options(app, &domain);
  std::signal(SIGINT, [](int) { myofem::clients::g_stop = 1; });
  std::signal(SIGTERM, [](int) { myofem::clients::g_stop = 1; });
  try {
    app.parse(argc, argv);
    return myofem::clients::run(domain, once, wait_s, history_s, ascii);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myofem-monitor: error: %s\n", e.what());
    return 1;
  }
}
