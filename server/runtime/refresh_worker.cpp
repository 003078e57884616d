#include "runtime/refresh_worker.hpp"

#include <stdexcept>

namespace myofem {

RefreshWorker::~RefreshWorker() { stop(); }

void RefreshWorker::add(BackgroundRefresh& work) {
  if (thread_.joinable()) throw std::logic_error("RefreshWorker::add after start()");
  work_.push_back(&work);
}

void RefreshWorker::start() {
  if (thread_.joinable()) throw std::logic_error("RefreshWorker::start: already started");
  thread_ = std::thread([this] { loop(); });
}

void RefreshWorker::stop() {
  stop_.store(true, std::memory_order_relaxed);
  bell_.ring();
  if (thread_.joinable()) thread_.join();
}

void RefreshWorker::loop() {
  for (;;) {
    // The ticket before the stop flag: a stop() that rings after it ends the wait at once.
    const uint32_t ticket = bell_.ticket();
    if (stop_.load(std::memory_order_relaxed)) return;
    for (BackgroundRefresh* w : work_)
      if (w->run_pending()) runs_.fetch_add(1, std::memory_order_relaxed);
    bell_.wait(ticket, kPollNs);
  }
}

}  // namespace myofem
