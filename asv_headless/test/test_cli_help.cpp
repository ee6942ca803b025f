// Every command-line tool of the stack answers --help: the usage on stdout, exit status 0, and
// nothing run. A wrong option still exits non-zero with the usage on stderr.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

struct ToolRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ToolRun run(const std::string& package, const std::string& tool, const std::string& args) {
  const std::string out = ::testing::TempDir() + "asv_cli_help.out";
  const std::string err = ::testing::TempDir() + "asv_cli_help.err";
  const std::string command =
      "rosrun " + package + " " + tool + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  ToolRun r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

const std::vector<std::pair<std::string, std::string>> kTools = {
    {"asv_headless", "process_bag"},
    {"asv_headless", "score_map"},
    {"asv_simulation", "simulate_mission"},
    {"asv_evaluation", "evaluate"},
    {"asv_laser_assembler", "assemble_bag"},
    {"asv_laser_assembler", "pole_experiment"},
    {"asv_map_maintenance", "map_change_report"},
    {"asv_model_identification", "identify_model"},
    {"asv_map_anchoring", "anchor_session"}};

}  // namespace

TEST(CommandLineTools, AnswerHelpWithTheUsageAndStatusZero) {
  for (const auto& tool : kTools) {
    const ToolRun r = run(tool.first, tool.second, "--help");
    EXPECT_EQ(r.status, 0) << tool.second << ": " << r.err;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << tool.second << " printed: " << r.out;
  }
}

TEST(CommandLineTools, RefuseAnUnknownOptionWithTheUsage) {
  for (const auto& tool : kTools) {
    const ToolRun r = run(tool.first, tool.second, "--no-such-option x");
    EXPECT_NE(r.status, 0) << tool.second;
    EXPECT_NE(r.err.find("usage"), std::string::npos) << tool.second << " printed: " << r.err;
  }
}
