// The payloads that travel on ports. Values are immutable once published and shared as
// shared_ptr<const T>, so probes and caches keep them without copying.
#pragma once

#include "core/Math.h"
#include "core/SharedArray.h"
#include "core/Space.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace rf {

/// Base of every port payload.
struct Value {
    virtual ~Value() = default;
    virtual PortType type() const = 0;
    /// One line for logs, `explain` and probes.
    virtual std::string describe() const = 0;
    /// Memory it holds, about (what the value cache counts against its bound).
    virtual size_t bytes() const = 0;
};
using ValuePtr = std::shared_ptr<const Value>;

/// Phong material of the lecture: I = Ia·ka + Σ Ip·[kd(N·L) + ks(R·V)^q].
/// @brief Defaults: ka 0.1, kd 0.7, ks 0.3 (grey), shininess 32, no name, no texture.
struct Material {
    Vec3 ka{0.1};
    Vec3 kd{0.7};
    Vec3 ks{0.3};
    double shininess = 32.0;
    /// Polygon offset (glPolygonOffset's factor and units) the z-buffer gives this material's
    /// triangles: their fragments' depths move by factor·slope + units·r (see polygonOffset).
    double offsetFactor = 0.0;
    double offsetUnits = 0.0;
    std::string name{}; ///< as an OBJ's material library names it (empty: the source's own)
    /// The diffuse texture (an OBJ material's map_Kd), a path as found beside its library;
    /// empty for none. shade.texture looks it up when it is given no file of its own.
    std::string diffuseMap{};
};

enum class LightType { Point, Directional };

/// A point light at `position`, or a directional light shining along `direction`.
struct Light {
    LightType type = LightType::Point;
    Vec3 position{0.0};
    Vec3 direction{0.0, 0.0, -1.0};
    Vec3 intensity{1.0};
};

enum class ReflectionModel { Phong, Blinn };
enum class ShadingMode { None, Flat, Gouraud, Phong };
template <> struct ChoiceNames<ReflectionModel> {
    static constexpr std::array<std::pair<ReflectionModel, std::string_view>, 2> values{
        {{ReflectionModel::Phong, "phong"}, {ReflectionModel::Blinn, "blinn"}}};
};
/// The modes shade.lighting offers (None is a mesh not lit yet).
template <> struct ChoiceNames<ShadingMode> {
    static constexpr std::array<std::pair<ShadingMode, std::string_view>, 3> values{
        {{ShadingMode::Flat, "flat"},
         {ShadingMode::Gouraud, "gouraud"},
         {ShadingMode::Phong, "phong"}}};
};

struct LightSet : Value {
    Vec3 ambient{0.0};
    std::vector<Light> lights;
    PortType type() const override { return {PayloadKind::Lights, Space::None}; }
    std::string describe() const override;
    size_t bytes() const override;
};

/// What a rasterizer needs to light each pixel itself (Phong shading): the lights, the eye
/// and the options of the shade.lighting node that asked for it. Positions and normals are
/// the mesh's `shadePositions` / `shadeNormals`, in world space.
struct PixelLighting {
    LightSet lights;
    Vec3 eye{0.0};
    ReflectionModel model = ReflectionModel::Phong;
    bool clamp = true;
    bool markOverflow = false;
    Precision precision = Precision::Float32;
};

/// Where clip-space z and screen depth put the near and far planes (the camera's `depth`;
/// transform.projection gives it to the mesh, and the clippers, the viewport and the visibility
/// stages read it there).
enum class DepthRange {
    /// −w ≤ z ≤ w, near at z = −w, far at z = w (OpenGL); screen depth (z/w + 1)/2: 0 at near,
    /// 1 at far.
    Standard,
    /// 0 ≤ z ≤ w, near at z = w, far at z = 0; screen depth z/w: 1 at near, 0 at far, computed
    /// without the cancellation of 1 − d, so depth keeps its relative precision far away.
    Reversed,
};
template <> struct ChoiceNames<DepthRange> {
    static constexpr std::array<std::pair<DepthRange, std::string_view>, 2> values{
        {{DepthRange::Standard, "standard"}, {DepthRange::Reversed, "reversed"}}};
};

/// Where a supersampled pixel's N×N samples lie. Either way sample (i, j) of pixel (x, y) is
/// stored at (x·N + i, y·N + j) of the framebuffer; see sampleOffset (core/raster/SamplePattern.h).
enum class SamplePattern {
    Ordered, ///< at ((i + ½)/N, (j + ½)/N) of the pixel
    Rotated  ///< a grid turned by atan(1/N): ((i·N + j + ½)/N², (j·N + N − 1 − i + ½)/N²)
};
template <> struct ChoiceNames<SamplePattern> {
    static constexpr std::array<std::pair<SamplePattern, std::string_view>, 2> values{
        {{SamplePattern::Ordered, "ordered"}, {SamplePattern::Rotated, "rotated"}}};
};

