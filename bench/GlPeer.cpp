#include "GlPeer.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace rf::glpeer {

namespace {
using Clock = std::chrono::steady_clock;
} // namespace

const NodeDecl& declOf(const Registry& registry, const GraphNode& node) {
    return *registry.find(node.type);
}

const GraphNode& nodeOfType(const Graph& graph, const std::string& typePrefix) {
    const GraphNode* found = nullptr;
    for (auto& node : graph.nodes)
        if (node.type.rfind(typePrefix, 0) == 0) {
            if (found)
                throw InputError(graph.file + ": the benchmark wants one " + typePrefix +
                                 " node, found \"" + found->id + "\" and \"" + node.id + "\"");
            found = &node;
        }
    if (!found)
        throw InputError(graph.file + ": the benchmark needs a " + typePrefix + " node");
    return *found;
}

std::string linkedOutput(const Graph& graph, const std::string& node, const std::string& port) {
    for (auto& link : graph.links)
        if (link.to.node == node && link.to.port == port)
            return link.from.str();
    throw InputError(graph.file + ": nothing is linked to " + node + "." + port);
}

Graph withoutSinks(const Registry& registry, const Graph& graph, std::vector<std::string>& probes) {
    Graph out = graph;
    std::set<std::string> sinks;
    out.nodes.clear();
    for (auto& node : graph.nodes) {
        if (declOf(registry, node).sink)
            sinks.insert(node.id);
        else
            out.nodes.push_back(node);
    }
    out.links.clear();
    for (auto& link : graph.links) {
        if (sinks.count(link.to.node))
            probes.push_back(link.from.str());
        else
            out.links.push_back(link);
    }
    return out;
}

RunResult execute(const Registry& registry, const Graph& graph,
                  const std::vector<std::string>& probes, const ExecOptions& options) {
    std::vector<Diagnostic> diagnostics;
    Plan plan = planGraph(graph, registry, probes, false, diagnostics);
    throwIfAny(diagnostics);
    return executeGraph(graph, registry, plan, options);
}

PeerScene peerScene(const Registry& registry, const Graph& full) {
    std::vector<std::string> unused;
    const Graph graph = withoutSinks(registry, full, unused);
    const GraphNode& lighting = nodeOfType(graph, "shade.lighting");
    const GraphNode& visibility = nodeOfType(graph, "visibility.");
    const std::string meshOut = linkedOutput(graph, lighting.id, "mesh");
    const std::string lightsOut = linkedOutput(graph, lighting.id, "lights");
    const std::string cameraOut = linkedOutput(graph, lighting.id, "camera");
    ExecOptions options;
    options.outputDir = fs::temp_directory_path();
    RunResult run = execute(registry, graph, {meshOut, lightsOut, cameraOut}, options);

    auto mesh = std::dynamic_pointer_cast<const Mesh>(run.values.at(meshOut));
    auto lights = std::dynamic_pointer_cast<const LightSet>(run.values.at(lightsOut));
    auto camera = std::dynamic_pointer_cast<const Camera>(run.values.at(cameraOut));
    if (!mesh || !lights || !camera)
        throw RunError(graph.file + ": the inputs of \"" + lighting.id +
                       "\" are not a mesh, lights and a camera");
    if (mesh->normals.size() != mesh->vertexCount())
        throw InputError(graph.file + ": GL needs a normal per vertex at " + meshOut);
    if (mesh->materials.size() != 1)
        throw InputError(graph.file + ": the GL peer draws one material, the mesh has " +
                         std::to_string(mesh->materials.size()));
    if (lights->lights.size() > 8)
        throw InputError(graph.file + ": fixed-function GL has 8 lights, the scene has " +
                         std::to_string(lights->lights.size()));
    const Json lightingParams = effectiveParams(lighting, declOf(registry, lighting));
    if (lightingParams["shading"] != "gouraud" || lightingParams["model"] != "blinn")
        std::cerr << "note: " << graph.file << ": GL lights per vertex with Blinn's N·H; the graph"
                  << " uses " << lightingParams["shading"] << " / " << lightingParams["model"]
                  << ", so colours differ (coverage does not)\n";

    PeerScene scene;
    scene.positions.reserve(3 * mesh->vertexCount());
    scene.normals.reserve(3 * mesh->vertexCount());
    for (size_t v = 0; v < mesh->vertexCount(); ++v)
        for (int c = 0; c < 3; ++c) {
            scene.positions.push_back(float(mesh->positions[v][c]));
            scene.normals.push_back(float(mesh->normals[v][c]));
        }
    if (mesh->texcoords.size() == mesh->vertexCount())
        for (const Vec2& uv : mesh->texcoords) {
            scene.texcoords.push_back(float(uv.x));
            scene.texcoords.push_back(float(uv.y));
        }
    scene.indices = mesh->indices;
    scene.faceIds = mesh->faceIds;
    scene.shading = lightingParams["shading"].get<std::string>();
    scene.model = lightingParams["model"].get<std::string>();
    scene.camera = *camera;
    scene.lights = *lights;
    scene.material = mesh->materials.front();
    const Json vis = effectiveParams(visibility, declOf(registry, visibility));
    scene.cull = vis.value("cull_backfaces", false);
    scene.lequal = vis.value("compare", std::string("less")) == "lequal";
    if (vis.contains("background"))
        for (int c = 0; c < 3; ++c)
            scene.background[c] = vis["background"][size_t(c)].get<double>();
    scene.depthFormat = vis.value("depth_format", std::string("float32"));
    return scene;
}

