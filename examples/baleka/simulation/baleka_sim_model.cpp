// SPDX-License-Identifier: MIT
// The MJCF of Baleka II generated from Parameters, and its MuJoCo wrapper (baleka_sim_mujoco.hpp).

#include <cmath>
#include <collo/error.hpp>
#include <cstring>
#include <memory>
#include <numbers>
#include <sstream>

#include "baleka_sim_mujoco.hpp"

namespace baleka::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFootRadius = 0.002;  ///< contact sphere at the foot point; the floor sits lower
/// Inertia of bodies the planar model gives none (the body only translates; the sole is a point):
/// MuJoCo needs a positive one, and 1e-12 kg m^2 is far below the links' 6e-4.
constexpr double kTinyInertia = 1e-12;

// Reference (qpos0) pose: upper links 40 deg either side of straight down, the leg closed. The
// closures' second anchors are computed by MuJoCo in this pose, so it must be closed exactly.
constexpr double kReferenceSpread = 0.7;

struct Xml {
  std::ostringstream s;
  Xml() { s.precision(15); }
  template <class T>
  Xml& operator<<(const T& v) {
    s << v;
    return *this;
  }
};

// MuJoCo's solimp for a constraint of impedance d at every violation: the share of the
// constraint's acceleration it enforces at once (1 - d is the soft part, its regulariser).
std::string impedance(double d) {
  std::ostringstream s;
  s.precision(15);
  s << d << ' ' << d << " 0.001";
  return s.str();
}

std::string vec3(double x, double y, double z) {
  std::ostringstream s;
  s.precision(15);
  s << x << ' ' << y << ' ' << z;
  return s.str();
}
// Collo's planar vector (X, Y) in MuJoCo's x-z plane.
std::string planar(double x, double y) { return vec3(x, 0, y); }
// A frame turned by collo angle a (counter-clockwise in X-Y = about MuJoCo's -y).
std::string turned(double a) {
  std::ostringstream s;
  s.precision(15);
  s << "0 -1 0 " << a;
  return s.str();
}

void link_inertial(Xml& x, const Link& link) {
  x << "<inertial pos=\"" << planar(-link.com_distance, 0) << "\" mass=\"" << link.mass
    << "\" diaginertia=\""
    << vec3(std::max(link.inertia, kTinyInertia), std::max(link.inertia, kTinyInertia),
            std::max(link.inertia, kTinyInertia))
    << "\"/>\n";
}

