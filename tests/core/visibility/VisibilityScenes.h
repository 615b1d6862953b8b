// Screen-space scenes shared by the visibility tests: quads, the three sticks, and meshes
// projected through a perspective camera.
#pragma once

#include "core/Values.h"
#include "core/geometry/Procedural.h"
#include "core/raster/ZBuffer.h"

#include <cmath>
#include <cstring>
#include <vector>

namespace rf::testing {

inline Mesh screenMesh() {
    Mesh m;
    m.space = Space::Screen;
    return m;
}

/// Appends the triangle (a, b, c) with face id `id` (faceIds must stay in step).
inline void addTriangle(Mesh& m, const Vec4& a, const Vec4& b, const Vec4& c, uint32_t id) {
    const uint32_t base = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {a, b, c});
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    m.faceIds.push_back(id);
}

/// An axis-aligned quad [x0, x1] × [y0, y1] whose depth is z0 at x0 and z1 at x1.
inline void addQuad(Mesh& m, double x0, double y0, double x1, double y1, double z0, double z1,
                    uint32_t id) {
    addTriangle(m, {x0, y0, z0, 1}, {x0, y1, z0, 1}, {x1, y1, z1, 1}, id);
    addTriangle(m, {x0, y0, z0, 1}, {x1, y1, z1, 1}, {x1, y0, z1, 1}, id);
}

/// Rounds x, y to the 2^-bits grid, so the kernel's snapping leaves them unchanged.
inline void snapToGrid(Mesh& m, int bits) {
    const double s = std::ldexp(1.0, bits);
    for (Vec4& p : m.positions) {
        p.x = std::round(p.x * s) / s;
        p.y = std::round(p.y * s) / s;
    }
}

/// How threeSticks builds each stick.
enum class Sticks { QuadIdPerTriangle, QuadIdPerStick, OneTriangle };

/// The three sticks on a `size`² screen: stick i runs along direction 90° + 120°·i, offset
/// from the centre, its depth rising along its length, so stick i lies over stick i+1 where
/// they cross: a cycle of three. A stick is a quad (face ids 2i, 2i+1, or i for both) or one
/// tapered triangle (face id i).
inline Mesh threeSticks(double size, Sticks kind = Sticks::QuadIdPerTriangle) {
    const bool idPerTriangle = kind == Sticks::QuadIdPerTriangle;
    Mesh m = screenMesh();
    const double pi = std::acos(-1.0);
    const double c = size / 2, r = 0.12 * size, len = 0.42 * size, hw = 0.05 * size;
    for (int i = 0; i < 3; ++i) {
        const double t = (90.0 + 120.0 * i) * pi / 180.0;
        const Vec2 d(std::cos(t), std::sin(t)), n(-std::sin(t), std::cos(t));
        const auto at = [&](double s, double o) {
            const Vec2 p = Vec2(c) + r * n + s * d + o * n;
            return Vec4(p.x, p.y, 0.5 + 0.3 * s / len, 1.0);
        };
        const uint32_t a = idPerTriangle ? uint32_t(2 * i) : uint32_t(i);
        const uint32_t b = idPerTriangle ? uint32_t(2 * i + 1) : uint32_t(i);
        if (kind == Sticks::OneTriangle) {
            addTriangle(m, at(-len, -hw), at(len, 0), at(-len, hw), a);
            continue;
        }
        addTriangle(m, at(-len, -hw), at(len, -hw), at(len, hw), a);
        addTriangle(m, at(-len, -hw), at(len, hw), at(-len, hw), b);
    }
    return m;
}

