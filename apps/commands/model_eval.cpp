// `marmot model eval <urdf> --q ... [--v ...] [--a ...] [--tau ...]`: the dynamics terms of the
// model at one state — inverse dynamics, gravity, nonlinear effects, mass matrix, centre of mass,
// and forward dynamics when torques are given.
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "commands/model_command.hpp"
#include "common/json_output.hpp"
#include "common/model_loading.hpp"
#include "common/number_list.hpp"
#include "common/usage_error.hpp"
#include "marmot/dynamics/dynamics.hpp"

namespace marmot::cli {
namespace {

struct EvalOptions {
  ModelSource source;
  std::string q;
  std::optional<std::string> v, a, tau;
};

/// A configuration outside the URDF limits is still a valid state to evaluate; say so on stderr.
void warnOutsideLimits(const Model& model, const VecX<double>& q) {
  for (int i = 0; i < model.nq; ++i) {
    if (q[i] >= model.lower_position[i] && q[i] <= model.upper_position[i]) continue;
    std::ostringstream os;
    os.precision(17);
    os << "--q: " << model.q_names[i] << " = " << q[i] << " is outside its limits [" << model.lower_position[i]
       << ", " << model.upper_position[i] << "]";
    printWarning(os.str());
  }
}

VecX<double> velocityVector(const Model& model, const std::string& option, const std::optional<std::string>& text) {
  if (!text) return VecX<double>::Zero(model.nv);
  return parseSizedNumberList(option, *text, model.nv, "model nv");
}

void runModelEval(const EvalOptions& options) {
  const Model model = loadModel(options.source);
  VecX<double> q = parseSizedNumberList("--q", options.q, model.nq, "model nq");
  const VecX<double> v = velocityVector(model, "--v", options.v);
  const VecX<double> a = velocityVector(model, "--a", options.a);
  std::optional<VecX<double>> tau_in;
  if (options.tau) tau_in = velocityVector(model, "--tau", options.tau);
  checkQuaternions(model, q);
  warnOutsideLimits(model, q);

  Data<double> data(model);
  json out;
  out["tau"] = vectorToJson("tau", rnea(model, data, q, v, a));
  out["g"] = vectorToJson("g", computeGeneralizedGravity(model, data, q));
  out["nle"] = vectorToJson("nle", nonLinearEffects(model, data, q, v));
  out["M"] = matrixToJson("M", crba(model, data, q));
  out["com"] = vectorToJson("com", centerOfMass(model, data, q));
  if (tau_in) out["ddq"] = vectorToJson("ddq", aba(model, data, q, v, *tau_in));
  printJson(out);
}

}  // namespace

void addModelEvalCommand(CLI::App& model) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = model.add_subcommand("eval", "Evaluate the dynamics at one state: tau, g, nle, M, com, ddq");
  addModelSourceOptions(*eval, options->source);
  eval->add_option("--q", options->q, "Configuration, nq comma-separated numbers in q_names order")
      ->required()
      ->type_name("X,Y,...");
  eval->add_option("--v", options->v, "Velocity, nv numbers in v_names order (default: zeros)")->type_name("X,Y,...");
  eval->add_option("--a", options->a, "Acceleration, nv numbers (default: zeros)")->type_name("X,Y,...");
  eval->add_option("--tau", options->tau, "Joint torques, nv numbers: also compute ddq by ABA")->type_name("X,Y,...");
  eval->footer(
      "Prints JSON: tau = RNEA(q, v, a), g = gravity torques, nle = C(q, v) v + g, M = mass matrix\n"
      "(array of rows), com = centre of mass (world); ddq = ABA(q, v, tau) when --tau is given.\n"
      "Vectors are in v_names order (see 'marmot model info').\n"
      "Negative first numbers: '--q -0.5,1' works; write '--q=-.5,1' when the number starts with '-.'.\n"
      "Free-flyer q is x,y,z,qx,qy,qz,qw; its v is linear then angular velocity in the base frame.");
  eval->callback([options] { runModelEval(*options); });
}

}  // namespace marmot::cli
