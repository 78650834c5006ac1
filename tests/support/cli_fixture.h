#pragma once
// A GoogleTest fixture for tests of the `mcbench` binary: a fresh scratch directory per test,
// files written into it, the binary run with it as the place for stdout/stderr; and result
// comparison outside the timing members.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.h"
#include "support/result_compare.h"

namespace mcb::testing {

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mcb_cli_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  CliResult Run(const std::string& args) { return RunMcbench(args, dir_); }
  std::filesystem::path dir_;
};

}  // namespace mcb::testing
