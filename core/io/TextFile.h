// Whole files written and checked: the data reached the file system, or an error says why.
#pragma once

#include <filesystem>
#include <string_view>

namespace rf {

/// Writes `content` to `file` (replacing it), flushes and closes it, and checks every step:
/// a short write, a failed flush or close (disk full, quota, permissions) throws RunError
/// naming the file and the system's reason ("No space left on device").
void writeFileChecked(const std::filesystem::path& file, std::string_view content);

} // namespace rf
