// Writes the bad-input fixtures once for every case of a ctest run (the FIXTURES_SETUP
// test bad_input_fixtures):  handar_bad_input_fixtures DIR
// The folder is written beside DIR and renamed into place, its "complete" marker last, so
// a case never reads a half-written set.
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "fixtures.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc != 2) {
    std::cerr << "usage: handar_bad_input_fixtures DIR\n";
    return 2;
  }
  try {
    const fs::path dir = argv[1];
    const fs::path partial = dir.string() + ".partial";
    handar::BuildBadInputFixtures(partial);
    std::ofstream(partial / "complete") << "bad-input fixtures\n";
    fs::remove_all(dir);
    fs::rename(partial, dir);
  } catch (const std::exception& e) {
    std::cerr << "handar_bad_input_fixtures: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
