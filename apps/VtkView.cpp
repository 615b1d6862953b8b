#include "apps/VtkView.h"

#include "core/Error.h"
#include "core/io/Png.h"
#include "core/io/TextFile.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkDataArray.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkIntArray.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLookupTable.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUtilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <map>

namespace rf::vtk {

namespace {

// Colours of the decorations, on a dark background.
const Vec3 kFrustumColor{1.0, 0.82, 0.25};
const Vec3 kVolumeColor{0.35, 0.85, 1.0};
const Vec3 kTextColor{0.95, 0.95, 0.95};
const Vec3 kDimText{0.70, 0.72, 0.78};

std::string num(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", std::abs(v) < 1e-12 ? 0.0 : v);
    return buffer;
}

/// Axis-aligned bounds that grow with every point added.
struct Box {
    Vec3 lo{1e300}, hi{-1e300};
    void add(const Vec3& p) {
        if (!isFinite(p))
            return;
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void add(const Box& b) {
        if (b.valid()) {
            add(b.lo);
            add(b.hi);
        }
    }
    bool valid() const { return lo.x <= hi.x; }
    std::array<double, 6> vtk() const { return {lo.x, hi.x, lo.y, hi.y, lo.z, hi.z}; }
};

/// A set of coloured line segments (decorations) as one actor.
struct Segments {
    std::vector<std::pair<Vec3, Vec3>> list;
    void add(const Vec3& a, const Vec3& b) { list.emplace_back(a, b); }
    void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
        add(a, b);
        add(b, c);
        add(c, d);
        add(d, a);
    }
    Box box() const {
        Box b;
        for (auto& [p, q] : list) {
            b.add(p);
            b.add(q);
        }
        return b;
    }
    vtkSmartPointer<vtkActor> actor(const Vec3& color, double width) const {
        auto points = vtkSmartPointer<vtkPoints>::New();
        auto lines = vtkSmartPointer<vtkCellArray>::New();
        for (auto& [p, q] : list) {
            vtkIdType ids[2] = {points->InsertNextPoint(p.x, p.y, p.z),
                                points->InsertNextPoint(q.x, q.y, q.z)};
            lines->InsertNextCell(2, ids);
        }
        auto poly = vtkSmartPointer<vtkPolyData>::New();
        poly->SetPoints(points);
        poly->SetLines(lines);
        auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
        mapper->SetInputData(poly);
        auto actor = vtkSmartPointer<vtkActor>::New();
        actor->SetMapper(mapper);
        actor->GetProperty()->SetColor(color.x, color.y, color.z);
        actor->GetProperty()->SetLineWidth(float(width));
        actor->GetProperty()->LightingOff();
        return actor;
    }
};

vtkSmartPointer<vtkActor> pointActor(const Vec3& p, const Vec3& color, double size) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->InsertNextPoint(p.x, p.y, p.z);
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    vtkIdType id = 0;
    verts->InsertNextCell(1, &id);
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetVerts(verts);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(poly);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(color.x, color.y, color.z);
    actor->GetProperty()->SetPointSize(float(size));
    actor->GetProperty()->RenderPointsAsSpheresOn();
    actor->GetProperty()->LightingOff();
    return actor;
}

// `s` with line breaks put at spaces so that no line is wider than `widthPx` in `prop`'s font
// (a word wider than that stays whole on its line).
std::string wrapToWidth(const std::string& s, vtkTextProperty* prop, int widthPx) {
    vtkTextRenderer* renderer = vtkTextRenderer::GetInstance();
    if (!renderer || widthPx <= 0)
        return s;
    const auto width = [&](const std::string& line) {
        int box[4] = {0, 0, 0, 0};
        return renderer->GetBoundingBox(prop, line, box, 72) ? box[1] - box[0] : 0;
    };
    std::string out;
    std::istringstream lines(s);
    std::string line;
    bool firstLine = true;
    while (std::getline(lines, line)) {
        if (!firstLine)
            out += "\n";
        firstLine = false;
        std::string current;
        size_t at = 0;
        while (at <= line.size()) {
            const size_t space = std::min(line.find(' ', at), line.size());
            const std::string word = line.substr(at, space - at);
            const std::string candidate = current.empty() ? word : current + " " + word;
            if (!current.empty() && !word.empty() && width(candidate) > widthPx) {
                out += current + "\n";
                current = word;
            } else {
                current = candidate;
            }
            at = space + 1;
        }
        out += current;
    }
    return out;
}

vtkSmartPointer<vtkTextActor> text(const std::string& s, double x, double y, int size,
                                   const Vec3& color, bool bold, bool top, bool right = false,
                                   int widthPx = 0) {
    auto actor = vtkSmartPointer<vtkTextActor>::New();
    auto* prop = actor->GetTextProperty();
    prop->SetFontSize(size);
    prop->SetBold(bold);
    actor->SetInput(wrapToWidth(s, prop, widthPx).c_str());
    prop->SetColor(color.x, color.y, color.z);
    prop->SetShadow(1);
    if (right)
        prop->SetJustificationToRight();
    else
        prop->SetJustificationToLeft();
    if (top)
        prop->SetVerticalJustificationToTop();
    else
        prop->SetVerticalJustificationToBottom();
    actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    actor->SetPosition(x, y);
    return actor;
}

/// RGB in [0, 1] (any number of tuples, 3 components) → uint8 RGB for direct colouring.
vtkSmartPointer<vtkUnsignedCharArray> rgb8(vtkDataArray* colors) {
    auto out = vtkSmartPointer<vtkUnsignedCharArray>::New();
    out->SetName("rf_rgb8");
    out->SetNumberOfComponents(3);
    out->SetNumberOfTuples(colors->GetNumberOfTuples());
    for (vtkIdType i = 0; i < colors->GetNumberOfTuples(); ++i)
        for (int c = 0; c < 3; ++c) {
            double v = colors->GetComponent(i, c);
            v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
            out->SetComponent(i, c, std::round(v * 255.0));
        }
    return out;
}

vtkDataArray* rgbArray(vtkDataSetAttributes* attributes, const char* name) {
    auto* array = attributes->GetArray(name);
    return array && array->GetNumberOfComponents() == 3 ? array : nullptr;
}

Vec3 transformPoint3(const Mat4& m, const Vec3& p) {
    Vec4 q = m * Vec4(p, 1.0);
    return Vec3(q) / q.w;
}

/// The frustum in camera space, cut at depth `cutDepth` (distance along −z) when the far
/// plane is beyond it. Returns the caption.
std::string frustumSegments(const CameraInfo& info, double cutDepth, const Mat4& toSpace,
                            Segments& solid, Segments& dim) {
    auto c = frustumCornersCamera(info);
    double nearDepth = -c[0].z, farDepth = -c[4].z;
    bool cut = cutDepth < farDepth && cutDepth > nearDepth;
    std::vector<Vec3> far(4);
    for (int i = 0; i < 4; ++i) {
        far[size_t(i)] = c[size_t(i) + 4];
        if (cut) {
            double t = (cutDepth - nearDepth) / (farDepth - nearDepth);
            far[size_t(i)] = c[size_t(i)] + (c[size_t(i) + 4] - c[size_t(i)]) * t;
        }
    }
    auto to = [&](const Vec3& p) { return transformPoint3(toSpace, p); };
    solid.quad(to(c[0]), to(c[1]), to(c[2]), to(c[3]));
    for (int i = 0; i < 4; ++i)
        solid.add(to(c[size_t(i)]), to(far[size_t(i)]));
    (cut ? dim : solid).quad(to(far[0]), to(far[1]), to(far[2]), to(far[3]));
    if (!info.orthographic)
        for (int i = 0; i < 4; ++i)
            solid.add(to(Vec3(0.0)), to(c[size_t(i)]));
    std::string caption = "yellow: view frustum, near " + num(nearDepth);
    caption += cut ? ", cut at " + num(cutDepth) + " (far " + num(farDepth) + ")"
                   : ", far " + num(farDepth);
    return caption;
}

/// Largest depth (−z in camera space) of the data's points, seen through `cameraFromData`.
double maxDepth(vtkPolyData* poly, const Mat4& cameraFromData) {
    double depth = 0;
    for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
        double p[3];
        poly->GetPoint(i, p);
        Vec3 q = transformPoint3(cameraFromData, Vec3(p[0], p[1], p[2]));
        if (std::isfinite(q.z))
            depth = std::max(depth, -q.z);
    }
    return depth;
}

