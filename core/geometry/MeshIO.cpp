// file → mesh@object: checks the file's text or bytes, reads it with OpenMesh, fans polygons.
#include "core/geometry/MeshIO.h"

#include "core/Error.h"

// OpenMesh's VectorT has a trivial default constructor; GCC's optimizer then reports
// "may be used uninitialized" inside OpenMesh's property containers. Not our code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

namespace rf {

namespace {

struct ReadTraits : OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
    typedef OpenMesh::Vec3d Normal;
    // Float colours: OpenMesh's float → unsigned char cast of a colour component outside
    // [0, 1] (an OBJ "v x y z 1 2 3", a PLY float colour of 510.5) is undefined behaviour;
    // float → float is a copy, and bytes → float is k/255. The range is checked below.
    typedef OpenMesh::Vec3f Color;
};
using ReadMesh = OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>;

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

std::string readWholeFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        fail(path, "cannot open the file for reading");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad())
        fail(path, "error while reading the file");
    return bytes.str();
}

std::vector<std::string> splitWords(const std::string& line) {
    std::vector<std::string> words;
    std::istringstream in(line);
    std::string w;
    while (in >> w)
        words.push_back(w);
    return words;
}

/// Parses a whole word as a double (strtod accepts "nan" and "inf", which is what we want to
/// catch); nullopt when the word is not a number.
std::optional<double> parseNumber(const std::string& word) {
    if (word.empty())
        return std::nullopt;
    char* end = nullptr;
    errno = 0;
    double value = std::strtod(word.c_str(), &end);
    if (end != word.c_str() + word.size())
        return std::nullopt;
    return value;
}

std::optional<long long> parseInteger(const std::string& word) {
    if (word.empty())
        return std::nullopt;
    char* end = nullptr;
    errno = 0;
    long long value = std::strtoll(word.c_str(), &end, 10);
    if (end != word.c_str() + word.size() || errno == ERANGE)
        return std::nullopt;
    return value;
}

std::string stripComment(const std::string& line) {
    size_t hash = line.find('#');
    return hash == std::string::npos ? line : line.substr(0, hash);
}

// ---- OBJ: v lines need three finite numbers; f indices are 1-based, negative = relative ----
void scanObj(const std::string& path, const std::string& text) {
    std::istringstream in(text);
    std::string line;
    size_t lineNo = 0;
    long long vertexCount = 0;
    long long maxIndex = 0;
    size_t maxIndexLine = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        auto words = splitWords(stripComment(line));
        if (words.empty())
            continue;
        if (words[0] == "v") {
            ++vertexCount;
            if (words.size() < 4)
                failAt(path, lineNo,
                       "vertex " + std::to_string(vertexCount) + " needs 3 coordinates, got " +
                           std::to_string(words.size() - 1));
            for (size_t k = 1; k <= 3; ++k) {
                auto value = parseNumber(words[k]);
                if (!value)
                    failAt(path, lineNo,
                           "vertex " + std::to_string(vertexCount) + ": coordinate '" + words[k] +
                               "' is not a number");
                if (!std::isfinite(*value))
                    failAt(path, lineNo,
                           "vertex " + std::to_string(vertexCount) +
                               " has a non-finite coordinate (" + words[k] + ")");
            }
        } else if (words[0] == "f") {
            if (words.size() < 4)
                failAt(path, lineNo,
                       "face has " + std::to_string(words.size() - 1) +
                           " vertices, needs at least 3");
            for (size_t k = 1; k < words.size(); ++k) {
                std::string first = words[k].substr(0, words[k].find('/'));
                auto index = parseInteger(first);
                if (!index)
                    failAt(path, lineNo, "face index '" + words[k] + "' is not an integer");
                if (*index == 0)
                    failAt(path, lineNo, "face index 0 is invalid (OBJ indices start at 1)");
                if (*index < 0 && -*index > vertexCount)
                    failAt(path, lineNo,
                           "relative face index " + std::to_string(*index) +
                               " points before the first vertex (" + std::to_string(vertexCount) +
                               " read so far)");
                if (*index > maxIndex) {
                    maxIndex = *index;
                    maxIndexLine = lineNo;
                }
            }
        }
    }
    if (maxIndex > vertexCount)
        failAt(path, maxIndexLine,
               "face index " + std::to_string(maxIndex) + " is out of range (the file has " +
                   std::to_string(vertexCount) + " vertices)");
}

