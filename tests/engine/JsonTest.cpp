// The located JSON reader: values, positions, and syntax errors with line:column.
#include "core/engine/Json.h"

#include <gtest/gtest.h>

namespace rf {
namespace {

std::string errorOf(const std::string& text) {
    try {
        parseLocatedJson(text, "f.json");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(JsonTest, ParsesValuesAndRemembersPositions) {
    auto doc = parseLocatedJson("{\n  \"a\": [1, 2.5, \"x\\u00e9\"],\n  \"b\": {\"c\": true}\n}",
                                "f.json");
    EXPECT_EQ(doc.value["a"][0], 1);
    EXPECT_DOUBLE_EQ(doc.value["a"][1].get<double>(), 2.5);
    EXPECT_EQ(doc.value["a"][2], "x\xc3\xa9");
    EXPECT_EQ(doc.locOf("/a/1").str(), "f.json:2:12");
    EXPECT_EQ(doc.keyLocOf("/b").str(), "f.json:3:3");
    EXPECT_EQ(doc.locOf("/b/c").str(), "f.json:3:14");
    EXPECT_EQ(doc.locOf("/b/missing").str(), "f.json:3:8"); // falls back to the parent
}

TEST(JsonTest, SyntaxErrorsHaveLineAndColumn) {
    EXPECT_EQ(errorOf("{\"a\": 1,}"),
              "f.json:1:9: error: expected a key string after ',', got '}' (trailing comma)");
    EXPECT_EQ(errorOf("{\"a\": [1, 2"), "f.json:1:12: error: unterminated array: expected ',' or "
                                        "']', got end of file");
    EXPECT_EQ(errorOf("{\n\"a\" 1}"), "f.json:2:5: error: expected ':' after the key, got '1'");
    EXPECT_EQ(errorOf(""), "f.json:1:1: error: the file is empty: expected a JSON object");
    EXPECT_EQ(errorOf("{\"a\": \"x\n\"}"), "f.json:1:9: error: unterminated string (opened at "
                                           "1:7): the line ends before the closing quote");
    EXPECT_EQ(errorOf("{} x"), "f.json:1:4: error: unexpected text after the JSON document");
    EXPECT_EQ(errorOf("[1e999]"), "f.json:1:7: error: number 1e999 is out of range");
    EXPECT_EQ(
        errorOf("{\"a\": tru}"),
        "f.json:1:7: error: expected a value, got 'tru' (JSON literals are true, false and null)");
    EXPECT_EQ(errorOf(std::string(300, '[')),
              "f.json:1:258: error: JSON nested deeper than 256 levels");
}

} // namespace
} // namespace rf
