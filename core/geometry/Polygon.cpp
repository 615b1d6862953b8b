// polygon (object space) → triangles: the fan when it covers the polygon, else ear clipping;
// every orientation test exact.
#include "core/geometry/Polygon.h"

#include "core/clip/Expansion.h"

#include <algorithm>
#include <cmath>

namespace rf {

namespace {

constexpr double kEpsilon = 0x1p-53; // half an ulp of 1
/// Shewchuk's bound on the error of the floating-point orientation (ccwerrboundA).
constexpr double kOrientErrorBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;

using detail::twoProduct; // exact sums and products, shared with the clippers
using detail::twoSum;

/// e[0..n) is an expansion (non-overlapping components, increasing magnitude, no zeros);
/// adds b to it in place and returns the new length, at most n + 1 (Shewchuk's
/// grow-expansion with zero elimination).
int growExpansion(double* e, int n, double b) {
    double q = b;
    int m = 0;
    for (int i = 0; i < n; ++i) {
        double h;
        twoSum(q, e[i], q, h);
        if (h != 0.0)
            e[m++] = h;
    }
    if (q != 0.0)
        e[m++] = q;
    return m;
}

/// The sign of an expansion is the sign of its largest component.
int expansionSign(const double* e, int n) { return n == 0 ? 0 : e[n - 1] > 0.0 ? 1 : -1; }

} // namespace

int orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
    const double detLeft = (a.x - c.x) * (b.y - c.y);
    const double detRight = (a.y - c.y) * (b.x - c.x);
    const double det = detLeft - detRight;
    const double bound = kOrientErrorBound * (std::abs(detLeft) + std::abs(detRight));
    if (det > bound)
        return 1;
    if (-det > bound)
        return -1;
    // (ax − cx)(by − cy) − (ay − cy)(bx − cx) = ax·by − ax·cy − cx·by − ay·bx + ay·cx + cy·bx,
    // each product split exactly in two, the twelve parts summed exactly.
    double e[12];
    int n = 0;
    auto add = [&](double x, double y) {
        double product, error;
        twoProduct(x, y, product, error);
        n = growExpansion(e, n, error);
        n = growExpansion(e, n, product);
    };
    add(a.x, b.y);
    add(-a.x, c.y);
    add(-c.x, b.y);
    add(-a.y, b.x);
    add(a.y, c.x);
    add(c.y, b.x);
    return expansionSign(e, n);
}

namespace {

/// Appends triangle (a, b, c) unless it names a vertex twice.
void emit(std::vector<uint32_t>& triangles, uint32_t a, uint32_t b, uint32_t c) {
    if (a != b && b != c && c != a)
        triangles.insert(triangles.end(), {a, b, c});
}

void emitFan(std::span<const uint32_t> ring, std::vector<uint32_t>& triangles) {
    for (size_t i = 1; i + 1 < ring.size(); ++i)
        emit(triangles, ring[0], ring[i], ring[i + 1]);
}

/// Exact sign of twice the signed area Σ xi·yi+1 − xi+1·yi of the ring.
int shoelaceSign(const std::vector<Vec2>& p, std::vector<double>& expansion) {
    const size_t n = p.size();
    expansion.resize(4 * n); // each term adds at most two components per product
    double* e = expansion.data();
    int m = 0;
    for (size_t i = 0; i < n; ++i) {
        const Vec2& a = p[i];
        const Vec2& b = p[(i + 1) % n];
        double product, error;
        twoProduct(a.x, b.y, product, error);
        m = growExpansion(e, m, error);
        m = growExpansion(e, m, product);
        twoProduct(-b.x, a.y, product, error);
        m = growExpansion(e, m, error);
        m = growExpansion(e, m, product);
    }
    return expansionSign(e, m);
}

} // namespace

