// The recorded inputs of `pose`, `replay` and `calibrate-camera --video`: an image folder
// (files sorted by name, timestamps at a fixed rate) or a video file, both read through
// FrameSource (io/image_folder_source, io/video_capture_source; io/open_frame_source for
// cameras).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/frame_source.h"
#include "io/image_io.h"  // ListImageFiles, ExpandImages

namespace handar {

// Every image file (.png .jpg .jpeg .bmp .tif .tiff) in `dir`, sorted by name; frame i
// at t = i / fps. InputError when the folder is missing or holds no image.
std::unique_ptr<FrameSource> OpenImageFolder(const std::string& dir, double fps = 30.0);

// A video file decoded by OpenCV; t from the container's timestamps. InputError when it
// cannot be opened.
std::unique_ptr<FrameSource> OpenVideoFile(const std::string& path);

// One of the two, whichever option was given; InputError when neither or both.
std::unique_ptr<FrameSource> OpenRecording(const std::string& images_dir, const std::string& video);

}  // namespace handar
