#include "blendem/app/run_loop.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <nlohmann/json.hpp>

#include "blendem/app/fill_phase.hpp"
#include "blendem/app/overlap_log.hpp"
#include "blendem/app/progress.hpp"
#include "blendem/app/signals.hpp"
#include "blendem/core/core_share.hpp"
#include "blendem/core/user_text.hpp"
#include "blendem/core/version.hpp"
#include "blendem/integrate/step.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/io/checkpoint.hpp"
#include "blendem/io/mixing_series.hpp"
#include "blendem/io/snapshot.hpp"
#include "blendem/io/surface_series.hpp"
#include "blendem/io/vtk_output.hpp"
#include "blendem/io/time_series.hpp"
#include "blendem/integrate/leaks.hpp"
#include "blendem/report/csv_table.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

using Clock = std::chrono::steady_clock;

// The most steps the run takes in one call of advance() (a second or two of
// the paper's mixer on two cores): the loop looks for signals and the
// checkpoint interval between calls.
constexpr std::uint64_t kRunChunk = 32;
// Seconds of stepping over which the run measures its share of the cores.
constexpr double kShareWindow = 10;
// Stepping shorter than this says little of the cores (start-up faults).
constexpr double kShortestJudged = 0.05;

// For the tests of interrupted runs: BLENDEM_TEST_RAISE_AT_STEP="STEP:SIGNAL"
// makes the run raise SIGNAL in itself once a call of advance() ends at or
// past STEP, after that call's outputs and before its checkpoint, so that a
// test kills or stops a run at a step rather than at a moment of the clock.
// "STEP:SIGNAL:stepping" raises it instead inside the stretch of stepping that
// starts at or past STEP (a stop there counts in the run's core share).
class RaiseAtStep {
 public:
  RaiseAtStep() {
    const char* v = std::getenv("BLENDEM_TEST_RAISE_AT_STEP");
    unsigned long long step = 0;
    int signal = 0;
    char where[16] = {};
    const int n = v ? std::sscanf(v, "%llu:%d:%15s", &step, &signal, where) : 0;
    if (n >= 2) step_ = step, signal_ = signal, stepping_ = n == 3 && std::string(where) == "stepping";
  }
  void check(std::uint64_t step, bool stepping) {
    if (signal_ == 0 || step < step_ || stepping != stepping_) return;
    const int signal = signal_;
    signal_ = 0;
    std::raise(signal);
  }

 private:
  std::uint64_t step_ = 0;
  int signal_ = 0;
  bool stepping_ = false;
};

// A share of the cores below kSharedCoresBelow, told by what the threads did
// when they did not run: waited for a core, or neither (paused).
std::string low_share_warning(double share, int threads, const ProcessTimes& from, const ProcessTimes& to) {
  return looks_paused(from, to, threads) ? paused_warning(share, threads) : shared_cores_warning(share, threads);
}

std::string snapshot_name(std::uint64_t step) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "snapshot_%09llu.bin", static_cast<unsigned long long>(step));
  return buf;
}

// mixing.csv's rows of its last time (each axis, component and ratio), or null
// without any: what a script wants of the indices without parsing the file.
nlohmann::json last_mixing_rows(const std::string& out_dir) {
  const std::filesystem::path file = std::filesystem::path(out_dir) / "mixing.csv";
  if (!std::filesystem::exists(file)) return nullptr;
  CsvTable t;
  try {
    t = read_csv(file.string());
  } catch (const std::exception&) {
    return nullptr;  // the summary is written whatever the series hold
  }
  const int c_time = t.column("time_s");
  if (t.rows.empty() || c_time < 0) return nullptr;
  const double last = t.rows.back()[static_cast<std::size_t>(c_time)];
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.rows[i][static_cast<std::size_t>(c_time)] != last) continue;
    nlohmann::json r;
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      if (t.header[c] == "time_s") continue;
      if (t.header[c] == "axis")
        r["axis"] = t.text[i][c];
      else if (std::isfinite(t.rows[i][c]))
        r[t.header[c]] = t.rows[i][c];
    }
    rows.push_back(r);
  }
  return {{"time_s", last}, {"rows", rows}};
}

