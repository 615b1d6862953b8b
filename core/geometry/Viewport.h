// clip → screen: perspective divide, then window-to-viewport (translate · scale · translate).
#pragma once

#include "core/Values.h"

namespace rf {

/// The lecture's window-to-viewport map as a product of three matrices:
/// M = T(umin, vmin) · S((umax − umin)/(xmax − xmin), (vmax − vmin)/(ymax − ymin)) ·
///     T(−xmin, −ymin), i.e. u = umin + (x − xmin)·(umax − umin)/(xmax − xmin), likewise v;
/// z and w pass through. umin > umax (or vmin > vmax) is allowed and flips that axis.
/// Throws InputError for an empty window (xmin == xmax or ymin == ymax) or non-finite bounds.
Mat4 windowToViewport(double xmin, double xmax, double ymin, double ymax, double umin, double umax,
                      double vmin, double vmax);

/// pNdc = pClip.xyz / pClip.w, then NDC [−1, 1]² → pixels [0, W] × [0, H] with y flipped
/// (windowToViewport(−1, 1, −1, 1, 0, W, H, 0)), so NDC y = +1 is row 0 at the top.
/// Returns (x_pixels, y_pixels, depth = (z_ndc + 1)/2 ∈ [0, 1] inside the frustum, w_clip):
/// w_clip is kept for perspective-correct interpolation. With DepthRange::Reversed depth is
/// z_ndc itself (1 at near, 0 at far), never formed as 1 − d.
/// Throws InputError when w ≤ 0 (the vertex is at or behind the eye: the mesh must be clipped
/// first) or a coordinate is not finite.
Vec4 screenFromClip(const Vec4& pClip, int width, int height,
                    DepthRange range = DepthRange::Standard);

/// screenFromClip for every vertex (in `precision`) on `threads` workers (0 = every core, same
/// bytes for any count); the mesh moves to Space::Screen and shares every other array with
/// `clip` (its depthRange too, which picks the depth map of screenFromClip). Errors name the
/// first vertex that cannot be divided.
Mesh viewportMesh(const Mesh& clip, int width, int height, Precision precision, int threads = 1);

/// A screen mesh with reversed depth (z = depth z/w, 1 near) as standard depth 1 − z (0 near),
/// depthRange Standard; every other array shared. A standard mesh is returned as it is.
Mesh standardDepthMesh(const Mesh& screen);

/// A viewport rectangle in pixels: x, y of its top-left corner (row 0 at the top), its size.
struct ViewportRect {
    double x = 0, y = 0, width = 1, height = 1;
};

/// The same into `rect` of a larger framebuffer (glViewport with y counted from the top): NDC
/// [−1, 1]² → [x, x + width] × [y, y + height], u = x + (x_ndc + 1)·width/2,
/// v = y + height − (y_ndc + 1)·height/2. rect {0, 0, W, H} gives exactly the bytes of
/// viewportMesh(clip, W, H, …). Throws InputError for a non-finite rect or a size below 1.
Mesh viewportMesh(const Mesh& clip, const ViewportRect& rect, Precision precision, int threads = 1);

/// The same for segments: every endpoint divided and mapped into `rect`, colours, ids and
/// labels kept; the lines move to Space::Screen. Errors name the first endpoint that cannot
/// be divided (w ≤ 0: clip the lines first, with clip.lines).
Lines viewportLines(const Lines& clip, const ViewportRect& rect, Precision precision);

} // namespace rf
