#include "core/engine/Node.h"

#include "core/engine/Suggest.h"

#include <cmath>
#include <sstream>

namespace rf {

namespace {

std::string formatNumber(double v) {
    std::ostringstream s;
    s.precision(12);
    s << v;
    return s.str();
}

bool isFiniteNumber(const Json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

std::string checkVector(const Json& v, size_t n) {
    if (!v.is_array() || v.size() != n)
        return "expected an array of " + std::to_string(n) + " numbers";
    for (auto& e : v)
        if (!isFiniteNumber(e))
            return "expected an array of " + std::to_string(n) + " finite numbers";
    return "";
}

} // namespace

ParamDecl ParamDecl::boolean(std::string name, bool def, std::string doc) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::Bool;
    p.defaultValue = def;
    p.doc = std::move(doc);
    return p;
}

ParamDecl ParamDecl::integer(std::string name, long long def, std::string doc) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::Int;
    p.defaultValue = def;
    p.doc = std::move(doc);
    return p;
}

ParamDecl ParamDecl::number(std::string name, double def, std::string doc) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::Number;
    p.defaultValue = def;
    p.doc = std::move(doc);
    return p;
}

ParamDecl ParamDecl::string(std::string name, std::string def, std::string doc) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::String;
    p.defaultValue = std::move(def);
    p.doc = std::move(doc);
    return p;
}

ParamDecl ParamDecl::choice(std::string name, std::string def, std::vector<std::string> choices,
                            std::string doc) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::Choice;
    p.defaultValue = std::move(def);
    p.choices = std::move(choices);
    p.doc = std::move(doc);
    return p;
}

ParamDecl ParamDecl::vec2(std::string name, Vec2 def, std::string doc) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::Vector2;
    p.defaultValue = Json::array({def.x, def.y});
    p.doc = std::move(doc);
    return p;
}

ParamDecl ParamDecl::vec3(std::string name, Vec3 def, std::string doc) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::Vector3;
    p.defaultValue = Json::array({def.x, def.y, def.z});
    p.doc = std::move(doc);
    return p;
}

ParamDecl ParamDecl::json(std::string name, Json def, std::string hint, std::string doc,
                          std::function<std::string(const Json&)> check) {
    ParamDecl p;
    p.name = std::move(name);
    p.type = ParamType::Structured;
    p.defaultValue = std::move(def);
    p.jsonSchemaHint = std::move(hint);
    p.doc = std::move(doc);
    p.check = std::move(check);
    return p;
}

ParamDecl&& ParamDecl::readWhen(const std::string& param, std::vector<std::string> values) && {
    std::string list;
    for (size_t i = 0; i < values.size(); ++i)
        list += (i == 0 ? "" : i + 1 == values.size() ? " or " : ", ") + ("\"" + values[i] + "\"");
    const std::string condition = param + " is " + list;
    readWhenDoc = condition;
    unreadReason = [param, values = std::move(values), condition](const Json& params,
                                                                  const std::set<std::string>&) {
        const Json& v = params.contains(param) ? params[param] : Json();
        for (auto& ok : values)
            if (v == ok)
                return std::string();
        return "only read when " + condition + " (" + param + " is " + v.dump() + ")";
    };
    return std::move(*this);
}

ParamDecl&& ParamDecl::readIf(std::string condition,
                              std::function<std::string(const Json&)> why) && {
    readWhenDoc = std::move(condition);
    unreadReason = [why = std::move(why)](const Json& params, const std::set<std::string>&) {
        return why(params);
    };
    return std::move(*this);
}

ParamDecl&& ParamDecl::readUnlessConnected(const std::string& port) && {
    readWhenDoc = "input \"" + port + "\" is not connected";
    unreadReason = [port](const Json&, const std::set<std::string>& connected) {
        return connected.count(port) ? "input \"" + port + "\" is connected and supplies it"
                                     : std::string();
    };
    return std::move(*this);
}

ParamDecl&& ParamDecl::readWhenConnected(const std::string& port) && {
    readWhenDoc = "input \"" + port + "\" is connected";
    unreadReason = [port](const Json&, const std::set<std::string>& connected) {
        return connected.count(port) ? std::string()
                                     : "only read when input \"" + port + "\" is connected";
    };
    return std::move(*this);
}

std::string ParamDecl::typeName() const {
    switch (type) {
    case ParamType::Bool: return "boolean";
    case ParamType::Int: return "integer";
    case ParamType::Number: return "number";
    case ParamType::String: return "string";
    case ParamType::Choice: return "one of";
    case ParamType::Vector2: return "[x, y]";
    case ParamType::Vector3: return "[x, y, z]";
    case ParamType::Structured: return jsonSchemaHint.empty() ? "JSON" : jsonSchemaHint;
    }
    return "?";
}

std::string ParamDecl::rangeText() const {
    if (type == ParamType::Choice) {
        std::string s;
        for (auto& c : choices)
            s += (s.empty() ? "\"" : ", \"") + c + "\"";
        return s;
    }
    std::string s;
    if (min)
        s += (minExclusive ? "> " : ">= ") + formatNumber(*min);
    if (max)
        s += (s.empty() ? "" : " and ") + std::string(maxExclusive ? "< " : "<= ") +
             formatNumber(*max);
    return s;
}

