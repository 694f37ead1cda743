// Feeds every file of tests/data/malformed/ to its reader: each must throw InputError (never
// crash, never another exception type) with a message that names the file and says what is wrong.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"
#include "riemesh/core/npy.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace riemesh::core;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::path(RIEMESH_TEST_DATA) / "malformed";

struct Case {
    std::string file, expected;
};

std::vector<Case> expectations() {
    std::vector<Case> cases;
    std::ifstream in(kDir / "EXPECTED.txt");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto bar = line.find(" | ");
        if (bar == std::string::npos) continue;
        cases.push_back({line.substr(0, bar), line.substr(bar + 3)});
    }
    return cases;
}

void readAny(const fs::path& p) {
    const std::string ext = p.extension().string();
    if (ext == ".poly")
        (void)readPoly(p.string());
    else if (ext == ".sol") {
        // Read against a mesh of 3 vertices (the corpus holds only the broken file).
        std::ifstream in(p);
        (void)parseSol(in, p.string(), 3);
    } else if (ext == ".npy")
        (void)readMetricNpy(p.string(), {0, 0}, 1.0, ScalarKind::Speed);
    else
        (void)readMesh(p.string());
}

}  // namespace

TEST(MalformedCorpus, EveryFileGivesALocatedInputError) {
    const auto cases = expectations();
    ASSERT_GE(cases.size(), 25u);
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        const fs::path p = kDir / c.file;
        ASSERT_TRUE(fs::exists(p));
        try {
            readAny(p);
            ADD_FAILURE() << c.file << ": no error";
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
            // The message starts with the path of the offending file (the .node or .ele of a pair).
            const std::string stem = (kDir / p.stem()).string();
            EXPECT_EQ(msg.rfind(stem, 0), 0u) << msg;
            if (p.extension() != ".npy") {
                EXPECT_NE(msg.find(":"), std::string::npos) << msg;
            }
        } catch (const std::exception& e) {
            ADD_FAILURE() << c.file << ": wrong exception type: " << e.what();
        }
    }
}

TEST(MalformedCorpus, TextErrorsNameALine) {
    for (const Case& c : expectations()) {
        const fs::path p = kDir / c.file;
        if (p.extension() == ".npy") continue;
        try {
            readAny(p);
        } catch (const InputError& e) {
            const std::string msg = e.what();
            // "<path>.<ext>:<digits>:" somewhere in the message.
            const auto colon = msg.find(':');
            ASSERT_NE(colon, std::string::npos) << msg;
            EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(msg[colon + 1])) ||
                        msg.find("invalid mesh") != std::string::npos)
                << c.file << ": " << msg;
        }
    }
}

TEST(MalformedCorpus, EveryFileIsListed) {
    std::set<std::string> stems;
    for (const Case& c : expectations()) stems.insert(fs::path(c.file).stem().string());
    for (const auto& entry : fs::directory_iterator(kDir)) {
        if (entry.path().filename() == "EXPECTED.txt") continue;
        EXPECT_TRUE(stems.count(entry.path().stem().string())) << entry.path() << " is not in EXPECTED.txt";
    }
}
