// Reading STL meshes and the checks a wall mesh must pass.
#include "blendem/geometry/stl_reader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "blendem/geometry/stl_writer.hpp"
#include "blendem/core/input_error.hpp"

namespace blendem {
namespace {

namespace fs = std::filesystem;

// A closed cube of side `a` (m) with outward-facing triangles.
TriangleMesh cube(double a) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({a * (i & 1), a * ((i >> 1) & 1), a * ((i >> 2) & 1)});
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

std::string temp(const std::string& name) {
  return (fs::temp_directory_path() / ("blendem_stl_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string message_of(const std::string& path, double scale = 1e-3, const std::string& unit = "mm") {
  try {
    load_wall_mesh(path, scale, unit);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StlReader, BinaryRoundTripGivesTheCubeVolume) {
  const std::string path = temp("cube.stl");
  write_stl_binary(path, cube(0.02), 1000);  // written in mm
  const TriangleMesh m = load_wall_mesh(path, 1e-3, "mm");
  EXPECT_EQ(m.vertices.size(), 8u);  // shared vertices merged
  EXPECT_EQ(m.faces.size(), 12u);
  EXPECT_NEAR(m.volume(), 8e-6, 1e-12);
}

TEST(StlReader, AsciiGivesTheSameMesh) {
  const TriangleMesh c = cube(0.02);
  const std::string path = temp("cube_ascii.stl");
  {
    std::ofstream out(path);
    out << "solid cube\n";
    for (const auto& f : c.faces) {
      out << "  facet normal 0 0 0\n    outer loop\n";
      for (auto v : f) out << "      vertex " << c.vertices[v].x * 1000 << " " << c.vertices[v].y * 1000 << " "
                           << c.vertices[v].z * 1000 << "\n";
      out << "    endloop\n  endfacet\n";
    }
    out << "endsolid cube\n";
  }
  const TriangleMesh m = load_wall_mesh(path, 1e-3, "mm");
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_NEAR(m.volume(), 8e-6, 1e-12);
}

TEST(StlReader, OpenMeshIsRefused) {
  TriangleMesh c = cube(0.02);
  c.faces.pop_back();
  const std::string path = temp("open.stl");
  write_stl_binary(path, c, 1000);
  EXPECT_NE(message_of(path).find("not closed"), std::string::npos) << message_of(path);
}

TEST(StlReader, FlippedTriangleIsRefused) {
  TriangleMesh c = cube(0.02);
  std::swap(c.faces[3][0], c.faces[3][1]);
  const std::string path = temp("flipped.stl");
  write_stl_binary(path, c, 1000);
  EXPECT_NE(message_of(path).find("inconsistent orientation"), std::string::npos) << message_of(path);
}

TEST(StlReader, InsideOutMeshIsRefused) {
  TriangleMesh c = cube(0.02);
  for (auto& f : c.faces) std::swap(f[0], f[1]);
  const std::string path = temp("inside_out.stl");
  write_stl_binary(path, c, 1000);
  EXPECT_NE(message_of(path).find("inwards"), std::string::npos) << message_of(path);
}

TEST(StlReader, DegenerateTrianglesAreRefused) {
  TriangleMesh c = cube(0.02);
  c.faces.push_back({0, 0, 1});
  const std::string path = temp("degenerate.stl");
  write_stl_binary(path, c, 1000);
  EXPECT_NE(message_of(path).find("degenerate"), std::string::npos) << message_of(path);
}

TEST(StlReader, ImplausibleSizeForItsUnitIsRefused) {
  const std::string path = temp("tiny.stl");
  write_stl_binary(path, cube(0.02), 1000);  // 20 mm, but declared in µm
  EXPECT_NE(message_of(path, 1e-6, "um").find("is the unit right"), std::string::npos);
}

TEST(StlReader, TruncatedEmptyAndGarbageFilesAreRefused) {
  const std::string path = temp("truncated.stl");
  write_stl_binary(path, cube(0.02), 1000);
  fs::resize_file(path, fs::file_size(path) - 30);
  EXPECT_NE(message_of(path).find("truncated"), std::string::npos) << message_of(path);
  std::ofstream(temp("empty.stl"));
  EXPECT_NE(message_of(temp("empty.stl")).find("empty"), std::string::npos);
  std::ofstream(temp("garbage.stl")) << "this is not a mesh";
  EXPECT_NE(message_of(temp("garbage.stl")).find("not an STL"), std::string::npos);
  std::ofstream(temp("bad_ascii.stl")) << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 2\n";
  EXPECT_NE(message_of(temp("bad_ascii.stl")).find(":4:"), std::string::npos) << message_of(temp("bad_ascii.stl"));
  EXPECT_NE(message_of(temp("missing.stl")).find("cannot open"), std::string::npos);
}

TEST(StlReader, AClosedMeshThatEnclosesNothingIsRefused) {
  // One triangle and its copy facing the other way: every edge is shared by
  // two triangles that agree, and there is no inside.
  TriangleMesh sheet;
  sheet.vertices = {{0, 0, 0}, {0.02, 0, 0}, {0, 0.02, 0}};
  sheet.faces = {{0, 1, 2}, {0, 2, 1}};
  const std::string path = temp("sheet.stl");
  write_stl_binary(path, sheet, 1000);
  EXPECT_NE(message_of(path).find("encloses no volume"), std::string::npos) << message_of(path);
  // A thin plate is a solid: 20 mm square, 0.1 mm thick.
  TriangleMesh plate = cube(0.02);
  for (Vec3& v : plate.vertices) v.z *= 0.005;
  write_stl_binary(temp("plate.stl"), plate, 1000);
  EXPECT_EQ(message_of(temp("plate.stl")), "");
}

TEST(StlReader, AFolderADeviceOrAnOversizedFileAsTheMeshIsRefused) {
  EXPECT_NE(message_of(fs::temp_directory_path().string()).find("is a folder, not a mesh"), std::string::npos);
  EXPECT_NE(message_of("/dev/zero").find("not a regular file"), std::string::npos) << message_of("/dev/zero");
  // A sparse file: the size is refused before a byte is read.
  const std::string huge = temp("huge.stl");
  std::ofstream(huge).close();
  fs::resize_file(huge, kMaxMeshFileBytes + 1);
  EXPECT_NE(message_of(huge).find("a mesh file has at most 500000084"), std::string::npos) << message_of(huge);
  fs::remove(huge);
}

}  // namespace
}  // namespace blendem
