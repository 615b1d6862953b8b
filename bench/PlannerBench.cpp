// The planner's rules on a scene of about 1M triangles: each case runs the same graph with the
// rule (arg 0) and with --no-prune (arg 1), so the time saved is the difference.
#include "core/engine/Engine.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>

namespace {

using rf::Json;

rf::Registry& registry() {
    static rf::Registry r = [] {
        rf::Registry reg;
        rf::loadPlugin(reg, RF_BIN_DIR "/rfplugin_nodes.so");
        return reg;
    }();
    return r;
}

/// A torus of 1000 × 500 quads (1M triangles) through the whole pipeline, 960×540.
Json sceneGraph() {
    Json g = Json::parse(R"({
      "format": "rasterflow/1",
      "nodes": {
        "mesh": {"type": "source.mesh", "params": {"shape": "torus", "radii": [1, 0.4],
                 "segments": [1000, 500]}},
        "model": {"type": "transform.model", "params": {"rotate_deg": [60, 0, 20]}},
        "normals": {"type": "geometry.normals", "params": {"orient": false}},
        "lights": {"type": "scene.lights"},
        "camera": {"type": "scene.camera", "params": {"eye": [0, 0.5, 4.5], "width": 960,
                   "height": 540}},
        "lighting": {"type": "shade.lighting", "params": {"shading": "gouraud"}},
        "view": {"type": "transform.view"},
        "projection": {"type": "transform.projection"},
        "clip": {"type": "clip.homogeneous"},
        "viewport": {"type": "transform.viewport"},
        "visibility": {"type": "visibility.zbuffer"},
        "image": {"type": "sink.image"}
      },
      "links": [["mesh.mesh", "model.mesh"], ["model.mesh", "normals.mesh"],
        ["normals.mesh", "lighting.mesh"], ["lights.lights", "lighting.lights"],
        ["camera.camera", "lighting.camera"], ["lighting.mesh", "view.mesh"],
        ["camera.camera", "view.camera"], ["view.mesh", "projection.mesh"],
        ["camera.camera", "projection.camera"], ["projection.mesh", "clip.mesh"],
        ["clip.mesh", "viewport.mesh"], ["camera.camera", "viewport.camera"],
        ["viewport.mesh", "visibility.mesh"], ["camera.camera", "visibility.camera"],
        ["visibility.framebuffer", "image.image"]]
    })");
    return g;
}

/// Runs `g` once per iteration, with or without the planner's shortcuts; `stages` are the
/// nodes whose time is reported as stage_ms (the sink writes into a scratch folder).
void runGraph(benchmark::State& state, const Json& g, bool noPrune,
              const std::vector<std::string>& stages) {
    std::vector<rf::Diagnostic> diagnostics;
    rf::Graph graph = rf::parseGraph(rf::parseLocatedJson(g.dump(), "bench.json"), diagnostics);
    rf::validateGraph(graph, registry(), diagnostics);
    rf::Plan plan = rf::planGraph(graph, registry(), {}, noPrune, diagnostics);
    if (!diagnostics.empty()) {
        state.SkipWithError(diagnostics.front().str().c_str());
        return;
    }
    auto scratch = std::filesystem::temp_directory_path() / "rasterflow-planner-bench";
    std::filesystem::create_directories(scratch);
    rf::ExecOptions exec;
    exec.outputDir = scratch;
    exec.noPrune = noPrune;
    double stageMs = 0;
    for (auto _ : state) {
        rf::RunResult result = rf::executeGraph(graph, registry(), plan, exec);
        for (auto& run : result.nodes)
            if (std::find(stages.begin(), stages.end(), run.id) != stages.end())
                stageMs += rf::median(run.ms);
        benchmark::DoNotOptimize(result.values.size());
    }
    // The time of the stages the rule acts on, per run (the rest of the graph is the same).
    state.counters["stage_ms"] = benchmark::Counter(stageMs, benchmark::Counter::kAvgIterations);
    std::filesystem::remove_all(scratch);
    state.SetLabel(noPrune ? "--no-prune" : "planner on");
}

void BM_RuleAmbientOnly(benchmark::State& state) {
    Json g = sceneGraph();
    g["nodes"]["lights"]["params"]["lights"] = Json::array();
    g["nodes"]["lighting"]["params"]["shading"] = "phong";
    runGraph(state, g, state.range(0) == 1, {"normals", "lighting", "visibility"});
}

void BM_RuleClipInside(benchmark::State& state) {
    runGraph(state, sceneGraph(), state.range(0) == 1,
             {"clip"}); // the torus lies inside the view volume
}

void BM_RuleClipOutside(benchmark::State& state) {
    Json g = sceneGraph();
    g["nodes"]["model"]["params"]["translate"] = {0, 0, 10}; // behind the camera
    runGraph(state, g, state.range(0) == 1, {"clip", "viewport", "visibility"});
}

void BM_RuleUnreadNode(benchmark::State& state) {
    Json g = sceneGraph();
    g["nodes"]["spare"] = {{"type", "source.mesh"},
                           {"params", {{"shape", "icosphere"}, {"level", 8}}}};
    runGraph(state, g, state.range(0) == 1, {"spare"});
}

// Rules that live in the kernels themselves: the same graph with the material or mode that
// triggers them (arg 0) and without (arg 1).
void BM_RuleNoSpecular(benchmark::State& state) {
    Json g = sceneGraph();
    g["nodes"]["mesh"]["params"]["ks"] = state.range(0) == 0 ? Json{0, 0, 0} : Json{0.3, 0.3, 0.3};
    runGraph(state, g, false, {"lighting"});
    state.SetLabel(state.range(0) == 0 ? "ks = 0" : "ks = 0.3");
}

void BM_RuleFlatShading(benchmark::State& state) {
    Json g = sceneGraph();
    g["nodes"]["lighting"]["params"]["shading"] = state.range(0) == 0 ? "flat" : "gouraud";
    runGraph(state, g, false, {"lighting"});
    state.SetLabel(state.range(0) == 0 ? "flat: per face" : "gouraud: per vertex");
}

void BM_RuleBackFaceCulling(benchmark::State& state) {
    Json g = sceneGraph();
    g["nodes"]["visibility"]["params"]["cull_backfaces"] = state.range(0) == 0;
    runGraph(state, g, false, {"visibility"});
    state.SetLabel(state.range(0) == 0 ? "culling on" : "culling off");
}

} // namespace

BENCHMARK(BM_RuleAmbientOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RuleClipInside)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RuleClipOutside)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RuleUnreadNode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RuleNoSpecular)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RuleFlatShading)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RuleBackFaceCulling)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
