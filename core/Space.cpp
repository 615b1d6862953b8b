#include "core/Space.h"

#include <array>
#include <utility>

namespace rf {

namespace {
constexpr std::array<std::pair<Space, const char*>, 8> kSpaces{{{Space::None, "none"},
                                                                {Space::Object, "object"},
                                                                {Space::World, "world"},
                                                                {Space::Camera, "camera"},
                                                                {Space::Clip, "clip"},
                                                                {Space::Ndc, "ndc"},
                                                                {Space::Screen, "screen"},
                                                                {Space::Any, "any"}}};
constexpr std::array<std::pair<PayloadKind, const char*>, 8> kKinds{
    {{PayloadKind::Mesh, "mesh"},
     {PayloadKind::Lines, "lines"},
     {PayloadKind::Points, "points"},
     {PayloadKind::Camera, "camera"},
     {PayloadKind::Lights, "lights"},
     {PayloadKind::Framebuffer, "framebuffer"},
     {PayloadKind::Image, "image"},
     {PayloadKind::Any, "any"}}};
} // namespace

const char* spaceName(Space space) {
    for (auto& [s, name] : kSpaces)
        if (s == space)
            return name;
    return "?";
}

std::optional<Space> parseSpace(std::string_view name) {
    for (auto& [s, n] : kSpaces)
        if (name == n)
            return s;
    return std::nullopt;
}

const char* payloadName(PayloadKind kind) {
    for (auto& [k, name] : kKinds)
        if (k == kind)
            return name;
    return "?";
}

std::string PortType::str() const {
    std::string s = payloadName(kind);
    if (isGeometry())
        s += std::string("@") + spaceName(space);
    return s;
}

std::optional<PortType> PortType::parse(std::string_view text) {
    auto at = text.find('@');
    std::string_view kindName = text.substr(0, at);
    for (auto& [k, n] : kKinds) {
        if (kindName != n)
            continue;
        PortType t{k, Space::None};
        if (t.isGeometry()) {
            if (at == std::string_view::npos)
                return std::nullopt;
            auto space = parseSpace(text.substr(at + 1));
            if (!space || *space == Space::None)
                return std::nullopt;
            t.space = *space;
        } else if (at != std::string_view::npos) {
            return std::nullopt;
        }
        return t;
    }
    return std::nullopt;
}

bool portAccepts(const PortType& wanted, const PortType& produced) {
    if (wanted.kind == PayloadKind::Any)
        return true;
    if (wanted.kind != produced.kind)
        return false;
    if (!wanted.isGeometry())
        return true;
    return wanted.space == Space::Any || produced.space == Space::Any ||
           wanted.space == produced.space;
}

} // namespace rf
