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
/// per-face data copied from the source triangle. The arrays grow as plain vectors and are
/// handed to the mesh by finish().
struct MeshBuilder {
    const Mesh& in;
    Mesh& out;
    std::vector<uint32_t> remap;
    std::vector<Vec4> positions;
    std::vector<Vec3> normals, colors, shadePositions, shadeNormals;
    std::vector<Vec2> texcoords;
    std::vector<uint32_t> indices, faceIds;
    std::vector<Vec3> faceNormals, faceColors;
    std::vector<uint32_t> faceMaterials;
    // The input's arrays, null where empty: read through a SharedArray, each access would
    // load its buffer's address again.
    const Vec4* inPositions;
    const Vec3 *inNormals, *inColors, *inShadePositions, *inShadeNormals;
    const Vec2* inTexcoords;
    const uint32_t* inFaceIds;
    const Vec3 *inFaceNormals, *inFaceColors;
    const uint32_t* inFaceMaterials;

    template <class A> static const typename A::value_type* dataOrNull(const A& a) {
        return a.empty() ? nullptr : a.data();
    }

    MeshBuilder(const Mesh& input, Mesh& output)
        : in(input), out(output), remap(input.vertexCount(), kUnassigned),
          inPositions(input.positions.data()), inNormals(dataOrNull(input.normals)),
          inColors(dataOrNull(input.colors)), inShadePositions(dataOrNull(input.shadePositions)),
          inShadeNormals(dataOrNull(input.shadeNormals)), inTexcoords(dataOrNull(input.texcoords)),
          inFaceIds(dataOrNull(input.faceIds)), inFaceNormals(dataOrNull(input.faceNormals)),
          inFaceColors(dataOrNull(input.faceColors)),
          inFaceMaterials(dataOrNull(input.faceMaterials)) {
        out = meshSettingsOf(in);
        // Room for the common case, most triangles kept whole: no regrowth and copying.
        const size_t nv = in.vertexCount(), nf = in.triangleCount();
        positions.reserve(nv);
        for (auto [array, source] : {std::pair{&normals, &in.normals},
                                     {&colors, &in.colors},
                                     {&shadePositions, &in.shadePositions},
                                     {&shadeNormals, &in.shadeNormals}})
            if (!source->empty())
                array->reserve(nv);
        if (!in.texcoords.empty())
            texcoords.reserve(nv);
        indices.reserve(3 * nf);
        faceIds.reserve(nf);
        if (!in.faceNormals.empty())
            faceNormals.reserve(nf);
        if (!in.faceColors.empty())
            faceColors.reserve(nf);
        if (!in.faceMaterials.empty())
            faceMaterials.reserve(nf);
    }

    [[gnu::flatten]] uint32_t shareVertex(uint32_t i) {
        if (remap[i] != kUnassigned)
            return remap[i];
        const auto index = uint32_t(positions.size());
        positions.push_back(inPositions[i]);
        if (inNormals)
            normals.push_back(inNormals[i]);
        if (inColors)
            colors.push_back(inColors[i]);
        if (inTexcoords)
            texcoords.push_back(inTexcoords[i]);
        if (inShadePositions)
            shadePositions.push_back(inShadePositions[i]);
        if (inShadeNormals)
            shadeNormals.push_back(inShadeNormals[i]);
        remap[i] = index;
        return index;
    }

    /// a = b0·a0 + b1·a1 + b2·a2 for every per-vertex array; `position` is the clipper's.
    uint32_t cutVertex(const uint32_t tri[3], const Vec3& b, const Vec4& position) {
        auto mix = [&](const auto& a) {
            return b.x * a[tri[0]] + b.y * a[tri[1]] + b.z * a[tri[2]];
        };
        const auto index = uint32_t(positions.size());
        positions.push_back(position);
        if (inNormals)
            normals.push_back(mix(inNormals));
        if (inColors)
            colors.push_back(mix(inColors));
        if (inTexcoords)
            texcoords.push_back(mix(inTexcoords));
        if (inShadePositions)
            shadePositions.push_back(mix(inShadePositions));
        if (inShadeNormals)
            shadeNormals.push_back(mix(inShadeNormals));
        return index;
    }

    void addTriangle(size_t face, uint32_t a, uint32_t b, uint32_t c) {
        indices.push_back(a); // push_back inlines; a range insert is a call per triangle
        indices.push_back(b);
        indices.push_back(c);
        faceIds.push_back(inFaceIds ? inFaceIds[face] : uint32_t(face));
        if (inFaceNormals)
            faceNormals.push_back(inFaceNormals[face]);
        if (inFaceColors)
            faceColors.push_back(inFaceColors[face]);
        if (inFaceMaterials)
            faceMaterials.push_back(inFaceMaterials[face]);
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

    void finish() {
        out.positions = std::move(positions);
        out.normals = std::move(normals);
        out.colors = std::move(colors);
        out.texcoords = std::move(texcoords);
        out.shadePositions = std::move(shadePositions);
        out.shadeNormals = std::move(shadeNormals);
        out.indices = std::move(indices);
        out.faceIds = std::move(faceIds);
        out.faceNormals = std::move(faceNormals);
        out.faceColors = std::move(faceColors);
        out.faceMaterials = std::move(faceMaterials);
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
