#include "blendem/perf/reference_mixer.hpp"

#include <filesystem>

#include "blendem/fill/placement.hpp"
#include "blendem/fill/settle.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/perf/reference_bed.hpp"

namespace blendem {

namespace {

// The paper's case 1-3 as a case file, for any bead count.
std::string mixer_case(std::size_t particles) {
  return "name = \"bench_mixer\"\n"
         "[simulation]\ntime_step = \"1e-5 s\"\n"
         "[mixer]\ntype = \"ribbon_mixer\"\nspeed = \"60 rpm\"\n"
         "[particles]\ncount = " +
         std::to_string(particles) +
         "\nlattice = \"fcc\"\nspacing = \"1.65 mm\"\njitter = \"0.07 mm\"\n"
         "[fill]\nrest_speed = \"5 mm/s\"\nmax_time = \"5 s\"\n";
}

}  // namespace

ReferenceMixer reference_mixer(std::size_t particles, const std::string& cache_dir, void (*log)(const std::string&)) {
  CaseLoadOptions load;
  load.cache_dir = cache_dir;
  Case c = load_case_text(mixer_case(particles), "bench_mixer.toml", load);
  ReferenceMixer mixer;
  mixer.model = c.model;
  mixer.body_meshes = c.body_meshes;
  mixer.state = place_particles(c.model, c.particles);
  const std::string cache =
      (std::filesystem::path(cache_dir) / ("mixer_" + std::to_string(particles) + "_v1.snap")).string();
  if (read_settled(cache, mixer.state.particles)) {
    log("settled mixer of " + std::to_string(particles) + " beads read from " + cache);
    return mixer;
  }
  log("settling the mixer with " + std::to_string(particles) + " beads once (cached in " + cache_dir + ")");
  const SettleReport r = settle_bed(c.model, mixer.state, c.fill);
  log("settled after " + std::to_string(r.time) + " s" + (r.at_rest ? "" : " (not quite at rest)"));
  keep_settled(cache_dir, cache, mixer.state);
  return mixer;
}

}  // namespace blendem
