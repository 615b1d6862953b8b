// The node contract: a node type declares its ports and params once; the engine checks
// graphs against the declaration, prints it, and hands the node a NodeContext to run.
#pragma once

#include "core/Error.h"
#include "core/Math.h"
#include "core/Space.h"
#include "core/Values.h"
#include "core/engine/Json.h"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace rf {

/// A port: name, type (with space), whether it may stay unconnected or take several links.
struct PortDecl {
    std::string name;
    PortType type;
    std::string doc;
    bool optional = false;
    bool repeatable = false;
    /// For outputs declared `@any`: the input port whose space this output takes.
    std::string spaceFrom;
    /// For outputs declared `@any`: the param (a space name) that sets this output's space.
    std::string spaceParam;
};

enum class ParamType { Bool, Int, Number, String, Choice, Vector2, Vector3, Structured };

/// A param: name, type, default, accepted range and a one-line doc.
struct ParamDecl {
    std::string name;
    ParamType type = ParamType::Number;
    Json defaultValue;
    std::string doc;
    std::optional<double> min, max;
    bool minExclusive = false;
    bool maxExclusive = false;
    std::vector<std::string> choices;
    /// For Json params: returns "" when the value is acceptable, else "expected ...".
    std::function<std::string(const Json&)> check;
    std::string jsonSchemaHint; ///< for Json params: what `nodes` prints as the type
    /// Whether the node reads this param, from its effective params and the names of its
    /// connected inputs: "" when it is read, else why not ("only read when shape is \"cube\"
    /// or \"grid\" (shape is \"torus\")"). A param written in a graph that the node will not
    /// read is an error (pbrt's unused-parameter rule). Unset: always read.
    std::function<std::string(const Json& params, const std::set<std::string>& connected)>
        unreadReason;
    std::string readWhenDoc; ///< the condition in words, for `nodes` ("" = always read)
    /// A string param naming a file the node reads, relative to the graph file's folder:
    /// `rasterflow validate` checks that it exists and can be read (see readsFile()).
    bool inputFile = false;

    static ParamDecl boolean(std::string name, bool def, std::string doc);
    static ParamDecl integer(std::string name, long long def, std::string doc);
    static ParamDecl number(std::string name, double def, std::string doc);
    static ParamDecl string(std::string name, std::string def, std::string doc);
    static ParamDecl choice(std::string name, std::string def, std::vector<std::string> choices,
                            std::string doc);
    /// A choice among the names ChoiceNames<E> gives (the enum's names, declared once).
    template <class E> static ParamDecl choiceOf(std::string name, E def, std::string doc) {
        return choice(std::move(name), choiceName(def), choiceNames<E>(), std::move(doc));
    }
    static ParamDecl vec2(std::string name, Vec2 def, std::string doc);
    static ParamDecl vec3(std::string name, Vec3 def, std::string doc);
    static ParamDecl json(std::string name, Json def, std::string hint, std::string doc,
                          std::function<std::string(const Json&)> check);

    ParamDecl&& atLeast(double v) && {
        min = v;
        return std::move(*this);
    }
    ParamDecl&& above(double v) && {
        min = v;
        minExclusive = true;
        return std::move(*this);
    }
    ParamDecl&& atMost(double v) && {
        max = v;
        return std::move(*this);
    }
    ParamDecl&& below(double v) && {
        max = v;
        maxExclusive = true;
        return std::move(*this);
    }
    /// Read only when the choice param `param` has one of `values`.
    ParamDecl&& readWhen(const std::string& param, std::vector<std::string> values) &&;
    /// Read only when `why(params)` returns ""; `condition` states it in words for `nodes`.
    ParamDecl&& readIf(std::string condition, std::function<std::string(const Json&)> why) &&;
    /// Read only when input `port` is not connected (it supplies the value otherwise).
    ParamDecl&& readUnlessConnected(const std::string& port) &&;
    /// Read only when input `port` is connected (the param tells the node what to do with it).
    ParamDecl&& readWhenConnected(const std::string& port) &&;
    /// The value (a string) names a file the node reads, relative to the graph file; an empty
    /// string names none.
    ParamDecl&& readsFile() && {
        inputFile = true;
        return std::move(*this);
    }
    /// "" when the node reads this param, else why not (see unreadReason).
    std::string unread(const Json& params, const std::set<std::string>& connected) const {
        return unreadReason ? unreadReason(params, connected) : "";
    }

