#include "core/io/TextFile.h"

#include "core/Error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rf {

void writeFileChecked(const std::filesystem::path& file, std::string_view content) {
    auto fail = [&](const char* what) {
        throw RunError(file.string() + ": " + what + ": " + std::strerror(errno));
    };
    errno = 0;
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (!f)
        fail("cannot create file");
    const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    const bool flushed = written && std::fflush(f) == 0;
    const int savedErrno = errno;
    const bool closed = std::fclose(f) == 0;
    if (!written || !flushed) {
        errno = savedErrno;
        fail("cannot write file");
    }
    if (!closed)
        fail("cannot write file");
}

} // namespace rf
