// Trajectory plots (ocp/trajectory_plot.hpp): which panels a trajectory gives, the limits matched
// from the model by column role, the nodes counted beyond them, and an SVG whose drawn points map
// back (through each panel's data attributes) to the trajectory's values to within the 0.01 px the
// coordinates are written with.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include "marmot/dynamics/urdf.hpp"
#include "marmot/ocp/trajectory_plot.hpp"

namespace marmot::ocp {
namespace {

// Two joints: 'hinge' bounded (position, velocity, effort), 'spinner' continuous (no position
// limit; velocity and effort limits).
constexpr const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="a"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="0.5" velocity="2.0" effort="30.0"/>
  </joint>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="spinner" type="continuous">
    <parent link="a"/><child link="b"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit velocity="4.0" effort="7.0"/>
  </joint>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
</robot>)";

/// q, v (states on 5 nodes), tau (an input on 4), a single T and a parameter 'gain' (with a NaN).
TrajectoryFile sample() {
  TrajectoryFile f;
  Solution& s = f.solution;
  s.times = {0.0, 0.25, 0.5, 0.75, 1.0};
  s.variable_names = {"q", "v", "tau", "T", "gain"};
  s.variable_kinds = {VariableKind::State, VariableKind::State, VariableKind::Input, VariableKind::Single,
                      VariableKind::Parameter};
  s.component_names = {{"hinge", "spinner"}, {"hinge", "spinner"}, {"hinge", "spinner"}, {"T"}, {"k"}};
  auto vec = [](double a, double b) { return (VecX<double>(2) << a, b).finished(); };
  auto one = [](double a) { return (VecX<double>(1) << a).finished(); };
  // hinge q beyond its upper bound 0.5 at nodes 2 and 3; spinner turns 9 rad (continuous: fine).
  s.values.push_back({vec(0, 0), vec(0.3, 2), vec(0.6, 4.5), vec(0.7, 7), vec(0.4, 9)});
  s.values.push_back({vec(0, 0), vec(1, 9), vec(2, 10), vec(-1, 9), vec(0, 0)});  // spinner beyond 4 rad/s
  s.values.push_back({vec(10, 1), vec(-31, 2), vec(5, -8), vec(0, 3)});            // hinge -31 < -30, spinner -8 < -7
  s.values.push_back({one(1.0)});
  s.values.push_back({one(1), one(2), one(NAN), one(4), one(5)});
  f.metadata.problem = "sample";
  f.metadata.units = {{"q", "rad"}, {"tau", "N m"}, {"q.spinner", "turns"}};  // a column's unit wins
  f.columns = trajectoryColumns(s, f.metadata);
  return f;
}

const PlotPanel& panel(const std::vector<PlotPanel>& panels, const std::string& column) {
  for (const PlotPanel& p : panels)
    if (p.column == column) return p;
  throw std::out_of_range("no panel " + column);
}

std::vector<std::string> columnsOf(const std::vector<PlotPanel>& panels) {
  std::vector<std::string> out;
  for (const PlotPanel& p : panels) out.push_back(p.column);
  return out;
}

TEST(TrajectoryPlot, EveryColumnButTimeAndTheSinglesInFileOrder) {
  const auto panels = trajectoryPanels(sample(), {});
  EXPECT_EQ(columnsOf(panels), (std::vector<std::string>{"q.hinge", "q.spinner", "v.hinge", "v.spinner", "tau.hinge",
                                                          "tau.spinner", "gain.k"}));
  EXPECT_EQ(panel(panels, "q.hinge").unit, "rad");
  EXPECT_EQ(panel(panels, "tau.spinner").unit, "N m");
  EXPECT_EQ(panel(panels, "q.spinner").unit, "turns");
  EXPECT_EQ(panel(panels, "v.hinge").unit, "");
  EXPECT_TRUE(panel(panels, "tau.hinge").steps);
  EXPECT_EQ(panel(panels, "tau.hinge").values.size(), 4u);
  EXPECT_DOUBLE_EQ(panel(panels, "tau.hinge").end_time, 1.0);
  EXPECT_FALSE(panel(panels, "q.hinge").steps);
  EXPECT_EQ(panel(panels, "gain.k").non_finite, 1);
  for (const PlotPanel& p : panels) EXPECT_TRUE(p.limit.empty()) << p.column << ": no model, no limits";
}

TEST(TrajectoryPlot, LimitsComeFromTheModelByColumnRole) {
  const Model model = buildModelFromUrdfString(kUrdf);
  const auto panels = trajectoryPanels(sample(), {{}, &model});
  const PlotPanel& q = panel(panels, "q.hinge");
  EXPECT_EQ(q.lower, -1.5);
  EXPECT_EQ(q.upper, 0.5);
  EXPECT_EQ(q.outside, 2);  // 0.6 and 0.7
  EXPECT_EQ(q.first_outside, 2);
  EXPECT_EQ(q.limit, "position limits of 'hinge'");
  const PlotPanel& spin = panel(panels, "q.spinner");
  EXPECT_TRUE(spin.limit.empty()) << "a continuous joint has no position limit";
  EXPECT_EQ(spin.outside, 0);
  const PlotPanel& v = panel(panels, "v.spinner");
  EXPECT_EQ(v.upper, 4.0);
  EXPECT_EQ(v.lower, -4.0);
  EXPECT_EQ(v.outside, 3);  // 9, 10, 9
  EXPECT_EQ(v.first_outside, 1);
  const PlotPanel& th = panel(panels, "tau.hinge");
  EXPECT_EQ(th.upper, 30.0);
  EXPECT_EQ(th.outside, 1);
  EXPECT_EQ(th.first_outside, 1);
  EXPECT_EQ(th.limit, "effort limit of 'hinge'");
  EXPECT_EQ(panel(panels, "tau.spinner").outside, 1);
  EXPECT_TRUE(panel(panels, "gain.k").limit.empty()) << "a parameter is no joint coordinate";
}

// A value held on its limit reads a few ulps beyond it once recomputed from a dump (MARM's smallest
// collision distance: 0.019999999999999987 against 0.02): rounding, not a node outside, as
// `marmot report` judges it (kLimitRoundingTolerance); 1e-9 beyond is outside.
TEST(TrajectoryPlot, AValueOnItsLimitToRoundingIsNotOutside) {
  const Model model = buildModelFromUrdfString(kUrdf);
  TrajectoryFile f = sample();
  f.solution.values[0][2][0] = std::nextafter(std::nextafter(0.5, 1.0), 1.0);  // q.hinge 2 ulps above 0.5
  f.solution.values[0][3][0] = 0.5 + 1e-9;
  f.solution.values[2][1][0] = -30.0 - 4e-15;  // tau.hinge a few ulps below -30
  f.columns = trajectoryColumns(f.solution, f.metadata);
  const auto panels = trajectoryPanels(f, {{}, &model});
  EXPECT_EQ(panel(panels, "q.hinge").outside, 1);
  EXPECT_EQ(panel(panels, "q.hinge").first_outside, 3);
  EXPECT_EQ(panel(panels, "tau.hinge").outside, 0);
}

// The sidecar's bounds (a problem's own, ocp::pathBounds) fill in where the model has no limit; where
// it has one (the hinge's position), the robot's limit is drawn. Without a model they are all drawn.
TEST(TrajectoryPlot, TheProblemsBoundsFillInWhereTheModelHasNoLimit) {
  TrajectoryFile f = sample();
  f.metadata.bounds = {{"q.hinge", {-1.0, 0.65}},                                          // the model's wins
                       {"q.spinner", {-std::numeric_limits<double>::infinity(), 8.0}},     // continuous joint
                       {"gain.k", {0.5, 4.5}}};                                            // no joint at all
  const Model model = buildModelFromUrdfString(kUrdf);
  const auto with_model = trajectoryPanels(f, {{}, &model});
  EXPECT_EQ(panel(with_model, "q.hinge").upper, 0.5);
  EXPECT_EQ(panel(with_model, "q.hinge").limit, "position limits of 'hinge'");
  const PlotPanel& spin = panel(with_model, "q.spinner");
  EXPECT_EQ(spin.limit, "bounds of the problem on 'q.spinner'");
  EXPECT_TRUE(std::isinf(spin.lower) && spin.lower < 0);
  EXPECT_EQ(spin.upper, 8.0);
  EXPECT_EQ(spin.outside, 1);  // 9 at the last node
  EXPECT_EQ(spin.first_outside, 4);
  const PlotPanel& gain = panel(with_model, "gain.k");
  EXPECT_EQ(gain.lower, 0.5);
  EXPECT_EQ(gain.outside, 1);  // 5 > 4.5; the NaN is a gap, not outside
  EXPECT_EQ(gain.first_outside, 4);

  const auto without = trajectoryPanels(f, {});
  EXPECT_EQ(panel(without, "q.hinge").upper, 0.65);
  EXPECT_EQ(panel(without, "q.hinge").outside, 1);  // 0.7 only
  EXPECT_EQ(panel(without, "q.hinge").limit, "bounds of the problem on 'q.hinge'");
  EXPECT_TRUE(panel(without, "v.hinge").limit.empty());
}

TEST(TrajectoryPlot, OnlyPicksVariablesAndColumnsInItsOrder) {
  const auto panels = trajectoryPanels(sample(), {{"tau", "q.spinner", "tau.hinge"}});
  EXPECT_EQ(columnsOf(panels), (std::vector<std::string>{"tau.hinge", "tau.spinner", "q.spinner"}));
}

TEST(TrajectoryPlot, OnlyRefusesAnUnknownNameAndASingleNamingThem) {
  try {
    trajectoryPanels(sample(), {{"tau", "qq"}});
    FAIL() << "accepted an unknown name";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'qq' is no variable or column"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("q, v, tau, T, gain"), std::string::npos) << e.what();
  }
  try {
    trajectoryPanels(sample(), {{"T"}});
    FAIL() << "accepted a single";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'T' is a single"), std::string::npos) << e.what();
  }
  EXPECT_THROW(renderTrajectorySvg({}, "t"), std::invalid_argument);
  EXPECT_THROW(renderTrajectorySvg(trajectoryPanels(sample(), {}), "t", 0), std::invalid_argument);
}

/// The attributes of every <g class="panel" ...> element of `svg`, by column.
struct DrawnPanel {
  double x0, x1, y0, y1, left, top, width, height;
  std::vector<std::vector<std::pair<double, double>>> lines;  ///< polylines, in data units
  std::vector<double> limits;                                 ///< limit lines, in data units
  std::vector<int> outside_nodes;
  std::vector<double> y_ticks;  ///< the values the y axis labels
};

double attribute(const std::string& tag, const std::string& name) {
  const std::regex re(" " + name + "=\"([^\"]*)\"");
  std::smatch m;
  if (!std::regex_search(tag, m, re)) throw std::out_of_range("no attribute " + name + " in " + tag);
  return std::stod(m[1]);
}

std::map<std::string, DrawnPanel> parse(const std::string& svg) {
  std::map<std::string, DrawnPanel> out;
  const std::regex group_re("<g class=\"panel\" data-column=\"([^\"]*)\"[^>]*>([\\s\\S]*?)</g>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), group_re); it != std::sregex_iterator(); ++it) {
    const std::string whole = (*it)[0], body = (*it)[2];
    const std::string tag = whole.substr(0, whole.find('>'));
    DrawnPanel d{attribute(tag, "data-x0"),   attribute(tag, "data-x1"),  attribute(tag, "data-y0"),
                 attribute(tag, "data-y1"),   attribute(tag, "data-left"), attribute(tag, "data-top"),
                 attribute(tag, "data-width"), attribute(tag, "data-height"), {}, {}, {}};
    auto t = [&](double px) { return d.x0 + (px - d.left) / d.width * (d.x1 - d.x0); };
    auto v = [&](double py) { return d.y1 - (py - d.top) / d.height * (d.y1 - d.y0); };
    const std::regex line_re("<polyline class=\"series\" points=\"([^\"]*)\"");
    for (auto l = std::sregex_iterator(body.begin(), body.end(), line_re); l != std::sregex_iterator(); ++l) {
      std::vector<std::pair<double, double>> points;
      std::istringstream in((*l)[1].str());
      std::string pair;
      while (in >> pair) {
        const auto comma = pair.find(',');
        points.emplace_back(t(std::stod(pair.substr(0, comma))), v(std::stod(pair.substr(comma + 1))));
      }
      d.lines.push_back(points);
    }
    const std::regex limit_re("<line class=\"limit\"[^>]*>");
    for (auto l = std::sregex_iterator(body.begin(), body.end(), limit_re); l != std::sregex_iterator(); ++l) {
      const std::string limit_tag = (*l)[0];
      EXPECT_NEAR(v(attribute(limit_tag, "y1")), attribute(limit_tag, "data-value"), 0.006 * (d.y1 - d.y0) / d.height);
      d.limits.push_back(attribute(limit_tag, "data-value"));
    }
    const std::regex tick_re("<text class=\"tick\" x=\"[^\"]*\" y=\"[^\"]*\" text-anchor=\"end\">([^<]*)<");
    for (auto l = std::sregex_iterator(body.begin(), body.end(), tick_re); l != std::sregex_iterator(); ++l)
      d.y_ticks.push_back(std::stod((*l)[1]));
    const std::regex dot_re("<circle class=\"outside\" data-node=\"(\\d+)\"");
    for (auto l = std::sregex_iterator(body.begin(), body.end(), dot_re); l != std::sregex_iterator(); ++l)
      d.outside_nodes.push_back(std::stoi((*l)[1]));
    out[(*it)[1]] = d;
  }
  return out;
}

TEST(TrajectoryPlot, TheDrawnPointsAreTheTrajectorysValues) {
  const Model model = buildModelFromUrdfString(kUrdf);
  const auto panels = trajectoryPanels(sample(), {{}, &model});
  const std::string svg = renderTrajectorySvg(panels, "sample & <test>", 2);
  ASSERT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<title>sample &amp; &lt;test&gt;</title>"), std::string::npos) << "the title is escaped";
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const auto drawn = parse(svg);
  ASSERT_EQ(drawn.size(), panels.size());
  for (const PlotPanel& p : panels) {
    SCOPED_TRACE(p.column);
    const DrawnPanel& d = drawn.at(p.column);
    const double dt = 0.006 * (d.x1 - d.x0) / d.width, dv = 0.006 * (d.y1 - d.y0) / d.height;  // 0.005 px rounding
    // Every finite value within the axis range, the limits too.
    for (const double x : p.values)
      if (std::isfinite(x)) EXPECT_TRUE(x >= d.y0 && x <= d.y1) << x;
    // The points, in order: a state's node by node; an input's as steps (start and end of each).
    std::vector<std::pair<double, double>> expected;
    std::vector<std::vector<std::pair<double, double>>> runs;
    for (std::size_t k = 0; k < p.values.size(); ++k) {
      if (!std::isfinite(p.values[k])) {
        if (!expected.empty()) runs.push_back(expected);
        expected.clear();
        continue;
      }
      expected.emplace_back(p.times[k], p.values[k]);
      if (p.steps) expected.emplace_back(k + 1 < p.times.size() ? p.times[k + 1] : p.end_time, p.values[k]);
    }
    if (!expected.empty()) runs.push_back(expected);
    ASSERT_EQ(d.lines.size(), runs.size()) << "one line per run of finite values";
    for (std::size_t r = 0; r < runs.size(); ++r) {
      ASSERT_EQ(d.lines[r].size(), runs[r].size());
      for (std::size_t i = 0; i < runs[r].size(); ++i) {
        EXPECT_NEAR(d.lines[r][i].first, runs[r][i].first, dt);
        EXPECT_NEAR(d.lines[r][i].second, runs[r][i].second, dv);
      }
    }
    std::vector<double> limits;
    for (const double l : {p.lower, p.upper})
      if (std::isfinite(l)) limits.push_back(l);
    EXPECT_EQ(d.limits, limits);
    std::vector<int> beyond;
    for (std::size_t k = 0; k < p.values.size(); ++k)
      if (std::isfinite(p.values[k]) && (p.values[k] < p.lower || p.values[k] > p.upper)) beyond.push_back(int(k));
    EXPECT_EQ(d.outside_nodes, beyond);
    EXPECT_GE(d.y_ticks.size(), 3u) << "at least three labelled values on the y axis";
    for (const double t : d.y_ticks) EXPECT_TRUE(t >= d.y0 - 1e-9 && t <= d.y1 + 1e-9) << t;
  }
  EXPECT_EQ(drawn.at("gain.k").lines.size(), 2u) << "the NaN at node 2 breaks the line";
  EXPECT_EQ(drawn.at("q.hinge").outside_nodes, (std::vector<int>{2, 3}));
}

TEST(TrajectoryPlot, AConstantColumnAndAllNaNColumnStillDraw) {
  TrajectoryFile f = sample();
  for (auto& x : f.solution.values[0]) x[0] = 0.25;       // q.hinge constant
  for (auto& x : f.solution.values[4]) x[0] = NAN;        // gain.k all NaN
  const auto panels = trajectoryPanels(f, {{"q.hinge", "gain"}});
  const auto drawn = parse(renderTrajectorySvg(panels, "flat"));
  EXPECT_LT(drawn.at("q.hinge").y0, 0.25);
  EXPECT_GT(drawn.at("q.hinge").y1, 0.25);
  EXPECT_EQ(drawn.at("q.hinge").lines.size(), 1u);
  EXPECT_TRUE(drawn.at("gain.k").lines.empty());
  EXPECT_EQ(panels[1].non_finite, 5);
}

}  // namespace
}  // namespace marmot::ocp
