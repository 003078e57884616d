#include "common/build_info.hpp"

#include <SuiteSparse_config.h>
#include <cholmod.h>
#include <dds/version.h>

#include <Eigen/Core>

#include "git_revision.h"

namespace myofem {

std::string version_text(std::string_view program) {
  const auto dotted = [](int major, int minor, int patch) {
    return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
  };
  return std::string(program) + " " MYOFEM_VERSION " (git " MYOFEM_GIT_REVISION ")\n" +
         "built with Cyclone DDS " DDS_VERSION ", Eigen " +
         dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION) + ", SuiteSparse " +
         dotted(SUITESPARSE_MAIN_VERSION, SUITESPARSE_SUB_VERSION, SUITESPARSE_SUBSUB_VERSION) +
         " (CHOLMOD " + dotted(CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION) +
         ")";
}

}  // namespace myofem
