#include "fem/parallel/parallel_tasks.hpp"

namespace myofem {

ParallelTasks& inline_tasks() {
  static InlineTasks tasks;
  return tasks;
}

}  // namespace myofem
