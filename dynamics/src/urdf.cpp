// URDF -> Model. urdfdom parses; this file walks the link tree depth-first from the root, merges
// fixed joints into their parent bodies, and checks the inertial data it is given.

#include "marmot/dynamics/urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

namespace marmot {
namespace {

SE3<double> toSE3(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  const Eigen::Quaterniond quat(r.w, r.x, r.y, r.z);
  return SE3<double>(quat.normalized().toRotationMatrix(),
                     Vec3<double>(pose.position.x, pose.position.y, pose.position.z));
}

/// Collects what urdfdom reports through console_bridge while one parse runs.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    std::ostringstream& to = level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR ? errors_ : warnings_;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) to << (to.tellp() > 0 ? "; " : "") << text;
  }
  std::string errors() const { return errors_.str(); }
  std::string warnings() const { return warnings_.str(); }

 private:
  std::ostringstream errors_, warnings_;
};

/// urdfdom's messages of one parse: its errors, and its warnings.
struct ParseMessages {
  std::string errors, warnings;
};

urdf::ModelInterfaceSharedPtr parseWithMessages(const std::string& xml, ParseMessages& messages) {
  // console_bridge keeps one process-wide handler: serialise parses that swap it.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    messages.errors = e.what();
    return nullptr;
  }
  console_bridge::restorePreviousOutputHandler();
  messages.errors = handler.errors();
  messages.warnings = handler.warnings();
  return model;
}

class TreeBuilder {
 public:
  TreeBuilder(const UrdfOptions& options, std::string source) : options_(options), source_(std::move(source)) {}

  Model build(const urdf::ModelInterface& urdf, const std::string& parser_warnings) {
    if (!parser_warnings.empty()) warn("urdfdom: " + parser_warnings);
    model_.name = urdf.getName();
    Joint universe;
    universe.name = "universe";
    model_.addJoint(universe, Inertia<double>::Zero());
    addFrame(Frame{"universe", FrameType::Joint, 0, SE3<double>::Identity()});

    const urdf::LinkConstSharedPtr root = urdf.getRoot();
    if (!root) fail("has no root link");
    JointIndex carrier = 0;
    if (options_.floating_base) {
      Joint ff;
      ff.name = "root_joint";
      ff.type = JointType::FreeFlyer;
      ff.parent = 0;
      ff.bounded = false;
      carrier = model_.addJoint(ff, linkInertia(*root));
      addFrame(Frame{ff.name, FrameType::Joint, carrier, SE3<double>::Identity()});
    }
    addFrame(Frame{root->name, FrameType::Body, carrier, SE3<double>::Identity()});
    body_links_.assign(model_.njoints(), {});
    body_links_[carrier].push_back(root->name);
    walk(*root, carrier, SE3<double>::Identity());
    // Kept in Joint::damping/friction, but RNEA, ABA and CRBA are those of rigid bodies: say so, a
    // simulator that applies them (MuJoCo) differs by the damping torque.
    if (!dissipative_.empty())
      warn("joint(s) " + dissipative_ +
           " declare <dynamics> damping or friction, which the rigid-body algorithms leave out");
    model_.finalize();
    reportMasslessBodies();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw UrdfError("URDF " + source_ + ": " + what);
  }

  /// Refuses a second frame of the same name with the URDF's words: joints and links share the
  /// model's one frame namespace (URDF keeps them apart), and a link reached twice is a loop that
  /// urdfdom let through. (Model would say "duplicate frame name" without the file.)
  void refuseTakenName(const std::string& name, bool body) const {
    for (std::size_t i = 0; i < model_.frames.size(); ++i) {
      const Frame& f = model_.frames[i];
      if (f.name != name) continue;
      const bool other_body = f.type == FrameType::Body;
      const std::string what = std::string(body ? "link" : "joint") + " '" + name + "'";
      if (i == 0) fail(what + " has the name of marmot's world frame");
      if (options_.floating_base && i == 1) fail(what + " has the name of marmot's floating-base joint");
      if (body && other_body) fail(what + " is reached twice from the root (a kinematic loop?)");
      fail(what + " has the name of a " + (other_body ? "link" : "joint") +
           ": marmot names frames by link and joint names, which must differ");
    }
  }

