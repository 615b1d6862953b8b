// view and inspect with VTK.
#include "apps/VtkCommands.h"

#include "apps/VtkView.h"
#include "core/engine/Suggest.h"

#include <unistd.h>

#include <algorithm>
#include <map>
#include <ostream>
#include <set>

namespace rf::cli {

namespace {

/// Quotes an argument for a shell command line when it needs it.
std::string shellWord(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_-./=:,@") == std::string::npos)
        return s;
    std::string out = "'";
    for (char c : s)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

/// Without an X display VTK cannot open a window (this VTK renders through X only, even
/// off-screen): say how to run the same command under a virtual X server.
int noDisplay(const std::string& verb, const std::string& args, const WindowArgs& window,
              std::ostream& err) {
    std::string shot = window.screenshot.empty() ? "out/" + verb + ".png" : window.screenshot;
    err << "error: rasterflow " << verb << " opens a VTK window and needs an X display, but "
        << "DISPLAY is not set.\n"
        << "  Headless, run it under a virtual X server and save a picture instead:\n"
        << "    xvfb-run -a rasterflow " << verb << " " << args << " --screenshot "
        << shellWord(shot) << (window.size.empty() ? "" : " --size " + window.size) << "\n";
    return 2;
}

vtk::WindowOptions windowOptions(const WindowArgs& args, int defaultW, int defaultH,
                                 const std::string& title) {
    vtk::WindowOptions o;
    std::tie(o.width, o.height) =
        args.size.empty() ? std::pair{defaultW, defaultH} : vtk::parseSize(args.size);
    o.screenshot = args.screenshot;
    o.title = title;
    if (!o.screenshot.empty()) {
        auto parent = std::filesystem::path(o.screenshot).parent_path();
        if (!parent.empty())
            std::filesystem::create_directories(parent);
    }
    return o;
}

/// The output port linked into `node`'s input whose type satisfies `want`, in link order.
std::vector<Endpoint> inputsOf(const Graph& graph, const std::string& node,
                               const std::map<std::string, PortType>& types,
                               bool (*want)(const PortType&)) {
    std::vector<Endpoint> out;
    for (auto& link : graph.links)
        if (link.to.node == node) {
            auto it = types.find(link.from.str());
            if (it != types.end() && want(it->second))
                out.push_back(link.from);
        }
    return out;
}

bool isGeometry(const PortType& t) { return t.isGeometry(); }
bool isCamera(const PortType& t) { return t.kind == PayloadKind::Camera; }

struct InspectPlan {
    std::vector<Endpoint> geometry; ///< one per space, along the pipeline
    std::optional<Endpoint> framebuffer;
    std::optional<Endpoint> camera;
    std::string sink;               ///< the sink whose branch is shown ("" when none)
    std::vector<std::string> sinks; ///< every sink of the graph, in pipeline order
};

/// The main chain: from the framebuffer a sink reads (`sink`, else the last such sink, else
/// the last framebuffer, else the last geometry output) back up through the geometry inputs;
/// the last port of each space on it. Throws InputError when `sink` is not a sink of the graph.
InspectPlan planInspection(const Graph& graph, const Registry& registry, const std::string& sink) {
    auto types = resolveOutputTypes(graph, registry);
    auto order = topologicalOrder(graph);
    std::map<std::string, int> rank;
    for (size_t i = 0; i < order.size(); ++i)
        rank[graph.nodes[size_t(order[i])].id] = int(i);
    auto later = [&](const Endpoint& a, const Endpoint& b) { return rank[a.node] > rank[b.node]; };

    InspectPlan plan;
    std::vector<Endpoint> framebuffers, geometry;
    for (auto& [port, type] : types) {
        auto dot = port.find('.');
        Endpoint e{port.substr(0, dot), port.substr(dot + 1)};
        if (type.kind == PayloadKind::Framebuffer)
            framebuffers.push_back(e);
        if (type.isGeometry())
            geometry.push_back(e);
    }
    for (int i : order)
        if (const NodeDecl* decl = registry.find(graph.nodes[size_t(i)].type); decl && decl->sink)
            plan.sinks.push_back(graph.nodes[size_t(i)].id);
    if (!sink.empty() &&
        std::find(plan.sinks.begin(), plan.sinks.end(), sink) == plan.sinks.end()) {
        std::string list;
        for (auto& s : plan.sinks)
            list += (list.empty() ? "" : ", ") + s;
        throw InputError(graph.file + ": --sink " + sink + ": no such sink" +
                         didYouMean(sink, plan.sinks) +
                         "; the graph's sinks: " + (list.empty() ? "none" : list));
    }
    std::optional<Endpoint> sinkGeometry; // what a chosen sink reads when it is no framebuffer
    for (auto& link : graph.links) {
        auto it = types.find(link.from.str());
        int to = graph.findNode(link.to.node);
        if (it == types.end() || to < 0)
            continue;
        auto* decl = registry.find(graph.nodes[size_t(to)].type);
        if (!decl || !decl->sink || (!sink.empty() && link.to.node != sink))
            continue;
        if (it->second.kind == PayloadKind::Framebuffer &&
            (!plan.framebuffer || later(link.from, *plan.framebuffer))) {
            plan.framebuffer = link.from;
            plan.sink = link.to.node;
        } else if (!sink.empty() && it->second.isGeometry()) {
            sinkGeometry = link.from;
            plan.sink = sink;
        }
    }
    if (!plan.framebuffer && !framebuffers.empty() && !sinkGeometry)
        plan.framebuffer = *std::max_element(framebuffers.begin(), framebuffers.end(),
                                             [&](auto& a, auto& b) { return later(b, a); });

    std::vector<Endpoint> chain; // downstream first
    std::string node;
    if (plan.framebuffer) {
        node = plan.framebuffer->node;
    } else if (sinkGeometry) {
        chain.push_back(*sinkGeometry);
        node = sinkGeometry->node;
    } else if (!geometry.empty()) {
        auto last = *std::max_element(geometry.begin(), geometry.end(),
                                      [&](auto& a, auto& b) { return later(b, a); });
        chain.push_back(last);
        node = last.node;
    }
    std::set<std::string> seen;
    std::vector<std::string> chainNodes;
    while (!node.empty() && seen.insert(node).second) {
        chainNodes.push_back(node);
        auto in = inputsOf(graph, node, types, isGeometry);
        if (in.empty())
            break;
        chain.push_back(in.front());
        node = in.front().node;
    }
    std::map<Space, Endpoint> bySpace;
    for (auto& e : chain)
        bySpace.try_emplace(types.at(e.str()).space, e); // the most downstream of each space
    for (auto& [space, e] : bySpace)
        plan.geometry.push_back(e);
    for (auto& n : chainNodes)
        if (auto cams = inputsOf(graph, n, types, isCamera); !cams.empty() && !plan.camera)
            plan.camera = cams.front();
    return plan;
}

/// A temporary folder removed when this goes out of scope.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        path = std::filesystem::temp_directory_path() /
               ("rasterflow-inspect-" + std::to_string(::getpid()));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

std::string countText(const Value& value) {
    if (auto* mesh = dynamic_cast<const Mesh*>(&value))
        return std::to_string(mesh->triangleCount()) + " triangles";
    if (auto* lines = dynamic_cast<const Lines*>(&value))
        return std::to_string(lines->segmentCount()) + " segments";
    if (auto* points = dynamic_cast<const Points*>(&value))
        return std::to_string(points->positions.size()) + " points";
    return "";
}

} // namespace

bool haveVtkViewer() { return true; }

int viewCommand(const ViewOptions& options, std::ostream& out, std::ostream& err) {
    auto panels = vtk::panelsFromPath(options.path);
    auto window = windowOptions(
        options, panels.size() == 1 ? 900 : int(std::min<size_t>(1800, 420 * panels.size())),
        panels.size() == 1 ? 700 : 500, "rasterflow view " + options.path);
    if (!vtk::haveDisplay())
        return noDisplay("view", shellWord(options.path), options, err);
    vtk::showPanels(panels, window);
    if (!options.screenshot.empty()) {
        out << "wrote " << options.screenshot << " (" << panels.size() << " panels:";
        std::set<std::string> named;
        for (auto& panel : panels)
            if (named.insert(panel.title).second)
                out << " " << panel.title;
        out << ")\n";
    }
    return 0;
}

int inspectCommand(const InspectOptions& options, std::ostream& out, std::ostream& err) {
    Registry registry;
    GraphOptions base = options;
    base.probes.clear();
    PreparedGraph first = prepareGraph(registry, base); // every graph error, before anything runs
    InspectPlan inspect = planInspection(first.graph, registry, options.sink);

    GraphOptions probed = options;
    for (auto& e : inspect.geometry)
        probed.probes.push_back(e.str());
    if (inspect.framebuffer)
        probed.probes.push_back(inspect.framebuffer->str());
    if (inspect.camera)
        probed.probes.push_back(inspect.camera->str());
    PreparedGraph prepared = prepareGraph(registry, probed);
    auto window = windowOptions(options, 1600, 500, "rasterflow inspect " + options.graph);
    if (!vtk::haveDisplay()) {
        std::string args = shellWord(options.graph);
        for (auto& s : options.sets)
            args += " --set " + shellWord(s);
        for (auto& s : options.swaps)
            args += " --swap " + shellWord(s);
        return noDisplay("inspect", args, options, err);
    }

    TempDir temp;
    ExecOptions exec;
    exec.outputDir = temp.path;
    RunResult result = executeGraph(prepared.graph, registry, prepared.plan, exec);

    std::optional<vtk::CameraInfo> camera;
    if (inspect.camera)
        if (auto cam =
                std::dynamic_pointer_cast<const Camera>(result.values.at(inspect.camera->str())))
            camera = vtk::cameraInfoFrom(*cam);
    std::shared_ptr<const Framebuffer> fb;
    if (inspect.framebuffer)
        fb = std::dynamic_pointer_cast<const Framebuffer>(
            result.values.at(inspect.framebuffer->str()));
    std::vector<vtk::Panel> panels;
    int step = 0;
    auto addPanels = [&](const Endpoint& e) {
        const Value& value = *result.values.at(e.str());
        auto data = vtk::dataSetFromValue(value, e.str());
        if (!data)
            return;
        for (auto& panel : vtk::panelsFor(data, e.str(), false)) {
            panel.camera = camera;
            if (camera)
                panel.viewportWidth = camera->width, panel.viewportHeight = camera->height;
            else if (fb)
                panel.viewportWidth = fb->width, panel.viewportHeight = fb->height;
            if (value.type().isGeometry()) {
                panel.title =
                    std::to_string(++step) + ". " + spaceName(value.type().space) + " space";
                panel.subtitle = e.str() + ": " + countText(value);
            } else {
                const char* what = panel.plane == vtk::Plane::Depth         ? "depth"
                                   : panel.plane == vtk::Plane::PrimitiveId ? "primitive id"
                                                                            : "colour";
                panel.title = std::to_string(++step) + ". framebuffer: " + what;
                panel.subtitle = e.str();
            }
            panels.push_back(panel);
        }
    };
    for (auto& e : inspect.geometry)
        addPanels(e);
    if (inspect.framebuffer)
        addPanels(*inspect.framebuffer);
    std::set<std::string> shown;
    for (auto& e : inspect.geometry)
        shown.insert(e.str());
    for (auto& e : {inspect.framebuffer, inspect.camera})
        if (e)
            shown.insert(e->str());
    for (auto& resolved : prepared.plan.probes) // extra --probe ports the user asked for
        if (shown.insert(resolved.str()).second)
            addPanels(resolved);
    if (panels.empty()) {
        err << "error: " << options.graph << ": no geometry or framebuffer port to show\n";
        return 2;
    }
    if (inspect.sinks.size() > 1) {
        std::string others;
        for (auto& s : inspect.sinks)
            if (s != inspect.sink)
                others += (others.empty() ? "" : ", ") + s;
        err << "note: showing the branch of sink " << inspect.sink << "; the others (" << others
            << ") with --sink NODE\n";
    }
    vtk::showPanels(panels, window);
    if (!options.screenshot.empty())
        out << "wrote " << options.screenshot << " (" << panels.size() << " panels:";
    if (!options.screenshot.empty()) {
        for (auto& e : inspect.geometry)
            out << " " << e.str();
        if (inspect.framebuffer)
            out << " " << inspect.framebuffer->str();
        out << ")\n";
    }
    return 0;
}

} // namespace rf::cli
