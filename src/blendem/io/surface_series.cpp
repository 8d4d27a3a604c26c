#include "blendem/io/surface_series.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "blendem/core/input_error.hpp"
#include "blendem/io/time_series.hpp"

namespace blendem {
namespace {
constexpr const char* kHeader = "time_s,rotations,ix,iz,x_m,z_m,count,vx_m_s,vz_m_s,speed_m_s";
}

SurfaceSeriesWriter::SurfaceSeriesWriter(const std::string& path) { csv_.create(path, kHeader, "surface series", 8); }

SurfaceSeriesWriter::SurfaceSeriesWriter(const std::string& path, double resume_time, double time_step) {
  csv_.resume(path, resume_time, time_step, "surface series", 8);
}

void SurfaceSeriesWriter::append(double time, double rotations, const SurfaceField& f) {
  for (int iz = 0; iz < f.nz; ++iz)
    for (int ix = 0; ix < f.nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iz) * f.nx + ix;
      if (f.count[k] == 0) continue;
      csv_.rows() << time << "," << rotations << "," << ix << "," << iz << "," << f.x0 + (ix + 0.5) * f.dx << ","
                  << f.z0 + (iz + 0.5) * f.dz << "," << f.count[k] << "," << f.vx[k] << "," << f.vz[k] << ","
                  << f.speed(ix, iz) << "\n";
    }
  csv_.commit();
}

std::vector<SurfaceSample> read_surface_series(const std::string& path, const SurfaceField& grid) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the surface series");
  std::string line;
  if (!std::getline(in, line) || line != kHeader) throw InputError(path + ":1: not a blendem surface.csv header");
  std::vector<SurfaceSample> out;
  const std::size_t cells = static_cast<std::size_t>(grid.nx) * grid.nz;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    double t, rot, x, z, vx, vz, speed;
    int ix, iz;
    unsigned count;
    if (std::sscanf(line.c_str(), "%lf,%lf,%d,%d,%lf,%lf,%u,%lf,%lf,%lf", &t, &rot, &ix, &iz, &x, &z, &count, &vx, &vz,
                    &speed) != 10 ||
        ix < 0 || iz < 0 || ix >= grid.nx || iz >= grid.nz)
      throw InputError(path + ":" + std::to_string(number) + ": not a surface row of this case's grid");
    if (out.empty() || out.back().time != t) {
      SurfaceSample s{t, rot, grid};
      s.field.count.assign(cells, 0);
      s.field.vx.assign(cells, 0);
      s.field.vz.assign(cells, 0);
      out.push_back(std::move(s));
    }
    SurfaceField& f = out.back().field;
    const std::size_t k = static_cast<std::size_t>(iz) * grid.nx + ix;
    f.count[k] = count;
    f.vx[k] = vx;
    f.vz[k] = vz;
  }
  return out;
}

}  // namespace blendem
