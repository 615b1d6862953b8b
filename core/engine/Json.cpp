#include "core/engine/Json.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace rf {

std::string jsonPointerEscape(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

SourceLoc LocatedJson::locOf(const std::string& pointer) const {
    std::string p = pointer;
    while (true) {
        auto it = positions.find(p);
        if (it != positions.end())
            return {file, it->second.first, it->second.second};
        if (p.empty())
            return {file, 0, 0};
        p = p.substr(0, p.rfind('/'));
    }
}

SourceLoc LocatedJson::keyLocOf(const std::string& pointer) const {
    auto it = positions.find(pointer + "#key");
    if (it != positions.end())
        return {file, it->second.first, it->second.second};
    return locOf(pointer);
}

namespace {

constexpr int kMaxDepth = 256;

class Parser {
public:
    Parser(const std::string& text, LocatedJson& out) : text_(text), out_(out) {}

    void parseDocument() {
        skipSpace();
        out_.value = parseValue("", 0);
        skipSpace();
        if (pos_ < text_.size())
            fail("unexpected text after the JSON document");
    }

private:
    const std::string& text_;
    LocatedJson& out_;
    size_t pos_ = 0;
    int line_ = 1;
    int col_ = 1;

    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(std::vector<Diagnostic>{{{out_.file, line_, col_}, message}});
    }

    char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
    bool atEnd() const { return pos_ >= text_.size(); }

    void advance() {
        if (text_[pos_] == '\n') {
            ++line_;
            col_ = 1;
        } else if ((static_cast<unsigned char>(text_[pos_]) & 0xC0) != 0x80) {
            ++col_; // count UTF-8 code points, not continuation bytes
        }
        ++pos_;
    }

    void skipSpace() {
        while (!atEnd()) {
            char c = peek();
            if (c == ' ' || c == '\t' || c == '\n' || c == '\r')
                advance();
            else
                break;
        }
    }

    void expect(char c, const char* what) {
        if (peek() != c)
            fail(std::string("expected ") + what +
                 (atEnd() ? ", got end of file" : ", got '" + std::string(1, peek()) + "'"));
        advance();
    }

    void mark(const std::string& pointer) { out_.positions[pointer] = {line_, col_}; }

    Json parseValue(const std::string& pointer, int depth) {
        if (depth > kMaxDepth)
            fail("JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
        mark(pointer);
        char c = peek();
        if (atEnd())
            fail(pos_ == 0 ? "the file is empty: expected a JSON object"
                           : "expected a value, got end of file");
        if (c == '{')
            return parseObject(pointer, depth);
        if (c == '[')
            return parseArray(pointer, depth);
        if (c == '"')
            return Json(parseString());
        if (c == '-' || (c >= '0' && c <= '9'))
            return parseNumber();
        if (text_.compare(pos_, 4, "true") == 0)
            return literal(4, Json(true));
        if (text_.compare(pos_, 5, "false") == 0)
            return literal(5, Json(false));
        if (text_.compare(pos_, 4, "null") == 0)
            return literal(4, Json(nullptr));
        size_t end = pos_;
        while (end < text_.size() && end - pos_ < 12 && std::isalnum((unsigned char)text_[end]))
            ++end;
        std::string word = end > pos_ ? text_.substr(pos_, end - pos_) : std::string(1, c);
        fail("expected a value, got '" + word + "'" +
             (std::isalpha((unsigned char)c) ? " (JSON literals are true, false and null)" : ""));
    }

    Json literal(int length, Json value) {
        for (int i = 0; i < length; ++i)
            advance();
        return value;
    }

    Json parseObject(const std::string& pointer, int depth) {
        Json object = Json::object();
        advance(); // '{'
        skipSpace();
        if (peek() == '}') {
            advance();
            return object;
        }
        while (true) {
            skipSpace();
            if (peek() != '"')
                fail(atEnd()         ? "expected a key string, got end of file"
                     : peek() == '}' ? "expected a key string after ',', got '}' (trailing comma)"
                                     : "expected a key string in double quotes");
            int keyLine = line_, keyCol = col_;
            std::string key = parseString();
            std::string child = pointer + "/" + jsonPointerEscape(key);
            if (object.contains(key)) {
                auto first = out_.positions[child + "#key"];
                line_ = keyLine;
                col_ = keyCol;
                fail(
                    std::string(pointer == "/nodes" ? "duplicate node id \"" : "duplicate key \"") +
                    key + "\" (first at " + std::to_string(first.first) + ":" +
                    std::to_string(first.second) + ")");
            }
            out_.positions[child + "#key"] = {keyLine, keyCol};
            skipSpace();
            expect(':', "':' after the key");
            skipSpace();
            object[key] = parseValue(child, depth + 1);
            skipSpace();
            if (peek() == ',') {
                advance();
                continue;
            }
            if (peek() == '}') {
                advance();
                return object;
            }
            fail(atEnd() ? "unterminated object: expected ',' or '}', got end of file"
                         : "expected ',' or '}' in object");
        }
    }

    Json parseArray(const std::string& pointer, int depth) {
        Json array = Json::array();
        advance(); // '['
        skipSpace();
        if (peek() == ']') {
            advance();
            return array;
        }
        for (size_t index = 0;; ++index) {
            skipSpace();
            array.push_back(parseValue(pointer + "/" + std::to_string(index), depth + 1));
            skipSpace();
            if (peek() == ',') {
                advance();
                continue;
            }
            if (peek() == ']') {
                advance();
                return array;
            }
            fail(atEnd() ? "unterminated array: expected ',' or ']', got end of file"
                         : "expected ',' or ']' in array");
        }
    }

    static void appendUtf8(std::string& s, unsigned cp) {
        if (cp < 0x80) {
            s += char(cp);
        } else if (cp < 0x800) {
            s += char(0xC0 | (cp >> 6));
            s += char(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            s += char(0xE0 | (cp >> 12));
            s += char(0x80 | ((cp >> 6) & 0x3F));
            s += char(0x80 | (cp & 0x3F));
        } else {
            s += char(0xF0 | (cp >> 18));
            s += char(0x80 | ((cp >> 12) & 0x3F));
            s += char(0x80 | ((cp >> 6) & 0x3F));
            s += char(0x80 | (cp & 0x3F));
        }
    }

    /// Length of the well-formed UTF-8 sequence starting at `pos` (RFC 3629: no overlong
    /// forms, no surrogates, nothing above U+10FFFF), or 0 when it is not one.
    size_t utf8SequenceLength(size_t pos) const {
        auto byte = [&](size_t k) {
            return pos + k < text_.size() ? static_cast<unsigned char>(text_[pos + k]) : 0u;
        };
        const unsigned b0 = byte(0);
        size_t n;
        unsigned cp;
        if (b0 >= 0xC2 && b0 <= 0xDF) {
            n = 2;
            cp = b0 & 0x1F;
        } else if (b0 >= 0xE0 && b0 <= 0xEF) {
            n = 3;
            cp = b0 & 0x0F;
        } else if (b0 >= 0xF0 && b0 <= 0xF4) {
            n = 4;
            cp = b0 & 0x07;
        } else {
            return 0; // a continuation byte, an overlong lead (C0, C1) or F5..FF
        }
        for (size_t k = 1; k < n; ++k) {
            if ((byte(k) & 0xC0) != 0x80)
                return 0;
            cp = (cp << 6) | (byte(k) & 0x3F);
        }
        const unsigned least[5] = {0, 0, 0x80, 0x800, 0x10000};
        if (cp < least[n] || (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF)
            return 0;
        return n;
    }

    unsigned parseHex4() {
        unsigned v = 0;
        for (int i = 0; i < 4; ++i) {
            char c = peek();
            unsigned d;
            if (c >= '0' && c <= '9')
                d = unsigned(c - '0');
            else if (c >= 'a' && c <= 'f')
                d = unsigned(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F')
                d = unsigned(c - 'A' + 10);
            else
                fail("expected four hex digits after \\u");
            v = v * 16 + d;
            advance();
        }
        return v;
    }

    std::string parseString() {
        int openLine = line_, openCol = col_;
        advance(); // opening quote
        std::string s;
        while (true) {
            if (atEnd())
                fail("unterminated string (opened at " + std::to_string(openLine) + ":" +
                     std::to_string(openCol) + ")");
            char c = peek();
            if (c == '"') {
                advance();
                return s;
            }
            if (c == '\n' || c == '\r')
                fail("unterminated string (opened at " + std::to_string(openLine) + ":" +
                     std::to_string(openCol) + "): the line ends before the closing quote");
            if (static_cast<unsigned char>(c) < 0x20)
                fail("control character in string (write it as an escape)");
            if (static_cast<unsigned char>(c) >= 0x80) {
                // JSON text is UTF-8 (RFC 8259): refused here, every later dump() would throw.
                const size_t n = utf8SequenceLength(pos_);
                if (n == 0) {
                    char hex[8];
                    std::snprintf(hex, sizeof hex, "0x%02X",
                                  unsigned(static_cast<unsigned char>(c)));
                    fail(std::string("invalid UTF-8 in string (byte ") + hex +
                         "): the file must be UTF-8");
                }
                for (size_t k = 0; k < n; ++k) {
                    s += peek();
                    advance();
                }
                continue;
            }
            if (c != '\\') {
                s += c;
                advance();
                continue;
            }
            advance();
            char e = peek();
            switch (e) {
            case '"': s += '"'; break;
            case '\\': s += '\\'; break;
            case '/': s += '/'; break;
            case 'b': s += '\b'; break;
            case 'f': s += '\f'; break;
            case 'n': s += '\n'; break;
            case 'r': s += '\r'; break;
            case 't': s += '\t'; break;
            case 'u': {
                advance();
                unsigned cp = parseHex4();
                if (cp >= 0xDC00 && cp <= 0xDFFF)
                    fail("\\u escape: a low surrogate without a high surrogate before it");
                if (cp >= 0xD800 && cp <= 0xDBFF) {
                    if (peek() != '\\')
                        fail(
                            "\\u escape: a high surrogate must be followed by a \\u low surrogate");
                    advance();
                    expect('u', "\\u of a surrogate pair");
                    unsigned low = parseHex4();
                    if (low < 0xDC00 || low > 0xDFFF)
                        fail(
                            "\\u escape: a high surrogate must be followed by a \\u low surrogate");
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                }
                appendUtf8(s, cp);
                continue;
            }
            default: fail(std::string("unknown escape \\") + e);
            }
            advance();
        }
    }

    Json parseNumber() {
        size_t start = pos_;
        bool isInteger = true;
        if (peek() == '-')
            advance();
        if (!(peek() >= '0' && peek() <= '9'))
            fail("expected a digit");
        while (peek() >= '0' && peek() <= '9')
            advance();
        if (peek() == '.') {
            isInteger = false;
            advance();
            if (!(peek() >= '0' && peek() <= '9'))
                fail("expected a digit after the decimal point");
            while (peek() >= '0' && peek() <= '9')
                advance();
        }
        if (peek() == 'e' || peek() == 'E') {
            isInteger = false;
            advance();
            if (peek() == '+' || peek() == '-')
                advance();
            if (!(peek() >= '0' && peek() <= '9'))
                fail("expected a digit in the exponent");
            while (peek() >= '0' && peek() <= '9')
                advance();
        }
        std::string token = text_.substr(start, pos_ - start);
        if (isInteger && token.size() < 18)
            return Json(std::stoll(token));
        double v = std::strtod(token.c_str(), nullptr);
        if (!std::isfinite(v))
            fail("number " + token + " is out of range");
        return Json(v);
    }
};

} // namespace

LocatedJson parseLocatedJson(const std::string& text, const std::string& file) {
    LocatedJson out;
    out.file = file;
    Parser(text, out).parseDocument();
    return out;
}

LocatedJson readLocatedJson(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError(std::vector<Diagnostic>{{{path, 0, 0}, "cannot open file"}});
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad())
        throw InputError(std::vector<Diagnostic>{{{path, 0, 0}, "cannot read file"}});
    return parseLocatedJson(buffer.str(), path);
}

std::string jsonBrief(const Json& value) {
    if (value.is_array())
        return "[" + std::to_string(value.size()) + " items]";
    if (value.is_object())
        return "{...}";
    std::string s = value.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

} // namespace rf
