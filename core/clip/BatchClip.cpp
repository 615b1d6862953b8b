#include "core/clip/BatchClip.h"

#include "core/clip/ClipPlanes.h"

#include <limits>
#include <utility>

namespace rf {

namespace {

using namespace detail;

constexpr uint32_t kUnassigned = std::numeric_limits<uint32_t>::max();

template <class V>
void checkPerVertex(const char* fn, const char* name, const SharedArray<V>& a, size_t n) {
    if (!a.empty() && a.size() != n)
        throw InputError(std::string(fn) + ": mesh has " + std::to_string(a.size()) + " " + name +
                         " for " + std::to_string(n) + " vertices");
}

template <class V>
void checkPerFace(const char* fn, const char* name, const SharedArray<V>& a, size_t n) {
    if (!a.empty() && a.size() != n)
        throw InputError(std::string(fn) + ": mesh has " + std::to_string(a.size()) + " " + name +
                         " for " + std::to_string(n) + " triangles");
}

void checkMesh(const char* fn, const Mesh& in) {
    if (in.indices.size() % 3 != 0)
        throw InputError(std::string(fn) + ": mesh index count " +
                         std::to_string(in.indices.size()) + " is not a multiple of 3");
    const size_t nv = in.vertexCount(), nt = in.triangleCount();
    checkPerVertex(fn, "normals", in.normals, nv);
    checkPerVertex(fn, "colors", in.colors, nv);
    checkPerVertex(fn, "texcoords", in.texcoords, nv);
    checkPerVertex(fn, "shadePositions", in.shadePositions, nv);
    checkPerVertex(fn, "shadeNormals", in.shadeNormals, nv);
    checkPerFace(fn, "faceIds", in.faceIds, nt);
    checkPerFace(fn, "faceNormals", in.faceNormals, nt);
    checkPerFace(fn, "faceColors", in.faceColors, nt);
    checkPerFace(fn, "faceMaterials", in.faceMaterials, nt);
    if (const size_t i = firstIndexAtLeast(in.indices.data(), in.indices.size(), nv);
        i < in.indices.size())
        throw InputError(std::string(fn) + ": triangle " + std::to_string(i / 3) + " uses vertex " +
                         std::to_string(in.indices[i]) + " of " + std::to_string(nv));
}

/// Builds the output mesh: shared copies of input vertices, interpolated cut vertices, and
/// per-face data copied from the source triangle. The walk over the triangles only numbers
/// the output's vertices and records where each comes from (an input vertex, or a cut); the
/// arrays are then filled one at a time by finish() (one pass per array instead of a
/// push_back into every array per vertex and per face).
struct MeshBuilder {
    const Mesh& in;
    Mesh& out;
    std::vector<uint32_t> remap;
    /// Per output vertex, the input vertex it copies, or kUnassigned for the next cut.
    std::vector<uint32_t> sources;
    struct Cut {
        uint32_t tri[3];
        Vec3 b;       ///< the cut's weights of tri's vertices
        Vec4 position; ///< the clipper's
    };
    std::vector<Cut> cuts;
    std::vector<uint32_t> indices;
    std::vector<uint32_t> faces; ///< per output triangle, the input's face it comes from

    MeshBuilder(const Mesh& input, Mesh& output)
        : in(input), out(output), remap(input.vertexCount(), kUnassigned) {
        out = meshSettingsOf(in);
        // Room for the common case, most triangles kept whole: no regrowth and copying.
        sources.reserve(in.vertexCount());
        indices.reserve(in.indices.size());
        faces.reserve(in.triangleCount());
    }

    uint32_t shareVertex(uint32_t i) {
        if (remap[i] == kUnassigned) {
            remap[i] = uint32_t(sources.size());
            sources.push_back(i);
        }
        return remap[i];
    }

    /// A vertex at weights b of tri's, at the clipper's `position`.
    uint32_t cutVertex(const uint32_t tri[3], const Vec3& b, const Vec4& position) {
        const auto index = uint32_t(sources.size());
        sources.push_back(kUnassigned);
        cuts.push_back({{tri[0], tri[1], tri[2]}, b, position});
        return index;
    }

    void addTriangle(size_t face, uint32_t a, uint32_t b, uint32_t c) {
        indices.push_back(a); // push_back inlines; a range insert is a call per triangle
        indices.push_back(b);
        indices.push_back(c);
        faces.push_back(uint32_t(face));
    }

