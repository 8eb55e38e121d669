#include "engrais/composition/data_path.hpp"

#include <cstdlib>
#include <system_error>

namespace engrais::composition {

std::vector<std::filesystem::path> data_roots() {
  std::vector<std::filesystem::path> roots;
  if (const char* env = std::getenv("ENGRAIS_DATA_DIR"); env != nullptr && *env != '\0') {
    roots.emplace_back(env);
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    roots.push_back((exe.parent_path() / ENGRAIS_INSTALLED_DATA_FROM_BIN).lexically_normal());
  roots.emplace_back(ENGRAIS_SOURCE_DATA_DIR);
  return roots;
}

std::filesystem::path data_path(std::string_view relative) {
  const auto roots = data_roots();
  for (const auto& root : roots) {
    std::error_code ec;
    if (std::filesystem::exists(root / relative, ec)) return root / relative;
  }
  return roots.back() / relative;
}

}  // namespace engrais::composition
