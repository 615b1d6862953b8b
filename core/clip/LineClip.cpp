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

/// The line L(t) = (1 − t)·P0 + t·P1 against a plane set, with every decision exact. The
/// distances d_k(P0), d_k(P1) are held as exact expansions of the endpoints (and the planes'
/// constants) scaled by one power of two, 2^-E, that brings the largest magnitude to [1, 2):
/// the scaling is exact, and no product formed below can overflow. Where L crosses plane k,
/// d_j = (d0_k·d1_j − d1_k·d0_j) / (d0_k − d1_k), so which side of plane j the crossing lies on,
/// and with it the order of two crossings, is the sign of an exact expansion; each coordinate
/// of the crossing, (d0_k·P1 − d1_k·P0) / (d0_k − d1_k), is one division of the exact numerator
/// and denominator, each rounded once. The arithmetic is in double for float32 inputs too (a
/// float is a double, and products of floats scaled this way never leave double's range).
template <class Planes> class ExactLine {
public:
    using Point = typename Planes::Point;
    using T = typename Point::value_type;
    static constexpr int kDims = Point::length();
    using PointD = glm::vec<kDims, double, glm::defaultp>;

    ExactLine(const Planes& planes, const Point& P0, const Point& P1, unsigned mask)
        : P0_(P0), P1_(P1) {
        double m = planes.maxConstant();
        for (int i = 0; i < kDims; ++i)
            m = std::max({m, std::abs(double(P0[i])), std::abs(double(P1[i]))});
        exp_ = m > 0.0 ? std::ilogb(m) : 0;
        const double s = std::ldexp(1.0, -exp_);
        for (int i = 0; i < kDims; ++i) {
            a_[i] = std::ldexp(double(P0[i]), -exp_);
            b_[i] = std::ldexp(double(P1[i]), -exp_);
        }
        for (int k = 0; k < Planes::kCount; ++k)
            if ((mask >> k) & 1u) {
                d0_[size_t(k)] = planes.distExact(k, a_, s);
                d1_[size_t(k)] = planes.distExact(k, b_, s);
            }
    }

    /// Whether plane j holds (d_j ≥ 0) where the line crosses plane k (d0_k ≠ d1_k).
    bool insideAtCrossing(int j, int k) const {
        if (j == k)
            return true;
        const ExactDistance &d0k = d0_[size_t(k)], &d1k = d1_[size_t(k)];
        Expansion<2 * kCrossTerms> num;
        num.addProduct(d0k, d1_[size_t(j)]);
        Expansion<kCrossTerms> cross;
        cross.addProduct(d1k, d0_[size_t(j)]);
        num.subtract(cross);
        Expansion<8> den = difference(k);
        return num.sign() * den.sign() >= 0;
    }

    /// The outcode (over `mask`) of the point where the line crosses plane k, exactly.
    unsigned codeAtCrossing(int k, unsigned mask) const {
        unsigned code = 0;
        for (int j = 0; j < Planes::kCount; ++j)
            if (((mask >> j) & 1u) && !insideAtCrossing(j, k))
                code |= 1u << j;
        return code;
    }

    /// t_k = d0_k / (d0_k − d1_k), from the exact numerator and denominator.
    double param(int k) const {
        const double t = d0_[size_t(k)].value() / difference(k).value();
        return std::clamp(t, 0.0, 1.0);
    }

    /// The point where the line crosses plane k: every coordinate within a few units in the
    /// last place of the exact one (see LineClip.h), and between the endpoints' coordinates.
    Point cut(int k) const {
        const ExactDistance &d0 = d0_[size_t(k)], &d1 = d1_[size_t(k)];
        if (d1.n == 0) // P1 is on the plane
            return P1_;
        if (d0.n == 0)
            return P0_;
        const double den = difference(k).value();
        Point p;
        for (int i = 0; i < kDims; ++i) {
            if (P0_[i] == P1_[i]) {
                p[i] = P0_[i];
                continue;
            }
            Expansion<2 * kProductTerms> num;
            num.addProduct(d0, b_[i]);
            Expansion<kProductTerms> other;
            other.addProduct(d1, a_[i]);
            num.subtract(other);
            const double v =
                std::clamp(num.value() / den, std::min(a_[i], b_[i]), std::max(a_[i], b_[i]));
            p[i] = T(std::ldexp(v, exp_));
            p[i] = std::clamp(p[i], std::min(P0_[i], P1_[i]), std::max(P0_[i], P1_[i]));
        }
        return p;
    }

private:
    /// Terms of an exact distance times a double (two per component), and times another.
    static constexpr int kProductTerms = 2 * 4;
    static constexpr int kCrossTerms = 4 * kProductTerms;
    Expansion<8> difference(int k) const {
        Expansion<8> den;
        den.add(d0_[size_t(k)]);
        den.subtract(d1_[size_t(k)]);
        return den;
    }

    Point P0_, P1_;
    PointD a_{}, b_{}; ///< the endpoints scaled by 2^-exp_
    int exp_ = 0;
    std::array<ExactDistance, Planes::kCount> d0_{}, d1_{};
};

