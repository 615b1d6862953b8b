// file → mesh@object: reads OBJ, OFF, PLY and STL from one buffer into the mesh, every
// coordinate exact, and triangulates polygons.
#include "core/geometry/MeshIO.h"

#include "core/Error.h"
#include "core/geometry/Polygon.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <string_view>
#include <vector>

#if __has_include(<sys/mman.h>)
#include <sys/mman.h>
#endif

namespace rf {

namespace {

/// More vertices or faces than this is taken as a corrupt count, not a mesh to allocate.
constexpr long long kMaxCount = 1LL << 31;

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
    throw InputError(path + ": " + reason);
}
[[noreturn]] void failAt(const std::string& path, size_t line, const std::string& reason) {
    throw InputError(path + ":" + std::to_string(line) + ": " + reason);
}

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

struct FreeDeleter {
    void operator()(char* p) const { std::free(p); }
};
using Buffer = std::unique_ptr<char[], FreeDeleter>;

/// A buffer of `size` bytes. A large one is aligned to 2 MiB and asked for transparent huge
/// pages: the kernel then faults it in 2 MiB at a time instead of 4 KiB. Faulting in the
/// buffer and the mesh's arrays page by page was more than half the time of reading a large
/// OBJ on the (virtual) development machine.
Buffer allocateBuffer(size_t size) {
    constexpr size_t kHugePage = size_t(2) << 20;
    if (size >= 4 * kHugePage) {
        const size_t rounded = (size + kHugePage - 1) / kHugePage * kHugePage;
        if (void* p = std::aligned_alloc(kHugePage, rounded)) {
#ifdef MADV_HUGEPAGE
            ::madvise(p, rounded, MADV_HUGEPAGE); // only advice: failure changes nothing
#endif
            return Buffer(static_cast<char*>(p));
        }
    }
    Buffer buffer(static_cast<char*>(std::malloc(std::max<size_t>(size, 1))));
    if (!buffer)
        throw std::bad_alloc();
    return buffer;
}

/// Asks for transparent huge pages for the whole 2 MiB pages inside [p, p + bytes), before
/// they are first touched (a large vector's fresh capacity).
void adviseHugePages([[maybe_unused]] void* p, [[maybe_unused]] size_t bytes) {
#ifdef MADV_HUGEPAGE
    constexpr uintptr_t kHugePage = uintptr_t(2) << 20;
    const uintptr_t first = (reinterpret_cast<uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
    const uintptr_t last = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHugePage - 1);
    if (last > first)
        ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

/// The whole file, read with one fread into one buffer.
struct FileBytes {
    Buffer data;
    size_t size = 0;
    std::string_view text() const { return {data.get(), size}; }
};

FileBytes readWholeFile(const std::string& path) {
    std::error_code ec;
    const auto expected = std::filesystem::file_size(path, ec);
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                               &std::fclose);
    if (!file)
        fail(path, "cannot open the file for reading");
    FileBytes bytes;
    size_t capacity = ec ? 0 : size_t(expected);
    bytes.data = allocateBuffer(capacity);
    bytes.size = std::fread(bytes.data.get(), 1, capacity, file.get());
    // A file that grew since its size was taken is read on, in larger buffers.
    while (bytes.size == capacity && !std::ferror(file.get())) {
        const int next = std::fgetc(file.get());
        if (next == EOF)
            break;
        capacity = 2 * capacity + 4096;
        Buffer grown = allocateBuffer(capacity);
        std::memcpy(grown.get(), bytes.data.get(), bytes.size);
        bytes.data = std::move(grown);
        bytes.data[bytes.size++] = char(next);
        bytes.size +=
            std::fread(bytes.data.get() + bytes.size, 1, capacity - bytes.size, file.get());
    }
    if (std::ferror(file.get()))
        fail(path, "error while reading the file");
    return bytes;
}

// ---- words and numbers --------------------------------------------------------------------

/// The characters std::isspace takes in the C locale.
constexpr bool isSpace(char c) {
    return c == ' ' || static_cast<unsigned char>(c - '\t') < 5; // \t \n \v \f \r
}

/// Splits [p, end) at whitespace into `words` (cleared first); with `comments`, a '#' ends the
/// line. The views point into the file's buffer.
void splitWords(const char* p, const char* end, std::vector<std::string_view>& words,
                bool comments) {
    words.clear();
    for (;;) {
        while (p < end && isSpace(*p))
            ++p;
        if (p == end || (comments && *p == '#'))
            return;
        const char* start = p;
        while (p < end && !isSpace(*p) && !(comments && *p == '#'))
            ++p;
        words.emplace_back(start, size_t(p - start));
    }
}

/// Parses a whole word as a double, as strtod would (sign, decimal or hexadecimal, "inf" and
/// "nan", which the callers refuse), correctly rounded: std::from_chars; strtod only for a
/// value out of double's range (from_chars leaves it unset), which becomes ±inf or a
/// (sub)normal towards zero. nullopt when the word is not a number.
std::optional<double> parseNumber(std::string_view word) {
    const char* s = word.data();
    const char* last = s + word.size();
    if (s < last && *s == '+') { // from_chars takes no '+'
        ++s;
        if (s < last && (*s == '+' || *s == '-'))
            return std::nullopt;
    }
    if (s == last)
        return std::nullopt;
    const bool negative = *s == '-';
    const char* body = s + (negative ? 1 : 0);
    double value = 0.0;
    std::from_chars_result r{};
    if (last - body >= 2 && body[0] == '0' && (body[1] == 'x' || body[1] == 'X')) {
        const char* hex = body + 2; // from_chars reads hexadecimal without the "0x"
        if (hex == last || *hex == '+' || *hex == '-')
            return std::nullopt;
        r = std::from_chars(hex, last, value, std::chars_format::hex);
        if (negative)
            value = -value;
    } else {
        r = std::from_chars(s, last, value);
    }
    if (r.ptr != last)
        return std::nullopt;
    if (r.ec == std::errc::result_out_of_range) {
        const std::string copy(word);
        return std::strtod(copy.c_str(), nullptr);
    }
    if (r.ec != std::errc())
        return std::nullopt;
    return value;
}

/// Parses a whole word as a base-10 integer, as strtoll would; nullopt when it is not one or
/// does not fit.
std::optional<long long> parseInteger(std::string_view word) {
    const char* first = word.data();
    const char* last = first + word.size();
    if (first < last && *first == '+') {
        ++first;
        if (first < last && *first == '-')
            return std::nullopt;
    }
    long long value = 0;
    const auto r = std::from_chars(first, last, value);
    if (first == last || r.ec != std::errc() || r.ptr != last)
        return std::nullopt;
    return value;
}

std::string str(std::string_view word) { return std::string(word); }

/// Walks the file line by line ('\n'-terminated, as std::getline splits them).
class Lines {
public:
    explicit Lines(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
    /// The next line's words (comments cut with `comments`), or false at the end.
    bool next(std::vector<std::string_view>& words, bool comments) {
        if (p_ >= end_)
            return false;
        const void* found = std::memchr(p_, '\n', size_t(end_ - p_));
        const char* eol = found ? static_cast<const char*>(found) : end_;
        ++number_;
        splitWords(p_, eol, words, comments);
        p_ = eol == end_ ? end_ : eol + 1;
        return true;
    }
    /// The next line that has words, or false at the end.
    bool nextWithWords(std::vector<std::string_view>& words, bool comments) {
        while (next(words, comments))
            if (!words.empty())
                return true;
        return false;
    }
    size_t number() const { return number_; }

private:
    const char* p_;
    const char* end_;
    size_t number_ = 0;
};

// ---- the mesh being read ------------------------------------------------------------------

/// Vertices and faces exactly as the file has them, until finish() triangulates.
struct MeshBuilder {
    std::vector<Vec4> positions;
    std::vector<Vec3> colors;
    std::vector<uint32_t> corners;   ///< every face's vertex indices, faces in file order
    std::vector<uint32_t> faceSizes; ///< corners per face, once a face is not a triangle
    size_t faceCount = 0;
    bool trianglesOnly = true; ///< every face so far is a triangle (faceSizes is not kept)

