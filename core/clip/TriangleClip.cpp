#include "core/clip/TriangleClip.h"

#include "core/clip/ClipPlanes.h"

#include <utility>

namespace rf {

namespace {

using namespace detail;

/// A convex polygon in the working precision, with bary weights and corner tags.
template <class Point> struct Poly {
    using T = typename Point::value_type;
    std::array<Point, kMaxClipVertices> p{};
    std::array<V3<T>, kMaxClipVertices> b{};
    std::array<int, kMaxClipVertices> corner{};
    int n = 0;
    void push(const Point& q, const V3<T>& w, int c) {
        // A convex polygon gains at most one vertex per plane; a polygon made slightly
        // non-convex by rounding could ask for more, and is then truncated, never overrun.
        if (n < kMaxClipVertices) {
            p[size_t(n)] = q, b[size_t(n)] = w, corner[size_t(n)] = c;
            ++n;
        }
    }
};

/// One Sutherland–Hodgman stage: keeps the part of `in` with d_k ≥ 0. Returns false (and
/// leaves `out` alone) when every vertex is inside.
template <class Planes>
bool clipByPlane(const Poly<typename Planes::Point>& in, Poly<typename Planes::Point>& out,
                 const Planes& planes, int k) {
    using T = typename Planes::Point::value_type;
    std::array<T, kMaxClipVertices> d{};
    bool anyOut = false;
    for (int i = 0; i < in.n; ++i) {
        d[size_t(i)] = planes.dist(k, in.p[size_t(i)]);
        anyOut = anyOut || d[size_t(i)] < 0;
    }
    if (!anyOut)
        return false;
    out.n = 0;
    for (int i = 0; i < in.n; ++i) {
        const int j = i + 1 == in.n ? 0 : i + 1;
        const T di = d[size_t(i)], dj = d[size_t(j)];
        if (di >= 0)
            out.push(in.p[size_t(i)], in.b[size_t(i)], in.corner[size_t(i)]);
        // A vertex on the plane (d = 0) is kept as is; only a strict sign change makes a cut.
        if ((di > 0 && dj < 0) || (di < 0 && dj > 0)) {
            const size_t a = size_t(di > 0 ? i : j); // inside end
            const size_t o = size_t(di > 0 ? j : i); // outside end
            // t = d_in / (d_in − d_out): where the edge crosses d_k = 0, from the inside end.
            const T t = crossing(d[a], d[o]);
            typename Planes::Point q = lerp(in.p[a], in.p[o], t);
            planes.snap(k, q);
            out.push(q, lerp(in.b[a], in.b[o], t), -1);
        }
    }
    return true;
}

template <class Planes, class PointD>
ClippedPolygon clipTriangleT(const std::array<PointD, 3>& input, const Planes& planes,
                             unsigned mask, Vec4 (*toVec4)(const PointD&)) {
    using Point = typename Planes::Point;
    using T = typename Point::value_type;
    ClippedPolygon result;
    Poly<Point> a, b;
    unsigned codes[3];
    for (int i = 0; i < 3; ++i) {
        const Point q(input[size_t(i)]);
        V3<T> w(T(0));
        w[i] = T(1);
        a.push(q, w, i);
        codes[i] = codeOf(planes, q, mask);
    }
    auto emitInput = [&](ClipOutcome outcome) {
        result.outcome = outcome;
        result.count = 3;
        for (int i = 0; i < 3; ++i) {
            ClipVertex& v = result.vertices[size_t(i)];
            v.position = toVec4(input[size_t(i)]);
            v.bary = Vec3(0.0);
            v.bary[i] = 1.0;
            v.corner = i;
        }
        return result;
    };
    if ((codes[0] | codes[1] | codes[2]) == 0)
        return emitInput(ClipOutcome::TrivialAccept);
    if ((codes[0] & codes[1] & codes[2]) != 0)
        return result; // trivially rejected: every vertex outside one plane

    Poly<Point>* cur = &a;
    Poly<Point>* next = &b;
    for (int k : Planes::kOrder) {
        if (!((mask >> k) & 1u))
            continue;
        if (clipByPlane(*cur, *next, planes, k)) {
            std::swap(cur, next);
            if (cur->n < 3) {
                result.outcome = ClipOutcome::Rejected;
                return result;
            }
        }
    }
    result.outcome = ClipOutcome::Clipped;
    result.count = cur->n;
    for (int i = 0; i < cur->n; ++i) {
        ClipVertex& v = result.vertices[size_t(i)];
        v.corner = cur->corner[size_t(i)];
        // An untouched input vertex keeps its exact input position (also on the float path).
        v.position =
            v.corner >= 0 ? toVec4(input[size_t(v.corner)]) : toVec4(PointD(cur->p[size_t(i)]));
        v.bary = Vec3(cur->b[size_t(i)]);
    }
    return result;
}

Vec4 fromVec4(const Vec4& p) { return p; }
Vec4 fromVec3(const Vec3& p) { return Vec4(p, 1.0); }

void checkFrustumArgs(const char* fn, double near, double far) {
    if (!std::isfinite(near) || !std::isfinite(far) || !(near < far))
        throw InputError(std::string(fn) + ": needs finite near < far, got near " +
                         formatNumber(near) + ", far " + formatNumber(far));
}

void checkWindowArgs(const char* fn, double l, double r, double b, double t) {
    if (!(std::isfinite(l) && std::isfinite(r) && std::isfinite(b) && std::isfinite(t)) ||
        !(l < r) || !(b < t))
        throw InputError(std::string(fn) + ": needs finite l < r and b < t, got l " +
                         formatNumber(l) + ", r " + formatNumber(r) + ", b " + formatNumber(b) +
                         ", t " + formatNumber(t));
}

} // namespace

ClippedPolygon clipTriangleHomogeneous(std::span<const Vec4, 3> pClip, unsigned planeMask,
                                       Precision precision, double guardBand, double wEps,
                                       DepthRange range) {
    const char* fn = "clipTriangleHomogeneous";
    static const char* kNames[3] = {"pClip[0]", "pClip[1]", "pClip[2]"};
    for (int i = 0; i < 3; ++i)
        checkPoint(fn, kNames[i], pClip[size_t(i)], precision);
    if (!std::isfinite(guardBand) || guardBand < 1.0)
        throw InputError(std::string(fn) + ": guard-band factor must be finite and >= 1, got " +
                         formatNumber(guardBand));
    if (!std::isfinite(wEps) || wEps < 0)
        throw InputError(std::string(fn) + ": wEps must be finite and >= 0, got " +
                         formatNumber(wEps));
    const std::array<Vec4, 3> input{pClip[0], pClip[1], pClip[2]};
    const unsigned mask = planeMask & kClipPlanesAll;
    if (precision == Precision::Float32) {
        HomogeneousPlanes<float> planes;
        planes.g = float(guardBand);
        planes.wEps = float(wEps);
        planes.reversed = range == DepthRange::Reversed;
        return clipTriangleT(input, planes, mask, &fromVec4);
    }
    HomogeneousPlanes<double> planes;
    planes.g = guardBand;
    planes.wEps = wEps;
    planes.reversed = range == DepthRange::Reversed;
    return clipTriangleT(input, planes, mask, &fromVec4);
}

ClippedPolygon clipTriangleGuardBand(std::span<const Vec4, 3> pClip, double guardBand,
                                     Precision precision, double wEps, DepthRange range) {
    return clipTriangleHomogeneous(pClip, kClipPlanesAll, precision, guardBand, wEps, range);
}

Frustum makePerspectiveFrustum(double fovyDeg, double aspect, double near, double far) {
    const char* fn = "makePerspectiveFrustum";
    if (!std::isfinite(fovyDeg) || !(fovyDeg > 0.0 && fovyDeg < 180.0))
        throw InputError(std::string(fn) + ": fovy must be in (0, 180) degrees, got " +
                         formatNumber(fovyDeg));
    if (!std::isfinite(aspect) || !(aspect > 0.0))
        throw InputError(std::string(fn) + ": aspect must be > 0, got " + formatNumber(aspect));
    checkFrustumArgs(fn, near, far);
    if (!(near > 0.0))
        throw InputError(std::string(fn) + ": near must be > 0, got " + formatNumber(near));
    const double tanY = std::tan(glm::radians(fovyDeg) * 0.5);
    const double tanX = aspect * tanY;
    Frustum f;
    f.planes[kFrustumNear] = Vec4(0, 0, -1, -near); // −z − near ≥ 0
    f.planes[kFrustumFar] = Vec4(0, 0, 1, far);     // far + z ≥ 0
    f.planes[kFrustumLeft] = Vec4(1, 0, -tanX, 0);  // x ≥ tanX·z
    f.planes[kFrustumRight] = Vec4(-1, 0, -tanX, 0);
    f.planes[kFrustumBottom] = Vec4(0, 1, -tanY, 0);
    f.planes[kFrustumTop] = Vec4(0, -1, -tanY, 0);
    return f;
}

Frustum makeWindowFrustum(double l, double r, double b, double t, double near, double far) {
    const char* fn = "makeWindowFrustum";
    checkWindowArgs(fn, l, r, b, t);
    checkFrustumArgs(fn, near, far);
    if (!(near > 0.0))
        throw InputError(std::string(fn) + ": near must be > 0, got " + formatNumber(near));
    // The side planes pass through the eye and the window edges on z = −near, e.g. the left
    // one x ≥ l·(−z)/near, written near·x + l·z ≥ 0.
    Frustum f;
    f.planes[kFrustumNear] = Vec4(0, 0, -1, -near);
    f.planes[kFrustumFar] = Vec4(0, 0, 1, far);
    f.planes[kFrustumLeft] = Vec4(near, 0, l, 0);
    f.planes[kFrustumRight] = Vec4(-near, 0, -r, 0);
    f.planes[kFrustumBottom] = Vec4(0, near, b, 0);
    f.planes[kFrustumTop] = Vec4(0, -near, -t, 0);
    return f;
}

Frustum makeOrthographicFrustum(double l, double r, double b, double t, double near, double far) {
    const char* fn = "makeOrthographicFrustum";
    checkWindowArgs(fn, l, r, b, t);
    checkFrustumArgs(fn, near, far);
    Frustum f;
    f.planes[kFrustumNear] = Vec4(0, 0, -1, -near);
    f.planes[kFrustumFar] = Vec4(0, 0, 1, far);
    f.planes[kFrustumLeft] = Vec4(1, 0, 0, -l);
    f.planes[kFrustumRight] = Vec4(-1, 0, 0, r);
    f.planes[kFrustumBottom] = Vec4(0, 1, 0, -b);
    f.planes[kFrustumTop] = Vec4(0, -1, 0, t);
    return f;
}

unsigned outcodeFrustum(Vec3 pCamera, const Frustum& frustum) {
    checkPoint("outcodeFrustum", "pCamera", pCamera);
    checkFrustumPlanes("outcodeFrustum", frustum.planes);
    return codeOf(GeneralPlanes<double>(frustum.planes), pCamera, 0x3Fu);
}

ClippedPolygon clipTriangleFrustum(std::span<const Vec3, 3> pCamera, const Frustum& frustum,
                                   Precision precision) {
    const char* fn = "clipTriangleFrustum";
    static const char* kNames[3] = {"pCamera[0]", "pCamera[1]", "pCamera[2]"};
    for (int i = 0; i < 3; ++i)
        checkPoint(fn, kNames[i], pCamera[size_t(i)], precision);
    checkFrustumPlanes(fn, frustum.planes);
    const std::array<Vec3, 3> input{pCamera[0], pCamera[1], pCamera[2]};
    if (precision == Precision::Float32)
        return clipTriangleT(input, GeneralPlanes<float>(frustum.planes), 0x3Fu, &fromVec3);
    return clipTriangleT(input, GeneralPlanes<double>(frustum.planes), 0x3Fu, &fromVec3);
}

} // namespace rf
