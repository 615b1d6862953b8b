#include "apps/Probes.h"

#include "core/Error.h"
#include "core/io/Png.h"

#include <fstream>

namespace rf::cli {

std::vector<std::filesystem::path> writeProbe(const Value& value, const std::string& name,
                                              const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    std::filesystem::create_directories(dir);
    auto text = dir / (name + ".txt");
    std::ofstream(text) << value.describe() << "\n";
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
    return files;
}

} // namespace rf::cli
