#include "vtk/VtkData.h"

#include "core/Error.h"
#include "core/io/TextFile.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnsignedIntArray.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unistd.h>

namespace rf::vtk {

namespace {

void setFieldString(vtkDataObject* data, const char* name, const std::string& value) {
    auto array = vtkSmartPointer<vtkStringArray>::New();
    array->SetName(name);
    array->InsertNextValue(value);
    data->GetFieldData()->AddArray(array);
}

void setFieldNumbers(vtkDataObject* data, const char* name, const std::vector<double>& values) {
    auto array = vtkSmartPointer<vtkDoubleArray>::New();
    array->SetName(name);
    for (double v : values)
        array->InsertNextValue(v);
    data->GetFieldData()->AddArray(array);
}

void tag(vtkDataObject* data, const char* kind, Space space, const std::string& name) {
    setFieldString(data, "rf_kind", kind);
    setFieldString(data, "rf_space", spaceName(space));
    setFieldString(data, "rf_name", name);
}

vtkSmartPointer<vtkPoints> pointsOf(const std::vector<Vec4>& positions) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(vtkIdType(positions.size()));
    for (size_t i = 0; i < positions.size(); ++i)
        points->SetPoint(vtkIdType(i), positions[i].x, positions[i].y, positions[i].z);
    return points;
}

template <class V>
vtkSmartPointer<vtkDoubleArray> vectorArray(const char* name, const std::vector<V>& values) {
    auto array = vtkSmartPointer<vtkDoubleArray>::New();
    array->SetName(name);
    constexpr int components = V::length();
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(vtkIdType(values.size()));
    for (size_t i = 0; i < values.size(); ++i)
        for (int c = 0; c < components; ++c)
            array->SetComponent(vtkIdType(i), c, double(values[i][c]));
    return array;
}

/// Mesh arrays are shared arrays; their elements are a std::vector.
template <class V>
vtkSmartPointer<vtkDoubleArray> vectorArray(const char* name, const SharedArray<V>& values) {
    return vectorArray(name, values.vec());
}

vtkSmartPointer<vtkUnsignedIntArray> uintArray(const char* name,
                                               const std::vector<uint32_t>& values) {
    auto array = vtkSmartPointer<vtkUnsignedIntArray>::New();
    array->SetName(name);
    array->SetNumberOfTuples(vtkIdType(values.size()));
    for (size_t i = 0; i < values.size(); ++i)
        array->SetValue(vtkIdType(i), values[i]);
    return array;
}

/// Clip-space outcode against −w ≤ x,y,z ≤ w, bits as core/clip/Outcode.h (lecture order).
/// Non-finite coordinates get every bit (they are outside everything).
int clipOutcode(const Vec4& p) {
    if (!isFinite(p))
        return 0b111111;
    int code = 0;
    code |= p.y > p.w ? 1 << 5 : 0;
    code |= p.y < -p.w ? 1 << 4 : 0;
    code |= p.x > p.w ? 1 << 3 : 0;
    code |= p.x < -p.w ? 1 << 2 : 0;
    code |= p.z > p.w ? 1 << 1 : 0;
    code |= p.z < -p.w ? 1 << 0 : 0;
    return code;
}

/// Point data every geometry kind has: w, and in clip space the outcode and inside flag.
void addHomogeneousArrays(vtkPolyData* poly, const std::vector<Vec4>& positions, Space space) {
    auto w = vtkSmartPointer<vtkDoubleArray>::New();
    w->SetName("w");
    w->SetNumberOfTuples(vtkIdType(positions.size()));
    for (size_t i = 0; i < positions.size(); ++i)
        w->SetValue(vtkIdType(i), positions[i].w);
    poly->GetPointData()->AddArray(w);
    if (space != Space::Clip)
        return;
    auto outcode = vtkSmartPointer<vtkIntArray>::New();
    outcode->SetName("outcode");
    auto inside = vtkSmartPointer<vtkUnsignedCharArray>::New();
    inside->SetName("inside");
    outcode->SetNumberOfTuples(vtkIdType(positions.size()));
    inside->SetNumberOfTuples(vtkIdType(positions.size()));
    for (size_t i = 0; i < positions.size(); ++i) {
        int code = clipOutcode(positions[i]);
        outcode->SetValue(vtkIdType(i), code);
        inside->SetValue(vtkIdType(i), code == 0 ? 1 : 0);
    }
    poly->GetPointData()->AddArray(outcode);
    poly->GetPointData()->AddArray(inside);
}

std::vector<double> rowMajor(const Mat4& m) {
    std::vector<double> out;
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
            out.push_back(m[col][row]); // GLM is column-major: m[col][row]
    return out;
}

bool readRowMajor(vtkDataObject* data, const char* name, Mat4& m) {
    auto* array = vtkDoubleArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name));
    if (!array || array->GetNumberOfValues() != 16)
        return false;
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
            m[col][row] = array->GetValue(row * 4 + col);
    return true;
}