// ---- OFF (text): header [ST][C][N][4]OFF, counts nv nf ne, nv vertex lines, nf face lines ----
/// Returns the file without comments and blank lines (OpenMesh's OFF reader does not skip
/// them), or "" when the file is binary or nOFF and is left to OpenMesh as it is.
std::string scanOff(const std::string& path, const std::string& text) {
    std::string clean;
    std::istringstream in(text);
    std::string line;
    size_t lineNo = 0;
    auto nextWords = [&](std::vector<std::string>& words) {
        while (std::getline(in, line)) {
            ++lineNo;
            words = splitWords(stripComment(line));
            if (!words.empty()) {
                for (const auto& w : words)
                    clean += w + ' ';
                clean += '\n';
                return true;
            }
        }
        return false;
    };
    std::vector<std::string> words;
    if (!nextWords(words))
        fail(path, "file is empty");
    const std::string header = words[0];
    if (header.size() < 3 || header.compare(header.size() - 3, 3, "OFF") != 0)
        failAt(path, lineNo, "not an OFF file (header '" + header + "')");
    if (header.find('n') != std::string::npos)
        return {}; // nOFF (arbitrary dimension): left to OpenMesh
    for (const auto& w : words)
        if (w == "BINARY")
            return {}; // binary OFF: OpenMesh checks it, the post-read checks catch the rest
    const int dims = header.find('4') != std::string::npos ? 4 : 3;
    words.erase(words.begin());
    // Counts on the header line ("OFF 8 6 0") are read here, but OpenMesh reads its counts
    // from the line after the header (and took the next vertex for them, then reserved
    // gigabytes): the clean text gets the counts on a line of their own.
    if (!words.empty())
        clean = header + "\n" + clean.substr(header.size() + 1);
    if (words.empty() && !nextWords(words))
        fail(path, "truncated: no vertex/face counts after the OFF header");
    if (words.size() < 2)
        failAt(path, lineNo, "expected the counts 'vertices faces [edges]'");
    auto nv = parseInteger(words[0]);
    auto nf = parseInteger(words[1]);
    if (!nv || !nf || *nv < 0 || *nf < 0 || *nv > kMaxCount || *nf > kMaxCount)
        failAt(path, lineNo, "invalid vertex/face counts '" + words[0] + " " + words[1] + "'");
    for (long long i = 0; i < *nv; ++i) {
        if (!nextWords(words))
            fail(path, "truncated: the header declares " + std::to_string(*nv) +
                           " vertices, the file ends after " + std::to_string(i));
        if (int(words.size()) < dims)
            failAt(path, lineNo,
                   "vertex " + std::to_string(i) + " needs " + std::to_string(dims) +
                       " coordinates");
        for (int k = 0; k < dims; ++k) {
            auto value = parseNumber(words[size_t(k)]);
            if (!value)
                failAt(path, lineNo,
                       "vertex " + std::to_string(i) + ": coordinate '" + words[size_t(k)] +
                           "' is not a number");
            if (!std::isfinite(*value))
                failAt(path, lineNo,
                       "vertex " + std::to_string(i) + " has a non-finite coordinate (" +
                           words[size_t(k)] + ")");
        }
    }
    for (long long f = 0; f < *nf; ++f) {
        if (!nextWords(words))
            fail(path, "truncated: the header declares " + std::to_string(*nf) +
                           " faces, the file ends after " + std::to_string(f));
        auto count = parseInteger(words[0]);
        if (!count || *count < 3)
            failAt(path, lineNo,
                   "face " + std::to_string(f) + ": vertex count '" + words[0] +
                       "' must be an integer ≥ 3");
        if (static_cast<long long>(words.size()) < 1 + *count)
            failAt(path, lineNo,
                   "face " + std::to_string(f) + " declares " + words[0] + " vertices but lists " +
                       std::to_string(words.size() - 1));
        for (long long k = 1; k <= *count; ++k) {
            auto index = parseInteger(words[size_t(k)]);
            if (!index)
                failAt(path, lineNo,
                       "face " + std::to_string(f) + ": index '" + words[size_t(k)] +
                           "' is not an integer");
            if (*index < 0 || *index >= *nv)
                failAt(path, lineNo,
                       "face " + std::to_string(f) + ": vertex index " + words[size_t(k)] +
                           " is out of range [0, " + std::to_string(*nv) + ")");
        }
    }
    return clean;
}

