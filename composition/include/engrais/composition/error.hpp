#pragma once

#include <stdexcept>
#include <string>

namespace engrais::composition {

// A mistake in a graph file or in a component's parameters. The message always names the file,
// the line and what is wrong, so the user can fix it without reading code.
class GraphError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace engrais::composition