/// The clip volume −w ≤ x,y,z ≤ w drawn as the truncated pyramid it is in (x, y, z) for the
/// data's range of w: at each w it is the square |x|, |y| ≤ w at depth z = a·w + b, where
/// z_clip = a·w + b holds for every point of a projective camera (both are affine in z_camera).
/// a, b come from the camera when known, else from a least-squares fit over the data.
std::string clipVolumeSegments(vtkPolyData* poly, const std::optional<CameraInfo>& camera,
                               Segments& out) {
    auto* wArray = poly->GetPointData()->GetArray("w");
    vtkIdType n = poly->GetNumberOfPoints();
    if (!wArray || n == 0)
        return "";
    double wMin = 1e300, wMax = -1e300, sw = 0, sz = 0, sww = 0, swz = 0;
    int count = 0;
    for (vtkIdType i = 0; i < n; ++i) {
        double w = wArray->GetTuple1(i), p[3];
        poly->GetPoint(i, p);
        if (!std::isfinite(w) || !std::isfinite(p[2]))
            continue;
        wMin = std::min(wMin, w);
        wMax = std::max(wMax, w);
        sw += w, sz += p[2], sww += w * w, swz += w * p[2];
        ++count;
    }
    if (count == 0)
        return "";
    if (wMax - wMin <= 1e-9 * std::max(1.0, std::abs(wMax))) {
        double w = wMax;
        Vec3 lo(-w), hi(w);
        out.quad({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z});
        out.quad({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});
        for (auto xy : {Vec2(lo.x, lo.y), Vec2(hi.x, lo.y), Vec2(hi.x, hi.y), Vec2(lo.x, hi.y)})
            out.add({xy.x, xy.y, lo.z}, {xy.x, xy.y, hi.z});
        return "cyan: clip volume -w <= x,y,z <= w (w = " + num(w) + ")";
    }
    double a, b;
    if (camera) {
        // Two camera-space points on the axis give two (w, z_clip) pairs.
        Vec4 p1 = camera->clipFromCamera * Vec4(0, 0, -1, 1);
        Vec4 p2 = camera->clipFromCamera * Vec4(0, 0, -2, 1);
        a = (p2.z - p1.z) / (p2.w - p1.w);
        b = p1.z - a * p1.w;
    } else {
        double denom = count * sww - sw * sw;
        a = (count * swz - sw * sz) / denom;
        b = (sz - a * sw) / count;
    }
    // Where the near (z = −w) and far (z = w) faces meet the line z = a·w + b.
    double wNear = std::abs(a + 1) > 1e-12 ? -b / (a + 1) : wMin;
    double wFar = std::abs(1 - a) > 1e-12 ? b / (1 - a) : wMax;
    double lo = std::max(wMin, std::min(wNear, wFar)), hi = std::min(wMax, std::max(wNear, wFar));
    if (!(lo < hi))
        lo = wMin, hi = wMax;
    auto square = [&](double w, Vec3* c) {
        double z = a * w + b;
        c[0] = {-w, -w, z}, c[1] = {w, -w, z}, c[2] = {w, w, z}, c[3] = {-w, w, z};
    };
    Vec3 c0[4], c1[4];
    square(lo, c0);
    square(hi, c1);
    out.quad(c0[0], c0[1], c0[2], c0[3]);
    out.quad(c1[0], c1[1], c1[2], c1[3]);
    for (int i = 0; i < 4; ++i)
        out.add(c0[i], c1[i]);
    return "cyan: -w <= x,y,z <= w for w in [" + num(lo) + ", " + num(hi) + "]";
}

