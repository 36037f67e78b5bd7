// The curvature study's files (study): one field list writes both, and what is written
// reads back as it was.

#include "nprt/core/error.hpp"
#include "nprt/core/progress.hpp"
#include "nprt/study/curvature_study.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <vector>

using namespace nprt::study;

namespace {
std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("nprt_test_study_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}
void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }
} // namespace

TEST_CASE("Study rows read back from results.json exactly as written", "[preprocess][study]") {
  Row a{"taubin1995 (area)", "taubin1995", "area", 2, 2,     "torus", "noise 0.1%", 1,    3072, 0,     0.1 + 1e-17,
        1.0 / 3.0,           0.253,        0.21,   0, 12.74, 31.7,    0.643,        3000, 2,    4.0e6, 5.6e6};
  Row b = a;
  b.estimator = "cgal-jet d4 3-ring", b.name = "cgal-jet", b.rings = 3, b.degree = 4, b.boundaryVertices = 96;
  b.k1Rms = 5e-324; // the smallest subnormal survives the text
  const auto path = scratch("results.json");
  write(path, toJson({a, b}));
  const std::vector<Row> r = readJson(path);
  REQUIRE(r.size() == 2);
  CHECK(toJson(r) == toJson({a, b}));
  CHECK(r[0].meanEdge == a.meanEdge);
  CHECK(r[0].curvatureScale == a.curvatureScale);
  CHECK(r[1].k1Rms == b.k1Rms);
  CHECK(r[1].boundaryVertices == 96);
  CHECK(r[1].family == "noise 0.1%");
}

TEST_CASE("results.csv has every field but boundary_vertices, the label quoted", "[preprocess][study]") {
  Row a{"quadric 2-ring", "quadric", "max1999", 2, 2, "sphere", "regular", 0, 642, 0, 0.15, 1, 0.5};
  const std::string csv = toCsv({a});
  CHECK(csv.substr(0, csv.find('\n')) ==
        "estimator,name,normals,rings,degree,surface,family,level,vertices,mean_edge,curvature_scale,k1_rms,k2_rms,"
        "k1_rms_boundary,t1_median_deg,t1_p95_deg,t1_above10,direction_samples,invalid,vertices_per_s_1,"
        "vertices_per_s_all");
  CHECK(csv.substr(csv.find('\n') + 1) ==
        "\"quadric 2-ring\",quadric,max1999,2,2,sphere,regular,0,642,0.15,1,0.5,0,0,0,"
        "0,0,0,0,0,0\n");
}

TEST_CASE("A results.json that is not the study's is refused naming the file", "[preprocess][study]") {
  const auto path = scratch("bad.json");
  for (const char* text : {"", "{}", "[{\"estimator\": 1}]", "[{\"estimator\": \"x\"}]"}) {
    INFO(text);
    write(path, text);
    try {
      (void)readJson(path);
      FAIL("accepted");
    } catch (const nprt::FileError& e) {
      CHECK(std::string(e.what()).find(path.string()) != std::string::npos);
    }
  }
  CHECK_THROWS_AS(readJson(scratch("missing.json")), nprt::FileError);
}

TEST_CASE("The study covers every estimator of the registry, each label once", "[preprocess][study]") {
  for (const nprt::preprocess::EstimatorInfo& e : nprt::preprocess::estimators()) {
    INFO(e.name);
    CHECK(std::any_of(configurations().begin(), configurations().end(),
                      [&](const Configuration& c) { return c.name == e.name; }));
  }
  for (std::size_t i = 0; i < configurations().size(); ++i)
    for (std::size_t j = i + 1; j < configurations().size(); ++j)
      CHECK(configurations()[i].label != configurations()[j].label);
  CHECK(std::count_if(configurations().begin(), configurations().end(),
                      [](const Configuration& c) { return c.label == kPeer; }) == 1);
}

TEST_CASE("Progress: one line a step into a log, a bar redrawn in place on a terminal", "[preprocess][study]") {
  std::ostringstream log, terminal;
  {
    nprt::Progress lines("nprt: job", 3, log, false), bar("nprt: job", 3, terminal, true);
    for (const char* what : {"a", "b", "the last"}) lines.step(what), bar.step(what);
  }
  std::istringstream in(log.str());
  std::vector<std::string> got;
  for (std::string line; std::getline(in, line);) got.push_back(line);
  REQUIRE(got.size() == 3);
  CHECK(got[0].rfind("nprt: job: 1/3 a, ", 0) == 0);
  CHECK(got[2].rfind("nprt: job: 3/3 the last, ", 0) == 0);
  CHECK(log.str().find('\r') == std::string::npos);
  const std::string t = terminal.str();
  CHECK(std::count(t.begin(), t.end(), '\r') == 3);
  CHECK(std::count(t.begin(), t.end(), '\n') == 1); // the bar's line ends once, after the last step
  CHECK(t.find("[##############################] 3/3") != std::string::npos);
}

TEST_CASE("At one thread the speed table has one column and says 1 thread", "[preprocess][study]") {
  Row r;
  r.estimator = "taubin1995", r.name = "taubin1995", r.surface = "torus", r.family = "regular";
  r.verticesPerS1 = r.verticesPerSAll = 2e6;
  const std::string one = tableMarkdown({r}, "a machine", 1, true), two = tableMarkdown({r}, "a machine", 2, true);
  CHECK(one.find("1 threads") == std::string::npos);
  CHECK(one.find("on a machine, 1 thread.") != std::string::npos);
  CHECK(one.find("| taubin1995 | 2.000 | ") != std::string::npos);
  CHECK(one.find("| taubin1995 | 2.000 | 2.000 |") == std::string::npos);
  CHECK(two.find("| taubin1995 | 2.000 | 2.000 |") != std::string::npos);
  CHECK(two.find("M vertices/s, 2 threads") != std::string::npos);
}
