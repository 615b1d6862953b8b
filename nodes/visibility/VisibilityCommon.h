// What every visibility stage shares: its ports (so --swap between them always fits), the
// params that mean the same in each, and the cleared framebuffer it draws into.
#pragma once

#include "core/engine/Node.h"
#include "core/raster/Triangle.h"
#include "nodes/Common.h"

namespace rf::nodes {

inline std::vector<PortDecl> visibilityInputs() {
    return {inPort("mesh", "mesh@screen", "triangles in pixels with depth and w"),
            inPort("camera", "camera", "gives the framebuffer size")};
}

inline ParamDecl subpixelBitsParam() {
    return ParamDecl::integer("subpixel_bits", 8, "vertex snapping: 2^-bits pixel")
        .atLeast(0)
        .atMost(16);
}
inline ParamDecl perspectiveCorrectParam() {
    return ParamDecl::boolean("perspective_correct", true,
                              "interpolate attributes perspective-correctly (off shows the "
                              "artefact)");
}
inline ParamDecl cullBackfacesParam() {
    return ParamDecl::boolean("cull_backfaces", false, "drop triangles wound clockwise on screen");
}
inline ParamDecl backgroundParam() {
    return ParamDecl::json("background", Json::array({0.06, 0.06, 0.08}), "[r, g, b]",
                           "colour of pixels no triangle covers",
                           [](const Json& v) { return checkVec3In(v, 0, 1); });
}

/// The subpixel_bits and perspective_correct params as kernel settings.
inline RasterSettings rasterSettings(const NodeContext& ctx) {
    RasterSettings settings;
    settings.subpixelBits = int(ctx.integer("subpixel_bits"));
    settings.perspectiveCorrect = ctx.boolean("perspective_correct");
    return settings;
}

/// A framebuffer of the camera's size, cleared to the background param.
inline std::shared_ptr<Framebuffer> clearedFramebuffer(const NodeContext& ctx) {
    auto camera = ctx.input<Camera>("camera");
    return std::make_shared<Framebuffer>(camera->width, camera->height,
                                         Vec3f(toVec3(ctx.json("background"))));
}

} // namespace rf::nodes
