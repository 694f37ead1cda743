// Batches of `riemesh image` and `riemesh domain` (tools/cli/batch.hpp): the same outputs as single
// runs with 1 and 2 jobs, failures reported one line each without stopping the others, shards
// partitioning the sorted inputs, --skip-existing resuming, and bad inputs and output directories.
#include "run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

using riemesh::test::runCli;
using riemesh::test::scratchDir;
namespace fs = std::filesystem;

namespace {

std::string sample(const std::string& n) { return std::string(RIEMESH_SOURCE_DIR) + "/samples/" + n; }

/// Writes a binary PGM of w x h pixels: a tilted edge (slope `tilt`) with a ramp.
void writePgm(const std::string& path, int w, int h, double tilt) {
    std::ofstream f(path, std::ios::binary);
    f << "P5\n" << w << " " << h << "\n255\n";
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) f.put(char((c + tilt * r > 0.5 * w ? 190 : 30) + (r % 13)));
}

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Names of the files in `dir`, sorted.
std::vector<std::string> filesIn(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

/// The lines of `text` that contain `needle`.
std::size_t linesWith(const std::string& text, const std::string& needle) {
    const auto lines = linesOf(text);
    return std::size_t(std::count_if(lines.begin(), lines.end(),
                                     [&](const std::string& l) { return l.find(needle) != std::string::npos; }));
}

/// A report without what may differ between runs that compute the same mesh: times, memory,
/// output paths and the threads the run was given (a batch gives each file a share of the cores).
nlohmann::json stableReport(const std::string& path) {
    nlohmann::json j = nlohmann::json::parse(readBytes(path));
    for (const char* key : {"timingsSeconds", "seconds", "peakMemoryMB", "outputs", "threads"}) j.erase(key);
    return j;
}

/// Three images of different sizes and edges in `dir`: a.pgm, b.pgm, c.pgm.
std::vector<std::string> writeImages(const std::string& dir) {
    writePgm(dir + "/a.pgm", 40, 32, 0.6);
    writePgm(dir + "/b.pgm", 36, 36, -0.4);
    writePgm(dir + "/c.pgm", 44, 30, 1.3);
    return {"a", "b", "c"};
}

const char* kImage = " -n 90 --flip-rounds 1";  // small and quick

}  // namespace

TEST(CliBatch, ImageBatchesWriteWhatSingleRunsWrite) {
    const std::string d = scratchDir("cli_batch");
    const auto stems = writeImages(d);
    for (const char* sub : {"single", "jobs1", "jobs2"}) fs::create_directory(d + "/" + sub);
    for (const std::string& s : stems) {
        const auto r = runCli("image " + s + ".pgm --outdir single --mesh single/" + s + ".vtk -q" + kImage, d);
        ASSERT_EQ(r.status, 0) << r.err;
    }
    for (const std::string jobs : {"1", "2"}) {
        const std::string out = "jobs" + jobs;
        const auto r = runCli(
            "image c.pgm a.pgm b.pgm --outdir " + out + " --mesh '" + out + "/{stem}.vtk' --jobs " + jobs + kImage, d);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.err, "");
        EXPECT_EQ(linesWith(r.out, "/3] "), 3u) << r.out;  // one progress line per file
        EXPECT_NE(r.out.find("riemesh image: 3 files, 3 written, 0 skipped, 0 failed"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("(" + jobs + (jobs == "1" ? " job)" : " jobs)")), std::string::npos) << r.out;
        for (const std::string& s : stems) {
            for (const std::string ext : {".svg", ".render.png", ".vtk"})
                EXPECT_EQ(readBytes(d + "/" + out + "/" + s + ext), readBytes(d + "/single/" + s + ext))
                    << out << "/" << s << ext;
            EXPECT_EQ(stableReport(d + "/" + out + "/" + s + ".report.json"),
                      stableReport(d + "/single/" + s + ".report.json"));
        }
    }
    fs::remove_all(d);
}

