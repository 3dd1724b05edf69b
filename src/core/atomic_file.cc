#include "core/atomic_file.h"

#include <filesystem>
#include <fstream>

#include "core/errors.h"

namespace handar {
namespace fs = std::filesystem;

void WriteFileAtomically(const std::string& path, const std::string& data) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw RuntimeFailure(path + ": cannot write (disk full or not writable?)");
    }
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw RuntimeFailure(path + ": cannot write: " + ec.message());
  }
}

}  // namespace handar
