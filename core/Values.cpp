#include "core/Values.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>

namespace rf {

std::string LightSet::describe() const {
    std::ostringstream s;
    s << "lights: ambient (" << ambient.x << ", " << ambient.y << ", " << ambient.z << "), "
      << lights.size() << " light(s)";
    return s.str();
}

std::string Mesh::describe() const {
    std::ostringstream s;
    s << "mesh@" << spaceName(space) << ": " << vertexCount() << " vertices, " << triangleCount()
      << " triangles"
      << (normals.empty() ? ""
          : normalsGiven  ? ", vertex normals (the file's)"
                          : ", vertex normals")
      << (faceNormals.empty() ? "" : ", face normals") << (colors.empty() ? "" : ", colours")
      << (texcoords.empty() ? "" : ", texture coordinates")
      << (depthRange == DepthRange::Reversed ? ", reversed depth" : "");
    return s.str();
}

std::string Lines::describe() const {
    return "lines@" + std::string(spaceName(space)) + ": " + std::to_string(segmentCount()) +
           " segments";
}

std::string Points::describe() const {
    return "points@" + std::string(spaceName(space)) + ": " + std::to_string(positions.size()) +
           " points";
}

std::string Camera::describe() const {
    std::ostringstream s;
    s << "camera: " << (projection == ProjectionKind::Perspective ? "perspective" : "orthographic")
      << ", eye (" << eye.x << ", " << eye.y << ", " << eye.z << "), near " << near;
    if (infiniteFar)
        s << ", infinite far";
    else
        s << ", far " << far;
    if (depth == DepthRange::Reversed)
        s << ", reversed depth";
    s << ", " << width << "x" << height;
    if (supersample > 1)
        s << " (" << supersample << "x" << supersample << " samples per pixel of "
          << width / supersample << "x" << height / supersample
          << (samplePattern == SamplePattern::Rotated ? ", rotated grid" : "") << ")";
    return s.str();
}

Framebuffer::Framebuffer(int w, int h, Vec3f background)
    : width(w), height(h), color(size_t(w) * size_t(h)), depth(size_t(w) * size_t(h)),
      primId(size_t(w) * size_t(h)), overflow(size_t(w) * size_t(h)) {
    clearPixels(0, color.size(), background);
}

void Framebuffer::clearPixels(size_t i0, size_t i1, Vec3f background) {
    // Colours four at a time as one 48-byte copy (the element-wise fill stores 12-byte
    // Vec3fs one float at a time); the other planes are plain fills.
    static_assert(sizeof(Vec3f) == 12);
    if (i1 <= i0)
        return;
    const Vec3f four[4] = {background, background, background, background};
    Vec3f* c = color.data();
    size_t i = i0;
    for (; i + 4 <= i1; i += 4)
        std::memcpy(c + i, four, sizeof four);
    for (; i < i1; ++i)
        c[i] = background;
    if (!depth.empty())
        std::fill(depth.begin() + ptrdiff_t(i0), depth.begin() + ptrdiff_t(i1), 1.0);
    if (!primId.empty())
        std::memset(primId.data() + i0, 0xff, (i1 - i0) * sizeof(int32_t)); // −1
    if (!overflow.empty())
        std::memset(overflow.data() + i0, 0, i1 - i0);
    if (!triangle.empty())
        std::memset(triangle.data() + i0, 0xff, (i1 - i0) * sizeof(int32_t));
}

size_t firstIndexAtLeast(const uint32_t* idx, size_t n, size_t limit) {
    if (limit > std::numeric_limits<uint32_t>::max())
        return n; // every index is below
    const auto l = uint32_t(limit);
    constexpr size_t kBlock = 4096;
    for (size_t b = 0; b < n; b += kBlock) {
        const size_t e = std::min(n, b + kBlock);
        uint32_t bad = 0;
        for (size_t i = b; i < e; ++i)
            bad |= uint32_t(idx[i] >= l);
        if (bad)
            for (size_t i = b; i < e; ++i)
                if (idx[i] >= l)
                    return i;
    }
    return n;
}

std::string Framebuffer::describe() const {
    std::string planes = "colour";
    if (!depth.empty())
        planes += ", depth";
    if (!primId.empty())
        planes += ", primitive id";
    if (!triangle.empty())
        planes += ", G-buffer";
    return "framebuffer: " + std::to_string(width) + "x" + std::to_string(height) + " (" + planes +
           ")";
}

std::string Image::describe() const {
    return "image: " + std::to_string(width) + "x" + std::to_string(height) + " RGBA8";
}

namespace {
template <class V> size_t arrayBytes(const V& v) { return v.size() * sizeof(v[0]); }
} // namespace

size_t LightSet::bytes() const { return sizeof(*this) + arrayBytes(lights); }

size_t Mesh::bytes() const {
    return sizeof(*this) + arrayBytes(positions) + arrayBytes(normals) + arrayBytes(colors) +
           arrayBytes(texcoords) + arrayBytes(shadePositions) + arrayBytes(shadeNormals) +
           arrayBytes(indices) + arrayBytes(faceIds) + arrayBytes(faceNormals) +
           arrayBytes(faceColors) + arrayBytes(faceMaterials) + arrayBytes(materials) +
           (pixelLighting ? sizeof(PixelLighting) + arrayBytes(pixelLighting->lights.lights) : 0);
}

size_t Lines::bytes() const {
    size_t n = sizeof(*this) + arrayBytes(points) + arrayBytes(colors) + arrayBytes(ids);
    for (auto& label : labels)
        n += sizeof(label) + label.capacity();
    return n;
}

size_t Points::bytes() const {
    return sizeof(*this) + arrayBytes(positions) + arrayBytes(colors) + arrayBytes(ids);
}

size_t Camera::bytes() const { return sizeof(*this); }

size_t Framebuffer::bytes() const {
    return sizeof(*this) + arrayBytes(color) + arrayBytes(depth) + arrayBytes(primId) +
           arrayBytes(overflow) + arrayBytes(triangle) + arrayBytes(hitInvW);
}

size_t Image::bytes() const { return sizeof(*this) + arrayBytes(rgba); }

Mesh meshSettingsOf(const Mesh& in) {
    Mesh out;
    out.space = in.space;
    out.materials = in.materials;
    out.shading = in.shading;
    out.pixelLighting = in.pixelLighting;
    out.normalsGiven = in.normalsGiven;
    out.depthRange = in.depthRange;
    return out;
}

} // namespace rf
