#include "blendem/io/vtk_output.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "blendem/core/atomic_file.hpp"

namespace blendem {
namespace {

// One DataArray of the appended block: its XML line and its raw bytes.
struct Array {
  std::string name, type;
  int components = 1;
  std::vector<char> bytes;
};

template <class T>
Array make_array(const std::string& name, const std::string& type, int components, std::size_t count) {
  Array a{name, type, components, {}};
  a.bytes.resize(count * components * sizeof(T));
  return a;
}

template <class T>
T* data(Array& a) {
  return reinterpret_cast<T*>(a.bytes.data());
}

Array vec3_array(const std::string& name, const std::vector<Vec3>& v) {
  Array a = make_array<float>(name, "Float32", 3, v.size());
  float* out = data<float>(a);
  for (std::size_t i = 0; i < v.size(); ++i) {
    out[3 * i] = static_cast<float>(v[i].x);
    out[3 * i + 1] = static_cast<float>(v[i].y);
    out[3 * i + 2] = static_cast<float>(v[i].z);
  }
  return a;
}

// VTK's XML with every array in one raw appended block, each preceded by its
// length as UInt64: the fastest form to write and the one ParaView reads fastest.
void write_polydata(const std::string& path, std::size_t points, Array& coords, std::size_t cells,
                    const std::string& cell_kind, Array& connectivity, Array& offsets, std::vector<Array>& point_data) {
  std::ostringstream xml;
  std::uint64_t offset = 0;
  auto declare = [&](const Array& a) {
    xml << "<DataArray type=\"" << a.type << "\" Name=\"" << a.name << "\" NumberOfComponents=\"" << a.components
        << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
    offset += sizeof(std::uint64_t) + a.bytes.size();
  };
  xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n<PolyData>\n<Piece NumberOfPoints=\""
      << points << "\" NumberOfVerts=\"" << (cell_kind == "Verts" ? cells : 0) << "\" NumberOfLines=\"0\" "
      << "NumberOfStrips=\"0\" NumberOfPolys=\"" << (cell_kind == "Polys" ? cells : 0) << "\">\n";
  xml << "<PointData>\n";
  for (const Array& a : point_data) declare(a);
  xml << "</PointData>\n<Points>\n";
  declare(coords);
  xml << "</Points>\n<" << cell_kind << ">\n";
  declare(connectivity);
  declare(offsets);
  xml << "</" << cell_kind << ">\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  write_file_atomically(path, [&](std::ostream& out) {
    const std::string head = xml.str();
    out.write(head.data(), static_cast<std::streamsize>(head.size()));
    auto put = [&](const Array& a) {
      const std::uint64_t n = a.bytes.size();
      out.write(reinterpret_cast<const char*>(&n), sizeof n);
      out.write(a.bytes.data(), static_cast<std::streamsize>(n));
    };
    for (const Array& a : point_data) put(a);
    put(coords);
    put(connectivity);
    put(offsets);
    out << "\n</AppendedData>\n</VTKFile>\n";
  });
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace

void write_vtk_particles(const std::string& path, const ParticleStore& p, const BedLabels& labels) {
  const std::size_t n = p.size();
  std::vector<Array> point_data;
  Array id = make_array<std::uint32_t>("id", "UInt32", 1, n);
  std::memcpy(id.bytes.data(), p.id.data(), n * sizeof(std::uint32_t));
  point_data.push_back(std::move(id));
  static const char* kLabel[] = {"label_x", "label_y", "label_z"};
  for (int a = 0; a < 3; ++a) {
    Array l = make_array<std::uint8_t>(kLabel[a], "UInt8", 1, n);
    std::uint8_t* out = data<std::uint8_t>(l);
    for (std::size_t i = 0; i < n; ++i)
      out[i] = p.id[i] < labels.bits.size() ? static_cast<std::uint8_t>((labels.bits[p.id[i]] >> a) & 1) : 0;
    point_data.push_back(std::move(l));
  }
  point_data.push_back(vec3_array("velocity", p.velocity));
  point_data.push_back(vec3_array("angular_velocity", p.angular_velocity));
  Array radius = make_array<float>("radius", "Float32", 1, n);
  for (std::size_t i = 0; i < n; ++i) data<float>(radius)[i] = static_cast<float>(p.radius[i]);
  point_data.push_back(std::move(radius));
  // For colouring by size and by material in ParaView.
  Array diameter = make_array<float>("diameter", "Float32", 1, n);
  for (std::size_t i = 0; i < n; ++i) data<float>(diameter)[i] = static_cast<float>(2 * p.radius[i]);
  point_data.push_back(std::move(diameter));
  Array material = make_array<std::uint16_t>("material", "UInt16", 1, n);
  std::memcpy(material.bytes.data(), p.type.data(), n * sizeof(std::uint16_t));
  point_data.push_back(std::move(material));
  Array coords = vec3_array("Points", p.position);
  Array connectivity = make_array<std::int64_t>("connectivity", "Int64", 1, n);
  Array offsets = make_array<std::int64_t>("offsets", "Int64", 1, n);
  for (std::size_t i = 0; i < n; ++i) {
    data<std::int64_t>(connectivity)[i] = static_cast<std::int64_t>(i);
    data<std::int64_t>(offsets)[i] = static_cast<std::int64_t>(i + 1);
  }
  write_polydata(path, n, coords, n, "Verts", connectivity, offsets, point_data);
}

void write_vtk_body(const std::string& path, const TriangleMesh& mesh, const Body& body, double time) {
  const BodyPose pose = body_pose(body, time);
  std::vector<Vec3> world(mesh.vertices.size());
  for (std::size_t i = 0; i < world.size(); ++i)
    world[i] =
        body.motion.enabled ? pose.rotation * (mesh.vertices[i] - pose.axis_point) + pose.axis_point : mesh.vertices[i];
  Array coords = vec3_array("Points", world);
  const std::size_t f = mesh.faces.size();
  Array connectivity = make_array<std::int64_t>("connectivity", "Int64", 1, 3 * f);
  Array offsets = make_array<std::int64_t>("offsets", "Int64", 1, f);
  for (std::size_t k = 0; k < f; ++k) {
    for (int c = 0; c < 3; ++c) data<std::int64_t>(connectivity)[3 * k + c] = mesh.faces[k][c];
    data<std::int64_t>(offsets)[k] = static_cast<std::int64_t>(3 * (k + 1));
  }
  std::vector<Array> none;
  write_polydata(path, world.size(), coords, f, "Polys", connectivity, offsets, none);
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  write_file_atomically(path, [&](std::ostream& out) {
    out.precision(10);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
           "<Collection>\n";
    for (const PvdEntry& e : entries)
      out << "<DataSet timestep=\"" << e.time << "\" part=\"" << e.part << "\" name=\"" << xml_escape(e.name)
          << "\" file=\"" << xml_escape(e.file) << "\"/>\n";
    out << "</Collection>\n</VTKFile>\n";
  });
}

namespace {
std::string file_stem(const std::string& body_name) {
  std::string name = body_name;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '_';
  return name;
}
}  // namespace

std::vector<PvdEntry> vtk_entries_in(const std::string& dir, const Model& model, std::uint64_t last_step) {
  std::vector<PvdEntry> entries;
  if (!std::filesystem::is_directory(dir)) return entries;
  std::vector<std::uint64_t> steps;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    unsigned long long step = 0;
    char tail[8] = {};
    const std::string name = e.path().filename().string();
    if (std::sscanf(name.c_str(), "particles_%llu.%4s", &step, tail) == 2 && std::string(tail) == "vtp" &&
        step <= last_step)
      steps.push_back(step);
  }
  std::sort(steps.begin(), steps.end());
  for (std::uint64_t step : steps) {
    char digits[32];
    std::snprintf(digits, sizeof digits, "%09llu", static_cast<unsigned long long>(step));
    const double time = static_cast<double>(step) * model.time_step;
    entries.push_back({time, 0, std::string("particles_") + digits + ".vtp", "particles"});
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const std::string file = file_stem(model.bodies[b].name) + "_" + digits + ".vtp";
      if (std::filesystem::exists(std::filesystem::path(dir) / file))
        entries.push_back({time, static_cast<int>(b) + 1, file, model.bodies[b].name});
    }
  }
  return entries;
}

void write_vtk_snapshot(const std::string& dir, const Model& model, const std::vector<TriangleMesh>& body_meshes,
                        const State& state, const BedLabels& labels, std::vector<PvdEntry>& entries) {
  std::filesystem::create_directories(dir);
  char step[32];
  std::snprintf(step, sizeof step, "%09llu", static_cast<unsigned long long>(state.step));
  const std::string beads = std::string("particles_") + step + ".vtp";
  write_vtk_particles((std::filesystem::path(dir) / beads).string(), state.particles, labels);
  entries.push_back({state.time, 0, beads, "particles"});
  for (std::size_t b = 0; b < model.bodies.size() && b < body_meshes.size(); ++b) {
    if (body_meshes[b].faces.empty()) continue;
    const std::string file = file_stem(model.bodies[b].name) + "_" + step + ".vtp";
    write_vtk_body((std::filesystem::path(dir) / file).string(), body_meshes[b], model.bodies[b], state.time);
    entries.push_back({state.time, static_cast<int>(b) + 1, file, model.bodies[b].name});
  }
}

}  // namespace blendem
