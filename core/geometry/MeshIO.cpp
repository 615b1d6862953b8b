// file → mesh@object: reads OBJ, OFF, PLY and STL from one buffer into the mesh, every
// coordinate exact, and triangulates polygons.
#include "core/geometry/MeshIO.h"

#include "core/Error.h"
#include "core/geometry/Polygon.h"

#include <algorithm>
#include <array>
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
#include <tuple>
#include <string_view>
#include <unordered_map>
#include <utility>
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
class TextLines {
public:
    explicit TextLines(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}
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

/// A file name as a material library writes it, as a path here: '\\' (Windows) as '/', and a
/// leading "./" dropped.
std::filesystem::path materialPath(std::string name) {
    std::replace(name.begin(), name.end(), '\\', '/');
    while (name.size() > 2 && name[0] == '.' && name[1] == '/')
        name.erase(0, 2);
    return std::filesystem::path(name);
}

// ---- the mesh being read ------------------------------------------------------------------

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

/// Vertices, faces, lines and points exactly as the file has them, until finish() triangulates.
struct MeshBuilder {
    std::vector<Vec4> positions;
    std::vector<Vec3> colors;
    std::vector<Vec3> normals;       ///< per vertex (PLY), or per vertex once the OBJ is split
    std::vector<Vec2> texcoords;     ///< likewise
    std::vector<uint32_t> corners;   ///< every face's vertex indices, faces in file order
    std::vector<uint32_t> faceSizes; ///< corners per face, once a face is not a triangle
    size_t faceCount = 0;
    bool trianglesOnly = true; ///< every face so far is a triangle (faceSizes is not kept)
    // OBJ: the vn and vt lists, and per corner its vn and vt index (kNone: none); the corner
    // arrays stay empty while no corner names one.
    std::vector<Vec3> objNormals;
    std::vector<Vec2> objTexcoords;
    std::vector<uint32_t> cornerNormals, cornerTexcoords;
    /// Vertices splitCornerTuples appended: the file vertex each one is a copy of.
    std::vector<uint32_t> origin;
    size_t fileVertices = 0; ///< vertices the file lists (set by splitCornerTuples)
    // Line and point elements: two vertex indices per segment, one per point.
    std::vector<uint32_t> segments;
    std::vector<uint32_t> points;
    size_t lineElements = 0;
    bool plyWithoutFaces = false; ///< a PLY file with vertices and no face element (or 0 faces)
    // OBJ materials: the libraries mtllib names (as written, with their line), the names usemtl
    // gives (in order of first use), and per face the index of its name (kNone: before any
    // usemtl); faceNames stays empty while no face has a name.
    std::vector<std::pair<std::string, size_t>> libraries;
    std::vector<std::string> materialNames;
    std::vector<uint32_t> faceNames;
    uint32_t currentName = kNone;
    /// Once the names are resolved (resolveMaterials): [0] the source's own material, then one
    /// per name a library defines; per face the index into it. Both empty for one material.
    std::vector<Material> materials;
    std::vector<uint32_t> faceMaterials;
    std::vector<std::string> notes; ///< what the reader let pass, for the source to report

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
    /// The vt and vn index (0-based, kNone for none) of the corner added last.
    void addCornerAttributes(uint32_t texcoord, uint32_t normal) {
        for (auto [array, index] :
             {std::pair{&cornerTexcoords, texcoord}, {&cornerNormals, normal}}) {
            const bool first = index != kNone && array->empty();
            if (first) // the corners before this one name none
                array->assign(corners.size() - 1, kNone);
            if (first || !array->empty())
                array->push_back(index);
        }
    }
    /// Forgets the corners from `first` on (a line the fast path gave up on).
    void dropCorners(size_t first) {
        corners.resize(first);
        for (auto* array : {&cornerTexcoords, &cornerNormals})
            if (array->size() > first)
                array->resize(first);
    }
    /// Ends a face of `size` corners (the last `size` added).
    void endFace(size_t size) {
        if (size != 3 && trianglesOnly) {
            trianglesOnly = false;
            faceSizes.assign(faceCount, 3);
        }
        if (!trianglesOnly)
            faceSizes.push_back(uint32_t(size));
        if (currentName != kNone) { // from the first usemtl on (the faces before: none)
            faceNames.resize(faceCount, kNone);
            faceNames.push_back(currentName);
        }
        ++faceCount;
    }
    /// The file vertex vertex i is at (i itself, or the one a copy was made of).
    uint32_t pointOf(uint32_t i) const {
        return i >= fileVertices && i - fileVertices < origin.size() ? origin[i - fileVertices] : i;
    }
};

/// One vertex per distinct (v, vt, vn) of the OBJ's face corners. Vertex v keeps its index with
/// the vt and vn of its first corner; each further tuple of v becomes a new vertex, appended in
/// order of first appearance, with v's position and colour. A vertex no corner uses gets normal
/// (0, 0, 0) and texcoord (0, 0). Nothing changes when no corner names a vt or vn.
void splitCornerTuples(const std::string& path, MeshBuilder& b) {
    const size_t nv = b.positions.size();
    b.fileVertices = nv;
    const bool hasT = !b.cornerTexcoords.empty(), hasN = !b.cornerNormals.empty();
    if (!hasT && !hasN)
        return;
    struct Tuple {
        uint32_t v, t, n;
        bool operator==(const Tuple&) const = default;
    };
    struct TupleHash {
        size_t operator()(const Tuple& k) const {
            uint64_t h = (uint64_t(k.v) * 0x9E3779B97F4A7C15ULL) ^ (uint64_t(k.t) << 32 | k.n);
            h = (h ^ (h >> 31)) * 0xBF58476D1CE4E5B9ULL;
            return size_t(h ^ (h >> 29));
        }
    };
    std::vector<uint64_t> first(nv, ~uint64_t(0)); // (t << 32 | n) of v's first corner
    std::unordered_map<Tuple, uint32_t, TupleHash> copies;
    std::vector<uint32_t> tOf, nOf; // of every vertex, kNone where no corner gives one
    tOf.assign(nv, kNone);
    nOf.assign(nv, kNone);
    for (size_t c = 0; c < b.corners.size(); ++c) {
        const uint32_t v = b.corners[c];
        const uint32_t t = hasT ? b.cornerTexcoords[c] : kNone;
        const uint32_t n = hasN ? b.cornerNormals[c] : kNone;
        const uint64_t key = uint64_t(t) << 32 | n;
        if (first[v] == ~uint64_t(0)) {
            first[v] = key;
            tOf[v] = t;
            nOf[v] = n;
            continue;
        }
        if (first[v] == key)
            continue;
        const auto [it, added] = copies.try_emplace({v, t, n}, uint32_t(nv + b.origin.size()));
        if (added) {
            if (nv + b.origin.size() >= size_t(kNone))
                fail(path, "more than 2^32 vertices after splitting the (v, vt, vn) corners");
            b.origin.push_back(v);
            tOf.push_back(t);
            nOf.push_back(n);
        }
        b.corners[c] = it->second;
    }
    const size_t total = nv + b.origin.size();
    b.positions.reserve(total);
    for (uint32_t v : b.origin)
        b.positions.push_back(b.positions[v]);
    if (!b.colors.empty())
        for (uint32_t v : b.origin)
            b.colors.push_back(b.colors[v]);
    if (hasN) {
        b.normals.resize(total);
        for (size_t i = 0; i < total; ++i)
            b.normals[i] = nOf[i] == kNone ? Vec3(0.0) : b.objNormals[nOf[i]];
    }
    if (hasT) {
        b.texcoords.resize(total);
        for (size_t i = 0; i < total; ++i)
            b.texcoords[i] = tOf[i] == kNone ? Vec2(0.0) : b.objTexcoords[tOf[i]];
    }
}

/// The length of the shortest cycle `ring` repeats (`same` compares two vertices): a face
/// "1 2 3 4 1 2 3 4" goes round the quad 1 2 3 4 twice.
template <class Same> size_t period(const std::vector<uint32_t>& ring, Same same) {
    const size_t n = ring.size();
    for (size_t p = 3; 2 * p <= n; ++p) {
        if (n % p != 0)
            continue;
        size_t i = p;
        while (i < n && same(ring[i], ring[i - p]))
            ++i;
        if (i == n)
            return p;
    }
    return n;
}

/// Why a file gives no mesh, and which source reads what it does hold.
[[noreturn]] void failNoFaces(const std::string& path, const MeshBuilder& b) {
    if (b.faceCount > 0)
        fail(path, "mesh has no faces (each of its " + std::to_string(b.faceCount) +
                       " faces is degenerate: fewer than 3 different vertices)");
    if (!b.segments.empty())
        fail(path, "mesh has no faces, only line elements (" +
                       std::to_string(b.segments.size() / 2) +
                       " segments): read the file with source.lines");
    if (!b.points.empty())
        fail(path, "mesh has no faces, only point elements (" + std::to_string(b.points.size()) +
                       " points): read the file with source.points");
    if (b.plyWithoutFaces && !b.positions.empty())
        fail(path, "mesh has no faces: the file is a point cloud of " +
                       std::to_string(b.positions.size()) +
                       " vertices: read it with source.points");
    if (!b.positions.empty())
        fail(path, "mesh has no faces, only " + std::to_string(b.positions.size()) +
                       " vertices (source.points reads them as points)");
    fail(path, "mesh has no faces");
}

/// Triangles in face order: a triangle as it is, a polygon through PolygonTriangulator. A
/// vertex repeated in a row (cyclically) is taken once and a cycle listed several times over
/// once; a face left with fewer than 3 vertices is dropped as degenerate. Vertices are compared
/// as the file's (two (v, vt, vn) vertices of one v are one vertex here).
Mesh finish(const std::string& path, MeshBuilder& b) {
    splitCornerTuples(path, b);
    const auto same = [&b](uint32_t i, uint32_t j) { return b.pointOf(i) == b.pointOf(j); };
    std::vector<uint32_t> indices;
    std::vector<uint32_t> triangleMaterials; // per triangle, when the faces have materials
    if (b.trianglesOnly) {
        // Triangles only: the corners are the indices, less the degenerate triangles.
        size_t kept = 0;
        const size_t faceCount = b.corners.size() / 3;
        std::vector<bool> keptFace(b.faceMaterials.empty() ? 0 : faceCount);
        for (size_t at = 0; at < b.corners.size(); at += 3) {
            const uint32_t i = b.corners[at], j = b.corners[at + 1], k = b.corners[at + 2];
            if (!same(i, j) && !same(j, k) && !same(k, i)) {
                if (!keptFace.empty())
                    keptFace[at / 3] = true;
                b.corners[kept++] = i;
                b.corners[kept++] = j;
                b.corners[kept++] = k;
            }
        }
        b.corners.resize(kept);
        indices = std::move(b.corners);
        if (!b.faceMaterials.empty())
            for (size_t f = 0; f < faceCount; ++f)
                if (keptFace[f])
                    triangleMaterials.push_back(b.faceMaterials[f]);
    } else {
        indices.reserve(b.corners.size() + b.corners.size() / 2);
        PolygonTriangulator triangulator;
        std::vector<uint32_t> ring;
        size_t at = 0;
        for (size_t f = 0; f < b.faceSizes.size(); ++f) {
            const uint32_t size = b.faceSizes[f];
            const size_t before = indices.size();
            const uint32_t* face = b.corners.data() + at;
            at += size;
            ring.clear();
            for (uint32_t k = 0; k < size; ++k)
                if (ring.empty() || !same(ring.back(), face[k]))
                    ring.push_back(face[k]);
            while (ring.size() > 1 && same(ring.back(), ring.front()))
                ring.pop_back();
            ring.resize(period(ring, same));
            triangulator.triangulate(b.positions, ring, indices);
            if (!b.faceMaterials.empty())
                triangleMaterials.insert(triangleMaterials.end(), (indices.size() - before) / 3,
                                         b.faceMaterials[f]);
        }
    }
    if (indices.empty())
        failNoFaces(path, b);
    Mesh mesh;
    mesh.space = Space::Object;
    std::vector<uint32_t> faceIds(indices.size() / 3);
    for (size_t f = 0; f < faceIds.size(); ++f)
        faceIds[f] = uint32_t(f);
    mesh.positions = std::move(b.positions);
    if (!b.colors.empty())
        mesh.colors = std::move(b.colors);
    if (!b.normals.empty()) {
        mesh.normals = std::move(b.normals);
        mesh.normalsGiven = true;
    }
    if (!b.texcoords.empty())
        mesh.texcoords = std::move(b.texcoords);
    mesh.indices = std::move(indices);
    mesh.faceIds = std::move(faceIds);
    if (!b.materials.empty()) {
        mesh.materials = std::move(b.materials);
        mesh.faceMaterials = std::move(triangleMaterials);
    }
    return mesh;
}

// ---- OBJ: v [r g b], vt, vn, f v/vt/vn (1-based, negative = relative), l and p elements ----

/// The largest positive index of one kind an OBJ names and the first line naming it, checked
/// against the count once the whole file is read (an index may name a later line).
struct IndexRange {
    long long max = 0;
    size_t line = 0;
    void note(long long index, size_t lineNo) {
        if (index > max) {
            max = index;
            line = lineNo;
        }
    }
};

/// Reads OBJ line by line. Plain "v x y z", "vn x y z", "vt u v" and "f i j k ..." lines
/// (positive indices, maybe as i/t/n, numbers from_chars reads whole) take a fast path that
/// scans the bytes once; any other line, and any line the fast path does not accept as it is,
/// goes through the general path, which splits it into words and gives every error its message.
class ObjReader {
public:
    ObjReader(const std::string& path, std::string_view text)
        : path_(path), p_(text.data()), end_(text.data() + text.size()) {
        // Generous guesses (untouched capacity costs no memory): a "v" line of %.17g
        // coordinates is about 60 bytes, an "f" line about 20.
        b_.reserve(text.size() / 48, text.size() / 6);
    }