    void addPolygon(size_t face, const uint32_t tri[3], const ClippedPolygon& poly) {
        std::array<uint32_t, kMaxClipVertices> ids{};
        for (int i = 0; i < poly.count; ++i) {
            const ClipVertex& v = poly.vertices[size_t(i)];
            ids[size_t(i)] =
                v.corner >= 0 ? shareVertex(tri[v.corner]) : cutVertex(tri, v.bary, v.position);
        }
        for (int i = 1; i + 1 < poly.count; ++i)
            addTriangle(face, ids[0], ids[size_t(i)], ids[size_t(i + 1)]);
    }

    /// The output's per-vertex array of `from` (empty stays empty): a copy of the input
    /// vertex's value, or a = b0·a0 + b1·a1 + b2·a2 at a cut.
    template <class V> std::vector<V> vertexArray(const SharedArray<V>& from) const {
        std::vector<V> a;
        if (from.empty())
            return a;
        const V* v = from.data();
        a.resize(sources.size());
        size_t cut = 0;
        for (size_t k = 0; k < sources.size(); ++k) {
            if (const uint32_t i = sources[k]; i != kUnassigned) {
                a[k] = v[i];
            } else {
                const Cut& c = cuts[cut++];
                a[k] = c.b.x * v[c.tri[0]] + c.b.y * v[c.tri[1]] + c.b.z * v[c.tri[2]];
            }
        }
        return a;
    }

    /// The output's per-face array of `from`: the source triangle's value.
    template <class V> std::vector<V> faceArray(const SharedArray<V>& from) const {
        std::vector<V> a;
        if (from.empty())
            return a;
        const V* v = from.data();
        a.resize(faces.size());
        for (size_t t = 0; t < faces.size(); ++t)
            a[t] = v[faces[t]];
        return a;
    }

