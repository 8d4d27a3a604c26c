#pragma once
// VTK output for ParaView: binary XML PolyData (.vtp, raw appended data) for
// the beads of a snapshot and for each body at its angle of the moment, and a
// .pvd collection that strings them into a time series (docs/FORMATS.md).
#include <string>
#include <vector>

#include "blendem/fill/bed_report.hpp"
#include "blendem/fill/median_labels.hpp"
#include "blendem/geometry/triangle_mesh.hpp"
#include "blendem/integrate/model.hpp"
#include "blendem/integrate/state.hpp"

namespace blendem {

// The beads: points with id, label_x/label_y/label_z (0 or 1, the labels of
// t = 0), velocity, angular_velocity and radius, one vertex cell per bead.
void write_vtk_particles(const std::string& path, const ParticleStore& particles, const BedLabels& labels);

// A body's mesh (body frame) placed by the body's pose at `time`.
void write_vtk_body(const std::string& path, const TriangleMesh& mesh, const Body& body, double time);

struct PvdEntry {
  double time = 0;
  int part = 0;      // 0: the beads; 1 + b: body b
  std::string file;  // relative to the .pvd
  std::string name;  // the part's name
};
// Writes the whole collection (atomically: a reader never sees half a file).
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

// Writes one snapshot's files into `dir` (particles_<step>.vtp and
// <body>_<step>.vtp for every body with a mesh) and appends them to `entries`.
void write_vtk_snapshot(const std::string& dir, const Model& model, const std::vector<TriangleMesh>& body_meshes,
                        const State& state, const BedLabels& labels, std::vector<PvdEntry>& entries);

// The entries of the files already in `dir` up to `last_step` (a resumed run
// continues the collection); later files are left to be overwritten.
std::vector<PvdEntry> vtk_entries_in(const std::string& dir, const Model& model, std::uint64_t last_step);

}  // namespace blendem
