// Output files are written whole or not at all.
#pragma once

#include <string>

namespace handar {

// Writes `data` to `path` through a temporary file in the same directory and a rename,
// so a reader never sees a half-written file. Throws RuntimeFailure on error.
void WriteFileAtomically(const std::string& path, const std::string& data);

}  // namespace handar
