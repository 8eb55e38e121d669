// Where the configuration Engrais ships (launch_cfg/: graphs, fields, the fuzzy controller) is
// found at run time, so that the same binaries work from the build tree and after
// `cmake --install` to any prefix (a robot's boards get the install, not the sources).
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace engrais::composition {

// The folders searched for shipped data, in order:
//  1. $ENGRAIS_DATA_DIR, when set (a deployment's own copy);
//  2. <folder of the running executable>/../share/engrais (the installed layout);
//  3. the source tree the binaries were built from.
std::vector<std::filesystem::path> data_roots();

// `relative` (e.g. "launch_cfg/fields") under the first root that has it; when none has it,
// under the last root, so that the error that follows names a path the user can act on.
std::filesystem::path data_path(std::string_view relative);

}  // namespace engrais::composition