void leg(Xml& x, const Parameters& p, const ModelOptions& o, const char* name) {
  const double ul0 = kPi / 2 - kReferenceSpread, ur0 = kPi / 2 + kReferenceSpread;
  const auto [ll0, lr0] = close_leg(p, ul0, ur0);
  const std::string n = name;
  const double armature = p.rotor_reflected_inertia();
  // The motors' friction acts between stator (body) and rotor (the upper link): on the hip
  // hinge, as MuJoCo's dry friction (a constraint, so a joint under less torque sticks) and
  // its joint damping (implicit under Euler).
  std::ostringstream motor;
  motor.precision(15);
  if (o.motor_friction)
    motor << " frictionloss=\"" << o.motor_friction_scale * p.motor_coulomb_friction
          << "\" damping=\"" << o.motor_friction_scale * p.motor_viscous_friction
          << "\" solreffriction=\"" << o.closure_timeconst << " 1\" solimpfriction=\""
          << impedance(o.closure_impedance) << "\"";
  // Knee angles (Kinematics): left pi - (ll - ul), right pi + (lr - ur) - ankle_offset.
  const double left_lo = kPi - p.knee_max, left_hi = kPi - p.knee_min;
  const double right_lo = p.knee_min - kPi + p.ankle_offset,
               right_hi = p.knee_max - kPi + p.ankle_offset;
  const char* visual = "contype=\"0\" conaffinity=\"0\" group=\"1\"";
  // Left chain: UL at the left hip, LL to the ankle.
  x << "<body name=\"UL" << n << "\" pos=\"" << planar(-p.hip_half_spacing, -p.hip_drop)
    << "\" axisangle=\"" << turned(ul0) << "\">\n";
  x << "<joint name=\"UL" << n << "\" type=\"hinge\" axis=\"0 -1 0\" ref=\"" << ul0
    << "\" armature=\"" << armature << "\"" << motor.str() << "/>\n";
  link_inertial(x, p.upper);
  x << "<geom type=\"capsule\" size=\"0.008\" fromto=\"0 0 0 " << planar(-p.upper.length, 0)
    << "\" rgba=\"0.3 0.5 0.8 1\" " << visual << "/>\n";
  x << "<body name=\"LL" << n << "\" pos=\"" << planar(-p.upper.length, 0) << "\" axisangle=\""
    << turned(ll0 - ul0) << "\">\n";
  x << "<joint name=\"LL" << n << "\" type=\"hinge\" axis=\"0 -1 0\" ref=\"" << ll0 - ul0
    << "\" limited=\"true\" range=\"" << left_lo << ' ' << left_hi << "\"/>\n";
  link_inertial(x, p.lower_left);
  // The knee touches the ground when the robot rests folded (6.4).
  x << "<geom name=\"knee_left" << n << "\" type=\"sphere\" size=\"0.01\" contype=\"2\" "
    << "conaffinity=\"0\" condim=\"3\" friction=\"" << p.friction << " 0 0\"/>\n";
  x << "<geom type=\"capsule\" size=\"0.007\" fromto=\"0 0 0 " << planar(-p.lower_left.length, 0)
    << "\" rgba=\"0.3 0.5 0.8 1\" " << visual << "/>\n";
  x << "<site name=\"ankle_left" << n << "\" pos=\"" << planar(-p.lower_left.length, 0)
    << "\" size=\"0.006\"/>\n";
  x << "</body>\n</body>\n";
  // Right chain: UR at the right hip, LR with the ankle point and the rigid foot, the sole.
  const double ankle_x = -p.lower_right.length * std::cos(p.ankle_offset),
               ankle_y = p.lower_right.length * std::sin(p.ankle_offset);
  // The sole slides along the foot (B.26): direction foot_angle from LR, in LR's frame at angle
  // ankle_offset - foot_angle.
  const double beta = p.ankle_offset - p.foot_angle;
  const double fx = std::cos(beta), fy = std::sin(beta);
  x << "<body name=\"UR" << n << "\" pos=\"" << planar(p.hip_half_spacing, -p.hip_drop)
    << "\" axisangle=\"" << turned(ur0) << "\">\n";
  x << "<joint name=\"UR" << n << "\" type=\"hinge\" axis=\"0 -1 0\" ref=\"" << ur0
    << "\" armature=\"" << armature << "\"" << motor.str() << "/>\n";
  link_inertial(x, p.upper);
  x << "<geom type=\"capsule\" size=\"0.008\" fromto=\"0 0 0 " << planar(-p.upper.length, 0)
    << "\" rgba=\"0.8 0.4 0.3 1\" " << visual << "/>\n";
  x << "<body name=\"LR" << n << "\" pos=\"" << planar(-p.upper.length, 0) << "\" axisangle=\""
    << turned(lr0 - ur0) << "\">\n";
  x << "<joint name=\"LR" << n << "\" type=\"hinge\" axis=\"0 -1 0\" ref=\"" << lr0 - ur0
    << "\" limited=\"true\" range=\"" << right_lo << ' ' << right_hi << "\"/>\n";
  link_inertial(x, p.lower_right);
  x << "<geom name=\"knee_right" << n << "\" type=\"sphere\" size=\"0.01\" contype=\"2\" "
    << "conaffinity=\"0\" condim=\"3\" friction=\"" << p.friction << " 0 0\"/>\n";
  x << "<geom type=\"capsule\" size=\"0.007\" fromto=\"0 0 0 " << planar(ankle_x, ankle_y)
    << "\" rgba=\"0.8 0.4 0.3 1\" " << visual << "/>\n";
  x << "<geom type=\"capsule\" size=\"0.005\" fromto=\"" << planar(ankle_x, ankle_y) << ' '
    << planar(ankle_x + p.foot_length * fx, ankle_y + p.foot_length * fy)
    << "\" rgba=\"0.2 0.2 0.2 1\" " << visual << "/>\n";
  x << "<site name=\"ankle_right" << n << "\" pos=\"" << planar(ankle_x, ankle_y)
    << "\" size=\"0.006\"/>\n";
  x << "<body name=\"sole" << n << "\" pos=\""
    << planar(ankle_x + p.foot_length * fx, ankle_y + p.foot_length * fy) << "\">\n";
  x << "<joint name=\"D_" << n << "\" type=\"slide\" axis=\"" << planar(fx, fy) << "\" stiffness=\""
    << p.foot_stiffness << "\" damping=\"" << (o.sole_damping ? p.foot_damping : 0.0)
    << "\" limited=\"true\" range=\"" << -p.max_deflection << ' ' << p.max_deflection << "\"/>\n";
  x << "<inertial pos=\"0 0 0\" mass=\"" << std::max(p.sfoot_mass, 1e-9) << "\" diaginertia=\""
    << vec3(kTinyInertia, kTinyInertia, kTinyInertia) << "\"/>\n";
  x << "<geom name=\"foot" << n << "\" type=\"sphere\" size=\"" << kFootRadius
    << "\" contype=\"1\" conaffinity=\"0\" condim=\"3\" friction=\"" << p.friction
    << " 0 0\" solref=\"" << o.contact_timeconst << " 1\" solimp=\""
    << impedance(o.contact_impedance) << "\""
    << " rgba=\"0.1 0.1 0.1 1\"/>\n";
  x << "</body>\n</body>\n</body>\n";
}

}  // namespace