nlohmann::json summary_of(const RunSetup& s, const std::string& status, const std::string& failure, double wall,
                          std::uint64_t steps_this_session, std::size_t leaks, double core_share) {
  const Model& model = s.run_case.model;
  const State& state = s.state;
  const double rate = wall > 0 ? static_cast<double>(steps_this_session) * state.particles.size() / wall : 0;
  nlohmann::json j = {
      {"case", s.run_case.name},
      {"case_file", s.run_case.file},
      {"version", kVersion},
      {"status", status},
      {"resumed", s.resumed},
      {"threads", s.threads},
      {"ranks", s.stepper ? s.stepper->ranks() : 1},
      {"particles", state.particles.size()},
      {"steps", state.step},
      {"simulated_time_s", state.time},
      {"time_step_s", model.time_step},
      {"wall_time_s", wall},
      {"particle_steps_per_second", rate},
      {"core_share", core_share},
      {"final_kinetic_energy_J", state.work.initialized ? kinetic_energy(state) : 0.0},
      {"leaks", leaks},
      {"neighbor_rebuilds", state.rebuilds},
      {"max_overlap_fraction", state.diagnostics.max_overlap_fraction},
  };
  if (state.work.deepest_of_run.fraction > 0) {
    j["deepest_overlap"] = overlap_json(model, state.work.deepest_of_run);
    j["deepest_overlap"]["excursions_beyond_max_overlap"] = state.work.overlap_excursions;
    j["deepest_overlap"]["longest_excursion_s"] =
        static_cast<double>(state.work.longest_overlap_excursion) * model.time_step;
  }
  if (!failure.empty()) j["failure"] = failure;
  if (!s.fill.is_null()) j["fill"] = s.fill;
  if (nlohmann::json m = last_mixing_rows(s.out_dir); !m.is_null()) j["mixing"] = m;
  for (int p = 0; p < kPhaseCount; ++p) j["phase_seconds"][kPhaseNames[p]] = state.work.timers.seconds[p];
  for (std::size_t b = 0; b < model.bodies.size() && b < state.loads.size(); ++b) {
    const BodyLoad& l = state.loads[b];
    j["bodies"][model.bodies[b].name] = {
        {"torque_Nm", l.torque}, {"power_W", l.power}, {"force_N", {l.force.x, l.force.y, l.force.z}}};
  }
  return j;
}

// The snapshot files in `dir` of steps up to `step`.
std::uint64_t snapshots_until(const fs::path& dir, std::uint64_t step) {
  std::uint64_t n = 0;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    unsigned long long at = 0;
    char rest[8] = {};
    if (std::sscanf(e.path().filename().c_str(), "snapshot_%llu.bi%1s", &at, rest) == 2 && at <= step) ++n;
  }
  return n;
}

std::uint64_t labels_hash(const fs::path& file) { return fs::exists(file) ? file_content_hash(file.string()) : 0; }

}  // namespace

FolderRecord folder_record_of(const std::string& dir, const Case& c, const State& state) {
  const fs::path out(dir);
  const double dt = c.model.time_step;
  FolderRecord r;
  r.case_name = c.name;
  r.series = digest_rows_until((out / "series.csv").string(), state.time, dt);
  if (c.analysis.interval > 0) {
    r.mixing = digest_rows_until((out / "mixing.csv").string(), state.time, dt);
    r.surface = digest_rows_until((out / "surface.csv").string(), state.time, dt);
  }
  r.labels = labels_hash(out / "labels.bin");
  r.snapshots = snapshots_until(out / "snapshots", state.step);
  return r;
}

std::string folder_mismatch(const FolderRecord& expected, const FolderRecord& found, const State& state) {
  char at[160];
  std::snprintf(at, sizeof at, "the run that wrote checkpoint.bin (case %s, step %llu, t = %.6g s)",
                in_quotes(expected.case_name).c_str(), static_cast<unsigned long long>(state.step), state.time);
  const std::string from_elsewhere = ": the checkpoint, or the folder's other files, came from another run";
  auto rows = [&](const char* file, const RowsDigest& e, const RowsDigest& f) -> std::string {
    if (e == f) return "";
    if (e.lines != f.lines)
      return std::string(file) + " holds " + std::to_string(f.lines) + " lines up to the checkpoint's time, and " +
             at + " had written " + std::to_string(e.lines) + from_elsewhere;
    return std::string(file) + " is not what " + at + " had written" + from_elsewhere;
  };
  for (const std::string& why : {rows("series.csv", expected.series, found.series),
                                 rows("mixing.csv", expected.mixing, found.mixing),
                                 rows("surface.csv", expected.surface, found.surface)})
    if (!why.empty()) return why;
  if (expected.labels != found.labels) return std::string("labels.bin is not the one of ") + at + from_elsewhere;
  if (expected.snapshots != found.snapshots)
    return "snapshots/ holds " + std::to_string(found.snapshots) + " snapshot files up to the checkpoint's step, and " +
           at + " had written " + std::to_string(expected.snapshots) + from_elsewhere;
  return "";
}

