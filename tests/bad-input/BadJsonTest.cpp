// Malformed and truncated JSON: `validate` and `run` exit 2 with FILE:LINE:COL and the
// problem, in bounded time, and `run` leaves no output folder.
#include "tests/bad-input/BadInput.h"

namespace rf::test {
namespace {

class BadInputJson : public BadInputTest {};

TEST_F(BadInputJson, EveryTruncationOfTheDefaultGraphIsRefusedWithItsLocation) {
    const std::string text = readText(fs::path(RF_SOURCE_DIR) / "graphs/default.json");
    // Cuts at 24 places spread over the file, plus the first and last byte.
    std::vector<size_t> cuts{0, 1, text.size() - 2};
    for (size_t k = 1; k < 24; ++k)
        cuts.push_back(text.size() * k / 24);
    for (size_t cut : cuts) {
        SCOPED_TRACE("cut at byte " + std::to_string(cut));
        const std::string graph = writeFile("cut.json", text.substr(0, cut));
        auto r = cli({"validate", graph});
        EXPECT_FALSE(r.timedOut);
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        // "…/cut.json:LINE:COL: error: …"
        EXPECT_TRUE(contains(r.err, "cut.json:")) << describe(r);
        EXPECT_TRUE(contains(r.err, ": error: ")) << describe(r);
        if (cut == 0) {
            EXPECT_TRUE(contains(r.err, "empty")) << describe(r);
        } else {
            EXPECT_TRUE(contains(r.err, "end of file") || contains(r.err, "unterminated") ||
                        contains(r.err, "expected"))
                << describe(r);
        }
    }
}

struct Malformed {
    const char* name;
    std::string text;
    const char* problem; ///< part of the expected message
};

std::vector<Malformed> malformedCases() {
    return {
        {"only_brace", "{", "end of file"},
        {"trailing_comma", R"({"format": "rasterflow/1", "nodes": {},})", "expected"},
        {"missing_comma", R"({"format": "rasterflow/1" "nodes": {}})", "expected"},
        {"single_quotes", R"({'format': 'rasterflow/1'})", "expected"},
        {"comment", "// a comment\n{\"format\": \"rasterflow/1\"}", "expected"},
        {"binary_garbage", std::string("\xff\xfe\x00\x01garbage\x7f", 12), "expected a value"},
        {"nul_inside_string", std::string("{\"format\": \"raster\0flow/1\"}", 27), ""},
        {"bad_escape", R"({"format": "rasterflow/1", "description": "\q"})", ""},
        {"lone_surrogate", R"({"format": "rasterflow/1", "description": "\ud800"})", "surrogate"},
        {"high_surrogate_then_letter",
         R"({"format": "rasterflow/1", "description": "\ud800\u0041"})", "surrogate"},
        {"lone_low_surrogate", R"({"format": "rasterflow/1", "description": "\udc00"})",
         "low surrogate"},
        // Raw bytes that are not UTF-8 inside strings (found by fuzz_graph: every later dump()
        // of the value threw nlohmann's type_error, exit 1).
        {"invalid_utf8", "{\"format\": \"rasterflow/\xC9\"}", "invalid UTF-8"},
        {"overlong_utf8", "{\"format\": \"rasterflow/1\", \"description\": \"\xC0\xAF\"}",
         "invalid UTF-8"},
        {"utf8_surrogate", "{\"format\": \"rasterflow/1\", \"description\": \"\xED\xA0\x80\"}",
         "invalid UTF-8"},
        {"truncated_utf8",
         "{\"format\": \"rasterflow/1\", \"nodes\": {\"m\": {\"type\": \"\xE2\x82\"}}}",
         "invalid UTF-8"},
        {"number_overflow",
         R"({"format": "rasterflow/1", "nodes": {"m": {"type": "source.mesh", "params": {"size": 1e400}}}})",
         "out of range"},
        {"nested_arrays", std::string(200000, '[') + std::string(200000, ']'), "deeper"},
        {"nested_objects",
         [] {
             std::string s;
             for (int i = 0; i < 50000; ++i)
                 s += "{\"a\":";
             return s + "1" + std::string(50000, '}');
         }(),
         "deeper"},
        {"top_level_array", "[1, 2, 3]", "must be a JSON object"},
        {"top_level_null", "null", "must be a JSON object"},
        {"two_documents", R"({"format": "rasterflow/1"} {})", ""},
        {"duplicate_key", R"({"format": "rasterflow/1", "format": "rasterflow/1"})", "duplicate"},
        {"wrong_format", R"({"format": "rasterflow/2", "nodes": {}})", "format"},
        {"nodes_array", R"({"format": "rasterflow/1", "nodes": []})", "nodes"},
        {"links_object", R"({"format": "rasterflow/1", "nodes": {}, "links": {}})", "links"},
        {"link_not_pair", R"({"format": "rasterflow/1", "nodes": {}, "links": [["a.b"]]})", ""},
        {"link_numbers", R"({"format": "rasterflow/1", "nodes": {}, "links": [[1, 2]]})", ""},
        {"type_number", R"({"format": "rasterflow/1", "nodes": {"m": {"type": 5}}})", "type"},
        {"huge_string_id",
         "{\"format\": \"rasterflow/1\", \"nodes\": {\"" + std::string(100000, 'x') +
             "\": {\"type\": \"nope\"}}}",
         "nope"},
    };
}

TEST_F(BadInputJson, MalformedDocumentsAreRefusedWithLocationAndProblem) {
    for (const auto& c : malformedCases()) {
        SCOPED_TRACE(c.name);
        const std::string graph = writeFile(std::string(c.name) + ".json", c.text);
        auto r = cli({"validate", graph});
        EXPECT_FALSE(r.timedOut);
        EXPECT_EQ(r.signal, 0) << describe(r);
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        EXPECT_TRUE(contains(r.err, std::string(c.name) + ".json:")) << describe(r);
        EXPECT_TRUE(contains(r.err, ": error: ")) << describe(r);
        EXPECT_TRUE(contains(r.err, c.problem)) << describe(r);
    }
}

TEST_F(BadInputJson, RunOfAMalformedGraphLeavesNoOutput) {
    const std::string graph = writeFile("truncated.json", R"({"format": "rasterflow/1", "nod)");
    expectRunRefused(graph, "truncated.json", "");
}

TEST_F(BadInputJson, ValidUtf8IsKept) {
    const std::string graph = writeFile(
        "utf8.json", "{\"format\": \"rasterflow/1\", \"description\": \"\xC3\xA9 \xE2\x82\xAC "
                     "\xF0\x9F\x98\x80 \\ud83d\\ude00\", \"nodes\": {}}");
    auto r = cli({"validate", graph});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
}

TEST_F(BadInputJson, GraphFileNameThatIsNotUtf8Runs) {
    // The name goes into stats.json, which must still be written (not exit 1 from dump()).
    const std::string graph = writeGraph("bad\xFFname.json", meshPipeline({{"shape", "cube"}}));
    expectRuns(graph);
    EXPECT_TRUE(fs::exists(tmp("out/stats.json")));
}

TEST_F(BadInputJson, SetWithMalformedJsonIsRefusedNamingTheOption) {
    const std::string graph = writeGraph("g.json", meshPipeline({{"shape", "cube"}}));
    expectRunRefused(graph, "--set camera.eye=[1, 2", "", {"--set", "camera.eye=[1, 2"});
    expectRunRefused(graph, "--set camera.width=1e999", "", {"--set", "camera.width=1e999"});
}

} // namespace
} // namespace rf::test