Variant parse_variant(const std::string& name) {
  if (name == "rig") return Variant::rig;
  if (name == "planar") return Variant::planar;
  COLLO_CHECK(false, "unknown variant '" << name << "' (expected rig or planar)");
  return Variant::rig;
}
const char* variant_name(Variant v) { return v == Variant::rig ? "rig" : "planar"; }

std::pair<double, double> close_leg(const Parameters& p, double ul, double ur, double near_ll) {
  // Knees relative to the body; the ankle is where circles of radii L_LL and L_LR about them
  // meet, the lower of the two points.
  const double klx = -p.hip_half_spacing - p.upper.length * std::cos(ul),
               kly = -p.upper.length * std::sin(ul);
  const double krx = p.hip_half_spacing - p.upper.length * std::cos(ur),
               kry = -p.upper.length * std::sin(ur);
  const double a = p.lower_left.length, b = p.lower_right.length;
  const double dx = krx - klx, dy = kry - kly, dist = std::hypot(dx, dy);
  COLLO_CHECK(dist < a + b && dist > std::abs(a - b),
              "the five-bar cannot close with upper links at " << ul << ", " << ur << " rad");
  const double along = (a * a - b * b + dist * dist) / (2 * dist);
  const double across = std::sqrt(a * a - along * along);
  const double ex = dx / dist, ey = dy / dist;
  double ax = klx + along * ex + across * ey, ay = kly + along * ey - across * ex;
  const double ax2 = klx + along * ex - across * ey, ay2 = kly + along * ey + across * ex;
  // A link of angle th runs along -(cos th, sin th) from its proximal joint.
  auto lower_left = [&](double x, double y) { return std::atan2(kly - y, klx - x); };
  if (std::isfinite(near_ll)) {
    // The branch whose LL angle is nearer the hint (the measured one).
    auto distance = [&](double a) { return std::abs(std::remainder(a - near_ll, 2 * kPi)); };
    if (distance(lower_left(ax2, ay2)) < distance(lower_left(ax, ay))) ax = ax2, ay = ay2;
  } else if (ay2 < ay) {
    ax = ax2, ay = ay2;
  }
  const double ll = lower_left(ax, ay);
  const double lr = std::atan2(kry - ay, krx - ax) + p.ankle_offset;
  if (std::isfinite(near_ll)) return {near_ll + std::remainder(ll - near_ll, 2 * kPi), lr};
  return {ll, lr};
}

