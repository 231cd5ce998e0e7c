// Pinocchio 4.1 C++ on the same arm and payload as postgrasp's benches/dynamics.rs:
// FK, RNEA, CRBA with the lower triangle filled (postgrasp fills the whole M),
// the frame Jacobian (LOCAL_WORLD_ALIGNED, with its FK), and the per-waypoint
// bundle (FK, joint and frame Jacobians, CRBA + fill, Cholesky of M,
// Λ⁻¹ = J M⁻¹ Jᵀ, Cholesky of J Jᵀ, RNEA), against waypoint_scalars.
// Prints the median over 21 repeats of 20000 calls, in ns per call.
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>
#include <pinocchio/config.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

using namespace pinocchio;

template <class F>
double median_ns(F f) {
  std::vector<double> reps;
  for (int r = 0; r < 21; r++) {
    const int n = 20000;
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; k++) f();
    auto t1 = std::chrono::steady_clock::now();
    reps.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
  }
  std::sort(reps.begin(), reps.end());
  return reps[10];
}

int main(int argc, char** argv) {
  Model full;
  pinocchio::urdf::buildModel(argv[1], full);
  const std::vector<std::string> arm = {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"};
  std::vector<JointIndex> lock;
  for (JointIndex j = 1; j < (JointIndex)full.njoints; j++)
    if (std::find(arm.begin(), arm.end(), full.names[j]) == arm.end()) lock.push_back(j);
  Model model = buildReducedModel(full, lock, neutral(full));
  const FrameIndex tool = model.getFrameId("left_gripper");
  const Frame& f = model.frames[tool];
  // The 0.4 kg 0.15 x 0.5 x 0.2 m box, centre 0.05 m along the tool z, into the wrist body.
  Inertia box = Inertia::FromBox(0.4, 0.15, 0.5, 0.2);
  SE3 tool_from_box(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.05));
  model.inertias[f.parentJoint] += (f.placement * tool_from_box).act(box);
  Data data(model);
  Eigen::VectorXd q(7), v(7), a(7);
  q << -0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.5;
  v << 0.1, -0.2, 0.3, -0.1, 0.2, 0.4, -0.3;
  a << 0.5, 0.3, -0.2, 0.1, -0.4, 0.2, 0.6;
  Data::Matrix6x J(6, 7);
  Eigen::Matrix<double, 6, 6> lambda_inv;
  double sink = 0;
  printf("pinocchio_forward_kinematics_ns %.1f\n", median_ns([&] {
           forwardKinematics(model, data, q);
           sink += data.oMi[7].translation()[0];
         }));
  printf("pinocchio_rnea_ns %.1f\n", median_ns([&] { sink += rnea(model, data, q, v, a)[0]; }));
  printf("pinocchio_crba_ns %.1f\n", median_ns([&] {
           crba(model, data, q);
           data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
           sink += data.M(6, 0);
         }));
  printf("pinocchio_frame_jacobian_ns %.1f\n", median_ns([&] {
           J.setZero();
           computeFrameJacobian(model, data, q, tool, LOCAL_WORLD_ALIGNED, J);
           sink += J(0, 0);
         }));
  printf("pinocchio_bundle_ns %.1f\n", median_ns([&] {
           computeJointJacobians(model, data, q);
           updateFramePlacement(model, data, tool);
           J.setZero();
           getFrameJacobian(model, data, tool, LOCAL_WORLD_ALIGNED, J);
           crba(model, data, q);
           data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
           Eigen::LLT<Eigen::MatrixXd> llt(data.M);
           Eigen::Matrix<double, 7, 6> x = llt.solve(J.transpose());
           lambda_inv.noalias() = J * x;
           Eigen::LLT<Eigen::Matrix<double, 6, 6>> l6(J * J.transpose());
           sink += rnea(model, data, q, v, a)[0] + l6.matrixL()(0, 0) + lambda_inv(0, 0);
         }));
  printf("pinocchio_version %s\n", PINOCCHIO_VERSION);
  printf("pinocchio_sink %g\n", sink > 0 ? 1.0 : 0.0);
  return 0;
}
