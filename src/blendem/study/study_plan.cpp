#include "blendem/study/study_plan.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

#include "blendem/core/input_error.hpp"
#include "blendem/core/user_text.hpp"
#include "blendem/io/case_table.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts(1);
  for (char c : key) {
    if (c == '.')
      parts.emplace_back();
    else
      parts.back() += c;
  }
  return parts;
}

std::string value_text(const toml::node& v) {
  std::ostringstream out;
  if (auto s = v.as_string())
    out << s->get();
  else if (auto i = v.as_integer())
    out << i->get();
  else if (auto f = v.as_floating_point())
    out << f->get();
  else if (auto b = v.as_boolean())
    out << (b->get() ? "true" : "false");
  else
    out << "value";
  std::string text;
  for (char c : out.str())
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') text += c;
  return text;
}

// Makes every relative file path of the case (a [[body]]'s mesh, fill.bed)
// absolute, so that the written case runs from any folder.
void absolute_paths(toml::table& t, const fs::path& base_dir) {
  auto make_absolute = [&](toml::value<std::string>* path) {
    if (path && fs::path(path->get()).is_relative()) *path = (base_dir / path->get()).lexically_normal().string();
  };
  if (toml::table* fill = t["fill"].as_table()) make_absolute((*fill)["bed"].as_string());
  toml::array* bodies = t["body"].as_array();
  if (!bodies) return;
  for (toml::node& b : *bodies)
    if (toml::table* body = b.as_table()) make_absolute((*body)["mesh"].as_string());
}

template <class Add>
void expand_matrix(const toml::table& matrix, const toml::table& base_table, const fs::path& base,
                   const std::string& base_name, const std::string& file, CaseTable& root, Add& add) {
  std::vector<std::pair<std::string, const toml::array*>> axes;
  for (const auto& [key, node] : matrix) {
    const toml::array* values = node.as_array();
    const std::string k(key.str());
    if (!values || values->empty())
      root.fail("matrix." + k, "must be a non-empty array of values (quote a dotted key: \"mixer.speed\" = [...])");
    for (const std::string& part : split_key(k))
      if (part.empty()) root.fail("matrix." + k, "is not a dotted case key like \"mixer.speed\"");
    axes.push_back({k, values});
  }
  std::vector<std::size_t> index(axes.size(), 0);
  for (bool done = false; !done;) {
    toml::table t = base_table;
    std::string suffix;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const std::vector<std::string> parts = split_key(axes[a].first);
      toml::table* at = &t;
      for (std::size_t p = 0; p + 1 < parts.size(); ++p) {
        toml::node* next = at->get(parts[p]);
        if (!next) next = &at->insert_or_assign(parts[p], toml::table{}).first->second;
        if (!next->is_table())
          root.fail("matrix." + axes[a].first, "'" + parts[p] + "' is not a table in the base case");
        at = next->as_table();
      }
      const toml::node& value = *axes[a].second->get(index[a]);
      at->insert_or_assign(parts.back(), value);
      suffix += "_" + parts.back() + value_text(value);
    }
    t.insert_or_assign("name", base_name + suffix);
    absolute_paths(t, base.parent_path());
    std::ostringstream text;
    text << "# Written by blendem study from " << base.string() << " and " << file << "\n" << t << "\n";
    const std::string name = base_name + suffix;
    add({name, "", text.str()}, "matrix");
    // The next combination (the last key fastest).
    done = true;
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++index[a] < axes[a].second->size()) {
        done = false;
        break;
      }
      index[a] = 0;
    }
  }
}

}  // namespace

