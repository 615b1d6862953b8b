// Port values as VTK data sets, and the files ParaView opens: geometry as .vtp in its own
// space, framebuffers and images as .vti, a camera as the .vtp of its frustum, and run.pvd
// grouping every VTK file of a run. Used by the probes, sink.vtk and the viewer; stages never
// include this (STYLE.md 12).
//
// What the files hold (array names are part of the interface; tests and the viewer read them):
// - every data set: field data rf_kind ("mesh", "lines", "points", "camera", "framebuffer",
//   "image"), rf_space ("object" ... "screen", "none"), rf_name (NODE.PORT or sink name);
// - mesh: points = positions x, y, z (double; in clip space the homogeneous x, y, z before the
//   divide); one triangle cell per face. Point data: w, normals, colors, texcoords (2
//   components, the data set's texture coordinates), shade_positions, shade_normals (those the
//   mesh has), outcode (clip space: six bits of −w ≤ x,y,z ≤ w, lecture
//   order: top bottom right left far near), inside (clip space: 1 when outcode is 0). Cell
//   data: face_id, face_normal, face_color, material (those the mesh has);
// - lines: two points per segment, one line cell per segment; point data w (and outcode in
//   clip space); cell data segment_id, color, label;
// - points: one vertex cell per point; point data w, color, id (outcode in clip space);
// - camera: world-space frustum edges (near and far rectangles, side edges, rays from the eye)
//   and field data rf_camera_from_world, rf_clip_from_camera (16 numbers each, row-major),
//   rf_viewport (width, height), rf_projection ("perspective" / "orthographic");
// - framebuffer: width × height × 1 points, rows flipped so VTK's j grows upwards: framebuffer
//   row r is image row j = height − 1 − r. Point data color (float RGB), depth (double),
//   primitive_id (int32, −1 empty), overflow (uint8) when present;
// - image: point data rgba (uint8 × 4), rows flipped as for framebuffers.
#pragma once

#include "core/Values.h"

#include <vtkSmartPointer.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

class vtkDataObject;
class vtkDataSet;
class vtkImageData;
class vtkPolyData;

namespace rf::vtk {

vtkSmartPointer<vtkPolyData> polyDataFromMesh(const Mesh& mesh, const std::string& name);
vtkSmartPointer<vtkPolyData> polyDataFromLines(const Lines& lines, const std::string& name);
vtkSmartPointer<vtkPolyData> polyDataFromPoints(const Points& points, const std::string& name);
/// The camera's frustum in world space (near to far) with the camera's matrices as field data.
vtkSmartPointer<vtkPolyData> polyDataFromCamera(const Camera& camera, const std::string& name);
vtkSmartPointer<vtkImageData> imageDataFromFramebuffer(const Framebuffer& fb,
                                                       const std::string& name);
vtkSmartPointer<vtkImageData> imageDataFromImage(const Image& image, const std::string& name);

/// Any value VTK can show; nullptr for lights (nothing to draw).
vtkSmartPointer<vtkDataSet> dataSetFromValue(const Value& value, const std::string& name);

struct CameraInfo;
/// Writes `value` as `stem`.vtp or `stem`.vti (binary, zlib); returns the file, or nullopt for
/// a value with nothing to draw. Geometry carries `camera`'s matrices when given. Failure to
/// write throws RunError naming the file.
std::optional<std::filesystem::path> writeVtkValue(const Value& value, const std::string& name,
                                                   const std::filesystem::path& stem,
                                                   const CameraInfo* camera = nullptr);

/// Rewrites `runDir`/run.pvd: a ParaView collection with one part per .vtp / .vti file found
/// under `runDir` (sorted by path), each named after its file. Written through a temporary
/// file and a rename, so a reader never sees half a collection.
void writeRunPvd(const std::filesystem::path& runDir);

/// Field data helpers: a string value, "" when absent.
std::string fieldString(vtkDataObject* data, const char* name);

/// The space named in a data set's rf_space field ("none" when absent or unknown).
Space spaceOf(vtkDataObject* data);

/// The camera matrices stored by polyDataFromCamera (or copied next to geometry).
struct CameraInfo {
    Mat4 cameraFromWorld{1.0};
    Mat4 clipFromCamera{1.0};
    int width = 0, height = 0;
    bool orthographic = false;
};
std::optional<CameraInfo> cameraInfoOf(vtkDataObject* data);
CameraInfo cameraInfoFrom(const Camera& camera);
/// Stores `info` as field data of `data` (so a mesh file can carry the camera that saw it).
void attachCameraInfo(vtkDataObject* data, const CameraInfo& info);

/// The 8 frustum corners in camera space: near face (l,b) (r,b) (r,t) (l,t), then far face.
std::vector<Vec3> frustumCornersCamera(const CameraInfo& info);

} // namespace rf::vtk