    /// Reserves room for this many vertices and face corners (guesses: capacity that is never
    /// used costs address space only).
    void reserve(size_t vertices, size_t cornerCount) {
        positions.reserve(vertices);
        adviseHugePages(positions.data(), positions.capacity() * sizeof(Vec4));
        corners.reserve(cornerCount);
        adviseHugePages(corners.data(), corners.capacity() * sizeof(uint32_t));
    }
    void addCorner(long long index) {
        corners.push_back(index < 0 || index > std::numeric_limits<uint32_t>::max()
                              ? std::numeric_limits<uint32_t>::max()
                              : uint32_t(index));
    }
    /// Ends a face of `size` corners (the last `size` added).
    void endFace(size_t size) {
        if (size != 3 && trianglesOnly) {
            trianglesOnly = false;
            faceSizes.assign(faceCount, 3);
        }
        if (!trianglesOnly)
            faceSizes.push_back(uint32_t(size));
        ++faceCount;
    }
};

/// The length of the shortest cycle `ring` repeats: a face "1 2 3 4 1 2 3 4" goes round the
/// quad 1 2 3 4 twice.
size_t period(const std::vector<uint32_t>& ring) {
    const size_t n = ring.size();
    for (size_t p = 3; 2 * p <= n; ++p) {
        if (n % p != 0)
            continue;
        size_t i = p;
        while (i < n && ring[i] == ring[i - p])
            ++i;
        if (i == n)
            return p;
    }
    return n;
}

/// Triangles in face order: a triangle as it is, a polygon through PolygonTriangulator. A
/// vertex repeated in a row (cyclically) is taken once and a cycle listed several times over
/// once; a face left with fewer than 3 vertices is dropped as degenerate.
Mesh finish(const std::string& path, MeshBuilder& b) {
    std::vector<uint32_t> indices;
    if (b.trianglesOnly) {
        // Triangles only: the corners are the indices, less the degenerate triangles.
        size_t kept = 0;
        for (size_t at = 0; at < b.corners.size(); at += 3) {
            const uint32_t i = b.corners[at], j = b.corners[at + 1], k = b.corners[at + 2];
            if (i != j && j != k && k != i) {
                b.corners[kept++] = i;
                b.corners[kept++] = j;
                b.corners[kept++] = k;
            }
        }
        b.corners.resize(kept);
        indices = std::move(b.corners);
    } else {
        indices.reserve(b.corners.size() + b.corners.size() / 2);
        PolygonTriangulator triangulator;
        std::vector<uint32_t> ring;
        size_t at = 0;
        for (uint32_t size : b.faceSizes) {
            const uint32_t* face = b.corners.data() + at;
            at += size;
            ring.clear();
            for (uint32_t k = 0; k < size; ++k)
                if (ring.empty() || ring.back() != face[k])
                    ring.push_back(face[k]);
            while (ring.size() > 1 && ring.back() == ring.front())
                ring.pop_back();
            ring.resize(period(ring));
            triangulator.triangulate(b.positions, ring, indices);
        }
    }
    if (indices.empty())
        fail(path, "mesh has no faces");
    Mesh mesh;
    mesh.space = Space::Object;
    std::vector<uint32_t> faceIds(indices.size() / 3);
    for (size_t f = 0; f < faceIds.size(); ++f)
        faceIds[f] = uint32_t(f);
    mesh.positions = std::move(b.positions);
    if (!b.colors.empty())
        mesh.colors = std::move(b.colors);
    mesh.indices = std::move(indices);
    mesh.faceIds = std::move(faceIds);
    return mesh;
}

// ---- OBJ: v x y z [r g b], f with 1-based indices (negative = relative), a/b/c forms -------

/// Reads OBJ line by line. Plain "v x y z" and "f i j k ..." lines (positive indices, numbers
/// from_chars reads whole) take a fast path that scans the bytes once; any other line, and any
/// line the fast path does not accept as it is, goes through the general path, which splits it
/// into words and gives every error its message.
class ObjReader {
public:
    ObjReader(const std::string& path, std::string_view text)
        : path_(path), p_(text.data()), end_(text.data() + text.size()) {
        // Generous guesses (untouched capacity costs no memory): a "v" line of %.17g
        // coordinates is about 60 bytes, an "f" line about 20.
        b_.reserve(text.size() / 48, text.size() / 6);
    }