    MeshBuilder read() {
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
            } else if (end_ - q > 2 && q[0] == 'v' && (q[2] == ' ' || q[2] == '\t')) {
                if (q[1] == 'n' && fastNormal(q + 2))
                    continue;
                if (q[1] == 't' && fastTexcoord(q + 2))
                    continue;
            }
            const void* found = std::memchr(line, '\n', size_t(end_ - line));
            const char* eol = found ? static_cast<const char*>(found) : end_;
            generalLine(line, eol);
            p_ = eol == end_ ? end_ : eol + 1;
        }
        const size_t vertexCount = b_.positions.size();
        checkRange(faceIndices_, "face index", vertexCount, "vertices");
        checkRange(texcoordIndices_, "texture coordinate index", b_.objTexcoords.size(),
                   "texture coordinates");
        checkRange(normalIndices_, "normal index", b_.objNormals.size(), "normals");
        checkRange(lineIndices_, "line element index", vertexCount, "vertices");
        checkRange(pointIndices_, "point element index", vertexCount, "vertices");
        checkEveryCorner(texcoordCorners_, "texture coordinate", "v/vt or v/vt/vn");
        checkEveryCorner(normalCorners_, "normal", "v//vn or v/vt/vn");
        if (coloured_ > 0 && coloured_ < b_.positions.size())
            failAt(path_, firstPlainLine_,
                   "vertex " + std::to_string(firstPlain_) + " has no colour, but vertex " +
                       std::to_string(firstColoured_) +
                       " has one: give every vertex a colour (v x y z r g b) or none");
        resolveMaterials();
        return std::move(b_);
    }