// ---- PLY: header, then every element record, ascii or binary -------------------------------
struct PlyProperty {
    std::string name;
    bool isList = false;
    std::string countType;
    std::string valueType;
};
struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> properties;
};

int plyTypeSize(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
        return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
        return 2;
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
        type == "float32")
        return 4;
    if (type == "double" || type == "float64")
        return 8;
    return 0;
}

class PlyBody {
public:
    PlyBody(const std::string& path, const std::string& text, size_t offset, bool ascii,
            bool bigEndian)
        : path_(path), text_(text), pos_(offset), ascii_(ascii), bigEndian_(bigEndian) {}

    /// Next value of `type`, as a double (exact for every integer type of PLY).
    double read(const std::string& type, const std::string& what) {
        if (ascii_) {
            while (pos_ < text_.size() && std::isspace((unsigned char)text_[pos_]))
                ++pos_;
            size_t start = pos_;
            while (pos_ < text_.size() && !std::isspace((unsigned char)text_[pos_]))
                ++pos_;
            if (start == pos_)
                fail(path_, "truncated: the file ends inside " + what);
            std::string word = text_.substr(start, pos_ - start);
            auto value = parseNumber(word);
            if (!value)
                fail(path_, what + ": '" + word + "' is not a number");
            return *value;
        }
        const int size = plyTypeSize(type);
        if (pos_ + size_t(size) > text_.size())
            fail(path_, "truncated: the file ends inside " + what);
        unsigned char b[8];
        std::memcpy(b, text_.data() + pos_, size_t(size));
        pos_ += size_t(size);
        const bool hostBig = std::endian::native == std::endian::big;
        if (bigEndian_ != hostBig)
            std::reverse(b, b + size);
        auto as = [&](auto zero) {
            decltype(zero) v;
            std::memcpy(&v, b, sizeof v);
            return double(v);
        };
        if (type == "char" || type == "int8")
            return as(int8_t{});
        if (type == "uchar" || type == "uint8")
            return as(uint8_t{});
        if (type == "short" || type == "int16")
            return as(int16_t{});
        if (type == "ushort" || type == "uint16")
            return as(uint16_t{});
        if (type == "int" || type == "int32")
            return as(int32_t{});
        if (type == "uint" || type == "uint32")
            return as(uint32_t{});
        if (type == "float" || type == "float32")
            return as(float{});
        return as(double{});
    }

private:
    const std::string& path_;
    const std::string& text_;
    size_t pos_;
    bool ascii_;
    bool bigEndian_;
};

