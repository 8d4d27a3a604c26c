// `blendem report DIR`: one run's figures and its self-contained HTML page.
#include <cstdio>

#include "blendem/app/commands.hpp"
#include "blendem/report/run_report.hpp"

namespace blendem {

// Failures (an unreadable run folder: InputError, exit 2; a failed write or
// gnuplot: exit 1) reach main's catch, which prints them as one line.
int report_command(const ReportOptions& options) {
  const RunData run = read_run(options.run_dir);
  RunReportOptions r;
  r.html_file = options.html_file;
  r.pictures = options.pictures;
  r.picture_times = options.picture_times;
  const std::string html = write_run_report(run, r);
  std::printf("report: %s\n", html.c_str());
  return kExitOk;
}

}  // namespace blendem
