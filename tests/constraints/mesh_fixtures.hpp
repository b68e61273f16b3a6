#pragma once
// Mesh files written by the tests themselves (binary and ASCII STL, OBJ, COLLADA) into a temporary
// directory, and a small arm whose collision geometry is given per link (primitives or meshes).
// Dimensions are dyadic (0.375, 0.0625, ...): a mesh stores float coordinates, exact for those.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "marmot/dynamics/spatial.hpp"

namespace marmot::constraints::test {

/// A triangle mesh: vertices and index triples (counter-clockwise from outside where it matters).
struct TriangleMesh {
  std::vector<Vec3<double>> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// A box of full sides `size` centred on `centre`: 8 vertices, 12 triangles.
inline TriangleMesh boxMesh(const Vec3<double>& size, const Vec3<double>& centre = Vec3<double>::Zero()) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(centre + 0.5 * Vec3<double>((i & 1) ? size.x() : -size.x(), (i & 2) ? size.y() : -size.y(),
                                                     (i & 4) ? size.z() : -size.z()));
  // Faces -z, +z, -y, +y, -x, +x as quads (a, b, c, d) counter-clockwise from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

/// A cylinder (axis z, centred) tessellated with `sides` rim vertices per cap, on the circle, the
/// first at the angle 2 pi phase / sides.
inline TriangleMesh cylinderMesh(double radius, double length, int sides, double phase = 0.0) {
  TriangleMesh m;
  for (int cap = 0; cap < 2; ++cap)
    for (int i = 0; i < sides; ++i) {
      const double a = 2 * M_PI * (i + phase) / sides;
      m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), (cap ? 0.5 : -0.5) * length);
    }
  m.vertices.emplace_back(0, 0, -0.5 * length);
  m.vertices.emplace_back(0, 0, 0.5 * length);
  const int bottom = 2 * sides, top = 2 * sides + 1;
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    m.triangles.push_back({i, j, sides + j});
    m.triangles.push_back({i, sides + j, sides + i});
    m.triangles.push_back({bottom, j, i});
    m.triangles.push_back({top, sides + i, sides + j});
  }
  return m;
}

/// A flat square in z = 0 (no volume).
inline TriangleMesh planarMesh() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {0.25, 0, 0}, {0.25, 0.25, 0}, {0, 0.25, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

inline std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", x);  // enough for a float
  return buffer;
}

