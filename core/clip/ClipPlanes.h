// Plane sets shared by the line and polygon clippers (internal): plane k has an affine signed
// distance d_k(p) ≥ 0 inside and a snap that puts a point exactly on it; bit(k) = 1 << k is the
// outcode bit of the plane.
#pragma once

#include "core/Error.h"
#include "core/Math.h"
#include "core/clip/Expansion.h"
#include "core/clip/Outcode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace rf::detail {

template <class T> using V2 = glm::vec<2, T, glm::defaultp>;
template <class T> using V3 = glm::vec<3, T, glm::defaultp>;
template <class T> using V4 = glm::vec<4, T, glm::defaultp>;

inline std::string formatNumber(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

/// Throws InputError naming `what`.`axis` when a coordinate is NaN/inf, or when the float32
/// path would round it to inf.
template <int N>
void checkPoint(const char* fn, const char* what, const glm::vec<N, double, glm::defaultp>& p,
                Precision precision = Precision::Float64) {
    static const char* kAxis = "xyzw";
    for (int i = 0; i < N; ++i) {
        const double v = p[i];
        if (!std::isfinite(v))
            throw InputError(std::string(fn) + ": " + what + "." + kAxis[i] + " is " +
                             formatNumber(v) + " (coordinates must be finite)");
        if (precision == Precision::Float32 && !std::isfinite(float(v)))
            throw InputError(std::string(fn) + ": " + what + "." + kAxis[i] + " = " +
                             formatNumber(v) + " overflows float32");
    }
}

inline void checkWindow(const char* fn, const ClipWindow2D& w) {
    if (!(std::isfinite(w.l) && std::isfinite(w.r) && std::isfinite(w.b) && std::isfinite(w.t)))
        throw InputError(std::string(fn) + ": clip window bounds must be finite");
    if (!(w.l <= w.r) || !(w.b <= w.t))
        throw InputError(std::string(fn) + ": clip window needs l <= r and b <= t, got l " +
                         formatNumber(w.l) + ", r " + formatNumber(w.r) + ", b " +
                         formatNumber(w.b) + ", t " + formatNumber(w.t));
}

inline void checkBox(const char* fn, const ClipBox3D& box) {
    checkWindow(fn, ClipWindow2D{box.l, box.r, box.b, box.t});
    if (!std::isfinite(box.n) || !std::isfinite(box.f))
        throw InputError(std::string(fn) + ": clip box near/far must be finite");
}

inline void checkFrustumPlanes(const char* fn, const std::array<Vec4, 6>& planes) {
    for (const Vec4& q : planes) {
        if (!isFinite(q))
            throw InputError(std::string(fn) + ": frustum plane coefficients must be finite");
        if (q.x == 0 && q.y == 0 && q.z == 0)
            throw InputError(std::string(fn) + ": frustum plane with zero normal");
    }
}

/// t = d0 / (d0 − d1): where the affine distance (1 − t)·d0 + t·d1 crosses zero. When d0 − d1
/// overflows (opposite signs near the top of the range) both are halved first.
template <class T> T crossing(T d0, T d1) {
    T den = d0 - d1;
    if (!std::isfinite(den)) {
        d0 *= T(0.5);
        den = d0 - d1 * T(0.5);
    }
    return d0 / den;
}

/// d_k of a point, exactly: an affine distance evaluated without rounding (see ExactLine in
/// LineClip.cpp). Points and plane constants come scaled by the same power of two, `s`.
using ExactDistance = Expansion<4>;

/// L(t) = (1 − t)·a + t·b, exact at t = 0 and t = 1.
template <class T, class V> V lerp(const V& a, const V& b, T t) { return (T(1) - t) * a + t * b; }

/// 2-D window. k: 0 left, 1 right, 2 bottom, 3 top (bit(k) = kOutLeft … kOutTop).
template <class T> struct WindowPlanes {
    using Point = V2<T>;
    static constexpr int kCount = 4;
    static constexpr std::array<int, 4> kOrder{0, 1, 2, 3}; // lecture example: l, r, b, t
    T l, r, b, t;
    explicit WindowPlanes(const ClipWindow2D& w) : l(T(w.l)), r(T(w.r)), b(T(w.b)), t(T(w.t)) {}
    T dist(int k, const Point& p) const {
        switch (k) {
        case 0: return p.x - l;
        case 1: return r - p.x;
        case 2: return p.y - b;
        default: return t - p.y;
        }
    }
    void snap(int k, Point& p) const {
        switch (k) {
        case 0: p.x = l; break;
        case 1: p.x = r; break;
        case 2: p.y = b; break;
        default: p.y = t; break;
        }
    }
    double maxConstant() const {
        return std::max(
            {std::abs(double(l)), std::abs(double(r)), std::abs(double(b)), std::abs(double(t))});
    }
    ExactDistance distExact(int k, const V2<double>& p, double s) const {
        switch (k) {
        case 0: return ExactDistance::difference(p.x, double(l) * s);
        case 1: return ExactDistance::difference(double(r) * s, p.x);
        case 2: return ExactDistance::difference(p.y, double(b) * s);
        default: return ExactDistance::difference(double(t) * s, p.y);
        }
    }
};

/// 3-D box. k: 0 near, 1 far, 2 left, 3 right, 4 bottom, 5 top (bit(k) = kOut3Near … kOut3Top).
/// With s = −1 when f < n (camera space, looking down −z) and +1 otherwise, the near distance
/// is s·(z − n) and the far distance s·(f − z).
template <class T> struct BoxPlanes {
    using Point = V3<T>;
    static constexpr int kCount = 6;
    static constexpr std::array<int, 6> kOrder{0, 1, 2, 3, 4, 5};
    T l, r, b, t, n, f, s;
    explicit BoxPlanes(const ClipBox3D& box)
        : l(T(box.l)), r(T(box.r)), b(T(box.b)), t(T(box.t)), n(T(box.n)), f(T(box.f)),
          s(box.f < box.n ? T(-1) : T(1)) {}
    T dist(int k, const Point& p) const {
        switch (k) {
        case 0: return s * (p.z - n);
        case 1: return s * (f - p.z);
        case 2: return p.x - l;
        case 3: return r - p.x;
        case 4: return p.y - b;
        default: return t - p.y;
        }
    }
    void snap(int k, Point& p) const {
        switch (k) {
        case 0: p.z = n; break;
        case 1: p.z = f; break;
        case 2: p.x = l; break;
        case 3: p.x = r; break;
        case 4: p.y = b; break;
        default: p.y = t; break;
        }
    }
    double maxConstant() const {
        return std::max({std::abs(double(l)), std::abs(double(r)), std::abs(double(b)),
                         std::abs(double(t)), std::abs(double(n)), std::abs(double(f))});
    }
    ExactDistance distExact(int k, const V3<double>& p, double sc) const {
        const bool up = s > T(0);
        switch (k) {
        case 0:
            return up ? ExactDistance::difference(p.z, double(n) * sc)
                      : ExactDistance::difference(double(n) * sc, p.z);
        case 1:
            return up ? ExactDistance::difference(double(f) * sc, p.z)
                      : ExactDistance::difference(p.z, double(f) * sc);
        case 2: return ExactDistance::difference(p.x, double(l) * sc);
        case 3: return ExactDistance::difference(double(r) * sc, p.x);
        case 4: return ExactDistance::difference(p.y, double(b) * sc);
        default: return ExactDistance::difference(double(t) * sc, p.y);
        }
    }
};

/// Homogeneous clip volume. k: 0 near, 1 far, 2 left g·w + x, 3 right g·w − x, 4 bottom
/// g·w + y, 5 top g·w − y, 6 the w ≥ ε plane w − ε (bit 6 = kOutW). Standard depth (GL):
/// −w ≤ z ≤ w, near w + z, far w − z. Reversed depth: 0 ≤ z ≤ w, near w − z (z = w), far z
/// (z = 0). g is the guard-band factor of the x and y planes (1 = the exact volume). The w plane
/// goes first so the six volume planes have the last word on every snapped coordinate.
template <class T> struct HomogeneousPlanes {
    using Point = V4<T>;
    static constexpr int kCount = 7;
    static constexpr std::array<int, 7> kOrder{6, 0, 1, 2, 3, 4, 5};
    T g = T(1);
    T wEps = T(kDefaultWEpsilon);
    bool reversed = false;
    T dist(int k, const Point& p) const {
        switch (k) {
        case 0: return reversed ? p.w - p.z : p.w + p.z;
        case 1: return reversed ? p.z : p.w - p.z;
        case 2: return g * p.w + p.x;
        case 3: return g * p.w - p.x;
        case 4: return g * p.w + p.y;
        case 5: return g * p.w - p.y;
        default: return p.w - wEps;
        }
    }
    void snap(int k, Point& p) const {
        switch (k) {
        case 0: p.z = reversed ? p.w : -p.w; break;
        case 1: p.z = reversed ? T(0) : p.w; break;
        case 2: p.x = -(g * p.w); break;
        case 3: p.x = g * p.w; break;
        case 4: p.y = -(g * p.w); break;
        case 5: p.y = g * p.w; break;
        default: p.w = wEps; break;
        }
    }
    double maxConstant() const { return std::abs(double(wEps)); }
    ExactDistance distExact(int k, const V4<double>& p, double s) const {
        // g·w ± c, with g·w split exactly when g ≠ 1.
        const auto side = [&](double c) {
            if (g == T(1))
                return ExactDistance::difference(p.w, -c);
            double gw, e;
            twoProduct(double(g), p.w, gw, e);
            ExactDistance d = ExactDistance::difference(gw, -c);
            d.add(e);
            return d;
        };
        switch (k) {
        case 0:
            return reversed ? ExactDistance::difference(p.w, p.z)
                            : ExactDistance::difference(p.w, -p.z);
        case 1: return reversed ? ExactDistance::of(p.z) : ExactDistance::difference(p.w, p.z);
        case 2: return side(p.x);
        case 3: return side(-p.x);
        case 4: return side(p.y);
        case 5: return side(-p.y);
        default: return ExactDistance::difference(p.w, double(wEps) * s);
        }
    }
};

/// Six general planes A·x + B·y + C·z + D ≥ 0 (camera-space frustum), same k as BoxPlanes. A
/// plane with a single non-zero normal component snaps that coordinate to −D / coefficient.
template <class T> struct GeneralPlanes {
    using Point = V3<T>;
    static constexpr int kCount = 6;
    static constexpr std::array<int, 6> kOrder{0, 1, 2, 3, 4, 5};
    std::array<V4<T>, 6> c{};
    std::array<int, 6> axis{};
    explicit GeneralPlanes(const std::array<Vec4, 6>& planes) {
        for (int k = 0; k < 6; ++k) {
            c[size_t(k)] = V4<T>(planes[size_t(k)]);
            const V4<T>& q = c[size_t(k)];
            const int nonZero = int(q.x != T(0)) + int(q.y != T(0)) + int(q.z != T(0));
            axis[size_t(k)] = nonZero != 1 ? -1 : q.x != T(0) ? 0 : q.y != T(0) ? 1 : 2;
        }
    }
    T dist(int k, const Point& p) const {
        const V4<T>& q = c[size_t(k)];
        return q.x * p.x + q.y * p.y + q.z * p.z + q.w;
    }
    void snap(int k, Point& p) const {
        const int a = axis[size_t(k)];
        if (a >= 0)
            p[a] = -c[size_t(k)].w / c[size_t(k)][a];
    }
};

/// OR of bit(k) over the active planes the point is outside of.
template <class Planes>
unsigned codeOf(const Planes& planes, const typename Planes::Point& p, unsigned mask) {
    unsigned code = 0;
    for (int k = 0; k < Planes::kCount; ++k)
        if ((mask >> k) & 1u)
            if (planes.dist(k, p) < 0)
                code |= 1u << k;
    return code;
}

} // namespace rf::detail
