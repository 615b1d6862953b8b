// rasterflow: run, check, explain and list RasterFlow graphs.
#include "apps/Commands.h"
#include "apps/Distributed.h"
#include "apps/VtkCommands.h"
#include "apps/Compare.h"
#include "apps/Report.h"

#include "core/Memory.h"
#include "core/engine/Suggest.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>

#include <iostream>
#include <optional>

namespace {

void addPluginOptions(CLI::App* cmd, rf::cli::PluginOptions& o) {
    cmd->add_option("--plugin", o.plugins,
                    "load a plugin: a FILE (a path with a '/' or ending in .so) or a NAME, the "
                    "file rfplugin_NAME.so on the plugin path (repeatable)");
    cmd->add_option("--plugin-path", o.pluginPaths,
                    "look plugin names up in folder DIR first, before RASTERFLOW_PLUGIN_PATH, "
                    "the executable's folder and the installed plugin folder (repeatable)");
}

void addGraphOptions(CLI::App* cmd, rf::cli::GraphOptions& o, bool overrides) {
    cmd->add_option("GRAPH", o.graph, "graph file (JSON, format rasterflow/1)")->required();
    if (overrides) {
        cmd->add_option("--set", o.sets,
                        "override a param: NODE.PARAM=JSON (a bare word is a string), repeatable");
        cmd->add_option("--swap", o.swaps,
                        "replace a node's type: NODE=TYPE (its ports must fit the links)");
        cmd->add_option("--probe", o.probes,
                        "also save the value on NODE.PORT (into DIR/probes/), repeatable");
        cmd->add_flag("--no-prune", o.noPrune, "run every node, even those nothing reads");
    }
    addPluginOptions(cmd, o);
    cmd->add_option("--max-memory", o.maxMemory,
                    "refuse, before running, a graph whose estimated memory exceeds SIZE "
                    "(bytes, or with K, M, G, T: 512M, 2G; default three quarters of the "
                    "physical memory)");
}

/// Messages that carry no "error:" tag yet (no location) get one.
std::string withErrorTag(const std::string& message) {
    return message.find("error: ") == std::string::npos ? "error: " + message : message;
}

} // namespace

