// SPDX-License-Identifier: MIT
#pragma once
// The MuJoCo side of baleka_sim.hpp: the loaded model and data, and the maps between MuJoCo's
// state and collo's coordinates.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>

#include "baleka_sim.hpp"

namespace baleka::sim {

/// A model compiled from make_mjcf() and its data (owned; not copyable).
class Mujoco {
 public:
  Mujoco(const Parameters& p, const ModelOptions& o);
  ~Mujoco();
  Mujoco(const Mujoco&) = delete;
  Mujoco& operator=(const Mujoco&) = delete;

  mjModel* m = nullptr;
  mjData* d = nullptr;
  const Parameters& parameters() const { return p_; }
  const ModelOptions& options() const { return o_; }

  /// qpos/qvel addresses of collo's 12 coordinates' joints (x, y: -1 on the rig).
  int qpos_of[12];
  int dof_of[12];
  int yaw_qpos = -1, pitch_qpos = -1, yaw_dof = -1, pitch_dof = -1;  ///< rig only
  int actuator_of[4];                                                ///< ULA URA ULB URB
  int foot_geom[2], ankle_site[2][2], body_id = -1;                  ///< [leg][left, right]

  /// Sets qpos, qvel from collo's q, qd (rig: x_b is the boom arc Rx * yaw, y_b the height)
  /// and runs mj_forward.
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                 const Eigen::Ref<const Eigen::VectorXd>& qd);
  /// Collo's q and qd of the current state.
  void get_state(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd) const;
  /// Holds foot 0 (A) or 1 (B) where it is: its sole's point connected to the world (a model
  /// built with ModelOptions::foot_pins), and runs mj_forward.
  void pin_foot(int leg);
  /// World distance between the two ankle points of leg 0 (A) or 1 (B) [m].
  double closure_error(int leg) const;
  /// World vertical and forward contact force on foot 0 (A) or 1 (B) [N].
  Eigen::Vector2d grf(int leg) const;

 private:
  Parameters p_;
  ModelOptions o_;
  double pitch_offset_ = 0;  ///< rig: radial distance of the pitch hinge from the yaw axis
};

}  // namespace baleka::sim
