#include "core/visibility/ScreenTriangles.h"

#include "core/Error.h"

#include <algorithm>
#include <limits>
#include <thread>

namespace rf {

void checkScreenMesh(const char* who, const Mesh& mesh, Framebuffer& fb) {
    const std::string w = who;
    if (fb.width < 0 || fb.height < 0)
        throw InputError(w + ": framebuffer size " + std::to_string(fb.width) + "x" +
                         std::to_string(fb.height) + " is negative");
    const size_t n = size_t(fb.width) * size_t(fb.height);
    if (fb.color.size() != n || fb.depth.size() != n || fb.primId.size() != n)
        throw InputError(w + ": framebuffer arrays do not match its size " +
                         std::to_string(fb.width) + "x" + std::to_string(fb.height));
    if (fb.overflow.size() != n)
        fb.overflow.assign(n, 0);
    if (mesh.indices.size() % 3 != 0)
        throw InputError(w + ": mesh has " + std::to_string(mesh.indices.size()) +
                         " indices, not a multiple of 3");
    const size_t nv = mesh.vertexCount();
    if (const size_t i = firstIndexAtLeast(mesh.indices.data(), mesh.indices.size(), nv);
        i < mesh.indices.size())
        throw InputError(w + ": triangle " + std::to_string(i / 3) + " uses vertex " +
                         std::to_string(mesh.indices[i]) + " but the mesh has " +
                         std::to_string(nv) + " vertices");
    if (!mesh.faceIds.empty()) {
        if (mesh.faceIds.size() != mesh.triangleCount())
            throw InputError(w + ": mesh has " + std::to_string(mesh.faceIds.size()) +
                             " face ids for " + std::to_string(mesh.triangleCount()) +
                             " triangles");
        for (size_t f = 0; f < mesh.faceIds.size(); ++f)
            if (mesh.faceIds[f] > uint32_t(std::numeric_limits<int32_t>::max()))
                throw InputError(w + ": face id " + std::to_string(mesh.faceIds[f]) +
                                 " of triangle " + std::to_string(f) +
                                 " does not fit the int32 id buffer");
    } else if (mesh.triangleCount() > size_t(std::numeric_limits<int32_t>::max())) {
        throw InputError(w + ": too many triangles for the int32 id buffer");
    }
    for (size_t i = 0; i < mesh.indices.size(); ++i) {
        const Vec4& p = mesh.positions[mesh.indices[i]];
        if (!isFinite(p) || !(p.w > 0.0) || !std::isfinite(1.0 / p.w))
            throw InputError(w + ": triangle " + std::to_string(i / 3) + " vertex " +
                             std::to_string(i % 3) +
                             (isFinite(p) ? " has w <= 0 (at or behind the eye); clip first"
                                          : " is not finite"));
    }
}

bool depthPlaneOf(const Vec4 v[3], DepthPlane& plane) {
    // Solve z_i = a x_i + b y_i + c: with e1 = v1 − v0, e2 = v2 − v0 and
    // D = e1x e2y − e1y e2x (twice the signed screen area), Cramer's rule gives a, b.
    const double e1x = v[1].x - v[0].x, e1y = v[1].y - v[0].y, e1z = v[1].z - v[0].z;
    const double e2x = v[2].x - v[0].x, e2y = v[2].y - v[0].y, e2z = v[2].z - v[0].z;
    const double det = e1x * e2y - e1y * e2x;
    if (!(det != 0.0) || !std::isfinite(det))
        return false;
    plane.a = (e1z * e2y - e1y * e2z) / det;
    plane.b = (e1x * e2z - e1z * e2x) / det;
    plane.x0 = v[0].x;
    plane.y0 = v[0].y;
    plane.z0 = v[0].z;
    return std::isfinite(plane.a) && std::isfinite(plane.b);
}

PixelRect beginScreenDraw(const char* who, const Mesh& screenMesh, Framebuffer& fb,
                          const FragmentShader& shade, const std::optional<PixelRect>& scissor) {
    checkScreenMesh(who, screenMesh, fb);
    if (!shade)
        throw InputError(std::string(who) + ": no fragment shader given");
    PixelRect rect = PixelRect::ofSize(fb.width, fb.height);
    return scissor ? rect.intersect(*scissor) : rect;
}

int resolveThreads(const char* who, int threads) {
    if (threads < 0)
        throw InputError(std::string(who) + ": threads must be >= 0, got " +
                         std::to_string(threads));
    if (threads == 0)
        threads = int(std::max(1u, std::thread::hardware_concurrency()));
    return threads;
}

} // namespace rf
