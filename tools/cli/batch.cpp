#include "batch.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>
#include <thread>

#include <sched.h>
#include <unistd.h>

namespace riemesh::cli {

namespace fs = std::filesystem;

namespace {

/// The cores this process may run on: its CPU affinity (what Slurm, cgroups' cpusets and taskset
/// grant), else std::thread::hardware_concurrency; at least 1.
int availableCores() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (::sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

/// Parses a whole non-negative decimal integer; false otherwise.
bool parseCount(const std::string& s, std::size_t& out) {
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return false;
    out = std::stoul(s);
    return true;
}

/// `why` with the file named first (library messages usually start with it already).
std::string namingFile(const std::string& input, const std::string& why) {
    return why.rfind(input, 0) == 0 ? why : input + ": " + why;
}

/// Runs job.run on one input; returns "" on success, else the error line's text.
std::string runOne(const BatchJob& job, const std::string& input, const Context& ctx) {
    try {
        job.run(input, ctx);
        return {};
    } catch (const core::InputError& e) {
        return namingFile(input, e.what());
    } catch (const UsageError& e) {
        return namingFile(input, e.what());
    } catch (const std::bad_alloc&) {
        return input + ": out of memory (the input is too large for this machine, or for this many --jobs)";
    } catch (const std::exception& e) {
        return input + ": internal error: " + e.what();
    }
}

/// Throws UsageError when two inputs would write the same output file.
void requireDistinctOutputs(const std::string& command, const std::vector<std::string>& inputs,
                            const std::vector<std::vector<std::string>>& outputs) {
    std::map<std::string, std::string> writer;  // normalised output path -> input writing it
    for (std::size_t i = 0; i < inputs.size(); ++i)
        for (const std::string& o : outputs[i]) {
            const std::string key = fs::absolute(o).lexically_normal().string();
            const auto [at, fresh] = writer.emplace(key, inputs[i]);
            if (!fresh)
                throw UsageError(command + ": " + at->second + " and " + inputs[i] + " would both write " + o +
                                 "; use --outdir or {stem} in the output names to separate them");
        }
}

/// Prints the summary line; throws ExitStatus(1) naming the failed files when there are any.
void finishBatch(const std::string& command, const BatchSummary& sum, const Shard& shard, std::size_t allFiles,
                 std::vector<std::string> failedFiles) {
    char line[256];
    std::snprintf(line, sizeof line, "riemesh %s: %zu file%s, %zu written, %zu skipped, %zu failed, %.2f s (%d job%s",
                  command.c_str(), sum.files, sum.files == 1 ? "" : "s", sum.written, sum.skipped, sum.failed,
                  sum.seconds, sum.jobs, sum.jobs == 1 ? "" : "s");
    std::string text = line;
    if (shard.count > 1)
        text += ", shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + " of " +
                std::to_string(allFiles) + " files";
    writeLines(stdout, text + ")\n");
    if (failedFiles.empty()) return;
    std::sort(failedFiles.begin(), failedFiles.end());
    std::string names;
    const std::size_t shown = std::min<std::size_t>(failedFiles.size(), 5);
    for (std::size_t i = 0; i < shown; ++i) names += (i ? ", " : "") + failedFiles[i];
    if (shown < failedFiles.size()) names += ", ...";
    throw ExitStatus(1, command + ": " + std::to_string(failedFiles.size()) + " of " + std::to_string(sum.files) +
                            " files failed (" + names + ")");
}

}  // namespace

void addBatchOptions(CLI::App& cmd, BatchOptions& b) {
    const std::string group = "Batch (several inputs)";
    cmd.add_option("--jobs", b.jobs, "files processed at once (default: all the cores this process may use)")
        ->check(CLI::Range(1, 1024))
        ->group(group);
    cmd.add_option("--shard", b.shard,
                   "K/N: only the K-th of N slices of the sorted inputs (K from 0; K = N means 0, so "
                   "--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT works for --array=0-(N-1) and 1-N)")
        ->group(group);
    cmd.add_flag("--skip-existing", b.skipExisting,
                 "skip inputs whose outputs all exist and are newer than the input (resume a batch)")
        ->group(group);
}

bool isBatch(std::size_t inputCount, const BatchOptions& b) {
    return inputCount > 1 || b.jobs > 0 || !b.shard.empty() || b.skipExisting;
}

Shard parseShard(const std::string& spec) {
    Shard s;
    if (spec.empty()) return s;
    const auto slash = spec.find('/');
    std::size_t k = 0, n = 0;
    if (slash == std::string::npos || !parseCount(spec.substr(0, slash), k) || !parseCount(spec.substr(slash + 1), n) ||
        n == 0 || k > n)
        throw UsageError("--shard must be K/N with integers N >= 1 and 0 <= K <= N (K = N means slice 0), got '" +
                         spec + "'");
    s.count = n;
    s.index = k % n;
    return s;
}

std::vector<std::string> shardOf(std::vector<std::string> inputs, const Shard& shard) {
    std::sort(inputs.begin(), inputs.end());
    inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
    std::vector<std::string> out;
    for (std::size_t i = shard.index; i < inputs.size(); i += shard.count) out.push_back(inputs[i]);
    return out;
}

std::string expandStem(const std::string& pattern, const std::string& input) {
    const std::string stem = fs::path(input).stem().string();
    std::string out = pattern;
    const std::string key = "{stem}";
    for (std::size_t at = out.find(key); at != std::string::npos; at = out.find(key, at + stem.size()))
        out.replace(at, key.size(), stem);
    return out;
}

void requirePerFileName(const std::string& command, const std::string& option, const std::string& pattern,
                        std::size_t inputCount) {
    if (pattern.empty() || inputCount <= 1 || pattern.find("{stem}") != std::string::npos) return;
    throw UsageError(command + ": " + option + " names one file but " + std::to_string(inputCount) +
                     " inputs were given; put {stem} in it (e.g. " + option + " 'out/{stem}" +
                     fs::path(pattern).extension().string() + "') or leave it out");
}

void requireInputFile(const std::string& path, const char* what) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw core::InputError(path + ": is a directory, not " + what);
    if (!fs::exists(path, ec)) throw core::InputError(path + ": no such file");
}

void requireWritableDirectory(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw core::InputError(dir + ": --outdir is not an existing directory");
    const fs::path probe = fs::path(dir) / (".riemesh-write-check-" + std::to_string(::getpid()));
    std::FILE* f = std::fopen(probe.c_str(), "wx");
    if (!f) {
        const int err = errno;
        throw core::InputError(dir + ": --outdir cannot be written (" + std::strerror(err) + ")");
    }
    std::fclose(f);
    fs::remove(probe, ec);
}

bool upToDate(const std::string& input, const std::vector<std::string>& outputs) {
    std::error_code ec;
    const auto inputTime = fs::last_write_time(input, ec);
    if (ec || outputs.empty()) return false;
    for (const std::string& o : outputs) {
        const auto t = fs::last_write_time(o, ec);
        if (ec || !(t > inputTime)) return false;
    }
    return true;
}

BatchSummary runBatch(const BatchJob& job, const BatchOptions& options, const Context& ctx) {
    const auto start = std::chrono::steady_clock::now();
    const Shard shard = parseShard(options.shard);
    for (const auto& [option, value] : job.fileOptions)
        requirePerFileName(job.command, option, value, job.inputs.size());
    if (!job.outdir.empty()) requireWritableDirectory(job.outdir);
    const std::vector<std::string> all = shardOf(job.inputs, Shard{});
    std::vector<std::vector<std::string>> allOutputs;
    for (const std::string& in : all) allOutputs.push_back(job.outputs(in));
    requireDistinctOutputs(job.command, all, allOutputs);
    std::vector<std::string> files;
    std::vector<std::vector<std::string>> outputs;
    for (std::size_t i = shard.index; i < all.size(); i += shard.count) {
        files.push_back(all[i]);
        outputs.push_back(allOutputs[i]);
    }

    BatchSummary sum;
    sum.files = files.size();
    const int cores = availableCores();
    sum.jobs =
        std::max(1, std::min(options.jobs > 0 ? options.jobs : cores, int(std::max<std::size_t>(files.size(), 1))));
    const int threadsPerJob = std::max(1, cores / sum.jobs);
    if (job.setThreads) job.setThreads(threadsPerJob);

    std::mutex doneLock;  // completion order, counts and the lines printed for it
    std::size_t done = 0;
    std::vector<std::string> failedFiles;
    const std::string of = "/" + std::to_string(files.size()) + "] ";
    auto finish = [&](const std::string& input, const std::string& transcript, const std::string& error, bool skip) {
        const std::lock_guard<std::mutex> lock(doneLock);
        const std::string tag = "[" + std::to_string(++done) + of;
        if (skip) {
            ++sum.skipped;
            writeLines(stdout, tag + input + ": skipped (outputs newer than the input)\n");
        } else if (error.empty()) {
            ++sum.written;
            writeLines(stdout, tag + transcript);
        } else {
            ++sum.failed;
            failedFiles.push_back(input);
            writeLines(stderr, "riemesh: " + tag + error + "\n");
        }
    };
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t i = next++; i < files.size(); i = next++) {
            if (options.skipExisting && upToDate(files[i], outputs[i])) {
                finish(files[i], "", "", true);
                continue;
            }
            std::string transcript;
            Context jc = ctx;
            jc.transcript = &transcript;
            jc.label = files[i];
            jc.threads = threadsPerJob;
            const std::string error = runOne(job, files[i], jc);
            finish(files[i], transcript, error, false);
        }
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < sum.jobs; ++t) threads.emplace_back(worker);
    worker();
    for (std::thread& t : threads) t.join();

    sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    finishBatch(job.command, sum, shard, all.size(), failedFiles);
    return sum;
}

}  // namespace riemesh::cli
