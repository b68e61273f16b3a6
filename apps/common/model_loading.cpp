#include "common/model_loading.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

#include "common/one_line.hpp"
#include "common/usage_error.hpp"
#include "marmot/dynamics/urdf.hpp"

namespace marmot::cli {

void addModelSourceOptions(CLI::App& command, ModelSource& source) {
  command.add_option("urdf", source.urdf_path, "Robot description (URDF file)")
      ->required()
      ->check(CLI::ExistingFile);
  command.add_flag("--floating-base", source.floating_base,
                   "Put a free-flyer joint 'root_joint' between the world and the root link "
                   "(q gains x,y,z,qx,qy,qz,qw; v gains 6 velocities, linear then angular, in the base frame)");
  command.add_flag("--strict", source.strict,
                   "Treat URDF warnings (massless moving links, inertias breaking the triangle inequality) as errors");
}

Model loadModel(const ModelSource& source) {
  UrdfOptions options;
  options.floating_base = source.floating_base;
  options.strict = source.strict;
  options.on_warning = printWarning;
  return buildModelFromUrdfFile(source.urdf_path, options);
}

void checkQuaternions(const Model& model, VecX<double>& q, const std::string& option) {
  for (const Joint& j : model.joints) {
    if (j.type != JointType::FreeFlyer) continue;
    auto quat = q.segment<4>(j.idx_q + 3);
    const double norm = quat.norm();
    if (std::abs(norm - 1.0) > 1e-6) {
      std::ostringstream os;
      os.precision(17);
      os << option << ": the quaternion of joint '" << j.name << "' (" << model.q_names[j.idx_q + 3] << ".."
         << model.q_names[j.idx_q + 6] << ", x,y,z,w order) has norm " << norm << ", expected 1";
      throw UsageError(os.str());
    }
    quat /= norm;
  }
}

void printWarning(const std::string& text) { std::cerr << "marmot: warning: " << oneLine(text) << "\n"; }

}  // namespace marmot::cli