std::string make_mjcf(const Parameters& p, const ModelOptions& o) {
  p.validate();
  COLLO_CHECK(std::isfinite(o.timestep) && o.timestep > 0 && o.timestep <= 1e-3,
              "timestep is " << o.timestep << " s (expected in (0, 0.001])");
  Xml x;
  x << "<mujoco model=\"baleka_" << variant_name(o.variant) << "\">\n";
  x << "<!-- Generated by collo's baleka simulate from baleka::Parameters. -->\n";
  x << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  // Euler integrates joint damping implicitly: the sole's D = 1e3 N s/m on 0.01 kg has a time
  // constant of 1e-5 s, far below any usable explicit step.
  x << "<option timestep=\"" << o.timestep << "\" integrator=\"Euler\" gravity=\""
    << vec3(0, 0, -p.gravity) << "\" cone=\"" << (o.elliptic_cone ? "elliptic" : "pyramidal")
    << "\">\n";
  x << "<flag" << (o.closures ? "" : " equality=\"disable\"")
    << (o.floor ? "" : " contact=\"disable\"") << "/>\n";
  x << "</option>\n";
  x << "<size njmax=\"200\" nconmax=\"20\"/>\n";
  x << "<visual><global offwidth=\"1280\" offheight=\"720\"/></visual>\n";
  x << "<default><joint limited=\"false\" solreflimit=\"0.004 1\"/>"
       "<equality solref=\""
    << o.closure_timeconst << " 1\" solimp=\"" << impedance(o.closure_impedance)
    << "\"/></default>\n";
  x << "<worldbody>\n";
  x << "<light pos=\"0 -2 3\" dir=\"0 1 -1\"/>\n";
  // The floor under the foot spheres' centres: contact starts when the foot point reaches y = 0.
  x << "<geom name=\"floor\" type=\"plane\" size=\"40 40 0.1\" pos=\"" << vec3(0, 0, -kFootRadius)
    << "\" contype=\"0\" conaffinity=\"3\" condim=\"3\" friction=\"" << p.friction
    << " 0 0\" solref=\"" << o.contact_timeconst << " 1\" solimp=\""
    << impedance(o.contact_impedance) << "\" rgba=\"0.8 0.8 0.8 1\"/>\n";
  const double body_inertia = kTinyInertia;
  if (o.variant == Variant::planar) {
    x << "<body name=\"body\" pos=\"0 0 0\">\n";
    x << "<joint name=\"x_b\" type=\"slide\" axis=\"1 0 0\"/>\n";
    x << "<joint name=\"y_b\" type=\"slide\" axis=\"0 0 1\"/>\n";
  } else {
    // The boom (appendix A): yaw about the vertical axis through the pivot at height y0, pitch
    // about a horizontal axis offset radially so that the body is Rx from the yaw axis at the
    // upright height, the body Ry from the pitch axis. Its CoM is boom_com_from_pivot along it.
    const double pitch0 = p.boom_upright_pitch();
    const double offset = p.boom_hinge_offset();
    x << "<body name=\"boom_yaw\" pos=\"" << vec3(0, p.boom_radius_x, p.boom_pivot_height)
      << "\">\n";
    x << "<joint name=\"boom_yaw\" type=\"hinge\" axis=\"0 0 1\"/>\n";
    x << "<inertial pos=\"0 0 0\" mass=\"1e-6\" diaginertia=\"1e-9 1e-9 1e-9\"/>\n";
    x << "<geom type=\"cylinder\" size=\"0.05 0.05\" "
      << "contype=\"0\" conaffinity=\"0\"/>\n";
    x << "<body name=\"boom\" pos=\"" << vec3(0, -offset, 0) << "\">\n";
    x << "<joint name=\"boom_pitch\" type=\"hinge\" axis=\"-1 0 0\"/>\n";
    const double along = 0.01 * p.boom_inertia + kTinyInertia;
    x << "<inertial pos=\"" << vec3(0, -p.boom_com_from_pivot, 0) << "\" mass=\""
      << std::max(p.boom_mass, 1e-9) << "\" diaginertia=\""
      << vec3(p.boom_inertia + kTinyInertia, along, p.boom_inertia + kTinyInertia) << "\"/>\n";
    x << "<geom type=\"capsule\" size=\"0.03\" fromto=\"0 0 0 " << vec3(0, -p.boom_radius_y, 0)
      << "\" rgba=\"0.2 0.2 0.2 1\" contype=\"0\" conaffinity=\"0\"/>\n";
    // The body bolted to the boom's tip, its plane vertical at the upright height.
    x << "<body name=\"body\" pos=\"" << vec3(0, -p.boom_radius_y, 0) << "\" axisangle=\"-1 0 0 "
      << -pitch0 << "\">\n";
  }
  x << "<inertial pos=\"0 0 0\" mass=\"" << p.body_mass << "\" diaginertia=\""
    << vec3(body_inertia, body_inertia, body_inertia) << "\"/>\n";
  x << "<geom type=\"box\" size=\"" << vec3(p.hip_half_spacing + 0.03, 0.04, 0.05)
    << "\" rgba=\"0.5 0.5 0.5 0.6\" contype=\"2\" conaffinity=\"0\" condim=\"3\"/>\n";
  leg(x, p, o, "A");
  leg(x, p, o, "B");
  x << "</body>\n";
  if (o.variant == Variant::rig) x << "</body>\n</body>\n";
  x << "</worldbody>\n";
  x << "<equality>\n";
  for (const char* n : {"A", "B"})
    x << "<connect name=\"closure" << n << "\" body1=\"LL" << n << "\" body2=\"LR" << n
      << "\" anchor=\"" << planar(-p.lower_left.length, 0) << "\"/>\n";
  if (o.foot_pins)
    for (const char* n : {"A", "B"})
      x << "<connect name=\"pin" << n << "\" body1=\"sole" << n
        << "\" anchor=\"0 0 0\" active=\"false\"/>\n";
  x << "</equality>\n<actuator>\n";
  for (const char* m : kMotorNames)
    x << "<motor name=\"" << m << "\" joint=\"" << m << "\" gear=\"1\" ctrllimited=\"true\" "
      << "ctrlrange=\"" << -p.torque_limit << ' ' << p.torque_limit << "\"/>\n";
  x << "</actuator>\n</mujoco>\n";
  return x.s.str();
}

