// → camera: eye/target/up basis u, v, n; perspective (fovy or d) or orthographic; viewport.
#include "nodes/scene/CameraNode.h"

#include "core/geometry/CameraMath.h"
#include "core/geometry/Framing.h"
#include "nodes/Common.h"

#include <cmath>
#include <sstream>

namespace rf::nodes {

namespace {

// A framebuffer holds colour (12 B), depth (8 B), id (4 B) and overflow (1 B) per pixel.
constexpr double kMaxPixels = 64.0 * 1024 * 1024;

std::string checkWindow(const Json& v) {
    if (v.is_null())
        return "";
    if (!v.is_array() || v.size() != 4)
        return "expected null (automatic) or [left, right, bottom, top]";
    for (auto& c : v)
        if (!c.is_number() || !std::isfinite(c.get<double>()))
            return "expected null (automatic) or [left, right, bottom, top] of finite numbers";
    return "";
}

/// `param "NAME": ` for the param a finalizeCamera message is about, so the validator points
/// at it ("" when it is about several).
std::string paramOfCameraError(const std::string& message) {
    for (auto [prefix, param] : {std::pair{"eye and target", "target"},
                                 {"up", "up"},
                                 {"near", "near"},
                                 {"infinite_far", "infinite_far"},
                                 {"fovy", "fovy_deg"},
                                 {"projection-plane", "d"},
                                 {"the window", "window"}})
        if (message.rfind(prefix, 0) == 0)
            return std::string("param \"") + param + "\": ";
    return "";
}

Camera cameraFromParams(const Json& p) {
    Camera camera;
    camera.eye = toVec3(p["eye"]);
    camera.target = toVec3(p["target"]);
    camera.up = toVec3(p["up"]);
    camera.projection = p["projection"] == "orthographic" ? ProjectionKind::Orthographic
                                                          : ProjectionKind::Perspective;
    camera.fovyDeg = p["fovy_deg"].get<double>();
    camera.d = p["d"].get<double>();
    camera.near = p["near"].get<double>();
    camera.far = p["far"].get<double>();
    camera.infiniteFar = p["infinite_far"].get<bool>();
    camera.depth = *choiceFromName<DepthRange>(p["depth_range"].get<std::string>());
    camera.supersample = p["supersample"].get<int>();
    camera.samplePattern = *choiceFromName<SamplePattern>(p["sample_pattern"].get<std::string>());
    camera.width = p["width"].get<int>() * camera.supersample;
    camera.height = p["height"].get<int>() * camera.supersample;
    double aspect = double(camera.width) / double(camera.height);
    if (!p["window"].is_null()) {
        camera.left = p["window"][0].get<double>();
        camera.right = p["window"][1].get<double>();
        camera.bottom = p["window"][2].get<double>();
        camera.top = p["window"][3].get<double>();
    } else if (camera.projection == ProjectionKind::Orthographic) {
        // Automatic: the box the perspective view would show at the target's distance.
        double distance = glm::length(camera.target - camera.eye);
        camera.top = distance * std::tan(glm::radians(camera.fovyDeg) / 2);
        camera.bottom = -camera.top;
        camera.right = camera.top * aspect;
        camera.left = -camera.right;
    } else if (camera.d > 0) {
        camera.top = camera.d * std::tan(glm::radians(camera.fovyDeg) / 2);
        camera.bottom = -camera.top;
        camera.right = camera.top * aspect;
        camera.left = -camera.right;
    }
    finalizeCamera(camera);
    return camera;
}

} // namespace

void registerCamera(Registry& registry) {
    NodeDecl d;
    d.type = "scene.camera";
    d.brief = "→ camera: basis n = (eye − target)/|…|, u = up × n, v = n × u; perspective by "
              "fovy or by projection-plane distance d (x_p = x/(z/d)), or orthographic";
    d.inputs = {optionalIn("fit", "mesh@world",
                           "frame this mesh: its bounding sphere seen whole from azimuth_deg and "
                           "elevation_deg, with margin; sets eye, target, near and far")};
    d.outputs = {outPort("camera", "camera", "the camera with its matrices and viewport")};
    d.params = {
        ParamDecl::vec3("eye", Vec3(0, 0, 5), "centre of projection, world space")
            .readUnlessConnected("fit"),
        ParamDecl::vec3("target", Vec3(0.0), "the point looked at").readUnlessConnected("fit"),
        ParamDecl::vec3("up", Vec3(0, 1, 0), "up direction (not parallel to target − eye)"),
        ParamDecl::choice("projection", "perspective", {"perspective", "orthographic"},
                          "projection type"),
        ParamDecl::number("fovy_deg", 45.0, "vertical field of view")
            .above(0)
            .below(180)
            .readIf("window is null, or the projection is perspective with d = 0",
                    [](const Json& p) -> std::string {
                        const bool byFovy = p["projection"] == "perspective" && p["d"] == 0;
                        if (p["window"].is_null() || byFovy)
                            return "";
                        return "only read when window is null or the projection is "
                               "perspective with d = 0 (the window is given)";
                    }),
        ParamDecl::number("d", 0.0,
                          "projection-plane distance; 0 = use fovy_deg (perspective only)")
            .atLeast(0)
            .readWhen("projection", {"perspective"}),
        ParamDecl::number("near", 0.1, "near plane distance (> 0 for perspective)")
            .readUnlessConnected("fit"),
        ParamDecl::number("far", 100.0, "far plane distance (> near; not used with infinite_far)")
            .readUnlessConnected("fit"),
        ParamDecl::boolean("infinite_far", false,
                           "perspective only: no far plane (the limit far → ∞), nothing is "
                           "clipped for distance; an error with an orthographic projection"),
        ParamDecl::choice("depth_range", "standard", {"standard", "reversed"},
                          "clip z and screen depth: standard −w ≤ z ≤ w, depth 0 at near, 1 at "
                          "far; reversed 0 ≤ z ≤ w, depth z/w: 1 at near, 0 at far, kept in "
                          "relative precision (the z-buffer then clears to 0 and compares "
                          "greater)"),
        ParamDecl::json("window", nullptr, "null | [l, r, b, t]",
                        "window on the projection plane (orthographic box, or the d plane); "
                        "null = from fovy_deg and the aspect ratio",
                        checkWindow)
            .readIf("the projection is orthographic, or perspective with d > 0",
                    [](const Json& p) -> std::string {
                        if (p["projection"] == "perspective" && p["d"] == 0)
                            return "a perspective projection with d = 0 takes its window "
                                   "from fovy_deg on the near plane; set d > 0 to give one";
                        return "";
                    }),
        ParamDecl::integer("width", 640, "viewport width in pixels").atLeast(1),
        ParamDecl::integer("height", 480, "viewport height in pixels").atLeast(1),
        ParamDecl::integer("supersample", 1,
                           "samples per pixel along each axis (supersampling, ordered grid): "
                           "the stages draw width·N × height·N samples, filter.resolve filters "
                           "them back to width × height")
            .atLeast(1)
            .atMost(16),
        ParamDecl::choiceOf("sample_pattern", SamplePattern::Ordered,
                            "where the supersample × supersample samples lie in a pixel: "
                            "ordered, the N × N grid of sample centres; rotated, that grid "
                            "turned by atan(1/N), every sample in a row and a column of its "
                            "own (N a power of two; drawn by visibility.zbuffer)"),
        ParamDecl::number("azimuth_deg", 30.0,
                          "fit: direction of the eye from the target, about +y from +z "
                          "towards +x (0 = on +z, looking down −z)")
            .atLeast(-360)
            .atMost(360)
            .readWhenConnected("fit"),
        ParamDecl::number("elevation_deg", 20.0,
                          "fit: height of the eye above the target's horizontal plane (90 = "
                          "looking straight down)")
            .atLeast(-90)
            .atMost(90)
            .readWhenConnected("fit"),
        ParamDecl::number("margin", 1.1,
                          "fit: the bounding sphere's radius is enlarged by this factor (1 = "
                          "touching the frame)")
            .atLeast(1)
            .atMost(100)
            .readWhenConnected("fit"),
    };
    d.checkParams = [](const Json& p) {
        std::vector<std::string> problems;
        const double n = p["supersample"].get<double>();
        const int ni = p["supersample"].get<int>();
        if (p["sample_pattern"].get<std::string>() == "rotated" && (ni & (ni - 1)) != 0)
            problems.push_back("param \"sample_pattern\": the rotated grid needs supersample a "
                               "power of two (1, 2, 4, 8 or 16), got " +
                               p["supersample"].dump());
        double pixels = p["width"].get<double>() * p["height"].get<double>() * n * n;
        if (pixels > kMaxPixels) {
            problems.push_back("viewport " + p["width"].dump() + "x" + p["height"].dump() +
                               (n > 1 ? " with supersample " + p["supersample"].dump() : "") +
                               " = " + std::to_string((long long)(pixels / (1 << 20))) +
                               " Mpixels needs " +
                               std::to_string((long long)(pixels * 25 / (1 << 20))) +
                               " MiB of framebuffer memory; the limit is " +
                               std::to_string(int(kMaxPixels / (1 << 20))) + " Mpixels (" +
                               std::to_string(int(kMaxPixels * 25 / (1 << 20))) + " MiB)");
            return problems; // the camera checks below would only repeat the size
        }
        try {
            cameraFromParams(p);
        } catch (const InputError& e) {
            std::string message = e.what();
            // finalizeCamera says "camera: ..."; the validator already names the node.
            if (message.rfind("camera: ", 0) == 0)
                message = message.substr(8);
            problems.push_back(paramOfCameraError(message) + message);
        }
        return problems;
    };
    d.execute = [](NodeContext& ctx) {
        Camera camera = cameraFromParams(ctx.params());
        if (ctx.hasInput("fit")) {
            const Sphere sphere = boundingSphere(*ctx.input<Mesh>("fit"));
            frameSphere(camera, sphere,
                        viewDirection(ctx.number("azimuth_deg"), ctx.number("elevation_deg")),
                        ctx.number("margin"));
            std::ostringstream note;
            note.precision(6);
            note << "fit: sphere centre [" << sphere.centre.x << ", " << sphere.centre.y << ", "
                 << sphere.centre.z << "], radius " << sphere.radius << "; eye [" << camera.eye.x
                 << ", " << camera.eye.y << ", " << camera.eye.z << "], near " << camera.near
                 << ", far " << camera.far;
            ctx.note(note.str());
        }
        ctx.setOutput("camera", std::make_shared<Camera>(std::move(camera)));
    };
    // The camera's viewport is the size of every frame drawn through it.
    d.estimateSize = [](const Json& p, const SizeEstimate&, const std::filesystem::path&) {
        const double n = p["supersample"].get<double>();
        return SizeEstimate{0, 0, p["width"].get<double>() * p["height"].get<double>() * n * n};
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
