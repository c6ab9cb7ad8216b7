// The mesh loader's per-process cache: a file read again is the first
// read's copy, and a file changed on disk, another scale or a failed read is
// parsed again.
#include "sim/mesh_loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace apfsim::sim {
namespace {

namespace fs = std::filesystem;

// A directory of this process's own (ctest may run these tests in parallel,
// and a sanitizer build's beside a release build's), removed after each test.
fs::path test_dir() { return fs::temp_directory_path() / ("apfsim_mesh_loader_test_" + std::to_string(::getpid())); }

class MeshLoader : public ::testing::Test {
 protected:
  void TearDown() override {
    std::error_code e;
    fs::remove_all(test_dir(), e);
  }
};

std::string write_obj(const std::string& name, const std::string& text) {
  const fs::path dir = test_dir();
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::trunc) << text;
  return path;
}

const char* kTetrahedron =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST_F(MeshLoader, ASecondLoadOfTheSameFileIsTheFirstsCopyWithoutASecondParse) {
  const std::string path = write_obj("tetra_twice.obj", kTetrahedron);
  const MeshCacheStats before = mesh_cache_stats();
  TriangleMesh a, b;
  ASSERT_TRUE(load_mesh(path, 1.0, &a).ok());
  ASSERT_TRUE(load_mesh(path, 1.0, &b).ok());
  const MeshCacheStats after = mesh_cache_stats();
  EXPECT_EQ(after.parses - before.parses, 1);
  EXPECT_EQ(after.hits - before.hits, 1);
  ASSERT_EQ(a.triangles.size(), 4u);
  EXPECT_EQ(a.vertices_m, b.vertices_m);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST_F(MeshLoader, AnotherScaleIsParsedAndScaled) {
  const std::string path = write_obj("tetra_scaled.obj", kTetrahedron);
  TriangleMesh one, two;
  ASSERT_TRUE(load_mesh(path, 1.0, &one).ok());
  const MeshCacheStats before = mesh_cache_stats();
  ASSERT_TRUE(load_mesh(path, 2.0, &two).ok());
  EXPECT_EQ(mesh_cache_stats().parses - before.parses, 1);
  ASSERT_EQ(one.vertices_m.size(), two.vertices_m.size());
  for (size_t i = 0; i < one.vertices_m.size(); ++i) EXPECT_EQ(two.vertices_m[i], 2.0f * one.vertices_m[i]);
}

TEST_F(MeshLoader, AFileChangedOnDiskIsReadAgain) {
  const std::string path = write_obj("tetra_changed.obj", kTetrahedron);
  TriangleMesh first, second;
  ASSERT_TRUE(load_mesh(path, 1.0, &first).ok());
  ASSERT_EQ(first.triangles.size(), 4u);
  write_obj("tetra_changed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_TRUE(load_mesh(path, 1.0, &second).ok());
  EXPECT_EQ(second.triangles.size(), 1u);
}

TEST_F(MeshLoader, AFailedReadIsNotKeptAndTheMendedFileLoads) {
  const std::string path = write_obj("mended.obj", "this is not a mesh\n");
  TriangleMesh m;
  const Status bad = load_mesh(path, 1.0, &m);
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.message.find(path), std::string::npos) << bad.message;
  write_obj("mended.obj", kTetrahedron);
  EXPECT_TRUE(load_mesh(path, 1.0, &m).ok());
  EXPECT_EQ(m.triangles.size(), 4u);
  const Status missing = load_mesh(path + ".none", 1.0, &m);
  EXPECT_FALSE(missing.ok());
  EXPECT_TRUE(m.triangles.empty());
}

}  // namespace
}  // namespace apfsim::sim
