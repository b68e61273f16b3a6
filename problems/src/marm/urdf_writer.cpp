#include "urdf_writer.hpp"

#include <charconv>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace marmot::marm::detail {

Solid Solid::cylinder(int axis, double radius, double length, const Vec3<double>& center) {
  Solid s;
  s.shape = Shape::Cylinder;
  s.axis = axis;
  s.radius = radius;
  s.length = length;
  s.center = center;
  return s;
}

Solid Solid::box(const Vec3<double>& size, const Vec3<double>& center) {
  Solid s;
  s.shape = Shape::Box;
  s.size = size;
  s.center = center;
  return s;
}

Solid Solid::sphere(double radius, const Vec3<double>& center) {
  Solid s;
  s.shape = Shape::Sphere;
  s.radius = radius;
  s.center = center;
  return s;
}

double Solid::volume() const {
  switch (shape) {
    case Shape::Cylinder: return std::numbers::pi * radius * radius * length;
    case Shape::Box: return size.prod();
    case Shape::Sphere: return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  }
  return 0.0;
}

Mat3<double> Solid::inertia(double mass) const {
  switch (shape) {
    case Shape::Cylinder: {
      const Vec3<double> along_z = solidCylinderInertia(mass, radius, length);
      Vec3<double> moments = Vec3<double>::Constant(along_z.x());
      moments[axis] = along_z.z();
      return moments.asDiagonal();
    }
    case Shape::Box: return solidBoxInertia(mass, size).asDiagonal();
    case Shape::Sphere: return solidSphereInertia(mass, radius).asDiagonal();
  }
  return Mat3<double>::Zero();
}

MassProperties LinkSpec::massProperties() const {
  if (mass_properties) return *mass_properties;
  if (solids.empty()) throw std::logic_error("link " + name + " has neither solids nor mass properties");
  double volume = 0.0;
  for (const Solid& s : solids) volume += s.volume();
  MassProperties body;
  for (const Solid& s : solids) {
    const double m = mass * s.volume() / volume;
    addPart(body, m, s.center, s.inertia(m));
  }
  body.mass = mass;  // the exact value, not the sum of the shares
  return body;
}

std::string formatNumber(double x) {
  if (x == 0.0) return "0";  // also turns -0 into 0
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, x);
  if (error != std::errc()) throw std::runtime_error("cannot format a number for the URDF");
  return std::string(buffer, end);
}

namespace {

std::string triple(const Vec3<double>& v) {
  return formatNumber(v.x()) + " " + formatNumber(v.y()) + " " + formatNumber(v.z());
}

/// The origin of a URDF cylinder (along its z) laid along link axis `axis`.
Vec3<double> cylinderRpy(int axis) {
  if (axis == 0) return {0.0, std::numbers::pi / 2, 0.0};   // Ry(pi/2): z -> x
  if (axis == 1) return {-std::numbers::pi / 2, 0.0, 0.0};  // Rx(-pi/2): z -> y
  return Vec3<double>::Zero();
}

void writeGeometry(std::ostringstream& out, const Solid& s) {
  switch (s.shape) {
    case Solid::Shape::Cylinder:
      out << "<cylinder radius=\"" << formatNumber(s.radius) << "\" length=\"" << formatNumber(s.length) << "\"/>";
      break;
    case Solid::Shape::Box: out << "<box size=\"" << triple(s.size) << "\"/>"; break;
    case Solid::Shape::Sphere: out << "<sphere radius=\"" << formatNumber(s.radius) << "\"/>"; break;
  }
}

void writeLink(std::ostringstream& out, const LinkSpec& link) {
  const MassProperties mp = link.massProperties();
  const Mat3<double>& I = mp.inertia;
  out << "  <link name=\"" << link.name << "\">\n"
      << "    <inertial>\n"
      << "      <origin xyz=\"" << triple(mp.com) << "\" rpy=\"0 0 0\"/>\n"
      << "      <mass value=\"" << formatNumber(mp.mass) << "\"/>\n"
      << "      <inertia ixx=\"" << formatNumber(I(0, 0)) << "\" ixy=\"" << formatNumber(I(0, 1)) << "\" ixz=\""
      << formatNumber(I(0, 2)) << "\" iyy=\"" << formatNumber(I(1, 1)) << "\" iyz=\"" << formatNumber(I(1, 2))
      << "\" izz=\"" << formatNumber(I(2, 2)) << "\"/>\n"
      << "    </inertial>\n";
  for (const char* element : {"visual", "collision"}) {
    for (const Solid& s : link.solids) {
      const Vec3<double> rpy = s.shape == Solid::Shape::Cylinder ? cylinderRpy(s.axis) : Vec3<double>::Zero();
      out << "    <" << element << ">\n"
          << "      <origin xyz=\"" << triple(s.center) << "\" rpy=\"" << triple(rpy) << "\"/>\n"
          << "      <geometry>";
      writeGeometry(out, s);
      out << "</geometry>\n";
      if (std::string(element) == "visual") out << "      <material name=\"" << link.material << "\"/>\n";
      out << "    </" << element << ">\n";
    }
  }
  out << "  </link>\n";
}

void writeJoint(std::ostringstream& out, const JointSpec& joint) {
  out << "  <joint name=\"" << joint.name << "\" type=\"" << joint.type << "\">\n"
      << "    <parent link=\"" << joint.parent << "\"/>\n"
      << "    <child link=\"" << joint.child << "\"/>\n"
      << "    <origin xyz=\"" << triple(joint.xyz) << "\" rpy=\"" << triple(joint.rpy) << "\"/>\n";
  if (joint.type != "fixed") {
    out << "    <axis xyz=\"" << triple(joint.axis) << "\"/>\n"
        << "    <limit lower=\"" << formatNumber(joint.lower) << "\" upper=\"" << formatNumber(joint.upper)
        << "\" effort=\"" << formatNumber(joint.effort) << "\" velocity=\"" << formatNumber(joint.velocity) << "\"/>\n";
  }
  out << "  </joint>\n";
}

}  // namespace

std::string writeUrdf(const std::string& robot_name, const std::vector<LinkSpec>& links,
                      const std::vector<JointSpec>& joints) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- Generated by marmot (problems/marm); docs/marm-model.md describes the model. -->\n"
      << "<robot name=\"" << robot_name << "\">\n"
      << "  <material name=\"marm_grey\"><color rgba=\"0.6 0.6 0.62 1\"/></material>\n"
      << "  <material name=\"marm_dark\"><color rgba=\"0.2 0.2 0.22 1\"/></material>\n"
      << "  <material name=\"marm_sirom\"><color rgba=\"0.8 0.55 0.1 1\"/></material>\n"
      << "  <material name=\"marm_tile\"><color rgba=\"0.3 0.45 0.7 1\"/></material>\n";
  for (const LinkSpec& link : links) writeLink(out, link);
  for (const JointSpec& joint : joints) writeJoint(out, joint);
  out << "</robot>\n";
  return out.str();
}

}  // namespace marmot::marm::detail
