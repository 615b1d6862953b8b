// Slicing a mesh into consecutive face shares: shares tile the faces, ids stay global,
// vertices are compacted in order, the whole range is the mesh itself.
#include "core/geometry/MeshSlice.h"

#include "core/Error.h"
#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

namespace rf {
namespace {

TEST(FaceShare, SharesAreConsecutiveAndDifferByAtMostOne) {
    for (size_t faces : {size_t(0), size_t(1), size_t(5), size_t(13), size_t(1000003)})
        for (int parts = 1; parts <= 9; ++parts) {
            size_t next = 0, lo = faces, hi = 0;
            for (int p = 0; p < parts; ++p) {
                const auto [b, e] = faceShare(faces, parts, p);
                EXPECT_EQ(b, next);
                next = e;
                lo = std::min(lo, e - b);
                hi = std::max(hi, e - b);
            }
            EXPECT_EQ(next, faces);
            EXPECT_LE(hi - lo, 1u);
        }
    EXPECT_THROW(faceShare(10, 0, 0), InputError);
    EXPECT_THROW(faceShare(10, 2, 2), InputError);
}

Mesh quadStrip() {
    // Four triangles over six vertices, per-vertex colours, per-face colours.
    Mesh m;
    for (int i = 0; i < 6; ++i) {
        m.positions.push_back(Vec4(double(i), double(i % 2), 0.0, 1.0));
        m.colors.push_back(Vec3(double(i)));
    }
    m.indices = std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4};
    m.faceColors = std::vector<Vec3>{Vec3(0.0), Vec3(1.0), Vec3(2.0), Vec3(3.0)};
    return m;
}

TEST(SliceFaces, KeepsGlobalIdsAndCompactsVertices) {
    const Mesh m = quadStrip();
    const Mesh s = sliceFaces(m, 2, 4);
    ASSERT_EQ(s.triangleCount(), 2u);
    EXPECT_EQ(std::vector<uint32_t>(s.faceIds.begin(), s.faceIds.end()),
              (std::vector<uint32_t>{2, 3}));
    // Vertices 2..5 kept, in order.
    ASSERT_EQ(s.vertexCount(), 4u);
    EXPECT_EQ(s.positions[0], m.positions[2]);
    EXPECT_EQ(s.colors[3], m.colors[5]);
    EXPECT_EQ(std::vector<uint32_t>(s.indices.begin(), s.indices.end()),
              (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_EQ(s.faceColors[1], Vec3(3.0));
    // Each triangle's vertices are the same points as before.
    for (size_t f = 0; f < 2; ++f)
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(s.positions[s.indices[3 * f + size_t(k)]],
                      m.positions[m.indices[3 * (f + 2) + size_t(k)]]);
}

TEST(SliceFaces, WholeRangeSharesEveryArray) {
    const Mesh m = quadStrip();
    const Mesh s = sliceFaces(m, 0, 4);
    EXPECT_EQ(s.positions.data(), m.positions.data());
    EXPECT_EQ(s.faceIds.size(), 4u);
}

TEST(SliceFaces, EmptyRangeAndBadInput) {
    const Mesh m = quadStrip();
    const Mesh s = sliceFaces(m, 3, 3);
    EXPECT_EQ(s.triangleCount(), 0u);
    EXPECT_EQ(s.vertexCount(), 0u);
    EXPECT_THROW(sliceFaces(m, 3, 5), InputError);
    Mesh bad = m;
    bad.indices.mut()[11] = 40;
    EXPECT_THROW(sliceFaces(bad, 2, 4), InputError);
}

TEST(SliceFaces, SharesOfAnIcosphereKeepEveryTriangle) {
    const Mesh m = makeIcosphere(2, 1.0);
    size_t total = 0;
    for (int p = 0; p < 3; ++p) {
        const auto [b, e] = faceShare(m.triangleCount(), 3, p);
        const Mesh s = sliceFaces(m, b, e);
        total += s.triangleCount();
        for (size_t f = 0; f < s.triangleCount(); ++f) {
            EXPECT_EQ(s.faceIds[f], uint32_t(b + f));
            for (int k = 0; k < 3; ++k)
                EXPECT_EQ(s.positions[s.indices[3 * f + size_t(k)]],
                          m.positions[m.indices[3 * (b + f) + size_t(k)]]);
        }
        EXPECT_TRUE(s.orientedOutward() || !m.orientedOutward());
    }
    EXPECT_EQ(total, m.triangleCount());
}

} // namespace
} // namespace rf
