// `riemesh encode` and `riemesh decode`: the round trip through files, the budget, the report's
// PSNR against the decoded file, the mesh output, and damaged files (exit 1, one clear line, no
// output file).
#include "run_cli.hpp"

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/image_quality.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using riemesh::test::runCli;
using riemesh::test::scratchDir;
namespace fs = std::filesystem;

namespace {

/// A binary PGM (P5) or PPM (P6) of w x h pixels: a disc on a ramp.
void writePicture(const std::string& path, int w, int h, bool colour) {
    std::ofstream f(path, std::ios::binary);
    f << (colour ? "P6\n" : "P5\n") << w << " " << h << "\n255\n";
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
            const int dx = c - w / 2, dy = r - h / 2;
            const int v = (dx * dx + dy * dy < w * h / 10 ? 200 : 50) + c / 4;
            f.put(char(v));
            if (colour) f.put(char(255 - v)), f.put(char(v / 2 + r));
        }
}

std::vector<char> bytesOf(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(CliCodec, EncodeDecodeRoundTripWithinTheBudget) {
    const std::string dir = scratchDir("codec");
    for (const bool colour : {false, true}) {
        const std::string in = dir + (colour ? "/in.ppm" : "/in.pgm");
        writePicture(in, 80, 60, colour);
        const auto e = runCli("encode " + in + " -o " + dir + "/a.rmz --bpp 0.5 --report " + dir + "/r.json --png " +
                              dir + "/preview.png");
        ASSERT_EQ(e.status, 0) << e.err;
        const auto bytes = bytesOf(dir + "/a.rmz");
        EXPECT_LE(bytes.size(), 80u * 60u * 0.5 / 8);
        const auto d = runCli("decode " + dir + "/a.rmz -o " + dir + "/out.png --mesh " + dir + "/m.node");
        ASSERT_EQ(d.status, 0) << d.err;
        const cv::Mat out = riemesh::imaging::readImage(dir + "/out.png");
        const cv::Mat preview = riemesh::imaging::readImage(dir + "/preview.png");
        EXPECT_EQ(cv::norm(out, preview, cv::NORM_INF), 0.0);  // the preview is the decoded image
        EXPECT_EQ(out.channels(), colour ? 3 : 1);
        std::ifstream rf(dir + "/r.json");
        const nlohmann::json r = nlohmann::json::parse(rf);
        EXPECT_EQ(r["bytes"].get<std::size_t>(), bytes.size());
        EXPECT_DOUBLE_EQ(r["psnrDb"].get<double>(), riemesh::imaging::psnr(riemesh::imaging::readImage(in), out));
        const riemesh::core::TriMesh m = riemesh::core::readMesh(dir + "/m.node");
        EXPECT_EQ(m.vertexCount(), r["vertices"].get<std::size_t>());
        EXPECT_EQ(m.attributeCount, colour ? 3 : 1);
    }
}

TEST(CliCodec, DamagedFilesAreRefusedWithoutOutput) {
    const std::string dir = scratchDir("codec_bad");
    writePicture(dir + "/in.pgm", 40, 30, false);
    ASSERT_EQ(runCli("encode " + dir + "/in.pgm -o " + dir + "/a.rmz --bytes 120").status, 0);
    std::vector<char> b = bytesOf(dir + "/a.rmz");
    b[b.size() / 2] ^= 0x10;
    std::ofstream(dir + "/bad.rmz", std::ios::binary).write(b.data(), std::streamsize(b.size()));
    const auto d = runCli("decode " + dir + "/bad.rmz -o " + dir + "/out.png --mesh " + dir + "/m.node");
    EXPECT_EQ(d.status, 1);
    EXPECT_NE(d.err.find("bad.rmz: checksum mismatch"), std::string::npos) << d.err;
    EXPECT_FALSE(fs::exists(dir + "/out.png"));
    EXPECT_FALSE(fs::exists(dir + "/m.node"));
    const auto t = runCli("decode " + dir + "/in.pgm -o " + dir + "/out.png");
    EXPECT_EQ(t.status, 1);
    EXPECT_NE(t.err.find("not an .rmz file"), std::string::npos) << t.err;
    const auto small = runCli("encode " + dir + "/in.pgm -o " + dir + "/s.rmz --bytes 8");
    EXPECT_EQ(small.status, 1);
    EXPECT_NE(small.err.find("below the smallest file"), std::string::npos) << small.err;
    EXPECT_FALSE(fs::exists(dir + "/s.rmz"));
    EXPECT_EQ(runCli("encode " + dir + "/in.pgm -o " + dir + "/s.rmz --bytes 100 --psnr 30").status, 2);
}

}  // namespace