private:
    /// Which face corners name a vt (or a vn): the first line with a corner that does and the
    /// first with one that does not.
    struct CornerUse {
        size_t firstWith = 0, firstWithout = 0;
        void note(bool with, size_t lineNo) {
            size_t& first = with ? firstWith : firstWithout;
            if (first == 0)
                first = lineNo;
        }
    };

    static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

    void checkRange(const IndexRange& range, const char* what, size_t count,
                    const char* things) const {
        if (range.max > static_cast<long long>(count))
            failAt(path_, range.line,
                   std::string(what) + " " + std::to_string(range.max) +
                       " is out of range (the file has " + std::to_string(count) + " " + things +
                       ")");
    }

    /// Either every face corner names a vt (vn) or none does: a vertex cannot have one only
    /// in some of its faces.
    void checkEveryCorner(const CornerUse& use, const char* what, const char* forms) const {
        if (use.firstWith != 0 && use.firstWithout != 0)
            failAt(path_, use.firstWithout,
                   std::string("a face corner without a ") + what +
                       " index, but the face on line " + std::to_string(use.firstWith) +
                       " has one: give every face corner a " + what + " (" + forms + ") or none");
    }

    /// The materials the faces name, from the libraries mtllib names (beside the OBJ): [0]
    /// is the source's own, for faces before any usemtl and for names no library defines; a
    /// library that is not there and a name it does not define are notes, not errors (the
    /// geometry is whole without them). A library that is there is read strictly.
    void resolveMaterials() {
        if (b_.faceNames.empty())
            return;
        const std::filesystem::path dir = std::filesystem::path(path_).parent_path();
        std::vector<Material> defined;
        for (const auto& [written, line] : b_.libraries) {
            // "mtllib a.mtl b.mtl": several files, unless the whole text names one.
            std::vector<std::string> names{written};
            if (!std::filesystem::is_regular_file(dir / materialPath(written))) {
                std::vector<std::string_view> parts;
                splitWords(written.data(), written.data() + written.size(), parts, false);
                if (parts.size() > 1)
                    names.assign(parts.begin(), parts.end());
            }
            for (const auto& name : names) {
                const std::filesystem::path file = dir / materialPath(name);
                if (!std::filesystem::is_regular_file(file)) {
                    b_.notes.push_back(path_ + ":" + std::to_string(line) + ": material library '" +
                                       name +
                                       "' not found beside the file: its materials are not used");
                    continue;
                }
                auto library = readMaterialLibrary(file.string());
                defined.insert(defined.end(), library.begin(), library.end());
            }
        }
        b_.materials = {Material{}};
        std::vector<uint32_t> indexOfName(b_.materialNames.size(), 0);
        for (size_t n = 0; n < b_.materialNames.size(); ++n) {
            const auto found = std::find_if(defined.begin(), defined.end(), [&](const Material& m) {
                return m.name == b_.materialNames[n];
            });
            if (found == defined.end()) {
                b_.notes.push_back(path_ + ":" + std::to_string(useLines_[n]) + ": material '" +
                                   b_.materialNames[n] +
                                   "' is not defined by a material library: its faces use the "
                                   "source's material");
                continue;
            }
            indexOfName[n] = uint32_t(b_.materials.size());
            b_.materials.push_back(*found);
        }
        if (b_.materials.size() == 1) {
            b_.materials.clear();
            return;
        }
        b_.faceMaterials.resize(b_.faceNames.size());
        for (size_t f = 0; f < b_.faceNames.size(); ++f)
            b_.faceMaterials[f] = b_.faceNames[f] == kNone ? 0 : indexOfName[b_.faceNames[f]];
    }

    /// Moves past the end of the line that q is in (q at '\n', '#' or the end).
    void nextLine(const char* q) {
        if (q < end_ && *q == '#') {
            const void* found = std::memchr(q, '\n', size_t(end_ - q));
            q = found ? static_cast<const char*>(found) : end_;
        }
        p_ = q < end_ ? q + 1 : end_;
    }

    /// Between `least` and `most` finite numbers and nothing else after q, into `out`: how many,
    /// or 0 (nothing read) when the line is anything else. On success the line is consumed.
    int fastNumbers(const char* q, double* out, int least, int most) {
        int count = 0;
        for (;;) {
            while (q < end_ && blank(*q))
                ++q;
            if (q == end_ || *q == '\n' || *q == '#')
                break;
            if (count == most)
                return 0; // more follows: a weight or a colour, for the general path
            double& c = out[count];
            const auto r = std::from_chars(q, end_, c);
            if (r.ec != std::errc() || (r.ptr < end_ && !isSpace(*r.ptr) && *r.ptr != '#') ||
                !std::isfinite(c))
                return 0;
            q = r.ptr;
            ++count;
        }
        if (count < least)
            return 0;
        nextLine(q);
        return count;
    }

    /// "v x y z" with three finite numbers and nothing else; false (nothing read) otherwise.
    bool fastVertex(const char* q) {
        double xyz[3];
        if (fastNumbers(q, xyz, 3, 3) == 0)
            return false;
        addVertex(xyz, nullptr);
        return true;
    }

    /// "vn x y z" with three finite numbers and nothing else.
    bool fastNormal(const char* q) {
        double xyz[3];
        if (fastNumbers(q, xyz, 3, 3) == 0)
            return false;
        b_.objNormals.emplace_back(xyz[0], xyz[1], xyz[2]);
        return true;
    }

    /// "vt u [v [w]]" with finite numbers and nothing else (v defaults to 0, w is not kept).
    bool fastTexcoord(const char* q) {
        double uvw[3] = {0.0, 0.0, 0.0};
        if (fastNumbers(q, uvw, 1, 3) == 0)
            return false;
        b_.objTexcoords.emplace_back(uvw[0], uvw[1]);
        return true;
    }

    /// A positive index of at most 11 digits at q, which starts with a digit 1..9; −1 when it
    /// is longer (left to the general path).
    long long fastIndex(const char*& q) const {
        long long index = 0;
        int digits = 0;
        while (q < end_ && static_cast<unsigned char>(*q - '0') < 10) {
            if (++digits > 11)
                return -1;
            index = 10 * index + (*q++ - '0');
        }
        return index;
    }

    bool startsIndex(const char* q) const { return q < end_ && *q >= '1' && *q <= '9'; }

    /// "f i j k ..." with at least three positive indices (each maybe i/t, i//n or i/t/n) and
    /// nothing else; false (nothing kept) otherwise.
    bool fastFace(const char* q) {
        const size_t first = b_.corners.size();
        long long lineMax[3] = {0, 0, 0}; // position, texcoord, normal
        bool withT = false, withoutT = false, withN = false, withoutN = false;
        const auto giveUp = [&] {
            b_.dropCorners(first);
            return false;
        };
        for (;;) {
            while (q < end_ && blank(*q))
                ++q;
            if (q == end_ || *q == '\n' || *q == '#')
                break;
            if (!startsIndex(q))
                return giveUp();
            long long index[3] = {fastIndex(q), 0, 0}; // 0: not given
            if (q < end_ && *q == '/') {
                ++q;
                if (startsIndex(q))
                    index[1] = fastIndex(q);
                if (q < end_ && *q == '/') {
                    ++q;
                    if (startsIndex(q))
                        index[2] = fastIndex(q);
                }
            }
            if ((q < end_ && !isSpace(*q) && *q != '#'))
                return giveUp();
            for (int k = 0; k < 3; ++k) {
                if (index[k] < 0 || index[k] > kMaxCount)
                    return giveUp();
                lineMax[k] = std::max(lineMax[k], index[k]);
            }
            (index[1] ? withT : withoutT) = true;
            (index[2] ? withN : withoutN) = true;
            b_.corners.push_back(uint32_t(index[0] - 1));
            b_.addCornerAttributes(index[1] ? uint32_t(index[1] - 1) : kNone,
                                   index[2] ? uint32_t(index[2] - 1) : kNone);
        }
        const size_t size = b_.corners.size() - first;
        if (size < 3)
            return giveUp();
        faceIndices_.note(lineMax[0], lineNo_);
        texcoordIndices_.note(lineMax[1], lineNo_);
        normalIndices_.note(lineMax[2], lineNo_);
        for (auto [use, with, without] :
             {std::tuple{&texcoordCorners_, withT, withoutT}, {&normalCorners_, withN, withoutN}}) {
            if (with)
                use->note(true, lineNo_);
            if (without)
                use->note(false, lineNo_);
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
        else if (words_[0] == "vn")
            generalNormal();
        else if (words_[0] == "vt")
            generalTexcoord();
        else if (words_[0] == "f")
            generalFace();
        else if (words_[0] == "l")
            generalLineElement();
        else if (words_[0] == "p")
            generalPointElement();
        else if (words_[0] == "mtllib")
            b_.libraries.emplace_back(restOfLine(line, eol), lineNo_);
        else if (words_[0] == "usemtl")
            useMaterial(restOfLine(line, eol));
    }

    /// The text after the line's first word, without a comment and surrounding blanks (a
    /// material or file name may hold spaces).
    static std::string restOfLine(const char* line, const char* eol) {
        const char* q = line;
        while (q < eol && isSpace(*q))
            ++q;
        while (q < eol && !isSpace(*q))
            ++q;
        const char* e = std::find(q, eol, '#');
        while (q < e && isSpace(*q))
            ++q;
        while (e > q && isSpace(e[-1]))
            --e;
        return std::string(q, e);
    }

    void useMaterial(const std::string& name) {
        const auto found = std::find(b_.materialNames.begin(), b_.materialNames.end(), name);
        b_.currentName = uint32_t(found - b_.materialNames.begin());
        if (found == b_.materialNames.end()) {
            b_.materialNames.push_back(name);
            useLines_.push_back(lineNo_);
        }
    }

    /// words_[first .. first + count) as finite numbers; `what` names the element in messages
    /// ("vertex 3", "normal 2") and `part` its numbers ("coordinate", "component").
    void numbers(size_t first, size_t count, double* out, const std::string& what,
                 const char* part) const {
        for (size_t k = 0; k < count; ++k) {
            const std::string_view word = words_[first + k];
            const auto value = parseNumber(word);
            if (!value)
                failAt(path_, lineNo_, what + ": " + part + " '" + str(word) + "' is not a number");
            if (!std::isfinite(*value))
                failAt(path_, lineNo_, what + " has a non-finite " + part + " (" + str(word) + ")");
            out[k] = *value;
        }
    }

    void generalVertex() {
        const auto& words = words_;
        const size_t vertex = b_.positions.size() + 1;
        if (words.size() < 4)
            failAt(path_, lineNo_,
                   "vertex " + std::to_string(vertex) + " needs 3 coordinates, got " +
                       std::to_string(words.size() - 1));
        double xyz[3];
        numbers(1, 3, xyz, "vertex " + std::to_string(vertex), "coordinate");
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

    void generalNormal() {
        const std::string what = "normal " + std::to_string(b_.objNormals.size() + 1);
        if (words_.size() != 4)
            failAt(path_, lineNo_,
                   what + " needs 3 components (vn x y z), got " +
                       std::to_string(words_.size() - 1));
        double xyz[3];
        numbers(1, 3, xyz, what, "component");
        b_.objNormals.emplace_back(xyz[0], xyz[1], xyz[2]);
    }

    void generalTexcoord() {
        const std::string what = "texture coordinate " + std::to_string(b_.objTexcoords.size() + 1);
        if (words_.size() < 2 || words_.size() > 4)
            failAt(path_, lineNo_,
                   what + " needs 1 to 3 components (vt u [v [w]]), got " +
                       std::to_string(words_.size() - 1));
        double uvw[3] = {0.0, 0.0, 0.0};
        numbers(1, words_.size() - 1, uvw, what, "component");
        b_.objTexcoords.emplace_back(uvw[0], uvw[1]);
    }

    /// One index of a face corner or element, 1-based or negative (relative to the `count`
    /// `thing`s read so far): the 0-based index, range-checked at the end for positive ones.
    long long resolveIndex(std::string_view text, std::string_view word, const char* what,
                           size_t count, const char* thing, IndexRange& range) const {
        const auto index = parseInteger(text);
        if (!index) {
            const std::string_view shown = text.empty() ? word : text;
            failAt(path_, lineNo_,
                   std::string(what) + " '" + str(shown) + "'" +
                       (shown == word ? "" : " in '" + str(word) + "'") + " is not an integer");
        }
        if (*index == 0)
            failAt(path_, lineNo_, std::string(what) + " 0 is invalid (OBJ indices start at 1)");
        const auto n = static_cast<long long>(count);
        if (*index < 0 && -*index > n)
            failAt(path_, lineNo_,
                   std::string("relative ") + what + " " + std::to_string(*index) +
                       " points before the first " + thing + " (" + std::to_string(n) +
                       " read so far)");
        range.note(*index, lineNo_);
        return *index < 0 ? n + *index : *index - 1;
    }

    /// "v", "v/vt", "v//vn" or "v/vt/vn" split at '/' into its (up to) three parts.
    std::array<std::string_view, 3> cornerParts(std::string_view word, size_t& parts) const {
        std::array<std::string_view, 3> part{};
        parts = 0;
        for (size_t from = 0;;) {
            const size_t slash = word.find('/', from);
            if (parts == 3)
                failAt(path_, lineNo_,
                       "face corner '" + str(word) + "' has more than 3 parts (v/vt/vn)");
            part[parts++] =
                word.substr(from, slash == std::string_view::npos ? slash : slash - from);
            if (slash == std::string_view::npos)
                return part;
            from = slash + 1;
        }
    }

    void generalFace() {
        const auto& words = words_;
        if (words.size() < 4)
            failAt(path_, lineNo_,
                   "face has " + std::to_string(words.size() - 1) + " vertices, needs at least 3");
        for (size_t k = 1; k < words.size(); ++k) {
            // "v", "v/vt", "v//vn", "v/vt/vn": the position index comes first.
            size_t parts = 0;
            const auto part = cornerParts(words[k], parts);
            b_.addCorner(resolveIndex(part[0], words[k], "face index", b_.positions.size(),
                                      "vertex", faceIndices_));
            uint32_t t = kNone, n = kNone;
            if (parts > 1 && !part[1].empty())
                t = uint32_t(resolveIndex(part[1], words[k], "texture coordinate index",
                                          b_.objTexcoords.size(), "texture coordinate",
                                          texcoordIndices_));
            if (parts > 2 && !part[2].empty())
                n = uint32_t(resolveIndex(part[2], words[k], "normal index", b_.objNormals.size(),
                                          "normal", normalIndices_));
            texcoordCorners_.note(t != kNone, lineNo_);
            normalCorners_.note(n != kNone, lineNo_);
            b_.addCornerAttributes(t, n);
        }
        b_.endFace(words.size() - 1);
    }

    /// The vertex index of an l or p element's word "v" or "v/vt" (a vt is checked, not kept).
    uint32_t elementVertex(std::string_view word, const char* what, IndexRange& range) {
        size_t parts = 0;
        const auto part = cornerParts(word, parts);
        if (parts > 2)
            failAt(path_, lineNo_,
                   std::string(what) + " '" + str(word) + "' has more than 2 parts (v/vt)");
        if (parts == 2 && !part[1].empty())
            resolveIndex(part[1], word, "texture coordinate index", b_.objTexcoords.size(),
                         "texture coordinate", texcoordIndices_);
        return uint32_t(resolveIndex(part[0], word, what, b_.positions.size(), "vertex", range));
    }

    /// "l v1 v2 ... vn": the polyline's segments (v1, v2), (v2, v3), ..., (vn−1, vn).
    void generalLineElement() {
        if (words_.size() < 3)
            failAt(path_, lineNo_,
                   "line element has " + std::to_string(words_.size() - 1) +
                       " vertices, needs at least 2");
        uint32_t previous = elementVertex(words_[1], "line element index", lineIndices_);
        for (size_t k = 2; k < words_.size(); ++k) {
            const uint32_t v = elementVertex(words_[k], "line element index", lineIndices_);
            b_.segments.insert(b_.segments.end(), {previous, v});
            previous = v;
        }
        ++b_.lineElements;
    }

    /// "p v1 v2 ...": one point per vertex named.
    void generalPointElement() {
        if (words_.size() < 2)
            failAt(path_, lineNo_, "point element names no vertex");
        for (size_t k = 1; k < words_.size(); ++k)
            b_.points.push_back(elementVertex(words_[k], "point element index", pointIndices_));
    }

    const std::string& path_;
    const char* p_;
    const char* end_;
    size_t lineNo_ = 0;
    MeshBuilder b_;
    std::vector<std::string_view> words_;
    std::vector<size_t> useLines_; ///< per material name, the line that used it first
    IndexRange faceIndices_, texcoordIndices_, normalIndices_, lineIndices_, pointIndices_;
    CornerUse texcoordCorners_, normalCorners_;
    // Colours: how many vertices have one, and the first vertex with and without one.
    size_t coloured_ = 0, firstColoured_ = 0, firstPlain_ = 0, firstPlainLine_ = 0;
};

MeshBuilder readObj(const std::string& path, std::string_view text) {
    return ObjReader(path, text).read();
}

// ---- OFF (text): header [ST][C][N][4]OFF, counts nv nf ne, nv vertex lines, nf face lines ----
MeshBuilder readOff(const std::string& path, std::string_view text) {
    TextLines lines(text);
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
    return b;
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
enum class PlyRole : uint8_t {
    Other,
    X,
    Y,
    Z,
    Red,
    Green,
    Blue,
    Alpha,
    NX,
    NY,
    NZ,
    U,
    V,
    FaceIndices,
    Edge1,
    Edge2
};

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
    {"x", PlyRole::X},         {"y", PlyRole::Y},         {"z", PlyRole::Z},
    {"red", PlyRole::Red},     {"green", PlyRole::Green}, {"blue", PlyRole::Blue},
    {"alpha", PlyRole::Alpha}, {"nx", PlyRole::NX},       {"ny", PlyRole::NY},
    {"nz", PlyRole::NZ},       {"u", PlyRole::U},         {"v", PlyRole::V},
    {"s", PlyRole::U},         {"t", PlyRole::V},         {"texture_u", PlyRole::U},
    {"texture_v", PlyRole::V}, {"texture_s", PlyRole::U}, {"texture_t", PlyRole::V}};

/// How many properties of `e` have each role.
std::array<int, size_t(PlyRole::Edge2) + 1> roleCounts(const PlyElement& e) {
    std::array<int, size_t(PlyRole::Edge2) + 1> counts{};
    for (const auto& p : e.properties)
        ++counts[size_t(p.role)];
    return counts;
}

/// The names of the properties of `e` with one of `roles`, comma-separated.
std::string namesWith(const PlyElement& e, std::initializer_list<PlyRole> roles) {
    std::string names;
    for (const auto& p : e.properties)
        if (std::find(roles.begin(), roles.end(), p.role) != roles.end())
            names += (names.empty() ? "" : ", ") + p.name;
    return names;
}

MeshBuilder readPly(const std::string& path, std::string_view text) {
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
                if (e.name == words[1] &&
                    (e.name == "vertex" || e.name == "face" || e.name == "edge"))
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

    long long vertexCount = 0, faceCount = -1;
    bool hasColour = false, hasNormal = false, hasTexcoord = false;
    for (auto& e : elements) {
        if (e.name == "vertex") {
            vertexCount = e.count;
            for (auto& p : e.properties) {
                if (p.isList)
                    continue;
                for (const auto& [name, role] : kVertexRoles)
                    if (p.name == name)
                        p.role = role;
            }
            const auto counts = roleCounts(e);
            for (int k = 0; k < 3; ++k)
                if (counts[size_t(PlyRole::X) + size_t(k)] != 1)
                    fail(path, std::string("the vertex element needs one property '") +
                                   char('x' + k) + "', it has " +
                                   std::to_string(counts[size_t(PlyRole::X) + size_t(k)]));
            hasColour = counts[size_t(PlyRole::Red)] + counts[size_t(PlyRole::Green)] +
                            counts[size_t(PlyRole::Blue)] ==
                        3;
            // Normals: nx, ny, nz all or none; texture coordinates: one u (u, s, texture_u or
            // texture_s) and one v (v, t, texture_v or texture_t), or neither.
            const int nx = counts[size_t(PlyRole::NX)], ny = counts[size_t(PlyRole::NY)],
                      nz = counts[size_t(PlyRole::NZ)];
            hasNormal = nx == 1 && ny == 1 && nz == 1;
            if (!hasNormal && nx + ny + nz > 0)
                fail(path, "the vertex element has normal properties " +
                               namesWith(e, {PlyRole::NX, PlyRole::NY, PlyRole::NZ}) +
                               ": give one each of nx, ny and nz, or none");
            const int u = counts[size_t(PlyRole::U)], v = counts[size_t(PlyRole::V)];
            hasTexcoord = u == 1 && v == 1;
            if (!hasTexcoord && u + v > 0)
                fail(path, "the vertex element has texture coordinate properties " +
                               namesWith(e, {PlyRole::U, PlyRole::V}) +
                               ": give one u (u, s, texture_u) and one v (v, t, texture_v), or "
                               "none");
        } else if (e.name == "face") {
            faceCount = e.count;
            for (auto& p : e.properties)
                if (p.isList && (p.name == "vertex_indices" || p.name == "vertex_index"))
                    p.role = PlyRole::FaceIndices;
        } else if (e.name == "edge") {
            for (auto& p : e.properties)
                if (!p.isList && (p.name == "vertex1" || p.name == "vertex2"))
                    p.role = p.name == "vertex1" ? PlyRole::Edge1 : PlyRole::Edge2;
            const auto counts = roleCounts(e);
            if (counts[size_t(PlyRole::Edge1)] != 1 || counts[size_t(PlyRole::Edge2)] != 1)
                fail(path, "the edge element needs one property 'vertex1' and one 'vertex2'");
        }
    }

    MeshBuilder b;
    b.plyWithoutFaces = faceCount <= 0;
    PlyBody body(path, text, pos, ascii, bigEndian);
    for (const auto& e : elements) {
        const bool isVertex = e.name == "vertex";
        const bool isEdge = e.name == "edge";
        if (isVertex) {
            // A count is only a claim: reserve no more than the rest of the file can hold.
            const size_t fits =
                std::min(size_t(e.count), body.remaining() / minRecordSize(e, ascii));
            b.reserve(fits, std::min(3 * size_t(std::max(0LL, faceCount)), body.remaining() / 2));
            if (hasColour)
                b.colors.reserve(fits);
            if (hasNormal)
                b.normals.reserve(fits);
            if (hasTexcoord)
                b.texcoords.reserve(fits);
        }
        const auto vertexIndex = [&](double value, long long record) {
            if (!(value >= 0) || value >= double(vertexCount) || value != std::floor(value))
                fail(path, e.name + " " + std::to_string(record) + ": vertex index " +
                               std::to_string(value) + " is out of range [0, " +
                               std::to_string(vertexCount) + ")");
            return static_cast<long long>(value);
        };
        for (long long i = 0; i < e.count; ++i) {
            Vec4 position(0.0, 0.0, 0.0, 1.0);
            Vec3 rgb(0.0), normal(0.0);
            Vec2 uv(0.0);
            uint32_t ends[2] = {0, 0};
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
                    case PlyRole::NX:
                    case PlyRole::NY:
                    case PlyRole::NZ:
                        if (!std::isfinite(value))
                            fail(path, "vertex " + std::to_string(i) +
                                           " has a non-finite normal component (" + p.name + ")");
                        normal[int(p.role) - int(PlyRole::NX)] = value;
                        break;
                    case PlyRole::U:
                    case PlyRole::V:
                        if (!std::isfinite(value))
                            fail(path, "vertex " + std::to_string(i) +
                                           " has a non-finite texture coordinate (" + p.name + ")");
                        uv[int(p.role) - int(PlyRole::U)] = value;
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
                    case PlyRole::Edge1:
                    case PlyRole::Edge2:
                        ends[int(p.role) - int(PlyRole::Edge1)] = uint32_t(vertexIndex(value, i));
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
                    if (indices)
                        b.addCorner(vertexIndex(value, i));
                }
                if (indices)
                    b.endFace(size_t(count));
            }
            if (isVertex) {
                b.positions.push_back(position);
                if (hasColour)
                    b.colors.push_back(rgb);
                if (hasNormal)
                    b.normals.push_back(normal);
                if (hasTexcoord)
                    b.texcoords.push_back(uv);
            } else if (isEdge) {
                b.segments.insert(b.segments.end(), {ends[0], ends[1]});
                ++b.lineElements;
            }
        }
    }
    return b;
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