template <class Writer> void writeXml(vtkDataObject* data, const std::filesystem::path& file) {
    auto writer = vtkSmartPointer<Writer>::New();
    writer->SetFileName(file.c_str());
    writer->SetInputData(data);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
    // Written to memory, then to the file through CheckedFile: VTK's own file output does not
    // report a full disk reliably.
    writer->WriteToOutputStringOn();
    if (writer->Write() != 1)
        throw RunError(file.string() + ": cannot encode the VTK file");
    writeFileChecked(file, writer->GetOutputString());
}

std::string xmlEscape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

} // namespace

vtkSmartPointer<vtkPolyData> polyDataFromMesh(const Mesh& mesh, const std::string& name) {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(pointsOf(mesh.positions));
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        vtkIdType ids[3] = {vtkIdType(mesh.indices[3 * t]), vtkIdType(mesh.indices[3 * t + 1]),
                            vtkIdType(mesh.indices[3 * t + 2])};
        cells->InsertNextCell(3, ids);
    }
    poly->SetPolys(cells);
    addHomogeneousArrays(poly, mesh.positions, mesh.space);
    auto* pd = poly->GetPointData();
    if (!mesh.normals.empty()) {
        auto normals = vectorArray("normals", mesh.normals);
        pd->AddArray(normals);
        pd->SetNormals(normals);
    }
    if (!mesh.colors.empty())
        pd->AddArray(vectorArray("colors", mesh.colors));
    if (!mesh.texcoords.empty()) {
        auto texcoords = vectorArray("texcoords", mesh.texcoords);
        pd->AddArray(texcoords);
        pd->SetTCoords(texcoords);
    }
    if (!mesh.shadePositions.empty())
        pd->AddArray(vectorArray("shade_positions", mesh.shadePositions));
    if (!mesh.shadeNormals.empty())
        pd->AddArray(vectorArray("shade_normals", mesh.shadeNormals));
    auto* cd = poly->GetCellData();
    if (!mesh.faceIds.empty())
        cd->AddArray(uintArray("face_id", mesh.faceIds));
    if (!mesh.faceNormals.empty())
        cd->AddArray(vectorArray("face_normal", mesh.faceNormals));
    if (!mesh.faceColors.empty())
        cd->AddArray(vectorArray("face_color", mesh.faceColors));
    if (!mesh.faceMaterials.empty())
        cd->AddArray(uintArray("material", mesh.faceMaterials));
    tag(poly, "mesh", mesh.space, name);
    static const char* shadingNames[] = {"none", "flat", "gouraud", "phong"};
    setFieldString(poly, "rf_shading", shadingNames[int(mesh.shading)]);
    return poly;
}

vtkSmartPointer<vtkPolyData> polyDataFromLines(const Lines& lines, const std::string& name) {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(pointsOf(lines.points));
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    for (size_t s = 0; s < lines.segmentCount(); ++s) {
        vtkIdType ids[2] = {vtkIdType(2 * s), vtkIdType(2 * s + 1)};
        cells->InsertNextCell(2, ids);
    }
    poly->SetLines(cells);
    addHomogeneousArrays(poly, lines.points, lines.space);
    auto* cd = poly->GetCellData();
    if (!lines.ids.empty())
        cd->AddArray(uintArray("segment_id", lines.ids));
    if (!lines.colors.empty())
        cd->AddArray(vectorArray("color", lines.colors));
    if (!lines.labels.empty()) {
        auto labels = vtkSmartPointer<vtkStringArray>::New();
        labels->SetName("label");
        for (auto& l : lines.labels)
            labels->InsertNextValue(l);
        cd->AddArray(labels);
    }
    tag(poly, "lines", lines.space, name);
    return poly;
}

vtkSmartPointer<vtkPolyData> polyDataFromPoints(const Points& points, const std::string& name) {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(pointsOf(points.positions));
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    for (size_t i = 0; i < points.positions.size(); ++i) {
        vtkIdType id = vtkIdType(i);
        cells->InsertNextCell(1, &id);
    }
    poly->SetVerts(cells);
    addHomogeneousArrays(poly, points.positions, points.space);
    if (!points.colors.empty())
        poly->GetPointData()->AddArray(vectorArray("color", points.colors));
    if (!points.ids.empty())
        poly->GetPointData()->AddArray(uintArray("id", points.ids));
    tag(poly, "points", points.space, name);
    return poly;
}

