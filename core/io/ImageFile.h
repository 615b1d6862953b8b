// Texture images from files: PNG (libpng) and JPEG (libjpeg-turbo), told apart by their bytes.
#pragma once

#include "core/Values.h"

#include <filesystem>

namespace rf {

/// Reads a baseline or progressive JPEG (greyscale, YCbCr or RGB; CMYK is refused) as RGBA8,
/// alpha 255. A missing or broken file throws InputError naming it and libjpeg's reason.
Image readJpeg(const std::filesystem::path& file);

/// Reads a PNG or a JPEG as RGBA8, whichever the file's first bytes say it is (not its
/// extension). Anything else throws InputError naming the file and the formats it reads.
Image readImage(const std::filesystem::path& file);

} // namespace rf