int main(int argc, char** argv) {
    rf::keepFreedMemory();
    // A write past the file size limit (ulimit -f) would end the process by SIGXFSZ without a
    // word; ignored, the write fails with "File too large" and the error names the file.
    std::signal(SIGXFSZ, SIG_IGN);
    rf::cli::installStopHandler();
    CLI::App app{"RasterFlow: the classic 3-D graphics pipeline as a graph of nodes.\n"
                 "Exit codes: 0 success, 2 bad input (graph, params, mesh file, command line),\n"
                 "1 failure while running.",
                 "rasterflow"};
    app.require_subcommand(1);
    app.set_version_flag("--version",
                         "rasterflow " RASTERFLOW_VERSION " (plugin ABI " +
                             std::to_string(rf::kPluginAbiVersion) + ")",
                         "print the version and exit");
    app.set_help_all_flag("--help-all", "help for every verb");

    rf::cli::RunOptions run;
    auto* runCmd = app.add_subcommand("run", "run a graph: write what its sinks and probes "
                                             "produce, and stats.json, into DIR");
    addGraphOptions(runCmd, run, true);
    runCmd->add_option("-o,--output", run.outDir, "output folder (default out/<graph name>/)");
    runCmd->add_option("--threads", run.threads, "worker threads for the stages that split work")
        ->check(CLI::Range(1, 256));
    runCmd->add_option("--repeat", run.repeat, "run N times; stats.json gives median times")
        ->check(CLI::Range(1, 10000));
    runCmd->add_flag("-q,--quiet", run.quiet, "print nothing on success");
    runCmd->add_option("--sweep", run.sweep,
                       "a sequence: NODE.PARAM=START:STOP:STEP (STOP left out) or "
                       "NODE.PARAM=V1,V2,...; one frame per value (frame_0000.png, ...), the "
                       "stages the param does not change computed once");
    runCmd->add_flag("--report", run.report,
                     "also write report.html: the graph, times, counters and images in one "
                     "self-contained page");

    rf::cli::GraphOptions validate;
    auto* validateCmd = app.add_subcommand(
        "validate", "check a graph (types, params, links, spaces, cycles) without running it");
    addGraphOptions(validateCmd, validate, true);

    rf::cli::ExplainOptions explain;
    auto* explainCmd = app.add_subcommand(
        "explain", "print the execution order, and which nodes do not run and why");
    addGraphOptions(explainCmd, explain, true);
    explainCmd->add_flag("--dot", explain.dot, "print the graph as Graphviz DOT instead");
    explainCmd->add_option("--svg", explain.svg,
                           "also write the graph as SVG into FILE (Graphviz's dot -Tsvg)");
    explainCmd->add_flag("--static", explain.staticOnly,
                         "do not run the graph: omit the decisions that depend on its data");

    rf::cli::PluginOptions nodePlugins;
    bool json = false;
    auto* nodesCmd = app.add_subcommand("nodes", "list every node type with its ports and params");
    nodesCmd->add_flag("--json", json, "as JSON");
    addPluginOptions(nodesCmd, nodePlugins);

    rf::cli::CompareOptions compare;
    auto* compareCmd = app.add_subcommand(
        "compare", "run every variant of a graph on the same inputs; time each and measure it "
                   "against a reference (compare.csv, compare.json, diff/, tradeoff.png); under "
                   "mpirun the variants are spread over the ranks");
    compareCmd->add_option("GRAPH", compare.graph, "graph file")->required();
    compareCmd->add_option("--swap", compare.swaps,
                           "NODE=TYPE_A,TYPE_B,...: one variant per type (repeatable: the "
                           "variants are the product of every --swap and --set)");
    compareCmd->add_option("--set", compare.sets,
                           "NODE.PARAM=V1,V2,...: one variant per value (JSON or a bare word)");
    compareCmd->add_option("--variant", compare.variants,
                           "one explicit variant: \"NODE=TYPE; NODE.PARAM=JSON; ...\" (swaps and "
                           "sets that go together), repeatable; added after the --swap/--set "
                           "product (which is left out when only --variant is given)");
    compareCmd
        ->add_option("--color-threshold", compare.colorThreshold,
                     "diff images and color_diff_pixels: 8-bit levels a channel may differ "
                     "by and count as equal (default 0: the PNG value differs)")
        ->check(CLI::Range(0, 255));
    compareCmd
        ->add_option("--depth-threshold", compare.depthThreshold,
                     "diff images and depth_diff_pixels: depth difference counted as equal "
                     "(default 0)")
        ->check(CLI::Range(0.0, 1.0));
    compareCmd->add_option("--reference", compare.reference,
                           "\"exact\" (default: variant 0, from each node type's exact "
                           "counterpart: float64, analytic clipping, ray casting, per-pixel "
                           "shading) or a variant's number (1..N, as listed) or label");
    compareCmd
        ->add_option("--metric", compare.metric,
                     "error plotted in tradeoff.png: auto (id mismatches when they differ "
                     "between variants, else colour), id_mismatch_percent or color_mean_error")
        ->check(CLI::IsMember({"auto", "id_mismatch_percent", "color_mean_error"}));
    compareCmd
        ->add_option("--repeat", compare.repeat,
                     "the fewest timed rounds (each runs every variant's changed stages once, "
                     "interleaved ABAB...); times are medians with a 95 % interval")
        ->check(CLI::Range(1, 1000));
    compareCmd
        ->add_option("--max-runs", compare.maxRuns,
                     "the most timed rounds: rounds stop earlier when every variant's interval "
                     "is within --target of its median")
        ->check(CLI::Range(1, 10000));
    compareCmd
        ->add_option("--target", compare.targetPercent,
                     "the interval's half-width to reach, in % of the median")
        ->check(CLI::Range(0.1, 100.0));
    compareCmd->add_option("--pick", compare.pick,
                           "a budget, METRIC OP VALUE (OP: >=, <=, >, <), e.g. 'psnr_db>=40' or "
                           "'id_mismatch_percent<=0.1' (or OP VALUE alone for --metric's "
                           "error): print the fastest variant that meets it, and the next best");
    compareCmd->add_option("--threads", compare.threads, "worker threads")
        ->check(CLI::Range(1, 256));
    compareCmd->add_option("-o,--output", compare.outDir,
                           "output folder (default out/<graph name>-compare/)");
    compareCmd->add_flag("-q,--quiet", compare.quiet,
                         "no progress on stderr (the table still goes to stdout)");
    compareCmd->add_flag("--report", compare.report,
                         "also write report.html: the variants table, the error-against-time "
                         "plot and each variant's images in one self-contained page");
    addPluginOptions(compareCmd, compare);
    compareCmd->add_option("--max-memory", compare.maxMemory,
                           "refuse, before running, a variant whose estimated memory exceeds "
                           "SIZE (as for run)");

    auto addWindowOptions = [](CLI::App* cmd, rf::cli::WindowArgs& w) {
        cmd->add_option("--screenshot", w.screenshot,
                        "render off-screen into FILE.png and exit (headless: under xvfb-run -a)");
        cmd->add_option("--size", w.size, "window size WxH in pixels, e.g. 1600x500");
    };

    rf::cli::ViewOptions view;
    auto* viewCmd = app.add_subcommand(
        "view", "show a .vtp, .vti, .pvd or a run folder in a VTK window (needs VTK)");
    viewCmd->add_option("PATH", view.path, "a VTK file, a run.pvd or a run folder")->required();
    addWindowOptions(viewCmd, view);

    rf::cli::InspectOptions inspect;
    auto* inspectCmd = app.add_subcommand(
        "inspect", "run a graph and show its stages side by side: object, world, camera, clip "
                   "and screen geometry and the framebuffer (needs VTK)");
    addGraphOptions(inspectCmd, inspect, true);
    inspectCmd->add_option("--sink", inspect.sink,
                           "with several sinks, show the branch that ends in sink NODE "
                           "(default: the last sink in pipeline order)");
    addWindowOptions(inspectCmd, inspect);

    rf::cli::ReportOptions report;
    auto* reportCmd = app.add_subcommand(
        "report", "write report.html for an existing run or compare output folder (from its "
                  "stats.json or compare.json and the images there)");
    reportCmd->add_option("DIR", report.dir, "a folder written by run or compare")->required();
    addPluginOptions(reportCmd, report);

    if (argc > 1 && argv[1][0] != '-') {
        std::vector<std::string> verbs;
        for (auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
            verbs.push_back(sub->get_name());
        if (std::find(verbs.begin(), verbs.end(), argv[1]) == verbs.end()) {
            std::string list;
            for (auto& v : verbs)
                list += (list.empty() ? "" : ", ") + v;
            std::cerr << "error: unknown verb \"" << argv[1] << "\""
                      << rf::didYouMean(argv[1], verbs) << "; the verbs are " << list
                      << "\n(rasterflow --help)\n";
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "error: " << e.what() << "\n(rasterflow --help, or rasterflow VERB --help)\n";
        return 2;
    }

    const std::string commandLine = rf::cli::commandLineText(argc, argv);
    run.commandLine = compare.commandLine = report.commandLine = commandLine;
    // Started by mpirun: `run` renders sort-last over the ranks, `compare` spreads its variants
    // over them (MPI from here to the end of
    // main, so the error handlers below still run inside it).
    std::optional<rf::cli::MpiSession> mpi;
    try {
        if ((*runCmd || *compareCmd) && rf::cli::launcherWorldSize() > 0 &&
            (rf::cli::builtWithMpi() || rf::cli::launcherWorldSize() > 1)) {
            mpi.emplace();
            if (rf::cli::builtWithMpi() && !mpi->active())
                throw rf::RunError("error: started by mpirun, but MPI_Init failed");
            return *runCmd ? rf::cli::distributedRunCommand(run, std::cout, *mpi)
                           : rf::cli::distributedCompareCommand(compare, std::cout, *mpi);
        }
        if (*reportCmd)
            return rf::cli::reportCommand(report, std::cout);
        if (*runCmd)
            return rf::cli::runCommand(run, std::cout);
        if (*validateCmd)
            return rf::cli::validateCommand(validate, std::cout);
        if (*explainCmd)
            return rf::cli::explainCommand(explain, std::cout);
        if (*compareCmd)
            return rf::cli::compareCommand(compare, std::cout);
        if (*nodesCmd)
            return rf::cli::nodesCommand(nodePlugins, json, std::cout);
        if (*viewCmd)
            return rf::cli::viewCommand(view, std::cout, std::cerr);
        if (*inspectCmd)
            return rf::cli::inspectCommand(inspect, std::cout, std::cerr);
    } catch (const rf::InputError& e) {
        std::cerr << withErrorTag(rf::cli::withTargetPaths(e.what())) << "\n";
        return 2;
    } catch (const rf::RunError& e) {
        std::cerr << withErrorTag(rf::cli::withTargetPaths(e.what())) << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "error: " << rf::cli::withTargetPaths(e.what()) << "\n";
        return 1;
    }
    return 2;
}
