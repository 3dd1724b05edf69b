// Output files are written whole or not at all.
#pragma once

#include <string>

namespace handar {

// Writes `data` to `path` through a temporary file in the same directory and a rename,
// so a reader never sees a half-written file. Throws RuntimeFailure on error.
void WriteFileAtomically(const std::string& path, const std::string& data);

// Creates the output folder `dir` (and its parents) when missing. A path that exists and
// is not a folder is the user's mistake: InputError; any other failure is RuntimeFailure.
void CreateOutputDirectory(const std::string& dir);

}  // namespace handar
