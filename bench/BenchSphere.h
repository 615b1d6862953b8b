// The icosphere the visibility benchmarks draw, in screen space at 1920×1080.
#pragma once

#include "core/geometry/Procedural.h"

#include <cmath>
#include <map>

namespace rf::bench {

constexpr int kWidth = 1920, kHeight = 1080;

/// The unit sphere of `level` in screen space (camera at z = 3 looking down −z, fovy 40°, near
/// 0.5, far 20), colours from its positions, built once per level.
inline const Mesh& sphere(int level) {
    static std::map<int, Mesh> cache;
    auto it = cache.find(level);
    if (it != cache.end())
        return it->second;
    const Mesh object = makeIcosphere(level, 1.0);
    Mesh m;
    m.space = Space::Screen;
    const double f = 1.0 / std::tan(20.0 * std::acos(-1.0) / 180.0);
    const double aspect = double(kWidth) / kHeight, n = 0.5, fa = 20.0;
    for (const Vec4& p : object.positions) {
        const Vec3 pc = Vec3(p) - Vec3(0, 0, 3.0);
        const double w = -pc.z;
        const double xn = f / aspect * pc.x / w, yn = f * pc.y / w;
        const double zn = ((fa + n) / (n - fa) * pc.z + 2 * fa * n / (n - fa)) / w;
        m.positions.push_back(Vec4((xn + 1) / 2 * kWidth, (1 - yn) / 2 * kHeight, (zn + 1) / 2, w));
        m.colors.push_back(Vec3(0.5) + 0.5 * Vec3(p));
    }
    m.indices = object.indices;
    return cache.emplace(level, std::move(m)).first->second;
}

} // namespace rf::bench
