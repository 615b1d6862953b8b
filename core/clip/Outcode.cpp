#include "core/clip/Outcode.h"

#include "core/clip/ClipPlanes.h"

namespace rf {

unsigned outcode2D(Vec2 p, const ClipWindow2D& window) {
    detail::checkPoint("outcode2D", "p", p);
    detail::checkWindow("outcode2D", window);
    unsigned code = 0;
    if (p.y > window.t)
        code |= kOutTop;
    if (p.y < window.b)
        code |= kOutBottom;
    if (p.x > window.r)
        code |= kOutRight;
    if (p.x < window.l)
        code |= kOutLeft;
    return code;
}

unsigned outcode3D(Vec3 p, const ClipBox3D& box) {
    detail::checkPoint("outcode3D", "p", p);
    detail::checkBox("outcode3D", box);
    return detail::codeOf(detail::BoxPlanes<double>(box), p, 0x3Fu);
}

unsigned outcodeClip(Vec4 pClip, bool reversed) {
    detail::checkPoint("outcodeClip", "pClip", pClip);
    detail::HomogeneousPlanes<double> planes;
    planes.reversed = reversed;
    return detail::codeOf(planes, pClip, 0x3Fu);
}

std::string outcodeString(unsigned code, int bits) {
    std::string s;
    for (int i = bits - 1; i >= 0; --i)
        s += ((code >> i) & 1u) ? '1' : '0';
    return s;
}

bool insideWindow(Vec2 p, const ClipWindow2D& window) { return outcode2D(p, window) == 0; }
bool insideBox(Vec3 p, const ClipBox3D& box) { return outcode3D(p, box) == 0; }
bool insideClipVolume(Vec4 pClip, bool reversed) { return outcodeClip(pClip, reversed) == 0; }

double intersectPlane(Vec3 p0, Vec3 p1, Vec4 plane) {
    detail::checkPoint("intersectPlane", "P0", p0);
    detail::checkPoint("intersectPlane", "P1", p1);
    detail::checkPoint("intersectPlane", "plane", plane);
    // d(P) = A·x + B·y + C·z + D, and t = d0 / (d0 − d1).
    const double d0 = plane.x * p0.x + plane.y * p0.y + plane.z * p0.z + plane.w;
    const double d1 = plane.x * p1.x + plane.y * p1.y + plane.z * p1.z + plane.w;
    if (d0 == d1)
        return std::numeric_limits<double>::quiet_NaN();
    return detail::crossing(d0, d1);
}

double intersectPlaneHomogeneous(Vec4 p0, Vec4 p1, Vec4 plane) {
    detail::checkPoint("intersectPlaneHomogeneous", "P0", p0);
    detail::checkPoint("intersectPlaneHomogeneous", "P1", p1);
    detail::checkPoint("intersectPlaneHomogeneous", "plane", plane);
    const double d0 = glm::dot(plane, p0);
    const double d1 = glm::dot(plane, p1);
    if (d0 == d1)
        return std::numeric_limits<double>::quiet_NaN();
    return detail::crossing(d0, d1);
}

} // namespace rf