TEST(CliBatch, DomainBatchesWriteWhatSingleRunsWrite) {
    const std::string d = scratchDir("cli_batch_domain");
    const std::string opts = " --min-angle 25 --size 0.3";
    const std::vector<std::string> stems{"key", "square_hole", "unit_square"};
    fs::create_directory(d + "/single");
    fs::create_directory(d + "/batch");
    std::string inputs = "domain";
    for (const std::string& s : stems) {
        const auto r = runCli(
            "domain " + sample(s + ".poly") + opts + " -o single/" + s + ".msh --report single/" + s + ".json", d);
        ASSERT_EQ(r.status, 0) << r.err;
        inputs.append(" ").append(sample(s + ".poly"));
    }
    const auto r = runCli(inputs + opts + " --jobs 2 --outdir batch -o '{stem}.msh' --report '{stem}.json'", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(linesWith(r.out, "/3] "), 3u) << r.out;
    for (const std::string& s : stems) {
        EXPECT_EQ(readBytes(d + "/batch/" + s + ".msh"), readBytes(d + "/single/" + s + ".msh")) << s;
        EXPECT_EQ(stableReport(d + "/batch/" + s + ".json"), stableReport(d + "/single/" + s + ".json")) << s;
    }
    fs::remove_all(d);
}

TEST(CliBatch, AFailingFileIsReportedAndTheOthersFinish) {
    const std::string d = scratchDir("cli_batch_fail");
    writeImages(d);
    { std::ofstream(d + "/bad.png") << "this is not an image\n"; }
    const auto r = runCli("image a.pgm bad.png b.pgm c.pgm --jobs 2 --outdir ." + std::string(kImage), d);
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_EQ(linesOf(r.err).size(), 2u) << r.err;  // the file's line and the final count
    EXPECT_EQ(linesWith(r.err, "bad.png: not an image format"), 1u) << r.err;
    EXPECT_NE(r.err.find("riemesh: image: 1 of 4 files failed (bad.png)"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("4 files, 3 written, 0 skipped, 1 failed"), std::string::npos) << r.out;
    for (const std::string s : {"a", "b", "c"})
        for (const std::string ext : {".svg", ".render.png", ".report.json"})
            EXPECT_TRUE(fs::exists(d + "/" + s + ext));
    for (const std::string ext : {".svg", ".render.png", ".report.json"}) EXPECT_FALSE(fs::exists(d + "/bad" + ext));
    fs::remove_all(d);
}

TEST(CliBatch, BadInputsGetOneLineEachAndLeaveNothingBehind) {
    const std::string d = scratchDir("cli_batch_bad");
    writePgm(d + "/good.pgm", 32, 32, 0.5);
    fs::create_directory(d + "/folder.png");
    { std::ofstream(d + "/empty.png"); }
    { std::ofstream(d + "/zero_rows.pgm", std::ios::binary) << "P5\n16 0\n255\n"; }
    {
        const std::string png = readBytes(sample("coins.png"));
        std::ofstream(d + "/truncated.png", std::ios::binary) << png.substr(0, png.size() / 3);
    }
    fs::create_directory(d + "/out");
    const std::vector<std::string> bad{"empty.png", "folder.png", "missing.png", "truncated.png", "zero_rows.pgm"};
    std::string inputs = "image good.pgm";
    for (const std::string& b : bad) inputs += " " + b;
    const auto r = runCli(inputs + " --outdir out" + kImage, d);
    EXPECT_EQ(r.status, 1) << r.out << r.err;
    EXPECT_EQ(linesOf(r.err).size(), bad.size() + 1) << r.err;
    for (const std::string& b : bad) EXPECT_EQ(linesWith(r.err, "] " + b + ": "), 1u) << b << "\n" << r.err;
    EXPECT_NE(r.err.find("folder.png: is a directory"), std::string::npos) << r.err;
    EXPECT_EQ(filesIn(d + "/out"), (std::vector<std::string>{"good.render.png", "good.report.json", "good.svg"}));
    // The same inputs one at a time fail with the same one line, exit status 1 and nothing written.
    for (const std::string& b : bad) {
        const auto one = runCli("image " + b + " --outdir out" + kImage, d);
        EXPECT_EQ(one.status, 1) << b;
        EXPECT_EQ(linesOf(one.err).size(), 1u) << one.err;
        EXPECT_EQ(linesWith(one.err, b + ": "), 1u) << one.err;
    }
    EXPECT_EQ(filesIn(d + "/out").size(), 3u);
    fs::remove_all(d);
}

TEST(CliBatch, AnOutputDirectoryThatCannotBeWrittenIsOneLine) {
    const std::string d = scratchDir("cli_batch_outdir");
    writeImages(d);
    { std::ofstream(d + "/plain") << "a file\n"; }
    const auto notDir = runCli("image a.pgm b.pgm --outdir plain" + std::string(kImage), d);
    EXPECT_EQ(notDir.status, 1);
    EXPECT_EQ(notDir.err, "riemesh: plain: --outdir is not an existing directory\n");
    // Root writes anywhere a permission allows nothing: sysfs refuses new files even to root.
    std::string locked = d + "/locked";
    if (::geteuid() == 0) {
        locked = "/sys";
        if (!fs::is_directory(locked)) GTEST_SKIP() << "no read-only directory for root";
    } else {
        fs::create_directory(locked);
        fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    }
    const auto r = runCli("image a.pgm b.pgm c.pgm --outdir " + locked + kImage, d);
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(linesOf(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(locked + ": --outdir cannot be written ("), std::string::npos) << r.err;
    std::vector<std::string> expected{"a.pgm", "b.pgm", "c.pgm", "plain"};
    if (::geteuid() != 0) {
        expected.insert(expected.begin() + 3, "locked");
        EXPECT_TRUE(filesIn(locked).empty());
    }
    EXPECT_EQ(filesIn(d), expected);
    if (::geteuid() != 0) fs::permissions(locked, fs::perms::owner_all);
    fs::remove_all(d);
}

TEST(CliBatch, ShardsPartitionTheSortedInputs) {
    const std::string d = scratchDir("cli_batch_shard");
    std::vector<std::string> names;
    for (int i = 0; i < 7; ++i) {
        names.push_back("img" + std::to_string(i) + ".pgm");
        writePgm(d + "/" + names.back(), 12, 12, 0.2 * i);
    }
    std::string forward, backward;
    for (const std::string& n : names) forward += " " + n;
    for (auto it = names.rbegin(); it != names.rend(); ++it) backward += " " + *it;
    const int n = 3;
    std::multiset<std::string> seen;
    for (int k = 0; k <= n; ++k) {  // K = N is Slurm's 1-based last task: the same slice as 0
        const std::string out = "shard" + std::to_string(k);
        fs::create_directory(d + "/" + out);
        // The slice depends on the sorted list, not on the order given.
        const auto r = runCli("image" + std::string(k % 2 ? backward : forward) + " -n 8 --jobs 1 --outdir " + out +
                                  " --shard " + std::to_string(k) + "/" + std::to_string(n),
                              d);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("of 7 files)"), std::string::npos) << r.out;
        if (k == n) {
            EXPECT_EQ(filesIn(d + "/" + out), filesIn(d + "/shard0"));
            continue;
        }
        for (const std::string& f : filesIn(d + "/" + out))
            if (f.size() > 4 && f.compare(f.size() - 4, 4, ".svg") == 0) seen.insert(f);
    }
    std::multiset<std::string> all;
    for (const std::string& nm : names) all.insert(nm.substr(0, nm.size() - 4) + ".svg");
    EXPECT_EQ(seen, all) << "every file in exactly one slice";
    EXPECT_EQ(filesIn(d + "/shard0").size(), 3u * 3u);  // img0, img3, img6: i mod 3 == 0
    for (const std::string bad : {"3/2", "a/3", "1/0", "1/2/3"}) {
        const auto r = runCli("image img0.pgm -n 8 --shard " + bad, d);
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_NE(r.err.find("--shard must be K/N"), std::string::npos) << bad << ": " << r.err;
    }
    fs::remove_all(d);
}

TEST(CliBatch, SkipExistingSkipsUpToDateFilesAndResumes) {
    const std::string d = scratchDir("cli_batch_skip");
    writeImages(d);
    const std::string cmd = "image a.pgm b.pgm c.pgm --jobs 2 --skip-existing" + std::string(kImage);
    const auto first = runCli(cmd, d);
    ASSERT_EQ(first.status, 0) << first.err;
    EXPECT_NE(first.out.find("3 files, 3 written, 0 skipped"), std::string::npos) << first.out;
    const std::string aSvg = readBytes(d + "/a.svg");
    const auto aTime = fs::last_write_time(d + "/a.svg");
    // An interrupted batch: b lost its report; c's input changed after its outputs were written.
    fs::remove(d + "/b.report.json");
    fs::last_write_time(d + "/c.svg", fs::last_write_time(d + "/c.pgm") - std::chrono::seconds(5));
    const auto resumed = runCli(cmd, d);
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("3 files, 2 written, 1 skipped"), std::string::npos) << resumed.out;
    EXPECT_EQ(linesWith(resumed.out, "a.pgm: skipped"), 1u) << resumed.out;
    EXPECT_EQ(fs::last_write_time(d + "/a.svg"), aTime) << "a skipped, its outputs untouched";
    EXPECT_EQ(readBytes(d + "/a.svg"), aSvg);
    EXPECT_TRUE(fs::exists(d + "/b.report.json"));
    EXPECT_GT(fs::last_write_time(d + "/c.svg"), fs::last_write_time(d + "/c.pgm")) << "c written again";
    const auto again = runCli(cmd, d);
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_NE(again.out.find("3 files, 0 written, 3 skipped"), std::string::npos) << again.out;
    fs::remove_all(d);
}

TEST(CliBatch, OutputNamesMustBePerFile) {
    const std::string d = scratchDir("cli_batch_names");
    writeImages(d);
    fs::create_directories(d + "/x");
    fs::copy_file(d + "/a.pgm", d + "/x/a.pgm");
    const auto one = runCli("image a.pgm b.pgm -o out.svg" + std::string(kImage), d);
    EXPECT_EQ(one.status, 2);
    EXPECT_NE(one.err.find("-o names one file but 2 inputs were given; put {stem} in it"), std::string::npos)
        << one.err;
    const auto domain = runCli("domain " + sample("key.poly") + " " + sample("face.poly") + " -o m.msh", d);
    EXPECT_EQ(domain.status, 2);
    EXPECT_NE(domain.err.find("{stem}"), std::string::npos) << domain.err;
    fs::create_directory(d + "/out");
    const auto clash = runCli("image a.pgm x/a.pgm --outdir out" + std::string(kImage), d);
    EXPECT_EQ(clash.status, 2);
    EXPECT_NE(clash.err.find("a.pgm and x/a.pgm would both write out/a.svg"), std::string::npos) << clash.err;
    EXPECT_TRUE(filesIn(d + "/out").empty());
    // The same file given twice runs once.
    const auto twice = runCli("image a.pgm a.pgm --outdir out" + std::string(kImage), d);
    EXPECT_EQ(twice.status, 0) << twice.err;
    EXPECT_NE(twice.out.find("1 file, 1 written"), std::string::npos) << twice.out;
    fs::remove_all(d);
}
