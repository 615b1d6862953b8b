// Slicing a mesh into consecutive face shares: shares tile the faces, ids stay global,
// vertices are compacted in order, the whole range is the mesh itself. Shares made at the
// source (grid, soup): without their halo they are the slices of the whole mesh, the halo is
// exactly the faces that share a vertex with the share, and the vertex normals of a share's own
// vertices are the whole mesh's, bit for bit.
#include "core/geometry/MeshSlice.h"

#include "core/Error.h"
#include "core/geometry/Normals.h"
#include "core/geometry/Procedural.h"
#include "core/geometry/Transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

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

template <class A> std::vector<typename A::value_type> all(const A& a) {
    return std::vector<typename A::value_type>(a.begin(), a.end());
}

// Every array of `got` equals `want`'s, bit for bit.
void expectSameMesh(const Mesh& got, const Mesh& want, const std::string& what) {
    EXPECT_EQ(all(got.positions), all(want.positions)) << what;
    EXPECT_EQ(all(got.normals), all(want.normals)) << what;
    EXPECT_EQ(all(got.texcoords), all(want.texcoords)) << what;
    EXPECT_EQ(all(got.indices), all(want.indices)) << what;
    EXPECT_EQ(all(got.faceIds), all(want.faceIds)) << what;
    EXPECT_EQ(all(got.faceNormals), all(want.faceNormals)) << what;
    EXPECT_EQ(got.orientedOutward(), want.orientedOutward()) << what;
    EXPECT_FALSE(got.isShare()) << what;
}

// The faces of `whole` outside [b, e) that share a vertex with a face in it, by brute force.
std::vector<uint32_t> bruteHalo(const Mesh& whole, size_t b, size_t e) {
    std::set<uint32_t> used;
    for (size_t i = 3 * b; i < 3 * e; ++i)
        used.insert(whole.indices[i]);
    std::vector<uint32_t> halo;
    for (size_t f = 0; f < whole.triangleCount(); ++f)
        if ((f < b || f >= e) &&
            (used.count(whole.indices[3 * f]) || used.count(whole.indices[3 * f + 1]) ||
             used.count(whole.indices[3 * f + 2])))
            halo.push_back(uint32_t(f));
    return halo;
}

TEST(ShareAtSource, GridSharesAreTheWholeGridsSlicesWithExactlyTheirHalo) {
    for (int n : {1, 2, 5, 8})
        for (bool texcoords : {false, true})
            for (int parts : {2, 3, 4, 7}) {
                const Mesh whole = makeGrid(n, 3.0, texcoords);
                for (int part = 0; part < parts; ++part) {
                    const std::string what = "n " + std::to_string(n) + ", share " +
                                             std::to_string(part) + " of " + std::to_string(parts);
                    const Mesh share = makeGrid(n, 3.0, texcoords, parts, part);
                    const auto [b, e] = faceShare(whole.triangleCount(), parts, part);
                    ASSERT_TRUE(share.isShare()) << what;
                    EXPECT_EQ(share.share.wholeFaces, whole.triangleCount()) << what;
                    EXPECT_EQ(share.share.begin, b) << what;
                    EXPECT_EQ(share.share.end, e) << what;
                    // The halo is exactly the faces around the share, in face order.
                    std::vector<uint32_t> halo = all(share.faceIds);
                    halo.erase(halo.begin() + ptrdiff_t(share.share.haloBefore),
                               halo.begin() + ptrdiff_t(share.share.haloBefore + (e - b)));
                    EXPECT_EQ(halo, bruteHalo(whole, b, e)) << what;
                    // Every face is the whole grid's face of its id.
                    for (size_t f = 0; f < share.triangleCount(); ++f)
                        for (int k = 0; k < 3; ++k)
                            ASSERT_EQ(
                                share.positions[share.indices[3 * f + size_t(k)]],
                                whole.positions[whole.indices[3 * share.faceIds[f] + size_t(k)]])
                                << what;
                    expectSameMesh(dropHalo(share), sliceFaces(whole, b, e), what);
                }
            }
}

