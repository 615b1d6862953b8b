// clip → screen: perspective divide, then window-to-viewport (translate · scale · translate).
#include "core/geometry/Viewport.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/geometry/Transform.h"

#include <atomic>
#include <cmath>
#include <sstream>
#include <string>

namespace rf {

namespace {

std::string str(const Vec4& p) {
    std::ostringstream s;
    s << "(" << p.x << ", " << p.y << ", " << p.z << ", " << p.w << ")";
    return s.str();
}

void requireSize(int width, int height) {
    if (width < 1 || height < 1)
        throw InputError("viewport: size must be at least 1 × 1, got " + std::to_string(width) +
                         " × " + std::to_string(height));
}

/// Why a clip-space vertex cannot be divided; empty when it can.
std::string divideProblem(const Vec4& pClip) {
    if (!isFinite(pClip))
        return "has a non-finite coordinate " + str(pClip);
    if (!(pClip.w > 0.0))
        return "has w = " + std::to_string(pClip.w) + " ≤ 0 " + str(pClip) +
               " (at or behind the eye); clip the mesh before the viewport transform "
               "(add a clip.* node)";
    return {};
}

/// Window-to-viewport of NDC to pixels, the divide done first: the three steps in closed form.
template <typename T>
glm::tvec4<T, glm::defaultp> toScreen(const glm::tvec4<T, glm::defaultp>& pClip, T width, T height,
                                      bool reversed) {
    const T invW = T(1) / pClip.w;
    const T xNdc = pClip.x * invW, yNdc = pClip.y * invW, zNdc = pClip.z * invW;
    // u = 0 + (x + 1)·W/2, v = H + (y + 1)·(0 − H)/2, depth = (z + 1)/2 (reversed: z, which
    // keeps the relative precision of z_clip/w_clip where depth goes to 0).
    return {(xNdc + T(1)) * (width * T(0.5)), height - (yNdc + T(1)) * (height * T(0.5)),
            reversed ? zNdc : (zNdc + T(1)) * T(0.5), pClip.w};
}

/// The same into a viewport at (x0, y0): u = x0 + …, v = (y0 + H) − … (x0 = y0 = 0 adds
/// exact zeros, so the bytes are those of toScreen).
template <typename T>
glm::tvec4<T, glm::defaultp> toViewport(const glm::tvec4<T, glm::defaultp>& pClip, T x0, T y0,
                                        T width, T height, bool reversed) {
    const T invW = T(1) / pClip.w;
    const T xNdc = pClip.x * invW, yNdc = pClip.y * invW, zNdc = pClip.z * invW;
    return {x0 + (xNdc + T(1)) * (width * T(0.5)),
            (y0 + height) - (yNdc + T(1)) * (height * T(0.5)),
            reversed ? zNdc : (zNdc + T(1)) * T(0.5), pClip.w};
}

} // namespace

Mat4 windowToViewport(double xmin, double xmax, double ymin, double ymax, double umin, double umax,
                      double vmin, double vmax) {
    for (double x : {xmin, xmax, ymin, ymax, umin, umax, vmin, vmax})
        if (!std::isfinite(x))
            throw InputError("window-to-viewport: bounds must be finite");
    if (xmin == xmax || ymin == ymax)
        throw InputError("window-to-viewport: the window [" + std::to_string(xmin) + ", " +
                         std::to_string(xmax) + "] × [" + std::to_string(ymin) + ", " +
                         std::to_string(ymax) + "] is empty");
    // Translate the window to the origin, scale it to the viewport's size, move it to
    // (umin, vmin).
    const Mat4 toOrigin = translationMatrix(Vec3(-xmin, -ymin, 0.0));
    const Mat4 scale =
        scaleMatrix(Vec3((umax - umin) / (xmax - xmin), (vmax - vmin) / (ymax - ymin), 1.0));
    const Mat4 toViewport = translationMatrix(Vec3(umin, vmin, 0.0));
    return toViewport * scale * toOrigin;
}

Vec4 screenFromClip(const Vec4& pClip, int width, int height, DepthRange range) {
    requireSize(width, height);
    if (std::string problem = divideProblem(pClip); !problem.empty())
        throw InputError("viewport: vertex " + problem);
    return toScreen<double>(pClip, double(width), double(height), range == DepthRange::Reversed);
}

Mesh viewportMesh(const Mesh& clip, int width, int height, Precision precision, int threads) {
    requireSize(width, height);
    return viewportMesh(clip, ViewportRect{0.0, 0.0, double(width), double(height)}, precision,
                        threads);
}

Mesh viewportMesh(const Mesh& clip, const ViewportRect& rect, Precision precision, int threads) {
    for (double v : {rect.x, rect.y, rect.width, rect.height})
        if (!std::isfinite(v))
            throw InputError("viewport: the rectangle must be finite");
    if (!(rect.width >= 1.0 && rect.height >= 1.0))
        throw InputError("viewport: size must be at least 1 × 1, got " +
                         std::to_string(rect.width) + " × " + std::to_string(rect.height));
    const double x0 = rect.x, y0 = rect.y, width = rect.width, height = rect.height;
    const bool reversed = clip.depthRange == DepthRange::Reversed;
    Mesh screen = clip; // shares every array but the positions
    screen.space = Space::Screen;
    const size_t n = clip.positions.size();
    // Every element is written (or the call throws, naming the first bad vertex).
    SharedArray<Vec4> out = SharedArray<Vec4>::recycled(n);
    const Vec4* src = clip.positions.data();
    Vec4* dst = n == 0 ? nullptr : out.mutableData();
    // The first vertex that cannot be divided, so the error names the same vertex whatever
    // the thread count.
    std::atomic<size_t> firstBad{n};
    auto noteBad = [&](size_t i) {
        size_t seen = firstBad.load();
        while (i < seen && !firstBad.compare_exchange_weak(seen, i)) {
        }
    };
    parallelFor(n, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const Vec4& p = src[i];
            if (!isFinite(p) || !(p.w > 0.0)) {
                noteBad(i);
                return;
            }
            if (precision == Precision::Float64) {
                dst[i] = toViewport<double>(p, x0, y0, width, height, reversed);
            } else {
                const glm::vec4 r = toViewport<float>(glm::vec4(p), float(x0), float(y0),
                                                      float(width), float(height), reversed);
                if (!(r.w > 0.0f)) { // w rounded to 0 in float
                    noteBad(i);
                    return;
                }
                dst[i] = Vec4(r);
            }
        }
    });
    if (const size_t i = firstBad.load(); i < n) {
        const Vec4& p = src[i];
        if (std::string problem = divideProblem(p); !problem.empty())
            throw InputError("viewport: vertex " + std::to_string(i) + " " + problem);
        throw InputError("viewport: vertex " + std::to_string(i) +
                         " has w = " + std::to_string(p.w) +
                         ", which is 0 in float32; clip the mesh first or use float64");
    }
    screen.positions = std::move(out);
    return screen;
}