void PolygonTriangulator::triangulate(std::span<const Vec4> positions,
                                      std::span<const uint32_t> ring,
                                      std::vector<uint32_t>& triangles) {
    earTests_ = 0;
    const size_t n = ring.size();
    if (n < 3)
        return;
    if (n == 3) {
        emit(triangles, ring[0], ring[1], ring[2]);
        return;
    }
    // Scale by 2^−e so that the largest coordinate is in [0.5, 1): no product overflows.
    double maxAbs = 0.0;
    for (uint32_t v : ring)
        for (int k = 0; k < 3; ++k)
            maxAbs = std::max(maxAbs, std::abs(positions[v][k]));
    if (maxAbs == 0.0) { // every corner at the origin: nothing to cover
        emitFan(ring, triangles);
        return;
    }
    int exponent = 0;
    std::frexp(maxAbs, &exponent);
    auto scaled = [&](size_t i) {
        const Vec4& p = positions[ring[i]];
        return Vec3(std::ldexp(p.x, -exponent), std::ldexp(p.y, -exponent),
                    std::ldexp(p.z, -exponent));
    };
    // Newell normal: N_k is twice the signed area of the projection along axis k.
    Vec3 normal(0.0);
    for (size_t i = 0; i < n; ++i) {
        const Vec3 a = scaled(i), b = scaled((i + 1) % n);
        normal.x += (a.y - b.y) * (a.z + b.z);
        normal.y += (a.z - b.z) * (a.x + b.x);
        normal.z += (a.x - b.x) * (a.y + b.y);
    }
    const Vec3 m = glm::abs(normal);
    const int drop = m.z >= m.x && m.z >= m.y ? 2 : m.y >= m.x ? 1 : 0;
    // (u, v) = the two other axes in cyclic order, so the projection keeps N_drop's sign.
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    p_.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3 s = scaled(i);
        p_[i] = Vec2(s[u], s[v]);
    }
    if (fanCovers()) {
        emitFan(ring, triangles);
        return;
    }
    clipEars(ring, triangles);
}

bool PolygonTriangulator::fanCovers() const {
    const size_t n = p_.size();
    for (size_t i = 1; i < n; ++i)
        if (p_[i] == p_[0])
            return false;
    // Every fan triangle winds one way (sigma) or is flat ...
    int sigma = 0;
    for (size_t i = 1; i + 1 < n; ++i) {
        const int t = orient2d(p_[0], p_[i], p_[i + 1]);
        if (t == 0)
            continue;
        if (sigma == 0)
            sigma = t;
        else if (t != sigma)
            return false;
    }
    if (sigma == 0)
        return true; // zero area: the fan is as good as any
    // ... and the directions v0 → vi, which then turn monotonically, stay within one turn:
    // once past the half-turn (strictly right of v0 → v1), they never come back.
    bool pastHalfTurn = false;
    for (size_t i = 2; i < n; ++i) {
        const int side = orient2d(p_[0], p_[1], p_[i]) * sigma;
        if (side < 0)
            pastHalfTurn = true;
        else if (pastHalfTurn)
            return false;
    }
    return true;
}

int PolygonTriangulator::turn(int a, int b, int c) const {
    return orient2d(p_[size_t(a)], p_[size_t(b)], p_[size_t(c)]) * sign_;
}

bool PolygonTriangulator::isEar(int b) const {
    ++earTests_;
    if (turn_[size_t(b)] <= 0)
        return false;
    const int a = prev_[size_t(b)], c = next_[size_t(b)];
    // The diagonal a–c leaves a and c into the polygon or along its boundary (O'Rourke's
    // in-cone test, closed: a diagonal onto a corner at the same point as c, as where two loops
    // touch, is an edge walked back; a reflex end always passes once b is convex).
    if (turn_[size_t(a)] >= 0 && turn(a, c, prev_[size_t(a)]) < 0)
        return false;
    if (turn_[size_t(c)] >= 0 && turn(a, c, next_[size_t(c)]) < 0)
        return false;
    // No reflex or flat corner in the closed triangle abc (a convex one cannot be the first
    // thing the triangle would swallow); corners at a, b or c themselves are the same point.
    const Vec2 &pa = p_[size_t(a)], &pb = p_[size_t(b)], &pc = p_[size_t(c)];
    const Vec2 lo = glm::min(pa, glm::min(pb, pc)), hi = glm::max(pa, glm::max(pb, pc));
    for (int w : notConvex_) {
        const Vec2& pw = p_[size_t(w)];
        if (pw.x < lo.x || pw.x > hi.x || pw.y < lo.y || pw.y > hi.y)
            continue; // outside the triangle's bounding box
        if (prev_[size_t(w)] < 0 || turn_[size_t(w)] > 0 || w == a || w == b || w == c)
            continue;
        if (pw == pa || pw == pb || pw == pc)
            continue;
        if (turn(a, b, w) >= 0 && turn(b, c, w) >= 0 && turn(c, a, w) >= 0)
            return false;
    }
    return true;
}