    Mesh read() {
        while (p_ < end_) {
            ++lineNo_;
            const char* line = p_;
            const char* q = p_;
            while (q < end_ && (*q == ' ' || *q == '\t'))
                ++q;
            if (end_ - q > 1 && (q[1] == ' ' || q[1] == '\t')) {
                if (q[0] == 'v' && fastVertex(q + 1))
                    continue;
                if (q[0] == 'f' && fastFace(q + 1))
                    continue;
            }
            const void* found = std::memchr(line, '\n', size_t(end_ - line));
            const char* eol = found ? static_cast<const char*>(found) : end_;
            generalLine(line, eol);
            p_ = eol == end_ ? end_ : eol + 1;
        }
        const long long vertexCount = static_cast<long long>(b_.positions.size());
        if (maxIndex_ > vertexCount)
            failAt(path_, maxIndexLine_,
                   "face index " + std::to_string(maxIndex_) + " is out of range (the file has " +
                       std::to_string(vertexCount) + " vertices)");
        if (coloured_ > 0 && coloured_ < b_.positions.size())
            failAt(path_, firstPlainLine_,
                   "vertex " + std::to_string(firstPlain_) + " has no colour, but vertex " +
                       std::to_string(firstColoured_) +
                       " has one: give every vertex a colour (v x y z r g b) or none");
        return finish(path_, b_);
    }

private:
    static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

    /// Moves past the end of the line that q is in (q at '\n', '#' or the end).
    void nextLine(const char* q) {
        if (q < end_ && *q == '#') {
            const void* found = std::memchr(q, '\n', size_t(end_ - q));
            q = found ? static_cast<const char*>(found) : end_;
        }
        p_ = q < end_ ? q + 1 : end_;
    }

    /// "v x y z" with three finite numbers and nothing else; false (nothing read) otherwise.
    bool fastVertex(const char* q) {
        double xyz[3];
        for (double& c : xyz) {
            while (q < end_ && blank(*q))
                ++q;
            const auto r = std::from_chars(q, end_, c);
            if (r.ec != std::errc() || (r.ptr < end_ && !isSpace(*r.ptr) && *r.ptr != '#') ||
                !std::isfinite(c))
                return false;
            q = r.ptr;
        }
        while (q < end_ && blank(*q))
            ++q;
        if (q < end_ && *q != '\n' && *q != '#')
            return false; // a weight or a colour follows
        addVertex(xyz, nullptr);
        nextLine(q);
        return true;
    }

    /// "f i j k ..." with at least three positive indices (each maybe followed by /vt/vn) and
    /// nothing else; false (nothing kept) otherwise.
    bool fastFace(const char* q) {
        const size_t first = b_.corners.size();
        long long lineMax = 0;
        for (;;) {
            while (q < end_ && blank(*q))
                ++q;
            if (q == end_ || *q == '\n' || *q == '#')
                break;
            if (*q < '1' || *q > '9') {
                b_.corners.resize(first);
                return false;
            }
            long long index = 0;
            int digits = 0;
            while (q < end_ && static_cast<unsigned char>(*q - '0') < 10 && digits < 11) {
                index = 10 * index + (*q++ - '0');
                ++digits;
            }
            if (q < end_ && *q == '/')
                while (q < end_ && !isSpace(*q) && *q != '#')
                    ++q;
            if ((q < end_ && !isSpace(*q) && *q != '#') || index > kMaxCount) {
                b_.corners.resize(first);
                return false;
            }
            lineMax = std::max(lineMax, index);
            b_.corners.push_back(uint32_t(index - 1));
        }
        const size_t size = b_.corners.size() - first;
        if (size < 3) {
            b_.corners.resize(first);
            return false;
        }
        if (lineMax > maxIndex_) {
            maxIndex_ = lineMax;
            maxIndexLine_ = lineNo_;
        }
        b_.endFace(size);
        nextLine(q);
        return true;
    }

    void addVertex(const double xyz[3], const Vec3* rgb) {
        const size_t vertex = b_.positions.size() + 1;
        if (vertex > size_t(kMaxCount))
            failAt(path_, lineNo_, "more than " + std::to_string(kMaxCount) + " vertices");
        b_.positions.emplace_back(xyz[0], xyz[1], xyz[2], 1.0);
        if (rgb) {
            if (coloured_++ == 0) {
                firstColoured_ = vertex;
                b_.colors.resize(vertex - 1);
            }
            b_.colors.push_back(*rgb);
            return;
        }
        if (firstPlain_ == 0) {
            firstPlain_ = vertex;
            firstPlainLine_ = lineNo_;
        }
        if (coloured_ > 0)
            b_.colors.emplace_back(0.0);
    }

    void generalLine(const char* line, const char* eol) {
        splitWords(line, eol, words_, true);
        if (words_.empty())
            return;
        if (words_[0] == "v")
            generalVertex();
        else if (words_[0] == "f")
            generalFace();
    }

