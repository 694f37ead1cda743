#pragma once
/// \file command.hpp
/// The frame shared by every `riemesh` subcommand: a context (verbosity, stage timing)
/// and one registration function per subcommand.
///
/// A subcommand registers itself on the top-level CLI11 app, declares its options, and
/// does its work in the CLI11 callback. It reports bad input by throwing
/// riemesh::core::InputError (exit status 1) and usage errors by throwing CLI::ValidationError
/// or UsageError below (exit status 2). A command that did its work but must still end with a
/// non-zero status (`quality` on an invalid mesh: 3) throws ExitStatus. Outputs are written
/// through core's atomic writers so a failed run leaves no partial file.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

namespace riemesh::cli {

/// A usage mistake found after parsing (inconsistent options); exit status 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The command finished (its outputs are written) but ends with exit status `status()`;
/// main prints "riemesh: <what>" on stderr.
class ExitStatus : public std::runtime_error {
public:
    ExitStatus(int status, const std::string& what) : std::runtime_error(what), status_(status) {}
    int status() const { return status_; }

private:
    int status_;
};

/// A CLI11 check accepting exactly the names the library's parser accepts (`parse`, one of the
/// parseX functions of an enum's header); the parser's message, which lists the valid names,
/// is the usage error.
template <class Parse>
CLI::Validator namedValue(Parse parse) {
    return CLI::Validator(
        [parse](std::string& s) -> std::string {
            try {
                parse(s);
                return {};
            } catch (const std::exception& e) {
                return e.what();
            }
        },
        "");
}

/// Shared state of one `riemesh` invocation, or of one file of a batch (batch.hpp).
struct Context {
    bool verbose = false;  ///< -v: print each stage with its time on stderr
    /// Set for one file of a batch: its standard-output lines collect here and are printed
    /// together when the file ends, so parallel files never interleave. Null: print directly.
    std::string* transcript = nullptr;
    /// Set for one file of a batch: "[k/N] FILE", the prefix of its stderr lines (-v stages).
    std::string label;
    /// Threads one command (one file of a batch) may use for its own work: 0 = all cores; a
    /// batch of J jobs on C cores sets max(1, C / J), so jobs x threads does not oversubscribe.
    int threads = 0;
};

/// printf-style output of a command: to standard output, or appended to ctx.transcript when
/// set. Either way under the process's output lock, so lines of parallel jobs never mix.
void print(const Context& ctx, const char* format, ...) __attribute__((format(printf, 2, 3)));

/// Writes `text` (whole lines) to `stream` (stdout or stderr) under the process's output lock.
void writeLines(std::FILE* stream, const std::string& text);

/// Times one stage of a command; with -v prints "riemesh: <name>: <seconds> s" on stderr
/// when it ends (nothing when it ends by an exception).
class Stage {
public:
    Stage(const Context& ctx, std::string name);
    ~Stage();
    Stage(const Stage&) = delete;
    Stage& operator=(const Stage&) = delete;
    /// Seconds since the stage began.
    double seconds() const;
    /// With -v prints "riemesh: <name>: <seconds> s" on stderr (a stage timed elsewhere, e.g. by the library).
    static void report(const Context& ctx, const std::string& name, double seconds);

private:
    const Context& ctx_;
    std::string name_;
    std::chrono::steady_clock::time_point start_;
    int uncaught_;
};

// One registration function per subcommand (implemented in cmd_<name>.cpp):
void registerCheck(CLI::App& app, const Context& ctx);
void registerDistance(CLI::App& app, const Context& ctx);
void registerConvert(CLI::App& app, const Context& ctx);
void registerMetric(CLI::App& app, const Context& ctx);
void registerImage(CLI::App& app, const Context& ctx);
void registerQuality(CLI::App& app, const Context& ctx);
void registerOptimize(CLI::App& app, const Context& ctx);
void registerDomain(CLI::App& app, const Context& ctx);
void registerSample(CLI::App& app, const Context& ctx);
void registerTerrain(CLI::App& app, const Context& ctx);
void registerEncode(CLI::App& app, const Context& ctx);
void registerDecode(CLI::App& app, const Context& ctx);

}  // namespace riemesh::cli
