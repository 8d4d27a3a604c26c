#include "blendem/report/gnuplot.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace blendem {
namespace {

std::string in_quotes(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

void run_gnuplot(const std::string& dir, const std::string& script) {
  const std::string command =
      "cd " + shell_quoted(dir) + " && gnuplot " + shell_quoted(script) + " 2>" + shell_quoted(script + ".log");
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      throw std::runtime_error("gnuplot not found: install gnuplot-nox (make deps does)");
    std::ifstream log(std::filesystem::path(dir) / (script + ".log"));
    std::string line, last;
    while (std::getline(log, line))
      if (!line.empty()) last = line;  // the error; warnings come before it
    throw std::runtime_error((std::filesystem::path(dir) / script).string() + ": gnuplot failed" +
                             (last.empty() ? std::string() : ": " + last));
  }
}

}  // namespace

void write_plot_data(const std::string& path, const std::vector<std::vector<double>>& columns,
                     const std::string& header) {
  std::ofstream out(path);
  out.precision(8);
  if (!header.empty()) out << "# " << header << "\n";
  const std::size_t n = columns.empty() ? 0 : columns.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double v = i < columns[c].size() ? columns[c][i] : std::nan("");
      out << (c ? " " : "");
      if (std::isnan(v))
        out << "NaN";
      else
        out << v;
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error(path + ": cannot write");
}

void render_script(const std::string& dir, const std::string& name, const std::string& body, int width, int height) {
  std::ostringstream s;
  s << "set encoding utf8\n";
  s << "do for [kind in \"png svg\"] {\n";
  s << "  if (kind eq \"png\") { set terminal pngcairo size " << width << "," << height
    << " enhanced font \"sans,10\" } else { set terminal svg size " << width << "," << height
    << " enhanced font \"sans,10\" background rgb \"white\" }\n";
  s << "  set output " << in_quotes(name) << ".\".\".kind\n";
  s << body;
  s << "\n  unset multiplot\n  set output\n}\n";
  const std::string script = name + ".gp";
  {
    std::ofstream out(std::filesystem::path(dir) / script);
    out << s.str();
    if (!out) throw std::runtime_error((std::filesystem::path(dir) / script).string() + ": cannot write");
  }
  run_gnuplot(dir, script);
}

void render_figure(const std::string& dir, const Figure& f) {
  std::ostringstream s;
  s << "  set datafile missing NaN\n  set grid\n  set key top left\n";
  if (f.panels.size() > 1) {
    const std::size_t cols = f.columns > 0 ? static_cast<std::size_t>(f.columns) : f.panels.size();
    s << "  set multiplot layout " << (f.panels.size() + cols - 1) / cols << "," << cols << "\n";
  }
  for (const PlotPanel& p : f.panels) {
    s << "  reset\n  set datafile missing NaN\n  set grid\n  set key top left\n";
    // noenhanced: case names hold underscores, which would become subscripts.
    s << "  set title " << in_quotes(p.title) << " noenhanced\n  set xlabel " << in_quotes(p.xlabel) << "\n  set ylabel "
      << in_quotes(p.ylabel) << "\n";
    s << (p.log_x ? "  set logscale x\n" : "  unset logscale x\n");
    if (!p.extra.empty()) s << "  " << p.extra << "\n";
    s << "  plot ";
    for (std::size_t k = 0; k < p.lines.size(); ++k) {
      const PlotLine& l = p.lines[k];
      s << (k ? ", \\\n       " : "") << in_quotes(l.data) << " using " << l.using_ << " with " << l.style
        << " lw 2 title " << in_quotes(l.title) << " noenhanced";
    }
    if (p.lines.empty()) s << "NaN notitle";
    s << "\n";
  }
  render_script(dir, f.name, s.str(), f.width, f.height);
}

}  // namespace blendem
