#pragma once

#include <stdexcept>

namespace engrais::recording {

// A recording that cannot be written or read; the message names the file, the byte offset and
// what is wrong with it.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace engrais::recording
