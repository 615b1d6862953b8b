// world → camera → clip: the look-at basis u, v, n and the normalizing projection matrices.
#include "core/geometry/CameraMath.h"

#include "core/Error.h"
#include "core/Parallel.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace rf {

namespace {

std::string str(const Vec3& v) {
    std::ostringstream s;
    // + 0.0 turns −0 into 0 for printing.
    s << "(" << v.x + 0.0 << ", " << v.y + 0.0 << ", " << v.z + 0.0 << ")";
    return s.str();
}

std::string str(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

[[noreturn]] void fail(const std::string& message) { throw InputError("camera: " + message); }

/// The smallest sine of the angle between up and the view direction that gives a basis.
constexpr double kMinUpSine = 1e-10;

struct Basis {
    Vec3 u, v, n;
};

Basis lookAtBasis(const Vec3& eye, const Vec3& target, const Vec3& up) {
    if (!isFinite(eye) || !isFinite(target) || !isFinite(up))
        fail("eye, target and up must be finite, got eye " + str(eye) + ", target " + str(target) +
             ", up " + str(up));
    // A direction whose squared length would overflow or underflow is divided by its largest
    // component first (length then in [1, √3]), so the test below depends on directions only.
    const auto unit = [](const Vec3& a) {
        const double len = glm::length(a);
        if (len > 1e-150 && len < 1e150)
            return a / len;
        const Vec3 s = a / std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)});
        return s / glm::length(s);
    };
    const Vec3 back = eye - target;
    if (!isFinite(back))
        fail("eye " + str(eye) + " and target " + str(target) + " are too far apart to subtract");
    if (back == Vec3(0.0))
        fail("eye and target are the same point " + str(eye) + "; there is no view direction");
    if (up == Vec3(0.0))
        fail("up must not be the zero vector");
    const Vec3 n = unit(back);
    const Vec3 side = glm::cross(unit(up), n);
    const double sideLen = glm::length(side);
    // |up × n| = sin θ of the angle between the unit vectors. Each component of the cross
    // product carries an absolute rounding error of a few ulps of 1, so the direction of
    // u = (up × n)/|up × n| is uncertain by about 1e-16 / sin θ radians: up to sin θ = 1e-10
    // (1e-6 rad of doubt) the basis is sound; only an up vector closer to the view direction
    // than that is refused. The test is relative: up and the view direction are normalized
    // first, so it holds for any magnitude of either (1e-300 or 1e300 alike).
    if (!(sideLen >= kMinUpSine))
        fail("up " + str(up) + " is parallel to the view direction (target − eye = " + str(-back) +
             ") within a sine of 1e-10; choose an up vector that is not along the view "
             "direction");
    Basis b;
    b.n = n;
    b.u = side / sideLen;
    // Near the limit the same rounding also tilts u out of the plane ⟂ n, by up to
    // 1e-16 / sin θ; one Gram–Schmidt step puts it back, so the basis stays orthonormal to
    // rounding (only its roll about n keeps that uncertainty). Not needed, and not done, for
    // an up vector well away from the view direction.
    if (sideLen < 1e-3)
        b.u = glm::normalize(b.u - glm::dot(b.u, n) * n);
    b.v = glm::cross(b.n, b.u);
    return b;
}

Mat4 cameraFromBasis(const Basis& b, const Vec3& eye) {
    // Rows u, v, n (GLM is column-major: m[column][row]); translation −(u·eye, v·eye, n·eye).
    Mat4 m(1.0);
    for (int c = 0; c < 3; ++c) {
        m[c][0] = b.u[c];
        m[c][1] = b.v[c];
        m[c][2] = b.n[c];
    }
    m[3] = Vec4(-glm::dot(b.u, eye), -glm::dot(b.v, eye), -glm::dot(b.n, eye), 1.0);
    return m;
}

template <class T> T clipDepthIn(const DepthMap& map, T n, T f, T zCamera, T wCamera) {
    const T e = -zCamera; // distance in front of the eye (times w)
    const bool standard = map.range == DepthRange::Standard;
    if (map.projection == ProjectionKind::Perspective) {
        if (map.infiniteFar)
            return standard ? e - T(2) * n * wCamera : n * wCamera;
        if (standard) {
            const T r = (e - n * wCamera) / (f - n); // 0 at near, 1 at far, exactly
            return T(2) * f * r - e;
        }
        return n * ((f * wCamera - e) / (f - n)); // n·1 at near, n·0 at far
    }
    if (standard)
        return T(2) * ((e - n * wCamera) / (f - n)) - wCamera;
    return (f * wCamera - e) / (f - n);
}