Eigen::MatrixXd relative_to_absolute() {
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(12, 12);
  for (int base : {2, 7}) {
    T(base + 1, base) = 1;      // th_LL = q_UL + q_LL
    T(base + 3, base + 2) = 1;  // th_LR = q_UR + q_LR
  }
  return T;
}

Mujoco::Mujoco(const Parameters& p, const ModelOptions& o) : p_(p), o_(o) {
  const std::string xml = make_mjcf(p, o);
  // MuJoCo 2.2 loads XML only from a file name; a virtual file system holds the text.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "baleka.xml";
  COLLO_CHECK(mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) == 0,
              "MuJoCo: cannot create the model's virtual file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  COLLO_CHECK(m, "MuJoCo cannot load the generated model: " << error);
  d = mj_makeData(m);
  auto joint = [&](const std::string& n) {
    const int id = mj_name2id(m, mjOBJ_JOINT, n.c_str());
    COLLO_CHECK(id >= 0, "MuJoCo model has no joint " << n);
    return id;
  };
  const char* names[12] = {"x_b", "y_b", "ULA", "LLA", "URA", "LRA",
                           "D_A", "ULB", "LLB", "URB", "LRB", "D_B"};
  for (int i = 0; i < 12; ++i) {
    qpos_of[i] = dof_of[i] = -1;
    if (o.variant == Variant::rig && i < 2) continue;
    const int id = joint(names[i]);
    qpos_of[i] = m->jnt_qposadr[id];
    dof_of[i] = m->jnt_dofadr[id];
  }
  if (o.variant == Variant::rig) {
    yaw_qpos = m->jnt_qposadr[joint("boom_yaw")];
    yaw_dof = m->jnt_dofadr[joint("boom_yaw")];
    pitch_qpos = m->jnt_qposadr[joint("boom_pitch")];
    pitch_dof = m->jnt_dofadr[joint("boom_pitch")];
  }
  for (int i = 0; i < 4; ++i) actuator_of[i] = mj_name2id(m, mjOBJ_ACTUATOR, kMotorNames[i]);
  for (int leg = 0; leg < 2; ++leg) {
    const std::string n = leg ? "B" : "A";
    foot_geom[leg] = mj_name2id(m, mjOBJ_GEOM, ("foot" + n).c_str());
    ankle_site[leg][0] = mj_name2id(m, mjOBJ_SITE, ("ankle_left" + n).c_str());
    ankle_site[leg][1] = mj_name2id(m, mjOBJ_SITE, ("ankle_right" + n).c_str());
  }
  body_id = mj_name2id(m, mjOBJ_BODY, "body");
  pitch_offset_ = p.boom_hinge_offset();
  mj_forward(m, d);
}

Mujoco::~Mujoco() {
  if (d) mj_deleteData(d);
  if (m) mj_deleteModel(m);
}

