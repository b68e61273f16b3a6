// `marmot model info <urdf>`: the model a URDF becomes — sizes, coordinate names, joints with
// their limits, frames, and the warnings met while building it.
#include <memory>

#include "commands/model_command.hpp"
#include "common/json_output.hpp"
#include "common/model_loading.hpp"

namespace marmot::cli {
namespace {

const char* frameTypeName(FrameType t) {
  switch (t) {
    case FrameType::Joint: return "joint";
    case FrameType::FixedJoint: return "fixed-joint";
    case FrameType::Body: return "body";
    case FrameType::Operational: return "operational";
  }
  return "unknown";
}

json jointsToJson(const Model& model) {
  json joints = json::array();
  // joints[0] is the universe: it has no coordinates and is only named as a parent.
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    const std::string who = "joint '" + j.name + "' ";
    joints.push_back({{"name", j.name},
                      {"type", toString(j.type)},
                      {"parent", model.joints[j.parent].name},
                      {"lower", limitToJson(who + "lower limit", j.lower)},
                      {"upper", limitToJson(who + "upper limit", j.upper)},
                      {"velocity", limitToJson(who + "velocity limit", j.velocity)},
                      {"effort", limitToJson(who + "effort limit", j.effort)}});
  }
  return joints;
}

json framesToJson(const Model& model) {
  json frames = json::array();
  for (const Frame& f : model.frames)
    frames.push_back({{"name", f.name},
                      {"type", frameTypeName(f.type)},
                      {"parent_joint", model.joints[f.parent_joint].name}});
  return frames;
}

void runModelInfo(const ModelSource& source) {
  const Model model = loadModel(source);
  printJson({{"name", model.name},
             {"nq", model.nq},
             {"nv", model.nv},
             {"mass", model.totalMass()},
             {"q_names", model.q_names},
             {"v_names", model.v_names},
             {"joints", jointsToJson(model)},
             {"frames", framesToJson(model)},
             {"warnings", model.warnings}});
}

}  // namespace

void addModelInfoCommand(CLI::App& model) {
  auto source = std::make_shared<ModelSource>();
  CLI::App* info = model.add_subcommand("info", "Print the model a URDF becomes: sizes, names, joints, frames");
  info->footer(
      "Prints JSON: name, nq, nv, mass (of the moving bodies), q_names, v_names, joints (name, type,\n"
      "parent, lower, upper, velocity, effort; null = no limit), frames (name, type, parent_joint),\n"
      "warnings (also printed on stderr).");
  addModelSourceOptions(*info, *source);
  info->callback([source] { runModelInfo(*source); });
}

}  // namespace marmot::cli
