#include "engrais/sim/shared_field.hpp"

#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace engrais::sim {

std::shared_ptr<const Field> load_shared_field(std::string_view name_or_path,
                                               const std::filesystem::path& fields_dir) {
  static std::mutex mutex;
  // Weak: a field nobody holds any more is loaded afresh (a file may have changed since).
  static std::map<std::pair<std::string, std::string>, std::weak_ptr<const Field>> loaded;
  const std::lock_guard lock(mutex);
  auto& entry = loaded[{std::string(name_or_path), fields_dir.string()}];
  if (auto field = entry.lock()) return field;
  auto field = std::make_shared<const Field>(load_field(name_or_path, fields_dir));
  entry = field;
  return field;
}

}  // namespace engrais::sim
