// anchor_session end to end: two sessions through files, the second refining the first's anchor;
// a session fused twice, a corrupt anchor file and a malformed input are refused with exit code 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "asv_map_anchoring/anchor_file.h"
#include "synthetic_session.h"

namespace am = asv_map_anchoring;

namespace {

const std::string kDatum = "ENU 47.32023 8.553017 406.0";

std::string dir() {
  static const std::string d = [] {
    char tmpl[] = "/tmp/asv_anchor_cli_XXXXXX";
    const char* made = ::mkdtemp(tmpl);
    return std::string(made ? made : "/tmp");
  }();
  return d;
}

void writeTum(const std::string& path, const std::vector<am::TimedPosition>& s) {
  std::ofstream out(path);
  out << "# t x y z qx qy qz qw\n" << std::setprecision(17);
  for (const auto& p : s)
    out << p.t << ' ' << p.position.x() << ' ' << p.position.y() << ' ' << p.position.z()
        << " 0 0 0 1\n";
}

void writeRegistrations(const std::string& path, const std::vector<am::Registration>& rs) {
  std::ofstream out(path);
  out << "t,x,y,z,var_x,var_y,var_z\n" << std::setprecision(17);
  for (const auto& r : rs)
    out << r.t << ',' << r.position_map.x() << ',' << r.position_map.y() << ','
        << r.position_map.z() << ',' << r.covariance(0, 0) << ',' << r.covariance(1, 1) << ','
        << r.covariance(2, 2) << '\n';
}

std::string writeSession(const std::string& name, const am::test::SyntheticSession& s) {
  const std::string base = dir() + "/" + name;
  writeTum(base + "_truth.tum", s.truth);
  writeTum(base + "_est.tum", s.input.estimator);
  writeTum(base + "_gps.tum", s.input.gps);
  writeRegistrations(base + "_reg.csv", s.input.registrations);
  return " --estimator " + base + "_est.tum --gps " + base + "_gps.tum --registrations " + base +
         "_reg.csv --session-id " + name + " --datum '" + kDatum + "'";
}

int run(const std::string& args) {
  const std::string cmd = std::string(ANCHOR_SESSION_EXECUTABLE) + args + " > " + dir() +
                          "/out.txt 2> " + dir() + "/err.txt";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string stderrText() {
  std::ifstream in(dir() + "/err.txt");
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

}  // namespace

TEST(AnchorSessionCli, TwoSessionsThroughFiles) {
  am::test::SyntheticConfig cfg;
  cfg.duration_s = 240.0;
  cfg.registration_gaps_s = {{60.0, 120.0}};
  const Eigen::Vector3d anchor_true(1.1, -0.7, 0.9);
  const std::string first = writeSession("oct", am::test::simulateSession(cfg, anchor_true, 21));
  const std::string second = writeSession("apr", am::test::simulateSession(cfg, anchor_true, 22));
  const std::string a1 = dir() + "/map.pcd.anchor.yaml.1", a2 = dir() + "/map.pcd.anchor.yaml.2";
  const std::string states = dir() + "/states.csv", traj = dir() + "/smoothed.tum";

  ASSERT_EQ(run(first + " --anchor-out " + a1), 0) << stderrText();
  ASSERT_EQ(run(second + " --anchor-in " + a1 + " --anchor-out " + a2 + " --states-out " + states +
                " --trajectory-out " + traj),
            0)
      << stderrText();
  const am::AnchorRecord r1 = am::readAnchorFile(a1, "map", kDatum);
  const am::AnchorRecord r2 = am::readAnchorFile(a2, "map", kDatum);
  EXPECT_EQ(r2.sessions, (std::vector<std::string>{"oct", "apr"}));
  EXPECT_LT(r2.covariance_m2.trace(), r1.covariance_m2.trace());
  const Eigen::Vector3d std2 = r2.covariance_m2.diagonal().cwiseSqrt();
  for (int a = 0; a < 3; ++a)
    EXPECT_LT(std::abs(r2.anchor_m[a] - anchor_true[a]), 2.0 * std2[a]) << "axis " << a;
  std::printf("anchor after two CLI sessions: error [%.3f %.3f %.3f] m, std [%.3f %.3f %.3f] m\n",
              r2.anchor_m.x() - anchor_true.x(), r2.anchor_m.y() - anchor_true.y(),
              r2.anchor_m.z() - anchor_true.z(), std2.x(), std2.y(), std2.z());
  // One state per grid second, plus the header.
  std::ifstream csv(states);
  std::string line;
  int lines = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("t,offset_x,offset_y,offset_z,", 0), 0u);
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 241);
  std::ifstream tum(traj);
  EXPECT_TRUE(tum.good());

