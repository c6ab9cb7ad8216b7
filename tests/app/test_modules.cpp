// The GL and PCL modules (render/scene_gl.hpp, perception/internal/
// pcl_clustering.hpp): a process maps OSMesa, LLVM and PCL only once it
// renders a scene or clusters with PCL, and a module that cannot be loaded is
// a one-line error. Every test is its own process (gtest_discover_tests), so
// what one maps does not leak into another's /proc/self/maps.
#include "perception/clustering.hpp"
#include "render/scene.hpp"
#include "cli_util.hpp"
#include "test_util.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace apfsim;

namespace {

bool mapped(const std::string& library) {
  std::ifstream in("/proc/self/maps");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().find(library) != std::string::npos;
}

}  // namespace

TEST(Modules, AFlightWithoutImagesMapsNeitherOsmesaNorPclUntilAsked) {
  if (mapped("libOSMesa") || mapped("libpcl_")) {
    GTEST_SKIP() << "an earlier test of this process loaded a module; run this test alone (ctest does)";
  }
  const scenario::Scenario s =
      test::load("scenarios/s3_cylinders.yaml", {{"time_limit", "2"}, {"perception.backend", "fast"}});
  const app::RunResult r = test::fly(s, app::Method::kModified);
  EXPECT_GT(r.summary.scans, 10);
  EXPECT_FALSE(mapped("libOSMesa"));
  EXPECT_FALSE(mapped("libLLVM"));
  EXPECT_FALSE(mapped("libpcl_"));

  // PCL's back end maps PCL and gives the fast back end's partition.
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 20; ++i) cloud.emplace_back(0.3f * static_cast<float>(i % 10), 5.0f * static_cast<float>(i / 10), 1.0f);
  const auto pcl = perception::euclidean_clusters(cloud, 0.5, 1, 100, perception::ClusteringBackend::kPcl);
  EXPECT_TRUE(mapped("libpcl_segmentation"));
  EXPECT_EQ(pcl, perception::euclidean_clusters(cloud, 0.5, 1, 100, perception::ClusteringBackend::kFast));
  EXPECT_EQ(pcl.size(), 2u);
  EXPECT_FALSE(mapped("libOSMesa"));

  // A scene render maps OSMesa.
  render::SceneSpec spec;
  render::SceneRenderOptions opt;
  opt.width = 64;
  opt.height = 48;
  render::Image img;
  const Status st = render::render_scene(spec, render::auto_camera(spec, 64.0 / 48.0), opt, &img);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(img.width, 64);
  EXPECT_TRUE(mapped("libOSMesa"));
}

TEST(Modules, AMissingGlModuleIsOneLineNamingTheImageAndTheModule) {
  const std::string dir = test::fresh_dir("no_gl_module");
  setenv("APFSIM_GL_MODULE", "/nonexistent/libapfsim_gl.so", 1);
  const auto r = test::run_cli("run " + test::source_path("tests/app/scenarios/free_3d.yaml") + " --out " + dir +
                               " --image-size 320x240");
  unsetenv("APFSIM_GL_MODULE");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "apfsim: " + dir + "/scene.png: render: cannot load libapfsim_gl.so (/nonexistent/libapfsim_gl.so: cannot open "
                         "shared object file: No such file or directory); set APFSIM_GL_MODULE to its path\n");
}

TEST(Modules, AMissingPclModuleIsABadScenarioNamingTheKey) {
  const std::string dir = test::fresh_dir("no_pcl_module");
  setenv("APFSIM_PCL_MODULE", "/nonexistent/libapfsim_pcl.so", 1);
  const std::string sc = test::source_path("scenarios/s3_cylinders.yaml");
  const auto r = test::run_cli("run " + sc + " --set perception.backend=pcl --no-render --out " + dir);
  unsetenv("APFSIM_PCL_MODULE");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, sc + ": perception.backend: perception: the PCL back end: cannot load libapfsim_pcl.so "
                        "(/nonexistent/libapfsim_pcl.so: cannot open shared object file: No such file or directory); "
                        "set APFSIM_PCL_MODULE to its path\n");
}
