// `riemesh domain`: outputs, report, and bad input (clear message, exit status, no output left).
#include "run_cli.hpp"

#include "riemesh/core/mesh_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

using riemesh::test::runCli;
using riemesh::test::scratchDir;

namespace {
std::string sample(const std::string& n) { return std::string(RIEMESH_SOURCE_DIR) + "/samples/" + n; }
}  // namespace

TEST(CliDomain, MeshesWithReportAndPicture) {
    const std::string dir = scratchDir("domain");
    const auto r = runCli("domain " + sample("key.poly") + " --min-angle 28 --size 0.5 --lloyd 2 -o " + dir +
                          "/key.msh --png " + dir + "/key.png --report " + dir + "/key.json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto mesh = riemesh::core::readMesh(dir + "/key.msh");
    EXPECT_GT(mesh.triangles.size(), 100u);
    EXPECT_TRUE(std::filesystem::exists(dir + "/key.png"));
    std::ifstream in(dir + "/key.json");
    const nlohmann::json rep = nlohmann::json::parse(in);
    EXPECT_EQ(rep["triangles"].get<std::size_t>(), mesh.triangles.size());
    EXPECT_GE(rep["euclidean"]["minAngleDeg"]["min"].get<double>(), 28 - 1e-9);
    EXPECT_EQ(rep["stop"], "quality reached");
    EXPECT_TRUE(rep.contains("peakMemoryMB"));
    EXPECT_EQ(rep["lloyd"]["energy"].size(), 3u);
}

TEST(CliDomain, BadInputLeavesNoOutput) {
    const std::string dir = scratchDir("domain_bad");
    const std::string out = dir + "/m.vtk";
    const std::string key = sample("key.poly");
    struct Case {
        std::string args, message;
        int status;
    };
    const Case cases[] = {
        {"--min-angle 35", "cannot be reached", 1},
        {"--size 0", "--size must be positive", 1},
        {"--size -2", "--size must be positive", 1},
        {"--max-ratio 0.5", "cannot be reached", 1},
        {"--metric euclidean:10x10", "does not cover the domain", 1},
        {"--size 0.01 --max-points 300", "point budget", 1},
        {"--min-angle 20 --max-ratio 2", "either --max-ratio or --min-angle", 2},
    };
    for (const Case& c : cases) {
        const auto r = runCli("domain " + key + " " + c.args + " -o " + out);
        EXPECT_EQ(r.status, c.status) << c.args << ": " << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
    }
    const auto r = runCli("domain " + std::string(RIEMESH_TEST_DATA) + "/malformed/crossing.poly -o " + out);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("crosses"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
}