/// The z row of clipFromCamera for clipDepth's map, as coefficients of z and w.
void setDepthRow(Mat4& m, const DepthMap& map) {
    const double n = map.near, f = map.far;
    double a, b;
    if (map.projection == ProjectionKind::Perspective) {
        if (map.infiniteFar) {
            a = map.range == DepthRange::Standard ? -1.0 : 0.0; // z_clip = −z − 2n or n
            b = map.range == DepthRange::Standard ? -2.0 * n : n;
        } else { // reversed: z_clip = n(f + z)/(f − n)
            a = n / (f - n);
            b = n * f / (f - n);
        }
    } else { // reversed: z_clip = (f + z)/(f − n)
        a = 1.0 / (f - n);
        b = f / (f - n);
    }
    m[0][2] = 0.0;
    m[1][2] = 0.0;
    m[2][2] = a;
    m[3][2] = b;
}

} // namespace

DepthMap depthMapOf(const Camera& camera) {
    DepthMap map;
    map.projection = camera.projection;
    map.range = camera.depth;
    map.near = camera.near;
    map.far = camera.far;
    map.infiniteFar = camera.infiniteFar;
    return map;
}

double clipDepth(const DepthMap& map, double zCamera, double wCamera) {
    return clipDepthIn(map, map.near, map.far, zCamera, wCamera);
}

float clipDepth(const DepthMap& map, float zCamera, float wCamera) {
    const float n = float(map.near), f = float(map.far);
    if (!map.infiniteFar && !(f > n && std::isfinite(2.0f * f)))
        return float(clipDepthIn(map, map.near, map.far, double(zCamera), double(wCamera)));
    return clipDepthIn(map, n, f, zCamera, wCamera);
}

SharedArray<Vec4> projectToClip(std::span<const Vec4> pCamera, const Camera& camera,
                                Precision precision, int threads) {
    const DepthMap map = depthMapOf(camera);
    SharedArray<Vec4> out = SharedArray<Vec4>::recycled(pCamera.size()); // every element written
    const Vec4* src = pCamera.data();
    Vec4* dst = pCamera.empty() ? nullptr : out.mutableData();
    if (precision == Precision::Float64) {
        const Mat4& m = camera.clipFromCamera;
        parallelFor(pCamera.size(), threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                Vec4 p = m * src[i];
                p.z = clipDepth(map, src[i].z, src[i].w);
                dst[i] = p;
            }
        });
    } else {
        // transformPoints' float32 path (the matrix rounded to float once), z by clipDepth.
        const Mat4f m(camera.clipFromCamera);
        // clipDepth's float32 case, decided once for the frame and inlined.
        const float n = float(map.near), f = float(map.far);
        const bool inFloat = map.infiniteFar || (f > n && std::isfinite(2.0f * f));
        parallelFor(pCamera.size(), threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                const Vec4f q(src[i]);
                Vec4f p = m * q;
                p.z = inFloat
                          ? clipDepthIn(map, n, f, q.z, q.w)
                          : float(clipDepthIn(map, map.near, map.far, double(q.z), double(q.w)));
                dst[i] = Vec4(p);
            }
        });
    }
    return out;
}

Mat4 lookAtMatrix(const Vec3& eye, const Vec3& target, const Vec3& up) {
    return cameraFromBasis(lookAtBasis(eye, target, up), eye);
}

Mat4 frustumMatrix(double l, double r, double b, double t, double n, double f) {
    Mat4 m(0.0);
    m[0][0] = 2.0 * n / (r - l);
    m[1][1] = 2.0 * n / (t - b);
    m[2][0] = (r + l) / (r - l);
    m[2][1] = (t + b) / (t - b);
    m[2][2] = -(f + n) / (f - n);
    m[2][3] = -1.0;
    m[3][2] = -2.0 * f * n / (f - n);
    return m;
}