int run_loop(RunSetup& s, const RunOptions& options) {
  const Case& c = s.run_case;
  const Model& model = c.model;
  State& state = s.state;
  const fs::path out(s.out_dir);
  if (s.resumed && fs::exists(out / "fill.json")) {
    std::ifstream in(out / "fill.json");
    s.fill = nlohmann::json::parse(in, nullptr, false);
    if (s.fill.is_discarded()) s.fill = nullptr;
  }
  const std::string checkpoint = (out / "checkpoint.bin").string();
  const double dt = model.time_step;
  const auto total_steps = static_cast<std::uint64_t>(std::llround(c.duration / dt));
  const auto series_every = std::max<std::uint64_t>(1, std::llround(c.output.series_interval / dt));
  const std::uint64_t snapshot_every =
      c.output.snapshot_interval > 0 ? std::max<std::uint64_t>(1, std::llround(c.output.snapshot_interval / dt)) : 0;
  spdlog::info("blendem {} — {} case '{}' at step {}, {} particles, {}{} threads, output in {}", kVersion,
               s.resumed ? "resuming" : "starting", c.name, state.step, state.particles.size(),
               s.stepper ? std::to_string(s.stepper->ranks()) + " ranks × " : "", s.threads, s.out_dir);
  const std::uint64_t analysis_every =
      c.analysis.interval > 0 ? std::max<std::uint64_t>(1, std::llround(c.analysis.interval / dt)) : 0;
  install_stop_handlers();

  const auto wall_start = Clock::now();
  const std::uint64_t first_step = state.step;
  std::string status = "finished", failure;
  const bool judge_share = core_share_judged(s.threads, usable_cores());
  CoreShare core_share(s.threads), window_share(s.threads);
  std::size_t leaks = 0;
  int code = kExitOk;
  // The step of the checkpoint in the folder (a resumed run starts from one).
  std::optional<std::uint64_t> checkpointed;
  if (s.resumed) checkpointed = state.step;
  std::unique_ptr<TimeSeriesWriter> series;
  std::unique_ptr<MixingSeriesWriter> mixing;
  std::unique_ptr<SurfaceSeriesWriter> surface;
  // The record of what the folder holds: the labels and the snapshots kept
  // as they are written, the series' digests taken from their writers.
  FolderRecord& record = s.record;
  auto write_checkpoint_now = [&] {
    record.series = series->digest();
    if (mixing) record.mixing = mixing->digest(), record.surface = surface->digest();
    if (s.stepper) s.stepper->before_checkpoint(model, state);
    write_checkpoint(checkpoint, state, s.case_hash, record);
    checkpointed = state.step;
  };
  // A guard's stop would come again on a resume (the run is deterministic): no hint then.
  auto what_is_kept = [&](bool resumable) {
    if (!checkpointed) return std::string("no checkpoint was written yet: the run must start again");
    return "the last good checkpoint, of step " + std::to_string(*checkpointed) + ", is kept" +
           (resumable ? ": blendem run --resume " + s.out_dir : "");
  };
  try {
    const std::string vtk_dir = (out / "vtk").string();
    std::vector<PvdEntry> vtk_entries;
    if (s.resumed && c.output.vtk) vtk_entries = vtk_entries_in(vtk_dir, model, state.step);
    auto snapshot = [&] {
      write_snapshot((out / "snapshots" / snapshot_name(state.step)).string(), state);
      ++record.snapshots;
      if (!c.output.vtk) return;
      write_vtk_snapshot(vtk_dir, model, c.body_meshes, state, s.labels, vtk_entries);
      write_pvd((out / "series.pvd").string(), vtk_entries);
    };
    auto analyse = [&] {
      const double rotations = rotations_at(model, state.time);
      mixing->append(state.time, rotations, mixing_rows(model, state, s.labels, c.analysis));
      surface->append(state.time, rotations, surface_field_of(model, state, c.analysis.surface));
    };
    if (s.resumed) {
      series = std::make_unique<TimeSeriesWriter>((out / "series.csv").string(), state.time, dt);
      if (analysis_every) {
        mixing = std::make_unique<MixingSeriesWriter>((out / "mixing.csv").string(), c.analysis.components, state.time, dt);
        surface = std::make_unique<SurfaceSeriesWriter>((out / "surface.csv").string(), state.time, dt);
      }
      leaks = count_leaks(model, state);
    } else {
      record = FolderRecord{};
      record.case_name = c.name;
      series = std::make_unique<TimeSeriesWriter>((out / "series.csv").string(), model);
      s.fill = prepare_bed(c, state, s.out_dir, s.labels);
      record.labels = labels_hash(out / "labels.bin");
      leaks = count_leaks(model, state);
      series->append(model, state, kinetic_energy(state), leaks);
      snapshot();
      if (analysis_every) {
        mixing = std::make_unique<MixingSeriesWriter>((out / "mixing.csv").string(), c.analysis.components);
        surface = std::make_unique<SurfaceSeriesWriter>((out / "surface.csv").string());
        analyse();
      }
    }
    Progress progress(c.duration, state.particles.size(), c.output.log_interval, options.quiet);
    progress.update(state.time, state.step, leaks);
    auto last_checkpoint = Clock::now();
    bool warned_lost_histories = false, warned_shared_cores = false;
    RaiseAtStep raise_at_step;
    // Whether a low share was shared cores or a pause: measured over the
    // same stretch, the gaps between the stepping included (read at every
    // chunk it would cost a small case some 10%).
    const ProcessTimes run_times = process_times_now();
    ProcessTimes window_times = run_times;
    while (state.step < total_steps) {
      if (stop_requested() || (options.stop_at_step > 0 && state.step >= options.stop_at_step)) {
        progress.finish();
        write_checkpoint_now();
        status = "interrupted";
        failure = stop_requested() ? "stopped by signal " + std::to_string(stop_signal())
                                   : std::string("stopped by --stop-at-step");
        spdlog::warn("{} at step {}, t = {:.6g} s; checkpoint written. Continue with: blendem run --resume {}",
                     failure, state.step, state.time, s.out_dir);
        code = kExitInterrupted;
        break;
      }
      // Up to the next step whose state is read (series, analysis, snapshot,
      // the end, --stop-at-step) in one call: advance() fuses the passes
      // between its steps. At most kRunChunk steps, so that a signal and the
      // checkpoint interval are seen soon.
      std::uint64_t next = std::min(total_steps, state.step + kRunChunk);
      auto before_next = [&](std::uint64_t every) {
        if (every) next = std::min(next, (state.step / every + 1) * every);
      };
      before_next(series_every);
      before_next(snapshot_every);
      if (mixing) before_next(analysis_every);
      if (options.stop_at_step > 0) next = std::min(next, std::max(options.stop_at_step, state.step + 1));
      core_share.start(), window_share.start();
      raise_at_step.check(state.step, true);
      bool row_from_stepper = false;  // the series row's figures summed by the ranks
      if (s.stepper) {
        // Across ranks the whole comes back to this rank only for the steps whose state is read.
        // A series row alone is summed over the ranks, the beads left where they are.
        const auto due = [&](std::uint64_t every) { return every && next % every == 0; };
        const bool whole = next == total_steps || due(snapshot_every) || (mixing && due(analysis_every)) ||
                           (options.stop_at_step > 0 && next >= options.stop_at_step);
        s.stepper->advance(model, state, next - state.step,
                           whole ? StepRead::whole : due(series_every) ? StepRead::row : StepRead::clock);
        row_from_stepper = !whole;
      } else
        advance(model, state, next - state.step);
      core_share.stop(), window_share.stop();
      // Measured over stretches of some seconds of stepping, so that a short
      // hiccup does not warn; said once.
      if (window_share.wall_seconds() >= kShareWindow) {
        if (judge_share && window_share.share() < kSharedCoresBelow && !warned_shared_cores) {
          spdlog::warn("at t = {:.6g} s, {}", state.time,
                       low_share_warning(window_share.share(), s.threads, window_times, process_times_now()));
          warned_shared_cores = true;
        }
        window_share = CoreShare(s.threads);
        window_times = process_times_now();
      }
      if (state.step % series_every == 0 || state.step == total_steps) {
        if (state.diagnostics.lost_wall_histories > 0 && !warned_lost_histories) {
          spdlog::warn("a bead touched more than {} wall shapes at once at t = {:.6g} s; the extra contacts run "
                       "without tangential history", kWallSlots, state.time);
          warned_lost_histories = true;
        }
        const RowFigures figures =
            row_from_stepper ? s.stepper->row() : RowFigures{kinetic_energy(state), count_leaks(model, state)};
        leaks = figures.leaks;
        series->append(model, state, figures.kinetic_energy, leaks);
        // Where the deep contacts are (series.csv has the depth of the row's step only).
        OverlapRecord& deep = state.work.deepest_since_look;
        if (deep.fraction > model.guards.report_overlap_fraction)
          spdlog::info("deepest overlap since the last row, {}", describe_overlap(model, deep));
        deep = OverlapRecord{};
      }
      if (mixing && (state.step % analysis_every == 0 || state.step == total_steps)) analyse();
      if ((snapshot_every && state.step % snapshot_every == 0) || state.step == total_steps)
        snapshot();
      raise_at_step.check(state.step, false);
      if (std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >= c.output.checkpoint_interval) {
        write_checkpoint_now();
        last_checkpoint = Clock::now();
      }
      progress.update(state.time, state.step, leaks, state.step == total_steps);
    }
    if (code == kExitOk) {
      progress.finish();
      write_checkpoint_now();
    }
    // Not warned over a window (a run shorter than one, or one whose last part
    // shared): judged as a whole at its end.
    if (judge_share && !warned_shared_cores && core_share.wall_seconds() > kShortestJudged &&
        core_share.share() < kSharedCoresBelow)
      spdlog::warn("while it stepped, {}",
                   low_share_warning(core_share.share(), s.threads, run_times, process_times_now()));
  } catch (const StepFault& e) {
    status = "stopped by a runtime guard";
    failure = e.what();
    spdlog::error("run stopped: {} ({})", e.what(), what_is_kept(false));
    code = kExitFailure;
  } catch (const std::runtime_error& e) {
    status = "stopped by an I/O failure";
    failure = e.what();
    spdlog::error("run stopped: {} ({})", e.what(), what_is_kept(true));
    code = kExitFailure;
  }
  const StepWorkspace& w = state.work;
  if (w.deepest_of_run.fraction > 0)
    spdlog::info("deepest overlap of the run{}: {}", s.resumed ? " since its resume" : "",
                 describe_overlap(model, w.deepest_of_run));
  if (w.overlap_excursions > 0)
    spdlog::info("the deepest overlap lay beyond guards.max_overlap = {}% {} times, the longest for {} steps ({:.3g} "
                 "ms; {})",
                 100 * model.guards.max_overlap_fraction, w.overlap_excursions, w.longest_overlap_excursion,
                 1e3 * static_cast<double>(w.longest_overlap_excursion) * model.time_step,
                 std::isfinite(model.guards.overlap_hold)
                     ? fmt::format("the run stops beyond guards.overlap_hold = {:.3g} ms", 1e3 * model.guards.overlap_hold)
                     : std::string("reported, never stopped on: guards.overlap_hold = \"none\"; docs/GUARDS.md"));
  const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
  const nlohmann::json summary =
      summary_of(s, status, failure, wall, state.step - first_step, leaks, core_share.share());
  try {
    write_file_atomically((out / "summary.json").string(), [&](std::ostream& o) { o << summary.dump(2) << "\n"; });
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    if (code == kExitOk) code = kExitFailure;
  }
  if (code == kExitOk) {
    std::printf("%s: %llu steps of %zu particles in %.1f s (%.3g particle-steps/s), final kinetic energy %.4g J, "
                "%zu leaks\n",
                c.name.c_str(), static_cast<unsigned long long>(state.step), state.particles.size(), wall,
                summary["particle_steps_per_second"].get<double>(), kinetic_energy(state), leaks);
    std::printf("outputs in %s: summary.json, series.csv, %srun.log, fill.json, labels.bin, snapshots/, %scheckpoint.bin"
                "; the report: blendem report %s\n",
                s.out_dir.c_str(), analysis_every ? "mixing.csv, surface.csv, " : "",
                c.output.vtk ? "vtk/ + series.pvd, " : "", s.out_dir.c_str());
  }
  return code;
}

}  // namespace blendem