/// A triangle mesh as structure-of-arrays. Per-vertex arrays are empty or have one entry per
/// position; per-face arrays are empty or have one entry per triangle. Every array is shared:
/// copying a Mesh copies no element, and a stage replaces only the arrays it changes (a write
/// to a shared array copies that array alone, see SharedArray).
struct Mesh : Value {
    Space space = Space::Object;
    SharedArray<Vec4> positions;         ///< w = 1 until clip space
    SharedArray<Vec3> normals;           ///< per vertex, in `space` (until camera space)
    SharedArray<Vec3> colors;            ///< per vertex RGB (lit colour once shaded)
    SharedArray<Vec2> texcoords;         ///< per vertex texture coordinates (u, v) of a file
    SharedArray<Vec3> shadePositions;    ///< per vertex world position, for per-pixel lighting
    SharedArray<Vec3> shadeNormals;      ///< per vertex world normal, for per-pixel lighting
    SharedArray<uint32_t> indices;       ///< three per triangle
    SharedArray<uint32_t> faceIds;       ///< per triangle: id of the source triangle
    SharedArray<Vec3> faceNormals;       ///< per triangle, in `space`
    SharedArray<Vec3> faceColors;        ///< per triangle lit colour (flat shading)
    SharedArray<uint32_t> faceMaterials; ///< per triangle index into `materials` (empty: 0)
    std::vector<Material> materials{Material{}};
    ShadingMode shading = ShadingMode::None;
    std::shared_ptr<const PixelLighting> pixelLighting; ///< set for Phong shading
    /// `normals` are the ones a mesh file gave (OBJ vn, PLY nx ny nz), carried through the
    /// transforms and clippers since: geometry.normals keeps them unless told to recompute.
    /// Whatever computes vertex normals (computeVertexNormals, splitCreases) clears it.
    bool normalsGiven = false;
    /// In clip and screen space: how z holds depth (set by transform.projection).
    DepthRange depthRange = DepthRange::Standard;

    /// A rank's share of a mesh, generated at its source in a sort-last run: the faces with ids
    /// [begin, end) of a whole mesh of `wholeFaces` triangles, and around them its halo, the
    /// faces outside the range that share a vertex with it: `haloBefore` of them first and
    /// `haloAfter` last, everything in the whole mesh's face order. The halo is there only so
    /// that what sums over a vertex's faces (vertex normals) comes out as in the whole mesh;
    /// dropHalo (core/geometry/MeshSlice.h) takes it away before anything is drawn. Unset
    /// (wholeFaces 0): the mesh is what it says.
    struct Share {
        uint64_t wholeFaces = 0;
        uint64_t begin = 0, end = 0;
        uint64_t haloBefore = 0, haloAfter = 0;
    };
    Share share;
    bool isShare() const { return share.wholeFaces > 0; }

    /// Records that the triangles wind counter-clockwise seen from outside (orientOutward would
    /// flip none) for exactly the current positions and indices buffers. The procedural shapes,
    /// orientOutward and the affine transforms set it. Any later write to positions or indices
    /// detaches them from the recorded buffers (which the mark keeps shared), so the mark can
    /// never outlive the geometry it describes.
    void markOrientedOutward() { outwardMark = {positions.shared(), indices.shared()}; }
    /// Whether markOrientedOutward was called for the current positions and indices.
    bool orientedOutward() const {
        return outwardMark.positions && outwardMark.positions == positions.shared() &&
               outwardMark.indices == indices.shared();
    }
    struct OutwardMark {
        std::shared_ptr<const std::vector<Vec4>> positions;
        std::shared_ptr<const std::vector<uint32_t>> indices;
    };
    OutwardMark outwardMark; ///< see markOrientedOutward

    size_t vertexCount() const { return positions.size(); }
    size_t triangleCount() const { return indices.size() / 3; }
    const Material& materialOf(size_t face) const {
        return materials[faceMaterials.empty() ? 0 : faceMaterials[face]];
    }
    PortType type() const override { return {PayloadKind::Mesh, space}; }
    std::string describe() const override;
    size_t bytes() const override;
};

/// A mesh without arrays that has `in`'s space, materials, shading, pixel lighting,
/// normalsGiven and depth range: what a stage that builds new arrays from `in` starts from.
Mesh meshSettingsOf(const Mesh& in);

/// Line segments: two points per segment, with a colour and a label per segment.
struct Lines : Value {
    Space space = Space::Screen;
    std::vector<Vec4> points;        ///< two per segment
    std::vector<Vec3> colors;        ///< per segment
    std::vector<uint32_t> ids;       ///< per segment: id of the source segment
    std::vector<std::string> labels; ///< per segment (may be empty)
    size_t segmentCount() const { return points.size() / 2; }
    PortType type() const override { return {PayloadKind::Lines, space}; }
    std::string describe() const override;
    size_t bytes() const override;
};

