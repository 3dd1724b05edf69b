// Where handar finds its bundled files (assets/, templates/, shaders/): the directory in
// $HANDAR_DATA_DIR when set, else the source tree the binary was built from.
#pragma once

#include <string>

namespace handar {

// Absolute path of `relative` (e.g. "assets/backgrounds/home.jpg") under the data root.
std::string DataPath(const std::string& relative);

}  // namespace handar
