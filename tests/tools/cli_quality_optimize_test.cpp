// `riemesh quality` and `riemesh optimize`: reports, diagnosis of broken meshes, refusal, outputs.
#include "run_cli.hpp"

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/mesh_quality.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using riemesh::test::runCli;
namespace fs = std::filesystem;
namespace core = riemesh::core;

namespace {

/// A jittered n x n grid mesh of the unit square written as NAME.node / NAME.ele in dir.
std::string writeGrid(const std::string& dir, const std::string& name, int n, bool flipFirst = false) {
    core::TriMesh m;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.25 / n, 0.25 / n);
    for (int r = 0; r <= n; ++r)
        for (int c = 0; c <= n; ++c) {
            core::Point2 p(double(c) / n, double(r) / n);
            if (r > 0 && r < n && c > 0 && c < n) p += core::Point2(u(rng), u(rng));
            m.vertices.push_back(p);
        }
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) {
            const int v = r * (n + 1) + c;
            m.triangles.push_back({v, v + 1, v + n + 2});
            m.triangles.push_back({v, v + n + 2, v + n + 1});
        }
    const std::string path = dir + "/" + name + ".ele";
    core::writeMesh(path, m);
    if (flipFirst) {  // rewrite the .ele with triangle 0 clockwise
        std::ofstream ele(path);
        ele << m.triangles.size() << " 3 0\n";
        for (std::size_t t = 0; t < m.triangles.size(); ++t) {
            auto x = m.triangles[t];
            if (t == 0) std::swap(x[1], x[2]);
            ele << t << " " << x[0] << " " << x[1] << " " << x[2] << "\n";
        }
    }
    return path;
}

nlohmann::json readJson(const std::string& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

}  // namespace

TEST(CliQuality, ReportsTextJsonAndHistograms) {
    const std::string dir = riemesh::test::scratchDir("quality");
    const std::string mesh = writeGrid(dir, "grid", 8);
    const auto r = runCli("quality " + mesh + " --target 0.125 --report " + dir + "/q.json --png " + dir + "/q.png");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("valid mesh:        yes"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("edges in [L/sqrt2, L sqrt2]"), std::string::npos);
    const nlohmann::json j = readJson(dir + "/q.json");
    EXPECT_EQ(j["triangles"], 128);
    EXPECT_EQ(j["vertices"], 81);
    EXPECT_TRUE(j["valid"].get<bool>());
    EXPECT_GT(j["q"]["mean"].get<double>(), 0.5);
    EXPECT_GT(j["shareEdgesNearTarget"].get<double>(), 0.5);
    EXPECT_EQ(j["q"]["histogram"]["counts"].size(), 20u);
    EXPECT_GT(fs::file_size(dir + "/q.png"), 1000u);
}

TEST(CliQuality, DiagnosesABrokenMesh) {
    const std::string dir = riemesh::test::scratchDir("quality-bad");
    const std::string mesh = writeGrid(dir, "bad", 4, true);
    const auto r = runCli("quality " + mesh + " --report " + dir + "/q.json");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.out.find("valid mesh:        NO"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("inverted"), std::string::npos) << r.out;
    const nlohmann::json j = readJson(dir + "/q.json");
    EXPECT_FALSE(j["valid"].get<bool>());
}

TEST(CliOptimize, OdtImprovesTheMeshAndWritesIt) {
    const std::string dir = riemesh::test::scratchDir("optimize");
    const std::string mesh = writeGrid(dir, "grid", 10);
    const double q0 = core::measureQuality(core::readMesh(mesh), nullptr).q.mean;
    const auto r = runCli("optimize " + mesh + " -o " + dir + "/out.msh --flips --odt 20 --report " + dir + "/o.json");
    ASSERT_EQ(r.status, 0) << r.err;
    const core::TriMesh out = core::readMesh(dir + "/out.msh");
    EXPECT_TRUE(core::checkMesh(out).ok());
    EXPECT_GT(core::measureQuality(out, nullptr).q.mean, q0 + 0.05);
    const nlohmann::json j = readJson(dir + "/o.json");
    ASSERT_EQ(j["steps"].size(), 2u);
    EXPECT_EQ(j["steps"][1]["step"], "odt");
    const auto& e = j["steps"][1]["energies"];
    for (std::size_t i = 1; i < e.size(); ++i) EXPECT_LE(e[i].get<double>(), e[i - 1].get<double>() * (1 + 1e-12));
}

TEST(CliOptimize, RemeshesToATargetInAMetric) {
    const std::string dir = riemesh::test::scratchDir("optimize-remesh");
    const std::string mesh = writeGrid(dir, "grid", 6);
    const auto r = runCli("optimize " + mesh + " -o " + dir + "/out.ele --metric sizes:3x3:0.1,0.025,30 --spacing 0.5 "
                          "--remesh 1 --angles 20,130 --report " + dir + "/o.json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = readJson(dir + "/o.json");
    EXPECT_GE(j["after"]["shareEdgesNearTarget"].get<double>(), 0.9);
    EXPECT_GE(j["after"]["q"]["mean"].get<double>(), 0.85);
    EXPECT_TRUE(fs::exists(dir + "/out.node"));
}

TEST(CliOptimize, RefusesBadMeshesAndBadUsage) {
    const std::string dir = riemesh::test::scratchDir("optimize-bad");
    const std::string bad = writeGrid(dir, "bad", 4, true);
    const std::string good = writeGrid(dir, "good", 4);
    auto r = runCli("optimize " + bad + " -o " + dir + "/out.ele --odt 3");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("invalid mesh"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out.ele"));
    EXPECT_EQ(runCli("optimize " + good + " -o " + dir + "/out.ele").status, 2);                     // nothing to do
    EXPECT_EQ(runCli("optimize " + good + " -o " + dir + "/out.ele --odt 2 --cpt 2").status, 2);     // exclusive
    EXPECT_EQ(runCli("optimize " + good + " -o " + dir + "/out.ele --angles 20").status, 2);         // MIN,MAX
    EXPECT_EQ(runCli("optimize " + good + " -o " + dir + "/out.ele --angles 70,120").status, 1);     // out of range
    EXPECT_EQ(runCli("optimize " + good + " -o " + dir + "/out.xyz --odt 2").status, 1);             // format
    EXPECT_FALSE(fs::exists(dir + "/out.ele"));
}
