// `blendem run`: a case from placement to the last snapshot, with its outputs.
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "blendem/app/commands.hpp"
#include "blendem/app/progress.hpp"
#include "blendem/core/version.hpp"
#include "blendem/fill/placement.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/io/atomic_file.hpp"
#include "blendem/io/case_error.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/io/snapshot.hpp"
#include "blendem/io/time_series.hpp"
#include "blendem/walls/leaks.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

int bad_input(const std::string& message) {
  std::fprintf(stderr, "blendem: error: %s\n", message.c_str());
  return kExitBadInput;
}

// Makes the output folder; refuses a non-empty one unless forced.
std::string prepare_output(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(dir + ": the output path exists and is not a folder");
    if (!fs::is_empty(dir, ec) && !force)
      throw InputError(dir + ": output folder exists and is not empty; pass --force to replace its files");
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());
  const std::string probe = (fs::path(dir) / ".write-test").string();
  {
    std::ofstream test(probe);
    if (!test) throw InputError(dir + ": the output folder is not writable");
  }
  fs::remove(probe, ec);
  fs::create_directories(fs::path(dir) / "snapshots", ec);
  return dir;
}

void set_up_logging(const std::string& dir) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>((fs::path(dir) / "run.log").string(), true);
  auto logger = std::make_shared<spdlog::logger>("blendem", spdlog::sinks_init_list{console, file});
  logger->set_pattern("[%H:%M:%S] %v");
  spdlog::set_default_logger(logger);
}

std::string snapshot_name(std::uint64_t step) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "snapshot_%09llu.bin", static_cast<unsigned long long>(step));
  return buf;
}

}  // namespace

int run_command(const RunOptions& options) {
  Case c;
  std::string out_dir;
  State state;
  try {
    c = load_case(options.case_file);
    out_dir = options.out_dir.empty() ? (fs::path("out") / c.name).string() : options.out_dir;
    try {
      state = place_particles(c.model, c.particles);
    } catch (const std::runtime_error& e) {
      throw InputError(options.case_file + ": particles.count: " + e.what());
    }
    prepare_output(out_dir, options.force);
  } catch (const InputError& e) {
    return bad_input(e.what());
  }
  const int threads = apply_thread_count(options.threads);
  set_up_logging(out_dir);
  if (options.quiet) spdlog::set_level(spdlog::level::warn);
  fs::copy_file(options.case_file, fs::path(out_dir) / "case.toml", fs::copy_options::overwrite_existing);
  spdlog::info("blendem {} — case '{}' ({}), {} particles, {} threads, output in {}", kVersion, c.name, c.file,
               state.particles.size(), threads, out_dir);

  const Model& model = c.model;
  const double dt = model.time_step;
  const auto total_steps = static_cast<std::uint64_t>(std::llround(c.duration / dt));
  const auto series_every = std::max<std::uint64_t>(1, std::llround(c.output.series_interval / dt));
  const std::uint64_t snapshot_every =
      c.output.snapshot_interval > 0 ? std::max<std::uint64_t>(1, std::llround(c.output.snapshot_interval / dt)) : 0;
  const fs::path out(out_dir);
  const auto wall_start = std::chrono::steady_clock::now();
  std::string status = "finished", failure;
  std::size_t leaks = 0;
  int code = kExitOk;
  try {
    TimeSeriesWriter series((out / "series.csv").string(), model);
    initialize(model, state);
    leaks = count_leaks(model, state);
    series.append(model, state, kinetic_energy(state), leaks);
    write_snapshot((out / "snapshots" / snapshot_name(0)).string(), state);
    Progress progress(c.duration, state.particles.size(), c.output.log_interval, options.quiet);
    progress.update(state.time, state.step, leaks);
    while (state.step < total_steps) {
      step(model, state);
      if (state.step % series_every == 0 || state.step == total_steps) {
        leaks = count_leaks(model, state);
        series.append(model, state, kinetic_energy(state), leaks);
      }
      if ((snapshot_every && state.step % snapshot_every == 0) || state.step == total_steps)
        write_snapshot((out / "snapshots" / snapshot_name(state.step)).string(), state);
      progress.update(state.time, state.step, leaks, state.step == total_steps);
    }
    progress.finish();
  } catch (const StepFault& e) {
    status = "stopped by a runtime guard";
    failure = e.what();
    spdlog::error("run stopped: {}", e.what());
    code = kExitFailure;
  } catch (const std::runtime_error& e) {
    status = "stopped by an I/O failure";
    failure = e.what();
    spdlog::error("run stopped: {}", e.what());
    code = kExitFailure;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double particle_steps = static_cast<double>(state.step) * state.particles.size();
  nlohmann::json summary = {
      {"case", c.name},
      {"case_file", c.file},
      {"version", kVersion},
      {"status", status},
      {"threads", threads},
      {"particles", state.particles.size()},
      {"steps", state.step},
      {"simulated_time_s", state.time},
      {"time_step_s", dt},
      {"wall_time_s", wall},
      {"particle_steps_per_second", wall > 0 ? particle_steps / wall : 0},
      {"final_kinetic_energy_J", state.initialized ? kinetic_energy(state) : 0.0},
      {"leaks", leaks},
      {"neighbor_rebuilds", state.rebuilds},
      {"max_overlap_fraction", state.diagnostics.max_overlap_fraction},
  };
  if (!failure.empty()) summary["failure"] = failure;
  for (int p = 0; p < kPhaseCount; ++p) summary["phase_seconds"][kPhaseNames[p]] = state.timers.seconds[p];
  for (std::size_t b = 0; b < model.bodies.size() && b < state.loads.size(); ++b)
    summary["bodies"][model.bodies[b].name] = {{"torque_Nm", state.loads[b].torque},
                                               {"power_W", state.loads[b].power},
                                               {"force_N",
                                                {state.loads[b].force.x, state.loads[b].force.y,
                                                 state.loads[b].force.z}}};
  try {
    write_file_atomically((out / "summary.json").string(), [&](std::ostream& o) { o << summary.dump(2) << "\n"; });
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    code = kExitFailure;
  }
  if (code == kExitOk) {
    std::printf("%s: %llu steps of %zu particles in %.1f s (%.3g particle-steps/s), final kinetic energy %.4g J, "
                "%zu leaks\n",
                c.name.c_str(), static_cast<unsigned long long>(state.step), state.particles.size(), wall,
                wall > 0 ? particle_steps / wall : 0.0, kinetic_energy(state), leaks);
    std::printf("outputs in %s: summary.json, series.csv, run.log, snapshots/\n", out_dir.c_str());
  }
  return code;
}

}  // namespace blendem
