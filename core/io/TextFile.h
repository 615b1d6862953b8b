// Whole files written and checked: the data reached the file system, or an error says why.
// Every file RasterFlow writes goes through CheckedFile (or writeFileChecked, its one-shot
// form), so a full disk, a quota, RLIMIT_FSIZE or a permission never passes for a written file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace rf {

/// @brief A file being written: each write, the flush and the close are checked, and the first
/// failure throws WriteError (a RunError) naming the file and the system's reason ("No space left on device",
/// "File too large", "Permission denied"). A file not closed by close() is closed unchecked
/// on destruction (the caller's error path: the staging folder holding it is then removed).
class CheckedFile {
public:
    /// Creates (or truncates) `file`; a file that cannot be created throws RunError.
    explicit CheckedFile(const std::filesystem::path& file);
    ~CheckedFile();
    CheckedFile(const CheckedFile&) = delete;
    CheckedFile& operator=(const CheckedFile&) = delete;

    void write(const void* data, size_t size);
    void write(std::string_view text) { write(text.data(), text.size()); }
    /// Flushes and closes; the file is complete on the disk only when this returns.
    void close();

    const std::filesystem::path& path() const { return file_; }

private:
    [[noreturn]] void fail(const char* what, int error);

    std::filesystem::path file_;
    std::FILE* f_ = nullptr;
};

/// Writes `content` to `file` (replacing it) through a CheckedFile.
void writeFileChecked(const std::filesystem::path& file, std::string_view content);

/// The bytes of `file`, read back whole; throws RunError naming it when it cannot be opened or
/// read.
std::string readFileBytes(const std::filesystem::path& file);

} // namespace rf
