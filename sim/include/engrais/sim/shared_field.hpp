// load_field's field, loaded once per process while someone holds it. The simulated field and
// its referee judge one world: the referee is told the field's name (SimWorld) and, in the same
// process, gets the very plants the simulated field loaded instead of loading them again (a
// referee on another host loads its own from the same name). Parallel runs of one field in a
// bench share it too.
#pragma once

#include <filesystem>
#include <memory>
#include <string_view>

#include "engrais/sim/field.hpp"

namespace engrais::sim {

// As load_field(name_or_path, fields_dir) (and its errors), but a field of the same name and
// folder still held elsewhere is returned as it is. Thread-safe.
std::shared_ptr<const Field> load_shared_field(std::string_view name_or_path,
                                               const std::filesystem::path& fields_dir);

}  // namespace engrais::sim
