// Test-only reference: the z-buffer as it was before the tiled kernel, drawn band by band with
// one setupTriangle + rasterTriangle call per triangle and band and a shader call for every
// fragment that passes. The tiled renderZBuffer must produce the same bytes and counters.
#pragma once

#include "core/Error.h"
#include "core/raster/Tiles.h"
#include "core/raster/ZBuffer.h"

#include <algorithm>
#include <limits>
#include <thread>

namespace rf::testing {

namespace ref {

enum class Fate : uint8_t { Raster, Culled, Degenerate, Offscreen };

struct TriangleRecord {
    int y0 = 0, y1 = 0; // rows [y0, y1) it may cover inside the rect
    Fate fate = Fate::Offscreen;
};

inline void gather(const Mesh& mesh, size_t face, Vec4 v[3]) {
    for (int k = 0; k < 3; ++k)
        v[k] = mesh.positions[mesh.indices[3 * face + k]];
}

inline void checkInputs(const Mesh& mesh, const Framebuffer& fb) {
    if (fb.width < 0 || fb.height < 0)
        throw InputError("z-buffer: framebuffer size " + std::to_string(fb.width) + "x" +
                         std::to_string(fb.height) + " is negative");
    const size_t n = size_t(fb.width) * size_t(fb.height);
    if (fb.color.size() != n || fb.depth.size() != n || fb.primId.size() != n)
        throw InputError("z-buffer: framebuffer arrays do not match its size " +
                         std::to_string(fb.width) + "x" + std::to_string(fb.height));
    if (mesh.indices.size() % 3 != 0)
        throw InputError("z-buffer: mesh has " + std::to_string(mesh.indices.size()) +
                         " indices, not a multiple of 3");
    const size_t nv = mesh.vertexCount();
    for (size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= nv)
            throw InputError("z-buffer: triangle " + std::to_string(i / 3) + " uses vertex " +
                             std::to_string(mesh.indices[i]) + " but the mesh has " +
                             std::to_string(nv) + " vertices");
    if (!mesh.faceIds.empty()) {
        if (mesh.faceIds.size() != mesh.triangleCount())
            throw InputError("z-buffer: mesh has " + std::to_string(mesh.faceIds.size()) +
                             " face ids for " + std::to_string(mesh.triangleCount()) +
                             " triangles");
        for (size_t f = 0; f < mesh.faceIds.size(); ++f)
            if (mesh.faceIds[f] > uint32_t(std::numeric_limits<int32_t>::max()))
                throw InputError("z-buffer: face id " + std::to_string(mesh.faceIds[f]) +
                                 " of triangle " + std::to_string(f) +
                                 " does not fit the int32 id buffer");
    } else if (mesh.triangleCount() > size_t(std::numeric_limits<int32_t>::max())) {
        throw InputError("z-buffer: too many triangles for the int32 id buffer");
    }
}

} // namespace ref

using namespace ref;

inline void renderZBufferReference(const Mesh& screenMesh, Framebuffer& fb,
                                   const ZBufferSettings& settings, const FragmentShader& shade,
                                   ZBufferCounters& counters) {
    const Mesh& mesh = screenMesh;
    checkInputs(mesh, fb);
    if (settings.threads < 0)
        throw InputError("z-buffer: threads must be >= 0, got " + std::to_string(settings.threads));
    if (!shade)
        throw InputError("z-buffer: no fragment shader given");
    const size_t n = size_t(fb.width) * size_t(fb.height);
    if (fb.overflow.size() != n)
        fb.overflow.assign(n, 0);

    PixelRect rect = PixelRect::ofSize(fb.width, fb.height);
    if (settings.raster.scissor)
        rect = rect.intersect(*settings.raster.scissor);

    // Pass 1 (serial): validate and classify every triangle, so errors name the triangle and
    // the workers only scan.
    const size_t faces = mesh.triangleCount();
    ZBufferCounters total;
    total.trianglesIn = faces;
    std::vector<TriangleRecord> records(faces);
    for (size_t f = 0; f < faces; ++f) {
        Vec4 v[3];
        gather(mesh, f, v);
        TriangleSetup t;
        try {
            t = setupTriangle(v, settings.raster);
        } catch (const InputError& e) {
            throw InputError("z-buffer: triangle " + std::to_string(f) + ": " + e.what());
        }
        TriangleRecord& r = records[f];
        if (t.degenerate()) {
            r.fate = Fate::Degenerate;
            ++total.degenerate;
        } else if (settings.cullBackFaces && t.winding != settings.frontFace) {
            r.fate = Fate::Culled;
            ++total.culled;
        } else if (const PixelRect b = t.boundsIn(rect); b.empty()) {
            r.fate = Fate::Offscreen;
            ++total.offscreen;
        } else {
            r.fate = Fate::Raster;
            r.y0 = b.y0;
            r.y1 = b.y1;
            ++total.rasterized;
        }
    }

    if (!rect.empty() && total.rasterized > 0) {
        // Stored depth in the chosen format, starting from what the framebuffer holds.
        std::vector<uint32_t> stored(n);
        for (size_t i = 0; i < n; ++i)
            stored[i] = encodeDepth(settings.format, fb.depth[i], settings.decimalDigits);
        std::vector<uint8_t> written(n, 0); // one byte per pixel: bands never share a byte

        int threads = settings.threads;
        if (threads == 0)
            threads = int(std::max(1u, std::thread::hardware_concurrency()));
        // Several bands per thread balance uneven scenes; the split never changes the output.
        const int bandCount = threads == 1 ? 1 : std::min(rect.height(), threads * 4);
        const int rows = (rect.height() + bandCount - 1) / bandCount;
        const std::vector<PixelRect> bands = horizontalBands(rect, rows);
        std::vector<ZBufferCounters> bandCounters(bands.size());
        const DepthFormat format = settings.format;
        const DepthCompare compare = settings.compare;

        runBands(bands.size(), threads, [&](size_t bi) {
            const PixelRect& band = bands[bi];
            ZBufferCounters& c = bandCounters[bi];
            for (size_t f = 0; f < faces; ++f) {
                const TriangleRecord& r = records[f];
                if (r.fate != Fate::Raster || r.y1 <= band.y0 || r.y0 >= band.y1)
                    continue;
                Vec4 v[3];
                gather(mesh, f, v);
                const TriangleSetup t = setupTriangle(v, settings.raster);
                const Material& material = mesh.materialOf(f);
                const double offset =
                    material.offsetFactor == 0.0 && material.offsetUnits == 0.0
                        ? 0.0
                        : polygonOffset(format, material.offsetFactor, material.offsetUnits,
                                        depthSlope(t.x, t.y, t.z, settings.raster.subpixelBits),
                                        std::min({t.z[0], t.z[1], t.z[2]}),
                                        std::max({t.z[0], t.z[1], t.z[2]}), settings.decimalDigits);
                const int32_t id = mesh.faceIds.empty() ? int32_t(f) : int32_t(mesh.faceIds[f]);
                rasterTriangle(
                    t, band, [&](int x, int y, double depth, double b0, double b1, double b2) {
                        ++c.fragments;
                        if (!(depth >= 0.0 && depth <= 1.0)) {
                            ++c.depthClipped;
                            return;
                        }
                        ++c.depthTests;
                        const size_t i = fb.index(x, y);
                        const uint32_t incoming = encodeDepth(
                            format, offset == 0.0 ? depth : std::clamp(depth + offset, 0.0, 1.0),
                            settings.decimalDigits);
                        if (!depthPasses(format, compare, incoming, stored[i]))
                            return;
                        ++c.depthPassed;
                        if (written[i])
                            ++c.overdraw;
                        written[i] = 1;
                        if (settings.depthWrite) {
                            stored[i] = incoming;
                            fb.depth[i] = decodeDepth(format, incoming, settings.decimalDigits);
                        }
                        bool overflow = false;
                        fb.color[i] = shade(f, b0, b1, b2, &overflow);
                        fb.primId[i] = id;
                        fb.overflow[i] = overflow ? 1 : 0;
                    });
            }
        });
        for (const ZBufferCounters& c : bandCounters)
            total += c;
    }
    counters = total;
}

} // namespace rf::testing