TEST(ShareAtSource, VertexNormalsOfAShareAreTheWholeMeshsBitForBit) {
    // A bumpy, rotated grid: every vertex's normal depends on which faces it sums, and in
    // which order. The bump is a function of the vertex alone, the same in share and whole.
    const Mat4 m = modelMatrix(Vec3(0.1, 0.0, 0.0), Vec3(-60.0, 17.0, 5.0), Vec3(1.0, 2.0, 0.5));
    auto bumpy = [&](Mesh grid) {
        for (Vec4& p : grid.positions.mut())
            p.z = 0.3 * std::sin(3.0 * p.x) * std::cos(2.0 * p.y);
        return transformMesh(grid, m, Space::World, Precision::Float64);
    };
    for (auto weighting : {NormalWeighting::Area, NormalWeighting::Plain, NormalWeighting::Angle})
        for (int parts : {2, 3, 5}) {
            Mesh whole = bumpy(makeGrid(9, 2.0));
            computeVertexNormals(whole, weighting);
            computeFaceNormals(whole);
            for (int part = 0; part < parts; ++part) {
                Mesh share = bumpy(makeGrid(9, 2.0, false, parts, part));
                ASSERT_TRUE(share.isShare()); // the transform keeps the mark
                computeVertexNormals(share, weighting, 2);
                computeFaceNormals(share, 2);
                const auto [b, e] = faceShare(whole.triangleCount(), parts, part);
                expectSameMesh(dropHalo(share), sliceFaces(whole, b, e),
                               "share " + std::to_string(part) + " of " + std::to_string(parts));
            }
            // Without the halo the border vertices' normals would differ: the halo is needed.
            Mesh bare = dropHalo(bumpy(makeGrid(9, 2.0, false, parts, 1)));
            computeVertexNormals(bare, weighting);
            const auto [b, e] = faceShare(whole.triangleCount(), parts, 1);
            EXPECT_NE(all(bare.normals), all(sliceFaces(whole, b, e).normals));
        }
}

TEST(ShareAtSource, SoupSharesAreTheWholeSoupsSlices) {
    const Mesh whole = makeTriangleSoup(1001, 7, 2.0);
    for (int parts : {2, 3, 4, 10})
        for (int part = 0; part < parts; ++part) {
            const Mesh share = makeTriangleSoup(1001, 7, 2.0, parts, part);
            ASSERT_TRUE(share.isShare());
            EXPECT_EQ(share.share.haloBefore + share.share.haloAfter, 0u);
            const auto [b, e] = faceShare(1001, parts, part);
            expectSameMesh(dropHalo(share), sliceFaces(whole, b, e),
                           "share " + std::to_string(part) + " of " + std::to_string(parts));
        }
}

TEST(ShareAtSource, OnePartIsTheWholeMeshAndNotAShare) {
    EXPECT_FALSE(makeGrid(4, 1.0, false, 1, 0).isShare());
    EXPECT_FALSE(makeTriangleSoup(10, 1, 1.0, 1, 0).isShare());
    EXPECT_THROW(makeGrid(4, 1.0, false, 2, 2), InputError);
}

TEST(ShareAtSource, DropHaloRefusesAShareWhoseFacesChanged) {
    Mesh share = makeGrid(6, 1.0, false, 3, 1);
    Mesh fewer = share;
    fewer.indices.mut().resize(fewer.indices.size() - 3);
    fewer.faceIds.mut().pop_back();
    EXPECT_THROW(dropHalo(fewer), RunError);
    Mesh renumbered = share;
    renumbered.faceIds.mut()[size_t(share.share.haloBefore)] += 1;
    EXPECT_THROW(dropHalo(renumbered), RunError);
    const Mesh plain = makeGrid(6, 1.0);
    const Mesh same = dropHalo(plain);
    EXPECT_EQ(same.positions.data(), plain.positions.data());
}

