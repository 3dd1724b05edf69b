// The broken inputs of the bad-input suite, written into one folder: zero-byte and
// truncated files, wrong image depths, huge PNG headers, NaN/Inf calibration YAML,
// overflowing JSON, thermal and ground-truth folders. ctest writes the folder once
// (handar_bad_input_fixtures, a FIXTURES_SETUP test) and every case reads it.
#pragma once

#include <filesystem>
#include <string>

namespace handar {

inline const std::string kBadInputData = HANDAR_TEST_DATA;
inline const std::string kBadInputSource = HANDAR_SOURCE_DIR;
// A colour photo of a hand (the sign-digit set).
inline const std::string kBadInputDigit = kBadInputData + "/sign-digits/5/IMG_1123.JPG";

// Writes every fixture into `dir` (emptied first) and returns it.
std::filesystem::path BuildBadInputFixtures(const std::filesystem::path& dir);

}  // namespace handar
