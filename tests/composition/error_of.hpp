// The message of the GraphError a call throws, or a test failure when it throws none.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "engrais/composition/error.hpp"

namespace engrais::composition::test_support {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const GraphError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no GraphError thrown";
  return {};
}

}  // namespace engrais::composition::test_support