/// Axes that read at a glance in a small panel: the three edges of the data's bounding box
/// from its lowest corner, x red, y green, z blue, each labelled with its name and the
/// coordinate it reaches, and the corner labelled with its coordinates.
void addAxes(vtkRenderer* renderer, const Box& box, Space space, int fontPx) {
    std::string suffix = space == Space::Clip     ? "_clip"
                         : space == Space::Ndc    ? "_ndc"
                         : space == Space::Camera ? "_cam"
                                                  : "";
    bool screen = space == Space::Screen;
    const char* names[3] = {"x", "y", screen ? "depth" : "z"};
    const Vec3 colors[3] = {{0.95, 0.38, 0.33}, {0.45, 0.85, 0.42}, {0.42, 0.62, 1.0}};
    Vec3 size = box.hi - box.lo;
    double scale = std::max({size.x, size.y, size.z, 1e-12});
    // Which way each axis runs on the screen, so its label sits beyond its end and the corner
    // label on the side away from the axes (the camera is already placed).
    auto toDisplay = [&](const Vec3& p) {
        renderer->SetWorldPoint(p.x, p.y, p.z, 1.0);
        renderer->WorldToDisplay();
        double d[3];
        renderer->GetDisplayPoint(d);
        return Vec2(d[0], d[1]);
    };
    auto label = [&](const std::string& s, const Vec3& at, const Vec3& color, Vec2 away) {
        auto t = vtkSmartPointer<vtkBillboardTextActor3D>::New();
        t->SetInput(s.c_str());
        t->SetPosition(at.x, at.y, at.z);
        auto* prop = t->GetTextProperty();
        prop->SetFontSize(fontPx);
        prop->SetColor(color.x, color.y, color.z);
        prop->SetBold(true);
        prop->SetShadow(1);
        if (away.x < 0)
            prop->SetJustificationToRight();
        else
            prop->SetJustificationToLeft();
        t->SetDisplayOffset(away.x < 0 ? -4 : 4, away.y < 0 ? -fontPx - 2 : 2);
        renderer->AddActor(t);
    };
    Vec2 origin = toDisplay(box.lo), sum(0.0);
    for (int axis = 0; axis < (screen ? 2 : 3); ++axis) {
        if (size[axis] < 1e-9 * scale)
            continue;
        Vec3 end = box.lo;
        end[axis] = box.hi[axis];
        Segments s;
        s.add(box.lo, end);
        renderer->AddActor(s.actor(colors[axis], 2.0));
        Vec2 dir = toDisplay(end) - origin;
        sum += glm::length(dir) > 0 ? glm::normalize(dir) : Vec2(0.0);
        label(std::string(names[axis]) + (screen ? "" : suffix), end, colors[axis], dir);
    }
    (void)sum;
}

/// "x -1.4 .. 1.4   y ...": the data's extent, for the panel's bottom lines.
std::string extentText(const Box& box, Space space) {
    bool screen = space == Space::Screen;
    const char* names[3] = {"x", "y", screen ? "depth" : "z"};
    std::string out = "extent: ";
    for (int axis = 0; axis < 3; ++axis)
        out += std::string(axis ? "   " : "") + names[axis] + " " + num(box.lo[axis]) + " .. " +
               num(box.hi[axis]);
    return out;
}