void Mujoco::set_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd) {
  COLLO_CHECK(q.size() == 12 && qd.size() == 12,
              "state has size " << q.size() << " + " << qd.size() << " (expected 12 + 12)");
  for (int base : {2, 7}) {
    const int ul = base, ll = base + 1, ur = base + 2, lr = base + 3, dfl = base + 4;
    d->qpos[qpos_of[ul]] = q[ul];
    d->qpos[qpos_of[ll]] = q[ll] - q[ul];
    d->qpos[qpos_of[ur]] = q[ur];
    d->qpos[qpos_of[lr]] = q[lr] - q[ur];
    d->qpos[qpos_of[dfl]] = q[dfl];
    d->qvel[dof_of[ul]] = qd[ul];
    d->qvel[dof_of[ll]] = qd[ll] - qd[ul];
    d->qvel[dof_of[ur]] = qd[ur];
    d->qvel[dof_of[lr]] = qd[lr] - qd[ur];
    d->qvel[dof_of[dfl]] = qd[dfl];
  }
  if (o_.variant == Variant::planar) {
    for (int i : {0, 1}) d->qpos[qpos_of[i]] = q[i], d->qvel[dof_of[i]] = qd[i];
  } else {
    const double s = (q[1] - p_.boom_pivot_height) / p_.boom_radius_y;
    COLLO_CHECK(std::abs(s) < 1, "body height " << q[1] << " m is out of the boom's reach");
    const double pitch = std::asin(s);
    d->qpos[pitch_qpos] = pitch;
    d->qvel[pitch_dof] = qd[1] / (p_.boom_radius_y * std::cos(pitch));
    // The boom arc at the body's radius; the yaw turns the body forward (+x at yaw 0).
    // x_b is the boom's arc at Rx, as in collo's model.
    d->qpos[yaw_qpos] = q[0] / p_.boom_radius_x;
    d->qvel[yaw_dof] = qd[0] / p_.boom_radius_x;
  }
  mj_forward(m, d);
}

void Mujoco::get_state(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd) const {
  for (int base : {2, 7}) {
    const int ul = base, ll = base + 1, ur = base + 2, lr = base + 3, dfl = base + 4;
    q[ul] = d->qpos[qpos_of[ul]];
    q[ll] = d->qpos[qpos_of[ll]] + q[ul];
    q[ur] = d->qpos[qpos_of[ur]];
    q[lr] = d->qpos[qpos_of[lr]] + q[ur];
    q[dfl] = d->qpos[qpos_of[dfl]];
    qd[ul] = d->qvel[dof_of[ul]];
    qd[ll] = d->qvel[dof_of[ll]] + qd[ul];
    qd[ur] = d->qvel[dof_of[ur]];
    qd[lr] = d->qvel[dof_of[lr]] + qd[ur];
    qd[dfl] = d->qvel[dof_of[dfl]];
  }
  if (o_.variant == Variant::planar) {
    for (int i : {0, 1}) q[i] = d->qpos[qpos_of[i]], qd[i] = d->qvel[dof_of[i]];
  } else {
    const double pitch = d->qpos[pitch_qpos];
    q[0] = p_.boom_radius_x * d->qpos[yaw_qpos];
    qd[0] = p_.boom_radius_x * d->qvel[yaw_dof];
    q[1] = d->xpos[3 * body_id + 2];
    qd[1] = p_.boom_radius_y * std::cos(pitch) * d->qvel[pitch_dof];
  }
}

void Mujoco::pin_foot(int leg) {
  COLLO_CHECK(leg == 0 || leg == 1, "pin_foot(" << leg << ") (expected leg 0 or 1)");
  const char* name = leg == 0 ? "pinA" : "pinB";
  const int eq = mj_name2id(m, mjOBJ_EQUALITY, name);
  COLLO_CHECK(eq >= 0, "pin_foot: the model has no " << name << " (ModelOptions::foot_pins)");
  // A connect keeps body1's anchor at the world point eq_data[3..5]: the sole where it is now.
  const int sole = m->eq_obj1id[eq];
  for (int i = 0; i < 3; ++i) m->eq_data[mjNEQDATA * eq + 3 + i] = d->xpos[3 * sole + i];
  m->eq_active[eq] = 1;
  mj_forward(m, d);
}

double Mujoco::closure_error(int leg) const {
  const double* a = d->site_xpos + 3 * ankle_site[leg][0];
  const double* b = d->site_xpos + 3 * ankle_site[leg][1];
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

Eigen::Vector2d Mujoco::grf(int leg) const {
  // The forward direction is the body's x axis (the boom turns it on the rig).
  const double* R = d->xmat + 9 * body_id;
  const double forward[3] = {R[0], R[3], R[6]};
  Eigen::Vector2d out(0, 0);
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool g1 = c.geom1 == foot_geom[leg], g2 = c.geom2 == foot_geom[leg];
    if (!g1 && !g2) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    // f is in the contact frame (rows of c.frame: normal, tangents), acting on geom2.
    double w[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) w[k] += c.frame[3 * r + k] * f[r];
    const double sign = g2 ? 1.0 : -1.0;
    out[0] += sign * w[2];
    out[1] += sign * (w[0] * forward[0] + w[1] * forward[1] + w[2] * forward[2]);
  }
  return out;
}

}  // namespace baleka::sim
