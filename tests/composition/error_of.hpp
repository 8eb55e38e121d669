// The message of the GraphError a call throws, or a test failure when it throws none; and a check
// that an error text contains a part.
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

#define EXPECT_CONTAINS(text, needle) \
  EXPECT_NE(std::string(text).find(needle), std::string::npos) << "in: " << (text)
