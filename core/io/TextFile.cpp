#include "core/io/TextFile.h"

#include "core/Error.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace rf {

CheckedFile::CheckedFile(const std::filesystem::path& file) : file_(file) {
    errno = 0;
    f_ = std::fopen(file.c_str(), "wb");
    if (!f_)
        fail("cannot create file", errno);
}

CheckedFile::~CheckedFile() {
    if (f_)
        std::fclose(f_);
}

void CheckedFile::fail(const char* what, int error) {
    if (f_) {
        std::fclose(f_);
        f_ = nullptr;
    }
    throw WriteError(file_.string() + ": " + what + ": " +
                   (error ? std::strerror(error) : "short write"));
}

void CheckedFile::write(const void* data, size_t size) {
    if (!f_)
        throw WriteError(file_.string() + ": write after close");
    errno = 0;
    if (size && std::fwrite(data, 1, size, f_) != size)
        fail("cannot write file", errno);
}

void CheckedFile::close() {
    if (!f_)
        return;
    errno = 0;
    if (std::fflush(f_) != 0)
        fail("cannot write file", errno);
    std::FILE* f = f_;
    f_ = nullptr;
    errno = 0;
    if (std::fclose(f) != 0)
        throw WriteError(file_.string() + ": cannot write file: " + std::strerror(errno));
}

void writeFileChecked(const std::filesystem::path& file, std::string_view content) {
    CheckedFile out(file);
    out.write(content);
    out.close();
}

std::string readFileBytes(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in.is_open() || (!in.good() && !in.eof()))
        throw RunError(file.string() + ": error: cannot be read");
    return bytes.str();
}

} // namespace rf