struct Points : Value {
    Space space = Space::Screen;
    std::vector<Vec4> positions;
    std::vector<Vec3> colors;
    std::vector<uint32_t> ids;
    PortType type() const override { return {PayloadKind::Points, space}; }
    std::string describe() const override;
    size_t bytes() const override;
};

enum class ProjectionKind { Perspective, Orthographic };

/// A camera with its derived basis and matrices.
/// @brief cameraFromWorld uses the look-at basis u, v, n (n points from the target to the eye,
/// so the camera looks down −n); clipFromCamera is the normalizing projection (transform.projection
/// takes x, y and w from it and computes z exactly, see clipDepth). Defaults: standard depth,
/// a finite far plane.
struct Camera : Value {
    Vec3 eye{0.0, 0.0, 5.0};
    Vec3 target{0.0};
    Vec3 up{0.0, 1.0, 0.0};
    ProjectionKind projection = ProjectionKind::Perspective;
    double fovyDeg = 45.0;
    double d = 0.0; ///< projection-plane distance; 0 when fovy is used
    double near = 0.1;
    double far = 100.0; ///< not used when infiniteFar
    /// Perspective only: no far plane (far → ∞): depth n/(distance) reversed, 1 − n/(distance)
    /// standard.
    bool infiniteFar = false;
    DepthRange depth = DepthRange::Standard;
    double left = -1, right = 1, bottom = -1, top = 1; ///< window on the near/projection plane
    int width = 640;  ///< of the framebuffer: the picture's width × supersample
    int height = 480; ///< of the framebuffer: the picture's height × supersample
    /// Samples per pixel along each axis (supersampling): the framebuffer has supersample²
    /// samples per pixel of the picture, which filter.resolve brings back to
    /// width / supersample × height / supersample.
    int supersample = 1;
    SamplePattern samplePattern = SamplePattern::Ordered; ///< of the supersample² samples
    Vec3 u{1, 0, 0}, v{0, 1, 0}, n{0, 0, 1};
    Mat4 cameraFromWorld{1.0};
    Mat4 clipFromCamera{1.0};
    PortType type() const override { return {PayloadKind::Camera, Space::None}; }
    std::string describe() const override;
    size_t bytes() const override;
};

/// Colour, depth and primitive id per pixel, all width × height, row 0 at the top.
struct Framebuffer : Value {
    int width = 0;
    int height = 0;
    /// Linear RGB in [0,1]. The other planes hold one entry per pixel too, or are empty
    /// where the visibility left them out because nothing after it reads them (a planner
    /// rule of visibility.zbuffer; describe() names the planes there are).
    std::vector<Vec3f> color;
    std::vector<double> depth;     ///< stored depth, decoded to [0,1] (1 = far)
    std::vector<int32_t> primId;   ///< face id of the visible triangle, −1 for none
    std::vector<uint8_t> overflow; ///< 1 where lighting exceeded 1 before clamping
    /// The G-buffer, when the visibility node made one (visibility.zbuffer's `gbuffer`), else
    /// empty: per pixel the index of the winning triangle of the screen mesh the visibility
    /// drew, −1 for none. With that mesh and the raster settings below, pixelWeights
    /// (core/raster/ZBuffer.h) gives every pixel's interpolation weights exactly as the
    /// visibility computed them, so a shade.* node can shade after visibility.
    std::vector<int32_t> triangle;
    /// visibility.raycast's first ordering key per pixel: the hit's interpolated 1/w (0 where
    /// no ray hit); empty for the other stages. A sort-last composite of ray-cast pieces orders
    /// by it before depth, as the ray caster does (core/raster/Composite.h).
    std::vector<double> hitInvW;
    int gbufferSubpixelBits = 8;    ///< the visibility's subpixel_bits
    bool gbufferPerspective = true; ///< the visibility's perspective_correct
    Framebuffer() = default;
    Framebuffer(int w, int h, Vec3f background = Vec3f(0.0f));
    /// Pixels [i0, i1) (row-major indices) as a new framebuffer has them: `background`, depth
    /// 1 (far), id −1, no overflow, and no triangle where there is a G-buffer. The arrays
    /// must hold i1 entries, or none (a plane left out, which stays empty).
    void clearPixels(size_t i0, size_t i1, Vec3f background);
    size_t index(int x, int y) const { return size_t(y) * size_t(width) + size_t(x); }
    PortType type() const override { return {PayloadKind::Framebuffer, Space::None}; }
    std::string describe() const override;
    size_t bytes() const override;
};

/// The position of the first of idx[0, n) that is at least `limit`, or n when there is none:
/// the check that a mesh's indices name its vertices. Blocks of indices are tested without a
/// branch per index (a vector compare), and only a block with a bad index is searched.
size_t firstIndexAtLeast(const uint32_t* idx, size_t n, size_t limit);

/// An 8-bit RGBA image, row 0 at the top.
struct Image : Value {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;
    PortType type() const override { return {PayloadKind::Image, Space::None}; }
    std::string describe() const override;
    size_t bytes() const override;
};

} // namespace rf
