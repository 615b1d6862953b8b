// The colour of a visible fragment for every shading mode, shared by the visibility stages.
#pragma once

#include "core/raster/ZBuffer.h"

#include <atomic>

namespace rf {

/// Flat and Gouraud meshes: their face or vertex colours (defaultFragmentShader). Phong
/// meshes: the lighting of shade.lighting evaluated per fragment with shadePositions and
/// shadeNormals interpolated by the fragment's weights (vertex colours, if any, as kd).
/// Keeps a reference to `mesh`; safe to call from several threads. Counts the per-pixel
/// lighting evaluations in *evaluations when given.
FragmentShader surfaceShader(const Mesh& mesh, std::atomic<uint64_t>* evaluations = nullptr);

/// The same choice for the z-buffer: flat and Gouraud meshes as the kinds its kernel shades
/// itself (defaultSurfaceShading), Phong meshes as the Custom kind calling surfaceShader.
SurfaceShading surfaceShading(const Mesh& mesh, std::atomic<uint64_t>* evaluations = nullptr);

} // namespace rf
