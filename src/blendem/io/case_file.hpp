#pragma once
// A case file (TOML) turned into a model and the run's settings, with every key
// checked. The keys, defaults and units are listed in cases/reference.toml.
#include <string>
#include <vector>

#include "blendem/analysis/mixing_analysis.hpp"
#include "blendem/fill/placement.hpp"
#include "blendem/fill/settle.hpp"
#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/geometry/triangle_mesh.hpp"
#include "blendem/integrate/model.hpp"
#include "blendem/particles/size_distribution.hpp"

namespace blendem {

struct OutputSettings {
  double series_interval = 1e-3;    // s of simulated time between time-series rows
  double snapshot_interval = 0;     // s of simulated time between snapshots; 0: only the last
  double log_interval = 10;         // s of wall-clock between log lines without a terminal
  double checkpoint_interval = 600; // s of wall-clock between checkpoints (and one at the end)
  bool vtk = true;                  // also write each snapshot as VTK (vtk/, series.pvd)
};

struct Case {
  std::string file;       // as given
  std::string name;
  bool name_given = false;  // by the `name` key (else the file's name: a run folder's copy is case.toml)
  Model model;
  ParticleSpec particles;
  OutputSettings output;
  FillSettings fill;
  AnalysisSettings analysis;
  std::vector<std::string> mesh_files;  // resolved paths of the meshes the case reads
  // What each body looks like, body frame, for pictures and VTK: its mesh, or
  // its analytic shapes meshed (empty for a body of unbounded shapes only).
  std::vector<TriangleMesh> body_meshes;
  double duration = 0.1;  // s of simulated time
  double critical_time_step = 0;  // s, Eq. 15 for the smallest particle
  // m, the beads' volume-mean diameter as run (coarse under coarse graining):
  // the analysis cells' and the bed report's bead.
  double bead_diameter = 0;
  double largest_diameter = 0;  // m, of any bead as run
  // Coarse graining (docs/COARSE_GRAIN.md): the scale factor l and the original
  // beads the case describes; `model` and `particles` hold the coarse system.
  double coarse_grain = 1;
  Material original_material;
  std::size_t original_count = 0;
  // fill.bed: a snapshot of a settled bed of original beads to start from
  // (resolved from the case's folder); empty: place and settle.
  std::string fill_bed;
  // [mixer]: the gaps a bead can be caught in (check compares them with the beads).
  std::vector<Clearance> mixer_clearances;
  // [particles.size]: the beads' sizes (particles.size: drawn at placement);
  // without it every bead has the material's diameter.
  SizeDistribution size;
  bool sized = false;
};

struct CaseLoadOptions {
  std::string mesh_dir;       // read meshes from here by file name (a run folder's meshes/)
  std::string cache_dir = "-";  // baked grids; "-": default_cache_dir(); empty: no cache
  bool bake = true;             // false: leave mesh grids unbaked (a report reads the case, never steps it)
};

// What a valid case may still get wrong, a line each, which `run` logs as
// warnings: each gap of the mixer narrower than the largest bead (a bead the
// blade sweeps into it is pinched), and an fcc lattice of [particles] whose
// jitter lets nearest sites close by more than their gap (2√2·jitter along a
// face diagonal; the check of the key allows 2·jitter).
std::vector<std::string> case_warnings(const Case& c);

// Reads and checks `file`; throws InputError naming file, line and key.
Case load_case(const std::string& file, const CaseLoadOptions& options = {});
// The same for the text of a case; `file` names it in messages, and relative
// mesh paths start from its folder.
Case load_case_text(const std::string& text, const std::string& file, const CaseLoadOptions& options = {});

}  // namespace blendem