CameraInfo cameraInfoFrom(const Camera& camera) {
    return {camera.cameraFromWorld, camera.clipFromCamera, camera.width, camera.height,
            camera.projection == ProjectionKind::Orthographic};
}

void attachCameraInfo(vtkDataObject* data, const CameraInfo& info) {
    setFieldNumbers(data, "rf_camera_from_world", rowMajor(info.cameraFromWorld));
    setFieldNumbers(data, "rf_clip_from_camera", rowMajor(info.clipFromCamera));
    setFieldNumbers(data, "rf_viewport", {double(info.width), double(info.height)});
    setFieldString(data, "rf_projection", info.orthographic ? "orthographic" : "perspective");
}

std::optional<CameraInfo> cameraInfoOf(vtkDataObject* data) {
    if (!data || !data->GetFieldData())
        return std::nullopt;
    CameraInfo info;
    if (!readRowMajor(data, "rf_camera_from_world", info.cameraFromWorld) ||
        !readRowMajor(data, "rf_clip_from_camera", info.clipFromCamera))
        return std::nullopt;
    if (auto* vp =
            vtkDoubleArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("rf_viewport"));
        vp && vp->GetNumberOfValues() == 2) {
        info.width = int(vp->GetValue(0));
        info.height = int(vp->GetValue(1));
    }
    info.orthographic = fieldString(data, "rf_projection") == "orthographic";
    return info;
}

std::vector<Vec3> frustumCornersCamera(const CameraInfo& info) {
    // The NDC cube's corners mapped back through the projection: camera = P⁻¹·ndc, then ÷ w.
    Mat4 inverse = glm::inverse(info.clipFromCamera);
    std::vector<Vec3> corners;
    for (double z : {-1.0, 1.0})
        for (Vec2 xy : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}) {
            Vec4 p = inverse * Vec4(xy.x, xy.y, z, 1.0);
            corners.push_back(Vec3(p) / p.w);
        }
    return corners;
}

vtkSmartPointer<vtkPolyData> polyDataFromCamera(const Camera& camera, const std::string& name) {
    CameraInfo info = cameraInfoFrom(camera);
    Mat4 worldFromCamera = glm::inverse(camera.cameraFromWorld);
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();
    for (auto& c : frustumCornersCamera(info)) {
        Vec4 w = worldFromCamera * Vec4(c, 1.0);
        points->InsertNextPoint(w.x, w.y, w.z);
    }
    points->InsertNextPoint(camera.eye.x, camera.eye.y, camera.eye.z); // point 8: the eye
    poly->SetPoints(points);
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    auto edge = [&](vtkIdType a, vtkIdType b) {
        vtkIdType ids[2] = {a, b};
        lines->InsertNextCell(2, ids);
    };
    for (int face = 0; face < 2; ++face)
        for (int i = 0; i < 4; ++i)
            edge(face * 4 + i, face * 4 + (i + 1) % 4);
    for (int i = 0; i < 4; ++i)
        edge(i, i + 4);
    if (info.orthographic == false)
        for (int i = 0; i < 4; ++i)
            edge(8, i);
    poly->SetLines(lines);
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    vtkIdType eye = 8;
    verts->InsertNextCell(1, &eye);
    poly->SetVerts(verts);
    tag(poly, "camera", Space::World, name);
    attachCameraInfo(poly, info);
    return poly;
}

vtkSmartPointer<vtkImageData> imageDataFromFramebuffer(const Framebuffer& fb,
                                                       const std::string& name) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(fb.width, fb.height, 1);
    size_t n = size_t(fb.width) * size_t(fb.height);
    auto color = vtkSmartPointer<vtkFloatArray>::New();
    color->SetName("color");
    color->SetNumberOfComponents(3);
    color->SetNumberOfTuples(vtkIdType(n));
    auto depth = vtkSmartPointer<vtkDoubleArray>::New();
    depth->SetName("depth");
    depth->SetNumberOfTuples(vtkIdType(n));
    auto prim = vtkSmartPointer<vtkIntArray>::New();
    prim->SetName("primitive_id");
    prim->SetNumberOfTuples(vtkIdType(n));
    auto overflow = vtkSmartPointer<vtkUnsignedCharArray>::New();
    overflow->SetName("overflow");
    bool hasOverflow = fb.overflow.size() == n;
    if (hasOverflow)
        overflow->SetNumberOfTuples(vtkIdType(n));
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            size_t src = fb.index(x, y);
            vtkIdType dst = vtkIdType(size_t(fb.height - 1 - y) * size_t(fb.width) + size_t(x));
            if (src < fb.color.size())
                for (int c = 0; c < 3; ++c)
                    color->SetComponent(dst, c, fb.color[src][c]);
            depth->SetValue(dst, src < fb.depth.size() ? fb.depth[src] : 1.0);
            prim->SetValue(dst, src < fb.primId.size() ? fb.primId[src] : -1);
            if (hasOverflow)
                overflow->SetValue(dst, fb.overflow[src]);
        }
    image->GetPointData()->AddArray(color);
    image->GetPointData()->AddArray(depth);
    image->GetPointData()->AddArray(prim);
    if (hasOverflow)
        image->GetPointData()->AddArray(overflow);
    image->GetPointData()->SetActiveScalars("color");
    tag(image, "framebuffer", Space::None, name);
    return image;
}