  // The figure of the issue: estimated offset against GPS - truth.
  const std::string png = dir() + "/offsets.png";
  const std::string plot = std::string("/usr/bin/python3 ") + PLOT_OFFSETS_SCRIPT + " " + states +
                           " --gps " + dir() + "/apr_gps.tum --truth " + dir() +
                           "/apr_truth.tum --out " + png + " > /dev/null 2>&1";
  EXPECT_EQ(std::system(plot.c_str()), 0) << plot;
  std::ifstream figure(png, std::ios::binary | std::ios::ate);
  EXPECT_GT(static_cast<long>(figure.tellg()), 10000L) << png;

  // The same session twice would double its weight: refused.
  EXPECT_EQ(run(second + " --anchor-in " + a2 + " --anchor-out " + dir() + "/x.yaml"), 1);
  EXPECT_NE(stderrText().find("already fused"), std::string::npos) << stderrText();
  // A corrupt previous anchor.
  {
    std::ofstream out(dir() + "/corrupt.yaml");
    std::ifstream in(a2);
    std::stringstream b;
    b << in.rdbuf();
    std::string text = b.str();
    text[text.find("anchor_m: [") + 12] ^= 1;
    out << text;
  }
  EXPECT_EQ(
      run(first + " --anchor-in " + dir() + "/corrupt.yaml --anchor-out " + dir() + "/x.yaml"), 1);
  EXPECT_NE(stderrText().find("checksum"), std::string::npos) << stderrText();
  // A datum that is not the anchor's.
  EXPECT_EQ(run(writeSession("may", am::test::simulateSession(cfg, anchor_true, 23)) +
                " --datum LV95 --anchor-in " + a2 + " --anchor-out " + dir() + "/x.yaml"),
            1);
  EXPECT_NE(stderrText().find("datum"), std::string::npos) << stderrText();
  // The session that started the map has no earlier anchor.
  EXPECT_EQ(run(first + " --map-started-at 10001.3 --anchor-in " + a2 + " --anchor-out " + dir() +
                "/x.yaml"),
            1);
  EXPECT_NE(stderrText().find("exclude each other"), std::string::npos) << stderrText();
  const std::string a0 = dir() + "/started.anchor.yaml";
  ASSERT_EQ(run(first + " --map-started-at 10001.3 --anchor-out " + a0), 0) << stderrText();
  EXPECT_EQ(am::readAnchorFile(a0, "map", kDatum).sessions, std::vector<std::string>{"oct"});
  // A malformed registrations file.
  {
    std::ofstream out(dir() + "/bad_reg.csv");
    out << "t,x,y,z,var_x,var_y,var_z\n1,2,3\n";
  }
  EXPECT_EQ(run(" --estimator " + dir() + "/oct_est.tum --gps " + dir() +
                "/oct_gps.tum --registrations " + dir() +
                "/bad_reg.csv --session-id b "
                "--anchor-out " +
                dir() + "/x.yaml"),
            1);
  EXPECT_NE(stderrText().find("bad_reg.csv:2"), std::string::npos) << stderrText();
  std::ifstream none(dir() + "/x.yaml");
  EXPECT_FALSE(none.good()) << "a refused run wrote an anchor";
  if (!HasFailure()) std::system(("rm -rf " + dir()).c_str());  // keep the files of a failure
}
