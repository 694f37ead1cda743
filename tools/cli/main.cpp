/// \file main.cpp
/// The `riemesh` command line: one binary, one subcommand per job.
/// Exit status: 0 success, 1 bad input (the message names the file, place and problem),
/// 2 usage error (unknown command or option, with the closest valid one suggested).

#include "command.hpp"
#include "imaging_plugin.hpp"
#include "metric_design.hpp"
#include "suggest.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using riemesh::cli::closest;

std::vector<std::string> optionNames(const CLI::App* app) {
    std::vector<std::string> names;
    for (const CLI::Option* o : app->get_options()) {
        for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
        for (const std::string& s : o->get_snames()) names.push_back("-" + s);
    }
    return names;
}

std::vector<std::string> commandNames(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(s->get_name());
    return names;
}

/// Explains an ExtrasError: the first unexpected command or option, with a suggestion.
std::string explainExtras(const CLI::App& app, int argc, char** argv) {
    const std::vector<std::string> commands = commandNames(app);
    const CLI::App* chosen = nullptr;
    for (const CLI::App* s : app.get_subcommands()) chosen = s;
    std::vector<std::string> known = optionNames(&app);
    if (chosen) {
        const auto more = optionNames(chosen);
        known.insert(known.end(), more.begin(), more.end());
    }
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (!chosen && !a.empty() && a[0] != '-') {
            const std::string c = closest(a, commands);
            return "unknown command '" + a + "'" + (c.empty() ? "" : "; did you mean '" + c + "'?");
        }
        if (a.rfind("-", 0) != 0 || a == "-" || a == "--") continue;
        if (a.size() > 1 && (std::isdigit((unsigned char)a[1]) || a[1] == '.')) continue;  // a negative number
        a = a.substr(0, a.find('='));
        if (std::find(known.begin(), known.end(), a) != known.end()) continue;
        const std::string c = closest(a, known);
        return "unknown option '" + a + "'" + (c.empty() ? "" : "; did you mean '" + c + "'?");
    }
    return "";
}

/// The commands of the executable itself; any other command (and the full command list) needs
/// the imaging module.
bool isCoreCommand(const std::string& name) {
    static const char* const kCore[] = {"adapt",  "check",    "convert", "distance",
                                        "domain", "optimize", "quality", "sample"};
    return std::find(std::begin(kCore), std::end(kCore), name) != std::end(kCore);
}

/// True unless the command line runs one of the executable's own commands or only asks for
/// the version: then OpenCV is never loaded (see imaging_plugin.hpp).
bool needsImagingCommands(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--version") return false;
        if (a == "-v" || a == "--verbose") continue;
        return a.empty() || a[0] == '-' || !isCoreCommand(a);
    }
    return true;  // no command: the usage message lists them all
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"riemesh " RIEMESH_VERSION ": geodesic / Riemannian meshing for 2D domains and images"};
    app.set_version_flag("--version", std::string("riemesh ") + RIEMESH_VERSION);
    app.name("riemesh");
    app.require_subcommand(1);
    riemesh::cli::Context ctx;
    app.add_flag("-v,--verbose", ctx.verbose, "print each stage with its time on stderr");
    app.footer("Run 'riemesh <command> --help' for the options of a command.");

    // Every subcommand: declare registerX in command.hpp, implement it in cmd_x.cpp (listed in
    // tools/cli/CMakeLists.txt) and call it here, or from imaging_commands.cpp when it needs OpenCV.
    riemesh::cli::registerCheck(app, ctx);
    riemesh::cli::registerDistance(app, ctx);
    riemesh::cli::registerConvert(app, ctx);
    riemesh::cli::registerQuality(app, ctx);
    riemesh::cli::registerOptimize(app, ctx);
    riemesh::cli::registerDomain(app, ctx);
    riemesh::cli::registerSample(app, ctx);
    riemesh::cli::registerAdapt(app, ctx);
    if (needsImagingCommands(argc, argv)) {
        try {
            riemesh::cli::imagingPlugin().registerCommands(app, ctx);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "riemesh: %s\n", e.what());
            return 1;
        }
    }
    for (CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) s->fallthrough();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ExtrasError& e) {
        const std::string why = explainExtras(app, argc, argv);
        std::fprintf(stderr, "riemesh: %s\n", why.empty() ? e.what() : why.c_str());
        return 2;
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);
        const std::string why = explainExtras(app, argc, argv);
        std::fprintf(stderr, "riemesh: %s\n", why.empty() ? e.what() : why.c_str());
        return 2;
    } catch (const riemesh::cli::UsageError& e) {
        std::fprintf(stderr, "riemesh: %s\n", e.what());
        return 2;
    } catch (const riemesh::core::InputError& e) {
        std::fprintf(stderr, "riemesh: %s\n", e.what());
        return 1;
    } catch (const riemesh::cli::ExitStatus& e) {
        std::fflush(stdout);  // the report it refers to comes first, also when both go to one pipe
        std::fprintf(stderr, "riemesh: %s\n", e.what());
        return e.status();
    } catch (const riemesh::cli::ModuleError& e) {
        std::fprintf(stderr, "riemesh: %s\n", e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "riemesh: out of memory (the input is too large for this machine)\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "riemesh: internal error: %s\n", e.what());
        return 1;
    }
    return 0;
}