    void generalVertex() {
        const auto& words = words_;
        const size_t vertex = b_.positions.size() + 1;
        if (words.size() < 4)
            failAt(path_, lineNo_,
                   "vertex " + std::to_string(vertex) + " needs 3 coordinates, got " +
                       std::to_string(words.size() - 1));
        double xyz[3];
        for (size_t k = 1; k <= 3; ++k) {
            const auto value = parseNumber(words[k]);
            if (!value)
                failAt(path_, lineNo_,
                       "vertex " + std::to_string(vertex) + ": coordinate '" + str(words[k]) +
                           "' is not a number");
            if (!std::isfinite(*value))
                failAt(path_, lineNo_,
                       "vertex " + std::to_string(vertex) + " has a non-finite coordinate (" +
                           str(words[k]) + ")");
            xyz[k - 1] = *value;
        }
        // "v x y z w" (a weight) carries no colour; "v x y z r g b" does.
        if (words.size() < 7) {
            addVertex(xyz, nullptr);
            return;
        }
        Vec3 rgb;
        for (size_t k = 4; k <= 6; ++k) {
            const auto value = parseNumber(words[k]);
            if (!value)
                failAt(path_, lineNo_,
                       "vertex " + std::to_string(vertex) + ": colour component '" + str(words[k]) +
                           "' is not a number");
            rgb[int(k - 4)] = *value;
        }
        if (!(rgb.x >= 0.0 && rgb.x <= 1.0 && rgb.y >= 0.0 && rgb.y <= 1.0 && rgb.z >= 0.0 &&
              rgb.z <= 1.0))
            failAt(path_, lineNo_,
                   "vertex " + std::to_string(vertex) + " has colour (" + str(words[4]) + ", " +
                       str(words[5]) + ", " + str(words[6]) + "): components must be in [0, 1]");
        addVertex(xyz, &rgb);
    }

    void generalFace() {
        const auto& words = words_;
        if (words.size() < 4)
            failAt(path_, lineNo_,
                   "face has " + std::to_string(words.size() - 1) + " vertices, needs at least 3");
        const long long vertexCount = static_cast<long long>(b_.positions.size());
        for (size_t k = 1; k < words.size(); ++k) {
            // "v", "v/vt", "v//vn", "v/vt/vn": the position index comes first.
            const auto index = parseInteger(words[k].substr(0, words[k].find('/')));
            if (!index)
                failAt(path_, lineNo_, "face index '" + str(words[k]) + "' is not an integer");
            if (*index == 0)
                failAt(path_, lineNo_, "face index 0 is invalid (OBJ indices start at 1)");
            if (*index < 0 && -*index > vertexCount)
                failAt(path_, lineNo_,
                       "relative face index " + std::to_string(*index) +
                           " points before the first vertex (" + std::to_string(vertexCount) +
                           " read so far)");
            if (*index > maxIndex_) {
                maxIndex_ = *index;
                maxIndexLine_ = lineNo_;
            }
            b_.addCorner(*index < 0 ? vertexCount + *index : *index - 1);
        }
        b_.endFace(words.size() - 1);
    }

