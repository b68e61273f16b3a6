// Inverse dynamics of a one-link pendulum: load a URDF, then tau = rnea(q, v, a).
#include <iomanip>
#include <iostream>
#include <marmot/dynamics/dynamics.hpp>

int main() {
  const char* urdf = R"(<robot name="pendulum">
    <link name="base"/>
    <link name="arm">
      <inertial><origin xyz="0.5 0 0"/><mass value="2"/>
        <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial>
    </link>
    <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
      <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="50" velocity="5"/></joint>
  </robot>)";
  const marmot::Model model = marmot::buildModelFromUrdfString(urdf);  // or buildModelFromUrdfFile
  marmot::Data<double> data(model);  // workspace for the algorithms; one per thread
  Eigen::VectorXd q(model.nq), v(model.nv), a(model.nv);
  q << 0.5;
  v << 1.0;
  a << 2.0;
  const Eigen::VectorXd& tau = marmot::rnea(model, data, q, v, a);  // also in data.tau
  std::cout << std::fixed << std::setprecision(6) << "tau = " << tau.transpose() << "\n";
}