void scanPly(const std::string& path, const std::string& text) {
    size_t pos = 0;
    size_t lineNo = 0;
    auto nextLine = [&](std::string& out) {
        if (pos >= text.size())
            return false;
        size_t end = text.find('\n', pos);
        if (end == std::string::npos)
            end = text.size();
        out = text.substr(pos, end - pos);
        if (!out.empty() && out.back() == '\r')
            out.pop_back();
        pos = end + 1;
        ++lineNo;
        return true;
    };
    std::string line;
    if (!nextLine(line) || line != "ply")
        fail(path, "not a PLY file (the first line must be 'ply')");
    std::string format;
    std::vector<PlyElement> elements;
    bool ended = false;
    while (nextLine(line)) {
        auto words = splitWords(line);
        if (words.empty() || words[0] == "comment" || words[0] == "obj_info")
            continue;
        if (words[0] == "end_header") {
            ended = true;
            break;
        }
        if (words[0] == "format") {
            // OpenMesh reads the version as a number; one that is not left its header loop
            // spinning forever on the failed stream (found by fuzz_mesh).
            if (words.size() != 3 || !parseNumber(words[2]))
                failAt(path, lineNo,
                       "malformed format line '" + line +
                           "' (expected 'format ascii|binary_little_endian|"
                           "binary_big_endian 1.0')");
            format = words[1];
        } else if (words[0] == "element") {
            if (words.size() != 3)
                failAt(path, lineNo, "malformed element line '" + line + "'");
            auto count = parseInteger(words[2]);
            if (!count || *count < 0 || *count > kMaxCount)
                failAt(path, lineNo, "invalid element count '" + words[2] + "'");
            elements.push_back({words[1], *count, {}});
        } else if (words[0] == "property") {
            if (elements.empty())
                failAt(path, lineNo, "property before any element");
            PlyProperty p;
            if (words.size() == 5 && words[1] == "list") {
                p = {words[4], true, words[2], words[3]};
                if (plyTypeSize(p.countType) == 0 || plyTypeSize(p.valueType) == 0)
                    failAt(path, lineNo, "unknown property type in '" + line + "'");
            } else if (words.size() == 3) {
                p = {words[2], false, "", words[1]};
                if (plyTypeSize(p.valueType) == 0)
                    failAt(path, lineNo, "unknown property type '" + words[1] + "'");
            } else {
                failAt(path, lineNo, "malformed property line '" + line + "'");
            }
            elements.back().properties.push_back(p);
        }
        // Any other header line (some exporters write free text) is ignored, as OpenMesh does.
    }
    if (!ended)
        fail(path, "truncated: no 'end_header' line");
    bool ascii = format == "ascii";
    bool bigEndian = format == "binary_big_endian";
    if (!ascii && !bigEndian && format != "binary_little_endian")
        fail(path, "unknown PLY format '" + format + "'");

    long long vertexCount = 0;
    for (const auto& e : elements)
        if (e.name == "vertex")
            vertexCount = e.count;
    PlyBody body(path, text, pos, ascii, bigEndian);
    for (const auto& e : elements) {
        for (long long i = 0; i < e.count; ++i) {
            const std::string what = e.name + " " + std::to_string(i);
            for (const auto& p : e.properties) {
                if (!p.isList) {
                    double value = body.read(p.valueType, what);
                    if (e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z") &&
                        !std::isfinite(value))
                        fail(path, "vertex " + std::to_string(i) +
                                       " has a non-finite coordinate (" + p.name + ")");
                    // Float colours are fractions; OpenMesh casts them to bytes, which is
                    // undefined outside [0, 1].
                    if (e.name == "vertex" &&
                        (p.name == "red" || p.name == "green" || p.name == "blue" ||
                         p.name == "alpha") &&
                        (p.valueType == "float" || p.valueType == "float32" ||
                         p.valueType == "double" || p.valueType == "float64") &&
                        !(value >= 0.0 && value <= 1.0))
                        fail(path, "vertex " + std::to_string(i) + " has colour component " +
                                       p.name + " = " + std::to_string(value) +
                                       ": components must be in [0, 1]");
                    continue;
                }
                double count = body.read(p.countType, what);
                if (!(count >= 0) || count != std::floor(count) || count > 1e6)
                    fail(path, what + ": invalid list length");
                const bool indices =
                    e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
                if (indices && count < 3)
                    fail(path, "face " + std::to_string(i) + " has " + std::to_string(long(count)) +
                                   " vertices, needs at least 3");
                for (long k = 0; k < long(count); ++k) {
                    double value = body.read(p.valueType, what);
                    if (indices && (!(value >= 0) || value >= double(vertexCount) ||
                                    value != std::floor(value)))
                        fail(path, "face " + std::to_string(i) + ": vertex index " +
                                       std::to_string(value) + " is out of range [0, " +
                                       std::to_string(vertexCount) + ")");
                }
            }
        }
    }
}