    const std::string& path_;
    const char* p_;
    const char* end_;
    size_t lineNo_ = 0;
    MeshBuilder b_;
    std::vector<std::string_view> words_;
    long long maxIndex_ = 0; ///< the largest positive index, first seen on maxIndexLine_
    size_t maxIndexLine_ = 0;
    // Colours: how many vertices have one, and the first vertex with and without one.
    size_t coloured_ = 0, firstColoured_ = 0, firstPlain_ = 0, firstPlainLine_ = 0;
};

Mesh readObj(const std::string& path, std::string_view text) {
    return ObjReader(path, text).read();
}

// ---- OFF (text): header [ST][C][N][4]OFF, counts nv nf ne, nv vertex lines, nf face lines ----
Mesh readOff(const std::string& path, std::string_view text) {
    Lines lines(text);
    std::vector<std::string_view> words;
    if (!lines.nextWithWords(words, true))
        fail(path, "file is empty");
    const std::string header = str(words[0]);
    if (header.size() < 3 || header.compare(header.size() - 3, 3, "OFF") != 0)
        failAt(path, lines.number(), "not an OFF file (header '" + header + "')");
    if (header.find('n') != std::string::npos)
        failAt(path, lines.number(),
               "nOFF (vertices of any dimension) is not supported; convert the file to OFF, "
               "PLY or OBJ");
    for (const auto& w : words)
        if (w == "BINARY")
            failAt(path, lines.number(),
                   "binary OFF is not supported; convert the file to text OFF, PLY or OBJ");
    // 4OFF: homogeneous x y z w, read as (x/w, y/w, z/w). Colour (C), normal (N) and texture
    // (ST) columns follow the coordinates and are not read.
    const bool homogeneous = header.find('4') != std::string::npos;
    const size_t dims = homogeneous ? 4 : 3;
    words.erase(words.begin());
    if (words.empty() && !lines.nextWithWords(words, true))
        fail(path, "truncated: no vertex/face counts after the OFF header");
    if (words.size() < 2)
        failAt(path, lines.number(), "expected the counts 'vertices faces [edges]'");
    const auto nv = parseInteger(words[0]);
    const auto nf = parseInteger(words[1]);
    if (!nv || !nf || *nv < 0 || *nf < 0 || *nv > kMaxCount || *nf > kMaxCount)
        failAt(path, lines.number(),
               "invalid vertex/face counts '" + str(words[0]) + " " + str(words[1]) + "'");
    MeshBuilder b;
    // A count is only a claim: reserve no more than the file can hold.
    const auto size = static_cast<long long>(text.size());
    b.reserve(size_t(std::min(*nv, size / 6)), size_t(std::min(3 * *nf, size / 2)));
    for (long long i = 0; i < *nv; ++i) {
        if (!lines.nextWithWords(words, true))
            fail(path, "truncated: the header declares " + std::to_string(*nv) +
                           " vertices, the file ends after " + std::to_string(i));
        if (words.size() < dims)
            failAt(path, lines.number(),
                   "vertex " + std::to_string(i) + " needs " + std::to_string(dims) +
                       " coordinates");
        double xyzw[4] = {0.0, 0.0, 0.0, 1.0};
        for (size_t k = 0; k < dims; ++k) {
            const auto value = parseNumber(words[k]);
            if (!value)
                failAt(path, lines.number(),
                       "vertex " + std::to_string(i) + ": coordinate '" + str(words[k]) +
                           "' is not a number");
            if (!std::isfinite(*value))
                failAt(path, lines.number(),
                       "vertex " + std::to_string(i) + " has a non-finite coordinate (" +
                           str(words[k]) + ")");
            xyzw[k] = *value;
        }
        if (homogeneous && xyzw[3] != 1.0) {
            if (xyzw[3] == 0.0)
                failAt(path, lines.number(),
                       "vertex " + std::to_string(i) + " has w = 0 (a point at infinity)");
            for (int k = 0; k < 3; ++k) {
                xyzw[k] /= xyzw[3];
                if (!std::isfinite(xyzw[k]))
                    failAt(path, lines.number(),
                           "vertex " + std::to_string(i) + " has a non-finite coordinate (" +
                               str(words[size_t(k)]) + "/" + str(words[3]) + ")");
            }
        }
        b.positions.emplace_back(xyzw[0], xyzw[1], xyzw[2], 1.0);
    }
    for (long long f = 0; f < *nf; ++f) {
        if (!lines.nextWithWords(words, true))
            fail(path, "truncated: the header declares " + std::to_string(*nf) +
                           " faces, the file ends after " + std::to_string(f));
        const auto count = parseInteger(words[0]);
        if (!count || *count < 3)
            failAt(path, lines.number(),
                   "face " + std::to_string(f) + ": vertex count '" + str(words[0]) +
                       "' must be an integer ≥ 3");
        if (static_cast<long long>(words.size()) < 1 + *count)
            failAt(path, lines.number(),
                   "face " + std::to_string(f) + " declares " + str(words[0]) +
                       " vertices but lists " + std::to_string(words.size() - 1));
        for (long long k = 1; k <= *count; ++k) {
            const auto index = parseInteger(words[size_t(k)]);
            if (!index)
                failAt(path, lines.number(),
                       "face " + std::to_string(f) + ": index '" + str(words[size_t(k)]) +
                           "' is not an integer");
            if (*index < 0 || *index >= *nv)
                failAt(path, lines.number(),
                       "face " + std::to_string(f) + ": vertex index " + str(words[size_t(k)]) +
                           " is out of range [0, " + std::to_string(*nv) + ")");
            b.addCorner(*index);
        }
        b.endFace(size_t(*count));
    }
    return finish(path, b);
}

// ---- PLY: header, then every element record, ascii or binary -------------------------------
enum class PlyType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> plyType(std::string_view type) {
    if (type == "char" || type == "int8")
        return PlyType::Int8;
    if (type == "uchar" || type == "uint8")
        return PlyType::UInt8;
    if (type == "short" || type == "int16")
        return PlyType::Int16;
    if (type == "ushort" || type == "uint16")
        return PlyType::UInt16;
    if (type == "int" || type == "int32")
        return PlyType::Int32;
    if (type == "uint" || type == "uint32")
        return PlyType::UInt32;
    if (type == "float" || type == "float32")
        return PlyType::Float32;
    if (type == "double" || type == "float64")
        return PlyType::Float64;
    return std::nullopt;
}

size_t plyTypeSize(PlyType type) {
    switch (type) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
    }
    return 0;
}

bool isFloatType(PlyType type) { return type == PlyType::Float32 || type == PlyType::Float64; }

/// What a property is to the mesh.
enum class PlyRole : uint8_t { Other, X, Y, Z, Red, Green, Blue, Alpha, FaceIndices };

struct PlyProperty {
    std::string name;
    bool isList = false;
    PlyType countType = PlyType::UInt8;
    PlyType valueType = PlyType::Float32;
    PlyRole role = PlyRole::Other;
};
struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> properties;
};

/// Reads the values of the body one by one, ascii words or binary numbers of either byte order.
class PlyBody {
public:
    PlyBody(const std::string& path, std::string_view text, size_t offset, bool ascii,
            bool bigEndian)
        : path_(path), p_(text.data() + offset), end_(text.data() + text.size()), ascii_(ascii),
          swap_(bigEndian != (std::endian::native == std::endian::big)) {}

    /// Next value of `type`, as a double: exact for every type of PLY (a float is widened, an
    /// integer fits). `element` and `record` name the record for messages.
    double read(PlyType type, const PlyElement& element, long long record) {
        if (ascii_) {
            while (p_ < end_ && isSpace(*p_))
                ++p_;
            const char* start = p_;
            while (p_ < end_ && !isSpace(*p_))
                ++p_;
            if (start == p_)
                fail(path_, "truncated: the file ends inside " + what(element, record));
            const std::string_view word(start, size_t(p_ - start));
            const auto value = parseNumber(word);
            if (!value)
                fail(path_, what(element, record) + ": '" + str(word) + "' is not a number");
            return *value;
        }
        const size_t size = plyTypeSize(type);
        if (size_t(end_ - p_) < size)
            fail(path_, "truncated: the file ends inside " + what(element, record));
        unsigned char bytes[8];
        std::memcpy(bytes, p_, size);
        p_ += size;
        if (swap_)
            std::reverse(bytes, bytes + size);
        switch (type) {
        case PlyType::Int8: return as<int8_t>(bytes);
        case PlyType::UInt8: return as<uint8_t>(bytes);
        case PlyType::Int16: return as<int16_t>(bytes);
        case PlyType::UInt16: return as<uint16_t>(bytes);
        case PlyType::Int32: return as<int32_t>(bytes);
        case PlyType::UInt32: return as<uint32_t>(bytes);
        case PlyType::Float32: return as<float>(bytes);
        case PlyType::Float64: return as<double>(bytes);
        }
        return 0.0;
    }
    /// Bytes (binary) or characters (ascii) left: bounds what the rest can hold.
    size_t remaining() const { return size_t(end_ - p_); }

private:
    template <class T> static double as(const unsigned char* bytes) {
        T value;
        std::memcpy(&value, bytes, sizeof value);
        return double(value);
    }
    static std::string what(const PlyElement& element, long long record) {
        return element.name + " " + std::to_string(record);
    }

