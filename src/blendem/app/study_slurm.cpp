#include "blendem/app/study_slurm.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "blendem/app/commands.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/core/user_text.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace blendem {
namespace {

struct CommandResult {
  bool started = false;  // false: the program could not be run at all (not on PATH)
  int code = -1;
  std::string out, err;
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs argv[0] (found on PATH) with its output in two scratch files of
// `scratch`, and waits for it.
CommandResult run_command(const std::vector<std::string>& argv, const fs::path& scratch) {
  CommandResult r;
  const fs::path out = scratch / ".command.out", err = scratch / ".command.err";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> copy = argv;
  std::vector<char*> args;
  for (std::string& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return r;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.started = true;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_all(out);
  r.err = read_all(err);
  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(err, ec);
  return r;
}

std::string first_line(const std::string& text) {
  const std::size_t start = text.find_first_not_of(" \n\t");
  if (start == std::string::npos) return "(no message)";
  return shortened(text.substr(start, text.find('\n', start) - start));
}

// One line for a Slurm command that failed: which, and what it said.
std::string failure(const std::string& command, const CommandResult& r) {
  if (!r.started)
    return "cannot run " + command + ": not found on PATH (is Slurm's client installed here? Debian: slurm-client)";
  return command + " failed (exit " + std::to_string(r.code) + "): " + first_line(r.err.empty() ? r.out : r.err);
}

// A word for /bin/sh: in single quotes, each quote closed and escaped.
std::string sh_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Slurm's D-HH:MM:SS, whole seconds rounded up.
std::string slurm_time(double seconds) {
  const long long s = static_cast<long long>(std::ceil(seconds));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%lld-%02lld:%02lld:%02lld", s / 86400, s / 3600 % 24, s / 60 % 60, s % 60);
  return buf;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("blendem") : p.string();
}

fs::path jobs_file(const fs::path& out) { return out / "slurm" / "jobs.json"; }

nlohmann::json read_jobs(const fs::path& out) {
  std::ifstream in(jobs_file(out));
  if (!in) return nlohmann::json::object();
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  // Only what we write is kept: job ids as strings (a hand-edited entry of
  // another type is dropped, not trusted).
  nlohmann::json clean = nlohmann::json::object();
  clean["cases"] = nlohmann::json::object();
  if (!j.is_object()) return clean;
  if (j.contains("cases") && j["cases"].is_object())
    for (const auto& [name, id] : j["cases"].items())
      if (id.is_string()) clean["cases"][name] = id;
  if (j.contains("report") && j["report"].is_string()) clean["report"] = j["report"];
  return clean;
}

void write_jobs(const fs::path& out, const nlohmann::json& j) {
  write_file_atomically(jobs_file(out).string(), [&](std::ostream& o) { o << j.dump(2) << "\n"; });
}

// The Slurm state of each recorded job that squeue still lists (PENDING,
// RUNNING, ...); a finished job is no longer listed. Empty `error`: asked.
std::map<std::string, std::string> queue_states(const std::vector<std::string>& ids, const fs::path& scratch,
                                                std::string& error) {
  std::map<std::string, std::string> states;
  if (ids.empty()) return states;
  std::string list;
  for (const std::string& id : ids) list += (list.empty() ? "" : ",") + id;
  const CommandResult r = run_command({"squeue", "--noheader", "--format=%i %T", "--jobs=" + list}, scratch);
  // squeue exits 1 with "Invalid job id specified" when none of them is known any more.
  if (!r.started || (r.code != 0 && r.err.find("Invalid job id") == std::string::npos)) {
    error = failure("squeue", r);
    return states;
  }
  std::istringstream lines(r.out);
  std::string id, state;
  while (lines >> id >> state) states[id] = state;
  return states;
}

bool waiting_or_running(const std::string& state) {
  return state == "PENDING" || state == "RUNNING" || state == "CONFIGURING" || state == "COMPLETING" ||
         state == "SUSPENDED" || state == "REQUEUED" || state == "RESIZING";
}

std::string case_script(const StudyPlan& plan, const StudyJob& job, int threads, const fs::path& log) {
  std::ostringstream s;
  s << "#!/bin/sh\n";
  s << "#SBATCH --job-name=" << plan.name << "." << job.name << "\n";
  const int ranks = plan.slurm.ranks;
  // Ranks may spread over nodes; one process stays on one.
  if (ranks == 1) s << "#SBATCH --nodes=1\n";
  s << "#SBATCH --ntasks=" << ranks << "\n#SBATCH --cpus-per-task=" << threads << "\n";
  if (plan.slurm.time_limit > 0) s << "#SBATCH --time=" << slurm_time(plan.slurm.time_limit) << "\n";
  // SIGTERM two minutes before the limit (Slurm's own at the limit comes with
  // only KillWait to spare): the run checkpoints and exits 3.
  if (plan.slurm.time_limit >= 300) s << "#SBATCH --signal=B:TERM@120\n";
  if (!plan.slurm.partition.empty()) s << "#SBATCH --partition=" << plan.slurm.partition << "\n";
  s << "#SBATCH --output=" << log.string() << "\n#SBATCH --open-mode=append\n";
  // A requeued job would start the case afresh: a resubmission resumes it instead.
  s << "#SBATCH --no-requeue\n";
  s << "# Written by `blendem study --scheduler slurm`; submit the study again to resume a stopped case.\n";
  // Across ranks, Open MPI's mpirun starts them in the job's allocation and
  // passes the job's SIGTERM on to them (rank 0 checkpoints), but by default
  // a second later, and kills them a second after that: too soon for the
  // checkpoint of a large case. Given 50 s for each wait, the whole stays
  // within the two minutes that --signal leaves before the limit.
  s << "exec "
    << (ranks > 1 ? "mpirun --mca odls_base_sigkill_timeout 50 -np " + std::to_string(ranks) + " " : std::string())
    << sh_word(self_exe()) << " run ";
  // Absolute paths: a job may start in another folder than the submission's.
  const std::string dir = fs::absolute(job.out).string();
  if (job.action == StudyJob::Action::resume)
    s << "--resume " << sh_word(dir);
  else
    s << sh_word(fs::absolute(job.case_file).string()) << " --out " << sh_word(dir) << " --force";
  s << " --threads " << threads << " --quiet\n";
  return s.str();
}

std::vector<std::string> sbatch_command(const StudyPlan& plan, const fs::path& script) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), plan.slurm.sbatch_options.begin(), plan.slurm.sbatch_options.end());
  argv.push_back(script.string());
  return argv;
}

