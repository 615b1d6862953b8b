#include "tests/engine/FakeNodes.h"

namespace rf::test {

std::vector<std::string>& executionLog() {
    static std::vector<std::string> log;
    return log;
}

namespace {
std::shared_ptr<Mesh> meshIn(Space space, double marker) {
    auto mesh = std::make_shared<Mesh>();
    mesh->space = space;
    mesh->positions.push_back(Vec4(marker, 0, 0, 1));
    return mesh;
}
} // namespace

void registerFakeNodes(Registry& registry) {
    NodeDecl source;
    source.type = "test.source";
    source.brief = "→ mesh@object";
    source.outputs = {outPort("mesh", "mesh@object", "a one-vertex mesh")};
    source.params = {ParamDecl::number("value", 1.0, "x of the vertex").atLeast(0).atMost(10),
                     ParamDecl::integer("count", 3, "a count").atLeast(1),
                     ParamDecl::choice("mode", "a", {"a", "b"}, "a choice"),
                     ParamDecl::vec3("offset", Vec3(0.0), "a vector")};
    source.execute = [](NodeContext& ctx) {
        executionLog().push_back(ctx.nodeId());
        ctx.count("vertices", 1);
        ctx.setOutput("mesh", meshIn(Space::Object, ctx.number("value")));
    };
    registry.add(source);

    NodeDecl model;
    model.type = "test.model";
    model.brief = "mesh@object → mesh@world";
    model.inputs = {inPort("mesh", "mesh@object", "input")};
    model.outputs = {outPort("mesh", "mesh@world", "output")};
    model.params = {ParamDecl::number("scale", 2.0, "multiplies x").above(0)};
    model.execute = [](NodeContext& ctx) {
        executionLog().push_back(ctx.nodeId());
        auto in = ctx.input<Mesh>("mesh");
        ctx.setOutput("mesh", meshIn(Space::World, in->positions[0].x * ctx.number("scale")));
    };
    registry.add(model);

    NodeDecl any;
    any.type = "test.any";
    any.brief = "mesh@S → mesh@S";
    any.inputs = {inPort("mesh", "mesh@any", "input")};
    any.outputs = {outPort("mesh", "mesh@any", "output, same space", "mesh")};
    any.execute = [](NodeContext& ctx) {
        executionLog().push_back(ctx.nodeId());
        ctx.setOutput("mesh", ctx.inputValue("mesh"));
    };
    registry.add(any);

    NodeDecl merge;
    merge.type = "test.merge";
    merge.brief = "mesh@world… → mesh@world";
    merge.inputs = {repeatableIn("meshes", "mesh@world", "inputs")};
    merge.outputs = {outPort("mesh", "mesh@world", "sum of x")};
    merge.execute = [](NodeContext& ctx) {
        executionLog().push_back(ctx.nodeId());
        double sum = 0;
        for (auto& m : ctx.inputs<Mesh>("meshes"))
            sum += m->positions[0].x;
        ctx.setOutput("mesh", meshIn(Space::World, sum));
    };
    registry.add(merge);

    NodeDecl camera;
    camera.type = "test.camera";
    camera.brief = "→ camera";
    camera.outputs = {outPort("camera", "camera", "a camera")};
    camera.params = {ParamDecl::number("near", 0.1, "near").above(0),
                     ParamDecl::number("far", 100, "far").above(0)};
    camera.checkParams = [](const Json& p) {
        std::vector<std::string> problems;
        if (p["near"].get<double>() >= p["far"].get<double>())
            problems.push_back("near must be less than far");
        return problems;
    };
    camera.execute = [](NodeContext& ctx) {
        executionLog().push_back(ctx.nodeId());
        ctx.setOutput("camera", std::make_shared<Camera>());
    };
    registry.add(camera);

    NodeDecl sink;
    sink.type = "test.sink";
    sink.brief = "any → nothing";
    sink.sink = true;
    sink.inputs = {inPort("in", "any", "anything"), optionalIn("camera", "camera", "optional")};
    sink.execute = [](NodeContext& ctx) { executionLog().push_back(ctx.nodeId()); };
    registry.add(sink);

    NodeDecl fail;
    fail.type = "test.fail";
    fail.brief = "any → fails";
    fail.sink = true;
    fail.inputs = {inPort("in", "any", "anything")};
    fail.params = {ParamDecl::boolean("bad_input", false, "throw InputError instead")};
    fail.execute = [](NodeContext& ctx) {
        if (ctx.boolean("bad_input"))
            throw InputError("the data is wrong");
        throw std::runtime_error("it broke");
    };
    registry.add(fail);
}

Graph graphFromText(const std::string& text, std::vector<Diagnostic>& diagnostics) {
    return parseGraph(parseLocatedJson(text, "test.json"), diagnostics);
}

std::vector<std::string> problems(const Registry& registry, const std::string& text) {
    std::vector<Diagnostic> diagnostics;
    try {
        Graph graph = graphFromText(text, diagnostics);
        validateGraph(graph, registry, diagnostics);
    } catch (const InputError& e) {
        diagnostics.insert(diagnostics.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
    std::vector<std::string> out;
    for (auto& d : diagnostics)
        out.push_back(d.str());
    return out;
}

} // namespace rf::test
