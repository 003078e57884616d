// myofem-command: sends one command to a muscle (rt/myofem/<muscle>/command) and waits for the
// daemon's reply (rt/myofem/<muscle>/command_reply), matched by its id and client name.
//
//   myofem-command paper pause
//   myofem-command paper set-mvc 0.12 --channel biceps
//   myofem-command paper override 0.5      (override -1: back to the EMG)
//
// Exit status: 0 the daemon accepted it, 1 the daemon refused it or it could not be sent (a
// DDS Security refusal of the writer included), 2 no daemon answered within --wait.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "clients/common/client_options.hpp"
#include "common/build_info.hpp"
#include "msgs/topics.hpp"

namespace myofem::clients {
namespace {

constexpr int kNoReply = 2;  // exit status when no daemon answers

// The command names on the command line, as the wire's CommandKind_.
const std::map<std::string, myofem_msg_dds__CommandKind_>& command_kinds() {
  static const std::map<std::string, myofem_msg_dds__CommandKind_> kinds = {
      {"reset", myofem_msg_dds__RESET},
      {"set-mvc", myofem_msg_dds__SET_MVC},
      {"pause", myofem_msg_dds__PAUSE},
      {"resume", myofem_msg_dds__RESUME},
      {"override", myofem_msg_dds__ACTIVATION_OVERRIDE}};
  return kinds;
}

bool takes_value(myofem_msg_dds__CommandKind_ k) {
  return k == myofem_msg_dds__SET_MVC || k == myofem_msg_dds__ACTIVATION_OVERRIDE;
}

struct CommandOptions {
  std::string muscle;
  std::string kind;
  double value = NAN;
  std::string channel;
  std::string client;
  double wait_s = 5;
  msgs::DomainSettings domain;
};

// The daemon keeps a client's name to its reply slot's size (63 characters, host_channels.hpp):
// the reply is ours when it carries our name so truncated.
bool same_client(const std::string& ours, const char* replied) {
  constexpr size_t kDaemonKeepsChars = 63;
  return replied != nullptr && ours.substr(0, kDaemonKeepsChars) == replied;
}

std::string default_client_name() {
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  return "myofem-command@" + std::string(host) + ":" + std::to_string(getpid());
}

// Waits up to `deadline_ns` (monotonic) for `ready`, polling every 10 ms.
template <typename Ready>
bool wait_until(int64_t deadline_ns, Ready&& ready) {
  constexpr int64_t kPollNs = 10'000'000;
  while (!ready()) {
    if (monotonic_ns() >= deadline_ns) return false;
    sleep_until_ns(monotonic_ns() + kPollNs);
  }
  return true;
}

int run(const CommandOptions& o) {
  const myofem_msg_dds__CommandKind_ kind = command_kinds().at(o.kind);
  if (takes_value(kind) && !std::isfinite(o.value)) {
    std::fprintf(stderr, "myofem-command: '%s' needs a value (%s)\n", o.kind.c_str(),
                 kind == myofem_msg_dds__SET_MVC ? "the envelope at MVC, V"
                                                 : "the activation, 0..1, or -1 for the EMG");
    return 1;
  }
  const msgs::DomainSettings domain = resolve_domain(o.domain);
  msgs::Participant p(domain);
  msgs::Writer<msgs::Command> writer(p, msgs::command_topic(o.muscle), msgs::QosProfile::kCommand);
  msgs::Reader<msgs::CommandReply> replies(p, msgs::reply_topic(o.muscle),
                                           msgs::QosProfile::kCommand);
  const int64_t deadline = monotonic_ns() + static_cast<int64_t>(o.wait_s * 1e9);
  // Commands are volatile: one written before the daemon's reader matched is lost.
  if (!wait_until(deadline,
                  [&] { return writer.matched_readers() > 0 && replies.matched_writers() > 0; })) {
    std::fprintf(stderr,
                 "myofem-command: no daemon serves muscle '%s' on DDS domain %u (waited %.1f s)\n",
                 o.muscle.c_str(), domain.domain_id, o.wait_s);
    return kNoReply;
  }

  const std::string client = o.client.empty() ? default_client_name() : o.client;
  msgs::Command c{};
  c.id = static_cast<uint64_t>(monotonic_ns());
  c.client = msgs::borrow(client);
  c.kind = kind;
  c.channel = msgs::borrow(o.channel);
  c.value = takes_value(kind) ? o.value : 0.0;
  if (!writer.write(c)) {
    std::fprintf(stderr, "myofem-command: DDS refused to send the command\n");
    return 1;
  }
  bool answered = false, ok = false;
  std::string message;
  wait_until(deadline, [&] {
    replies.take([&](const msgs::CommandReply& r, const dds_sample_info_t&) {
      if (r.id != c.id || !same_client(client, r.client)) return;  // another client's
      answered = true;
      ok = r.ok;
      message = r.message ? r.message : "";
    });
    return answered;
  });
  if (!answered) {
    std::fprintf(stderr, "myofem-command: muscle '%s' did not answer '%s' within %.1f s\n",
                 o.muscle.c_str(), o.kind.c_str(), o.wait_s);
    return kNoReply;
  }
  std::fprintf(ok ? stdout : stderr, "%s %s: %s: %s\n", o.muscle.c_str(), o.kind.c_str(),
               ok ? "done" : "refused", message.c_str());
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace myofem::clients

int main(int argc, char** argv) {
  using myofem::clients::CommandOptions;
  CommandOptions o;
  CLI::App app{"myofem-command: send a command to a muscle and print the daemon's reply"};
  app.set_version_flag("--version", myofem::version_text("myofem-command"));
  app.add_option("muscle", o.muscle, "The muscle's name (as myofem-monitor lists it)")->required();
  std::vector<std::string> names;
  for (const auto& [name, kind] : myofem::clients::command_kinds()) names.push_back(name);
  app.add_option("command", o.kind,
                 "reset (rest, time zero), pause, resume, set-mvc V (the envelope at MVC, V), "
                 "override A (activation 0..1; -1: back to the EMG)")
      ->required()
      ->check(CLI::IsMember(names));
  app.add_option("value", o.value, "set-mvc: V (> 0); override: 0..1, or -1");
  app.add_option("--channel", o.channel,
                 "set-mvc: the channel meant (label or index); empty: the muscle's own");
  app.add_option("--client", o.client,
                 "The name the reply and the daemon's log carry; default myofem-command@HOST:PID");
  app.add_option("--wait", o.wait_s, "Seconds to wait for the daemon and its reply")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  myofem::clients::add_domain_options(app, &o.domain);
  try {
    app.parse(argc, argv);
    return myofem::clients::run(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myofem-command: error: %s\n", e.what());
    return 1;
  }
}
