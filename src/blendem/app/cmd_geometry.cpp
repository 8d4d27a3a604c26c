// `blendem geometry ribbon-mixer` and `blendem sdf`: the walls by hand.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "blendem/app/commands.hpp"
#include "blendem/geometry/ribbon_mixer.hpp"
#include "blendem/geometry/sdf_bake.hpp"
#include "blendem/geometry/stl_reader.hpp"
#include "blendem/geometry/stl_writer.hpp"
#include "blendem/core/atomic_file.hpp"
#include "blendem/core/input_error.hpp"
#include "blendem/io/sdf_file.hpp"
#include "blendem/render/mesh_drawing.hpp"
#include "blendem/walls/sdf_defaults.hpp"

namespace fs = std::filesystem;

namespace blendem {
namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "blendem: error: %s\n", message.c_str());
  return kExitBadInput;
}

double quantity_of(const std::string& option, const std::string& text, Dimension wanted) {
  std::string error;
  const auto q = parse_quantity(text, error);
  if (!q) throw InputError(option + ": " + error);
  if (!dimension_accepts(wanted, q->dimension))
    throw InputError(option + ": expected a " + to_string(wanted) + ", got \"" + text + "\"");
  if (!(q->value_si > 0)) throw InputError(option + ": must be positive");
  return q->value_si;
}

}  // namespace

int ribbon_mixer_command(const RibbonMixerOptions& options) {
  RibbonMixerSpec spec;
  RibbonMixer mixer;
  try {
    for (const std::string& s : options.settings) {
      const auto eq = s.find('=');
      if (eq == std::string::npos) throw std::invalid_argument("--set " + s + ": expected key=value");
      set_ribbon_mixer_parameter(spec, s.substr(0, eq), s.substr(eq + 1));
    }
    mixer = build_ribbon_mixer(spec);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  const fs::path out(options.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return fail(options.out_dir + ": cannot create the folder: " + ec.message());
  for (const char* name : {"casing.stl", "blade.stl", "mixer.png", "mixer.json"})
    if (fs::exists(out / name) && !options.force)
      return fail((out / name).string() + " exists; pass --force to replace it");
  try {
    write_stl_binary((out / "casing.stl").string(), mixer.casing, 1000);
    write_stl_binary((out / "blade.stl").string(), mixer.blade, 1000);
    nlohmann::json j = {{"stl_unit", "mm"},
                        {"casing", spec.box_casing ? "box" : "trough"},
                        {"shaft_axis_point_m", {mixer.axis_point.x, mixer.axis_point.y, mixer.axis_point.z}},
                        {"shaft_axis", {0, 0, 1}},
                        {"casing_volume_m3", mixer.casing_volume},
                        {"blade_volume_m3", mixer.blade.volume()},
                        {"casing_triangles", mixer.casing.faces.size()},
                        {"blade_triangles", mixer.blade.faces.size()}};
    for (const MixerParameter& p : ribbon_mixer_parameters()) j["parameters_si"][p.key] = spec.*p.value;
    write_file_atomically((out / "mixer.json").string(), [&](std::ostream& o) { o << j.dump(2) << "\n"; });
    const double casing_rgb[3] = {0.35, 0.35, 0.4}, blade_rgb[3] = {0.85, 0.55, 0.2};
    std::vector<DrawnMesh> meshes = {{&mixer.casing, {casing_rgb[0], casing_rgb[1], casing_rgb[2]}, true},
                                     {&mixer.blade, {blade_rgb[0], blade_rgb[1], blade_rgb[2]}, false}};
    char caption[200];
    std::snprintf(caption, sizeof caption,
                  "ribbon mixer: casing %.0f x %.0f x %.0f mm (%s), ribbons %.0f / %.0f mm, pitch %.0f mm",
                  spec.casing_width * 1e3, spec.casing_height * 1e3, spec.casing_length * 1e3,
                  spec.box_casing ? "box" : "U-trough", spec.outer_ribbon_diameter * 1e3,
                  spec.inner_ribbon_diameter * 1e3, spec.pitch * 1e3);
    draw_meshes_png((out / "mixer.png").string(), meshes,
                    {{ViewAxis::front, "front: along the shaft (x right, y up)"},
                     {ViewAxis::top, "top: from above (x right, z down the page)"}},
                    caption);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitFailure;
  }
  std::printf("ribbon mixer written to %s: casing.stl (%zu triangles, %.4g L), blade.stl (%zu triangles, %.4g cm³), "
              "mixer.png, mixer.json; STL unit mm\n",
              options.out_dir.c_str(), mixer.casing.faces.size(), mixer.casing_volume * 1e3, mixer.blade.faces.size(),
              mixer.blade.volume() * 1e6);
  return kExitOk;
}

int sdf_command(const SdfOptions& options) {
  TriangleMesh mesh;
  SdfBakeSettings settings;
  try {
    std::string error;
    const auto unit = parse_quantity("1 " + options.unit, error);
    if (!unit || unit->dimension != dim::length) throw InputError("--unit: not a length unit: \"" + options.unit + "\"");
    mesh = load_wall_mesh(options.mesh_file, unit->value_si, options.unit);
    const double radius = quantity_of("--radius", options.radius, dim::length);
    settings.spacing = options.spacing.empty() ? default_sdf_spacing(radius)
                                               : quantity_of("--spacing", options.spacing, dim::length);
    settings.band = options.band.empty() ? radius + 2 * settings.spacing
                                         : quantity_of("--band", options.band, dim::length);
    if (options.side != "outside" && options.side != "inside")
      throw InputError("--side: must be \"outside\" (particles outside the mesh) or \"inside\"");
    settings.free_side = options.side == "inside" ? FreeSide::inside : FreeSide::outside;
    if (fs::exists(options.out_file) && !options.force)
      throw InputError(options.out_file + " exists; pass --force to replace it");
  } catch (const InputError& e) {
    return fail(e.what());
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    if (fs::path(options.out_file).extension() == ".vdb") {
      export_vdb(mesh, settings, options.out_file);
    } else {
      const SdfGrid grid = bake_sdf(mesh, settings);
      write_sdf(options.out_file, grid, sdf_key(mesh, settings));
      std::printf("%zu bricks of %d³ cells stored of %lld, %.1f MB\n", grid.stored_bricks(), kBrickCells,
                  static_cast<long long>(grid.brick_index.size()), grid.bytes() / 1e6);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("baked %s (%zu triangles) at spacing %.4g mm, band %.4g mm, particles %s it, into %s in %.2f s\n",
                options.mesh_file.c_str(), mesh.faces.size(), settings.spacing * 1e3, settings.band * 1e3,
                options.side.c_str(), options.out_file.c_str(), s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "blendem: error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace blendem