// sbatch --parsable prints "id" or "id;cluster".
std::string job_id_of(const std::string& out) {
  std::string id = out.substr(0, out.find_first_of(";\n"));
  return id.find_first_not_of("0123456789") == std::string::npos && !id.empty() ? id : "";
}

std::string folder_state(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  nlohmann::json j = in ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json();
  const std::string status = j.is_object() ? j.value("status", "") : "";
  const bool checkpoint = fs::exists(dir / "checkpoint.bin");
  if (status == "finished") return "finished";
  if (!status.empty() && status != "interrupted")
    return status + (checkpoint ? " (a checkpoint is kept)" : "");
  if (checkpoint) return "stopped, with a checkpoint: submitting the study again resumes it";
  if (fs::exists(dir / "run.log")) return "started, no checkpoint yet";
  return "not started";
}

}  // namespace

int submit_study_to_slurm(const StudyPlan& plan, const std::string& study_file, const fs::path& out,
                          const std::vector<StudyJob>& jobs, int threads) {
  const fs::path dir = out / "slurm";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "blendem: error: %s: cannot create the folder: %s\n", dir.c_str(), ec.message().c_str());
    return kExitFailure;
  }
  nlohmann::json record = read_jobs(out);
  if (!record.contains("cases") || !record["cases"].is_object()) record["cases"] = nlohmann::json::object();
  std::vector<std::string> known;
  for (const auto& [name, id] : record["cases"].items())
    if (id.is_string()) known.push_back(id.get<std::string>());
  const std::string report_job = record.value("report", "");
  if (!report_job.empty()) known.push_back(report_job);
  std::string error;
  const std::map<std::string, std::string> states = queue_states(known, dir, error);
  if (!error.empty()) {
    std::fprintf(stderr, "blendem: error: %s\n", error.c_str());
    return kExitBadInput;
  }
  std::vector<std::string> after;  // the report job waits for these
  int submitted = 0;
  for (const StudyJob& job : jobs) {
    if (job.action == StudyJob::Action::skip) continue;
    const std::string previous = record["cases"].value(job.name, "");
    if (auto it = states.find(previous); !previous.empty() && it != states.end() && waiting_or_running(it->second)) {
      std::printf("  %-40s already %s as job %s\n", job.name.c_str(), it->second == "PENDING" ? "queued" : "running",
                  previous.c_str());
      after.push_back(previous);
      continue;
    }
    const fs::path script = dir / (job.name + ".sh");
    const fs::path log = fs::absolute(out / "logs" / (job.name + ".log"));
    try {
      write_file_atomically(script.string(), [&](std::ostream& o) { o << case_script(plan, job, threads, log); });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "blendem: error: %s\n", e.what());
      return kExitFailure;
    }
    const CommandResult r = run_command(sbatch_command(plan, script), dir);
    const std::string id = r.code == 0 ? job_id_of(r.out) : "";
    if (id.empty()) {
      std::fprintf(stderr, "blendem: error: %s%s\n",
                   failure("sbatch", r.code == 0 ? CommandResult{true, 1, r.out, "printed no job id: " + r.out} : r).c_str(),
                   submitted ? "; the cases submitted before it stay queued (OUT/slurm/jobs.json)" : "");
      return kExitBadInput;
    }
    record["cases"][job.name] = id;
    write_jobs(out, record);  // after each, so that a failure later loses none
    after.push_back(id);
    ++submitted;
    std::printf("  %-40s submitted as job %s (%s)\n", job.name.c_str(), id.c_str(),
                job.action == StudyJob::Action::resume ? "resumes its checkpoint" : "new");
  }
  if (after.empty()) {
    std::printf("nothing to submit: every case has finished; the reports: blendem study %s --report\n",
                study_file.c_str());
    return kExitOk;
  }
  if (submitted == 0) {
    if (auto it = states.find(report_job); !report_job.empty() && it != states.end() && waiting_or_running(it->second)) {
      std::printf("nothing new to submit; the reports follow as job %s\n", report_job.c_str());
      return kExitOk;
    }
  }
  // The reports, once every case's job has ended (however it ended).
  const fs::path report_script = dir / "report.sh";
  std::string dependency = "--dependency=afterany";
  for (const std::string& id : after) dependency += ":" + id;
  std::ostringstream s;
  s << "#!/bin/sh\n#SBATCH --job-name=" << plan.name << ".report\n#SBATCH --nodes=1\n#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n";
  if (!plan.slurm.partition.empty()) s << "#SBATCH --partition=" << plan.slurm.partition << "\n";
  s << "#SBATCH --output=" << fs::absolute(out / "logs" / "report.log").string() << "\n#SBATCH --open-mode=append\n";
  s << "exec " << sh_word(self_exe()) << " study " << sh_word(fs::absolute(study_file).string()) << " --out "
    << sh_word(fs::absolute(out).string()) << " --report\n";
  try {
    write_file_atomically(report_script.string(), [&](std::ostream& o) { o << s.str(); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitFailure;
  }
  std::vector<std::string> argv = sbatch_command(plan, report_script);
  argv.insert(argv.begin() + 2, dependency);
  const CommandResult r = run_command(argv, dir);
  const std::string id = r.code == 0 ? job_id_of(r.out) : "";
  if (id.empty()) {
    std::fprintf(stderr, "blendem: error: %s; the cases' jobs stay queued (the reports: blendem study %s --report)\n",
                 failure("sbatch", r).c_str(), study_file.c_str());
    return kExitBadInput;
  }
  record["report"] = id;
  write_jobs(out, record);
  std::printf("%d cases submitted; the reports follow as job %s; each case's state: blendem study %s --status\n",
              submitted, id.c_str(), study_file.c_str());
  return kExitOk;
}

int print_study_status(const std::string& study_name, const fs::path& out, const std::vector<StudyJob>& jobs) {
  const nlohmann::json record = read_jobs(out);
  std::map<std::string, std::string> states;
  if (record.contains("cases") && record["cases"].is_object()) {
    std::vector<std::string> ids;
    for (const auto& [name, id] : record["cases"].items())
      if (id.is_string()) ids.push_back(id.get<std::string>());
    std::string error;
    std::error_code ec;
    fs::create_directories(out / "slurm", ec);
    states = queue_states(ids, out / "slurm", error);
    if (!error.empty()) {
      std::fprintf(stderr, "blendem: error: %s\n", error.c_str());
      return kExitBadInput;
    }
  }
  std::printf("study %s (%s): %zu cases\n", study_name.c_str(), out.c_str(), jobs.size());
  int finished = 0;
  for (const StudyJob& job : jobs) {
    std::string state = folder_state(job.out);
    finished += state == "finished";
    const std::string id = record.contains("cases") ? record["cases"].value(job.name, "") : "";
    if (auto it = states.find(id); !id.empty() && it != states.end() && waiting_or_running(it->second))
      state = (it->second == "PENDING" ? "queued as job " : "running as job ") + id +
              (state == "not started" ? "" : "; its folder: " + state);
    std::printf("  %-40s %s\n", job.name.c_str(), state.c_str());
  }
  std::printf("%d of %zu finished\n", finished, jobs.size());
  return kExitOk;
}

}  // namespace blendem
