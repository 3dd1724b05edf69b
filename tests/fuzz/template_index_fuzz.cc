// A gesture template store's index.json (classify --templates DIR), in a folder that
// holds the real default template PNGs, so that entries naming them load their images.
#include <filesystem>

#include "core/paths.h"
#include "fuzz_target.h"
#include "gesture/template_store.h"

HANDAR_FUZZ_TARGET(template_index) {
  namespace fs = std::filesystem;
  static const std::string dir = [] {
    const fs::path to = fs::path(handar::fuzz::ScratchDir()) / "templates";
    fs::create_directories(to);
    for (const auto& entry : fs::directory_iterator(handar::DataPath("templates")))
      if (entry.path().extension() == ".png")
        fs::copy_file(entry.path(), to / entry.path().filename(),
                      fs::copy_options::overwrite_existing);
    return to.string();
  }();
  handar::fuzz::WriteScratchFile("templates/index.json", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::TemplateStore::Load(dir); });
}