    void finish() {
        std::vector<Vec4> positions(sources.size());
        const Vec4* p = in.positions.data();
        for (size_t k = 0, cut = 0; k < sources.size(); ++k)
            positions[k] = sources[k] != kUnassigned ? p[sources[k]] : cuts[cut++].position;
        out.positions = std::move(positions);
        out.normals = vertexArray(in.normals);
        out.colors = vertexArray(in.colors);
        out.texcoords = vertexArray(in.texcoords);
        out.shadePositions = vertexArray(in.shadePositions);
        out.shadeNormals = vertexArray(in.shadeNormals);
        out.indices = std::move(indices);
        out.faceNormals = faceArray(in.faceNormals);
        out.faceColors = faceArray(in.faceColors);
        out.faceMaterials = faceArray(in.faceMaterials);
        out.faceIds = in.faceIds.empty() ? std::move(faces) : faceArray(in.faceIds);
    }
};

void count(ClipCounters& c, ClipOutcome outcome) {
    switch (outcome) {
    case ClipOutcome::TrivialAccept: ++c.triviallyAccepted; break;
    case ClipOutcome::TrivialReject: ++c.triviallyRejected; break;
    case ClipOutcome::Clipped: ++c.clipped; break;
    case ClipOutcome::Rejected: ++c.clippedAway; break;
    }
}

/// Per-vertex outcodes in the working precision, so a triangle's trivial accept/reject costs
/// two bit operations and the clipper only runs on triangles that straddle a plane.
template <class Planes, class Get>
std::vector<unsigned> vertexCodes(const Mesh& in, const Planes& planes, unsigned mask, Get get) {
    using Point = typename Planes::Point;
    std::vector<unsigned> codes(in.vertexCount());
    for (size_t i = 0; i < codes.size(); ++i)
        codes[i] = codeOf(planes, Point(get(in.positions[i])), mask);
    return codes;
}

template <class ClipFn>
Mesh clipMesh(const Mesh& in, const std::vector<unsigned>& codes, ClipCounters& counters,
              ClipFn clipOne) {
    Mesh out;
    counters = ClipCounters{};
    counters.primitivesIn = in.triangleCount();
    bool allInside = true;
    for (size_t i = 0; i < in.indices.size() && allInside; ++i)
        allInside = codes[in.indices[i]] == 0;
    if (allInside) {
        // Everything inside: a pass-through, same vertex order, nothing rounded, every array
        // shared with the input.
        out = in;
        if (out.faceIds.empty() && in.triangleCount() > 0) {
            std::vector<uint32_t> ids(in.triangleCount());
            for (size_t f = 0; f < ids.size(); ++f)
                ids[f] = uint32_t(f);
            out.faceIds = std::move(ids);
        }
        counters.triviallyAccepted = counters.primitivesOut = in.triangleCount();
        return out;
    }
    // Otherwise vertices are renumbered in order of first use; unused ones are dropped.
    MeshBuilder builder(in, out);
    const uint32_t* indices = in.indices.data();
    const unsigned* code = codes.data();
    for (size_t f = 0; f < in.triangleCount(); ++f) {
        const uint32_t tri[3] = {indices[3 * f], indices[3 * f + 1], indices[3 * f + 2]};
        const unsigned c0 = code[tri[0]], c1 = code[tri[1]], c2 = code[tri[2]];
        if ((c0 | c1 | c2) == 0) {
            ++counters.triviallyAccepted;
            builder.addTriangle(f, builder.shareVertex(tri[0]), builder.shareVertex(tri[1]),
                                builder.shareVertex(tri[2]));
            continue;
        }
        if ((c0 & c1 & c2) != 0) {
            ++counters.triviallyRejected;
            continue;
        }
        const ClippedPolygon poly = clipOne(tri);
        count(counters, poly.outcome);
        if (poly.count >= 3)
            builder.addPolygon(f, tri, poly);
    }
    builder.finish();
    counters.primitivesOut = out.triangleCount();
    return out;
}

void checkPositions(const char* fn, const Mesh& in, Precision precision) {
    for (size_t i = 0; i < in.positions.size(); ++i) {
        const Vec4& p = in.positions[i];
        // The message (and its string) only for a point that fails.
        const bool ok =
            isFinite(p) && (precision == Precision::Float64 || isFinite(Vec4(glm::vec4(p))));
        if (!ok)
            checkPoint(fn, ("positions[" + std::to_string(i) + "]").c_str(), p, precision);
    }
}

} // namespace

Mesh clipMeshHomogeneous(const Mesh& in, ClipMethod method, double guardBand, Precision precision,
                         ClipCounters& counters) {
    const char* fn = "clipMeshHomogeneous";
    checkMesh(fn, in);
    checkPositions(fn, in, precision);
    const double g = method == ClipMethod::GuardBand ? guardBand : 1.0;
    if (!std::isfinite(g) || g < 1.0)
        throw InputError(std::string(fn) + ": guard-band factor must be finite and >= 1, got " +
                         formatNumber(g));
    const auto identity = [](const Vec4& p) { return p; };
    std::vector<unsigned> codes;
    if (precision == Precision::Float32) {
        HomogeneousPlanes<float> planes;
        planes.g = float(g);
        planes.reversed = in.depthRange == DepthRange::Reversed;
        codes = vertexCodes(in, planes, kClipPlanesAll, identity);
    } else {
        HomogeneousPlanes<double> planes;
        planes.g = g;
        planes.reversed = in.depthRange == DepthRange::Reversed;
        codes = vertexCodes(in, planes, kClipPlanesAll, identity);
    }
    return clipMesh(in, codes, counters, [&](const uint32_t tri[3]) {
        const std::array<Vec4, 3> p{in.positions[tri[0]], in.positions[tri[1]],
                                    in.positions[tri[2]]};
        return clipTriangleHomogeneous(p, kClipPlanesAll, precision, g, kDefaultWEpsilon,
                                       in.depthRange);
    });
}

Mesh clipMeshFrustum(const Mesh& in, const Frustum& frustum, Precision precision,
                     ClipCounters& counters) {
    const char* fn = "clipMeshFrustum";
    checkMesh(fn, in);
    checkPositions(fn, in, precision);
    checkFrustumPlanes(fn, frustum.planes);
    const auto xyz = [](const Vec4& p) { return Vec3(p); };
    std::vector<unsigned> codes;
    if (precision == Precision::Float32)
        codes = vertexCodes(in, GeneralPlanes<float>(frustum.planes), 0x3Fu, xyz);
    else
        codes = vertexCodes(in, GeneralPlanes<double>(frustum.planes), 0x3Fu, xyz);
    return clipMesh(in, codes, counters, [&](const uint32_t tri[3]) {
        const std::array<Vec3, 3> p{Vec3(in.positions[tri[0]]), Vec3(in.positions[tri[1]]),
                                    Vec3(in.positions[tri[2]])};
        ClippedPolygon poly = clipTriangleFrustum(p, frustum, precision);
        // w is carried like an attribute; when the three agree (w = 1 in camera space) it is
        // copied, so the weights' rounding does not turn 1 into 1 − ε.
        const double w0 = in.positions[tri[0]].w, w1 = in.positions[tri[1]].w,
                     w2 = in.positions[tri[2]].w;
        for (int i = 0; i < poly.count; ++i) {
            ClipVertex& v = poly.vertices[size_t(i)];
            const Vec3& b = v.bary;
            v.position.w = v.corner >= 0          ? in.positions[tri[v.corner]].w
                           : w0 == w1 && w1 == w2 ? w0
                                                  : b.x * w0 + b.y * w1 + b.z * w2;
        }
        return poly;
    });
}

namespace {

void checkLines(const char* fn, const Lines& in) {
    if (in.points.size() % 2 != 0)
        throw InputError(std::string(fn) + ": lines have an odd number of points (" +
                         std::to_string(in.points.size()) + ")");
    const size_t n = in.segmentCount();
    auto perSegment = [&](const char* name, size_t size) {
        if (size != 0 && size != n)
            throw InputError(std::string(fn) + ": lines have " + std::to_string(size) + " " + name +
                             " for " + std::to_string(n) + " segments");
    };
    perSegment("colors", in.colors.size());
    perSegment("ids", in.ids.size());
    perSegment("labels", in.labels.size());
}

/// Runs `clipOne(a, b) -> (outcome, a', b')` on every segment and keeps what is visible.
template <class ClipFn>
Lines clipLinesWith(const char* fn, const Lines& in, ClipCounters& counters, ClipFn clipOne) {
    checkLines(fn, in);
    Lines out;
    out.space = in.space;
    counters = ClipCounters{};
    counters.primitivesIn = in.segmentCount();
    for (size_t s = 0; s < in.segmentCount(); ++s) {
        Vec4 a = in.points[2 * s], b = in.points[2 * s + 1];
        const ClipOutcome outcome = clipOne(a, b);
        count(counters, outcome);
        if (outcome != ClipOutcome::TrivialAccept && outcome != ClipOutcome::Clipped)
            continue;
        out.points.push_back(a);
        out.points.push_back(b);
        if (!in.colors.empty())
            out.colors.push_back(in.colors[s]);
        out.ids.push_back(in.ids.empty() ? uint32_t(s) : in.ids[s]);
        if (!in.labels.empty())
            out.labels.push_back(in.labels[s]);
    }
    counters.primitivesOut = out.segmentCount();
    return out;
}

/// The coordinates a clipper did not see, as (1 − t)·a + t·b at the clipped parameters.
Vec4 carry(const Vec4& a, const Vec4& b, double t) { return (1.0 - t) * a + t * b; }

} // namespace

Lines clipLinesHomogeneous(const Lines& in, LineClipMethod method, Precision precision,
                           ClipCounters& counters) {
    return clipLinesWith("clipLinesHomogeneous", in, counters, [&](Vec4& a, Vec4& b) {
        const LineClipHomogeneous r = method == LineClipMethod::CohenSutherland
                                          ? cohenSutherlandClip(a, b, precision)
                                          : liangBarskyClip(a, b, precision);
        a = r.p0, b = r.p1;
        return r.outcome;
    });
}

Lines clipLines2D(const Lines& in, const ClipWindow2D& window, LineClipMethod method,
                  Precision precision, ClipCounters& counters) {
    return clipLinesWith("clipLines2D", in, counters, [&](Vec4& a, Vec4& b) {
        const LineClip2D r = method == LineClipMethod::CohenSutherland
                                 ? cohenSutherland2D(Vec2(a), Vec2(b), window, precision)
                                 : liangBarsky2D(Vec2(a), Vec2(b), window, precision);
        if (r.visible()) {
            const Vec4 a1 = carry(a, b, r.t0), b1 = carry(a, b, r.t1);
            a = Vec4(r.p0, a1.z, a1.w), b = Vec4(r.p1, b1.z, b1.w);
        }
        return r.outcome;
    });
}

Lines clipLines3D(const Lines& in, const ClipBox3D& box, LineClipMethod method, Precision precision,
                  ClipCounters& counters) {
    return clipLinesWith("clipLines3D", in, counters, [&](Vec4& a, Vec4& b) {
        const LineClip3D r = method == LineClipMethod::CohenSutherland
                                 ? cohenSutherland3D(Vec3(a), Vec3(b), box, precision)
                                 : liangBarsky3D(Vec3(a), Vec3(b), box, precision);
        if (r.visible()) {
            const double wa = carry(a, b, r.t0).w, wb = carry(a, b, r.t1).w;
            a = Vec4(r.p0, wa), b = Vec4(r.p1, wb);
        }
        return r.outcome;
    });
}

} // namespace rf
