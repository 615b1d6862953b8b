// Mesa's fixed-function GL in OSMesa as RasterFlow's peer: a graph's world-space scene (what
// shade.lighting reads, with its camera, lights and material) drawn by GL, and the graph
// helpers both sides need. Used by the speed comparison (MesaPeer.cpp, `make bench-mesa`) and
// by the agreement test (tests/mesa), which also reads back the primitive id GL shows and the
// pixels GL sets for a line.
#pragma once

#include "core/engine/Engine.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cstdint>
#include <string>
#include <vector>

namespace rf::glpeer {

const NodeDecl& declOf(const Registry& registry, const GraphNode& node);
/// The one node of a type family ("visibility." matches every visibility node).
const GraphNode& nodeOfType(const Graph& graph, const std::string& typePrefix);
/// The output linked to `node.port`.
std::string linkedOutput(const Graph& graph, const std::string& node, const std::string& port);
/// The graph without its sinks (they write files); what they read becomes a probe.
Graph withoutSinks(const Registry& registry, const Graph& graph, std::vector<std::string>& probes);
RunResult execute(const Registry& registry, const Graph& graph,
                  const std::vector<std::string>& probes, const ExecOptions& options);

/// What GL draws: the world-space triangles after geometry.normals (the input of shade.lighting)
/// and the camera, lights, material and visibility settings of the graph.
struct PeerScene {
    std::vector<float> positions; ///< xyz per vertex, world space
    std::vector<float> normals;   ///< per vertex, world space
    std::vector<float> texcoords; ///< u v per vertex, when the mesh has texture coordinates
    std::vector<uint32_t> indices;
    std::vector<uint32_t> faceIds; ///< per triangle: the id RasterFlow's framebuffer shows
    Camera camera;
    LightSet lights;
    Material material;
    bool cull = false;
    bool lequal = false;
    Vec3 background{0.0};
    std::string depthFormat;
    std::string shading; ///< shade.lighting's "shading"
    std::string model;   ///< and its "model"
};

PeerScene peerScene(const Registry& registry, const Graph& full);

/// Throws RunError naming `where` when GL reports an error.
void glCheck(const char* where);

/// An OSMesa context with an RGBA colour buffer and a 24-bit depth buffer, current.
class OsMesa {
public:
    OsMesa(int width, int height);
    ~OsMesa();
    OsMesa(const OsMesa&) = delete;
    OsMesa& operator=(const OsMesa&) = delete;

    /// The colour buffer, row 0 at the bottom (OSMesa's default, GL's window convention).
    const std::vector<uint8_t>& pixels() const { return pixels_; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    OSMesaContext ctx_ = nullptr;
    std::vector<uint8_t> pixels_;
    int width_, height_;
};

/// Uploads the scene and sets the fixed-function state the graph describes:
/// modelview = cameraFromWorld (the vertices are already in world space), projection =
/// clipFromCamera (both GL conventions: the camera looks down −z, NDC z in [−1, 1]).
/// Returns the index count for glFrame.
GLsizei setUpGl(const PeerScene& scene);

/// One frame: clear, draw every triangle, wait until the pixels are in memory; its time in ms.
double glFrame(GLsizei indexCount);

/// The colour buffer as RGBA8 with row 0 at the top, as RasterFlow's images are.
std::vector<uint8_t> topDown(const OsMesa& gl);

/// The face id GL shows at each pixel (row 0 at the top; −1 for none): the scene drawn again
/// with the same transforms, culling and depth test, lighting off, each triangle in one flat
/// colour that encodes its id + 1 in 24 bits (no dithering, so the bytes come back exact).
/// Leaves lighting off and the scene's buffers unbound.
std::vector<int32_t> drawFaceIds(const PeerScene& scene, const OsMesa& gl);

/// A segment in RasterFlow's screen coordinates (pixels, y down, row 0 at the top).
struct ScreenSegment {
    double x0, y0, x1, y1;
};

/// A pixel, row 0 at the top.
struct PixelXY {
    int x, y;
    auto operator<=>(const PixelXY&) const = default;
};

/// The pixels GL sets for each segment, drawn alone (one pass each) as GL_LINES, width 1, no
/// smoothing, no depth test, no blending, with glOrtho(0, w, h, 0) so that GL's window
/// coordinates are the screen coordinates with y flipped (window y = h − y). The vertices go to
/// GL as float32; the caller gives values float32 holds exactly. Sorted by (x, y) per segment.
std::vector<std::vector<PixelXY>> glLinePixels(const std::vector<ScreenSegment>& segments,
                                               const OsMesa& gl);

} // namespace rf::glpeer
