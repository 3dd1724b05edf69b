#include "core/atomic_file.h"

#include <filesystem>
#include <fstream>

#include "core/errors.h"

namespace handar {
namespace fs = std::filesystem;

void WriteFileAtomically(const std::string& path, const std::string& data) {
  std::error_code is_folder;
  if (fs::is_directory(path, is_folder))
    throw InputError(path + ": is a folder, expected an output file name");
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.close();  // flushes; a failure (disk full) sets failbit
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

void CreateOutputDirectory(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir + ": exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure(dir + ": cannot create the folder: " + ec.message());
}

}  // namespace handar
