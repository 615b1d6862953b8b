// → mesh@object: a mesh file (OBJ, OFF, PLY, STL) or a procedural shape, with a material.
#include "nodes/source/MeshSource.h"

#include "core/geometry/MeshIO.h"
#include "core/geometry/MeshSlice.h"
#include "core/geometry/Procedural.h"
#include "nodes/Common.h"

#include <algorithm>
#include <cmath>

namespace rf::nodes {

namespace {

std::string checkSegments(const Json& v) {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer() ||
        v[0].get<long long>() < 3 || v[1].get<long long>() < 3 || v[0].get<long long>() > 4096 ||
        v[1].get<long long>() > 4096)
        return "expected [u, v], integers in [3, 4096]";
    return "";
}

std::string checkRadii(const Json& v) {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
        !(v[0].get<double>() > 0) || !(v[1].get<double>() > 0))
        return "expected [R, r], both > 0";
    return "";
}

} // namespace

void registerMeshSource(Registry& registry) {
    NodeDecl d;
    d.type = "source.mesh";
    d.brief = "→ mesh@S: a mesh file (OBJ/OFF/PLY/STL, read exactly, with the file's vertex "
              "colours, normals and texture coordinates) or a procedural shape, in the space "
              "`space` names (object unless told)";
    PortDecl out = outPort("mesh", "mesh@any",
                           "triangles, face ids 0..F−1, the source's material or the file's");
    out.spaceParam = "space";
    d.outputs = {out};
    d.params = {
        ParamDecl::choice("space", "object", {"object", "world", "camera", "clip", "ndc", "screen"},
                          "the space the coordinates are written in: a mesh in clip, ndc or "
                          "screen space (x, y in pixels, z = window depth in [0, 1]) goes "
                          "straight to the stage under study (w = 1)"),
        ParamDecl::choice("shape", "cube", {"file", "cube", "icosphere", "grid", "torus", "soup"},
                          "where the triangles come from"),
        ParamDecl::string("path", "", "mesh file (shape file), relative to the graph file")
            .readWhen("shape", {"file"})
            .readsFile(),
        ParamDecl::choice("materials", "file", {"file", "params"},
                          "file: an OBJ's materials (mtllib, usemtl: Ka, Kd, Ks, Ns, map_Kd) "
                          "where its faces name one, ka/kd/ks/shininess elsewhere; params: "
                          "ka/kd/ks/shininess for every face")
            .readWhen("shape", {"file"}),
        ParamDecl::number("size", 2.0, "edge of the cube, side of the grid")
            .above(0)
            .readWhen("shape", {"cube", "grid"}),
        ParamDecl::number("radius", 1.0, "icosphere radius")
            .above(0)
            .readWhen("shape", {"icosphere"}),
        ParamDecl::integer("level", 3, "icosphere subdivision level")
            .atLeast(0)
            .atMost(8)
            .readWhen("shape", {"icosphere"}),
        ParamDecl::integer("n", 8, "grid: n×n quads")
            .atLeast(1)
            .atMost(4096)
            .readWhen("shape", {"grid"}),
        ParamDecl::json("radii", Json::array({1.0, 0.35}), "[R, r]",
                        "torus: ring radius R and tube radius r", checkRadii)
            .readWhen("shape", {"torus"}),
        ParamDecl::json("segments", Json::array({48, 24}), "[u, v]",
                        "torus: segments around the ring and around the tube", checkSegments)
            .readWhen("shape", {"torus"}),
        ParamDecl::integer("count", 1000, "soup: number of triangles")
            .atLeast(1)
            .atMost(50000000)
            .readWhen("shape", {"soup"}),
        ParamDecl::integer("seed", 1, "soup: random seed").atLeast(0).readWhen("shape", {"soup"}),
        ParamDecl::number("extent", 1.0, "soup: triangles lie in [−extent, extent]³")
            .above(0)
            .readWhen("shape", {"soup"}),
        ParamDecl::boolean("texcoords", false,
                           "give the shape texture coordinates: cube 0..1 on each face (24 "
                           "vertices), grid 0..1 across, icosphere longitude/latitude, torus "
                           "around the ring/around the tube; seams get vertices of their own, "
                           "and the shape's exact normals are kept by geometry.normals")
            .readWhen("shape", {"cube", "icosphere", "grid", "torus"}),
        ParamDecl::json("ka", Json::array({0.1, 0.1, 0.1}), "[r, g, b]", "ambient coefficient",
                        [](const Json& v) { return checkVec3In(v, 0, 1); }),
        ParamDecl::json("kd", Json::array({0.7, 0.7, 0.7}), "[r, g, b]", "diffuse coefficient",
                        [](const Json& v) { return checkVec3In(v, 0, 1); }),
        ParamDecl::json("ks", Json::array({0.3, 0.3, 0.3}), "[r, g, b]", "specular coefficient",
                        [](const Json& v) { return checkVec3In(v, 0, 1e6); }),
        ParamDecl::number("shininess", 32.0, "Phong exponent q").atLeast(0).atMost(1e9),
        ParamDecl::vec2("polygon_offset", Vec2(0.0, 0.0),
                        "[factor, units] as glPolygonOffset: visibility.zbuffer moves this "
                        "mesh's fragment depths by factor × the triangle's depth slope per pixel "
                        "+ units × the depth format's resolution; positive = farther (a decal "
                        "on a coplanar surface: [-1, -1])"),
    };
    d.checkParams = [](const Json& p) {
        std::vector<std::string> problems;
        bool isFile = p["shape"] == "file";
        if (isFile && p["path"].get<std::string>().empty())
            problems.push_back("param \"shape\": shape \"file\" needs a \"path\"");
        return problems;
    };
    d.estimateSize = [](const Json& p, const SizeEstimate&, const std::filesystem::path& dir) {
        SizeEstimate size;
        const std::string shape = p["shape"].get<std::string>();
        if (shape == "file") {
            // From the file's size: a binary STL's triangle count exactly (three vertices
            // each); for text and PLY one vertex and one triangle per 16 bytes, more than any
            // OBJ, OFF or PLY holds (a face line or a binary vertex is longer).
            std::filesystem::path path(p["path"].get<std::string>());
            if (path.is_relative())
                path = dir / path;
            std::error_code ec;
            const double bytes = double(std::filesystem::file_size(path, ec));
            if (ec)
                return size; // validate and the run say what is wrong with the file
            const bool stl = path.extension() == ".stl" || path.extension() == ".STL";
            size.triangles = stl ? std::max(0.0, (bytes - 84) / 50) : bytes / 16;
            size.vertices = stl ? 3 * size.triangles : bytes / 16;
        } else if (shape == "cube") {
            size = {8, 12, 0};
        } else if (shape == "icosphere") {
            const double faces = 20 * std::pow(4.0, double(p["level"].get<int64_t>()));
            size = {faces / 2 + 2, faces, 0};
        } else if (shape == "grid") {
            const double n = double(p["n"].get<int64_t>());
            size = {(n + 1) * (n + 1), 2 * n * n, 0};
        } else if (shape == "torus") {
            const double u = p["segments"][0].get<double>(), v = p["segments"][1].get<double>();
            size = {u * v, 2 * u * v, 0};
        } else {
            const double count = double(p["count"].get<int64_t>());
            size = {3 * count, count, 0};
        }
        return size;
    };
    // The grid and the soup make a share alone; the other shapes and files are made whole and
    // keep their share. The shapes but the soup are wound outward by construction.
    d.faceShares = [](const Json& p) {
        const std::string shape = p["shape"].get<std::string>();
        return FaceShareSupport{true, shape != "file" && shape != "soup"};
    };
    d.execute = [](NodeContext& ctx) {
        const std::string shape = ctx.string("shape");
        const std::optional<FaceSharePart> share = ctx.faceShare();
        const int parts = share ? share->parts : 1, part = share ? share->part : 0;
        Mesh mesh;
        if (shape == "file") {
            std::vector<std::string> notes;
            mesh = readMeshFile(ctx.resolvePath(ctx.string("path")).string(), &notes);
            for (auto& note : notes)
                ctx.note(std::move(note));
        } else if (shape == "cube") {
            mesh = makeCube(ctx.number("size"), ctx.boolean("texcoords"));
        } else if (shape == "icosphere") {
            mesh = makeIcosphere(int(ctx.integer("level")), ctx.number("radius"),
                                 ctx.boolean("texcoords"));
        } else if (shape == "grid") {
            mesh = makeGrid(int(ctx.integer("n")), ctx.number("size"), ctx.boolean("texcoords"),
                            parts, part);
        } else if (shape == "torus") {
            auto radii = ctx.json("radii"), segments = ctx.json("segments");
            mesh = makeTorus(radii[0].get<double>(), radii[1].get<double>(), segments[0].get<int>(),
                             segments[1].get<int>(), ctx.boolean("texcoords"));
        } else {
            mesh = makeTriangleSoup(uint64_t(ctx.integer("count")), uint64_t(ctx.integer("seed")),
                                    ctx.number("extent"), parts, part);
        }
        // The split seams would shade as creases if geometry.normals averaged the faces
        // around each copy: the shapes' exact normals stay.
        if (shape != "file" && shape != "soup" && ctx.boolean("texcoords") && !mesh.normals.empty())
            mesh.normalsGiven = true;
        Material material;
        material.ka = toVec3(ctx.json("ka"));
        material.kd = toVec3(ctx.json("kd"));
        material.ks = toVec3(ctx.json("ks"));
        material.shininess = ctx.number("shininess");
        const Json offset = ctx.json("polygon_offset");
        material.offsetFactor = offset[0].get<double>();
        material.offsetUnits = offset[1].get<double>();
        if (shape == "file" && ctx.string("materials") == "file" && mesh.materials.size() > 1) {
            // The file's materials, with this source's polygon offset; material 0 (faces that
            // name none) is this source's.
            for (Material& m : mesh.materials) {
                m.offsetFactor = material.offsetFactor;
                m.offsetUnits = material.offsetUnits;
            }
            mesh.materials[0] = material;
            ctx.count("materials", double(mesh.materials.size() - 1));
        } else {
            mesh.materials = {material};
            mesh.faceMaterials.clear();
        }
        double wholeVertices = double(mesh.vertexCount());
        const bool alone = mesh.isShare();
        if (alone)
            wholeVertices = shape == "grid" ? std::pow(double(ctx.integer("n")) + 1, 2)
                                            : 3.0 * double(mesh.share.wholeFaces);
        else if (share)
            mesh = shareOfMesh(mesh, parts, part);
        if (mesh.isShare()) {
            // The whole mesh's counts, as one process reports them, and the share's.
            const Mesh::Share& s = mesh.share;
            ctx.count("vertices", wholeVertices);
            ctx.count("triangles", double(s.wholeFaces));
            ctx.count("share_triangles", double(s.end - s.begin));
            ctx.count("halo_triangles", double(s.haloBefore + s.haloAfter));
            ctx.note(std::string(alone ? "made share " : "made the whole mesh and kept share ") +
                     std::to_string(part) + " of " + std::to_string(parts) + ": faces [" +
                     std::to_string(s.begin) + ", " + std::to_string(s.end) + ") and " +
                     std::to_string(s.haloBefore + s.haloAfter) + " halo faces around them (" +
                     std::to_string(mesh.vertexCount()) + " vertices)");
        } else {
            ctx.count("vertices", double(mesh.vertexCount()));
            ctx.count("triangles", double(mesh.triangleCount()));
        }
        mesh.space = *parseSpace(ctx.string("space"));
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(mesh)));
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
