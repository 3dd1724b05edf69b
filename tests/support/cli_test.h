// What the tests of `handar` subcommands share: run the built binary with its output
// captured, read files whole, parse JSON lines, and a fixture with a fresh temporary folder
// per test (kept when the test fails, to look at). Linked as handar_cli_test_support.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace handar::test {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;  // -1: killed by a signal or not run
  std::string out, err;
};

// The whole file (binary); empty when it cannot be read.
std::string Slurp(const fs::path& path);
void WriteFile(const fs::path& path, const std::string& text);
// The JSON objects among the lines of `text` (lines not starting with '{' are skipped).
std::vector<nlohmann::json> JsonLines(const std::string& text);

// Runs `handar ARGS` (ARGS as a shell would split them) with stdin from /dev/null, stdout
// and stderr captured through files in `scratch`; `environment` is put before the command
// (e.g. "env -u DISPLAY").
CliRun RunHandar(const std::string& args, const fs::path& scratch,
                 const std::string& environment = "");

// The one-line error contract: exit 2, a single "handar: error: ..." line naming `mentions`.
void ExpectInputError(const CliRun& run, const std::string& mentions);

class CliTest : public ::testing::Test {
 protected:
  // dir_: <tmp>/handar_<suite>_<test>_<pid>, created empty; removed unless the test failed.
  void SetUp() override;
  void TearDown() override;

  CliRun Handar(const std::string& args) const { return RunHandar(args, dir_, environment_); }
  // Runs and keeps stdout and stderr in out_ and err_; returns the exit code.
  int Run(const std::string& args);
  void ExpectInputError(const std::string& args, const std::string& mentions);
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  std::string out_, err_;
  std::string environment_;
};

}  // namespace handar::test