/// Puts the renderer's camera at `direction` from the centre of `box`, framing it.
void frame(vtkRenderer* renderer, const Box& box, const Vec3& direction, const Vec3& up,
           bool parallel, double zoom) {
    auto* cam = renderer->GetActiveCamera();
    Vec3 center = (box.lo + box.hi) * 0.5;
    Vec3 d = glm::normalize(direction);
    cam->SetFocalPoint(center.x, center.y, center.z);
    cam->SetPosition(center.x + d.x, center.y + d.y, center.z + d.z);
    cam->SetViewUp(up.x, up.y, up.z);
    cam->SetParallelProjection(parallel);
    auto b = box.vtk();
    renderer->ResetCamera(b.data());
    cam->Zoom(zoom);
    renderer->ResetCameraClippingRange(b.data());
}

std::string kindLine(vtkPolyData* poly, const std::string& kind) {
    if (kind == "mesh")
        return std::to_string(poly->GetNumberOfPolys()) + " triangles";
    if (kind == "lines")
        return std::to_string(poly->GetNumberOfLines()) + " segments";
    if (kind == "points")
        return std::to_string(poly->GetNumberOfVerts()) + " points";
    if (kind == "camera")
        return "frustum";
    return std::to_string(poly->GetNumberOfPoints()) + " points";
}

struct PanelPixels {
    int width, height, font;
};

std::string buildGeometry(vtkRenderer* renderer, const Panel& panel, vtkPolyData* input,
                          const PanelPixels& px) {
    std::string kind = fieldString(input, "rf_kind");
    Space space = kind == "camera" ? Space::World : spaceOf(input);
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->ShallowCopy(input);
    // Normals stay in camera space after the projection: in clip and NDC space VTK shades the
    // facets itself; in screen space (viewed head-on) the camera-space normals shade correctly.
    if (space == Space::Clip || space == Space::Ndc)
        poly->GetPointData()->SetNormals(nullptr);
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(poly);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    auto* property = actor->GetProperty();

    // The pipeline's own colours when it has them (shown unlit: exactly what it computed).
    vtkDataArray* colors = nullptr;
    bool perCell = false;
    for (const char* name : {"colors", "color"})
        if (!colors && (colors = rgbArray(poly->GetPointData(), name)))
            perCell = false;
    for (const char* name : {"face_color", "color"})
        if (!colors && (colors = rgbArray(poly->GetCellData(), name)))
            perCell = true;
    if (colors && kind != "camera") {
        auto array = rgb8(colors);
        (perCell ? static_cast<vtkDataSetAttributes*>(poly->GetCellData())
                 : static_cast<vtkDataSetAttributes*>(poly->GetPointData()))
            ->AddArray(array);
        mapper->ScalarVisibilityOn();
        mapper->SetColorModeToDirectScalars();
        if (perCell)
            mapper->SetScalarModeToUseCellFieldData();
        else
            mapper->SetScalarModeToUsePointFieldData();
        mapper->SelectColorArray("rf_rgb8");
        property->SetAmbient(1.0);
        property->SetDiffuse(0.0);
        property->SetSpecular(0.0);
    } else if (space == Space::Screen && rgbArray(poly->GetPointData(), "normals")) {
        // Head-on in screen space every facet faces the viewer: shade by the camera-space
        // normals the mesh still carries (|n_z| is how much a surface faces the eye).
        auto* normals = rgbArray(poly->GetPointData(), "normals");
        auto shade = vtkSmartPointer<vtkUnsignedCharArray>::New();
        shade->SetName("rf_rgb8");
        shade->SetNumberOfComponents(3);
        shade->SetNumberOfTuples(normals->GetNumberOfTuples());
        const Vec3 base(0.78, 0.80, 0.86);
        for (vtkIdType i = 0; i < normals->GetNumberOfTuples(); ++i) {
            double nv[3];
            normals->GetTuple(i, nv);
            double len = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
            double facing = len > 0 && std::isfinite(len) ? std::abs(nv[2]) / len : 0.0;
            for (int c = 0; c < 3; ++c)
                shade->SetComponent(i, c, std::round(255.0 * base[c] * (0.2 + 0.8 * facing)));
        }
        poly->GetPointData()->AddArray(shade);
        mapper->ScalarVisibilityOn();
        mapper->SetColorModeToDirectScalars();
        mapper->SetScalarModeToUsePointFieldData();
        mapper->SelectColorArray("rf_rgb8");
        property->SetAmbient(1.0);
        property->SetDiffuse(0.0);
        property->SetSpecular(0.0);
    } else {
        mapper->ScalarVisibilityOff();
        if (kind == "camera")
            property->SetColor(kFrustumColor.x, kFrustumColor.y, kFrustumColor.z);
        else
            property->SetColor(0.78, 0.80, 0.86);
    }
    if (kind == "mesh")
        property->BackfaceCullingOff();
    property->SetLineWidth(kind == "camera" ? 1.5f : 2.5f);
    property->SetPointSize(6.0f);
    renderer->AddActor(actor);

    Box dataBox;
    double b[6];
    poly->GetBounds(b);
    if (poly->GetNumberOfPoints() > 0) {
        dataBox.add(Vec3(b[0], b[2], b[4]));
        dataBox.add(Vec3(b[1], b[3], b[5]));
    }
    Box all = dataBox;
    std::string caption;
    Segments solid, dim;
    auto camera = panel.camera;
    if (!camera)
        camera = cameraInfoOf(input);
    if (kind == "camera" && camera) {
        // The frustum alone: the file holds it from near to far.
        caption = "yellow: view frustum from the eye (dot)";
        Mat4 worldFromCamera = glm::inverse(camera->cameraFromWorld);
        renderer->AddActor(
            pointActor(transformPoint3(worldFromCamera, Vec3(0.0)), kFrustumColor, 10));
    } else if ((space == Space::World || space == Space::Camera) && camera && kind != "camera") {
        Mat4 cameraFromData = space == Space::World ? camera->cameraFromWorld : Mat4(1.0);
        Mat4 dataFromCamera = glm::inverse(cameraFromData);
        double cut = std::max(maxDepth(poly, cameraFromData), 1e-6) * 1.08;
        caption = frustumSegments(*camera, cut, dataFromCamera, solid, dim);
        renderer->AddActor(
            pointActor(transformPoint3(dataFromCamera, Vec3(0.0)), kFrustumColor, 10));
        caption += "; dot: eye";
    } else if (space == Space::Camera) {
        // No camera known: the eye at the origin and the view direction −z.
        double depth = std::max(-dataBox.lo.z, 1.0);
        solid.add(Vec3(0.0), Vec3(0, 0, -depth));
        renderer->AddActor(pointActor(Vec3(0.0), kFrustumColor, 10));
        caption = "yellow: eye at the origin, looking down -z";
    } else if (space == Space::Clip) {
        caption = clipVolumeSegments(poly, camera, solid);
    } else if (space == Space::Ndc) {
        Segments& s = solid;
        s.quad({-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1});
        s.quad({-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1});
        for (auto xy : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)})
            s.add({xy.x, xy.y, -1}, {xy.x, xy.y, 1});
        caption = "cyan: canonical volume [-1, 1]^3";
    } else if (space == Space::Screen) {
        int w = panel.viewportWidth, h = panel.viewportHeight;
        if (camera && camera->width > 0)
            w = camera->width, h = camera->height;
        if (w > 0 && h > 0) {
            solid.quad({0, 0, 0}, {double(w), 0, 0}, {double(w), double(h), 0}, {0, double(h), 0});
            caption = "cyan: viewport " + std::to_string(w) + " x " + std::to_string(h) +
                      " px, row 0 at the top";
        }
    }
    bool frustumColors = space == Space::World || space == Space::Camera || kind == "camera";
    Vec3 decoColor = frustumColors ? kFrustumColor : kVolumeColor;
    if (!solid.list.empty())
        renderer->AddActor(solid.actor(decoColor, 1.5));
    if (!dim.list.empty())
        renderer->AddActor(dim.actor(decoColor * 0.55, 1.0));
    all.add(solid.box());
    all.add(dim.box());
    if (!all.valid())
        all.add(Vec3(0.0));

    if (space == Space::Screen) {
        frame(renderer, all, Vec3(0, 0, -1), Vec3(0, -1, 0), true, 0.8);
    } else {
        Vec3 direction = space == Space::Camera ? Vec3(1.4, 0.8, 0.7)
                         : space == Space::Clip ? Vec3(-1.4, 0.8, -0.7)
                                                : Vec3(1.0, 0.7, 1.5);
        frame(renderer, all, direction, Vec3(0, 1, 0), false, 0.8);
    }
    if (dataBox.valid()) {
        addAxes(renderer, dataBox, space, std::max(9, px.font - 3));
        caption = caption.empty() ? extentText(dataBox, space)
                                  : extentText(dataBox, space) + "\n" + caption;
    }
    return caption;
}

