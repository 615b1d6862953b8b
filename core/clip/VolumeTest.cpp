#include "core/clip/VolumeTest.h"

#include "core/clip/Outcode.h"

namespace rf {

namespace {
template <class Outcode> VolumeTest classify(const Mesh& mesh, Outcode outcode) {
    if (mesh.positions.empty())
        return VolumeTest::Inside;
    unsigned any = 0, all = ~0u;
    for (auto& p : mesh.positions) {
        if (!isFinite(p))
            return VolumeTest::Straddles; // the clipper reports it
        unsigned code = outcode(p);
        any |= code;
        all &= code;
    }
    // OR = 0: all inside; AND ≠ 0: all beyond one plane (the trivial tests, for the whole mesh).
    return any == 0 ? VolumeTest::Inside : all != 0 ? VolumeTest::Outside : VolumeTest::Straddles;
}
} // namespace

VolumeTest classifyClipSpace(const Mesh& mesh) {
    const bool reversed = mesh.depthRange == DepthRange::Reversed;
    return classify(mesh, [reversed](const Vec4& p) {
        return outcodeClip(p, reversed) | (p.w > kDefaultWEpsilon ? 0u : kOutW);
    });
}

VolumeTest classifyFrustum(const Mesh& mesh, const Frustum& frustum) {
    return classify(mesh, [&](const Vec4& p) { return outcodeFrustum(Vec3(p), frustum); });
}

} // namespace rf