TEST(ShareAtSource, ShareLayoutRefusesCandidatesInsideTheShare) {
    auto corners = [](uint64_t f, uint32_t* v) {
        v[0] = uint32_t(f), v[1] = uint32_t(f + 1), v[2] = uint32_t(f + 2);
    };
    auto inside = [](uint64_t b, uint64_t e) {
        return std::vector<std::pair<uint64_t, uint64_t>>{{b, e}};
    };
    EXPECT_THROW(shareLayout(10, 2, 0, corners, inside), InputError);
    auto past = [](uint64_t, uint64_t e) {
        return std::vector<std::pair<uint64_t, uint64_t>>{{e, e + 100}};
    };
    EXPECT_THROW(shareLayout(10, 2, 0, corners, past), InputError);
    // A strip: faces f and f ± 1, f ± 2 share vertices.
    auto near = [](uint64_t b, uint64_t e) {
        return std::vector<std::pair<uint64_t, uint64_t>>{{b - std::min<uint64_t>(b, 3), b},
                                                          {e, std::min<uint64_t>(10, e + 3)}};
    };
    const ShareLayout l = shareLayout(10, 2, 1, corners, near);
    EXPECT_EQ(l.faces, (std::vector<uint32_t>{3, 4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(l.haloBefore, 2u);
    EXPECT_EQ(l.haloAfter, 0u);
    EXPECT_EQ(l.vertices.front(), 3u);
    EXPECT_EQ(l.vertices.back(), 11u);
}

TEST(ShareAtSource, AWholeMeshsShareIsItsSliceWithExactlyItsHalo) {
    // The icosphere's faces around a range are scattered over the subdivision; texture
    // coordinates add seam copies; per-face colours and materials travel with their faces.
    Mesh whole = makeIcosphere(2, 1.5, true);
    whole.faceColors = std::vector<Vec3>(whole.triangleCount(), Vec3(0.25));
    for (size_t f = 0; f < whole.triangleCount(); f += 7)
        whole.faceColors.mut()[f] = Vec3(double(f));
    for (int parts : {2, 3, 5})
        for (int part = 0; part < parts; ++part) {
            const std::string what =
                "share " + std::to_string(part) + " of " + std::to_string(parts);
            const Mesh share = shareOfMesh(whole, parts, part);
            ASSERT_TRUE(share.isShare()) << what;
            EXPECT_TRUE(share.orientedOutward()) << what;
            const auto [b, e] = faceShare(whole.triangleCount(), parts, part);
            std::vector<uint32_t> halo = all(share.faceIds);
            halo.erase(halo.begin() + ptrdiff_t(share.share.haloBefore),
                       halo.begin() + ptrdiff_t(share.share.haloBefore + (e - b)));
            EXPECT_EQ(halo, bruteHalo(whole, b, e)) << what;
            for (size_t f = 0; f < share.triangleCount(); ++f)
                EXPECT_EQ(share.faceColors[f], whole.faceColors[share.faceIds[f]]) << what;
            Mesh withNormals = share, wholeNormals = whole;
            computeVertexNormals(withNormals, NormalWeighting::Angle);
            computeVertexNormals(wholeNormals, NormalWeighting::Angle);
            const Mesh got = dropHalo(withNormals), want = sliceFaces(wholeNormals, b, e);
            expectSameMesh(got, want, what);
            EXPECT_EQ(all(got.faceColors), all(want.faceColors)) << what;
        }
    EXPECT_FALSE(shareOfMesh(whole, 1, 0).isShare());
    Mesh renumbered = whole;
    renumbered.faceIds.mut()[0] = 5; // not a source's ids: kept whole
    EXPECT_FALSE(shareOfMesh(renumbered, 2, 0).isShare());
}

} // namespace
} // namespace rf
