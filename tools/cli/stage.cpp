#include "command.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <vector>

namespace riemesh::cli {

namespace {

std::mutex& outputLock() {
    static std::mutex m;
    return m;
}

}  // namespace

void print(const Context& ctx, const char* format, ...) {
    va_list args;
    va_start(args, format);
    va_list again;
    va_copy(again, args);
    const int n = std::vsnprintf(nullptr, 0, format, args);
    va_end(args);
    std::vector<char> text(std::size_t(std::max(n, 0)) + 1);
    std::vsnprintf(text.data(), text.size(), format, again);
    va_end(again);
    if (ctx.transcript)
        ctx.transcript->append(text.data());
    else
        writeLines(stdout, text.data());
}

void writeLines(std::FILE* stream, const std::string& text) {
    const std::lock_guard<std::mutex> lock(outputLock());
    std::fputs(text.c_str(), stream);
    std::fflush(stream);
}

Stage::Stage(const Context& ctx, std::string name)
    : ctx_(ctx),
      name_(std::move(name)),
      start_(std::chrono::steady_clock::now()),
      uncaught_(std::uncaught_exceptions()) {}

Stage::~Stage() {
    if (std::uncaught_exceptions() == uncaught_) report(ctx_, name_, seconds());
}

void Stage::report(const Context& ctx, const std::string& name, double seconds) {
    if (!ctx.verbose) return;
    char line[64];
    std::snprintf(line, sizeof line, ": %.3f s\n", seconds);
    writeLines(stderr, "riemesh: " + (ctx.label.empty() ? "" : ctx.label + ": ") + name + line);
}

double Stage::seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace riemesh::cli
