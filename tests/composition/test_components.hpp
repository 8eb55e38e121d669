// Components that exist only for the composition tests (registered in test_components.cpp).
#pragma once

#include <string>
#include <vector>

namespace engrais::composition::testing {

// Graph text of a small file, numbered from line 1, for error-location assertions.
std::string lines(const std::vector<std::string>& rows);

}  // namespace engrais::composition::testing
