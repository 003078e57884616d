// `myofemd run`: the real-time daemon. Hosts the configured muscles, each driven by its EMG
// stream over DDS, until SIGINT or SIGTERM.

#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdlib>
#include <memory>
#include <thread>

#include "common/installed_paths.hpp"
#include "msgs/topics.hpp"
#include "myofemd/commands.hpp"
#include "myofemd/host.hpp"
#include "myofemd/realtime.hpp"
#include "runtime/refresh_worker.hpp"
#include "setup/daemon_config.hpp"
#include "setup/muscle_loader.hpp"

namespace myofem::cli {
namespace {

struct RunOptions {
  std::string config = default_path("config/myofemd.yaml");
  int domain_id = -1;
  std::string dds_config;
  std::string log_level;
};

int run_daemon(const RunOptions& o) {
  io::DaemonConfig cfg = io::load_daemon_config(o.config);
  if (o.domain_id >= 0) cfg.domain_id = static_cast<uint32_t>(o.domain_id);
  if (!o.dds_config.empty()) cfg.dds_config = o.dds_config;
  // As every client: without a config, CYCLONEDDS_URI's, else DDS on loopback only (never
  // Cyclone's own default, multicast on every interface, unasked for on a lab's network).
  if (cfg.dds_config.empty() && std::getenv("CYCLONEDDS_URI") == nullptr)
    cfg.dds_config = default_path("config/cyclonedds-loopback.xml");
  spdlog::set_level(spdlog::level::from_str(o.log_level.empty() ? cfg.log_level : o.log_level));
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ myofemd: %v");

  // Signals go to the main thread's sigtimedwait only: block them before any thread (DDS's
  // included) exists, so every thread inherits the mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  msgs::Participant participant({cfg.domain_id, cfg.dds_config});
  std::vector<std::unique_ptr<daemon::Host>> hosts;
  // The muscles' preconditioner refreshes, off their step threads (one worker for all).
  RefreshWorker refresh;
  for (const io::MuscleHostConfig& m : cfg.muscles) {
    spdlog::info("[{}] building from {} (EMG stream '{}', channel {}, {} Hz, MVC {:.6g})", m.name,
                 m.run.path, m.emg_stream, m.channel, m.sample_rate_hz, m.mvc);
    const io::LoadedMuscle muscle = io::load_muscle(m.run, m.name);
    spdlog::info(
        "[{}] mesh {}: {} nodes, {} tets, {} fibers; worst aspect ratio {:.3g}, smallest "
        "dihedral angle {:.3g} deg",
        m.name, muscle.mesh_source, muscle.definition.mesh.node_count(),
        muscle.definition.mesh.tet_count(), muscle.definition.fibers.lines.size(),
        muscle.quality.worst_aspect_ratio, muscle.quality.min_dihedral_deg);
    for (const std::string& w : muscle.warnings) spdlog::warn("[{}] {}", m.name, w);
    hosts.push_back(
        std::make_unique<daemon::Host>(m, muscle.definition, cfg, participant, refresh.bell()));
  }
  for (const io::LimbHostConfig& l : cfg.limbs) {
    spdlog::info("[{}] building limb from {} ({} muscles, EMG stream '{}' of {} channels, {} Hz)",
                 l.name, l.limb.path, l.limb.muscles.size(), l.emg_stream, l.channels.size(),
                 l.sample_rate_hz);
    LimbDefinition limb = io::load_limb(l.limb, l.channels);
    for (size_t k = 0; k < limb.muscles.size(); ++k) {
      limb.muscles[k].emg.mvc = l.mvc[k];
      spdlog::info("[{}] muscle '{}': {} tets, channel '{}', MVC {:.6g}", l.name,
                   limb.muscles[k].muscle.name, limb.muscles[k].muscle.mesh.tet_count(),
                   l.limb.muscles[k].channel, l.mvc[k]);
    }
    hosts.push_back(std::make_unique<daemon::Host>(l, limb, cfg, participant, refresh.bell()));
  }
  for (auto& h : hosts)
    for (BackgroundRefresh* b : h->background_work()) refresh.add(*b);

  char host[128] = "localhost";
  gethostname(host, sizeof host - 1);
  const std::string id = std::string(host) + ":" + std::to_string(getpid());
  const std::string version = "myofem " MYOFEM_VERSION;
  std::vector<msgs::HostedMuscle> listed;
  for (auto& h : hosts)
    for (const msgs::HostedMuscle& m : h->description()) listed.push_back(m);
  msgs::MuscleInfo info{};
  info.daemon = msgs::borrow(id);
  info.version = msgs::borrow(version);
  info.start_time_ns = daemon::wall_ns();
  msgs::borrow(info.muscles, listed.data(), listed.size());
  msgs::Writer<msgs::MuscleInfo> info_writer(participant, msgs::muscles_topic(),
                                             msgs::QosProfile::kLatchedMany);
  if (!info_writer.write(info)) throw msgs::DdsError("publishing rt/myofem/muscles", -1);

  refresh.start();
  for (auto& h : hosts)
    for (const std::string& w : h->start(cfg.realtime)) spdlog::warn("{}", w);
  if (cfg.realtime) {
    // Everything the step loops touch exists now (buffers sized, threads started): lock it.
    // Not MCL_FUTURE, which would commit every thread's 64 MB malloc arena (550 MB measured).
    const std::string why = daemon::lock_memory();
    if (!why.empty()) spdlog::warn("memory not locked: {}", why);
  }
  spdlog::info("{} serving {} muscle(s) and {} limb(s) on DDS domain {}{}", id, cfg.muscles.size(),
               cfg.limbs.size(), cfg.domain_id,
               cfg.dds_config.empty() ? "" : " with " + cfg.dds_config);

  int sig = -1;
  while (sig < 0) {
    const timespec second{1, 0};
    sig = sigtimedwait(&stop_signals, nullptr, &second);
  }
  spdlog::info("{}: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
  for (auto& h : hosts) h->stop();
  refresh.stop();
  spdlog::info("stopped");
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunOptions>();
  auto* c = app.add_subcommand("run", "The real-time daemon: muscles driven by EMG over DDS");
  c->add_option("--config", opt->config, "YAML daemon configuration")->capture_default_str();
  c->add_option("--domain-id", opt->domain_id,
                "DDS domain 0..230 (default: the config's dds.domain_id)");
  c->add_option("--dds-config", opt->dds_config,
                "Cyclone DDS XML (default: the config's dds.config)");
  c->add_option("--log-level", opt->log_level,
                "trace|debug|info|warn|error|off (default: the config's daemon.log_level)");
  c->callback([opt] {
    const int rc = run_daemon(*opt);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace myofem::cli
