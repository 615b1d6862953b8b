// Wrong types for every param of every node type, generated from `rasterflow nodes --json`:
// each is reported by `validate` as `node "ID": param "NAME": …`, all in one run, exit 2.
#include "tests/bad-input/BadInput.h"

#include <map>
#include <set>

namespace rf::test {
namespace {

/// Values of the wrong type for a param whose declared type is written `type`
/// ("number", "integer", "boolean", "one of", "string", "file name", "[x, y, z]",
/// "[{type, position|direction, intensity}, ...]", …).
std::vector<json> wrongValues(const std::string& type) {
    if (type == "number")
        return {"1", true, json::array({1}), json::object(), nullptr};
    if (type == "integer")
        return {1.5, "1", true, json::array({1}), 1e300};
    if (type == "boolean")
        return {1, "true", nullptr, json::array()};
    if (type == "one of")
        return {7, "no_such_choice", json::array({"float32"}), false};
    if (type == "string" || type == "file name")
        return {5, json::array({"a"}), true, json::object()};
    if (type.starts_with("[{")) {
        // A list of objects: not a list, a list of numbers, unknown keys, and every field of
        // the object given an object (no field accepts one).
        std::vector<json> values{7, json::array({7}), json::array({json{{"no_such_key", 1}}})};
        std::string fields = type.substr(2, type.find('}') - 2);
        json element = json::object();
        size_t start = 0;
        while (start < fields.size()) {
            size_t end = fields.find_first_of(",|", start);
            if (end == std::string::npos)
                end = fields.size();
            std::string field = fields.substr(start, end - start);
            field.erase(0, field.find_first_not_of(' '));
            field.erase(field.find_last_not_of(' ') + 1);
            if (!field.empty())
                values.push_back(json::array({json{{field, json{{"wrong", true}}}}}));
            start = end + 1;
        }
        return values;
    }
    if (type.starts_with("[") || type.starts_with("null | [")) {
        // A fixed-size list of numbers: not a list, the wrong length, strings, a nested list.
        return {7, "a", json::array(), json::array({"a", "b", "c", "d"}),
                json::array({json::array({1}), 2, 3})};
    }
    ADD_FAILURE() << "no wrong values for param type '" << type << "': extend this test";
    return {};
}

struct ParamCase {
    std::string nodeId;
    std::string nodeType;
    std::string param;
    std::string paramType;
};

class BadInputParamTypes : public BadInputTest {};

TEST_F(BadInputParamTypes, EveryParamOfEveryNodeTypeRefusesWrongTypes) {
    auto listing = cli({"nodes", "--json"});
    ASSERT_EQ(listing.exitCode, 0) << describe(listing);
    const json nodes = json::parse(listing.out).at("nodes");
    ASSERT_GE(nodes.size(), 10u);

    // Round k: every param with a k-th wrong value gets its own node holding it.
    std::map<size_t, std::vector<ParamCase>> rounds;
    std::map<size_t, json> graphs;
    size_t params = 0;
    for (const auto& node : nodes) {
        for (const auto& p : node.at("params")) {
            ++params;
            const auto values = wrongValues(p.at("type").get<std::string>());
            for (size_t k = 0; k < values.size(); ++k) {
                ParamCase c{"n" + std::to_string(params), node.at("type"), p.at("name"),
                            p.at("type")};
                if (!graphs.count(k))
                    graphs[k] = json{{"format", "rasterflow/1"}, {"nodes", json::object()}};
                graphs[k]["nodes"][c.nodeId] = {{"type", c.nodeType},
                                                {"params", {{c.param, values[k]}}}};
                rounds[k].push_back(c);
            }
        }
    }
    ASSERT_GE(params, 50u);
    for (auto& [k, graph] : graphs) {
        SCOPED_TRACE("round " + std::to_string(k));
        const std::string file = writeGraph("wrong" + std::to_string(k) + ".json", graph);
        auto r = cli({"validate", file});
        EXPECT_FALSE(r.timedOut);
        ASSERT_EQ(r.exitCode, 2) << describe(r);
        for (const auto& c : rounds[k]) {
            const std::string expected =
                "error: node \"" + c.nodeId + "\": param \"" + c.param + "\": ";
            EXPECT_TRUE(contains(r.err, expected))
                << c.nodeType << "." << c.param << " (" << c.paramType
                << ") = " << graph["nodes"][c.nodeId]["params"][c.param].dump()
                << " was not reported as `" << expected << "…`";
        }
    }
}

TEST_F(BadInputParamTypes, RunWithAWrongTypeLeavesNoOutput) {
    json graph = meshPipeline({{"shape", "cube"}, {"size", "big"}});
    expectRunRefused(writeGraph("g.json", graph), "param \"size\"", "got");
}

TEST_F(BadInputParamTypes, SetWithAWrongTypeIsRefused) {
    const std::string graph = writeGraph("g.json", meshPipeline({{"shape", "cube"}}));
    expectRunRefused(graph, "camera.width", "", {"--set", "camera.width=\"wide\""});
    expectRunRefused(graph, "camera.eye", "", {"--set", "camera.eye=[1,2]"});
    expectRunRefused(graph, "visibility.subpixel_bits", "",
                     {"--set", "visibility.subpixel_bits=true"});
}

} // namespace
} // namespace rf::test
