#include "common/installed_paths.hpp"

#include <filesystem>

namespace myofem {

std::string installed_path(std::string_view tree_path) {
  struct Mapping {
    std::string_view tree, installed;
  };
  static const Mapping mappings[] = {
      {"config/", MYOFEM_INSTALLED_CONFIG_DIR "/"},
      {"data/", MYOFEM_INSTALLED_DATA_DIR "/data/"},
      {"clients/dashboard/web", MYOFEM_INSTALLED_DATA_DIR "/dashboard/web"},
  };
  for (const Mapping& m : mappings)
    if (tree_path.substr(0, m.tree.size()) == m.tree)
      return std::string(m.installed) + std::string(tree_path.substr(m.tree.size()));
  return std::string(tree_path);
}

std::string checkout_else_installed(const std::string& checkout_path, std::string_view tree_path) {
  namespace fs = std::filesystem;
  if (fs::exists(checkout_path)) return checkout_path;
  const std::string installed = installed_path(tree_path);
  return fs::exists(installed) ? installed : checkout_path;
}

std::string default_path(std::string_view tree_path) {
  return checkout_else_installed(std::string(tree_path), tree_path);
}

}  // namespace myofem
