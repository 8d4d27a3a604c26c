// `blendem study STUDY.toml`: runs a study's cases K at a time as child
// processes (`blendem run`), skips the finished ones and resumes the stopped
// ones, then writes each case's report and the cross-case report.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "blendem/app/commands.hpp"
#include "blendem/app/folder_lock.hpp"
#include "blendem/app/signals.hpp"
#include "blendem/app/study_slurm.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/case_file.hpp"
#include "blendem/report/run_report.hpp"
#include "blendem/report/study_report.hpp"
#include "blendem/study/study_plan.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string run_status(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() ? j.value("status", "") : "";
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("blendem") : p.string();
}

enum class Action { skip, resume, fresh };

struct Job {
  StudyCase c;
  fs::path out;
  Action action = Action::fresh;
  std::string status = "not run";
  std::chrono::steady_clock::time_point started;
};

pid_t launch(const std::string& exe, const Job& job, int threads, const fs::path& log) {
  std::vector<std::string> args = {exe, "run"};
  if (job.action == Action::resume) {
    args.insert(args.end(), {"--resume", job.out.string()});
  } else {
    args.insert(args.end(), {job.c.file, "--out", job.out.string(), "--force"});
  }
  args.insert(args.end(), {"--threads", std::to_string(threads), "--quiet"});
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // The child: its output into the case's log, then blendem run.
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
  }
  // A group of its own: Ctrl-C reaches the study alone, which forwards one
  // SIGTERM to every running case (each checkpoints and exits with 3).
  setpgid(0, 0);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(exe.c_str(), argv.data());
  std::fprintf(stderr, "blendem study: cannot start %s\n", exe.c_str());
  _exit(127);
}

}  // namespace

