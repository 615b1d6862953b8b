// The entry points of the fuzz targets, shared by the libFuzzer executables (fuzz_graph,
// fuzz_mesh) and by FuzzRegressionTest, which replays every input in tests/fuzz/regressions.
//
// The contract under test: any byte string is either accepted or refused with rf::InputError.
// Any other exception, a crash, a sanitizer report or a hang is a bug.
#pragma once

#include "core/Error.h"
#include "core/engine/Engine.h"
#include "core/engine/Json.h"
#include "core/engine/Registry.h"
#include "core/geometry/MeshIO.h"

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rf::fuzz {

/// Graph loader + validator: parseLocatedJson → parseGraph → validateGraph, and for a valid
/// graph the planner's helpers (topological order, resolved port types, canonical form).
/// Returns true when the graph is accepted (it validates), false when it is refused.
inline bool graphInput(const uint8_t* data, size_t size, const Registry& registry) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        LocatedJson doc = parseLocatedJson(text, "fuzz.json");
        std::vector<Diagnostic> diagnostics;
        Graph graph = parseGraph(doc, diagnostics);
        validateGraph(graph, registry, diagnostics);
        for (const auto& d : diagnostics)
            (void)d.str();
        if (diagnostics.empty()) {
            std::string cycle;
            (void)topologicalOrder(graph, &cycle);
            (void)resolveOutputTypes(graph, registry);
            (void)graph.canonical(registry).dump();
            (void)graph.dot();
        }
        return diagnostics.empty();
    } catch (const InputError& e) {
        (void)e.what();
        return false;
    }
}

/// The extensions readMeshFile is given every input with.
inline const std::vector<std::string>& meshExtensions() {
    static const std::vector<std::string> extensions{".obj", ".off", ".ply", ".stl"};
    return extensions;
}

/// A folder of this process for the temporary mesh files.
inline const std::filesystem::path& scratchDir() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() /
                 ("rasterflow-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Mesh readers: the bytes written to a file with `ext`, then readMeshFile; the mesh read
/// must be consistent (indices in range, finite positions, one face id per triangle).
/// Returns true when the mesh is read, false when it is refused.
inline bool meshInputAs(const uint8_t* data, size_t size, const std::string& ext) {
    const auto file = scratchDir() / ("input" + ext);
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    try {
        Mesh mesh = readMeshFile(file.string());
        if (mesh.indices.empty() || mesh.indices.size() % 3 != 0 ||
            mesh.faceIds.size() != mesh.indices.size() / 3)
            throw std::logic_error("readMeshFile returned an inconsistent mesh");
        for (uint32_t i : mesh.indices)
            if (i >= mesh.positions.size())
                throw std::logic_error("readMeshFile returned an index out of range");
        for (const auto& p : mesh.positions)
            if (!isFinite(p))
                throw std::logic_error("readMeshFile returned a non-finite position");
        if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size())
            throw std::logic_error("readMeshFile returned colours for the wrong vertex count");
        if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
            throw std::logic_error("readMeshFile returned normals for the wrong vertex count");
        if (!mesh.texcoords.empty() && mesh.texcoords.size() != mesh.positions.size())
            throw std::logic_error("readMeshFile returned texcoords for the wrong vertex count");
        for (const auto& n : mesh.normals)
            if (!isFinite(n))
                throw std::logic_error("readMeshFile returned a non-finite normal");
        return true;
    } catch (const InputError& e) {
        (void)e.what();
        return false;
    }
}

/// The same bytes through readLinesFile and readPointsFile: segments come in pairs of finite
/// points, points are finite, ids and colours match the counts.
inline void linesAndPointsInputAs(const uint8_t* data, size_t size, const std::string& ext) {
    const auto file = scratchDir() / ("input" + ext);
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    try {
        const Lines lines = readLinesFile(file.string());
        if (lines.points.size() % 2 != 0 || lines.ids.size() != lines.segmentCount())
            throw std::logic_error("readLinesFile returned inconsistent segments");
        for (const auto& p : lines.points)
            if (!isFinite(p))
                throw std::logic_error("readLinesFile returned a non-finite point");
    } catch (const InputError& e) {
        (void)e.what();
    }
    try {
        const Points points = readPointsFile(file.string());
        if (points.ids.size() != points.positions.size() ||
            (!points.colors.empty() && points.colors.size() != points.positions.size()))
            throw std::logic_error("readPointsFile returned inconsistent points");
        for (const auto& p : points.positions)
            if (!isFinite(p))
                throw std::logic_error("readPointsFile returned a non-finite point");
    } catch (const InputError& e) {
        (void)e.what();
    }
}

inline void meshInput(const uint8_t* data, size_t size) {
    for (const auto& ext : meshExtensions()) {
        meshInputAs(data, size, ext);
        if (ext == ".obj" || ext == ".ply")
            linesAndPointsInputAs(data, size, ext);
    }
}

} // namespace rf::fuzz
