#include "plugins/embree/EmbreeRaycast.h"

#include "core/Error.h"
#include "core/raster/Tiles.h"
#include "core/visibility/ScreenTriangles.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace rf {

namespace {

struct DeviceDeleter {
    void operator()(RTCDevice d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
    void operator()(RTCScene s) const { rtcReleaseScene(s); }
};
using Device = std::unique_ptr<RTCDeviceTy, DeviceDeleter>;
using Scene = std::unique_ptr<RTCSceneTy, SceneDeleter>;

const char* errorName(RTCError e) {
    switch (e) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
    default: return "unknown error";
    }
}

void check(RTCDevice device, const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
        throw RunError(std::string("embree: ") + what + ": " + errorName(e));
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

RTCBuildQuality buildQuality(EmbreeQuality q) {
    switch (q) {
    case EmbreeQuality::Low: return RTC_BUILD_QUALITY_LOW;
    case EmbreeQuality::High: return RTC_BUILD_QUALITY_HIGH;
    default: return RTC_BUILD_QUALITY_MEDIUM;
    }
}

// The hit Embree found on triangle `face` at pixel (x, y): the double ray test's when it also
// holds the centre, else from Embree's barycentrics (λ = 1 − u − v, u, v, screen-linear).
RayHit hitFrom(const Mesh& mesh, uint32_t face, float u, float v, int x, int y, bool& rederived) {
    Vec4 p[3];
    gatherTriangle(mesh, face, p);
    RayHit h = castRayAtTriangle(p, face, x, y);
    rederived = h.hit;
    if (h.hit)
        return h;
    const double l[3] = {1.0 - double(u) - double(v), double(u), double(v)};
    double q[3], sumQ = 0.0;
    h.depth = 0.0;
    for (int i = 0; i < 3; ++i) {
        h.depth += l[i] * p[i].z;
        q[i] = l[i] / p[i].w;
        sumQ += q[i];
    }
    h.depth = std::clamp(h.depth, 0.0, 1.0);
    h.hit = true;
    h.face = face;
    h.invW = sumQ;
    for (int i = 0; i < 3; ++i)
        h.b[i] = q[i] / sumQ;
    return h;
}

} // namespace

void renderEmbree(const Mesh& mesh, Framebuffer& fb, const EmbreeSettings& settings,
                  const FragmentShader& shade, EmbreeCounters& counters, RaycastTimes* times) {
    const auto t0 = std::chrono::steady_clock::now();
    const PixelRect rect = beginScreenDraw("embree", mesh, fb, shade);
    const int threads = resolveThreads("embree", settings.threads);
    EmbreeCounters c;
    const size_t faces = mesh.triangleCount();
    c.trianglesIn = faces;
    std::vector<uint32_t> faceOf; // Embree's primitive id → face
    faceOf.reserve(faces);
    for (size_t f = 0; f < faces; ++f) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        const double area2 =
            (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
        if (!(area2 != 0.0) || !std::isfinite(area2)) {
            ++c.degenerate;
            continue;
        }
        const Winding w = area2 > 0.0 ? Winding::Clockwise : Winding::CounterClockwise;
        if (settings.cullBackFaces && w != settings.frontFace) {
            ++c.culled;
            continue;
        }
        faceOf.push_back(uint32_t(f));
    }
    c.inScene = faceOf.size();
    if (rect.empty() || faceOf.empty()) {
        counters = c;
        if (times)
            *times = {msSince(t0), 0.0};
        return;
    }

    const std::string config = "threads=" + std::to_string(threads);
    Device device(rtcNewDevice(config.c_str()));
    if (!device)
        throw RunError(std::string("embree: cannot create a device: ") +
                       errorName(rtcGetDeviceError(nullptr)));
    Scene scene(rtcNewScene(device.get()));
    check(device.get(), "new scene");
    rtcSetSceneBuildQuality(scene.get(), buildQuality(settings.quality));
    rtcSetSceneFlags(scene.get(), RTC_SCENE_FLAG_ROBUST);
    RTCGeometry geometry = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    check(device.get(), "new geometry");
    rtcSetGeometryBuildQuality(geometry, buildQuality(settings.quality));
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.positions.size()));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), faceOf.size()));
    if (!vertices || !indices) {
        rtcReleaseGeometry(geometry);
        check(device.get(), "geometry buffers");
        throw RunError("embree: no geometry buffers");
    }
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec4& p = mesh.positions[i];
        vertices[3 * i] = float(p.x);
        vertices[3 * i + 1] = float(p.y);
        vertices[3 * i + 2] = float(p.z);
    }
    for (size_t k = 0; k < faceOf.size(); ++k)
        for (int j = 0; j < 3; ++j)
            indices[3 * k + size_t(j)] = mesh.indices[3 * size_t(faceOf[k]) + size_t(j)];
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene.get(), geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene.get());
    check(device.get(), "scene build");
    const double buildMs = msSince(t0);

    // Rays from depth 0 along +depth, met up to depth 1: t is the depth where they hit.
    const auto t1 = std::chrono::steady_clock::now();
    const int rowBlocks = (rect.height() + 3) / 4;
    std::vector<EmbreeCounters> blockCounters(static_cast<size_t>(rowBlocks));
    const auto write = [&](int x, int y, unsigned primId, float u, float v, EmbreeCounters& bc) {
        bool rederived = false;
        const RayHit h = hitFrom(mesh, faceOf[primId], u, v, x, y, rederived);
        ++bc.hits;
        bc.rederived += rederived;
        const size_t i = fb.index(x, y);
        bool overflow = false;
        fb.color[i] = shade(h.face, h.b[0], h.b[1], h.b[2], &overflow);
        fb.depth[i] = h.depth;
        fb.primId[i] = primIdOf(mesh, h.face);
        fb.overflow[i] = overflow ? 1 : 0;
    };
    // Bands of 4 rows on std::threads: on parallelFor, with an Embree device alive, the
    // calling thread was seen to cast every ray itself (no oneTBB worker joined in).
    runBands(size_t(rowBlocks), threads, [&](size_t block) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        EmbreeCounters& bc = blockCounters[block];
        const int y0 = rect.y0 + 4 * int(block), y1 = std::min(rect.y1, y0 + 4);
        if (!settings.packets) {
            for (int y = y0; y < y1; ++y)
                for (int x = rect.x0; x < rect.x1; ++x) {
                    RTCRayHit rh{};
                    rh.ray.org_x = float(x + 0.5);
                    rh.ray.org_y = float(y + 0.5);
                    rh.ray.org_z = 0.0f;
                    rh.ray.dir_z = 1.0f;
                    rh.ray.tnear = 0.0f;
                    rh.ray.tfar = 1.0f;
                    rh.ray.mask = std::numeric_limits<unsigned>::max();
                    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(scene.get(), &context, &rh);
                    ++bc.rays;
                    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID)
                        write(x, y, rh.hit.primID, rh.hit.u, rh.hit.v, bc);
                }
            return;
        }
        // 4×4 pixels per packet.
        for (int x0 = rect.x0; x0 < rect.x1; x0 += 4) {
            alignas(64) RTCRayHit16 rh{};
            alignas(64) int valid[16];
            for (int k = 0; k < 16; ++k) {
                const int x = x0 + k % 4, y = y0 + k / 4;
                valid[k] = x < rect.x1 && y < y1 ? -1 : 0;
                rh.ray.org_x[k] = float(x + 0.5);
                rh.ray.org_y[k] = float(y + 0.5);
                rh.ray.dir_z[k] = 1.0f;
                rh.ray.tfar[k] = 1.0f;
                rh.ray.mask[k] = std::numeric_limits<unsigned>::max();
                rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect16(valid, scene.get(), &context, &rh);
            for (int k = 0; k < 16; ++k) {
                if (!valid[k])
                    continue;
                ++bc.rays;
                if (rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID)
                    write(x0 + k % 4, y0 + k / 4, rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], bc);
            }
        }
    });
    check(device.get(), "trace");
    for (const EmbreeCounters& b : blockCounters) {
        c.rays += b.rays;
        c.hits += b.hits;
        c.rederived += b.rederived;
    }
    counters = c;
    if (times)
        *times = {buildMs, msSince(t1)};
}

} // namespace rf
