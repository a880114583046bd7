// The registry of temporary files (see temp_files.h).
#include "skewframe/core/temp_files.h"

#include <algorithm>
#include <mutex>

namespace skewframe {

namespace {
std::mutex g_mutex;
std::vector<std::string>& registry() {
  static std::vector<std::string> files;
  return files;
}
}  // namespace

void register_temp_file(const std::string& path) {
  std::lock_guard<std::mutex> l(g_mutex);
  registry().push_back(path);
}

void unregister_temp_file(const std::string& path) {
  std::lock_guard<std::mutex> l(g_mutex);
  auto& r = registry();
  r.erase(std::remove(r.begin(), r.end(), path), r.end());
}

std::vector<std::string> temp_files() {
  std::lock_guard<std::mutex> l(g_mutex);
  return registry();
}

}  // namespace skewframe
