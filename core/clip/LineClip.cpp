#include "core/clip/LineClip.h"

#include "core/clip/ClipPlanes.h"

#include <algorithm>

namespace rf {

const char* clipOutcomeName(ClipOutcome outcome) {
    switch (outcome) {
    case ClipOutcome::TrivialAccept: return "trivially accepted";
    case ClipOutcome::TrivialReject: return "trivially rejected";
    case ClipOutcome::Clipped: return "clipped";
    case ClipOutcome::Rejected: return "rejected";
    }
    return "?";
}

namespace {

using namespace detail;

/// A clipper's answer in its working precision; moved0/moved1 say whether an endpoint was cut.
template <class Point> struct RawClip {
    ClipOutcome outcome = ClipOutcome::TrivialReject;
    Point p0{}, p1{};
    double t0 = 1.0, t1 = 0.0;
    bool moved0 = false, moved1 = false;
};

template <class Planes>
void clampOnto(const Planes& planes, typename Planes::Point& p, unsigned mask) {
    for (int k : Planes::kOrder)
        if (((mask >> k) & 1u) && planes.dist(k, p) < 0)
            planes.snap(k, p);
}

template <class Planes, class Trace>
RawClip<typename Planes::Point>
cohenSutherlandT(const typename Planes::Point& P0, const typename Planes::Point& P1,
                 const Planes& planes, unsigned mask, Trace&& trace) {
    using Point = typename Planes::Point;
    using T = typename Point::value_type;
    RawClip<Point> res;
    unsigned c0 = codeOf(planes, P0, mask);
    unsigned c1 = codeOf(planes, P1, mask);
    trace(c0, c1);
    if ((c0 | c1) == 0) {
        res.outcome = ClipOutcome::TrivialAccept;
        res.p0 = P0, res.p1 = P1, res.t0 = 0.0, res.t1 = 1.0;
        return res;
    }
    if ((c0 & c1) != 0)
        return res;

    Point p0 = P0, p1 = P1;
    T t0 = T(0), t1 = T(1);
    auto finish = [&](ClipOutcome outcome) {
        res.outcome = outcome;
        if (outcome == ClipOutcome::Clipped) {
            res.p0 = p0, res.p1 = p1, res.t0 = double(t0), res.t1 = double(t1);
            res.moved0 = p0 != P0;
            res.moved1 = p1 != P1;
        }
        return res;
    };
    for (int pass = 0; pass < 3; ++pass) {
        for (int k : Planes::kOrder) {
            const unsigned bit = 1u << k;
            const bool out0 = (c0 & bit) != 0;
            const bool out1 = (c1 & bit) != 0;
            if (!((mask & bit) && (out0 || out1)))
                continue;
            // The crossing of boundary k on the original segment: t = d0 / (d0 − d1).
            const T d0 = planes.dist(k, P0);
            const T d1 = planes.dist(k, P1);
            if (out0) {
                const T t = d0 != d1 ? crossing(d0, d1) : t0;
                if (t > t0) {
                    t0 = std::min(t, t1);
                    p0 = lerp(P0, P1, t0);
                }
                planes.snap(k, p0);
                c0 = codeOf(planes, p0, mask);
            } else {
                const T t = d0 != d1 ? crossing(d0, d1) : t1;
                if (t < t1) {
                    t1 = std::max(t, t0);
                    p1 = lerp(P0, P1, t1);
                }
                planes.snap(k, p1);
                c1 = codeOf(planes, p1, mask);
            }
            trace(c0, c1);
            if ((c0 | c1) == 0)
                return finish(ClipOutcome::Clipped);
            if ((c0 & c1) != 0)
                return finish(ClipOutcome::Rejected);
        }
    }
    // Only rounding can leave a code set after three passes: the endpoints are within rounding
    // of the region, so clamp them onto it.
    clampOnto(planes, p0, mask);
    clampOnto(planes, p1, mask);
    return finish(ClipOutcome::Clipped);
}

template <class Planes>
RawClip<typename Planes::Point> liangBarskyT(const typename Planes::Point& P0,
                                             const typename Planes::Point& P1, const Planes& planes,
                                             unsigned mask) {
    using Point = typename Planes::Point;
    using T = typename Point::value_type;
    RawClip<Point> res;
    std::array<T, Planes::kCount> d0{}, d1{};
    unsigned c0 = 0, c1 = 0;
    for (int k = 0; k < Planes::kCount; ++k) {
        if (!((mask >> k) & 1u))
            continue;
        d0[size_t(k)] = planes.dist(k, P0);
        d1[size_t(k)] = planes.dist(k, P1);
        c0 |= d0[size_t(k)] < 0 ? 1u << k : 0u;
        c1 |= d1[size_t(k)] < 0 ? 1u << k : 0u;
    }
    if ((c0 | c1) == 0) {
        res.outcome = ClipOutcome::TrivialAccept;
        res.p0 = P0, res.p1 = P1, res.t0 = 0.0, res.t1 = 1.0;
        return res;
    }
    if ((c0 & c1) != 0)
        return res;

    // Entering boundaries raise t0, leaving boundaries lower t1.
    T t0 = T(0), t1 = T(1);
    int k0 = -1, k1 = -1;
    for (int k : Planes::kOrder) {
        if (!((mask >> k) & 1u))
            continue;
        const T a = d0[size_t(k)], b = d1[size_t(k)];
        if (a < 0) {
            const T t = crossing(a, b);
            if (t > t0)
                t0 = t, k0 = k;
        } else if (b < 0) {
            const T t = crossing(a, b);
            if (t < t1)
                t1 = t, k1 = k;
        }
    }
    if (t0 > t1) {
        res.outcome = ClipOutcome::Rejected;
        return res;
    }
    Point p0 = P0, p1 = P1;
    if (k0 >= 0) {
        p0 = lerp(P0, P1, t0);
        planes.snap(k0, p0);
    }
    if (k1 >= 0) {
        p1 = lerp(P0, P1, t1);
        planes.snap(k1, p1);
    }
    // Interpolated coordinates may sit one rounding outside another boundary.
    clampOnto(planes, p0, mask);
    clampOnto(planes, p1, mask);
    res.outcome = ClipOutcome::Clipped;
    res.p0 = p0, res.p1 = p1, res.t0 = double(t0), res.t1 = double(t1);
    res.moved0 = p0 != P0;
    res.moved1 = p1 != P1;
    return res;
}

/// Back to double; an endpoint that was not cut is returned exactly as given.
template <class PointD, class Point>
LineClipResult<PointD> toPublic(const RawClip<Point>& raw, const PointD& p0, const PointD& p1) {
    LineClipResult<PointD> out;
    out.outcome = raw.outcome;
    out.p0 = p0;
    out.p1 = p1;
    if (raw.outcome == ClipOutcome::TrivialAccept || raw.outcome == ClipOutcome::Clipped) {
        out.t0 = raw.t0;
        out.t1 = raw.t1;
        if (raw.moved0)
            out.p0 = PointD(raw.p0);
        if (raw.moved1)
            out.p1 = PointD(raw.p1);
    }
    return out;
}

enum class Algo { CohenSutherland, LiangBarsky };

struct NoTrace {
    void operator()(unsigned, unsigned) const {}
};

template <class Planes, class PointD>
LineClipResult<PointD> runWith(Algo algo, const Planes& planes, const PointD& p0, const PointD& p1,
                               unsigned mask) {
    using Point = typename Planes::Point;
    const Point q0(p0), q1(p1);
    const auto raw = algo == Algo::CohenSutherland
                         ? cohenSutherlandT(q0, q1, planes, mask, NoTrace{})
                         : liangBarskyT(q0, q1, planes, mask);
    return toPublic(raw, p0, p1);
}

LineClip2D clip2D(const char* fn, Algo algo, Vec2 p0, Vec2 p1, const ClipWindow2D& window,
                  Precision precision) {
    checkPoint(fn, "p0", p0, precision);
    checkPoint(fn, "p1", p1, precision);
    checkWindow(fn, window);
    if (precision == Precision::Float32)
        return runWith(algo, WindowPlanes<float>(window), p0, p1, 0xFu);
    return runWith(algo, WindowPlanes<double>(window), p0, p1, 0xFu);
}

LineClip3D clip3D(const char* fn, Algo algo, Vec3 p0, Vec3 p1, const ClipBox3D& box,
                  Precision precision) {
    checkPoint(fn, "p0", p0, precision);
    checkPoint(fn, "p1", p1, precision);
    checkBox(fn, box);
    if (precision == Precision::Float32)
        return runWith(algo, BoxPlanes<float>(box), p0, p1, 0x3Fu);
    return runWith(algo, BoxPlanes<double>(box), p0, p1, 0x3Fu);
}

void checkWEps(const char* fn, double wEps) {
    if (!std::isfinite(wEps) || wEps < 0)
        throw InputError(std::string(fn) + ": wEps must be finite and >= 0, got " +
                         formatNumber(wEps));
}

LineClipHomogeneous clipH(const char* fn, Algo algo, Vec4 p0, Vec4 p1, Precision precision,
                          double wEps) {
    checkPoint(fn, "p0", p0, precision);
    checkPoint(fn, "p1", p1, precision);
    checkWEps(fn, wEps);
    if (precision == Precision::Float32) {
        HomogeneousPlanes<float> planes;
        planes.wEps = float(wEps);
        return runWith(algo, planes, p0, p1, 0x7Fu);
    }
    HomogeneousPlanes<double> planes;
    planes.wEps = wEps;
    return runWith(algo, planes, p0, p1, 0x7Fu);
}

} // namespace

LineClip2D cohenSutherland2D(Vec2 p0, Vec2 p1, const ClipWindow2D& window, Precision precision) {
    return clip2D("cohenSutherland2D", Algo::CohenSutherland, p0, p1, window, precision);
}

std::vector<OutcodePair> cohenSutherland2DSteps(Vec2 p0, Vec2 p1, const ClipWindow2D& window) {
    checkPoint("cohenSutherland2DSteps", "p0", p0);
    checkPoint("cohenSutherland2DSteps", "p1", p1);
    checkWindow("cohenSutherland2DSteps", window);
    std::vector<OutcodePair> steps;
    // The plane set numbers boundaries l, r, b, t as bits 0..3, which is the lecture's code.
    cohenSutherlandT(p0, p1, WindowPlanes<double>(window), 0xFu, [&](unsigned c0, unsigned c1) {
        steps.push_back({c0, c1});
    });
    return steps;
}

LineClip3D cohenSutherland3D(Vec3 p0, Vec3 p1, const ClipBox3D& box, Precision precision) {
    return clip3D("cohenSutherland3D", Algo::CohenSutherland, p0, p1, box, precision);
}

LineClipHomogeneous cohenSutherlandClip(Vec4 p0, Vec4 p1, Precision precision, double wEps) {
    return clipH("cohenSutherlandClip", Algo::CohenSutherland, p0, p1, precision, wEps);
}

LineClip2D liangBarsky2D(Vec2 p0, Vec2 p1, const ClipWindow2D& window, Precision precision) {
    return clip2D("liangBarsky2D", Algo::LiangBarsky, p0, p1, window, precision);
}

LineClip3D liangBarsky3D(Vec3 p0, Vec3 p1, const ClipBox3D& box, Precision precision) {
    return clip3D("liangBarsky3D", Algo::LiangBarsky, p0, p1, box, precision);
}

LineClipHomogeneous liangBarskyClip(Vec4 p0, Vec4 p1, Precision precision, double wEps) {
    return clipH("liangBarskyClip", Algo::LiangBarsky, p0, p1, precision, wEps);
}

} // namespace rf