/// `objectMesh` seen by a perspective camera at (0, 0, eyeZ) looking down −z (fovy 40°,
/// near 0.5, far 20), in screen space for a width × height framebuffer: x, y in pixels (row 0
/// at the top), depth = (z_ndc + 1)/2, w = clip w. Face ids 0..F−1, vertex colours from the
/// position so the shading varies.
inline Mesh perspectiveScreenMesh(const Mesh& objectMesh, const Vec3& offset, double eyeZ,
                                  int width, int height) {
    Mesh m = screenMesh();
    const double f = 1.0 / std::tan(20.0 * std::acos(-1.0) / 180.0);
    const double aspect = double(width) / double(height), n = 0.5, fa = 20.0;
    for (const Vec4& p : objectMesh.positions) {
        const Vec3 pc = Vec3(p) + offset - Vec3(0, 0, eyeZ); // camera space
        const double w = -pc.z;
        const double xn = f / aspect * pc.x / w, yn = f * pc.y / w;
        const double zn = ((fa + n) / (n - fa) * pc.z + 2 * fa * n / (n - fa)) / w;
        m.positions.push_back(Vec4((xn + 1) / 2 * width, (1 - yn) / 2 * height, (zn + 1) / 2, w));
        m.colors.push_back(Vec3(0.5) + 0.5 * glm::normalize(Vec3(p) + Vec3(1e-9)));
    }
    m.indices = objectMesh.indices;
    for (size_t i = 0; i < m.triangleCount(); ++i)
        m.faceIds.push_back(uint32_t(i));
    return m;
}

/// The clip w that perspectiveScreenMesh's camera gives a point of screen depth `depth`:
/// z_ndc = 2·depth − 1 and w = 2fn / ((n − f) z_ndc + f + n).
inline double wOfDepth(double depth) {
    const double n = 0.5, f = 20.0, zn = 2 * depth - 1;
    return 2 * f * n / ((n - f) * zn + f + n);
}

/// Concatenates b after a, offsetting b's indices and face ids by a's counts.
inline Mesh concat(const Mesh& a, const Mesh& b) {
    Mesh m = a;
    const uint32_t nv = uint32_t(a.positions.size()), nf = uint32_t(a.triangleCount());
    m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
    m.colors.insert(m.colors.end(), b.colors.begin(), b.colors.end());
    for (uint32_t i : b.indices)
        m.indices.push_back(i + nv);
    for (size_t f = 0; f < b.triangleCount(); ++f)
        m.faceIds.push_back(nf + uint32_t(b.faceIds.empty() ? f : b.faceIds[f]));
    return m;
}

inline Framebuffer zbufferOf(const Mesh& m, int w, int h, int subpixelBits = 8,
                             ZBufferCounters* counters = nullptr) {
    Framebuffer fb(w, h);
    ZBufferSettings s;
    s.raster.subpixelBits = subpixelBits;
    ZBufferCounters c;
    renderZBuffer(m, fb, s, defaultFragmentShader(m), c);
    if (counters)
        *counters = c;
    return fb;
}

inline bool sameBytes(const Framebuffer& a, const Framebuffer& b) {
    return a.width == b.width && a.height == b.height && a.color.size() == b.color.size() &&
           std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(Vec3f)) == 0 &&
           std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(double)) == 0 &&
           a.primId == b.primId && a.overflow == b.overflow;
}

inline bool allFinite(const Framebuffer& fb) {
    for (size_t i = 0; i < fb.color.size(); ++i)
        if (!std::isfinite(fb.color[i].x) || !std::isfinite(fb.color[i].y) ||
            !std::isfinite(fb.color[i].z) || !std::isfinite(fb.depth[i]))
            return false;
    return true;
}

/// Distance from (px, py) to the segment a–b in 2-D.
inline double segmentDistance(const Vec4& a, const Vec4& b, double px, double py) {
    const Vec2 d(b.x - a.x, b.y - a.y), p(px - a.x, py - a.y);
    const double len2 = glm::dot(d, d);
    const double t = len2 > 0 ? std::clamp(glm::dot(p, d) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - t * d);
}

/// Whether the centre of pixel (x, y) lies within `eps` px of an edge of mesh triangle f.
inline bool nearEdgeOf(const Mesh& m, size_t f, int x, int y, double eps) {
    for (int k = 0; k < 3; ++k) {
        const Vec4& a = m.positions[m.indices[3 * f + k]];
        const Vec4& b = m.positions[m.indices[3 * f + (k + 1) % 3]];
        if (segmentDistance(a, b, x + 0.5, y + 0.5) <= eps)
            return true;
    }
    return false;
}

/// The mesh index of the triangle with face id `id` (tests use unique ids).
inline size_t faceOfId(const Mesh& m, int32_t id) {
    for (size_t f = 0; f < m.faceIds.size(); ++f)
        if (int32_t(m.faceIds[f]) == id)
            return f;
    return size_t(-1);
}

} // namespace rf::testing