OsMesa::OsMesa(int width, int height) : width_(width), height_(height) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_)
        throw RunError("OSMesaCreateContextAttribs failed");
    pixels_.assign(size_t(width) * size_t(height) * 4, 0);
    if (!OSMesaMakeCurrent(ctx_, pixels_.data(), GL_UNSIGNED_BYTE, width, height))
        throw RunError("OSMesaMakeCurrent failed");
}

OsMesa::~OsMesa() { OSMesaDestroyContext(ctx_); }

void glCheck(const char* where) {
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        std::ostringstream s;
        s << "GL error 0x" << std::hex << e << " after " << where;
        throw RunError(s.str());
    }
}

/// RGBA float of an RGB triple.
std::vector<GLfloat> rgba(const Vec3& c, double alpha = 1.0) {
    return {GLfloat(c.x), GLfloat(c.y), GLfloat(c.z), GLfloat(alpha)};
}

GLsizei setUpGl(const PeerScene& scene) {
    const Camera& cam = scene.camera;
    glViewport(0, 0, cam.width, cam.height);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(glm::value_ptr(cam.clipFromCamera));
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(glm::value_ptr(cam.cameraFromWorld));

    // I = Ia·ka + Σ Ip·[kd(N·L) + ks(N·H)^q]: the global ambient is Ia, each light has no
    // ambient of its own and Ip as diffuse and specular; V is the real eye direction.
    glEnable(GL_LIGHTING);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, rgba(scene.lights.ambient).data());
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
    const GLfloat black[4] = {0, 0, 0, 1};
    for (size_t i = 0; i < scene.lights.lights.size(); ++i) {
        const Light& light = scene.lights.lights[i];
        const GLenum id = GLenum(GL_LIGHT0 + i);
        glEnable(id);
        // Positions are given in world space; GL applies the current modelview (the view).
        const GLfloat position[4] = {
            GLfloat(light.type == LightType::Point ? light.position.x : -light.direction.x),
            GLfloat(light.type == LightType::Point ? light.position.y : -light.direction.y),
            GLfloat(light.type == LightType::Point ? light.position.z : -light.direction.z),
            light.type == LightType::Point ? 1.0f : 0.0f};
        glLightfv(id, GL_POSITION, position);
        glLightfv(id, GL_AMBIENT, black);
        glLightfv(id, GL_DIFFUSE, rgba(light.intensity).data());
        glLightfv(id, GL_SPECULAR, rgba(light.intensity).data());
    }
    const Material& m = scene.material;
    glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, rgba(m.ka).data());
    // The diffuse alpha is the alpha GL writes: 1 where drawn, against a clear alpha of 0.
    glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, rgba(m.kd).data());
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, rgba(m.ks).data());
    if (m.shininess > 128.0)
        std::cerr << "note: GL's shininess stops at 128, the scene has " << m.shininess << "\n";
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, GLfloat(std::min(m.shininess, 128.0)));
    glShadeModel(GL_SMOOTH);

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(scene.lequal ? GL_LEQUAL : GL_LESS);
    glClearDepth(1.0);
    glClearColor(GLfloat(scene.background.x), GLfloat(scene.background.y),
                 GLfloat(scene.background.z), 0.0f);
    if (scene.cull) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        glFrontFace(GL_CCW);
    }
    glCheck("setting up the state");

    GLuint buffers[2];
    glGenBuffers(2, buffers);
    const size_t bytes = scene.positions.size() * sizeof(float);
    const size_t uvBytes = scene.texcoords.size() * sizeof(float);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(2 * bytes + uvBytes), nullptr, GL_STATIC_DRAW);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), scene.positions.data());
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(bytes), GLsizeiptr(bytes), scene.normals.data());
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, nullptr);
    glEnableClientState(GL_NORMAL_ARRAY);
    glNormalPointer(GL_FLOAT, 0, reinterpret_cast<const void*>(bytes));
    if (uvBytes > 0) {
        glBufferSubData(GL_ARRAY_BUFFER, GLintptr(2 * bytes), GLsizeiptr(uvBytes),
                        scene.texcoords.data());
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, reinterpret_cast<const void*>(2 * bytes));
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(scene.indices.size() * sizeof(uint32_t)),
                 scene.indices.data(), GL_STATIC_DRAW);
    glCheck("uploading the buffers");
    return GLsizei(scene.indices.size());
}