/// An 8-bit RGB picture of one framebuffer plane, and the depth lookup table when asked.
vtkSmartPointer<vtkImageData> planeImage(vtkImageData* fb, Plane plane,
                                         vtkSmartPointer<vtkLookupTable>* depthTable,
                                         std::string& caption) {
    int dims[3];
    fb->GetDimensions(dims);
    vtkIdType n = vtkIdType(dims[0]) * dims[1];
    auto out = vtkSmartPointer<vtkImageData>::New();
    out->SetDimensions(dims[0], dims[1], 1);
    auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(n);
    rgb->FillValue(0);
    auto* pd = fb->GetPointData();
    auto* ids = pd->GetArray("primitive_id");
    if (auto* rgba = pd->GetArray("rgba")) {
        for (vtkIdType i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c)
                rgb->SetComponent(i, c, rgba->GetComponent(i, c));
    } else if (plane == Plane::Color) {
        if (auto* color = pd->GetArray("color"))
            for (vtkIdType i = 0; i < n; ++i)
                for (int c = 0; c < 3; ++c)
                    rgb->SetComponent(
                        i, c, std::round(std::clamp(color->GetComponent(i, c), 0.0, 1.0) * 255.0));
    } else if (plane == Plane::Depth) {
        auto* depth = pd->GetArray("depth");
        double lo = 1e300, hi = -1e300;
        auto drawn = [&](vtkIdType i) {
            return ids ? ids->GetTuple1(i) >= 0 : depth->GetTuple1(i) < 1.0;
        };
        for (vtkIdType i = 0; depth && i < n; ++i)
            if (drawn(i)) {
                lo = std::min(lo, depth->GetTuple1(i));
                hi = std::max(hi, depth->GetTuple1(i));
            }
        if (!(lo <= hi))
            lo = 0, hi = 1;
        if (hi - lo < 1e-9) {
            // One depth everywhere (2-D lines, a flat quad facing the eye): no scale to show.
            for (vtkIdType i = 0; depth && i < n; ++i)
                if (drawn(i))
                    for (int k = 0; k < 3; ++k)
                        rgb->SetComponent(i, k, 230);
            caption = "every drawn pixel has depth " + num(lo);
            out->GetPointData()->SetScalars(rgb);
            return out;
        }
        auto lut = vtkSmartPointer<vtkLookupTable>::New();
        lut->SetTableRange(lo, hi);
        lut->SetHueRange(0.0, 0.66); // near red, far blue
        lut->SetSaturationRange(0.85, 0.85);
        lut->SetValueRange(1.0, 0.9);
        lut->Build();
        for (vtkIdType i = 0; depth && i < n; ++i) {
            if (!drawn(i))
                continue;
            double c[3];
            lut->GetColor(depth->GetTuple1(i), c);
            for (int k = 0; k < 3; ++k)
                rgb->SetComponent(i, k, std::round(c[k] * 255.0));
        }
        if (depthTable)
            *depthTable = lut;
        caption = "depth of drawn pixels, stretched over [" + num(lo) + ", " + num(hi) + "]";
    } else if (ids) {
        int32_t maxId = -1;
        for (vtkIdType i = 0; i < n; ++i) {
            int32_t id = int32_t(ids->GetTuple1(i));
            maxId = std::max(maxId, id);
            if (id < 0)
                continue;
            Vec3f c = idColor(id);
            for (int k = 0; k < 3; ++k)
                rgb->SetComponent(i, k, std::round(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
        }
        caption = "a colour per face id (0 .. " + std::to_string(maxId) + "), black: empty";
    }
    out->GetPointData()->SetScalars(rgb);
    return out;
}

std::string buildImage(vtkRenderer* renderer, const Panel& panel, vtkImageData* input,
                       const PanelPixels& px) {
    vtkSmartPointer<vtkLookupTable> depthTable;
    std::string caption;
    auto picture = planeImage(input, panel.plane, &depthTable, caption);
    auto actor = vtkSmartPointer<vtkImageActor>::New();
    actor->GetMapper()->SetInputData(picture);
    actor->InterpolateOff();
    renderer->AddActor(actor);
    int dims[3];
    input->GetDimensions(dims);
    Box box;
    box.add(Vec3(0, 0, 0));
    box.add(Vec3(dims[0] - 1, dims[1] - 1, 0));
    auto* cam = renderer->GetActiveCamera();
    Vec3 center = (box.lo + box.hi) * 0.5;
    cam->SetFocalPoint(center.x, center.y, 0);
    cam->SetPosition(center.x, center.y, 1000);
    cam->SetViewUp(0, 1, 0);
    cam->ParallelProjectionOn();
    // Leave room for the title above and the caption below; the depth bar on the right.
    double usableW = px.width * (depthTable ? 0.7 : 0.96), usableH = px.height * 0.72;
    double scale = 0.5 * std::max(double(dims[1]), double(dims[0]) * usableH / usableW) *
                   (px.height / usableH);
    cam->SetParallelScale(scale);
    if (depthTable) {
        // Shift the picture left so the colour bar has the right edge.
        // The picture's centre at 40 % of the panel's width (world units per pixel: 2·scale/H).
        double shift = (0.5 - 0.4) * px.width * (2 * scale / px.height);
        cam->SetFocalPoint(center.x + shift, center.y, 0);
        cam->SetPosition(center.x + shift, center.y, 1000);
        auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
        bar->SetLookupTable(depthTable);
        bar->SetTitle("");
        bar->SetNumberOfLabels(5);
        bar->SetLabelFormat("%.4g");
        bar->SetBarRatio(0.3);
        bar->UnconstrainedFontSizeOn();
        bar->GetTitleTextProperty()->SetFontSize(std::max(9, px.font - 3));
        bar->GetLabelTextProperty()->SetFontSize(std::max(10, px.font - 2));
        bar->GetTitleTextProperty()->SetColor(kDimText.x, kDimText.y, kDimText.z);
        bar->GetLabelTextProperty()->SetColor(kDimText.x, kDimText.y, kDimText.z);
        bar->GetTitleTextProperty()->ShadowOff();
        bar->GetLabelTextProperty()->ShadowOff();
        bar->GetTitleTextProperty()->ItalicOff();
        bar->GetLabelTextProperty()->ItalicOff();
        bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
        bar->SetPosition(0.79, 0.12);
        bar->SetWidth(0.2);
        bar->SetHeight(0.68);
        renderer->AddViewProp(bar);
    }
    return caption;
}

/// Rows × columns that make the panels as large as possible in a W × H window.
std::pair<int, int> gridFor(size_t count, int width, int height) {
    int bestRows = 1;
    double best = -1;
    for (int rows = 1; rows <= int(count); ++rows) {
        int cols = int((count + size_t(rows) - 1) / size_t(rows));
        double cell = std::min(double(width) / cols, double(height) / rows);
        if (cell > best + 1e-9) {
            best = cell;
            bestRows = rows;
        }
    }
    return {bestRows, int((count + size_t(bestRows) - 1) / size_t(bestRows))};
}

int spaceRank(vtkDataObject* data) {
    std::string kind = fieldString(data, "rf_kind");
    if (kind == "framebuffer" || kind == "image")
        return 10;
    if (kind == "camera")
        return 20;
    return int(spaceOf(data));
}

vtkSmartPointer<vtkDataSet> readDataFile(const std::filesystem::path& file) {
    if (!std::filesystem::is_regular_file(file))
        throw InputError(file.string() + ": no such file");
    auto ext = file.extension();
    if (ext == ".vtp") {
        auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
        if (!reader->CanReadFile(file.c_str()))
            throw InputError(file.string() + ": not a VTK XML polydata file");
        reader->SetFileName(file.c_str());
        reader->Update();
        return reader->GetOutput();
    }
    if (ext == ".vti") {
        auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
        if (!reader->CanReadFile(file.c_str()))
            throw InputError(file.string() + ": not a VTK XML image data file");
        reader->SetFileName(file.c_str());
        reader->Update();
        return reader->GetOutput();
    }
    throw InputError(file.string() +
                     ": unknown file type (expected .vtp, .vti, .pvd or a run folder)");
}

std::vector<std::filesystem::path> filesOfPvd(const std::filesystem::path& pvd) {
    vtkSmartPointer<vtkXMLDataElement> root;
    root.TakeReference(vtkXMLUtilities::ReadElementFromFile(pvd.c_str()));
    if (!root || std::string(root->GetName()) != "VTKFile")
        throw InputError(pvd.string() + ": not a ParaView collection (.pvd)");
    std::vector<std::filesystem::path> files;
    auto* collection = root->FindNestedElementWithName("Collection");
    for (int i = 0; collection && i < collection->GetNumberOfNestedElements(); ++i) {
        auto* e = collection->GetNestedElement(i);
        if (const char* f = e->GetAttribute("file"))
            files.push_back(pvd.parent_path() / f);
    }
    if (files.empty())
        throw InputError(pvd.string() + ": the collection lists no data sets");
    return files;
}

} // namespace

std::pair<int, int> parseSize(const std::string& text) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
        w < 64 || h < 64 || w > 16384 || h > 16384)
        throw InputError("--size: expected WxH with each in [64, 16384] (e.g. 1600x500), got \"" +
                         text + "\"");
    return {w, h};
}

