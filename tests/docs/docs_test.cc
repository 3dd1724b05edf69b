// The documents against the repository: every document a source, script or page cites is
// in the repository (no file outside it is named), and every command README.md and docs/
// show runs as written as far as its parser goes: a `handar` command's subcommand and
// options are those its --help lists, a `make` command's targets are the Makefile's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_test.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = HANDAR_SOURCE_ROOT;

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool IsText(const fs::path& path) {
  static const std::set<std::string> kExtensions = {".cc", ".h", ".md", ".txt", ".sh", ".in",
                                                    ".json", ".yml", ".tsv", ".supp"};
  const std::string name = path.filename().string();
  return kExtensions.count(path.extension().string()) || name == "Makefile" || name == "run" ||
         name == "CMakeLists.txt";
}

// The repository's own text: sources, build files, scripts and documents (not the build
// folders, the test data, the fuzz seeds or the generated assets).
std::vector<fs::path> RepositoryText() {
  std::vector<fs::path> files = {kRoot / "README.md", kRoot / "Makefile", kRoot / "CMakeLists.txt"};
  for (const char* dir : {"src", "tests", "bench", "tools", "scripts", "docs", ".ci",
                          "render_snapshots", "assets", "templates", "shaders", ".sanitizers"}) {
    if (!fs::is_directory(kRoot / dir)) continue;
    for (auto it = fs::recursive_directory_iterator(kRoot / dir);
         it != fs::recursive_directory_iterator(); ++it) {
      const fs::path rel = fs::relative(it->path(), kRoot);
      const std::string r = rel.string();
      if (it->is_directory() && (r == "tests/data" || r == "assets/demo" ||
                                 (r.rfind("tests/fuzz/", 0) == 0 && rel.has_parent_path()))) {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file() && IsText(it->path())) files.push_back(it->path());
    }
  }
  return files;
}

TEST(Docs, EveryCitedDocumentIsInTheRepository) {
  const std::regex cited_md(R"(((\.\./)*[A-Za-z0-9_][A-Za-z0-9_./-]*\.md)\b)");
  const std::regex md_link(R"(\]\(([^)#\s]+)(#[^)\s]*)?\))");
  int checked = 0;
  for (const fs::path& file : RepositoryText()) {
    const std::string text = Read(file);
    const std::string rel = fs::relative(file, kRoot).string();
    if (rel != "tests/docs/docs_test.cc")
      for (const char* outside : {"../shared", "/work/"})
        EXPECT_EQ(text.find(outside), std::string::npos) << rel << " names " << outside;
    std::vector<std::string> targets;
    for (std::sregex_iterator m(text.begin(), text.end(), cited_md), end; m != end; ++m)
      targets.push_back((*m)[1]);
    if (file.extension() == ".md")
      for (std::sregex_iterator m(text.begin(), text.end(), md_link), end; m != end; ++m)
        if ((*m)[1].str().find("://") == std::string::npos) targets.push_back((*m)[1]);
    for (const std::string& target : targets) {
      // Files the evaluations write (eval-pose, eval-hands: OUT/table.md) are not citations.
      if (fs::path(target).filename() == "table.md") continue;
      ++checked;
      const bool found = fs::exists(kRoot / target) || fs::exists(file.parent_path() / target);
      EXPECT_TRUE(found) << rel << " cites " << target << ", which is not in the repository";
    }
  }
  EXPECT_GT(checked, 20);
}

// Commands shown in the documents: fenced lines and inline code that start with `handar`,
// `build/handar` or `make`.
std::vector<std::string> DocumentedCommands(const std::string& text) {
  std::vector<std::string> commands;
  std::istringstream in(text);
  bool fenced = false;
  std::string pending;
  const std::regex inline_code("`([^`]+)`");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (fenced) {
      line = pending + line;
      pending.clear();
      if (!line.empty() && line.back() == '\\') {
        pending = line.substr(0, line.size() - 1) + " ";
        continue;
      }
      commands.push_back(line);
    } else {
      for (std::sregex_iterator m(line.begin(), line.end(), inline_code), end; m != end; ++m)
        commands.push_back((*m)[1]);
    }
  }
  std::vector<std::string> kept;
  for (std::string c : commands) {
    c = c.substr(std::min(c.find_first_not_of(' '), c.size()));
    const size_t comment = c.find("  #");
    if (comment != std::string::npos) c.resize(comment);
    if (c.rfind("build/handar ", 0) == 0) c = c.substr(6);
    if (c.rfind("handar ", 0) == 0 || c.rfind("make ", 0) == 0) kept.push_back(c);
  }
  return kept;
}

std::vector<std::string> Words(std::string command) {
  command = std::regex_replace(command, std::regex(R"("[^"]*"|'[^']*')"), "QUOTED");
  std::istringstream in(command);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

TEST(Docs, DocumentedCommandsParse) {
  std::vector<fs::path> documents = {kRoot / "README.md"};
  for (const auto& entry : fs::directory_iterator(kRoot / "docs"))
    if (entry.path().extension() == ".md") documents.push_back(entry.path());
  const std::string makefile = Read(kRoot / "Makefile");
  std::map<std::string, std::string> help;  // subcommand -> its --help
  const fs::path scratch = fs::temp_directory_path() / ("handar_docs_test_" + std::to_string(getpid()));
  fs::create_directories(scratch);
  int checked = 0;
  for (const fs::path& document : documents) {
    const std::string name = fs::relative(document, kRoot).string();
    for (const std::string& command : DocumentedCommands(Read(document))) {
      const std::vector<std::string> words = Words(command);
      ++checked;
      if (words[0] == "make") {
        for (size_t i = 1; i < words.size(); ++i) {
          if (words[i].find('=') != std::string::npos || words[i][0] == '-') continue;
          const std::regex target("(^|\\n)([^\\n:]*\\s)?" + words[i] + "\\s*:");
          EXPECT_TRUE(std::regex_search(makefile, target))
              << name << ": `" << command << "`: no make target " << words[i];
        }
        continue;
      }
      if (words.size() < 2 || words[1][0] == '-') continue;  // handar --version
      const std::string& sub = words[1];
      if (!help.count(sub)) {
        const test::CliRun run = test::RunHandar(sub + " --help", scratch);
        EXPECT_EQ(run.exit_code, 0) << name << ": `" << command << "`: no subcommand " << sub;
        help[sub] = run.out;
      }
      for (size_t i = 2; i < words.size(); ++i) {
        std::string w = words[i];
        w.erase(0, std::min(w.find_first_not_of("[("), w.size()));
        if (w.rfind("--", 0) != 0) continue;
        w = w.substr(0, w.find_first_of("=]),|\\"));
        const std::regex option("(^|[\\s,])" + w + "([\\s,:{]|$)");
        EXPECT_TRUE(std::regex_search(help[sub], option))
            << name << ": `" << command << "`: " << sub << " has no option " << w;
      }
    }
  }
  fs::remove_all(scratch);
  EXPECT_GT(checked, 30);
}

}  // namespace
}  // namespace handar
