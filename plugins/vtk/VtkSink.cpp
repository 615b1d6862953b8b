// anything → VTK files: geometry as .vtp in its own space, framebuffers and images as .vti, a
// camera as its frustum, and run.pvd grouping every VTK file of the run (vtk/VtkData.h says
// what each file holds). A plugin of its own because it links VTK (STYLE.md 12).
#include "vtk/VtkData.h"
#include "core/engine/Registry.h"

namespace {

std::string checkStem(const rf::Json& v) {
    if (!v.is_string())
        return "expected a file name (without extension) inside the output folder";
    std::filesystem::path p(v.get<std::string>());
    if (p.is_absolute() || p.lexically_normal().string().rfind("..", 0) == 0)
        return "expected a relative file name inside the output folder";
    return "";
}

void registerNodes(rf::Registry& registry) {
    rf::NodeDecl d;
    d.type = "sink.vtk";
    d.brief = "anything → VTK files: geometry .vtp (in its own space), framebuffer/image .vti, "
              "camera frustum .vtp, and run.pvd for ParaView";
    d.sink = true;
    d.inputs = {rf::inPort("data", "any", "a mesh, lines, points, camera, framebuffer or image"),
                rf::optionalIn("camera", "camera",
                               "the camera that sees the data: stored with it (the viewer draws "
                               "its frustum) and written as FILE.camera.vtp")};
    d.params = {rf::ParamDecl::json("file", "", "file name",
                                    "file name without extension, inside the output folder "
                                    "(\"\": the node's id)",
                                    checkStem)};
    d.execute = [](rf::NodeContext& ctx) {
        auto value = ctx.inputValue("data");
        std::string stem = ctx.string("file");
        if (stem.empty())
            stem = ctx.nodeId();
        for (const char* ext : {".vtp", ".vti"})
            if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ext) == 0)
                stem.resize(stem.size() - 4);
        auto base = ctx.outputDir() / stem;
        std::optional<rf::vtk::CameraInfo> camera;
        if (ctx.hasInput("camera")) {
            auto cam = ctx.input<rf::Camera>("camera");
            camera = rf::vtk::cameraInfoFrom(*cam);
            rf::vtk::writeVtkValue(*cam, ctx.nodeId() + ".camera", base.string() + ".camera");
            ctx.count("files", 1);
        }
        if (!rf::vtk::writeVtkValue(*value, ctx.nodeId(), base, camera ? &*camera : nullptr))
            throw rf::InputError("\"data\" holds " + value->type().str() +
                                 ", which has nothing to draw");
        ctx.count("files", 1);
        rf::vtk::writeRunPvd(ctx.outputDir());
    };
    registry.add(std::move(d));
}

} // namespace

RASTERFLOW_PLUGIN("vtk", registerNodes)
