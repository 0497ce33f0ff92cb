// End-to-end: `coxswain compare` and `coxswain reproduce` through the CLI, checking their files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_helpers.hpp"

using namespace coxswain::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t index_of(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// A PNG file: the 8-byte signature, an IHDR chunk with plausible dimensions, and enough bytes
/// for a drawn figure (an empty 800x500 canvas compresses to a few kB).
void expect_png(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p;
  std::ifstream in(p, std::ios::binary);
  std::string head(24, '\0');
  in.read(head.data(), 24);
  EXPECT_EQ(head.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << p;
  EXPECT_EQ(head.substr(12, 4), "IHDR") << p;
  auto be32 = [&](int off) {
    return (static_cast<unsigned>(static_cast<unsigned char>(head[off])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(head[off + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(head[off + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(head[off + 3]));
  };
  EXPECT_GE(be32(16), 400u) << p;  // width
  EXPECT_GE(be32(20), 300u) << p;  // height
  EXPECT_GT(fs::file_size(p), 15000u) << p;
}

}  // namespace

TEST(Experiment, CompareGivesOneResultPerControllerOnIdenticalDisturbances) {
  const fs::path work = scratch_dir("compare");
  const fs::path out = work / "cmp";
  const CliResult r =
      run_cli("compare paper/straight-strong --controllers aftc,annc,los-pid --out '" +
                  out.string() + "' --set duration=30",
              work);
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(std::ifstream(out / "compare.json"));
  ASSERT_EQ(j["results"].size(), 3u);
  for (const char* c : {"aftc", "annc", "los-pid"}) {
    ASSERT_TRUE(j["results"].contains(c)) << c;
    EXPECT_EQ(j["results"][c]["status"], "ok");
    EXPECT_TRUE(std::isfinite(j["results"][c]["metrics"]["iea_ye"].get<double>()));
    EXPECT_TRUE(fs::exists(out / c / "summary.json"));
  }
  EXPECT_NE(r.out.find("| iea_ye |"), std::string::npos);  // the side-by-side table is printed
  EXPECT_TRUE(fs::exists(out / "compare.md"));
  const auto a = read_csv(out / "aftc" / "timeseries.csv");
  for (const char* other : {"annc", "los-pid"}) {
    const auto b = read_csv(out / other / "timeseries.csv");
    ASSERT_EQ(a.size(), b.size()) << other;
    for (const char* col : {"t", "d_u", "d_v", "d_r"}) {
      const std::size_t ia = index_of(a[0], col), ib = index_of(b[0], col);
      for (std::size_t k = 1; k < a.size(); ++k)
        ASSERT_EQ(a[k][ia], b[k][ib]) << other << " " << col << " row " << k;
    }
  }
}

TEST(Experiment, ReproduceOnAShortHorizonWritesTablesAndFigures) {
  const fs::path work = scratch_dir("reproduce");
  const fs::path out = work / "rep";
  const CliResult r = run_cli("reproduce --out '" + out.string() + "' --duration 15", work);
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  json j = json::parse(std::ifstream(out / "tables.json"));
  for (const char* c : {"straight-weak", "curve-weak", "straight-strong", "curve-strong"}) {
    SCOPED_TRACE(c);
    for (const char* ctrl : {"aftc", "annc"}) {
      for (const char* m : {"iea_xe", "iea_ye"}) {
        ASSERT_TRUE(j["cases"][c][ctrl][m].is_number()) << ctrl << " " << m;
        EXPECT_TRUE(std::isfinite(j["cases"][c][ctrl][m].get<double>()));
        EXPECT_GE(j["cases"][c][ctrl][m].get<double>(), 0.0);
        EXPECT_TRUE(j["cases"][c]["paper"][ctrl][m].is_number());
      }
    }
    for (const char* panel : {"a_path", "b_errors", "c_heading_surge", "d_disturbance", "e_inputs",
                              "f_theta", "g_sideslip"})
      expect_png(out / "figures" / c / (std::string(panel) + ".png"));
  }
  // The published numbers are carried as printed (Table 1; Table 4 repeats it).
  EXPECT_DOUBLE_EQ(j["cases"]["straight-weak"]["paper"]["aftc"]["iea_ye"].get<double>(), 8.74);
  EXPECT_DOUBLE_EQ(j["cases"]["curve-strong"]["paper"]["annc"]["iea_xe"].get<double>(), 0.848);
  EXPECT_TRUE(fs::exists(out / "tables.md"));
}
