// The command line frame: help, version, exit codes and suggestions.
#include "run_cli.hpp"

#include <gtest/gtest.h>

using riemesh::test::runCli;

TEST(Cli, HelpAndVersion) {
    auto r = runCli("--help");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("Usage:"), std::string::npos);
    r = runCli("--version");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("riemesh " RIEMESH_VERSION), std::string::npos);
}

TEST(Cli, NoCommandIsAUsageError) {
    const auto r = runCli("");
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(r.err.empty());
}