bool haveDisplay() {
    const char* display = std::getenv("DISPLAY");
    return display && *display;
}

std::vector<Panel> panelsFor(vtkSmartPointer<vtkDataSet> data, const std::string& title,
                             bool colorAndDepthOnly) {
    std::vector<Panel> panels;
    auto panelOf = [&](std::string subtitle, Plane plane) {
        Panel p;
        p.title = title;
        p.subtitle = std::move(subtitle);
        p.data = data;
        p.plane = plane;
        return p;
    };
    std::string kind = fieldString(data, "rf_kind");
    if (auto* image = vtkImageData::SafeDownCast(data)) {
        int dims[3];
        image->GetDimensions(dims);
        std::string size = std::to_string(dims[0]) + " x " + std::to_string(dims[1]);
        if (kind == "image" || !image->GetPointData()->GetArray("depth")) {
            panels.push_back(panelOf("image " + size, Plane::Color));
            return panels;
        }
        panels.push_back(panelOf("framebuffer " + size + ": colour", Plane::Color));
        panels.push_back(panelOf("framebuffer " + size + ": depth", Plane::Depth));
        if (!colorAndDepthOnly)
            panels.push_back(panelOf("framebuffer " + size + ": primitive id", Plane::PrimitiveId));
        return panels;
    }
    auto* poly = vtkPolyData::SafeDownCast(data);
    std::string spaceText = kind == "camera" ? "world" : spaceName(spaceOf(data));
    panels.push_back(panelOf(spaceText + " space: " + kindLine(poly, kind), Plane::Color));
    return panels;
}