    const std::string& path_;
    const char* p_;
    const char* end_;
    bool ascii_;
    bool swap_;
};

/// The fewest bytes a record of `e` takes: a digit and a space per ascii value, the sizes of
/// the values (and list counts) in binary.
size_t minRecordSize(const PlyElement& e, bool ascii) {
    size_t size = 0;
    for (const auto& p : e.properties)
        size += ascii ? 2 : plyTypeSize(p.isList ? p.countType : p.valueType);
    return std::max<size_t>(1, size);
}

constexpr std::pair<std::string_view, PlyRole> kVertexRoles[] = {
    {"x", PlyRole::X},        {"y", PlyRole::Y},         {"z", PlyRole::Z},
    {"red", PlyRole::Red},    {"green", PlyRole::Green}, {"blue", PlyRole::Blue},
    {"alpha", PlyRole::Alpha}};

Mesh readPly(const std::string& path, std::string_view text) {
    size_t pos = 0;
    size_t lineNo = 0;
    auto nextLine = [&](std::string_view& out) {
        if (pos >= text.size())
            return false;
        size_t end = text.find('\n', pos);
        if (end == std::string_view::npos)
            end = text.size();
        out = text.substr(pos, end - pos);
        if (!out.empty() && out.back() == '\r')
            out.remove_suffix(1);
        pos = end + 1;
        ++lineNo;
        return true;
    };
    std::string_view line;
    if (!nextLine(line) || line != "ply")
        fail(path, "not a PLY file (the first line must be 'ply')");
    std::string_view format;
    std::vector<PlyElement> elements;
    std::vector<std::string_view> words;
    bool ended = false;
    while (nextLine(line)) {
        splitWords(line.data(), line.data() + line.size(), words, false);
        if (words.empty() || words[0] == "comment" || words[0] == "obj_info")
            continue;
        if (words[0] == "end_header") {
            ended = true;
            break;
        }
        if (words[0] == "format") {
            if (words.size() != 3 || !parseNumber(words[2]))
                failAt(path, lineNo,
                       "malformed format line '" + str(line) +
                           "' (expected 'format ascii|binary_little_endian|"
                           "binary_big_endian 1.0')");
            format = words[1];
        } else if (words[0] == "element") {
            if (words.size() != 3)
                failAt(path, lineNo, "malformed element line '" + str(line) + "'");
            const auto count = parseInteger(words[2]);
            if (!count || *count < 0 || *count > kMaxCount)
                failAt(path, lineNo, "invalid element count '" + str(words[2]) + "'");
            for (const auto& e : elements)
                if (e.name == words[1] && (e.name == "vertex" || e.name == "face"))
                    failAt(path, lineNo, "a second '" + e.name + "' element");
            elements.push_back({str(words[1]), *count, {}});
        } else if (words[0] == "property") {
            if (elements.empty())
                failAt(path, lineNo, "property before any element");
            PlyProperty p;
            if (words.size() == 5 && words[1] == "list") {
                const auto countType = plyType(words[2]);
                const auto valueType = plyType(words[3]);
                if (!countType || !valueType)
                    failAt(path, lineNo, "unknown property type in '" + str(line) + "'");
                p = {str(words[4]), true, *countType, *valueType, PlyRole::Other};
            } else if (words.size() == 3) {
                const auto valueType = plyType(words[1]);
                if (!valueType)
                    failAt(path, lineNo, "unknown property type '" + str(words[1]) + "'");
                p = {str(words[2]), false, PlyType::UInt8, *valueType, PlyRole::Other};
            } else {
                failAt(path, lineNo, "malformed property line '" + str(line) + "'");
            }
            elements.back().properties.push_back(p);
        }
        // Any other header line (some exporters write free text) is ignored.
    }
    if (!ended)
        fail(path, "truncated: no 'end_header' line");
    const bool ascii = format == "ascii";
    const bool bigEndian = format == "binary_big_endian";
    if (!ascii && !bigEndian && format != "binary_little_endian")
        fail(path, "unknown PLY format '" + str(format) + "'");

    long long vertexCount = 0;
    bool hasColour = false;
    for (auto& e : elements) {
        if (e.name == "vertex") {
            vertexCount = e.count;
            int found[3] = {0, 0, 0}, colours = 0;
            for (auto& p : e.properties) {
                if (p.isList)
                    continue;
                for (const auto& [name, role] : kVertexRoles)
                    if (p.name == name)
                        p.role = role;
                if (p.role == PlyRole::X || p.role == PlyRole::Y || p.role == PlyRole::Z)
                    ++found[int(p.role) - int(PlyRole::X)];
                if (p.role == PlyRole::Red || p.role == PlyRole::Green || p.role == PlyRole::Blue)
                    ++colours;
            }
            for (int k = 0; k < 3; ++k)
                if (found[k] != 1)
                    fail(path, std::string("the vertex element needs one property '") +
                                   char('x' + k) + "', it has " + std::to_string(found[k]));
            hasColour = colours == 3;
        } else if (e.name == "face") {
            for (auto& p : e.properties)
                if (p.isList && (p.name == "vertex_indices" || p.name == "vertex_index"))
                    p.role = PlyRole::FaceIndices;
        }
    }

    MeshBuilder b;
    PlyBody body(path, text, pos, ascii, bigEndian);
    for (const auto& e : elements) {
        const bool isVertex = e.name == "vertex";
        if (isVertex) {
            // A count is only a claim: reserve no more than the rest of the file can hold.
            const size_t fits = body.remaining() / minRecordSize(e, ascii);
            long long faces = 0;
            for (const auto& f : elements)
                if (f.name == "face")
                    faces = f.count;
            b.reserve(std::min(size_t(e.count), fits),
                      std::min(3 * size_t(faces), body.remaining() / 2));
            if (hasColour)
                b.colors.reserve(std::min(size_t(e.count), fits));
        }
        for (long long i = 0; i < e.count; ++i) {
            Vec4 position(0.0, 0.0, 0.0, 1.0);
            Vec3 rgb(0.0);
            for (const auto& p : e.properties) {
                if (!p.isList) {
                    const double value = body.read(p.valueType, e, i);
                    switch (p.role) {
                    case PlyRole::X:
                    case PlyRole::Y:
                    case PlyRole::Z:
                        if (!std::isfinite(value))
                            fail(path, "vertex " + std::to_string(i) +
                                           " has a non-finite coordinate (" + p.name + ")");
                        position[int(p.role) - int(PlyRole::X)] = value;
                        break;
                    case PlyRole::Red:
                    case PlyRole::Green:
                    case PlyRole::Blue:
                    case PlyRole::Alpha:
                        // Float colours are fractions as written; integer ones bytes b → b/255.
                        if (isFloatType(p.valueType)) {
                            if (!(value >= 0.0 && value <= 1.0))
                                fail(path, "vertex " + std::to_string(i) +
                                               " has colour component " + p.name + " = " +
                                               std::to_string(value) +
                                               ": components must be in [0, 1]");
                            if (p.role != PlyRole::Alpha)
                                rgb[int(p.role) - int(PlyRole::Red)] = value;
                        } else if (p.role != PlyRole::Alpha) {
                            if (!(value >= 0.0 && value <= 255.0) || value != std::floor(value))
                                fail(path, "vertex " + std::to_string(i) +
                                               " has colour component " + p.name + " = " +
                                               std::to_string(value) +
                                               ": integer components must be in 0..255");
                            rgb[int(p.role) - int(PlyRole::Red)] = value / 255.0;
                        }
                        break;
                    default: break;
                    }
                    continue;
                }
                const double count = body.read(p.countType, e, i);
                if (!(count >= 0) || count != std::floor(count) || count > 1e6)
                    fail(path, e.name + " " + std::to_string(i) + ": invalid list length");
                const bool indices = p.role == PlyRole::FaceIndices;
                if (indices && count < 3)
                    fail(path, "face " + std::to_string(i) + " has " + std::to_string(long(count)) +
                                   " vertices, needs at least 3");
                for (long k = 0; k < long(count); ++k) {
                    const double value = body.read(p.valueType, e, i);
                    if (!indices)
                        continue;
                    if (!(value >= 0) || value >= double(vertexCount) || value != std::floor(value))
                        fail(path, "face " + std::to_string(i) + ": vertex index " +
                                       std::to_string(value) + " is out of range [0, " +
                                       std::to_string(vertexCount) + ")");
                    b.addCorner(static_cast<long long>(value));
                }
                if (indices)
                    b.endFace(size_t(count));
            }
            if (isVertex) {
                b.positions.push_back(position);
                if (hasColour)
                    b.colors.push_back(rgb);
            }
        }
    }
    return finish(path, b);
}

