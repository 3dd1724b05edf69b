#include "core/types.h"

namespace handar {

std::string_view HandSideName(HandSide side) {
  switch (side) {
    case HandSide::kLeft:
      return "left";
    case HandSide::kRight:
      return "right";
    case HandSide::kUnknown:
      break;
  }
  return "unknown";
}

}  // namespace handar