std::vector<Panel> panelsFromPath(const std::filesystem::path& path) {
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(path)) {
        if (std::filesystem::is_regular_file(path / "run.pvd")) {
            files = filesOfPvd(path / "run.pvd");
        } else {
            for (auto& e : std::filesystem::recursive_directory_iterator(path))
                if (e.is_regular_file() &&
                    (e.path().extension() == ".vtp" || e.path().extension() == ".vti"))
                    files.push_back(e.path());
            std::sort(files.begin(), files.end());
            if (files.empty())
                throw InputError(path.string() +
                                 ": no run.pvd and no .vtp or .vti files in this folder (run "
                                 "with --probe NODE.PORT or a sink.vtk node to make them)");
        }
    } else if (path.extension() == ".pvd") {
        if (!std::filesystem::is_regular_file(path))
            throw InputError(path.string() + ": no such file");
        files = filesOfPvd(path);
    } else {
        files = {path};
    }

    struct Item {
        vtkSmartPointer<vtkDataSet> data;
        std::string title;
    };
    std::vector<Item> items, cameras;
    for (auto& f : files) {
        auto data = readDataFile(f);
        std::string name = fieldString(data, "rf_name");
        Item item{data, name.empty() ? f.stem().string() : name};
        (fieldString(data, "rf_kind") == "camera" ? cameras : items).push_back(item);
    }
    // The frustum is drawn in the world and camera space panels; without one, each camera
    // probe is a panel of its own, so the folder's camera is not lost.
    const bool frustumShown = std::any_of(items.begin(), items.end(), [](const Item& item) {
        const int rank = spaceRank(item.data);
        return rank == int(Space::World) || rank == int(Space::Camera);
    });
    if (!frustumShown)
        items.insert(items.end(), cameras.begin(), cameras.end());
    std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
        return spaceRank(a.data) < spaceRank(b.data);
    });
    std::optional<CameraInfo> camera;
    if (!cameras.empty())
        camera = cameraInfoOf(cameras.front().data);
    int vpW = 0, vpH = 0;
    for (auto& item : items)
        if (auto* image = vtkImageData::SafeDownCast(item.data)) {
            int dims[3];
            image->GetDimensions(dims);
            vpW = dims[0], vpH = dims[1];
        }
    std::vector<Panel> panels;
    for (auto& item : items)
        for (auto& panel : panelsFor(item.data, item.title, items.size() > 1)) {
            if (!panel.camera)
                panel.camera = cameraInfoOf(item.data) ? cameraInfoOf(item.data) : camera;
            panel.viewportWidth = vpW;
            panel.viewportHeight = vpH;
            panels.push_back(panel);
        }
    return panels;
}

