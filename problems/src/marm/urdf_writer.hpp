#pragma once
// A small URDF writer for models made of primitive solids: each link lists its solids (the same
// shapes become its <visual> and <collision>), and its <inertial> is the uniform-density composite
// of those solids unless the link gives its own mass properties.
#include <optional>
#include <string>
#include <vector>

#include "marmot/dynamics/spatial.hpp"
#include "marmot/problems/marm/solid_inertia.hpp"

namespace marmot::marm::detail {

struct Solid {
  enum class Shape { Cylinder, Box, Sphere };
  Shape shape = Shape::Cylinder;
  Vec3<double> center = Vec3<double>::Zero();  ///< in the link frame
  int axis = 2;                                ///< cylinder axis: 0 = x, 1 = y, 2 = z of the link frame
  double radius = 0.0, length = 0.0;           ///< cylinder, sphere (radius)
  Vec3<double> size = Vec3<double>::Zero();    ///< box edges

  static Solid cylinder(int axis, double radius, double length, const Vec3<double>& center);
  static Solid box(const Vec3<double>& size, const Vec3<double>& center);
  static Solid sphere(double radius, const Vec3<double>& center);
  double volume() const;
  /// Inertia about the solid's centre, link axes, for a given mass.
  Mat3<double> inertia(double mass) const;
};

struct LinkSpec {
  std::string name;
  double mass = 0.0;            ///< shared among the solids by volume
  std::vector<Solid> solids;    ///< visual and collision geometry
  std::string material = "marm_grey";
  std::optional<MassProperties> mass_properties;  ///< overrides the composite (e.g. the tile)
  MassProperties massProperties() const;
};

struct JointSpec {
  std::string name;
  std::string type = "revolute";  ///< or "fixed"
  std::string parent, child;
  Vec3<double> xyz = Vec3<double>::Zero(), rpy = Vec3<double>::Zero();
  Vec3<double> axis = Vec3<double>::UnitZ();
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0;
};

/// Shortest round-trip text of a double ("0.1", "-2.3", "1e-09").
std::string formatNumber(double x);

/// The whole URDF: materials, links, joints, in the order given.
std::string writeUrdf(const std::string& robot_name, const std::vector<LinkSpec>& links,
                      const std::vector<JointSpec>& joints);

}  // namespace marmot::marm::detail