  void addFrame(const Frame& frame) {
    refuseTakenName(frame.name, frame.type == FrameType::Body);
    model_.addFrame(frame);
  }

  void warn(const std::string& what) {
    const std::string text = "URDF " + source_ + ": " + what;
    if (options_.strict) throw UrdfError(text + " (strict mode)");
    model_.warnings.push_back(text);
    if (options_.on_warning)
      options_.on_warning(text);
    else
      std::cerr << "marmot warning: " << text << "\n";
  }

  /// The link's inertia in the link frame, after checking it.
  Inertia<double> linkInertia(const urdf::Link& link) {
    if (!link.inertial) return Inertia<double>::Zero();
    const urdf::Inertial& in = *link.inertial;
    const std::string who = "link '" + link.name + "'";
    if (!std::isfinite(in.mass)) fail(who + " has a non-finite mass");
    if (in.mass < 0.0) fail(who + " has negative mass " + std::to_string(in.mass));
    Mat3<double> I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) fail(who + " has a non-finite inertia");
    const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(I);
    const Vec3<double> e = eig.eigenvalues();  // ascending
    const double scale = std::max(1e-12, e.cwiseAbs().maxCoeff());
    if (e[0] < -1e-9 * scale) {
      std::ostringstream os;
      os << who << " has an inertia that is not positive semi-definite (principal moments " << e.transpose()
         << ")";
      fail(os.str());
    }
    if (e[0] + e[1] < e[2] * (1.0 - 1e-9)) {
      std::ostringstream os;
      os << who << " has an inertia that breaks the triangle inequality (principal moments " << e.transpose()
         << ": " << e[0] << " + " << e[1] << " < " << e[2] << ")";
      warn(os.str());
    }
    const SE3<double> frame = toSE3(in.origin);  // linkMinertial
    return Inertia<double>(in.mass, frame.p, frame.R * I * frame.R.transpose());
  }

  /// Adds the subtree below `link`, whose frame is jointMlink = `placement` on joint `carrier`.
  void walk(const urdf::Link& link, JointIndex carrier, const SE3<double>& placement) {
    for (const urdf::JointSharedPtr& uj : link.child_joints) {
      const urdf::LinkConstSharedPtr child = [&] {
        for (const urdf::LinkSharedPtr& c : link.child_links)
          if (c->name == uj->child_link_name) return urdf::LinkConstSharedPtr(c);
        return urdf::LinkConstSharedPtr();
      }();
      if (!child) fail("joint '" + uj->name + "' has no child link '" + uj->child_link_name + "'");
      const SE3<double> origin = placement * toSE3(uj->parent_to_joint_origin_transform);
      const Inertia<double> inertia = linkInertia(*child);

      if (uj->type == urdf::Joint::FIXED) {
        model_.bodies[carrier] = model_.bodies[carrier] + inertia.transformedBy(origin);
        addFrame(Frame{uj->name, FrameType::FixedJoint, carrier, origin});
        addFrame(Frame{child->name, FrameType::Body, carrier, origin});
        body_links_[carrier].push_back(child->name);
        walk(*child, carrier, origin);
        continue;
      }

      Joint j;
      j.name = uj->name;
      j.parent = carrier;
      j.placement = origin;
      switch (uj->type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          j.type = JointType::Revolute;
          break;
        case urdf::Joint::PRISMATIC:
          j.type = JointType::Prismatic;
          break;
        case urdf::Joint::FLOATING:
          j.type = JointType::FreeFlyer;
          j.bounded = false;
          break;
        default:
          fail("joint '" + uj->name + "' has a type marmot does not support (planar or unknown)");
      }
      if (j.type != JointType::FreeFlyer) {
        const Vec3<double> axis(uj->axis.x, uj->axis.y, uj->axis.z);
        if (!axis.allFinite() || axis.norm() < 1e-12) fail("joint '" + uj->name + "' has a zero or invalid axis");
        j.axis = axis.normalized();
        j.bounded = uj->type != urdf::Joint::CONTINUOUS;
        if (uj->limits) {
          const urdf::JointLimits& l = *uj->limits;
          if (j.bounded) {
            if (!(l.lower <= l.upper))
              fail("joint '" + uj->name + "' has lower limit " + std::to_string(l.lower) + " > upper limit " +
                   std::to_string(l.upper));
            j.lower = l.lower;
            j.upper = l.upper;
          }
          if (!(l.velocity >= 0.0) || !(l.effort >= 0.0))
            fail("joint '" + uj->name + "' has a negative or invalid velocity limit (" + std::to_string(l.velocity) +
                 ") or effort limit (" + std::to_string(l.effort) + ")");
          // 0 is what exporters write for "not specified": no limit.
          if (l.velocity > 0.0) j.velocity = l.velocity;
          if (l.effort > 0.0) j.effort = l.effort;
        }
      }
      if (uj->dynamics) {
        j.damping = uj->dynamics->damping;
        j.friction = uj->dynamics->friction;
        if (j.damping != 0.0 || j.friction != 0.0) dissipative_ += (dissipative_.empty() ? "'" : ", '") + j.name + "'";
      }
      if (uj->mimic) warn("joint '" + uj->name + "' mimics '" + uj->mimic->joint_name + "': modelled as independent");
      refuseTakenName(j.name, false);
      const JointIndex index = model_.addJoint(j, inertia);
      body_links_.resize(model_.njoints());
      body_links_[index].push_back(child->name);
      addFrame(Frame{j.name, FrameType::Joint, index, SE3<double>::Identity()});
      addFrame(Frame{child->name, FrameType::Body, index, SE3<double>::Identity()});
      walk(*child, index, SE3<double>::Identity());
    }
  }

  /// A moving body without mass is legal but makes the mass matrix singular if nothing below it
  /// has mass; say which link it is.
  void reportMasslessBodies() {
    for (JointIndex i = 1; i < model_.njoints(); ++i) {
      if (model_.bodies[i].mass > 0.0) continue;
      std::string links;
      for (const std::string& l : body_links_[i]) links += (links.empty() ? "'" : ", '") + l + "'";
      warn("link " + links + " (moved by joint '" + model_.joints[i].name + "') has no mass");
    }
  }

  const UrdfOptions& options_;
  std::string source_;
  std::string dissipative_;  ///< joints with nonzero <dynamics> damping or friction, quoted
  Model model_;
  std::vector<std::vector<std::string>> body_links_;
};

}  // namespace

Model buildModelFromUrdfString(const std::string& xml, const UrdfOptions& options, const std::string& source_name) {
  ParseMessages messages;
  const urdf::ModelInterfaceSharedPtr urdf = parseWithMessages(xml, messages);
  if (!urdf)
    throw UrdfError("URDF " + source_name + ": could not be parsed" +
                    (messages.errors.empty() ? "" : ": " + messages.errors));
  // urdfdom returns a model after some errors, having dropped what it could not read (an inertia
  // "nan" becomes no inertia, a mass "abc" zero): a model silently lighter than the file.
  if (!messages.errors.empty())
    throw UrdfError("URDF " + source_name + ": urdfdom reported errors: " + messages.errors);
  return TreeBuilder(options, source_name).build(*urdf, messages.warnings);
}

Model buildModelFromUrdfFile(const std::string& path, const UrdfOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UrdfError("URDF file '" + path + "': cannot be opened (missing or unreadable)");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buildModelFromUrdfString(buffer.str(), options, "file '" + path + "'");
}

}  // namespace marmot
