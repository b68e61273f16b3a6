#include "marmot/ocp/trajectory_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "number_text.hpp"

namespace marmot::ocp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Panel geometry in pixels: the plot area sits inside margins for the title and the tick labels.
constexpr double kPanelWidth = 380, kPanelHeight = 210;
constexpr double kLeft = 68, kRight = 14, kTop = 30, kBottom = 38;
constexpr double kPlotWidth = kPanelWidth - kLeft - kRight, kPlotHeight = kPanelHeight - kTop - kBottom;
constexpr double kTitleHeight = 34;

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// Data attributes are written round-trip exact: the tests invert the mapping with them.
using detail::formatNumber;

std::string pixels(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

/// A tick value; one that is zero but for the rounding of the tick loop (|v| << step) reads 0.
std::string label(double v, double step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", std::abs(v) < 1e-6 * step ? 0.0 : v);
  return buf;
}

/// The limits of column `component` of variable `variable` in `model`, by the executor's roles.
void applyLimits(const Model& model, const std::string& variable, const std::string& component, PlotPanel& p) {
  auto index = [](const std::vector<std::string>& names, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  if (variable == "q") {
    const int i = index(model.q_names, component);
    if (i < 0) return;
    p.lower = model.lower_position[i], p.upper = model.upper_position[i];
    p.limit = "position limits of '" + component + "'";
  } else if (variable == "v" || variable == "tau" || variable == "effort") {
    const int i = index(model.v_names, component);
    if (i < 0) return;
    const double limit = variable == "v" ? model.velocity_limit[i] : model.effort_limit[i];
    p.lower = -limit, p.upper = limit;
    p.limit = std::string(variable == "v" ? "velocity" : "effort") + " limit of '" + component + "'";
  }
  if (!std::isfinite(p.lower) && !std::isfinite(p.upper)) p.limit.clear();
}

std::string variableList(const Solution& s) {
  std::string out;
  for (std::size_t v = 0; v < s.variable_names.size(); ++v)
    out += (v == 0 ? "" : ", ") + s.variable_names[v];
  return out;
}

/// About `count` round tick values (1, 2 or 5 times a power of ten) inside [lo, hi], at least
/// three of them (a finer step otherwise), and their step.
std::pair<std::vector<double>, double> ticks(double lo, double hi, int count) {
  auto at = [&](double step) {
    std::vector<double> out;
    for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) out.push_back(t);
    return out;
  };
  const double raw = (hi - lo) / count;
  double step = std::pow(10.0, std::ceil(std::log10(raw)));  // 10^k >= raw; then 5, 2, 1 x 10^(k-1)
  for (const double f : {0.5, 0.4, 0.5}) {                     // 10^k -> 5 -> 2 -> 1 (x 10^(k-1))
    if (step * f < raw) break;
    step *= f;
  }
  std::vector<double> out = at(step);
  for (int finer = 0; out.size() < 3 && finer < 3; ++finer) {
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    step *= mantissa < 3 ? 0.5 : 0.4;  // 1 -> 0.5, 2 -> 1, 5 -> 2
    out = at(step);
  }
  return {out, step};
}

/// [lo, hi] of the finite values and limits, widened a little (and around a constant).
std::pair<double, double> valueRange(const PlotPanel& p) {
  double lo = kInf, hi = -kInf;
  for (const double v : p.values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  for (const double limit : {p.lower, p.upper})
    if (std::isfinite(limit)) lo = std::min(lo, limit), hi = std::max(hi, limit);
  if (lo > hi) return {-1.0, 1.0};  // nothing finite to draw
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double pad = std::max(1e-9, 0.05 * std::abs(lo));
    return {lo - pad, hi + pad};
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

void renderPanel(std::ostringstream& svg, const PlotPanel& p, double x_offset, double y_offset) {
  const double x0 = p.times.empty() ? 0.0 : p.times.front();
  double x1 = p.steps ? p.end_time : (p.times.empty() ? 1.0 : p.times.back());
  if (!(x1 > x0)) x1 = x0 + 1.0;
  const auto [y0, y1] = valueRange(p);
  auto X = [&](double t) { return kLeft + kPlotWidth * (t - x0) / (x1 - x0); };
  auto Y = [&](double v) { return kTop + kPlotHeight * (y1 - v) / (y1 - y0); };

  svg << "<g class=\"panel\" data-column=\"" << escaped(p.column) << "\" data-x0=\"" << formatNumber(x0) << "\" data-x1=\""
      << formatNumber(x1) << "\" data-y0=\"" << formatNumber(y0) << "\" data-y1=\"" << formatNumber(y1) << "\" data-left=\"" << kLeft
      << "\" data-top=\"" << kTop << "\" data-width=\"" << kPlotWidth << "\" data-height=\"" << kPlotHeight
      << "\" data-outside=\"" << p.outside << "\" transform=\"translate(" << pixels(x_offset) << "," << pixels(y_offset)
      << ")\">\n";
  svg << "<text class=\"name\" x=\"" << kLeft << "\" y=\"18\">" << escaped(p.column)
      << (p.unit.empty() ? "" : " [" + escaped(p.unit) + "]") << "</text>\n";
  if (p.outside > 0 || p.non_finite > 0) {
    std::ostringstream note;
    if (p.outside > 0) note << p.outside << " beyond the limit";
    if (p.non_finite > 0) note << (p.outside > 0 ? ", " : "") << p.non_finite << " not finite";
    svg << "<text class=\"warning\" x=\"" << kPanelWidth - kRight << "\" y=\"18\" text-anchor=\"end\">"
        << note.str() << "</text>\n";
  }
  svg << "<rect class=\"frame\" x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << kPlotWidth
      << "\" height=\"" << kPlotHeight << "\"/>\n";
  const auto [y_ticks, y_step] = ticks(y0, y1, 4);
  for (const double t : y_ticks) {
    svg << "<line class=\"grid\" x1=\"" << kLeft << "\" x2=\"" << kLeft + kPlotWidth << "\" y1=\"" << pixels(Y(t))
        << "\" y2=\"" << pixels(Y(t)) << "\"/>";
    svg << "<text class=\"tick\" x=\"" << kLeft - 4 << "\" y=\"" << pixels(Y(t) + 4) << "\" text-anchor=\"end\">"
        << label(t, y_step) << "</text>\n";
  }
  const auto [x_ticks, x_step] = ticks(x0, x1, 5);
  for (const double t : x_ticks)
    svg << "<text class=\"tick\" x=\"" << pixels(X(t)) << "\" y=\"" << kTop + kPlotHeight + 15
        << "\" text-anchor=\"middle\">" << label(t, x_step) << "</text>\n";
  svg << "<text class=\"axis\" x=\"" << kLeft + kPlotWidth / 2 << "\" y=\"" << kPanelHeight - 6
      << "\" text-anchor=\"middle\">time [s]</text>\n";
  for (const double limit : {p.lower, p.upper})
    if (std::isfinite(limit))
      svg << "<line class=\"limit\" data-value=\"" << formatNumber(limit) << "\" x1=\"" << kLeft << "\" x2=\""
          << kLeft + kPlotWidth << "\" y1=\"" << pixels(Y(limit)) << "\" y2=\"" << pixels(Y(limit)) << "\"/>\n";

  // The line, one polyline per run of finite values.
  std::vector<std::string> run;
  auto flush = [&] {
    if (!run.empty()) {
      svg << "<polyline class=\"series\" points=\"";
      for (std::size_t i = 0; i < run.size(); ++i) svg << (i ? " " : "") << run[i];
      svg << "\"/>\n";
    }
    run.clear();
  };
  for (std::size_t k = 0; k < p.values.size(); ++k) {
    const double v = p.values[k];
    if (!std::isfinite(v)) {
      flush();
      continue;
    }
    run.push_back(pixels(X(p.times[k])) + "," + pixels(Y(v)));
    if (p.steps) {
      const double end = k + 1 < p.times.size() ? p.times[k + 1] : p.end_time;
      run.push_back(pixels(X(end)) + "," + pixels(Y(v)));
    }
  }
  flush();
  for (std::size_t k = 0; k < p.values.size(); ++k) {
    const double v = p.values[k];
    if (std::isfinite(v) && (v < p.lower || v > p.upper))
      svg << "<circle class=\"outside\" data-node=\"" << k << "\" cx=\"" << pixels(X(p.times[k])) << "\" cy=\""
          << pixels(Y(v)) << "\" r=\"3\"/>\n";
  }
  svg << "</g>\n";
}

}  // namespace

std::vector<PlotPanel> trajectoryPanels(const TrajectoryFile& file, const PlotOptions& options) {
  const Solution& s = file.solution;
  // Which columns, in order: every one, or those `only` names (a variable's in the file's order).
  // (v, c) a column of variable v; (npos, i) derived panel i.
  constexpr std::size_t kDerived = static_cast<std::size_t>(-1);
  std::vector<std::pair<std::size_t, std::size_t>> chosen;
  auto add = [&](std::size_t v, std::size_t c) {
    if (std::find(chosen.begin(), chosen.end(), std::make_pair(v, c)) == chosen.end()) chosen.emplace_back(v, c);
  };
  auto derivedMatches = [&](std::size_t i, const std::string& name) {
    const std::string& column = options.derived[i].column;
    return column == name || column.rfind(name + ".", 0) == 0;
  };
  auto plottable = [&](std::size_t v) { return s.variable_kinds[v] != VariableKind::Single; };
  if (options.only.empty()) {
    for (std::size_t v = 0; v < s.variable_names.size(); ++v)
      if (plottable(v))
        for (std::size_t c = 0; c < s.component_names[v].size(); ++c) add(v, c);
    for (std::size_t i = 0; i < options.derived.size(); ++i) add(kDerived, i);
  }
  for (const std::string& name : options.only) {
    bool found = false;
    for (std::size_t i = 0; i < options.derived.size(); ++i)
      if (derivedMatches(i, name)) add(kDerived, i), found = true;
    for (std::size_t v = 0; v < s.variable_names.size() && !found; ++v) {
      const std::string& var = s.variable_names[v];
      const bool whole = name == var;
      std::size_t component = s.component_names[v].size();
      for (std::size_t c = 0; c < s.component_names[v].size() && !whole; ++c)
        if (name == var + "." + s.component_names[v][c]) component = c;
      if (!whole && component == s.component_names[v].size()) continue;
      found = true;
      if (!plottable(v))
        throw std::invalid_argument("'" + name + "' is a single (one value for the whole trajectory): nothing to " +
                                    "draw over time");
      for (std::size_t c = 0; c < s.component_names[v].size(); ++c)
        if (whole || c == component) add(v, c);
    }
    if (!found) {
      std::string derived;
      for (const PlotPanel& p : options.derived) {
        const std::string group = p.column.substr(0, p.column.find('.'));
        if (derived.find("'" + group + "'") == std::string::npos) derived += (derived.empty() ? "" : ", ") + ("'" + group + "'");
      }
      throw std::invalid_argument("'" + name + "' is no variable or column of the trajectory (its variables: " +
                                  variableList(s) + (derived.empty() ? "" : "; derived: " + derived) + ")");
    }
  }

  auto countOutside = [](PlotPanel& p) {
    p.outside = p.non_finite = 0;
    p.first_outside = -1;
    for (std::size_t k = 0; k < p.values.size(); ++k) {
      const double x = p.values[k];
      if (!std::isfinite(x)) {
        ++p.non_finite;
      } else if (x < p.lower - kLimitRoundingTolerance * std::max(1.0, std::abs(p.lower)) ||
                 x > p.upper + kLimitRoundingTolerance * std::max(1.0, std::abs(p.upper))) {
        if (p.outside++ == 0) p.first_outside = static_cast<int>(k);
      }
    }
  };
  std::vector<PlotPanel> panels;
  for (const auto& [v, c] : chosen) {
    if (v == kDerived) {
      PlotPanel p = options.derived[c];
      if (p.times.size() != p.values.size())
        throw std::invalid_argument("derived panel '" + p.column + "': " + std::to_string(p.times.size()) +
                                    " times for " + std::to_string(p.values.size()) + " values");
      countOutside(p);
      panels.push_back(std::move(p));
      continue;
    }
    PlotPanel p;
    const std::string& var = s.variable_names[v];
    const std::string& component = s.component_names[v][c];
    p.column = var + "." + component;
    // A unit given for the column, else one given for its whole variable ("tau": "N, N m").
    for (const TrajectoryColumn& col : file.columns)
      if (col.name == p.column) p.unit = col.unit;
    if (const auto it = file.metadata.units.find(var); p.unit.empty() && it != file.metadata.units.end())
      p.unit = it->second;
    p.steps = s.variable_kinds[v] == VariableKind::Input;
    p.end_time = s.times.empty() ? 0.0 : s.times.back();
    const auto& values = s.values[v];
    for (std::size_t k = 0; k < values.size() && k < s.times.size(); ++k) {
      p.times.push_back(s.times[k]);
      p.values.push_back(values[k][static_cast<Eigen::Index>(c)]);
    }
    if (options.model) applyLimits(*options.model, var, component, p);
    // The robot's limit first (what the hardware takes); the problem's own bound where it has none.
    if (const auto it = file.metadata.bounds.find(p.column); p.limit.empty() && it != file.metadata.bounds.end()) {
      p.lower = it->second.lower, p.upper = it->second.upper;
      p.limit = "bounds of the problem on '" + p.column + "'";
    }
    countOutside(p);
    panels.push_back(std::move(p));
  }
  return panels;
}

std::string renderTrajectorySvg(const std::vector<PlotPanel>& panels, const std::string& title, int columns) {
  if (panels.empty()) throw std::invalid_argument("renderTrajectorySvg: no panels to draw");
  if (columns < 1) throw std::invalid_argument("renderTrajectorySvg: columns = " + std::to_string(columns) + " < 1");
  const int per_row = std::min<int>(columns, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + per_row - 1) / per_row;
  const double width = per_row * kPanelWidth, height = kTitleHeight + rows * kPanelHeight;
  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<title>" << escaped(title) << "</title>\n"
      << "<style>.frame{fill:none;stroke:#444}.grid{stroke:#ddd}.series{fill:none;stroke:#1f5fbf;stroke-width:1.5}"
         ".limit{stroke:#c62828;stroke-dasharray:6 4;stroke-width:1.2}.outside{fill:#c62828}"
         ".name{font-size:12px;font-weight:bold}.warning{fill:#c62828}.tick{fill:#333}</style>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"10\" y=\"22\" font-size=\"14\">" << escaped(title) << "</text>\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int row = static_cast<int>(i) / per_row, col = static_cast<int>(i) % per_row;
    renderPanel(svg, panels[i], col * kPanelWidth, kTitleHeight + row * kPanelHeight);
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace marmot::ocp
