#pragma once
// The walls of a case that come from meshes: [[body]] tables with `mesh = ...`
// and the built-in [mixer]. Meshes are read and checked while the case is
// read; their grids are baked (or read from the cache) once every body is
// known, because a mesh's free side may be detected from the other bodies.
#include <string>
#include <vector>

#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/geometry/triangle_mesh.hpp"
#include "blendem/integrate/model.hpp"
#include "blendem/io/case_table.hpp"

namespace blendem {

struct WallContext {
  std::string case_dir;   // relative mesh paths start here
  std::string mesh_dir;   // when set (a resumed run), meshes are read from here by file name
  std::string cache_dir;  // baked grids; empty: no cache
  double radius = 0;      // m, the largest bead's radius: the grids' band reaches beyond it
  double smallest_radius = 0;  // m, the smallest bead's: the grids' default spacing follows it (0: radius)
  // The materials a wall may name (`material = "..."`); the walls of a case
  // of bead groups take each bead material's wall_* values by default.
  std::vector<std::string> wall_materials;
  bool per_material_walls = false;
};

struct PendingMesh {
  unsigned body = 0, shape = 0;
  TriangleMesh mesh;
  std::string side;       // "auto", "inside" or "outside"
  bool container_given = false;
  double spacing = 0, band = 0;
  std::string table;      // for messages
  std::string file;       // the mesh file read
  std::string part;       // which part of its body the mesh is, where the body has several
};

// The distance between two bodies' bounding boxes (0 where they overlap).
double box_gap(const Body& a, const Body& b);
// Warns (log) of each solid mesh whose box is away from every container's.
void warn_of_meshes_far_away(const std::vector<PendingMesh>& pending, const Model& model);

// A wall's `material` key (Body::material), and whether its restitution and
// friction default to NaN (the materials' pair, or each bead material's wall_* values).
bool read_wall_material(CaseTable& t, const WallContext& ctx, Body& body);

// [body.rotation] of any body: axis_point, axis, speed, ramp, start.
void read_rotation(CaseTable& r, RotationMotion& motion);

// A [[body]] with `mesh = "file.stl"`: reads the mesh keys and appends the
// body (one grid shape). Records the mesh file's resolved path in `files`.
void read_mesh_body(CaseTable& t, const WallContext& ctx, Model& model, std::vector<PendingMesh>& pending,
                    std::vector<std::string>& files);

// [mixer] type = "ribbon_mixer": the casing and the turning blade (its parts
// as shapes, its whole mesh into `looks`). Returns the mixer's spec (for its
// clearances).
RibbonMixerSpec read_mixer(CaseTable& t, const WallContext& ctx, Model& model, std::vector<PendingMesh>& pending,
                           std::vector<TriangleMesh>& looks);

// Decides "auto" sides, bakes or loads every grid and points the shapes at them
// (with `bake` false, only decides the sides: for a reader that never steps).
void bake_pending_meshes(std::vector<PendingMesh>& pending, const WallContext& ctx, Model& model, bool bake = true);

}  // namespace blendem