MeshBuilder readStl(const std::string& path, std::string_view text) {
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
            return b;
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
    TextLines lines(text);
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
    return b;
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

namespace {

/// The file's vertices, faces, lines and points, as read (no triangulation yet).
MeshBuilder readFileContents(const std::string& path) {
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

} // namespace

std::vector<Material> readMaterialLibrary(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        fail(path, "material library not found");
    const FileBytes bytes = readWholeFile(path);
    TextLines lines(bytes.text());
    std::vector<std::string_view> words;
    std::vector<Material> materials;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    const auto current = [&](std::string_view what) -> Material& {
        if (materials.empty())
            failAt(path, lines.number(), "'" + str(what) + "' before the first newmtl");
        return materials.back();
    };
    // "Ka r [g b]": one value for all three or three, finite and ≥ 0 ("spectral" and "xyz"
    // forms are refused).
    const auto colour = [&](std::string_view what) {
        if (words.size() != 2 && words.size() != 4)
            failAt(path, lines.number(),
                   "'" + str(what) + "' needs 1 or 3 numbers (r [g b]), got " +
                       std::to_string(words.size() - 1));
        Vec3 c;
        for (size_t k = 1; k < words.size(); ++k) {
            const auto v = parseNumber(words[k]);
            if (!v || !std::isfinite(*v) || *v < 0)
                failAt(path, lines.number(),
                       "'" + str(what) + "': '" + str(words[k]) +
                           "' is not a finite number ≥ 0 (the spectral and xyz forms are not "
                           "read)");
            c[int(k - 1)] = *v;
        }
        if (words.size() == 2)
            c = Vec3(c.x);
        return c;
    };
    while (lines.nextWithWords(words, true)) {
        const std::string_view key = words[0];
        if (key == "newmtl") {
            const char* start = words.size() > 1 ? words[1].data() : words[0].data() + 6;
            const char* end = words.back().data() + words.back().size();
            Material m;
            m.name = std::string(start, size_t(std::max<std::ptrdiff_t>(0, end - start)));
            materials.push_back(std::move(m));
        } else if (key == "Ka") {
            current(key).ka = colour(key);
        } else if (key == "Kd") {
            current(key).kd = colour(key);
        } else if (key == "Ks") {
            current(key).ks = colour(key);
        } else if (key == "Ns") {
            const auto v = words.size() == 2 ? parseNumber(words[1]) : std::nullopt;
            if (!v || !std::isfinite(*v) || *v < 0 || *v > 1e9)
                failAt(path, lines.number(), "'Ns' needs one number in [0, 1e9]");
            current(key).shininess = *v;
        } else if (key == "map_Kd") {
            // Options (-o u v w, -s u v w, -clamp on, ...) come before the file name, which is
            // the rest of the line (it may hold spaces).
            size_t k = 1;
            while (k < words.size() && words[k].size() > 1 && words[k][0] == '-' &&
                   !std::isdigit(static_cast<unsigned char>(words[k][1]))) {
                ++k;
                while (k + 1 < words.size() && parseNumber(words[k]))
                    ++k;
                if (k + 1 < words.size() && (words[k] == "on" || words[k] == "off"))
                    ++k;
            }
            if (k >= words.size())
                failAt(path, lines.number(), "'map_Kd' names no file");
            const char* start = words[k].data();
            const char* end = words.back().data() + words.back().size();
            Material& m = current(key);
            m.diffuseMap =
                (dir / materialPath(std::string(start, size_t(end - start)))).lexically_normal();
        }
        // Everything else (d, Tr, illum, Ni, Tf, Ke, the other maps) does not take part in
        // the lecture's lighting and is left out.
    }
    return materials;
}

Mesh readMeshFile(const std::string& path, std::vector<std::string>* notes) {
    MeshBuilder b = readFileContents(path);
    if (notes)
        notes->insert(notes->end(), b.notes.begin(), b.notes.end());
    return finish(path, b);
}

Lines readLinesFile(const std::string& path) {
    const MeshBuilder b = readFileContents(path);
    if (b.segments.empty()) {
        const std::string holds = b.faceCount > 0 ? "faces (" + std::to_string(b.faceCount) +
                                                        "): read it with source.mesh"
                                  : !b.points.empty() || b.plyWithoutFaces
                                      ? "points: read it with source.points"
                                      : std::to_string(b.positions.size()) +
                                            " vertices (source.points reads them as points)";
        fail(path, "the file has no line elements (OBJ 'l', PLY 'edge'), only " + holds);
    }
    Lines lines;
    lines.space = Space::Object;
    const size_t n = b.segments.size() / 2;
    lines.points.reserve(b.segments.size());
    for (uint32_t v : b.segments)
        lines.points.push_back(b.positions[v]);
    lines.ids.resize(n);
    for (size_t s = 0; s < n; ++s)
        lines.ids[s] = uint32_t(s);
    return lines;
}

Points readPointsFile(const std::string& path) {
    const MeshBuilder b = readFileContents(path);
    if (b.positions.empty())
        fail(path, "the file has no vertices");
    Points points;
    points.space = Space::Object;
    const bool elements = !b.points.empty();
    const size_t n = elements ? b.points.size() : b.positions.size();
    points.positions.reserve(n);
    points.ids.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const uint32_t v = elements ? b.points[i] : uint32_t(i);
        points.positions.push_back(b.positions[v]);
        if (!b.colors.empty())
            points.colors.push_back(b.colors[v]);
        points.ids[i] = uint32_t(i);
    }
    return points;
}

} // namespace rf
