// Coordinate spaces and port types: a payload kind plus, for geometry, the space it lives in.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace rf {

/// object → world → camera → clip (homogeneous, before the divide) → ndc → screen.
/// `Any` is only valid in declarations (a port that accepts every space).
enum class Space { None, Object, World, Camera, Clip, Ndc, Screen, Any };

enum class PayloadKind { Mesh, Lines, Points, Camera, Lights, Framebuffer, Image, Any };

/// A port's type, written `mesh@world`, `lines@screen`, `camera`, `framebuffer`, `any`.
struct PortType {
    PayloadKind kind = PayloadKind::Any;
    Space space = Space::None;

    bool isGeometry() const {
        return kind == PayloadKind::Mesh || kind == PayloadKind::Lines ||
               kind == PayloadKind::Points;
    }
    std::string str() const;
    /// Parses the written form; nullopt when it is not a known type.
    static std::optional<PortType> parse(std::string_view text);
    bool operator==(const PortType&) const = default;
};

const char* spaceName(Space space);
std::optional<Space> parseSpace(std::string_view name);
const char* payloadName(PayloadKind kind);

/// Whether a value of type `produced` may be wired into a port declared as `wanted`.
bool portAccepts(const PortType& wanted, const PortType& produced);

} // namespace rf
