#include "support/cli_test.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#ifndef HANDAR_BINARY
#error "HANDAR_BINARY must be defined by the build (tests/support/CMakeLists.txt)"
#endif

namespace handar::test {

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::vector<nlohmann::json> JsonLines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '{') lines.push_back(nlohmann::json::parse(line));
  return lines;
}

CliRun RunHandar(const std::string& args, const fs::path& scratch, const std::string& environment) {
  const fs::path out = scratch / "handar_stdout.txt", err = scratch / "handar_stderr.txt";
  const std::string command = (environment.empty() ? "" : environment + " ") +
                              std::string(HANDAR_BINARY) + " " + args + " >" + out.string() +
                              " 2>" + err.string() + " </dev/null";
  const int status = std::system(command.c_str());
  CliRun run;
  if (status != -1 && WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  run.out = Slurp(out);
  run.err = Slurp(err);
  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(err, ec);
  return run;
}

void ExpectInputError(const CliRun& run, const std::string& mentions) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(run.err.rfind("handar: error: ", 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find(mentions), std::string::npos) << run.err;
}

void CliTest::SetUp() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("handar_") + info->test_suite_name() + "_" + info->name() + "_" +
                     std::to_string(getpid());
  std::replace(name.begin(), name.end(), '/', '_');  // parameterised test names
  dir_ = fs::temp_directory_path() / name;
  fs::remove_all(dir_);
  fs::create_directories(dir_);
}

void CliTest::TearDown() {
  std::error_code ec;
  if (!HasFailure()) fs::remove_all(dir_, ec);
}

int CliTest::Run(const std::string& args) {
  CliRun run = Handar(args);
  out_ = std::move(run.out);
  err_ = std::move(run.err);
  return run.exit_code;
}

void CliTest::ExpectInputError(const std::string& args, const std::string& mentions) {
  SCOPED_TRACE(args);
  const CliRun run = Handar(args);
  test::ExpectInputError(run, mentions);
  out_ = run.out;
  err_ = run.err;
}

}  // namespace handar::test