std::string ParamDecl::validate(const Json& v) const {
    auto expectedWithRange = [&](const std::string& what) {
        std::string range = rangeText();
        return "expected " + what + (range.empty() ? "" : " " + range);
    };
    auto inRange = [&](double x) {
        if (min && (minExclusive ? !(x > *min) : !(x >= *min)))
            return false;
        if (max && (maxExclusive ? !(x < *max) : !(x <= *max)))
            return false;
        return true;
    };
    switch (type) {
    case ParamType::Bool: return v.is_boolean() ? "" : "expected true or false";
    case ParamType::Int:
        if (!v.is_number_integer())
            return expectedWithRange("integer");
        return inRange(double(v.get<long long>())) ? "" : expectedWithRange("integer");
    case ParamType::Number:
        if (!isFiniteNumber(v))
            return expectedWithRange("number");
        return inRange(v.get<double>()) ? "" : expectedWithRange("number");
    case ParamType::String: return v.is_string() ? "" : "expected a string";
    case ParamType::Choice:
        if (v.is_string())
            for (auto& c : choices)
                if (v.get<std::string>() == c)
                    return "";
        return "expected one of " + rangeText();
    case ParamType::Vector2: return checkVector(v, 2);
    case ParamType::Vector3: return checkVector(v, 3);
    case ParamType::Structured: return check ? check(v) : "";
    }
    return "";
}

std::string ParamDecl::hint(const Json& v) const {
    return type == ParamType::Choice && v.is_string() ? didYouMean(v.get<std::string>(), choices)
                                                      : "";
}

const PortDecl* NodeDecl::findInput(const std::string& name) const {
    for (auto& p : inputs)
        if (p.name == name)
            return &p;
    return nullptr;
}

const PortDecl* NodeDecl::findOutput(const std::string& name) const {
    for (auto& p : outputs)
        if (p.name == name)
            return &p;
    return nullptr;
}

const ParamDecl* NodeDecl::findParam(const std::string& name) const {
    for (auto& p : params)
        if (p.name == name)
            return &p;
    return nullptr;
}

namespace {
PortType mustParse(const char* type) {
    auto t = PortType::parse(type);
    if (!t)
        throw std::logic_error(std::string("bad port type in a node declaration: ") + type);
    return *t;
}
} // namespace

PortDecl inPort(std::string name, const char* type, std::string doc) {
    return {std::move(name), mustParse(type), std::move(doc), false, false, "", ""};
}
PortDecl optionalIn(std::string name, const char* type, std::string doc) {
    return {std::move(name), mustParse(type), std::move(doc), true, false, "", ""};
}
PortDecl repeatableIn(std::string name, const char* type, std::string doc) {
    return {std::move(name), mustParse(type), std::move(doc), false, true, "", ""};
}
PortDecl outPort(std::string name, const char* type, std::string doc, std::string spaceFrom) {
    return {
        std::move(name), mustParse(type), std::move(doc), false, false, std::move(spaceFrom), ""};
}

NodeContext::NodeContext(std::string nodeId, const NodeDecl& decl, Json params,
                         std::map<std::string, std::vector<ValuePtr>> inputs, int threads,
                         std::filesystem::path graphDir, std::filesystem::path outputDir)
    : nodeId_(std::move(nodeId)), decl_(decl), params_(std::move(params)),
      inputs_(std::move(inputs)), threads_(threads), graphDir_(std::move(graphDir)),
      outputDir_(std::move(outputDir)) {}

namespace {
[[noreturn]] void noSuchParam(const std::string& node, const std::string& name) {
    throw RunError("node \"" + node + "\": reads undeclared param \"" + name + "\"");
}
} // namespace

const Json& NodeContext::json(const std::string& name) const {
    auto it = params_.find(name);
    if (it == params_.end())
        noSuchParam(nodeId_, name);
    return *it;
}

bool NodeContext::boolean(const std::string& name) const { return json(name).get<bool>(); }
long long NodeContext::integer(const std::string& name) const {
    return json(name).get<long long>();
}
double NodeContext::number(const std::string& name) const { return json(name).get<double>(); }
std::string NodeContext::string(const std::string& name) const {
    return json(name).get<std::string>();
}
Vec2 NodeContext::vec2(const std::string& name) const {
    auto& v = json(name);
    return {v[0].get<double>(), v[1].get<double>()};
}
Vec3 NodeContext::vec3(const std::string& name) const {
    auto& v = json(name);
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

Precision NodeContext::precision() const { return choice<Precision>("precision"); }

bool NodeContext::hasInput(const std::string& port) const {
    auto it = inputs_.find(port);
    return it != inputs_.end() && !it->second.empty();
}

ValuePtr NodeContext::inputValue(const std::string& port) const {
    auto it = inputs_.find(port);
    if (it == inputs_.end() || it->second.empty())
        throw RunError("node \"" + nodeId_ + "\": input \"" + port + "\" is not connected");
    return it->second.front();
}

std::vector<ValuePtr> NodeContext::inputValues(const std::string& port) const {
    auto it = inputs_.find(port);
    return it == inputs_.end() ? std::vector<ValuePtr>{} : it->second;
}

void NodeContext::setOutput(const std::string& port, ValuePtr value) {
    if (!decl_.findOutput(port))
        throw RunError("node \"" + nodeId_ + "\": writes undeclared output \"" + port + "\"");
    outputs_[port] = std::move(value);
}

std::filesystem::path NodeContext::resolvePath(const std::string& path) const {
    std::filesystem::path p(path);
    return p.is_absolute() ? p : graphDir_ / p;
}

} // namespace rf
