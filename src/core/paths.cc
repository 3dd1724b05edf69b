#include "core/paths.h"

#include <cstdlib>

#ifndef HANDAR_SOURCE_DIR
#error "HANDAR_SOURCE_DIR must be defined by the build"
#endif

namespace handar {

std::string DataPath(const std::string& relative) {
  const char* root = std::getenv("HANDAR_DATA_DIR");
  return std::string(root && *root ? root : HANDAR_SOURCE_DIR) + "/" + relative;
}

}  // namespace handar
