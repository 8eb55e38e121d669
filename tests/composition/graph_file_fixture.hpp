// A test fixture for graph files written to a temporary folder: one folder per test, removed
// afterwards, and the errors that loading a file, or building a host from it, throws.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engrais/composition/graph.hpp"
#include "engrais/composition/host.hpp"
#include "engrais/composition/logger.hpp"
#include "error_of.hpp"
#include "test_components.hpp"

namespace engrais::composition::test_support {

class GraphFileTest : public ::testing::Test {
 protected:
  // `prefix` names the temporary folder (with the process id and the test's name).
  explicit GraphFileTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + "_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::vector<std::string>& rows) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << testing::lines(rows);
    return path;
  }
  // The error of loading `rows` written as `name`.
  std::string load_error(const std::string& name, const std::vector<std::string>& rows) {
    const std::filesystem::path path = write(name, rows);
    return error_of([&] { load_graph(path); });
  }
  // The error of building a host from `rows` written as `name`.
  std::string host_error(const std::string& name, const std::vector<std::string>& rows) {
    const std::filesystem::path path = write(name, rows);
    return error_of([&] {
      HostOptions options;
      options.log_sink = std::make_shared<MemorySink>();
      Host host(load_graph(path), options);
    });
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace engrais::composition::test_support