void PolygonTriangulator::updateCorner(int v) {
    const auto i = size_t(v);
    turn_[i] = static_cast<signed char>(turn(prev_[i], v, next_[i]));
    if (turn_[i] <= 0 && !listed_[i]) {
        listed_[i] = 1;
        notConvex_.push_back(v);
    }
    ear_[i] = isEar(v);
}

void PolygonTriangulator::clipEars(std::span<const uint32_t> ring,
                                   std::vector<uint32_t>& triangles) {
    sign_ = shoelaceSign(p_, expansion_);
    if (sign_ == 0) { // lobes that cancel: no inside to speak of
        emitFan(ring, triangles);
        return;
    }
    const int n = int(ring.size());
    prev_.resize(size_t(n));
    next_.resize(size_t(n));
    turn_.assign(size_t(n), 0);
    ear_.assign(size_t(n), 0);
    listed_.assign(size_t(n), 0);
    notConvex_.clear();
    earTests_ = 0;
    for (int i = 0; i < n; ++i) {
        prev_[size_t(i)] = (i + n - 1) % n;
        next_[size_t(i)] = (i + 1) % n;
    }
    for (int i = 0; i < n; ++i) {
        turn_[size_t(i)] = static_cast<signed char>(turn(prev_[size_t(i)], i, next_[size_t(i)]));
        if (turn_[size_t(i)] <= 0) {
            listed_[size_t(i)] = 1;
            notConvex_.push_back(i);
        }
    }
    auto recomputeEars = [&](int from, int count) {
        for (int k = 0, w = from; k < count; ++k, w = next_[size_t(w)])
            ear_[size_t(w)] = isEar(w);
    };
    recomputeEars(0, n);
    // A flagged ear is checked again before it is clipped (a neighbour update can unflag it
    // late); an ear missed by the neighbour updates is found by recomputing every flag.
    auto findEar = [&](int from, int count) {
        for (int k = 0, w = from; k < count; ++k, w = next_[size_t(w)]) {
            if (!ear_[size_t(w)])
                continue;
            if (isEar(w))
                return w;
            ear_[size_t(w)] = 0;
        }
        return -1;
    };
    auto unlink = [&](int w) {
        const int a = prev_[size_t(w)], c = next_[size_t(w)];
        next_[size_t(a)] = c;
        prev_[size_t(c)] = a;
        prev_[size_t(w)] = -1; // removed
        updateCorner(a);
        updateCorner(c);
    };
    int count = n;
    int cursor = 0;
    // A simple polygon needs a few ear tests per corner. One that keeps running out of ears is
    // not weakly simple; past this budget what is left of it gets the fan, so that the work
    // stays O(n·r) whatever the input.
    const long budget = 16 * long(n) + 1024;
    while (count > 3 && earTests_ < budget) {
        int b = findEar(cursor, count);
        if (b < 0) {
            recomputeEars(cursor, count);
            b = findEar(cursor, count);
        }
        if (b < 0) {
            // No ear: drop the flat corners (no area), or give up on a polygon that crosses
            // itself.
            bool dropped = false;
            for (int k = 0, total = count, w = cursor; k < total && count > 3; ++k) {
                const int following = next_[size_t(w)];
                if (turn_[size_t(w)] == 0) {
                    if (w == cursor)
                        cursor = following;
                    unlink(w);
                    --count;
                    dropped = true;
                }
                w = following;
            }
            if (!dropped)
                break;
            continue;
        }
        const int a = prev_[size_t(b)], c = next_[size_t(b)];
        emit(triangles, ring[size_t(a)], ring[size_t(b)], ring[size_t(c)]);
        cursor = c;
        unlink(b);
        --count;
        if (count % 64 == 0) { // forget corners clipped or turned convex since
            std::erase_if(notConvex_, [&](int w) {
                const bool keep = prev_[size_t(w)] >= 0 && turn_[size_t(w)] <= 0;
                listed_[size_t(w)] = keep;
                return !keep;
            });
        }
    }
    // The last triangle, or the fan of what is left of a self-intersecting polygon.
    for (int w = next_[size_t(cursor)]; next_[size_t(w)] != cursor; w = next_[size_t(w)])
        emit(triangles, ring[size_t(cursor)], ring[size_t(w)], ring[size_t(next_[size_t(w)])]);
}

} // namespace rf
