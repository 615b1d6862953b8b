// Whole-mesh tests against the view volume, so a clipper can skip per-primitive work.
#pragma once

#include "core/Values.h"
#include "core/clip/TriangleClip.h"

namespace rf {

enum class VolumeTest {
    Inside,    ///< every vertex inside: clipping changes nothing
    Outside,   ///< every vertex outside one and the same plane: nothing is visible
    Straddles, ///< anything else: clip triangle by triangle
};

/// Clip space: −w ≤ x, y, z ≤ w with w > 0 (the w ≥ ε plane included).
VolumeTest classifyClipSpace(const Mesh& mesh);
/// Camera space against a frustum's six planes.
VolumeTest classifyFrustum(const Mesh& mesh, const Frustum& frustum);

} // namespace rf
