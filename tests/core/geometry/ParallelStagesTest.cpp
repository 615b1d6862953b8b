// The geometry stages give the same bytes on 1, 2 and 4 threads, and the bytes of the serial
// formulas they replace.
#include "core/Parallel.h"
#include "core/geometry/Normals.h"
#include "core/geometry/Procedural.h"
#include "core/geometry/Transform.h"
#include "core/geometry/Viewport.h"
#include "core/raster/Tiles.h"
#include "core/Error.h"
#include "core/shade/Lighting.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace rf {
namespace {

template <class T> bool sameBytes(const SharedArray<T>& a, const SharedArray<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// 40 962 vertices and 81 920 triangles: several chunks of kParallelGrain, the last one partial.
const Mesh& sphere() {
    static const Mesh mesh = [] {
        Mesh m = makeIcosphere(6, 1.5);
        m.space = Space::World;
        // Uneven positions so normals and lighting differ per vertex.
        std::vector<Vec4> p(m.positions.begin(), m.positions.end());
        for (size_t i = 0; i < p.size(); ++i)
            p[i] *= Vec4(1.0 + 0.1 * std::sin(double(i)), 1.0, 0.8, 1.0);
        m.positions = std::move(p);
        return m;
    }();
    return mesh;
}

const int kThreadCounts[] = {1, 2, 4};

class ParallelStages : public ::testing::TestWithParam<Precision> {};

TEST_P(ParallelStages, TransformIsTheSameOnEveryThreadCount) {
    const Mat4 m = modelMatrix(Vec3(0.5, -1, 2), Vec3(20, 33, -70), Vec3(1, 2, 0.5));
    Mesh withFaceNormals = sphere();
    computeFaceNormals(withFaceNormals);
    const Mesh one = transformMesh(withFaceNormals, m, Space::World, GetParam(), 1);
    // The serial formula, element by element.
    const Mat3 nm = normalMatrix(m);
    for (size_t i = 0; i < one.vertexCount(); i += 997)
        EXPECT_EQ(one.positions[i], transformPoint(m, sphere().positions[i], GetParam()));
    EXPECT_FALSE(one.normals.empty());
    for (int threads : kThreadCounts) {
        const Mesh t = transformMesh(withFaceNormals, m, Space::World, GetParam(), threads);
        EXPECT_TRUE(sameBytes(t.positions, one.positions)) << threads << " threads";
        EXPECT_TRUE(sameBytes(t.normals, one.normals)) << threads << " threads";
        EXPECT_TRUE(sameBytes(t.faceNormals, one.faceNormals)) << threads << " threads";
        const SharedArray<Vec3> n =
            transformNormals(withFaceNormals.normals, nm, GetParam(), threads);
        EXPECT_TRUE(sameBytes(n, one.normals)) << threads << " threads";
    }
}

TEST_P(ParallelStages, ViewportIsTheSameOnEveryThreadCount) {
    Mesh clip = sphere();
    clip.space = Space::Clip;
    clip.positions = transformPoints(sphere().positions,
                                     glm::perspective(0.9, 16.0 / 9.0, 0.1, 50.0) *
                                         glm::lookAt(Vec3(0, 1, 6), Vec3(0), Vec3(0, 1, 0)),
                                     Precision::Float64);
    const Mesh one = viewportMesh(clip, 1920, 1080, GetParam(), 1);
    if (GetParam() == Precision::Float64) {
        for (size_t i = 0; i < one.vertexCount(); i += 997) {
            EXPECT_EQ(one.positions[i], screenFromClip(clip.positions[i], 1920, 1080));
        }
    }
    for (int threads : kThreadCounts)
        EXPECT_TRUE(
            sameBytes(viewportMesh(clip, 1920, 1080, GetParam(), threads).positions, one.positions))
            << threads << " threads";
}

TEST_P(ParallelStages, LightingIsTheSameOnEveryThreadCount) {
    LightSet lights;
    lights.ambient = Vec3(0.1);
    lights.lights.push_back(Light{LightType::Point, Vec3(-4, 4, 5), Vec3(0), Vec3(1, 0.6, 0.3)});
    lights.lights.push_back(Light{LightType::Directional, Vec3(0), Vec3(1, -1, -1), Vec3(0.4)});
    Mesh world = sphere();
    world.materials[0].shininess = 40.0;
    for (ShadingMode mode : {ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong}) {
        LightingCounters c1;
        const Mesh one = shadeMesh(world, lights, Vec3(0, 0.4, 4), mode, ReflectionModel::Phong,
                                   true, false, GetParam(), c1, 1);
        for (int threads : kThreadCounts) {
            LightingCounters c;
            const Mesh t = shadeMesh(world, lights, Vec3(0, 0.4, 4), mode, ReflectionModel::Phong,
                                     true, false, GetParam(), c, threads);
            EXPECT_TRUE(sameBytes(t.colors, one.colors)) << threads << " threads";
            EXPECT_TRUE(sameBytes(t.faceColors, one.faceColors)) << threads << " threads";
            EXPECT_TRUE(sameBytes(t.faceNormals, one.faceNormals)) << threads << " threads";
            EXPECT_TRUE(sameBytes(t.shadePositions, one.shadePositions)) << threads;
            EXPECT_EQ(c.evaluations, c1.evaluations);
            EXPECT_EQ(c.diffuseTerms, c1.diffuseTerms);
            EXPECT_EQ(c.specularTerms, c1.specularTerms);
            EXPECT_EQ(c.overflows, c1.overflows);
        }
    }
    // Gouraud lights each vertex as evaluateLighting does, one by one.
    LightingCounters c;
    const Mesh g = shadeMesh(world, lights, Vec3(0, 0.4, 4), ShadingMode::Gouraud,
                             ReflectionModel::Phong, true, false, GetParam(), c, 4);
    for (size_t v = 0; v < g.vertexCount(); v += 1009)
        EXPECT_EQ(g.colors[v],
                  clampColor(evaluateLighting(world.materials[0], lights, Vec3(world.positions[v]),
                                              world.normals[v], Vec3(0, 0.4, 4),
                                              ReflectionModel::Phong, GetParam())));
}

INSTANTIATE_TEST_SUITE_P(Precisions, ParallelStages,
                         ::testing::Values(Precision::Float32, Precision::Float64),
                         [](const auto& p) {
                             return std::string(p.param == Precision::Float32 ? "float32"
                                                                              : "float64");
                         });

/// The scatter loop that computeVertexNormals replaced: each triangle adds its cross product
/// to its three vertices, in triangle order.
std::vector<Vec3> serialVertexNormals(const Mesh& mesh, bool areaWeighted) {
    std::vector<Vec3> sum(mesh.vertexCount(), Vec3(0.0));
    for (size_t f = 0; f < mesh.triangleCount(); ++f) {
        const uint32_t* t = &mesh.indices[3 * f];
        const Vec3 p1(mesh.positions[t[0]]), p2(mesh.positions[t[1]]), p3(mesh.positions[t[2]]);
        Vec3 c = areaWeighted ? glm::cross(p2 - p1, p3 - p1) : faceNormal(p1, p2, p3);
        if (!isFinite(c))
            c = faceNormal(p1, p2, p3);
        for (int k = 0; k < 3; ++k)
            sum[t[k]] += c;
    }
    for (Vec3& s : sum) {
        const double len = glm::length(s);
        s = len > 0.0 && std::isfinite(len) ? s / len : Vec3(0.0);
    }
    return sum;
}

TEST(ParallelNormals, VertexNormalsAreTheSerialSumOnEveryThreadCount) {
    for (bool areaWeighted : {true, false}) {
        const SharedArray<Vec3> expected = serialVertexNormals(sphere(), areaWeighted);
        for (int threads : kThreadCounts) {
            Mesh m = sphere();
            computeVertexNormals(m, areaWeighted, threads);
            EXPECT_TRUE(sameBytes(m.normals, expected)) << threads << " threads";
            computeFaceNormals(m, threads);
            Mesh serial = sphere();
            computeFaceNormals(serial, 1);
            EXPECT_TRUE(sameBytes(m.faceNormals, serial.faceNormals)) << threads << " threads";
        }
    }
}

/// The sums, before normalizing, one triangle after another: the order every vertex must add
/// in. Each corner's contribution as computeVertexNormals defines it (Area: the cross
/// product, the unit normal where it overflows; Plain: the unit normal; Angle: the unit normal
/// times the corner's angle, the edges scaled by their largest component).
std::vector<Vec3> serialSums(const Mesh& mesh, NormalWeighting weighting) {
    auto maxAbs = [](const Vec3& v) {
        return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    };
    std::vector<Vec3> sum(mesh.vertexCount(), Vec3(0.0));
    for (size_t f = 0; f < mesh.triangleCount(); ++f) {
        const uint32_t* t = &mesh.indices[3 * f];
        const Vec3 p[3] = {Vec3(mesh.positions[t[0]]), Vec3(mesh.positions[t[1]]),
                           Vec3(mesh.positions[t[2]])};
        for (int k = 0; k < 3; ++k) {
            const Vec3 n = faceNormal(p[0], p[1], p[2]);
            Vec3 c = n;
            if (weighting == NormalWeighting::Area) {
                c = glm::cross(p[1] - p[0], p[2] - p[0]);
                if (!isFinite(c))
                    c = n;
            } else if (weighting == NormalWeighting::Angle && n != Vec3(0.0)) {
                Vec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
                e1 /= maxAbs(e1);
                e2 /= maxAbs(e2);
                c = n * std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
            }
            sum[t[k]] += c;
        }
    }
    return sum;
}

/// The sphere's triangles in another order: `stride` apart, so nearly every vertex is used by
/// several parts of any cut into triangle ranges.
Mesh interleaved(const Mesh& in, size_t stride) {
    Mesh m = in;
    std::vector<uint32_t> idx;
    const size_t faces = in.triangleCount();
    for (size_t start = 0; start < stride; ++start)
        for (size_t f = start; f < faces; f += stride)
            idx.insert(idx.end(), &in.indices[3 * f], &in.indices[3 * f] + 3);
    m.indices = std::move(idx);
    return m;
}

// Cut into triangle ranges, with seams summed after the ranges (the sphere: a few seam
// vertices), or, where most vertices are seams, by vertex ranges (the interleaved sphere): the
// serial sums, bit for bit, for every number of parts and every weighting.
TEST(ParallelNormals, SumsAreTheSerialOnesForAnyCutIntoParts) {
    const Mesh meshes[] = {sphere(), interleaved(sphere(), 7)};
    for (auto weighting : {NormalWeighting::Area, NormalWeighting::Plain, NormalWeighting::Angle})
        for (int which = 0; which < 2; ++which) {
            const Mesh& mesh = meshes[which];
            const std::vector<Vec3> expected = serialSums(mesh, weighting);
            for (size_t parts : {size_t(1), size_t(2), size_t(3), size_t(5), size_t(16)}) {
                std::vector<Vec3> sum(mesh.vertexCount(), Vec3(0.0));
                const size_t seams =
                    detail::vertexNormalSums(mesh, weighting, parts, 2, sum.data());
                const std::string what = std::string(choiceName(weighting)) + " mesh " +
                                         std::to_string(which) + ", " + std::to_string(parts) +
                                         " parts";
                EXPECT_EQ(std::memcmp(sum.data(), expected.data(), sum.size() * sizeof(Vec3)), 0)
                    << what;
                if (parts == 1)
                    EXPECT_EQ(seams, 0u) << what;
                else if (which == 0) // the seam path, with seams to sum after the parts
                    EXPECT_TRUE(seams > 0 && seams <= mesh.vertexCount() / 8)
                        << what << ": " << seams;
                else // the vertex ranges
                    EXPECT_GT(seams, mesh.vertexCount() / 8) << what;
            }
        }
}

TEST(ParallelNormals, AnIndexOutsideTheVerticesIsRefused) {
    Mesh m = sphere();
    std::vector<uint32_t> idx(m.indices.begin(), m.indices.end());
    idx[3 * 100 + 1] = uint32_t(m.vertexCount());
    m.indices = std::move(idx);
    for (int threads : kThreadCounts)
        EXPECT_THROW(computeVertexNormals(m, NormalWeighting::Area, threads), InputError);
}

TEST(RunBands, EveryBandRunsOnceOnThePool) {
    for (int threads : kThreadCounts) {
        std::vector<std::atomic<int>> runs(257);
        runBands(runs.size(), threads, [&](size_t band) { ++runs[band]; });
        for (size_t b = 0; b < runs.size(); ++b)
            ASSERT_EQ(runs[b].load(), 1) << "band " << b << ", " << threads << " threads";
    }
}

// Bands are handed out in order, so every band below the first failing one has run to its
// end, and that band's exception (not a later one's) reaches the caller.
TEST(RunBands, TheLowestFailingBandsErrorIsRethrown) {
    for (int threads : kThreadCounts) {
        std::vector<std::atomic<int>> done(64);
        try {
            runBands(done.size(), threads, [&](size_t band) {
                if (band == 20 || band == 21 || band == 40)
                    throw std::runtime_error("band " + std::to_string(band));
                ++done[band];
            });
            ADD_FAILURE() << "no exception, " << threads << " threads";
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "band 20") << threads << " threads";
        }
        for (size_t b = 0; b < 20; ++b)
            EXPECT_EQ(done[b].load(), 1) << "band " << b << ", " << threads << " threads";
    }
}

TEST(RunOnWorkers, OneCallPerWorkerAndAllOfTheSharedWorkDone) {
    for (int workers : kThreadCounts) {
        std::atomic<int> calls{0};
        std::atomic<size_t> next{0}, sum{0};
        runOnWorkers(workers, [&] {
            ++calls;
            for (size_t i; (i = next.fetch_add(1)) < 100000;)
                sum += i;
        });
        EXPECT_EQ(calls.load(), parallelWorkers(workers));
        EXPECT_EQ(sum.load(), size_t(100000) * 99999 / 2) << workers << " workers";
    }
}

TEST(ParallelFor, ChunksDoNotDependOnTheThreadCount) {
    for (int threads : kThreadCounts) {
        std::vector<int> chunkOf(100000, -1);
        parallelFor(
            chunkOf.size(), threads,
            [&](size_t begin, size_t end) {
                for (size_t i = begin; i < end; ++i)
                    chunkOf[i] = int(begin / 1000);
            },
            1000);
        for (size_t i = 0; i < chunkOf.size(); ++i)
            ASSERT_EQ(chunkOf[i], int(i / 1000)) << threads << " threads";
    }
}

TEST(ParallelFor, ExceptionsReachTheCaller) {
    EXPECT_THROW(parallelFor(
                     100000, 4,
                     [](size_t begin, size_t) {
                         if (begin >= 50000)
                             throw InputError("chunk failed");
                     },
                     1000),
                 InputError);
}

TEST(ParallelViewport, TheErrorNamesTheFirstBadVertexOnEveryThreadCount) {
    Mesh clip = sphere();
    clip.space = Space::Clip;
    std::vector<Vec4> p(clip.positions.begin(), clip.positions.end());
    for (Vec4& q : p)
        q.w = 2.0;
    p[30001].w = -1.0;
    p[17].w = 0.0;
    p[40000].x = std::nan("");
    clip.positions = std::move(p);
    for (int threads : kThreadCounts) {
        try {
            viewportMesh(clip, 64, 64, Precision::Float32, threads);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("vertex 17 "), std::string::npos) << e.what();
        }
    }
}

} // namespace
} // namespace rf