// ---- STL: binary is 80 + 4 + 50·n bytes; ascii is solid / facet / vertex x y z ------------

/// Numbers STL corners by first appearance, one vertex per point: corners whose three
/// coordinates are equal (== on doubles, so −0 and +0 are one point) are one vertex.
class VertexWelder {
public:
    explicit VertexWelder(size_t expectedVertices) {
        size_t capacity = 16;
        while (capacity < 2 * expectedVertices)
            capacity *= 2;
        slots_.assign(capacity, 0);
    }
    /// The vertex at (x, y, z), appended to `positions` when it is new.
    uint32_t add(double x, double y, double z, std::vector<Vec4>& positions) {
        if (2 * (positions.size() + 1) > slots_.size())
            grow(positions);
        for (size_t i = hash(x, y, z) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
            const uint32_t slot = slots_[i];
            if (slot == 0) {
                positions.emplace_back(x, y, z, 1.0);
                slots_[i] = uint32_t(positions.size());
                return uint32_t(positions.size() - 1);
            }
            const Vec4& p = positions[slot - 1];
            if (p.x == x && p.y == y && p.z == z)
                return slot - 1;
        }
    }

private:
    static uint64_t bits(double v) { return std::bit_cast<uint64_t>(v == 0.0 ? 0.0 : v); }
    static size_t hash(double x, double y, double z) {
        uint64_t h = bits(x) * 0x9E3779B97F4A7C15ULL;
        h = (h ^ (h >> 29) ^ bits(y)) * 0xBF58476D1CE4E5B9ULL;
        h = (h ^ (h >> 31) ^ bits(z)) * 0x94D049BB133111EBULL;
        return size_t(h ^ (h >> 32));
    }
    void grow(const std::vector<Vec4>& positions) {
        slots_.assign(2 * slots_.size(), 0);
        for (size_t v = 0; v < positions.size(); ++v) {
            const Vec4& p = positions[v];
            size_t i = hash(p.x, p.y, p.z) & (slots_.size() - 1);
            while (slots_[i] != 0)
                i = (i + 1) & (slots_.size() - 1);
            slots_[i] = uint32_t(v + 1);
        }
    }

    std::vector<uint32_t> slots_; ///< vertex index + 1; 0 = empty
};

