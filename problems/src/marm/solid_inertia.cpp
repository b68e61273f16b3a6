#include "marmot/problems/marm/solid_inertia.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace marmot::marm {
namespace {

void requirePositive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(what) + " must be a positive finite number, got " + std::to_string(value));
}

}  // namespace

Vec3<double> solidCylinderInertia(double mass, double radius, double length) {
  requirePositive("cylinder mass", mass);
  requirePositive("cylinder radius", radius);
  requirePositive("cylinder length", length);
  const double perpendicular = mass * (3.0 * radius * radius + length * length) / 12.0;
  return {perpendicular, perpendicular, 0.5 * mass * radius * radius};
}

Vec3<double> solidBoxInertia(double mass, const Vec3<double>& size) {
  requirePositive("box mass", mass);
  for (int i = 0; i < 3; ++i) requirePositive("box edge", size[i]);
  const Vec3<double> s2 = size.cwiseProduct(size);
  return mass / 12.0 * Vec3<double>(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
}

Vec3<double> solidSphereInertia(double mass, double radius) {
  requirePositive("sphere mass", mass);
  requirePositive("sphere radius", radius);
  return Vec3<double>::Constant(0.4 * mass * radius * radius);
}

double hexagonSide(double across_flats) {
  requirePositive("hexagon across-flats width", across_flats);
  return across_flats / std::sqrt(3.0);
}

Vec3<double> hexagonalPrismInertia(double mass, double across_flats, double thickness) {
  requirePositive("prism mass", mass);
  requirePositive("prism thickness", thickness);
  const double a = hexagonSide(across_flats);
  const double in_plane = mass * (5.0 * a * a / 24.0 + thickness * thickness / 12.0);
  return {in_plane, in_plane, 5.0 * mass * a * a / 12.0};
}

void addPart(MassProperties& body, double mass, const Vec3<double>& com, const Mat3<double>& inertia_about_com) {
  requirePositive("part mass", mass);
  const auto shifted = [](double m, const Vec3<double>& d) -> Mat3<double> {
    return m * (d.squaredNorm() * Mat3<double>::Identity() - d * d.transpose());
  };
  const double total = body.mass + mass;
  const Vec3<double> new_com = (body.mass * body.com + mass * com) / total;
  body.inertia = body.inertia + shifted(body.mass, body.com - new_com) + inertia_about_com +
                 shifted(mass, com - new_com);
  body.mass = total;
  body.com = new_com;
}

}  // namespace marmot::marm