StudyPlan read_study(const std::string& file) {
  const toml::table root_table = parse_case_file(file);
  CaseTable root(root_table, "", file);
  StudyPlan plan;
  plan.file = file;
  plan.name = root.text("name", fs::path(file).stem().string());
  if (const std::string problem = run_name_problem(plan.name); !problem.empty())
    root.fail(root.has("name") ? "name" : "",
              (root.has("name") ? "" : "the study's name, from the file's name, ") + problem +
                  (root.has("name") ? "" : "; give name = \"...\""));
  plan.parallel = static_cast<int>(root.integer("parallel", 1, 1, 256));
  plan.threads = static_cast<int>(root.integer("threads", 1, 1, 4096));
  const fs::path dir = fs::absolute(fs::path(file)).parent_path();
  std::set<std::string> names;
  auto add = [&](StudyCase c, const std::string& key) {
    if (!names.insert(c.name).second) root.fail(key, "two cases are named " + in_quotes(c.name) + "; names must be unique");
    plan.cases.push_back(std::move(c));
  };

  // Explicit case files.
  if (root.has("cases")) {
    root.accept("cases");
    const toml::array* list = root_table["cases"].as_array();
    if (!list || list->empty()) root.fail("cases", "must be a non-empty array of case files");
    for (const toml::node& n : *list) {
      const auto* s = n.as_string();
      if (!s) root.fail("cases", "every entry must be a case file name (a string)");
      const fs::path path = (dir / s->get()).lexically_normal();
      if (!fs::exists(path)) root.fail("cases", path.string() + ": no such case file");
      const toml::table t = parse_case_file(path.string());
      const std::string name = t["name"].value_or(path.stem().string());
      add({name, path.string(), ""}, "cases");
    }
  }

  // A matrix over a base case.
  const bool has_matrix = root.has("matrix");
  if (root.has("base") != has_matrix) root.fail(has_matrix ? "matrix" : "base", "give both base and [matrix]");
  if (has_matrix) {
    root.accept("matrix");
    const fs::path base = (dir / root.text("base", "")).lexically_normal();
    if (!fs::exists(base)) root.fail("base", base.string() + ": no such case file");
    const toml::table base_table = parse_case_file(base.string());
    std::vector<const toml::table*> blocks;
    if (const toml::array* list = root_table["matrix"].as_array()) {
      for (const toml::node& n : *list)
        if (const toml::table* b = n.as_table())
          blocks.push_back(b);
        else
          root.fail("matrix", "must be a table, or an array of tables ([[matrix]])");
    } else if (const toml::table* b = root_table["matrix"].as_table()) {
      blocks.push_back(b);
    }
    if (blocks.empty()) root.fail("matrix", "must be a table of key = [values]");
    // Counted before any is built: a matrix of a few long arrays multiplies
    // out to more cases than anyone could run.
    std::size_t count = plan.cases.size();
    for (const toml::table* matrix : blocks) {
      std::size_t combinations = 1;
      for (const auto& [key, node] : *matrix) {
        const toml::array* values = node.as_array();
        const std::size_t n = values ? values->size() : 1;
        combinations = n > 0 && combinations > kMaxStudyCases / n ? kMaxStudyCases + 1 : combinations * n;
      }
      count = std::min(count + combinations, kMaxStudyCases + 1);
    }
    if (count > kMaxStudyCases)
      root.fail("matrix", "expands to more than " + std::to_string(kMaxStudyCases) +
                              " cases; a study has at most that many (split it into several studies)");
    const std::string base_name = base_table["name"].value_or(base.stem().string());
    for (const toml::table* matrix : blocks) {
      if (matrix->empty()) root.fail("matrix", "must be a table of key = [values]");
      expand_matrix(*matrix, base_table, base, base_name, file, root, add);
    }
  }
  if (plan.cases.empty()) root.fail("", "the study has no cases: give cases = [...] or base and [matrix]");
  if (auto slurm = root.subtable("slurm")) {
    if (auto limit = slurm->optional_quantity("time_limit", dim::time, positive())) plan.slurm.time_limit = *limit;
    plan.slurm.partition = slurm->text("partition", "");
    plan.slurm.ranks = slurm->integer("ranks", 1, 1, 1 << 20);
#ifndef BLENDEM_WITH_MPI
    if (plan.slurm.ranks != 1)
      slurm->fail("ranks", "this blendem was built without MPI, each case one process: give ranks = 1, or install "
                           "libopenmpi-dev and build again");
#endif
    if (slurm->has("sbatch_options")) {
      slurm->accept("sbatch_options");
      const toml::array* list = root_table["slurm"]["sbatch_options"].as_array();
      if (!list) slurm->fail("sbatch_options", "must be an array of sbatch options (strings)");
      for (const toml::node& n : *list) {
        const auto* o = n.as_string();
        if (!o || o->get().empty() || o->get()[0] != '-')
          slurm->fail("sbatch_options", "every entry must be an sbatch option, as \"--account=proj\"");
        plan.slurm.sbatch_options.push_back(o->get());
      }
    }
    slurm->finish();
  }
  root.text("description", "");
  root.finish();
  return plan;
}

}  // namespace blendem