Mesh readStl(const std::string& path, std::string_view text) {
    MeshBuilder b;
    if (text.size() >= 84) {
        uint32_t n = 0;
        std::memcpy(&n, text.data() + 80, 4); // little endian by definition of the format
        if constexpr (std::endian::native == std::endian::big)
            n = __builtin_bswap32(n);
        if (84 + 50 * uint64_t(n) == text.size()) {
            if (n == 0)
                fail(path, "mesh has no faces (binary STL with 0 triangles)");
            VertexWelder welder(n / 2);
            b.reserve(n / 2 + 3, 3 * size_t(n));
            for (uint32_t t = 0; t < n; ++t) {
                // Each record: normal (3 floats), 3 corners (3 floats each), 2 attribute bytes.
                const char* record = text.data() + 84 + 50 * size_t(t);
                for (int k = 0; k < 3; ++k) {
                    float xyz[3];
                    std::memcpy(xyz, record + 12 + 12 * k, 12);
                    if constexpr (std::endian::native == std::endian::big)
                        for (float& c : xyz)
                            c = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<uint32_t>(c)));
                    if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
                        fail(path, "triangle " + std::to_string(t) +
                                       " has a non-finite vertex coordinate");
                    b.corners.push_back(welder.add(xyz[0], xyz[1], xyz[2], b.positions));
                }
            }
            b.faceCount = n;
            return finish(path, b);
        }
    }
    if (text.compare(0, 5, "solid") != 0) {
        if (text.size() >= 84) {
            uint32_t n = 0;
            std::memcpy(&n, text.data() + 80, 4);
            fail(path, "truncated or corrupt binary STL: the header declares " + std::to_string(n) +
                           " triangles (" + std::to_string(84 + 50 * uint64_t(n)) +
                           " bytes), the file has " + std::to_string(text.size()) + " bytes");
        }
        fail(path, "not an STL file (neither 'solid' text nor a binary header)");
    }
    Lines lines(text);
    std::vector<std::string_view> words;
    size_t facets = 0, vertices = 0;
    VertexWelder welder(text.size() / 256);
    while (lines.next(words, false)) {
        if (words.empty())
            continue;
        if (words[0] == "facet")
            ++facets;
        if (words[0] == "vertex") {
            if (words.size() < 4)
                failAt(path, lines.number(), "vertex needs 3 coordinates");
            double xyz[3];
            for (size_t k = 1; k <= 3; ++k) {
                const auto value = parseNumber(words[k]);
                if (!value)
                    failAt(path, lines.number(),
                           "coordinate '" + str(words[k]) + "' is not a number");
                if (!std::isfinite(*value))
                    failAt(path, lines.number(),
                           "vertex has a non-finite coordinate (" + str(words[k]) + ")");
                xyz[k - 1] = *value;
            }
            b.corners.push_back(welder.add(xyz[0], xyz[1], xyz[2], b.positions));
            ++vertices;
        }
    }
    if (facets == 0)
        fail(path, "mesh has no faces (no 'facet' in the STL text)");
    if (vertices != 3 * facets)
        fail(path, "malformed STL: " + std::to_string(facets) + " facets but " +
                       std::to_string(vertices) + " vertices (truncated?)");
    // The corners of facet f are vertex lines 3f, 3f + 1, 3f + 2.
    b.faceCount = facets;
    return finish(path, b);
}

} // namespace

namespace {

/// "UTF-16 little endian" and so on when `bytes` look like UTF-16 or UTF-32 text: a byte-order
/// mark, or (for the formats that are text only) the zero bytes of ASCII stored as UTF-16 in
/// the first line. Empty when they do not.
std::string wideTextEncoding(std::string_view bytes, bool textOnly) {
    const auto starts = [&](std::initializer_list<unsigned char> mark) {
        if (bytes.size() < mark.size())
            return false;
        size_t i = 0;
        for (unsigned char m : mark)
            if ((unsigned char)bytes[i++] != m)
                return false;
        return true;
    };
    if (starts({0xFF, 0xFE, 0x00, 0x00}))
        return "UTF-32 little endian";
    if (starts({0x00, 0x00, 0xFE, 0xFF}))
        return "UTF-32 big endian";
    if (starts({0xFF, 0xFE}))
        return "UTF-16 little endian";
    if (starts({0xFE, 0xFF}))
        return "UTF-16 big endian";
    if (!textOnly || bytes.size() < 8)
        return {};
    // No mark: ASCII as UTF-16 has a zero byte at every odd (little endian) or even offset.
    const size_t n = std::min<size_t>(bytes.size() & ~size_t(1), 64);
    size_t zeroOdd = 0, zeroEven = 0;
    for (size_t i = 0; i < n; ++i)
        (i % 2 ? zeroOdd : zeroEven) += bytes[i] == '\0';
    if (zeroOdd == n / 2 && zeroEven == 0)
        return "UTF-16 little endian";
    if (zeroEven == n / 2 && zeroOdd == 0)
        return "UTF-16 big endian";
    return {};
}

} // namespace

Mesh readMeshFile(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec))
        fail(path, "file not found");
    if (!fs::is_regular_file(path, ec))
        fail(path, "not a regular file");
    const std::string ext = lowerExtension(path);
    if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl")
        fail(path, "unknown mesh format '" + ext + "' (expected .obj, .off, .ply or .stl)");

    const FileBytes bytes = readWholeFile(path);
    if (bytes.size == 0)
        fail(path, "file is empty");
    // A binary STL's 80-byte header may hold anything: only its text form is checked.
    const bool binaryStl = ext == ".stl" && bytes.text().substr(0, 5) != "solid" &&
                           bytes.text().substr(0, 8) != "\xEF\xBB\xBFsolid";
    if (!binaryStl)
        if (const std::string wide = wideTextEncoding(bytes.text(), ext == ".obj" || ext == ".off");
            !wide.empty())
            fail(path, "the file is " + wide +
                           " text; mesh files are read as ASCII or UTF-8: "
                           "save it in one of those");
    // A UTF-8 byte-order mark (some editors write one) is not part of the first line.
    std::string_view text = bytes.text();
    if (!binaryStl && text.substr(0, 3) == "\xEF\xBB\xBF")
        text.remove_prefix(3);
    if (ext == ".obj")
        return readObj(path, text);
    if (ext == ".off")
        return readOff(path, text);
    if (ext == ".ply")
        return readPly(path, text);
    return readStl(path, text);
}

} // namespace rf
