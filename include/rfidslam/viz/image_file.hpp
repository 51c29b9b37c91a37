// Image files written by viz: PNG or SVG chosen by the extension, always written atomically.
#pragma once

#include <filesystem>

namespace rfidslam::viz {

enum class ImageFormat { kPng, kSvg };

/// The format for a path's extension (.png or .svg, any case). Throws IoError otherwise.
ImageFormat image_format_of(const std::filesystem::path& path);

}  // namespace rfidslam::viz