    /// "" when `value` fits this declaration, else what was expected ("expected number > 0").
    std::string validate(const Json& value) const;
    /// " (did you mean \"float64\"?)" for a misspelt choice, else "".
    std::string hint(const Json& value) const;
    std::string typeName() const;
    std::string rangeText() const;
};

class NodeContext;
using ExecuteFn = std::function<void(NodeContext&)>;

/// A node that reads one of this node's outputs, as the planner sees it when this node runs.
struct Consumer {
    std::string id;
    std::string type;
    std::string port;                       ///< the consumer's input port
    Json params;                            ///< defaults filled in
    std::map<std::string, ValuePtr> inputs; ///< its input values already computed, by port
    /// The consumers of this consumer's outputs (probes included), each with its own: what a
    /// rule needs to see past the node after it. Where a graph branches too much to follow,
    /// downstreamKnown is false and downstream is empty (a rule must then assume that
    /// everything is read).
    std::vector<Consumer> downstream;
    bool downstreamKnown = true;
};

/// A shortcut the planner takes for one run of a node: why, and the cheaper path that sets the
/// outputs. The reason is part of the node's cache key, so it must name the decision exactly:
/// two runs with the same inputs, params and reason produce the same outputs.
struct Shortcut {
    std::string reason;
    std::function<void(NodeContext&)> apply;
};

/// A planner rule: decides, from the node's params and inputs and the facts of its consumers,
/// whether the result cannot depend on the work `execute` would do; returns the shortcut, or
/// nullopt to run `execute`. It reads only what it is given and writes nothing. `--no-prune`
/// never calls it.
using ShortcutFn =
    std::function<std::optional<Shortcut>(const NodeContext&, const std::vector<Consumer>&)>;

/// A node type's exact counterpart, from which compare derives its exact reference variant:
/// the type to swap in ("" keeps this one) and params to set (on the counterpart; those it
/// does not declare are left out). The derivation follows counterparts until a type names no
/// other, so clip.none → clip.homogeneous → precision float64.
struct ExactCounterpart {
    std::string type;
    Json params = Json::object();
    /// A boolean param of this node that, when true, keeps its type (the counterpart cannot
    /// do what it asks; the params above still apply where this type has them), or "".
    std::string keepTypeWhen = {};
};

/// How big a node's outputs are, for the memory estimate made before anything runs: the
/// geometry's vertex and triangle counts and the pixels of the frame it is drawn into.
struct SizeEstimate {
    double vertices = 0;
    double triangles = 0;
    double pixels = 0;
};

/// What a source can make of its mesh in a sort-last run: a share of the faces alone, with
/// its halo (Mesh::Share), and whether the triangles are wound outward by construction, so
/// geometry.normals need not walk them (it cannot walk a share).
struct FaceShareSupport {
    bool shares = false;
    bool outward = false;
};

/// Share `part` of `parts` of a source's faces (see NodeDecl::faceShares).
struct FaceSharePart {
    int parts = 1;
    int part = 0;
};

/// Everything the engine knows about a node type.
struct NodeDecl {
    std::string type;
    std::string brief; ///< one line naming the spaces it maps
    std::vector<PortDecl> inputs;
    std::vector<PortDecl> outputs;
    std::vector<ParamDecl> params;
    bool sink = false; ///< runs whenever it is in the graph (writes files)
    ExecuteFn execute;
    /// Optional checks across params, run by the validator; returns messages.
    std::function<std::vector<std::string>(const Json& params)> checkParams;
    /// Optional planner rule (see ShortcutFn).
    ShortcutFn shortcut;
    /// What the exact reference uses in place of this type (unset: this type as it is).
    std::optional<ExactCounterpart> exact;
    /// Optional: the size of what this node produces, from its params (defaults filled in),
    /// what its inputs bring (summed; see SizeEstimate) and the graph file's folder. Unset,
    /// a node produces what it receives. Used for the memory estimate before a run.
    std::function<SizeEstimate(const Json& params, const SizeEstimate& inputs,
                               const std::filesystem::path& graphDir)>
        estimateSize;
    /// Optional, for sources: whether with these params (defaults filled in) `execute` can make
    /// just a share of its faces when NodeContext::faceShare asks for one.
    std::function<FaceShareSupport(const Json& params)> faceShares;

