#pragma once
// A trajectory drawn against the robot's limits, as an SVG figure (`marmot plot`): one panel per
// column over time, the limit of that coordinate as dashed lines, the nodes beyond it marked.
//
//   const ocp::TrajectoryFile file = ocp::readTrajectory("swing.csv");
//   const Model model = buildModelFromUrdfFile("swing.csv.urdf");
//   auto panels = ocp::trajectoryPanels(file, {.only = {"tau"}, .model = &model});
//   std::string svg = ocp::renderTrajectorySvg(panels, "swing.csv");
//
// Limits come from the model, matched by the executor's column roles (executor/trajectory_csv):
// q.<name> against [lower_position, upper_position] of configuration coordinate <name>; v.<name>
// against ±velocity_limit and tau.<name> or effort.<name> against ±effort_limit of velocity
// coordinate <name>. Infinite limits (a continuous joint, the free-flyer) draw no line. A column the
// model gives no limit takes the problem's bounds from the sidecar (TrajectoryMetadata::bounds: the
// cart-pole's |x| <= 2 m), if any.
//
// Drawing: states, parameters and derived quantities are polylines through their nodes; inputs are
// piecewise constant on [t_k, t_k+1) (as the transcription holds them) and drawn as steps; a value
// that is not finite breaks the line. Singles (one value, no time axis) are left out. Each panel is
// a <g class="panel"> whose data-x0/x1/y0/y1 give its axis ranges and data-left/top/width/height
// its plot area in pixels: x = left + width (t - x0) / (x1 - x0), y = top + height (y1 - v) / (y1 - y0).

#include <limits>
#include <string>
#include <vector>

#include "marmot/dynamics/model.hpp"
#include "marmot/ocp/trajectory_io.hpp"

namespace marmot::ocp {

struct PlotPanel {
  std::string column;  ///< "tau.knee"
  std::string unit;    ///< from the sidecar; empty when unknown
  std::vector<double> times, values;  ///< node times and the column's values there
  bool steps = false;                 ///< an input: values[k] holds on [times[k], end of interval k)
  double end_time = 0.0;              ///< where the last step ends (the final node time)
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  std::string limit;  ///< where the limits come from ("effort limit of 'knee'"); empty: none
  int outside = 0;     ///< finite values below lower or above upper
  int first_outside = -1;  ///< index (node) of the first of them, -1 for none
  int non_finite = 0;  ///< NaN or infinite values (gaps in the line)
};

struct PlotOptions {
  /// Variable names ("tau") or column names ("tau.knee") to draw, in this order; empty: every
  /// column but time and the singles, in the file's order.
  std::vector<std::string> only;
  /// Where the robot's limits come from; null: none (the sidecar's bounds are still drawn).
  const Model* model = nullptr;
  /// Quantities computed from the trajectory elsewhere, with their own limits (a problem's: MARM's
  /// SIROM loads, problems::ProblemSpec::plot): drawn after the columns; `only` names one by its
  /// column or all whose column starts with "NAME.". Their outside counts are recomputed here.
  std::vector<PlotPanel> derived;
};

/// The panels of `file`. Throws std::invalid_argument naming an entry of `only` that is no
/// variable or column of the file (with the file's variables), or that names a single.
std::vector<PlotPanel> trajectoryPanels(const TrajectoryFile& file, const PlotOptions& options);

/// The SVG document of `panels`, `columns` panels per row under `title`. Throws
/// std::invalid_argument for no panels or columns < 1.
std::string renderTrajectorySvg(const std::vector<PlotPanel>& panels, const std::string& title, int columns = 3);

}  // namespace marmot::ocp