int study_command(const StudyOptions& options) {
  StudyPlan plan;
  fs::path out;
  try {
    plan = read_study(options.study_file);
    out = options.out_dir.empty() ? fs::path("out") / plan.name : fs::path(options.out_dir);
    // The matrix cases' files live in the study folder.
    for (StudyCase& c : plan.cases)
      if (c.file.empty()) c.file = (fs::absolute(out / "cases") / (c.name + ".toml")).string();
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }
  // Every case is checked before any runs: a typo in the matrix fails now, not
  // an hour into the study.
  for (const StudyCase& c : plan.cases) {
    try {
      CaseLoadOptions check;
      check.bake = false;
      if (c.text.empty())
        load_case(c.file, check);
      else
        load_case_text(c.text, c.file, check);
    } catch (const InputError& e) {
      std::fprintf(stderr, "blendem: error: study %s, case %s: %s\n", options.study_file.c_str(), c.name.c_str(),
                   e.what());
      return kExitBadInput;
    }
  }
  const bool slurm = options.scheduler == "slurm";
  const int parallel = options.parallel > 0 ? options.parallel : plan.parallel;
  const int threads = options.threads > 0 ? options.threads : plan.threads;
  try {
    // A Slurm job's threads are the cores of a node it is given, not of this one.
    if (!slurm)
      check_thread_count(threads, options.threads > 0 ? "--threads " + std::to_string(threads)
                                                    : options.study_file + ": threads = " + std::to_string(threads));
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }
  if (options.status) {
    std::vector<StudyJob> list;
    for (const StudyCase& c : plan.cases) list.push_back({c.name, c.file, out / c.name});
    return print_study_status(plan.name, out, list);
  }
  // One study at a time in a folder (each case's run locks its own folder
  // too); a held folder is refused before anything is written into it.
  std::error_code ec;
  try {
    // --report writes only the reports, each file atomically: it runs beside
    // a submission or a study that holds the folder (Slurm's report job).
    if (fs::is_directory(out, ec) && !options.report) lock_folder_if_locked(out.string());
    fs::create_directories(out / "cases", ec);
    fs::create_directories(out / "logs", ec);
    if (ec) throw InputError(out.string() + ": cannot create the study folder: " + ec.message());
    if (!options.report) lock_folder(out.string());
  } catch (const InputError& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitBadInput;
  }

  std::vector<Job> jobs;
  const std::size_t matrix_cases = std::count_if(plan.cases.begin(), plan.cases.end(),
                                                 [](const StudyCase& c) { return !c.text.empty(); });
  std::size_t written = 0;
  for (const StudyCase& c : plan.cases) {
    // Many case files take a while to compare and write: say how far it got.
    if (!c.text.empty() && matrix_cases >= 100 && ++written % (matrix_cases / 10) == 0) {
      std::printf("writing the study's case files: %zu of %zu\n", written, matrix_cases);
      std::fflush(stdout);
    }
    Job j;
    j.c = c;
    j.out = out / c.name;
    if (!c.text.empty() && read_text(c.file) != c.text) {
      try {
        write_file_atomically(c.file, [&](std::ostream& o) { o << c.text; });
      } catch (const std::exception& e) {
        std::fprintf(stderr, "blendem: error: %s\n", e.what());
        return kExitFailure;
      }
    }
    const bool same_case = fs::exists(j.out / "case.toml") && read_text(j.out / "case.toml") == read_text(c.file);
    const std::string status = run_status(j.out);
    if (same_case && status == "finished")
      j.action = Action::skip, j.status = "finished";
    else if (same_case && fs::exists(j.out / "checkpoint.bin") && status != "stopped by a runtime guard")
      j.action = Action::resume;
    jobs.push_back(std::move(j));
  }
  std::size_t to_run = 0;
  for (const Job& j : jobs) to_run += j.action != Action::skip;
  if (slurm)
    std::printf("study %s: %zu cases (%zu finished already), as Slurm jobs of %d threads each; output in %s\n",
                plan.name.c_str(), jobs.size(), jobs.size() - to_run, threads, out.c_str());
  else
    std::printf("study %s: %zu cases (%zu finished already), %d at a time with %d threads each; output in %s\n",
                plan.name.c_str(), jobs.size(), jobs.size() - to_run, parallel, threads, out.c_str());
  // Cases at once times threads each beyond the cores: every run waits on the
  // others' threads at each phase of its step (a 2-thread run that took 35 s
  // alone took 307 s beside another on a 2-core machine).
  const long at_once = static_cast<long>(std::min<std::size_t>(static_cast<std::size_t>(parallel), to_run));
  const long cores = usable_cores();
  if (!slurm && !options.report && cores > 0 && at_once * threads > cores)
    std::fprintf(stderr,
                 "blendem: warning: %ld cases at once with %d threads each on %ld cores: each will run slower than "
                 "alone; keep parallel × threads within the cores\n",
                 at_once, threads, cores);
  for (const Job& j : jobs)
    std::printf("  %-40s %s\n", j.c.name.c_str(),
                j.action == Action::skip     ? "finished (skipped)"
                : j.action == Action::resume ? "resume"
                                             : "run");
  if (options.dry_run) return kExitOk;
  std::fflush(stdout);
  if (slurm && !options.report) {
    std::vector<StudyJob> list;
    for (const Job& j : jobs)
      list.push_back({j.c.name, j.c.file, j.out,
                      j.action == Action::skip     ? StudyJob::Action::skip
                      : j.action == Action::resume ? StudyJob::Action::resume
                                                   : StudyJob::Action::fresh});
    return submit_study_to_slurm(plan, options.study_file, out, list, threads);
  }
  if (options.report)  // nothing runs: the reports of what has finished
    for (Job& j : jobs) {
      const std::string status = run_status(j.out);
      j.status = status.empty() ? "not run" : status;
      if (j.action != Action::skip) j.action = Action::skip;
    }

  install_stop_handlers();
  const std::string exe = self_exe();
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  bool stopping = false;
  while (true) {
    while (!stopping && static_cast<int>(running.size()) < parallel && next < jobs.size()) {
      Job& j = jobs[next++];
      if (j.action == Action::skip) continue;
      j.started = std::chrono::steady_clock::now();
      const pid_t pid = launch(exe, j, threads, out / "logs" / (j.c.name + ".log"));
      if (pid < 0) {
        j.status = "failed";
        std::fprintf(stderr, "blendem study: cannot start case %s\n", j.c.name.c_str());
        continue;
      }
      running[pid] = &j - jobs.data();
      std::printf("[%s] started (%s)\n", j.c.name.c_str(), j.action == Action::resume ? "resumed" : "new");
      std::fflush(stdout);
    }
    if (running.empty()) break;
    if (stop_requested() && !stopping) {
      stopping = true;
      std::printf("stopping: asking %zu running cases to checkpoint\n", running.size());
      for (const auto& [pid, k] : running) kill(pid, SIGTERM);
    }
    int wstatus = 0;
    const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    Job& j = jobs[it->second];
    running.erase(it);
    const int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    j.status = code == kExitOk ? "finished" : code == kExitInterrupted ? "interrupted" : "failed";
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - j.started).count();
    ++done;
    std::printf("[%s] %s after %.0f s (exit %d)%s\n", j.c.name.c_str(), j.status.c_str(), wall, code,
                j.status == "failed" ? ("; see " + (out / "logs" / (j.c.name + ".log")).string()).c_str() : "");
    std::fflush(stdout);
  }

  // Reports: each finished case, then the study.
  std::vector<StudyRun> runs;
  int failed = 0, interrupted = 0;
  for (Job& j : jobs) {
    if (j.status == "finished") {
      try {
        const fs::path html = j.out / "report.html";
        if (!fs::exists(html) || fs::last_write_time(html) < fs::last_write_time(j.out / "summary.json")) {
          RunReportOptions r;
          write_run_report(read_run(j.out.string()), r);
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "blendem study: report of %s: %s\n", j.c.name.c_str(), e.what());
        j.status = "failed";
      }
    }
    failed += j.status == "failed";
    interrupted += j.status == "interrupted" || j.status == "not run";
    runs.push_back({j.c.name, j.out.string(), j.status});
  }
  try {
    const std::string html = write_study_report(plan.name, out.string(), runs);
    std::printf("study report: %s\n", html.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blendem: error: study report: %s\n", e.what());
    return kExitFailure;
  }
  if (options.report) {
    if (interrupted + failed > 0)
      std::printf("%d of %zu cases not finished (their state: blendem study %s --status)\n", interrupted + failed,
                  jobs.size(), options.study_file.c_str());
    return kExitOk;
  }
  if (stopping || interrupted) {
    std::printf("%d cases not finished; continue with the same command: blendem study %s%s%s\n", interrupted,
                options.study_file.c_str(), options.out_dir.empty() ? "" : " --out ", options.out_dir.c_str());
    return kExitInterrupted;
  }
  return failed ? kExitFailure : kExitOk;
}

}  // namespace blendem
