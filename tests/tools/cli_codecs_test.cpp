// OpenCV, the imaging commands module and the image codecs plugin: loaded only by commands that
// need them, and a clear error when they cannot be loaded.
#include "run_cli.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using riemesh::test::runCli;
using riemesh::test::scratchDir;
namespace fs = std::filesystem;

namespace {

/// Runs riemesh with the dynamic loader logging the objects it loads; returns that log.
std::string loadedObjects(const std::string& args, const std::string& cwd) {
    const std::string d = scratchDir("cli_codecs_ld");
    const auto r = runCli(args, cwd, "LD_DEBUG=files LD_DEBUG_OUTPUT='" + d + "/ld'");
    EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
    std::string log;
    for (const auto& f : fs::directory_iterator(d)) {
        std::ifstream in(f.path());
        std::stringstream s;
        s << in.rdbuf();
        log += s.str();
    }
    fs::remove_all(d);
    return log;
}

}  // namespace

TEST(CliCodecs, CommandsWithoutImagesDoNotLoadOpenCv) {
    const std::string d = scratchDir("cli_codecs");
    for (const char* args : {"--version", "check " RIEMESH_SOURCE_DIR "/samples/key.poly",
                             "domain " RIEMESH_SOURCE_DIR "/samples/sharp_wedge.poly --min-angle 28 -o w.msh"}) {
        const std::string log = loadedObjects(args, d);
        EXPECT_NE(log.find("libriemesh_core"), std::string::npos) << args << ": the loader log shows no libraries";
        EXPECT_EQ(log.find("libopencv"), std::string::npos) << args << " loaded OpenCV";
        EXPECT_EQ(log.find("riemesh_cli_imaging"), std::string::npos) << args << " loaded the imaging commands";
        EXPECT_EQ(log.find("riemesh_codecs"), std::string::npos) << args << " loaded the codecs plugin";
    }
    // A command that writes a picture does load them.
    const std::string log =
        loadedObjects("domain " RIEMESH_SOURCE_DIR "/samples/sharp_wedge.poly --min-angle 28 -o w.msh --png w.png", d);
    EXPECT_NE(log.find("riemesh_cli_imaging.so"), std::string::npos);
    EXPECT_NE(log.find("riemesh_codecs.so"), std::string::npos);
    EXPECT_NE(log.find("libopencv_imgcodecs"), std::string::npos);
    EXPECT_TRUE(fs::exists(fs::path(d) / "w.png"));
    fs::remove_all(d);
}

TEST(CliCodecs, MissingPluginIsAClearError) {
    const std::string d = scratchDir("cli_codecs_missing");
    const auto r = runCli("metric " RIEMESH_SOURCE_DIR "/samples/camera.png -o m.npy", d,
                          "RIEMESH_CODECS=" + d + "/nowhere/riemesh_codecs.so");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find(d + "/nowhere/riemesh_codecs.so"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("RIEMESH_CODECS"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(fs::path(d) / "m.npy"));
    // Commands without images do not need the plugin at all.
    EXPECT_EQ(
        runCli("check " RIEMESH_SOURCE_DIR "/samples/key.poly", d, "RIEMESH_CODECS=" + d + "/nowhere/riemesh_codecs.so")
            .status,
        0);
    fs::remove_all(d);
}

TEST(CliCodecs, MissingImagingModuleIsAClearError) {
    const std::string d = scratchDir("cli_imaging_missing");
    const std::string env = "RIEMESH_CLI_IMAGING=" + d + "/nowhere/riemesh_cli_imaging.so";
    const auto r = runCli("image " RIEMESH_SOURCE_DIR "/samples/camera.png -o a.svg", d, env);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(d + "/nowhere/riemesh_cli_imaging.so"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("RIEMESH_CLI_IMAGING"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(fs::path(d) / "a.svg"));
    // A picture of a non-image command fails the same way, and writes none of its outputs.
    const auto p = runCli("domain " RIEMESH_SOURCE_DIR "/samples/key.poly -o k.ele --png k.png", d, env);
    EXPECT_EQ(p.status, 1) << p.err;
    EXPECT_NE(p.err.find("RIEMESH_CLI_IMAGING"), std::string::npos) << p.err;
    EXPECT_FALSE(fs::exists(fs::path(d) / "k.ele"));
    // The executable's own commands do not need it.
    EXPECT_EQ(runCli("domain " RIEMESH_SOURCE_DIR "/samples/key.poly -o k.ele", d, env).status, 0);
    fs::remove_all(d);
}