Mat4 orthographicMatrix(double l, double r, double b, double t, double n, double f) {
    Mat4 m(1.0);
    m[0][0] = 2.0 / (r - l);
    m[1][1] = 2.0 / (t - b);
    m[2][2] = -2.0 / (f - n);
    m[3][0] = -(r + l) / (r - l);
    m[3][1] = -(t + b) / (t - b);
    m[3][2] = -(f + n) / (f - n);
    return m;
}

void finalizeCamera(Camera& camera) {
    if (camera.width < 1 || camera.height < 1)
        fail("viewport size must be at least 1 × 1, got " + std::to_string(camera.width) + " × " +
             std::to_string(camera.height));
    const Basis basis = lookAtBasis(camera.eye, camera.target, camera.up);
    for (double x : {camera.near, camera.far, camera.fovyDeg, camera.d, camera.left, camera.right,
                     camera.bottom, camera.top})
        if (!std::isfinite(x))
            fail("near, far, fovy, d and the window must be finite");
    if (camera.infiniteFar && camera.projection != ProjectionKind::Perspective)
        fail("infinite_far needs a perspective projection (an orthographic box has a far face)");
    if (!camera.infiniteFar && !(camera.near < camera.far))
        fail("near (" + str(camera.near) + ") must be smaller than far (" + str(camera.far) + ")");
    const double aspect = double(camera.width) / double(camera.height);
    if (camera.projection == ProjectionKind::Perspective) {
        if (!(camera.near > 0.0))
            fail("near must be > 0 for a perspective projection, got " + str(camera.near));
        if (camera.d < 0.0)
            fail("projection-plane distance d must be > 0 (or 0 to use fovy), got " +
                 str(camera.d));
        if (camera.d == 0.0) {
            if (!(camera.fovyDeg > 0.0 && camera.fovyDeg < 180.0))
                fail("fovy must be in (0, 180) degrees, got " + str(camera.fovyDeg));
            const double halfAngle = 0.5 * camera.fovyDeg * (std::numbers::pi / 180.0);
            camera.top = camera.near * std::tan(halfAngle);
            camera.bottom = -camera.top;
            camera.right = camera.top * aspect;
            camera.left = -camera.right;
        }
    }
    if (!(camera.left != camera.right) || !(camera.bottom != camera.top))
        fail("the window [left, right] × [bottom, top] = [" + str(camera.left) + ", " +
             str(camera.right) + "] × [" + str(camera.bottom) + ", " + str(camera.top) +
             "] is empty");

    camera.u = basis.u;
    camera.v = basis.v;
    camera.n = basis.n;
    camera.cameraFromWorld = cameraFromBasis(basis, camera.eye);
    if (camera.projection == ProjectionKind::Orthographic) {
        camera.clipFromCamera = orthographicMatrix(camera.left, camera.right, camera.bottom,
                                                   camera.top, camera.near, camera.far);
    } else if (camera.d == 0.0) {
        camera.clipFromCamera = frustumMatrix(camera.left, camera.right, camera.bottom, camera.top,
                                              camera.near, camera.far);
    } else {
        // The window on the plane at d, scaled by near/d onto the near plane (similar
        // triangles), gives the same rays; the frustum matrix then maps it to [−1, 1]².
        const double s = camera.near / camera.d;
        camera.clipFromCamera = frustumMatrix(s * camera.left, s * camera.right, s * camera.bottom,
                                              s * camera.top, camera.near, camera.far);
    }
    if (camera.depth == DepthRange::Reversed || camera.infiniteFar)
        setDepthRow(camera.clipFromCamera, depthMapOf(camera));
}

Vec3 projectToPlane(const Vec3& pCamera, double d) {
    if (!(d > 0.0) || !std::isfinite(d))
        throw InputError("projection: plane distance d must be a finite number > 0, got " + str(d));
    if (!isFinite(pCamera))
        throw InputError("projection: point " + str(pCamera) + " is not finite");
    if (pCamera.z == 0.0)
        throw InputError("projection: point " + str(pCamera) +
                         " lies in the plane of the eye (z = 0) and has no perspective projection");
    const double depth = -pCamera.z / d; // the lecture's z/d, with z measured along −z
    return Vec3(pCamera.x / depth, pCamera.y / depth, -d);
}

} // namespace rf
