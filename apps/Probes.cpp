#include "apps/Probes.h"

#include "core/Error.h"
#include "core/io/Png.h"
#include "core/io/TextFile.h"


#if RF_WITH_VTK
#include "vtk/VtkData.h"
#endif

namespace rf::cli {

std::vector<std::filesystem::path> writeProbe(const Value& value, const std::string& name,
                                              const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    std::filesystem::create_directories(dir);
    auto text = dir / (name + ".txt");
    writeFileChecked(text, value.describe() + "\n");
    files.push_back(text);
    if (auto fb = dynamic_cast<const Framebuffer*>(&value)) {
        for (auto [plane, suffix] : {std::pair{FramebufferPlane::Color, ".color.png"},
                                     std::pair{FramebufferPlane::Depth, ".depth.png"},
                                     std::pair{FramebufferPlane::PrimitiveId, ".id.png"}}) {
            auto file = dir / (name + suffix);
            writePng(file, imageFromFramebuffer(*fb, plane));
            files.push_back(file);
        }
    } else if (auto image = dynamic_cast<const Image*>(&value)) {
        auto file = dir / (name + ".png");
        writePng(file, *image);
        files.push_back(file);
    }
#if RF_WITH_VTK
    if (auto file = vtk::writeVtkValue(value, name, dir / name)) {
        files.push_back(*file);
        vtk::writeRunPvd(dir.has_parent_path() ? dir.parent_path() : dir);
    }
#endif
    return files;
}

bool probesWriteVtk() { return RF_WITH_VTK != 0; }

} // namespace rf::cli
