#include "marmot/dynamics/detail/checks.hpp"

#include <sstream>

#include "marmot/dynamics/detail/aba.hxx"

namespace marmot::detail {

void throwSizeError(const char* algorithm, const char* argument, long got, long expected, const char* what) {
  std::ostringstream os;
  os << algorithm << ": " << argument << " has size " << got << ", expected " << expected << " (" << what
     << ")";
  throw std::invalid_argument(os.str());
}

void throwNonFinite(const char* algorithm, const char* argument, long index, const std::string& coordinate) {
  std::ostringstream os;
  os << algorithm << ": " << argument << "[" << index << "]";
  if (!coordinate.empty()) os << " (" << coordinate << ")";
  os << " is not finite";
  throw std::invalid_argument(os.str());
}

void throwZeroQuaternion(const char* algorithm, const Joint& joint) {
  throw std::invalid_argument(std::string(algorithm) + ": the quaternion of free-flyer joint '" + joint.name +
                              "' in q has zero norm");
}

void throwDataMismatch(const char* algorithm, const Model& m, long njoints, long nframes, long nv) {
  std::ostringstream os;
  os << algorithm << ": Data was built for another model (it has " << njoints << " joints, " << nframes << " frames, nv "
     << nv << "; model '" << m.name << "' has " << m.njoints() << ", " << m.nframes() << ", " << m.nv << ")";
  throw std::invalid_argument(os.str());
}

void throwBadFrame(const char* algorithm, long frame, long nframes) {
  std::ostringstream os;
  os << algorithm << ": frame index " << frame << " is out of range (model has " << nframes << " frames)";
  throw std::out_of_range(os.str());
}

void throwSingularArticulatedInertia(const Model& model, JointIndex joint, double value) {
  std::ostringstream os;
  os << "aba: the mass matrix of model '" << model.name << "' is singular: joint '" << model.joints[joint].name
     << "' moves a subtree whose articulated inertia is " << value
     << " (a massless leaf link?); forward dynamics is undefined";
  throw std::domain_error(os.str());
}

}  // namespace marmot::detail