/// The visible part's endpoints from the planes that cut them (−1: the endpoint is kept): the
/// exact crossing, its cut coordinate set on the plane, any other coordinate rounded a unit
/// outside a plane (at a corner) set on that one.
template <class Planes>
RawClip<typename Planes::Point>
clippedBy(const Planes& planes, const ExactLine<Planes>& line, const typename Planes::Point& P0,
          const typename Planes::Point& P1, unsigned mask, int k0, int k1) {
    RawClip<typename Planes::Point> res;
    res.outcome = ClipOutcome::Clipped;
    res.p0 = P0, res.p1 = P1, res.t0 = 0.0, res.t1 = 1.0;
    if (k0 >= 0) {
        res.p0 = line.cut(k0);
        planes.snap(k0, res.p0);
        res.t0 = line.param(k0);
    }
    if (k1 >= 0) {
        res.p1 = line.cut(k1);
        planes.snap(k1, res.p1);
        res.t1 = line.param(k1);
    }
    clampOnto(planes, res.p0, mask);
    clampOnto(planes, res.p1, mask);
    res.t1 = std::max(res.t1, res.t0); // equal crossings (a corner) rounded apart
    res.moved0 = res.p0 != P0;
    res.moved1 = res.p1 != P1;
    return res;
}

template <class Planes, class Trace>
RawClip<typename Planes::Point>
cohenSutherlandT(const typename Planes::Point& P0, const typename Planes::Point& P1,
                 const Planes& planes, unsigned mask, Trace&& trace) {
    RawClip<typename Planes::Point> res;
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

    // An endpoint outside boundary k is replaced by the crossing of boundary k with the input
    // line, whose outcode is then exact: the visible part ends on the planes k0 and k1.
    const ExactLine<Planes> line(planes, P0, P1, mask);
    int k0 = -1, k1 = -1;
    for (int pass = 0; pass < 3; ++pass) {
        for (int k : Planes::kOrder) {
            const unsigned bit = 1u << k;
            if (!(mask & bit) || !((c0 | c1) & bit))
                continue;
            if (c0 & bit) {
                k0 = k;
                c0 = line.codeAtCrossing(k, mask);
            } else {
                k1 = k;
                c1 = line.codeAtCrossing(k, mask);
            }
            trace(c0, c1);
            if ((c0 & c1) != 0) {
                res.outcome = ClipOutcome::Rejected;
                return res;
            }
            if ((c0 | c1) == 0)
                return clippedBy(planes, line, P0, P1, mask, k0, k1);
        }
    }
    // Not reached: with exact outcodes each boundary moves an endpoint at most once.
    return clippedBy(planes, line, P0, P1, mask, k0, k1);
}

template <class Planes>
RawClip<typename Planes::Point> liangBarskyT(const typename Planes::Point& P0,
                                             const typename Planes::Point& P1, const Planes& planes,
                                             unsigned mask) {
    RawClip<typename Planes::Point> res;
    const unsigned c0 = codeOf(planes, P0, mask);
    const unsigned c1 = codeOf(planes, P1, mask);
    if ((c0 | c1) == 0) {
        res.outcome = ClipOutcome::TrivialAccept;
        res.p0 = P0, res.p1 = P1, res.t0 = 0.0, res.t1 = 1.0;
        return res;
    }
    if ((c0 & c1) != 0)
        return res;

    // Entering boundaries (P0 outside) raise t0, leaving ones (P1 outside) lower t1. Crossing k
    // comes after crossing k0 of an entering boundary when the line is still outside k at
    // k0's crossing, and before crossing k1 of a leaving one when it is already outside there.
    const ExactLine<Planes> line(planes, P0, P1, mask);
    int k0 = -1, k1 = -1;
    for (int k : Planes::kOrder) {
        const unsigned bit = 1u << k;
        if (!(mask & bit))
            continue;
        if (c0 & bit) {
            if (k0 < 0 || !line.insideAtCrossing(k, k0))
                k0 = k;
        } else if (c1 & bit) {
            if (k1 < 0 || !line.insideAtCrossing(k, k1))
                k1 = k;
        }
    }
    // Nothing is visible when the line leaves through k1 before it enters through k0.
    if (k0 >= 0 && k1 >= 0 && !line.insideAtCrossing(k1, k0)) {
        res.outcome = ClipOutcome::Rejected;
        return res;
    }
    return clippedBy(planes, line, P0, P1, mask, k0, k1);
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