    const PortDecl* findInput(const std::string& name) const;
    const PortDecl* findOutput(const std::string& name) const;
    const ParamDecl* findParam(const std::string& name) const;
};

PortDecl inPort(std::string name, const char* type, std::string doc);
PortDecl optionalIn(std::string name, const char* type, std::string doc);
PortDecl repeatableIn(std::string name, const char* type, std::string doc);
PortDecl outPort(std::string name, const char* type, std::string doc, std::string spaceFrom = "");

/// What a running node sees: its params (defaults filled in), its inputs, where to put its
/// outputs and counters.
class NodeContext {
public:
    NodeContext(std::string nodeId, const NodeDecl& decl, Json params,
                std::map<std::string, std::vector<ValuePtr>> inputs, int threads,
                std::filesystem::path graphDir, std::filesystem::path outputDir);

    const std::string& nodeId() const { return nodeId_; }
    const NodeDecl& decl() const { return decl_; }
    int threads() const { return threads_; }
    const Json& params() const { return params_; }

    bool boolean(const std::string& name) const;
    long long integer(const std::string& name) const;
    double number(const std::string& name) const;
    std::string string(const std::string& name) const;
    Vec2 vec2(const std::string& name) const;
    Vec3 vec3(const std::string& name) const;
    const Json& json(const std::string& name) const;
    /// A choice param declared with ParamDecl::choiceOf<E>, as the enum.
    template <class E> E choice(const std::string& name) const {
        const std::string text = string(name);
        if (auto value = choiceFromName<E>(text))
            return *value;
        throw RunError("node \"" + nodeId_ + "\": param \"" + name + "\" holds \"" + text +
                       "\", which is not one of its choices");
    }
    Precision precision() const; ///< the `precision` param (the node must declare it)

    bool hasInput(const std::string& port) const;
    ValuePtr inputValue(const std::string& port) const;
    std::vector<ValuePtr> inputValues(const std::string& port) const;
    template <class T> std::shared_ptr<const T> input(const std::string& port) const {
        return checkedCast<T>(inputValue(port), port);
    }
    template <class T> std::vector<std::shared_ptr<const T>> inputs(const std::string& port) const {
        std::vector<std::shared_ptr<const T>> out;
        for (auto& v : inputValues(port))
            out.push_back(checkedCast<T>(v, port));
        return out;
    }

    void setOutput(const std::string& port, ValuePtr value);
    const std::map<std::string, ValuePtr>& outputs() const { return outputs_; }

    /// Adds to a counter reported in stats.json.
    void count(const std::string& name, double amount) { counters_[name] += amount; }
    const std::map<std::string, double>& counters() const { return counters_; }
    /// A decision the node took about the work it skipped or did (shown by explain/stats).
    void note(std::string decision) { notes_.push_back(std::move(decision)); }
    const std::vector<std::string>& notes() const { return notes_; }

    /// For a source whose NodeDecl::faceShares said it can: the share of its faces to make
    /// instead of the whole mesh, or nothing.
    const std::optional<FaceSharePart>& faceShare() const { return faceShare_; }
    void setFaceShare(std::optional<FaceSharePart> share) { faceShare_ = share; }

    /// Resolves a path written in the graph against the graph file's folder.
    std::filesystem::path resolvePath(const std::string& path) const;
    /// The run's output folder (sinks write here).
    const std::filesystem::path& outputDir() const { return outputDir_; }

private:
    template <class T>
    std::shared_ptr<const T> checkedCast(const ValuePtr& v, const std::string& port) const {
        auto typed = std::dynamic_pointer_cast<const T>(v);
        if (!typed)
            throw RunError("node \"" + nodeId_ + "\": input \"" + port +
                           "\" holds a value of the wrong kind");
        return typed;
    }

    std::string nodeId_;
    const NodeDecl& decl_;
    Json params_;
    std::map<std::string, std::vector<ValuePtr>> inputs_;
    std::map<std::string, ValuePtr> outputs_;
    std::map<std::string, double> counters_;
    std::vector<std::string> notes_;
    int threads_;
    std::filesystem::path graphDir_;
    std::filesystem::path outputDir_;
    std::optional<FaceSharePart> faceShare_;
};

} // namespace rf
