// What every visibility method promises, one parameterised suite over the z-buffer, painter's,
// ray casting and BSP: an empty mesh leaves the framebuffer as it was; on scenes whose depth
// order is unambiguous (disjoint depth ranges) every method shows the same primitive ids as
// the z-buffer; culling drops back faces alike; the bytes do not depend on the thread count;
// bad input is refused with InputError.
#include "tests/core/visibility/VisibilityScenes.h"

#include "core/Error.h"
#include "core/visibility/Bsp.h"
#include "core/visibility/Painter.h"
#include "core/visibility/Raycast.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

namespace rf {
namespace {

using namespace rf::testing;

struct Method {
    std::string name;
    /// Renders `m` into `fb` with `threads` threads, back faces culled or not.
    std::function<void(const Mesh& m, Framebuffer& fb, int threads, bool cull)> render;
};

std::vector<Method> methods() {
    return {
        {"zbuffer",
         [](const Mesh& m, Framebuffer& fb, int threads, bool cull) {
             ZBufferSettings s;
             s.threads = threads;
             s.cullBackFaces = cull;
             ZBufferCounters c;
             renderZBuffer(m, fb, s, defaultFragmentShader(m), c);
         }},
        {"painter",
         [](const Mesh& m, Framebuffer& fb, int threads, bool cull) {
             PainterSettings s;
             s.threads = threads;
             s.cullBackFaces = cull;
             PainterCounters c;
             renderPainter(m, fb, s, defaultFragmentShader(m), c);
         }},
        {"raycast",
         [](const Mesh& m, Framebuffer& fb, int threads, bool cull) {
             RaycastSettings s;
             s.threads = threads;
             s.cullBackFaces = cull;
             RaycastCounters c;
             renderRaycast(m, fb, s, defaultFragmentShader(m), c);
         }},
        {"bsp",
         [](const Mesh& m, Framebuffer& fb, int threads, bool cull) {
             BspSettings s;
             s.threads = threads;
             s.cullBackFaces = cull;
             BspCounters c;
             renderBsp(m, fb, s, defaultFragmentShader(m), c);
         }},
    };
}

/// Quads at disjoint depths, overlapping on screen, drawn in an order that is not the depth
/// order, with vertex colours; each quad's two triangles share its id (0, 2, 4, 6).
Mesh layeredQuads() {
    Mesh m = screenMesh();
    addQuad(m, 4, 4, 40, 30, 0.7, 0.72, 0);
    addQuad(m, 20, 10, 60, 44, 0.2, 0.22, 2);
    addQuad(m, 10, 20, 50, 40, 0.5, 0.52, 4);
    addQuad(m, 0, 0, 64, 48, 0.9, 0.92, 6); // a floor behind everything
    m.colors.clear();
    for (size_t v = 0; v < m.vertexCount(); ++v)
        m.colors.push_back(Vec3(double(v % 3) / 2, double(v % 5) / 4, double(v % 7) / 6));
    return m;
}

std::vector<int32_t> idsOf(const Framebuffer& fb) { return {fb.primId.begin(), fb.primId.end()}; }

class VisibilityContract : public ::testing::TestWithParam<Method> {};

TEST_P(VisibilityContract, AnEmptyMeshLeavesTheFramebufferAsItWas) {
    Framebuffer fb(16, 8, Vec3f(0.25f, 0.5f, 0.75f)), before = fb;
    GetParam().render(screenMesh(), fb, 1, false);
    EXPECT_TRUE(sameBytes(fb, before));
}

TEST_P(VisibilityContract, DisjointDepthsShowTheZBuffersIds) {
    const Mesh m = layeredQuads();
    const Framebuffer reference = zbufferOf(m, 64, 48);
    Framebuffer fb(64, 48);
    GetParam().render(m, fb, 1, false);
    EXPECT_EQ(idsOf(fb), idsOf(reference));
    // The nearest quad (id 2) is seen where it is, the floor (id 6) in a corner.
    EXPECT_EQ(fb.primId[fb.index(30, 20)], 2);
    EXPECT_EQ(fb.primId[fb.index(63, 0)], 6);
}

TEST_P(VisibilityContract, CullingDropsTheSameBackFaces) {
    Mesh m = layeredQuads();
    // Turn the nearest quad around: culled, the quad behind it shows instead.
    for (size_t t = 2; t < 4; ++t)
        std::swap(m.indices[3 * t + 1], m.indices[3 * t + 2]);
    const Framebuffer reference = [&] {
        Framebuffer fb(64, 48);
        methods()[0].render(m, fb, 1, true);
        return fb;
    }();
    Framebuffer fb(64, 48);
    GetParam().render(m, fb, 1, true);
    EXPECT_EQ(idsOf(fb), idsOf(reference));
    for (int32_t id : fb.primId)
        EXPECT_NE(id, 2);
    EXPECT_EQ(fb.primId[fb.index(30, 20)], 4); // the quad behind it
}

TEST_P(VisibilityContract, TheBytesDoNotDependOnTheThreadCount) {
    const Mesh m = layeredQuads();
    Framebuffer one(64, 48), three(64, 48);
    GetParam().render(m, one, 1, false);
    GetParam().render(m, three, 3, false);
    EXPECT_TRUE(sameBytes(one, three));
}

TEST_P(VisibilityContract, BadInputIsRefused) {
    Mesh m = layeredQuads();
    m.indices.push_back(0); // not a multiple of 3
    Framebuffer fb(64, 48);
    EXPECT_THROW(GetParam().render(m, fb, 1, false), InputError);
    m = layeredQuads();
    m.positions[0].x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(GetParam().render(m, fb, 1, false), InputError);
}

INSTANTIATE_TEST_SUITE_P(Methods, VisibilityContract, ::testing::ValuesIn(methods()),
                         [](const ::testing::TestParamInfo<Method>& method) {
                             return method.param.name;
                         });

} // namespace
} // namespace rf
