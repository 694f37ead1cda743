#pragma once
/// \file batch.hpp
/// Several inputs in one call of `riemesh image` and `riemesh domain`: --jobs N (files at once,
/// default all cores), --shard K/N (the K-th of N slices of the sorted input list, for Slurm job
/// arrays and GNU parallel), --skip-existing (resume an interrupted batch), output names per file
/// ({stem} in an output option), one progress line per file, a summary, and exit status 1 when a
/// file failed. Each file runs exactly as a single call would: the same outputs bit for bit.

#include "command.hpp"

#include <CLI/CLI.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace riemesh::cli {

/// The batch options as given on the command line.
struct BatchOptions {
    int jobs = 0;               ///< --jobs: files processed at once (0 = all cores)
    std::string shard;          ///< --shard K/N ("" = every file)
    bool skipExisting = false;  ///< --skip-existing: skip files whose outputs are all newer than the input
};

/// Adds --jobs, --shard and --skip-existing to `cmd` (group "Batch").
void addBatchOptions(CLI::App& cmd, BatchOptions& b);

/// True when the call is a batch: several inputs or any batch option.
bool isBatch(std::size_t inputCount, const BatchOptions& b);

/// Slice `index` of `count` (0 <= index < count).
struct Shard {
    std::size_t index = 0;  ///< which slice, 0-based
    std::size_t count = 1;  ///< number of slices
};

/// Parses "K/N" (integers, N >= 1, 0 <= K <= N; K = N is slice 0, so Slurm arrays numbered
/// 0..N-1 and 1..N both cover every slice once); throws UsageError naming --shard otherwise.
Shard parseShard(const std::string& spec);

/// The inputs sorted (byte order) without repeats, then the files i with i mod count == index.
std::vector<std::string> shardOf(std::vector<std::string> inputs, const Shard& shard);

/// `pattern` with each "{stem}" replaced by the file name of `input` without its extension.
std::string expandStem(const std::string& pattern, const std::string& input);

/// Throws UsageError unless `pattern` is empty, contains "{stem}", or there is one input:
/// "<command>: <option> names one file but N inputs were given; put {stem} in it ...".
void requirePerFileName(const std::string& command, const std::string& option, const std::string& pattern,
                        std::size_t inputCount);

/// Throws core::InputError "<path>: is a directory, not <what>" (or "no such file") unless
/// `path` is a regular file.
void requireInputFile(const std::string& path, const char* what);

/// Throws core::InputError "<dir>: --outdir is not an existing directory" or "<dir>: --outdir
/// cannot be written (<reason>)" unless a file can be created in `dir` (tried, then removed).
void requireWritableDirectory(const std::string& dir);

/// True when every file in `outputs` exists and was modified after `input` (--skip-existing).
bool upToDate(const std::string& input, const std::vector<std::string>& outputs);

/// A batch: the files and what to do with one of them.
struct BatchJob {
    std::string command;              ///< "image" or "domain", the prefix of messages
    std::vector<std::string> inputs;  ///< as given (sorted and deduplicated here)
    std::string outdir;               ///< --outdir ("" = none): must be a writable directory
    /// The options naming one output file, {option, value}: each must be empty or hold {stem}
    /// when there are several inputs (requirePerFileName).
    std::vector<std::pair<std::string, std::string>> fileOptions;
    /// Every output file the run of `input` writes; may throw UsageError for a bad name.
    std::function<std::vector<std::string>(const std::string& input)> outputs;
    /// Called once before the files run with the threads one file may use, max(1, cores / jobs)
    /// (e.g. to size a library's thread pool); may be empty.
    std::function<void(int threadsPerJob)> setThreads;
    /// Runs one file, printing through print(ctx, ...); throws to fail that file only.
    std::function<void(const std::string& input, const Context& ctx)> run;
};

/// What a batch did.
struct BatchSummary {
    std::size_t files = 0;    ///< files in this shard
    std::size_t written = 0;  ///< files whose outputs were written
    std::size_t skipped = 0;  ///< up to date (--skip-existing)
    std::size_t failed = 0;   ///< files that failed (each reported on stderr)
    int jobs = 1;             ///< files processed at once
    double seconds = 0;       ///< wall-clock time of the batch
};

/// Runs the batch: checks the output options (UsageError) and the output directory
/// (core::InputError), checks that no two inputs write the same output (UsageError), takes this
/// shard's slice, runs the files on the jobs' threads (each with its own Context: transcript,
/// label, threads = max(1, cores / jobs)), prints one block per finished file on stdout
/// ("[k/N] " before its first line) or one error line per failed file on stderr
/// ("riemesh: [k/N] FILE: why"), then the summary line. Throws ExitStatus(1) when a file failed.
BatchSummary runBatch(const BatchJob& job, const BatchOptions& options, const Context& ctx);

}  // namespace riemesh::cli