vtkSmartPointer<vtkImageData> imageDataFromImage(const Image& img, const std::string& name) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(img.width, img.height, 1);
    auto rgba = vtkSmartPointer<vtkUnsignedCharArray>::New();
    rgba->SetName("rgba");
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(vtkIdType(img.width) * img.height);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            size_t src = 4 * (size_t(y) * size_t(img.width) + size_t(x));
            vtkIdType dst = vtkIdType(size_t(img.height - 1 - y) * size_t(img.width) + size_t(x));
            for (int c = 0; c < 4; ++c)
                rgba->SetComponent(
                    dst, c, src + size_t(c) < img.rgba.size() ? img.rgba[src + size_t(c)] : 0);
        }
    image->GetPointData()->SetScalars(rgba);
    tag(image, "image", Space::None, name);
    return image;
}

vtkSmartPointer<vtkDataSet> dataSetFromValue(const Value& value, const std::string& name) {
    if (auto* mesh = dynamic_cast<const Mesh*>(&value))
        return polyDataFromMesh(*mesh, name);
    if (auto* lines = dynamic_cast<const Lines*>(&value))
        return polyDataFromLines(*lines, name);
    if (auto* points = dynamic_cast<const Points*>(&value))
        return polyDataFromPoints(*points, name);
    if (auto* camera = dynamic_cast<const Camera*>(&value))
        return polyDataFromCamera(*camera, name);
    if (auto* fb = dynamic_cast<const Framebuffer*>(&value))
        return imageDataFromFramebuffer(*fb, name);
    if (auto* image = dynamic_cast<const Image*>(&value))
        return imageDataFromImage(*image, name);
    return nullptr;
}

std::optional<std::filesystem::path> writeVtkValue(const Value& value, const std::string& name,
                                                   const std::filesystem::path& stem,
                                                   const CameraInfo* camera) {
    auto data = dataSetFromValue(value, name);
    if (!data)
        return std::nullopt;
    if (camera && vtkPolyData::SafeDownCast(data) && !cameraInfoOf(data))
        attachCameraInfo(data, *camera);
    std::filesystem::create_directories(stem.parent_path().empty() ? "." : stem.parent_path());
    if (auto* image = vtkImageData::SafeDownCast(data)) {
        auto file = std::filesystem::path(stem.string() + ".vti");
        writeXml<vtkXMLImageDataWriter>(image, file);
        return file;
    }
    auto file = std::filesystem::path(stem.string() + ".vtp");
    writeXml<vtkXMLPolyDataWriter>(data, file);
    return file;
}

void writeRunPvd(const std::filesystem::path& runDir) {
    std::vector<std::filesystem::path> files;
    for (auto& entry : std::filesystem::recursive_directory_iterator(runDir)) {
        auto ext = entry.path().extension();
        if (entry.is_regular_file() && (ext == ".vtp" || ext == ".vti"))
            files.push_back(std::filesystem::relative(entry.path(), runDir));
    }
    std::sort(files.begin(), files.end());
    auto target = runDir / "run.pvd";
    auto temp = runDir / (".run.pvd." + std::to_string(::getpid()));
    {
        std::ostringstream out;
        out << "<?xml version=\"1.0\"?>\n"
            << "<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
        for (size_t i = 0; i < files.size(); ++i) {
            auto rel = files[i].generic_string();
            auto stem = files[i].stem().string();
            out << "    <DataSet timestep=\"0\" part=\"" << i << "\" name=\"" << xmlEscape(stem)
                << "\" file=\"" << xmlEscape(rel) << "\"/>\n";
        }
        out << "  </Collection>\n</VTKFile>\n";
        writeFileChecked(temp, out.str());
    }
    std::filesystem::rename(temp, target);
}

std::string fieldString(vtkDataObject* data, const char* name) {
    if (!data || !data->GetFieldData())
        return "";
    auto* array = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name));
    return array && array->GetNumberOfValues() > 0 ? array->GetValue(0) : std::string();
}

Space spaceOf(vtkDataObject* data) {
    auto space = parseSpace(fieldString(data, "rf_space"));
    return space ? *space : Space::None;
}

} // namespace rf::vtk