inline void writeBinaryStl(const std::filesystem::path& path, const TriangleMesh& m) {
  std::string bytes(80, ' ');
  auto put = [&](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const std::uint32_t count = static_cast<std::uint32_t>(m.triangles.size());
  put(&count, 4);
  for (const auto& t : m.triangles) {
    const float normal[3] = {0, 0, 0};
    put(normal, sizeof normal);
    for (int i : t) {
      const float v[3] = {float(m.vertices[i].x()), float(m.vertices[i].y()), float(m.vertices[i].z())};
      put(v, sizeof v);
    }
    const std::uint16_t attributes = 0;
    put(&attributes, 2);
  }
  writeText(path, bytes);
}

inline void writeAsciiStl(const std::filesystem::path& path, const TriangleMesh& m) {
  std::string s = "solid mesh\n";
  for (const auto& t : m.triangles) {
    s += "facet normal 0 0 0\n outer loop\n";
    for (int i : t)
      s += "  vertex " + number(m.vertices[i].x()) + " " + number(m.vertices[i].y()) + " " + number(m.vertices[i].z()) + "\n";
    s += " endloop\nendfacet\n";
  }
  writeText(path, s + "endsolid mesh\n");
}

inline void writeObj(const std::filesystem::path& path, const TriangleMesh& m) {
  std::string s = "# written by the marmot tests\n";
  for (const Vec3<double>& v : m.vertices) s += "v " + number(v.x()) + " " + number(v.y()) + " " + number(v.z()) + "\n";
  for (const auto& t : m.triangles)
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  writeText(path, s);
}

/// COLLADA 1.4.1 with the given <unit meter> and up axis; coordinates are in that unit.
inline void writeDae(const std::filesystem::path& path, const TriangleMesh& m, double meter, const std::string& up_axis) {
  std::string positions, indices;
  for (const Vec3<double>& v : m.vertices) positions += number(v.x()) + " " + number(v.y()) + " " + number(v.z()) + " ";
  for (const auto& t : m.triangles) indices += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  const std::string n = std::to_string(m.vertices.size());
  writeText(path, R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="unit" meter=")" + number(meter) + R"("/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="mesh" name="mesh"><mesh>
      <source id="mesh-positions">
        <float_array id="mesh-positions-array" count=")" + std::to_string(3 * m.vertices.size()) + R"(">)" + positions + R"(</float_array>
        <technique_common><accessor source="#mesh-positions-array" count=")" + n + R"(" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="mesh-vertices"><input semantic="POSITION" source="#mesh-positions"/></vertices>
      <triangles count=")" + std::to_string(m.triangles.size()) + R"("><input semantic="VERTEX" source="#mesh-vertices" offset="0"/>
        <p>)" + indices + R"(</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene"><node id="part" name="part"><instance_geometry url="#mesh"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)");
}

/// A fresh directory under the system's temporary directory, removed with everything in it.
class TempDirectory {
 public:
  TempDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "marmot-mesh-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// The inner XML of each <collision> of the test arm: "<origin .../><geometry>...</geometry>".
struct ArmGeometry {
  std::string base, column, link2, link3, tool;
};

inline std::string primitive(const std::string& geometry, const std::string& xyz = "0 0 0") {
  return "<origin xyz=\"" + xyz + "\"/><geometry>" + geometry + "</geometry>";
}
inline std::string mesh(const std::string& filename, const std::string& xyz = "0 0 0", const std::string& scale = "") {
  return "<origin xyz=\"" + xyz + "\"/><geometry><mesh filename=\"" + filename + "\"" +
         (scale.empty() ? "" : " scale=\"" + scale + "\"") + "/></geometry>";
}

/// A three-joint arm (the layout of collision_arm.urdf with dyadic sizes): base box 0.375 x 0.375
/// x 0.1875 about the origin; a column (cylinder r 0.05, z in [0.1, 0.8]) turning about z; link2
/// (box 0.375 x 0.0625 x 0.0625 on x in [0, 0.375]) pitching at z = 0.6; link3 (box 0.25 x 0.0625
/// x 0.0625 on x in [0, 0.25]) pitching at x = 0.4 along link2, with a tool sphere (r 0.04) fixed
/// at 0.35 along it.
inline ArmGeometry primitiveArm() {
  return {primitive("<box size=\"0.375 0.375 0.1875\"/>"), primitive("<cylinder radius=\"0.05\" length=\"0.7\"/>", "0 0 0.35"),
          primitive("<box size=\"0.375 0.0625 0.0625\"/>", "0.1875 0 0"),
          primitive("<box size=\"0.25 0.0625 0.0625\"/>", "0.125 0 0"), primitive("<sphere radius=\"0.04\"/>")};
}

inline std::string armUrdf(const ArmGeometry& g) {
  auto link = [](const std::string& name, const std::string& inertial, const std::string& collision) {
    return "<link name=\"" + name + "\"><inertial>" + inertial +
           "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision>" +
           collision + "</collision></link>\n";
  };
  auto joint = [](const std::string& name, const std::string& parent, const std::string& child, const std::string& xyz,
                  const std::string& axis) {
    return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
           "\"/><origin xyz=\"" + xyz + "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-3.14\" upper=\"3.14\" effort=\"10\" velocity=\"2\"/></joint>\n";
  };
  return "<?xml version=\"1.0\"?>\n<robot name=\"mesh_arm\">\n" +
         link("base_link", "<mass value=\"2\"/>", g.base) + joint("joint1", "base_link", "link1", "0 0 0.1", "0 0 1") +
         link("link1", "<origin xyz=\"0 0 0.35\"/><mass value=\"1\"/>", g.column) +
         joint("joint2", "link1", "link2", "0 0 0.5", "0 1 0") +
         link("link2", "<origin xyz=\"0.2 0 0\"/><mass value=\"0.5\"/>", g.link2) +
         joint("joint3", "link2", "link3", "0.4 0 0", "0 1 0") +
         link("link3", "<origin xyz=\"0.2 0 0\"/><mass value=\"0.3\"/>", g.link3) +
         "<joint name=\"tool_joint\" type=\"fixed\"><parent link=\"link3\"/><child link=\"tool\"/>"
         "<origin xyz=\"0.35 0 0\"/></joint>\n" +
         link("tool", "<mass value=\"0.1\"/>", g.tool) + "</robot>\n";
}

/// Writes the arm's three boxes as meshes in format `ext` (binary STL for "stl"): the base centred,
/// link2 in its link frame (x in [0, 0.375], origin 0: the hull is off its frame's origin), link3
/// centred and placed by its <origin>. Absolute filenames.
inline ArmGeometry boxMeshArm(const TempDirectory& dir, const std::string& ext) {
  auto write = [&](const std::string& name, const TriangleMesh& m) {
    const std::string path = dir / (name + "." + ext);
    if (ext == "stl") writeBinaryStl(path, m);
    if (ext == "ascii.stl") writeAsciiStl(path, m);
    if (ext == "obj") writeObj(path, m);
    return path;
  };
  ArmGeometry g = primitiveArm();
  g.base = mesh(write("base", boxMesh({0.375, 0.375, 0.1875})));
  g.link2 = mesh(write("link2", boxMesh({0.375, 0.0625, 0.0625}, {0.1875, 0, 0})));
  g.link3 = mesh(write("link3", boxMesh({0.25, 0.0625, 0.0625})), "0.125 0 0");
  return g;
}

}  // namespace marmot::constraints::test
