// The VTK viewer: panels side by side in one window, each a data set drawn in its own space
// (geometry with axes, the frustum or the clip volume around it; buffers as images, depth with
// a colour bar), shown interactively or rendered off-screen to a PNG.
#pragma once

#include "vtk/VtkData.h"

#include <vtkDataSet.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rf::vtk {

/// What a framebuffer panel shows.
enum class Plane { Color, Depth, PrimitiveId };

struct Panel {
    std::string title;                         ///< e.g. "lighting.mesh"
    std::string subtitle;                      ///< e.g. "world space · 9216 triangles"
    vtkSmartPointer<vtkDataSet> data;          ///< a polydata or an image data (vtk/VtkData.h)
    Plane plane = Plane::Color;                ///< for framebuffers
    std::optional<CameraInfo> camera;          ///< draws the frustum / sizes the viewport
    int viewportWidth = 0, viewportHeight = 0; ///< screen space: the window in pixels, if known
};

struct WindowOptions {
    int width = 1200;
    int height = 500;
    std::string screenshot; ///< "": interactive window
    std::string title = "RasterFlow";
};

/// "WxH" → {W, H}; InputError for anything else or sizes outside [64, 16384].
std::pair<int, int> parseSize(const std::string& text);

/// Whether an X display is available (VTK here renders through X only).
bool haveDisplay();

/// Draws the panels (row or grid, whichever gives the larger panels); interactive until the
/// window is closed, or rendered off-screen into options.screenshot. Throws RunError when the
/// screenshot cannot be written.
void showPanels(const std::vector<Panel>& panels, const WindowOptions& options);

/// Reads a .vtp, .vti, .pvd or a run folder (its run.pvd, else every VTK file in it) into
/// panels, ordered along the pipeline; a camera becomes the frustum of the other panels.
/// Missing or unknown files: InputError naming them.
std::vector<Panel> panelsFromPath(const std::filesystem::path& path);

/// The panels for one data set (a framebuffer gives colour, depth and primitive id panels
/// unless `colorAndDepthOnly`).
std::vector<Panel> panelsFor(vtkSmartPointer<vtkDataSet> data, const std::string& title,
                             bool colorAndDepthOnly = false);

} // namespace rf::vtk
