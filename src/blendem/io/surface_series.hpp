#pragma once
// surface.csv: the surface velocity field at every analysis time, one row per
// segment that holds beads of the top layer (docs/FORMATS.md).
#include <fstream>
#include <string>
#include <vector>

#include "blendem/analysis/surface_velocity.hpp"
#include "blendem/io/time_series.hpp"

namespace blendem {

class SurfaceSeriesWriter {
 public:
  explicit SurfaceSeriesWriter(const std::string& path);                               // new run
  SurfaceSeriesWriter(const std::string& path, double resume_time, double time_step);  // resumed run
  void append(double time, double rotations, const SurfaceField& field);
  const RowsDigest& digest() const { return csv_.digest(); }

 private:
  CsvAppender csv_;
};

struct SurfaceSample {
  double time = 0, rotations = 0;
  SurfaceField field;
};

// Reads surface.csv back; the grid (nx, nz, x0, z0, dx, dz) comes from the
// caller, who knows the case. Throws InputError naming the file and line.
std::vector<SurfaceSample> read_surface_series(const std::string& path, const SurfaceField& grid);

}  // namespace blendem