// ---- STL: binary is 80 + 4 + 50·n bytes; ascii is solid / facet / vertex x y z ------------
void scanStl(const std::string& path, const std::string& text) {
    if (text.size() >= 84) {
        uint32_t n = 0;
        std::memcpy(&n, text.data() + 80, 4); // little endian by definition of the format
        if constexpr (std::endian::native == std::endian::big)
            n = __builtin_bswap32(n);
        if (84 + 50 * uint64_t(n) == text.size()) {
            if (n == 0)
                fail(path, "mesh has no faces (binary STL with 0 triangles)");
            for (uint32_t t = 0; t < n; ++t) {
                for (int k = 0; k < 9; ++k) {
                    float c;
                    std::memcpy(&c, text.data() + 84 + 50 * size_t(t) + 12 + 4 * size_t(k), 4);
                    if (!std::isfinite(c))
                        fail(path, "triangle " + std::to_string(t) +
                                       " has a non-finite vertex coordinate");
                }
            }
            return;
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
    std::istringstream in(text);
    std::string line;
    size_t lineNo = 0;
    size_t facets = 0, vertices = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        auto words = splitWords(line);
        if (words.empty())
            continue;
        if (words[0] == "facet")
            ++facets;
        if (words[0] == "vertex") {
            if (words.size() < 4)
                failAt(path, lineNo, "vertex needs 3 coordinates");
            for (size_t k = 1; k <= 3; ++k) {
                auto value = parseNumber(words[k]);
                if (!value)
                    failAt(path, lineNo, "coordinate '" + words[k] + "' is not a number");
                if (!std::isfinite(*value))
                    failAt(path, lineNo, "vertex has a non-finite coordinate (" + words[k] + ")");
            }
            ++vertices;
        }
    }
    if (facets == 0)
        fail(path, "mesh has no faces (no 'facet' in the STL text)");
    if (vertices != 3 * facets)
        fail(path, "malformed STL: " + std::to_string(facets) + " facets but " +
                       std::to_string(vertices) + " vertices (truncated?)");
}

/// Sends OpenMesh's omerr/omlog/omout into a string for the lifetime of the object, so a
/// failed read shows our message only. OpenMesh's streams are process-wide and write to
/// std::cerr, std::clog and std::cout; their buffers are swapped for ours meanwhile (callers
/// hold the read mutex; nodes run one at a time, so nothing else prints during a read).
/// The streams are not disconnected and reconnected: OpenMesh's mostream::disconnect never
/// deletes the target that connect allocated, which leaked three objects per read.
class CaptureOpenMeshOutput {
public:
    CaptureOpenMeshOutput() {
        for (int s = 0; s < 3; ++s)
            saved_[s] = streamAt(s).rdbuf(text_.rdbuf());
    }
    ~CaptureOpenMeshOutput() {
        flushOpenMesh();
        for (int s = 0; s < 3; ++s)
            streamAt(s).rdbuf(saved_[s]);
    }
    CaptureOpenMeshOutput(const CaptureOpenMeshOutput&) = delete;
    CaptureOpenMeshOutput& operator=(const CaptureOpenMeshOutput&) = delete;
    std::string text() {
        flushOpenMesh();
        return text_.str();
    }

private:
    static std::ostream& streamAt(int s) {
        return s == 0 ? std::cerr : s == 1 ? std::clog : std::cout;
    }
    static void flushOpenMesh() {
        ::omerr().flush();
        ::omlog().flush();
        ::omout().flush();
    }
    std::ostringstream text_;
    std::streambuf* saved_[3] = {};
};

std::string firstLine(const std::string& text) {
    std::string line = text.substr(0, text.find('\n'));
    return line;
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

    const std::string text = readWholeFile(path);
    if (text.empty())
        fail(path, "file is empty");
    std::string cleanOff;
    if (ext == ".obj")
        scanObj(path, text);
    else if (ext == ".off")
        cleanOff = scanOff(path, text);
    else if (ext == ".ply")
        scanPly(path, text);
    else
        scanStl(path, text);

    ReadMesh om;
    om.request_vertex_colors();
    OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexColor;
    bool ok = false;
    std::string messages;
    {
        // OpenMesh's reader registry and message streams are process-wide.
        static std::mutex readMutex;
        std::lock_guard<std::mutex> lock(readMutex);
        CaptureOpenMeshOutput capture;
        try {
            if (!cleanOff.empty()) {
                std::istringstream stream(cleanOff);
                ok = OpenMesh::IO::read_mesh(om, stream, ".off", options);
            } else {
                ok = OpenMesh::IO::read_mesh(om, path, options);
            }
        } catch (const std::exception& e) {
            messages = std::string("OpenMesh: ") + e.what() + "\n";
            ok = false;
        }
        messages += capture.text();
    }
    if (!ok)
        fail(path, "OpenMesh could not read the file" +
                       (messages.empty() ? std::string() : " (" + firstLine(messages) + ")"));
    if (messages.find("invalid vertex index") != std::string::npos)
        fail(path, "a face refers to a vertex that does not exist (index out of range)");

    Mesh mesh;
    mesh.space = Space::Object;
    mesh.positions.reserve(om.n_vertices());
    for (auto vh : om.vertices()) {
        const auto& p = om.point(vh);
        Vec4 pObject(p[0], p[1], p[2], 1.0);
        if (!isFinite(pObject))
            fail(path, "vertex " + std::to_string(vh.idx()) + " has a non-finite coordinate");
        mesh.positions.push_back(pObject);
    }
    // STL has no vertex colours (OpenMesh leaves the requested flag set for it).
    if (ext != ".stl" && options.check(OpenMesh::IO::Options::VertexColor) &&
        om.has_vertex_colors()) {
        mesh.colors.reserve(om.n_vertices());
        for (auto vh : om.vertices()) {
            const auto& c = om.color(vh);
            Vec3 rgb;
            for (int k = 0; k < 3; ++k) {
                const float f = c[k];
                if (!(f >= 0.0f && f <= 1.0f))
                    fail(path, "vertex " + std::to_string(vh.idx()) + " has colour (" +
                                   std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " +
                                   std::to_string(c[2]) + "): components must be in [0, 1]");
                // A byte colour b arrives as b · (1/255) in float: give it as the exact b/255.
                const double byte = std::round(double(f) * 255.0);
                rgb[k] = float(byte) * (1.0f / 255.0f) == f ? byte / 255.0 : double(f);
            }
            mesh.colors.push_back(rgb);
        }
    }
    std::vector<uint32_t> ring;
    for (auto fh : om.faces()) {
        ring.clear();
        for (auto vh : om.fv_range(fh))
            ring.push_back(uint32_t(vh.idx()));
        // Fan (v0, vi, vi+1): keeps the polygon's winding.
        for (size_t i = 1; i + 1 < ring.size(); ++i) {
            mesh.indices.insert(mesh.indices.end(), {ring[0], ring[i], ring[i + 1]});
        }
    }
    if (mesh.indices.empty())
        fail(path, "mesh has no faces");
    mesh.faceIds.resize(mesh.triangleCount());
    for (size_t f = 0; f < mesh.faceIds.size(); ++f)
        mesh.faceIds[f] = uint32_t(f);
    return mesh;
}

} // namespace rf