double glFrame(GLsizei indexCount) {
    auto start = Clock::now();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, indexCount, GL_UNSIGNED_INT, nullptr);
    glFinish();
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::vector<uint8_t> topDown(const OsMesa& gl) {
    std::vector<uint8_t> out(gl.pixels().size());
    const size_t row = size_t(gl.width()) * 4;
    for (int y = 0; y < gl.height(); ++y)
        std::copy_n(gl.pixels().data() + size_t(gl.height() - 1 - y) * row, row,
                    out.data() + size_t(y) * row);
    return out;
}

std::vector<int32_t> drawFaceIds(const PeerScene& scene, const OsMesa& gl) {
    const size_t faces = scene.indices.size() / 3;
    if (faces >= (size_t(1) << 24) - 1)
        throw InputError("the GL id pass encodes ids in 24 bits; the scene has " +
                         std::to_string(faces) + " triangles");
    // Every triangle's own three vertices, all in its id's colour (GL_FLAT takes the last).
    std::vector<float> positions;
    std::vector<uint8_t> colors;
    positions.reserve(9 * faces);
    colors.reserve(9 * faces);
    for (size_t f = 0; f < faces; ++f) {
        const uint32_t id = (scene.faceIds.empty() ? uint32_t(f) : scene.faceIds[f]) + 1;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = scene.indices[3 * f + size_t(k)];
            for (int c = 0; c < 3; ++c)
                positions.push_back(scene.positions[3 * size_t(v) + size_t(c)]);
            colors.push_back(uint8_t(id & 0xff));
            colors.push_back(uint8_t((id >> 8) & 0xff));
            colors.push_back(uint8_t((id >> 16) & 0xff));
        }
    }
    glDisable(GL_LIGHTING);
    glDisable(GL_DITHER);
    glShadeModel(GL_FLAT);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    glDisableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, positions.data());
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(3, GL_UNSIGNED_BYTE, 0, colors.data());
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(3 * faces));
    glFinish();
    glCheck("drawing the face ids");
    glDisableClientState(GL_COLOR_ARRAY);
    const std::vector<uint8_t> rgba = topDown(gl);
    std::vector<int32_t> ids(rgba.size() / 4);
    for (size_t i = 0; i < ids.size(); ++i)
        ids[i] = int32_t(uint32_t(rgba[4 * i]) | uint32_t(rgba[4 * i + 1]) << 8 |
                         uint32_t(rgba[4 * i + 2]) << 16) -
                 1;
    return ids;
}

std::vector<std::vector<PixelXY>> glLinePixels(const std::vector<ScreenSegment>& segments,
                                               const OsMesa& gl) {
    const int w = gl.width(), h = gl.height();
    glViewport(0, 0, w, h);
    // x_window = x, y_window = h − y: screen row j is GL row h − 1 − j.
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0.0, double(w), double(h), 0.0, -1.0, 1.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_LIGHTING);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glDisable(GL_LINE_SMOOTH);
    glDisable(GL_LINE_STIPPLE);
    glDisable(GL_MULTISAMPLE);
    glLineWidth(1.0f);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisableClientState(GL_COLOR_ARRAY);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glCheck("setting up the line state");

    std::vector<std::vector<PixelXY>> out;
    out.reserve(segments.size());
    std::vector<uint8_t> rgba(size_t(w) * size_t(h) * 4);
    for (const ScreenSegment& s : segments) {
        glClear(GL_COLOR_BUFFER_BIT);
        glColor4ub(255, 255, 255, 255);
        glBegin(GL_LINES);
        glVertex2f(GLfloat(s.x0), GLfloat(s.y0));
        glVertex2f(GLfloat(s.x1), GLfloat(s.y1));
        glEnd();
        glFinish();
        glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
        glCheck("drawing a line");
        std::vector<PixelXY> pixels;
        for (int row = 0; row < h; ++row)
            for (int x = 0; x < w; ++x)
                if (rgba[(size_t(row) * size_t(w) + size_t(x)) * 4 + 3] != 0)
                    pixels.push_back({x, h - 1 - row});
        std::sort(pixels.begin(), pixels.end());
        out.push_back(std::move(pixels));
    }
    return out;
}

} // namespace rf::glpeer
