// The exact area of a triangle inside a pixel square, for the anti-aliasing tests.
#pragma once

#include <array>
#include <cmath>
#include <vector>

namespace rf::test {

// The area of the triangle `tri` inside the unit pixel square at (px, py): the triangle
// clipped against the square's four sides (Sutherland–Hodgman) in long double, then the
// shoelace formula.
inline long double coveredArea(const std::array<std::array<long double, 2>, 3>& tri, int px,
                               int py) {
    std::vector<std::array<long double, 2>> poly(tri.begin(), tri.end());
    const auto clip = [&](int axis, long double bound, bool keepBelow) {
        std::vector<std::array<long double, 2>> out;
        for (size_t i = 0; i < poly.size(); ++i) {
            const auto& p = poly[i];
            const auto& q = poly[(i + 1) % poly.size()];
            const bool pin = keepBelow ? p[size_t(axis)] <= bound : p[size_t(axis)] >= bound;
            const bool qin = keepBelow ? q[size_t(axis)] <= bound : q[size_t(axis)] >= bound;
            if (pin)
                out.push_back(p);
            if (pin != qin) {
                const long double t =
                    (bound - p[size_t(axis)]) / (q[size_t(axis)] - p[size_t(axis)]);
                out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
            }
        }
        poly = out;
    };
    clip(0, px, false);
    clip(0, px + 1, true);
    clip(1, py, false);
    clip(1, py + 1, true);
    long double twice = 0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const auto& p = poly[i];
        const auto& q = poly[(i + 1) % poly.size()];
        twice += p[0] * q[1] - q[0] * p[1];
    }
    return std::fabs(twice) / 2;
}

} // namespace rf::test