Mesh standardDepthMesh(const Mesh& screen) {
    if (screen.depthRange != DepthRange::Reversed)
        return screen;
    Mesh out = screen;
    const size_t n = screen.positions.size();
    std::vector<Vec4> positions(n);
    const Vec4* src = screen.positions.data();
    for (size_t i = 0; i < n; ++i)
        positions[i] = Vec4(src[i].x, src[i].y, 1.0 - src[i].z, src[i].w);
    out.positions = std::move(positions);
    out.depthRange = DepthRange::Standard;
    out.outwardMark = {};
    return out;
}

Lines viewportLines(const Lines& clip, const ViewportRect& rect, Precision precision) {
    // The mesh path does the checks and the arithmetic; segments are few, one thread is plenty.
    Mesh points;
    points.space = Space::Clip;
    points.positions = clip.points;
    Mesh screen;
    try {
        screen = viewportMesh(points, rect, precision, 1);
    } catch (const InputError& e) {
        std::string message = e.what();
        const std::string vertex = "viewport: vertex ";
        if (message.compare(0, vertex.size(), vertex) == 0)
            message = "viewport: line endpoint " + message.substr(vertex.size());
        throw InputError(message);
    }
    Lines out = clip;
    out.space = Space::Screen;
    out.points.assign(screen.positions.begin(), screen.positions.end());
    return out;
}

} // namespace rf