void showPanels(const std::vector<Panel>& panels, const WindowOptions& options) {
    auto window = vtkSmartPointer<vtkRenderWindow>::New();
    window->SetSize(options.width, options.height);
    window->SetWindowName(options.title.c_str());
    window->SetMultiSamples(4);
    bool offscreen = !options.screenshot.empty();
    if (offscreen)
        window->SetOffScreenRendering(1);

    auto background = vtkSmartPointer<vtkRenderer>::New();
    background->SetViewport(0, 0, 1, 1);
    background->SetBackground(0.04, 0.04, 0.05);
    background->InteractiveOff();
    window->AddRenderer(background);

    auto [rows, cols] = gridFor(std::max<size_t>(panels.size(), 1), options.width, options.height);
    int cellW = options.width / cols, cellH = options.height / rows;
    int font = std::clamp(std::min(cellW / 14, cellH / 18), 11, 20);
    double gapX = 2.0 / options.width, gapY = 2.0 / options.height;
    for (size_t i = 0; i < panels.size(); ++i) {
        const Panel& panel = panels[i];
        int row = int(i) / cols, col = int(i) % cols;
        auto renderer = vtkSmartPointer<vtkRenderer>::New();
        renderer->SetViewport(double(col) / cols + gapX, 1.0 - double(row + 1) / rows + gapY,
                              double(col + 1) / cols - gapX, 1.0 - double(row) / rows - gapY);
        renderer->GradientBackgroundOn();
        renderer->SetBackground(0.09, 0.10, 0.12);
        renderer->SetBackground2(0.18, 0.19, 0.23);
        window->AddRenderer(renderer);
        PanelPixels px{cellW, cellH, font};
        std::string caption;
        if (auto* image = vtkImageData::SafeDownCast(panel.data))
            caption = buildImage(renderer, panel, image, px);
        else if (auto* poly = vtkPolyData::SafeDownCast(panel.data))
            caption = buildGeometry(renderer, panel, poly, px);
        double margin = 8.0 / cellW, marginY = 6.0 / cellH;
        renderer->AddViewProp(text(panel.title, margin, 1 - marginY, font, kTextColor, true, true));
        // Subtitle and caption wrapped to the panel, not cut at its edge.
        const int textWidth = cellW - 16;
        renderer->AddViewProp(text(panel.subtitle, margin, 1 - marginY - (font + 6.0) / cellH,
                                   std::max(10, font - 4), kDimText, false, true, false,
                                   textWidth));
        if (!caption.empty())
            renderer->AddViewProp(text(caption, margin, marginY, std::max(10, font - 4), kDimText,
                                       false, false, false, textWidth));
    }

    if (offscreen) {
        window->Render();
        auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
        grab->SetInput(window);
        grab->SetInputBufferTypeToRGB();
        grab->ReadFrontBufferOff();
        grab->Update();
        auto writer = vtkSmartPointer<vtkPNGWriter>::New();
        writer->WriteToMemoryOn();
        writer->SetInputConnection(grab->GetOutputPort());
        writer->Write();
        vtkUnsignedCharArray* png = writer->GetResult();
        if (writer->GetErrorCode() != 0 || !png || png->GetNumberOfValues() == 0)
            throw RunError(options.screenshot + ": cannot encode the screenshot as PNG");
        writeFileChecked(options.screenshot,
                         std::string_view(reinterpret_cast<const char*>(png->GetPointer(0)),
                                          size_t(png->GetNumberOfValues())));
        return;
    }
    auto interactor = vtkSmartPointer<vtkRenderWindowInteractor>::New();
    auto style = vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New();
    interactor->SetInteractorStyle(style);
    interactor->SetRenderWindow(window);
    window->Render();
    interactor->Start();
}

} // namespace rf::vtk
