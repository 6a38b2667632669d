// The built-in rigged humanoid of radar4d, written as people/humanoid.glb.
//
// What it is: the static mannequin of make_assets.cpp (mannequin_parts.hpp: 15 lofted closed
// parts, 9840 triangles) scaled from height 1 to the native height of 1.75 m (the simulator
// scales it by height_m / 1.75), skinned to a 19-joint skeleton, with eight action clips:
// stand, walk, run, crouch, lie, lie_prone, lie_side and climb.
//
// Frame: ROS REP 103 (x forward, y left, z up), metres; the glTF writer turns it into glTF's
// Y-up axes. In the bind pose (= "stand" at t = 0) the body faces +x, its left side is +y, the
// origin is the ground point under the pelvis, the soles are on z = 0 and the top of the head
// is at z = 1.75. Every clip is in place: the pelvis never travels forward (the scene's path
// moves the person), and every clip loops (its last key equals its first).
//
// Where the numbers come from:
//  - Segment lengths and landmark heights (shoulder, elbow, wrist, hip, knee, ankle, chin,
//    head top; shoulder, chest and hip breadths; foot length) are the k... constants of
//    mannequin_parts.hpp: fractions of body height from R. Drillis and R. Contini, "Body
//    Segment Parameters", NYU report 1166-03, 1966, as tabulated in D. A. Winter,
//    "Biomechanics and Motor Control of Human Movement", 4th ed., 2009, Figure 4.1. The limb
//    joints of the skeleton are exactly the mannequin's joint centres (limb_joints()).
//  - Joint centres that table does not give (lumbar spine, thoracolumbar "chest" joint, neck
//    base, skull base, sternoclavicular joints) are model choices (the h... constants below).
//  - Clips: the speeds and cycle times are the nominal ones of radar4d (walk 1.4 m/s at
//    111 steps/min, run 3 m/s with a 0.7 s stride, climb 1.2 s per cycle). Joint motion is a
//    model, shaped to typical adult kinematics, not fitted to a data set. As generated:
//    walk: stance 60 % of the stride, thigh +32 / -15 deg from the vertical, knee ~20 deg in
//    loading and up to 67 deg in swing, pelvis bounce 3.6 cm, pelvis rotation ±4 deg,
//    counter-phase arm swing ±22 deg with elbow flexion; run: stance 36 % with a flight
//    phase, knee up to 108 deg in swing, pelvis bounce 5.6 cm, elbows bent ~90 deg.
//    The legs are driven by the feet, not by angle tables: the stance foot rolls heel ->
//    flat -> toe about contact points that rest on the ground (so, relative to the pelvis, a
//    planted foot moves backward at exactly the clip's speed), the swing foot follows smooth
//    (C1) paths, and a two-bone IK turns the ankle targets into hip and knee rotations. The
//    same IK puts hands and feet on ladder rungs in "climb" and the feet flat on the ground
//    in "crouch". All other joints follow smooth periodic functions of the clip time
//    (low-order Fourier terms); everything is sampled to keys (>= 30 Hz, 60-100 Hz for the
//    gaits) and interpolated linearly (slerp) by the reader.
//
// Skinning: each mannequin part is bound rigidly to its bone, except within a few
// centimetres of a joint, where the weight ramps linearly from the parent bone to the child
// bone along the joint's axis (the same ramp for both parts meeting there, so parts that
// overlap at a joint stay together and knees and elbows do not crack). The torso part blends
// pelvis -> spine -> chest, and its shoulders partly follow the clavicles.
//
// The output is deterministic (no clocks, no randomness; fixed sampling; the glTF writer's
// fixed formatting).

#include "assets/tools/humanoid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "assets/tools/gltf_writer.hpp"
#include "assets/tools/mannequin_parts.hpp"

namespace assets {
namespace {

namespace mq = assets::mannequin;
using mq::Vec3;

constexpr double kPi = std::numbers::pi;
constexpr double kNativeHeight = 1.75;  // m; the mannequin has height 1

constexpr double deg(double degrees) { return degrees * kPi / 180.0; }
double clamp01(double x) { return std::clamp(x, 0.0, 1.0); }

// ---------------------------------------------------------------------------
// Rotations: unit quaternions (w, x, y, z), active, v' = q v q*
// ---------------------------------------------------------------------------

struct Quat {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

Quat operator*(Quat a, Quat b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat conjugate(Quat q) { return {q.w, -q.x, -q.y, -q.z}; }
double qdot(Quat a, Quat b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

Quat normalized(Quat q) {
  const double n = std::sqrt(qdot(q, q));
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Vec3 rotate(Quat q, Vec3 v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}

Quat axis_angle(Vec3 axis, double angle) {
  const Vec3 n = mq::normalized(axis);
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * n.x, s * n.y, s * n.z};
}

// Right-handed rotations about the model axes. With the body upright: rot_y(+) pitches the
// top forward (+z towards +x) and the feet backward; rot_x(+) raises the +y side; rot_z(+)
// turns +x towards +y (to the left).
Quat rot_x(double a) { return {std::cos(0.5 * a), std::sin(0.5 * a), 0.0, 0.0}; }
Quat rot_y(double a) { return {std::cos(0.5 * a), 0.0, std::sin(0.5 * a), 0.0}; }
Quat rot_z(double a) { return {std::cos(0.5 * a), 0.0, 0.0, std::sin(0.5 * a)}; }

// The rotation whose matrix has the columns c0, c1, c2 (an orthonormal right-handed basis).
Quat from_columns(Vec3 c0, Vec3 c1, Vec3 c2) {
  const double m00 = c0.x, m10 = c0.y, m20 = c0.z;
  const double m01 = c1.x, m11 = c1.y, m21 = c1.z;
  const double m02 = c2.x, m12 = c2.y, m22 = c2.z;
  const double trace = m00 + m11 + m22;
  Quat q;
  if (trace > 0.0) {
    const double s = 2.0 * std::sqrt(1.0 + trace);
    q = {0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s};
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m00 - m11 - m22);
    q = {(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s};
  } else if (m11 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m11 - m00 - m22);
    q = {(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m22 - m00 - m11);
    q = {(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s};
  }
  return normalized(q);
}

// (1 - t) a + t b on the short arc, renormalised.
Quat nlerp(Quat a, Quat b, double t) {
  if (qdot(a, b) < 0.0) b = {-b.w, -b.x, -b.y, -b.z};
  return normalized({(1 - t) * a.w + t * b.w, (1 - t) * a.x + t * b.x, (1 - t) * a.y + t * b.y,
                     (1 - t) * a.z + t * b.z});
}

// Cubic Hermite on [0, 1]: value p0 -> p1 with derivatives m0, m1 (per unit of u).
double hermite(double p0, double m0, double p1, double m1, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
}

// A C1 path on [0, 1] from p0 to p1 with end derivatives m0, m1 whose rate has a flat top:
// m0 -> m1 linearly plus the bump (7/6)(1 - (2u - 1)^6), which carries the rest of the
// distance (peak 7/6 of its mean, where a cubic Hermite's is 3/2).
double plateau(double p0, double m0, double p1, double m1, double u) {
  const double bump = 7.0 / 6.0 * (u - (std::pow(2.0 * u - 1.0, 7) + 1.0) / 14.0);  // 0 -> 1
  return p0 + m0 * u + 0.5 * (m1 - m0) * u * u + (p1 - p0 - 0.5 * (m0 + m1)) * bump;
}

// A C1 piecewise-cubic path through the keys (u_i, v_i), u_0 = 0 < ... < u_n = 1, with the
// given end derivatives and monotone (Fritsch-Carlson) derivatives at the inner keys.
double key_path(const std::vector<std::array<double, 2>>& keys, double m_start, double m_end, double u) {
  const size_t n = keys.size();
  std::vector<double> m(n, 0.0);
  m.front() = m_start;
  m.back() = m_end;
  for (size_t k = 1; k + 1 < n; ++k) {
    const double h0 = keys[k][0] - keys[k - 1][0], h1 = keys[k + 1][0] - keys[k][0];
    const double d0 = (keys[k][1] - keys[k - 1][1]) / h0, d1 = (keys[k + 1][1] - keys[k][1]) / h1;
    if (d0 * d1 <= 0.0) continue;
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    m[k] = (w0 + w1) / (w0 / d0 + w1 / d1);
  }
  size_t k = 0;
  while (k + 2 < n && u > keys[k + 1][0]) ++k;
  const double h = keys[k + 1][0] - keys[k][0];
  return hermite(keys[k][1], m[k] * h, keys[k + 1][1], m[k + 1] * h, (u - keys[k][0]) / h);
}

// ---------------------------------------------------------------------------
// Skeleton: joint names, hierarchy and bind positions
// ---------------------------------------------------------------------------

// Left and right joints are adjacent (left first), parents precede children.
enum Joint : int {
  kPelvis, kSpine, kChest, kNeck, kHead,
  kClavicleL, kClavicleR, kUpperArmL, kUpperArmR, kForearmL, kForearmR, kHandL, kHandR,
  kThighL, kThighR, kShankL, kShankR, kFootL, kFootR,
  kJointCount
};

constexpr std::array<const char*, kJointCount> kJointName = {
    "pelvis",      "spine",       "chest",     "neck",      "head",   "clavicle_l", "clavicle_r",
    "upper_arm_l", "upper_arm_r", "forearm_l", "forearm_r", "hand_l", "hand_r",     "thigh_l",
    "thigh_r",     "shank_l",     "shank_r",   "foot_l",    "foot_r"};

constexpr std::array<int, kJointCount> kParent = {
    -1,         kPelvis,    kSpine,     kChest,     kNeck,     kChest,    kChest,
    kClavicleL, kClavicleR, kUpperArmL, kUpperArmR, kForearmL, kForearmR, kPelvis,
    kPelvis,    kThighL,    kThighR,    kShankL,    kShankR};

// The joint of a left/right pair on one side (+1 left, -1 right).
int sided(int left_joint, double side) { return side > 0 ? left_joint : left_joint + 1; }

// Joint centres not in the Drillis & Contini table (fractions of H): model choices.
constexpr double hSpineZ = 0.600;        // lumbar joint (~L3/L4), between hip joints and waist
constexpr double hChestZ = 0.675;        // thoracolumbar joint: the rib cage turns above it
constexpr double hNeckX = -0.008;        // neck base (C7/T1) at shoulder height, behind the centre
constexpr double hHeadZ = mq::kChin + 0.020;  // skull base (atlanto-occipital), about mouth level
constexpr double hHeadX = -0.004;
constexpr double hClavicleX = 0.020;     // sternoclavicular joints, front of the chest
constexpr double hClavicleY = 0.012;
constexpr double hClavicleZ = mq::kShoulder - 0.012;

struct Skeleton {
  std::array<Vec3, kJointCount> bind;  // joint centres in the bind pose, model frame, metres
};

// Bind rotations are all identity: every joint frame is parallel to the model frame, so a
// joint's local rotation is expressed in REP 103 axes of the body in its bind pose.
Skeleton make_skeleton() {
  Skeleton s;
  const double H = kNativeHeight;
  s.bind[kPelvis] = H * Vec3{0.0, 0.0, mq::kHip};  // between the hip joint centres
  s.bind[kSpine] = H * Vec3{0.0, 0.0, hSpineZ};
  s.bind[kChest] = H * Vec3{0.0, 0.0, hChestZ};
  s.bind[kNeck] = H * Vec3{hNeckX, 0.0, mq::kShoulder};
  s.bind[kHead] = H * Vec3{hHeadX, 0.0, hHeadZ};
  for (const double side : {1.0, -1.0}) {
    const mq::LimbJoints j = mq::limb_joints(side);
    s.bind[sided(kClavicleL, side)] = H * Vec3{hClavicleX, side * hClavicleY, hClavicleZ};
    s.bind[sided(kUpperArmL, side)] = H * j.shoulder;
    s.bind[sided(kForearmL, side)] = H * j.elbow;
    s.bind[sided(kHandL, side)] = H * j.wrist;
    s.bind[sided(kThighL, side)] = H * j.hip;
    s.bind[sided(kShankL, side)] = H * j.knee;
    s.bind[sided(kFootL, side)] = H * j.ankle;
  }
  return s;
}

Vec3 bone_direction(const Skeleton& s, int joint, int child) {
  return mq::normalized(s.bind[child] - s.bind[joint]);
}

// Foot geometry relative to the ankle in the bind pose (from the mannequin's foot loft): the
// heel and toe points the foot rolls about, both on the ground.
struct FootGeometry {
  double ankle_z;  // ankle height above the sole
  Vec3 heel;       // heel contact point minus ankle
  Vec3 toe;        // toe contact point minus ankle
};

FootGeometry foot_geometry() {
  const double H = kNativeHeight;
  const double ankle_z = H * mq::kAnkle;
  // The heel is gHeelBehindAnkle behind the ankle, the toe tip 0.77 L ahead of it; the flat
  // sole ends 0.86 L from the heel, and the foot rolls about a point on the rounded toe cap.
  return {ankle_z, {-0.8 * H * mq::gHeelBehindAnkle, 0.0, -ankle_z},
          {H * (0.96 * mq::kFootLength - mq::gHeelBehindAnkle), 0.0, -ankle_z}};
}

// ---------------------------------------------------------------------------
// Poses and forward kinematics
// ---------------------------------------------------------------------------

struct Pose {
  Vec3 root;                               // pelvis position (its node translation)
  std::array<Quat, kJointCount> local{};   // local rotations (the pelvis's is global)
};

struct Frames {
  std::array<Vec3, kJointCount> position;  // joint centres, model frame
  std::array<Quat, kJointCount> rotation;  // global rotations
};

Pose bind_pose(const Skeleton& s) {
  Pose p;
  p.root = s.bind[kPelvis];
  return p;
}

Frames forward_kinematics(const Skeleton& s, const Pose& pose) {
  Frames f;
  for (int j = 0; j < kJointCount; ++j) {
    const int parent = kParent[j];
    if (parent < 0) {
      f.position[j] = pose.root;
      f.rotation[j] = pose.local[j];
    } else {
      f.position[j] = f.position[parent] + rotate(f.rotation[parent], s.bind[j] - s.bind[parent]);
      f.rotation[j] = f.rotation[parent] * pose.local[j];
    }
  }
  return f;
}

// Sets a joint's local rotation so that its global rotation becomes `global`.
void set_global_rotation(const Skeleton& s, Pose& pose, int joint, Quat global) {
  const Frames f = forward_kinematics(s, pose);
  pose.local[joint] = conjugate(f.rotation[kParent[joint]]) * global;
}

// Targets the IK could not reach (farther than the straight limb), for a warning.
int g_ik_misses = 0;

// Two-bone IK for root -> mid -> end (thigh/shank/foot or upper arm/forearm/hand): sets the
// local rotations of root and mid so that the end joint lands on `target` (model frame).
// `hinge` (bind frame) is the mid joint's flexion axis (positive angle = flexion); `pole`
// (model frame) is the direction the mid joint (knee, elbow) should point away from the
// root-target line. The mid joint's local rotation is a pure hinge rotation.
void solve_limb(const Skeleton& s, Pose& pose, int root, Vec3 hinge, Vec3 target, Vec3 pole) {
  const int mid = root + 2, end = root + 4;  // see the Joint enum
  const Vec3 a = s.bind[mid] - s.bind[root];
  const Vec3 b = s.bind[end] - s.bind[mid];
  const Vec3 h = mq::normalized(hinge);
  const Frames f = forward_kinematics(s, pose);
  const Vec3 d = target - f.position[root];
  // |a + R_h(theta) b|^2 = |a|^2 + |b|^2 + 2 (a.h)(b.h) + 2 (C cos theta + S sin theta)
  const double ah = dot(a, h), bh = dot(b, h);
  const double C = dot(a, b) - ah * bh;
  const double S = dot(a, cross(h, b));
  const double K = 0.5 * (dot(d, d) - dot(a, a) - dot(b, b) - 2.0 * ah * bh);
  const double R = std::hypot(C, S);
  double c = K / R;
  if (c > 1.0 + 1e-9) ++g_ik_misses;
  c = std::clamp(c, -1.0, 1.0);
  const double theta = std::atan2(S, C) + std::acos(c);  // the flexed branch
  const Quat bend = axis_angle(h, theta);
  const Vec3 reach = a + rotate(bend, b);
  // Frame of the bent limb in bind axes (reach, hinge, bend direction) onto the wanted one.
  const Vec3 e1 = mq::normalized(reach);
  const Vec3 e2 = mq::normalized(h - dot(h, e1) * e1);
  const Vec3 e3 = cross(e1, e2);
  const Vec3 f1 = mq::normalized(d);
  const Vec3 f3 = mq::normalized(pole - dot(pole, f1) * f1);
  const Vec3 f2 = cross(f3, f1);
  // R maps e_i to f_i: R = sum f_i e_i^T; its columns are R applied to the unit axes.
  auto apply = [&](Vec3 v) { return dot(e1, v) * f1 + dot(e2, v) * f2 + dot(e3, v) * f3; };
  const Quat global = from_columns(apply({1, 0, 0}), apply({0, 1, 0}), apply({0, 0, 1}));
  pose.local[root] = conjugate(f.rotation[kParent[root]]) * global;
  pose.local[mid] = bend;
}

// Flexion axes in the bind frame: the knee flexes about +y (shank swings back), the elbow
// about -y made perpendicular to the upper arm (forearm swings forward).
Vec3 knee_hinge() { return {0.0, 1.0, 0.0}; }

Vec3 elbow_hinge(const Skeleton& s, double side) {
  const Vec3 arm = bone_direction(s, sided(kUpperArmL, side), sided(kForearmL, side));
  const Vec3 y{0.0, 1.0, 0.0};
  return -1.0 * mq::normalized(y - dot(y, arm) * arm);
}

// Elbow flexion as a local rotation of the forearm.
Quat elbow_flexion(const Skeleton& s, double side, double angle) {
  return axis_angle(elbow_hinge(s, side), angle);
}

// Shoulder: flexion (arm forward, +), abduction (arm away from the body, +), about the bind axes.
Quat shoulder(double side, double flexion, double abduction) {
  return rot_y(-flexion) * rot_x(side * abduction);
}

// Hip as FK (for the lying poses): flexion (thigh forward, +), abduction (+, away from the midline).
Quat hip(double side, double flexion, double abduction) { return rot_x(side * abduction) * rot_y(-flexion); }

// Breathing: the rib cage extends slightly and the clavicles rise on inhaling (period 4 s).
constexpr double kBreathPeriod = 4.0;
void breathe(Pose& pose, double t, double scale) {
  const double b = std::sin(2.0 * kPi * t / kBreathPeriod);
  pose.local[kChest] = pose.local[kChest] * rot_y(-deg(0.8) * scale * b);
  pose.local[kSpine] = pose.local[kSpine] * rot_y(-deg(0.3) * scale * b);
  for (const double side : {1.0, -1.0}) {
    Quat& clavicle = pose.local[sided(kClavicleL, side)];
    clavicle = clavicle * rot_x(side * deg(0.6) * scale * b);
  }
}

// ---------------------------------------------------------------------------
// Gait (walk, run): feet on the ground, leg IK, periodic trunk and arms
// ---------------------------------------------------------------------------

struct Gait {
  double cycle_s;       // stride time: left contact to left contact
  double speed;         // m/s the clip is made for (a planted foot moves back at this speed)
  double stance;        // stance phase, fraction of the cycle (left foot: [0, stance))
  double foot_flat;     // end of the heel rocker, fraction of the cycle
  double heel_off;      // start of the toe rocker, fraction of the cycle
  double strike_pitch;  // foot pitch at contact (negative: toes up), rad
  double off_pitch;     // foot pitch at toe-off (positive: heel up), rad
  double centre_x;      // flat-foot ankle x at mid-stance, relative to the pelvis origin
  double ankle_y;       // |y| of the ankle path (half the step width)
  std::vector<std::array<double, 2>> swing_z;      // inner keys of the swing ankle height: (u, z)
  std::vector<std::array<double, 2>> swing_pitch;  // inner keys of the swing foot pitch: (u, rad)
  double pelvis_z;      // mean pelvis height
  double bounce;        // vertical amplitude of the pelvis (twice per stride)
  double low_phase;     // cycle fraction where the pelvis is lowest (and half a cycle later)
  double sway;          // lateral amplitude of the pelvis, towards the stance leg
  double yaw;           // pelvis rotation amplitude (leading hip forward)
  double roll;          // pelvis obliquity amplitude (swing side drops)
  double tilt;          // forward tilt of the pelvis
  double lean;          // extra forward lean of the trunk (spine + chest)
  double arm_swing;     // shoulder flexion amplitude
  double arm_bias;      // mean shoulder flexion
  double arm_abduction;
  double elbow;         // elbow flexion with the arm back
  double elbow_swing;   // extra elbow flexion with the arm forward
};

struct FootState {
  Vec3 ankle;    // ankle target, model frame
  double pitch;  // foot pitch about y (positive: toes down)
};

// Stance: tau in [0, stance * cycle]. The foot rests on the ground (its contact point moves
// back at exactly `speed` relative to the pelvis): heel rocker, flat foot, toe rocker.
FootState stance_foot(const Gait& g, const FootGeometry& fg, double side, double tau) {
  const double T = g.cycle_s;
  const double t_flat = g.foot_flat * T, t_off = g.heel_off * T, t_toe = g.stance * T;
  const Vec3 flat{g.centre_x + g.speed * (0.5 * t_toe - tau), side * g.ankle_y, fg.ankle_z};
  if (tau < t_flat) {
    const double u = tau / t_flat;
    const double pitch = g.strike_pitch * (1.0 - u * u * (3.0 - 2.0 * u));
    const Vec3 pivot = flat + fg.heel;
    return {pivot + rotate(rot_y(pitch), -1.0 * fg.heel), pitch};
  }
  if (tau <= t_off) return {flat, 0.0};
  const double u = (tau - t_off) / (t_toe - t_off);
  const double pitch = g.off_pitch * u * u;
  const Vec3 pivot = flat + fg.toe;
  return {pivot + rotate(rot_y(pitch), -1.0 * fg.toe), pitch};
}

// The foot of one side at clip time t (the right foot is half a cycle behind the left).
FootState gait_foot(const Gait& g, const FootGeometry& fg, double side, double t) {
  const double T = g.cycle_s;
  double tau = std::fmod(t + (side > 0 ? 0.0 : 0.5 * T), T);
  if (tau < 0) tau += T;
  const double t_toe = g.stance * T;
  if (tau < t_toe) return stance_foot(g, fg, side, tau);
  // Swing, from toe-off to the next contact: C1 paths that continue the stance motion at both
  // ends; x with a flat-topped speed, the height and the pitch through the gait's keys.
  constexpr double eps = 1e-6;
  const FootState a = stance_foot(g, fg, side, t_toe);
  const FootState a0 = stance_foot(g, fg, side, t_toe - eps);
  const FootState b = stance_foot(g, fg, side, 0.0);
  const FootState b1 = stance_foot(g, fg, side, eps);
  const double span = T - t_toe;
  const double u = (tau - t_toe) / span;
  const double k = span / eps;  // derivative per unit of u from the finite differences
  FootState s;
  s.ankle.x = plateau(a.ankle.x, k * (a.ankle.x - a0.ankle.x), b.ankle.x, k * (b1.ankle.x - b.ankle.x),
                      u);
  s.ankle.y = side * g.ankle_y;
  std::vector<std::array<double, 2>> z_keys = {{0.0, a.ankle.z}};
  z_keys.insert(z_keys.end(), g.swing_z.begin(), g.swing_z.end());
  z_keys.push_back({1.0, b.ankle.z});
  s.ankle.z = key_path(z_keys, k * (a.ankle.z - a0.ankle.z), k * (b1.ankle.z - b.ankle.z), u);
  std::vector<std::array<double, 2>> pitch_keys = {{0.0, a.pitch}};
  pitch_keys.insert(pitch_keys.end(), g.swing_pitch.begin(), g.swing_pitch.end());
  pitch_keys.push_back({1.0, b.pitch});
  s.pitch = key_path(pitch_keys, k * (a.pitch - a0.pitch), k * (b1.pitch - b.pitch), u);
  return s;
}

// Head held level: the neck takes half of the turn between the chest and the head.
void level_head(const Skeleton& s, Pose& pose, Quat head_global) {
  const Frames f = forward_kinematics(s, pose);
  const Quat neck_global = nlerp(f.rotation[kChest], head_global, 0.5);
  pose.local[kNeck] = conjugate(f.rotation[kChest]) * neck_global;
  pose.local[kHead] = conjugate(neck_global) * head_global;
}

// Feet placed with the leg IK (knees forward, slightly out) and oriented by their pitch.
void place_foot(const Skeleton& s, Pose& pose, double side, const FootState& foot, Vec3 knee_pole) {
  solve_limb(s, pose, sided(kThighL, side), knee_hinge(), foot.ankle, knee_pole);
  set_global_rotation(s, pose, sided(kFootL, side), rot_y(foot.pitch));
}

Pose gait_pose(const Skeleton& s, const Gait& g, double t) {
  const FootGeometry fg = foot_geometry();
  const double phase = t / g.cycle_s;
  const double w = 2.0 * kPi * phase;
  const double mid_stance = 0.5 * g.stance;  // left mid-stance; right half a cycle later
  Pose pose = bind_pose(s);
  const double yaw = -g.yaw * std::cos(w);  // left hip forward at left contact
  const double roll = g.roll * std::cos(w - 2.0 * kPi * mid_stance);
  pose.root = {0.0, g.sway * std::cos(w - 2.0 * kPi * mid_stance),
               g.pelvis_z - g.bounce * std::cos(2.0 * w - 4.0 * kPi * g.low_phase)};
  pose.local[kPelvis] = rot_z(yaw) * rot_x(roll) * rot_y(g.tilt + deg(1.0) * std::cos(2.0 * w));
  // Trunk: counter-rotates the pelvis (shoulders turn against the hips), stays upright.
  pose.local[kSpine] = rot_y(0.5 * g.lean) * rot_x(-0.6 * roll) * rot_z(-0.7 * yaw);
  pose.local[kChest] = rot_y(0.5 * g.lean - 0.5 * g.tilt) * rot_x(-0.4 * roll) * rot_z(-0.9 * yaw);
  level_head(s, pose, rot_y(deg(2.0)));
  for (const double side : {1.0, -1.0}) {
    // Arms swing against the legs of their side: the left arm is forward at right contact.
    const double swing = -side * std::cos(w);
    const double forward = 0.5 + 0.5 * swing;
    pose.local[sided(kUpperArmL, side)] = shoulder(side, g.arm_bias + g.arm_swing * swing, g.arm_abduction);
    pose.local[sided(kForearmL, side)] = elbow_flexion(s, side, g.elbow + g.elbow_swing * forward);
    pose.local[sided(kHandL, side)] = rot_y(-deg(5.0) * forward);
    place_foot(s, pose, side, gait_foot(g, fg, side, t), {1.0, side * 0.08, 0.0});
  }
  return pose;
}

Gait walk_gait() {
  Gait g;
  g.cycle_s = 1.08;  // 111 steps/min
  g.speed = 1.4;     // stride 1.512 m
  g.stance = 0.60;
  g.foot_flat = 0.10;
  g.heel_off = 0.30;
  g.strike_pitch = -deg(20.0);
  g.off_pitch = deg(55.0);
  g.centre_x = -0.13;
  g.ankle_y = 0.06;
  g.swing_z = {{0.30, 0.215}, {0.72, 0.095}};
  g.swing_pitch = {{0.30, deg(38.0)}, {0.60, deg(8.0)}, {0.85, -deg(15.0)}};
  g.pelvis_z = 0.896;
  g.bounce = 0.018;
  g.low_phase = 0.0;
  g.sway = 0.02;
  g.yaw = deg(4.0);
  g.roll = deg(3.0);
  g.tilt = deg(1.5);
  g.lean = deg(3.0);
  g.arm_swing = deg(22.0);
  g.arm_bias = deg(2.0);
  g.arm_abduction = deg(3.0);
  g.elbow = deg(12.0);
  g.elbow_swing = deg(22.0);
  return g;
}

Gait run_gait() {
  Gait g;
  g.cycle_s = 0.70;  // 171 steps/min
  g.speed = 3.0;     // stride 2.1 m
  g.stance = 0.36;
  g.foot_flat = 0.04;
  g.heel_off = 0.17;
  g.strike_pitch = -deg(10.0);
  g.off_pitch = deg(45.0);
  g.centre_x = -0.145;
  g.ankle_y = 0.05;
  g.swing_z = {{0.30, 0.38}, {0.55, 0.22}, {0.80, 0.12}};
  g.swing_pitch = {{0.30, deg(45.0)}, {0.55, deg(30.0)}, {0.80, deg(5.0)}};
  g.pelvis_z = 0.872;
  g.bounce = 0.028;
  g.low_phase = 0.18;
  g.sway = 0.01;
  g.yaw = deg(6.0);
  g.roll = deg(4.0);
  g.tilt = deg(6.0);
  g.lean = deg(4.0);
  g.arm_swing = deg(32.0);
  g.arm_bias = deg(5.0);
  g.arm_abduction = deg(8.0);
  g.elbow = deg(75.0);
  g.elbow_swing = deg(25.0);
  return g;
}

// ---------------------------------------------------------------------------
// The other clips
// ---------------------------------------------------------------------------

// Standing idle: breathing and a slow sway of the body over the feet; t = 0 is the bind pose.
Pose stand_pose(const Skeleton& s, double t) {
  Pose pose = bind_pose(s);
  const double w = 2.0 * kPi * t / 4.0;
  const double dy = 0.006 * std::sin(w), dx = 0.002 * std::sin(2.0 * w);
  pose.root = pose.root + Vec3{dx, dy, 0.0};
  // Straight legs lean with the pelvis so that the feet stay put, the feet stay level.
  for (const double side : {1.0, -1.0}) {
    const double leg = s.bind[kPelvis].z - s.bind[sided(kFootL, side)].z;
    const Quat lean = rot_x(-std::asin(dy / leg)) * rot_y(std::asin(dx / leg));
    pose.local[sided(kThighL, side)] = lean;
    pose.local[sided(kFootL, side)] = conjugate(lean);
  }
  pose.local[kSpine] = rot_x(deg(0.3) * std::sin(w));
  pose.local[kNeck] = rot_x(-deg(0.3) * std::sin(w));
  pose.local[kUpperArmL] = rot_y(-deg(0.4) * std::sin(w));
  pose.local[kUpperArmR] = rot_y(deg(0.3) * std::sin(w));
  breathe(pose, t, 1.0);
  return pose;
}

// Crouch: knees ~110 deg, pelvis at 0.56 m, trunk leaning forward, arms forward.
Pose crouch_pose(const Skeleton& s, double t) {
  const FootGeometry fg = foot_geometry();
  Pose pose = bind_pose(s);
  pose.root = {0.0, 0.0, 0.56};
  pose.local[kPelvis] = rot_y(deg(28.0));
  pose.local[kSpine] = rot_y(deg(10.0));
  pose.local[kChest] = rot_y(deg(6.0));
  level_head(s, pose, rot_y(deg(5.0)));
  for (const double side : {1.0, -1.0}) {
    pose.local[sided(kClavicleL, side)] = rot_z(side * deg(8.0));  // shoulders forward
    pose.local[sided(kUpperArmL, side)] = shoulder(side, deg(80.0), deg(8.0));
    pose.local[sided(kForearmL, side)] = elbow_flexion(s, side, deg(40.0));
    place_foot(s, pose, side, {{0.14, side * 0.12, fg.ankle_z}, 0.0}, {1.0, side * 0.5, 0.0});
  }
  breathe(pose, t, 1.5);
  return pose;
}

// Lying clips: the body's long axis along x with the head towards +x; the pelvis is over the
// origin and is lowered later so that the lowest vertex touches z = 0.
const Quat kSupine = rot_z(kPi) * rot_y(-0.5 * kPi);  // head +x, face up (left side at -y)
const Quat kProne = rot_y(0.5 * kPi);                 // head +x, face down (left side at +y)

Pose lie_pose(const Skeleton& s, double t) {
  Pose pose = bind_pose(s);
  pose.root = {0.0, 0.0, 0.0};
  pose.local[kPelvis] = kSupine;
  pose.local[kNeck] = rot_y(-deg(5.0));
  // Arms and legs sink back onto the ground beside and below the trunk.
  for (const double side : {1.0, -1.0}) {
    pose.local[sided(kUpperArmL, side)] = shoulder(side, -deg(11.0), deg(8.0));
    pose.local[sided(kForearmL, side)] = elbow_flexion(s, side, deg(3.0));
    pose.local[sided(kThighL, side)] = hip(side, -deg(1.5), deg(4.0));
    pose.local[sided(kShankL, side)] = rot_y(deg(6.0));
    pose.local[sided(kFootL, side)] = rot_y(deg(35.0)) * rot_z(side * deg(15.0));  // relaxed, toes out
  }
  breathe(pose, t, 1.0);
  return pose;
}

Pose lie_prone_pose(const Skeleton& s, double t) {
  Pose pose = bind_pose(s);
  pose.root = {0.0, 0.0, 0.0};
  pose.local[kPelvis] = kProne;
  // Head turned to the left, cheek down.
  pose.local[kNeck] = rot_z(deg(40.0)) * rot_y(deg(15.0));
  pose.local[kHead] = rot_z(deg(40.0)) * rot_y(deg(10.0));
  for (const double side : {1.0, -1.0}) {
    pose.local[sided(kUpperArmL, side)] = shoulder(side, deg(1.0), deg(12.0));
    pose.local[sided(kForearmL, side)] = elbow_flexion(s, side, deg(8.0));
    pose.local[sided(kThighL, side)] = hip(side, deg(4.0), deg(5.0));
    pose.local[sided(kShankL, side)] = rot_y(deg(0.5));
    pose.local[sided(kFootL, side)] = rot_y(deg(75.0));  // top of the foot towards the ground
  }
  breathe(pose, t, 1.0);
  return pose;
}

// On the left side in a recovery position, semi-prone (rolled 45 deg from side-lying towards
// the front, which keeps the shoulders low): the lower (left) arm stretched above the head
// under it, the upper (right) arm forward to the ground with the hand by the face, the upper
// (right) leg with hip and knee bent, the knee on the ground in front of the lower leg.
Pose lie_side_pose(const Skeleton& s, double t) {
  Pose pose = bind_pose(s);
  pose.root = {0.0, 0.0, 0.0};
  pose.local[kPelvis] = rot_x(deg(135.0)) * kSupine;
  pose.local[kNeck] = rot_x(-deg(10.0));
  pose.local[kHead] = rot_x(-deg(10.0)) * rot_y(-deg(10.0));
  pose.local[kClavicleL] = rot_x(deg(20.0));
  pose.local[kUpperArmL] = shoulder(1.0, deg(168.0), 0.0);
  pose.local[kForearmL] = elbow_flexion(s, 1.0, deg(10.0));
  pose.local[kUpperArmR] = shoulder(-1.0, deg(90.0), 0.0);
  pose.local[kForearmR] = elbow_flexion(s, -1.0, deg(90.0));
  pose.local[kThighL] = hip(1.0, deg(5.0), 0.0);
  pose.local[kShankL] = rot_y(deg(10.0));
  pose.local[kFootL] = rot_y(deg(30.0));
  pose.local[kThighR] = rot_z(-deg(25.0)) * hip(-1.0, deg(90.0), 0.0);
  pose.local[kShankR] = rot_y(deg(90.0));
  pose.local[kFootR] = rot_y(deg(30.0));
  breathe(pose, t, 1.0);
  return pose;
}

// Ladder climbing in place, facing +x: the right hand and left foot move up together, then
// the left hand and right foot. A gripping hand or planted foot moves down relative to the
// pelvis at the climbing speed (so the scene's path can carry the body up the ladder).
constexpr double kClimbCycle = 1.2;
constexpr double kClimbMove = 0.4;    // fraction of the cycle a limb is off its rung
constexpr double kClimbRange = 0.30;  // relative travel of each hand and foot per cycle
// Nominal climbing speed: kClimbRange / ((1 - kClimbMove) * kClimbCycle) = 0.42 m/s.

struct ClimbLimb {
  double height;  // above the lowest point of the limb's travel
  double out;     // 0..1, away from the ladder while moving
};

ClimbLimb climb_limb(double phase, double start) {
  double u = phase - start;
  u -= std::floor(u);
  if (u < kClimbMove) {
    const double w = u / kClimbMove;
    const double slope = -kClimbRange * kClimbMove / (1.0 - kClimbMove);  // matches the grip phase
    return {hermite(0.0, slope, kClimbRange, slope, w), std::pow(std::sin(kPi * w), 2)};
  }
  const double w = (u - kClimbMove) / (1.0 - kClimbMove);
  return {kClimbRange * (1.0 - w), 0.0};
}

Pose climb_pose(const Skeleton& s, double t) {
  const double phase = t / kClimbCycle;
  const double w = 2.0 * kPi * phase;
  Pose pose = bind_pose(s);
  // The left leg steps first (with the right hand): its hip rises and comes forward.
  const double lift = std::cos(w - 2.0 * kPi * 0.2);
  pose.root = {0.0, 0.012 * std::cos(w - 2.0 * kPi * 0.7), 0.86};
  pose.local[kPelvis] = rot_z(-deg(4.0) * lift) * rot_x(deg(4.0) * lift) * rot_y(deg(6.0));
  pose.local[kSpine] = rot_x(-deg(2.5) * lift) * rot_z(deg(3.0) * lift) * rot_y(deg(2.0));
  pose.local[kChest] = rot_x(-deg(1.5) * lift) * rot_z(deg(3.0) * lift) * rot_y(-deg(2.0));
  level_head(s, pose, rot_y(-deg(18.0)) * rot_z(deg(3.0) * lift));  // looking up the ladder
  for (const double side : {1.0, -1.0}) {
    const ClimbLimb hand = climb_limb(phase, side > 0 ? 0.5 : 0.0);
    const ClimbLimb foot = climb_limb(phase, side > 0 ? 0.0 : 0.5);
    pose.local[sided(kClavicleL, side)] = rot_x(side * deg(8.0) * (hand.height / kClimbRange));
    const Vec3 wrist{0.28 - 0.07 * hand.out, side * 0.19, 1.62 + hand.height};
    solve_limb(s, pose, sided(kUpperArmL, side), elbow_hinge(s, side), wrist, {-0.3, side * 1.0, -0.6});
    set_global_rotation(s, pose, sided(kHandL, side), rot_y(-deg(35.0)));
    // The ball of the foot on the rung, heel a little down; toes up while stepping.
    const FootState ankle{{0.17 - 0.10 * foot.out, side * 0.10, 0.12 + foot.height + 0.03 * foot.out},
                          deg(15.0) - deg(10.0) * foot.out};
    place_foot(s, pose, side, ankle, {1.0, side * 0.35, 0.0});
  }
  return pose;
}

// ---------------------------------------------------------------------------
// The skinned mesh
// ---------------------------------------------------------------------------

struct Influence {
  int joint;
  double weight;
};

struct SkinnedMesh {
  std::vector<Vec3> positions;  // bind pose, model frame, metres
  std::vector<Vec3> normals;
  std::vector<std::array<std::uint16_t, 4>> joints;
  std::vector<std::array<double, 4>> weights;
  std::array<std::vector<std::array<std::uint32_t, 3>>, 2> triangles;  // per material
  std::array<std::vector<std::uint32_t>, 2> vertices;                  // per material
};

constexpr int kSkin = 0;
constexpr int kClothing = 1;

// The linear ramp at the joint between bone j and its parent: axis from the parent's side
// to j's side, half width (m). Zero width: no blending (rigid).
struct Blend {
  Vec3 axis;
  double half_width = 0.0;
};

std::array<Blend, kJointCount> joint_blends(const Skeleton& s) {
  std::array<Blend, kJointCount> b{};
  const Vec3 up{0.0, 0.0, 1.0};
  b[kSpine] = {up, 0.04};
  b[kChest] = {up, 0.04};
  b[kNeck] = {up, 0.03};
  b[kHead] = {up, 0.03};
  for (const double side : {1.0, -1.0}) {
    const int ua = sided(kUpperArmL, side), fa = sided(kForearmL, side), ha = sided(kHandL, side);
    const int th = sided(kThighL, side), sh = sided(kShankL, side), ft = sided(kFootL, side);
    const Vec3 upper = bone_direction(s, ua, fa), fore = bone_direction(s, fa, ha);
    const Vec3 thigh = bone_direction(s, th, sh), shank = bone_direction(s, sh, ft);
    b[ua] = {upper, 0.025};                        // shoulder: a ball joint, narrow ramp
    b[fa] = {mq::normalized(upper + fore), 0.04};  // elbow
    b[ha] = {fore, 0.03};                          // wrist
    b[th] = {thigh, 0.03};                         // hip
    b[sh] = {mq::normalized(thigh + shank), 0.04};  // knee
    b[ft] = {shank, 0.03};                         // ankle
  }
  return b;
}

// 0 on the parent's side of the joint, 1 on the child's.
double ramp(const Skeleton& s, const Blend& blend, int joint, Vec3 p) {
  return clamp01(0.5 + dot(p - s.bind[joint], blend.axis) / (2.0 * blend.half_width));
}

int part_bone(const std::string& name) {
  static const std::vector<std::pair<std::string, int>> bones = {
      {"head", kHead},          {"neck", kNeck},           {"torso", kSpine},
      {"upper_arm_left", kUpperArmL}, {"upper_arm_right", kUpperArmR}, {"forearm_left", kForearmL},
      {"forearm_right", kForearmR},   {"hand_left", kHandL},           {"hand_right", kHandR},
      {"thigh_left", kThighL},        {"thigh_right", kThighR},        {"shank_left", kShankL},
      {"shank_right", kShankR},       {"foot_left", kFootL},           {"foot_right", kFootR}};
  for (const auto& [part, bone] : bones) {
    if (part == name) return bone;
  }
  throw std::runtime_error("humanoid: no bone for mannequin part " + name);
}

// Weights of a vertex of a part bound to `bone`: rigid, blended at the bone's own joint
// (with its parent) and at its children's joints; torso shoulders partly on the clavicles.
std::vector<Influence> skin_weights(const Skeleton& s, const std::array<Blend, kJointCount>& blends, int bone,
                                    Vec3 p) {
  std::array<double, kJointCount> w{};
  w[bone] = 1.0;
  if (blends[bone].half_width > 0.0) {
    const double f = ramp(s, blends[bone], bone, p);
    w[kParent[bone]] += 1.0 - f;
    w[bone] = f;
  }
  for (int c = 0; c < kJointCount; ++c) {
    if (kParent[c] != bone || blends[c].half_width <= 0.0) continue;
    const double f = ramp(s, blends[c], c, p);
    w[c] += w[bone] * f;
    w[bone] *= 1.0 - f;
  }
  if (bone == kSpine) {
    const double shoulder_z = s.bind[kUpperArmL].z;
    for (const double side : {1.0, -1.0}) {
      const double lateral = clamp01((side * p.y - 0.10) / 0.08);
      const double height = clamp01((p.z - (shoulder_z - 0.14)) / 0.08);
      const double moved = w[kChest] * 0.8 * lateral * height;
      w[kChest] -= moved;
      w[sided(kClavicleL, side)] += moved;
    }
  }
  std::vector<Influence> out;
  for (int j = 0; j < kJointCount; ++j) {
    if (w[j] > 1e-9) out.push_back({j, w[j]});
  }
  if (out.size() > 4) throw std::runtime_error("humanoid: more than 4 influences on a vertex");
  return out;
}

SkinnedMesh make_skinned_mesh(const Skeleton& s) {
  const std::array<Blend, kJointCount> blends = joint_blends(s);
  SkinnedMesh m;
  for (const mq::Mesh& part : mq::make_mannequin()) {
    const int bone = part_bone(part.name);
    const int material = part.material == "skin" ? kSkin : kClothing;
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    if (part.normals.size() != part.positions.size()) throw std::runtime_error("humanoid: part normals");
    for (size_t i = 0; i < part.positions.size(); ++i) {
      const Vec3 p = kNativeHeight * part.positions[i];
      std::array<std::uint16_t, 4> joints{};
      std::array<double, 4> weights{};
      const std::vector<Influence> influences = skin_weights(s, blends, bone, p);
      for (size_t k = 0; k < influences.size(); ++k) {
        joints[k] = static_cast<std::uint16_t>(influences[k].joint);
        weights[k] = influences[k].weight;
      }
      m.positions.push_back(p);
      m.normals.push_back(part.normals[i]);
      m.joints.push_back(joints);
      m.weights.push_back(weights);
      m.vertices[material].push_back(base + static_cast<std::uint32_t>(i));
    }
    for (const auto& face : part.faces) {
      std::array<std::uint32_t, 3> tri{};
      for (size_t k = 0; k < 3; ++k) {
        if (face[k].v != face[k].n) throw std::runtime_error("humanoid: part normals are not per vertex");
        tri[k] = base + static_cast<std::uint32_t>(face[k].v);
      }
      m.triangles[material].push_back(tri);
    }
  }
  return m;
}

// Linear blend skinning of the bind mesh into a pose (as a glTF viewer does it).
std::vector<Vec3> skin_positions(const Skeleton& s, const SkinnedMesh& m, const Pose& pose) {
  const Frames f = forward_kinematics(s, pose);
  std::vector<Vec3> out(m.positions.size());
  for (size_t v = 0; v < m.positions.size(); ++v) {
    Vec3 sum;
    for (size_t k = 0; k < 4; ++k) {
      const double w = m.weights[v][k];
      if (w == 0.0) continue;
      const int j = m.joints[v][k];
      sum = sum + w * (f.position[j] + rotate(f.rotation[j], m.positions[v] - s.bind[j]));
    }
    out[v] = sum;
  }
  return out;
}

// ---------------------------------------------------------------------------
// Clips: sampling to keys
// ---------------------------------------------------------------------------

struct ClipSpec {
  std::string name;
  double duration_s;
  int intervals;  // keys - 1, uniform
  std::function<Pose(double)> pose;
  bool rest_on_ground;  // lying: lower the pelvis so that the lowest vertex is at z = 0
};

std::vector<ClipSpec> clip_specs(const Skeleton& s) {
  const Gait walk = walk_gait(), run = run_gait();
  auto at = [&s](Pose (*f)(const Skeleton&, double)) { return [&s, f](double t) { return f(s, t); }; };
  return {
      {"stand", 4.0, 120, at(stand_pose), false},
      {"walk", walk.cycle_s, 72, [&s, walk](double t) { return gait_pose(s, walk, t); }, false},
      {"run", run.cycle_s, 72, [&s, run](double t) { return gait_pose(s, run, t); }, false},
      {"crouch", 4.0, 120, at(crouch_pose), false},
      {"lie", 4.0, 120, at(lie_pose), true},
      {"lie_prone", 4.0, 120, at(lie_prone_pose), true},
      {"lie_side", 4.0, 120, at(lie_side_pose), true},
      {"climb", kClimbCycle, 72, at(climb_pose), false},
  };
}

// Keys of one clip: times k * duration / intervals; the last key is the pose at t = 0, so
// the clip loops exactly.
std::vector<Pose> sample_clip(const Skeleton& s, const SkinnedMesh& mesh, const ClipSpec& clip) {
  const int misses = g_ik_misses;
  std::vector<Pose> keys;
  for (int k = 0; k < clip.intervals; ++k) keys.push_back(clip.pose(clip.duration_s * k / clip.intervals));
  if (clip.rest_on_ground) {
    double lowest = 1e9;
    for (const Pose& p : keys) {
      for (const Vec3& v : skin_positions(s, mesh, p)) lowest = std::min(lowest, v.z);
    }
    for (Pose& p : keys) p.root.z -= lowest;
  }
  keys.push_back(keys.front());
  if (g_ik_misses > misses) {
    std::cerr << "make_assets: humanoid: clip " << clip.name << ": " << g_ik_misses - misses
              << " IK targets out of reach\n";
  }
  return keys;
}

gltf::Vec3f to_vec3f(Vec3 v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

gltf::Vec4f to_vec4f(Quat q) {
  return {static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z), static_cast<float>(q.w)};
}

gltf::Animation make_animation(const ClipSpec& clip, const std::vector<Pose>& keys) {
  gltf::Animation a;
  a.name = clip.name;
  std::vector<float> times;
  for (size_t k = 0; k < keys.size(); ++k) {
    times.push_back(static_cast<float>(clip.duration_s * static_cast<double>(k) / clip.intervals));
  }
  gltf::Channel root{kPelvis, gltf::ChannelPath::kTranslation, times, {}};
  for (const Pose& p : keys) {
    const gltf::Vec3f t = to_vec3f(p.root);
    root.values.push_back({t[0], t[1], t[2], 0.0f});
  }
  a.channels.push_back(root);
  for (int j = 0; j < kJointCount; ++j) {
    gltf::Channel c{j, gltf::ChannelPath::kRotation, times, {}};
    bool moves = false;
    Quat previous;
    for (size_t k = 0; k < keys.size(); ++k) {
      Quat q = normalized(keys[k].local[j]);
      const bool flip = k == 0 ? q.w < 0.0 : qdot(q, previous) < 0.0;  // one hemisphere
      if (flip) q = {-q.w, -q.x, -q.y, -q.z};
      previous = q;
      const gltf::Vec4f v = to_vec4f(q);
      moves = moves || v != gltf::Vec4f{0.0f, 0.0f, 0.0f, 1.0f};
      c.values.push_back(v);
    }
    if (c.values.back() != c.values.front()) {
      throw std::runtime_error("humanoid: clip " + clip.name + " does not loop at joint " + kJointName[j]);
    }
    if (moves) a.channels.push_back(std::move(c));  // joints that stay in the bind pose need none
  }
  return a;
}

// ---------------------------------------------------------------------------
// glb assembly
// ---------------------------------------------------------------------------

gltf::Document make_document() {
  const Skeleton s = make_skeleton();
  const SkinnedMesh mesh = make_skinned_mesh(s);
  gltf::Document doc;
  doc.materials = {{"skin", {0.80f, 0.62f, 0.52f, 1.0f}, 0.0f, 0.6f},
                   {"clothing", {0.20f, 0.25f, 0.40f, 1.0f}, 0.0f, 0.9f}};

  gltf::Mesh m;
  m.name = "humanoid";
  for (int material : {kSkin, kClothing}) {
    gltf::Primitive p;
    p.material = material;
    std::vector<std::uint32_t> remap(mesh.positions.size(), 0);
    for (std::uint32_t v : mesh.vertices[material]) {
      remap[v] = static_cast<std::uint32_t>(p.positions.size());
      p.positions.push_back(to_vec3f(mesh.positions[v]));
      p.normals.push_back(to_vec3f(mesh.normals[v]));
      p.joints.push_back(mesh.joints[v]);
      // float weights that sum to exactly 1: the largest takes the rounding.
      gltf::Vec4f w{};
      size_t largest = 0;
      for (size_t k = 0; k < 4; ++k) {
        w[k] = static_cast<float>(mesh.weights[v][k]);
        if (w[k] > w[largest]) largest = k;
      }
      float rest = 1.0f;
      for (size_t k = 0; k < 4; ++k) {
        if (k != largest) rest -= w[k];
      }
      w[largest] = rest;
      p.weights.push_back(w);
    }
    for (const auto& t : mesh.triangles[material]) {
      p.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
    }
    m.primitives.push_back(std::move(p));
  }
  doc.meshes.push_back(std::move(m));

  gltf::Skin skin;
  skin.name = "humanoid_skeleton";
  skin.skeleton = kPelvis;
  for (int j = 0; j < kJointCount; ++j) {
    gltf::Node n;
    n.name = kJointName[j];
    n.parent = kParent[j];
    n.translation = to_vec3f(kParent[j] < 0 ? s.bind[j] : s.bind[j] - s.bind[kParent[j]]);
    doc.nodes.push_back(n);
    skin.joints.push_back(j);
    // joint_from_model in the bind pose: bind rotations are identity, so a translation.
    gltf::Mat4f inverse_bind{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const gltf::Vec3f t = to_vec3f(-1.0 * s.bind[j]);
    inverse_bind[12] = t[0];
    inverse_bind[13] = t[1];
    inverse_bind[14] = t[2];
    skin.inverse_bind.push_back(inverse_bind);
  }
  doc.skins.push_back(std::move(skin));
  gltf::Node body;
  body.name = "humanoid";
  body.mesh = 0;
  body.skin = 0;
  doc.nodes.push_back(body);

  for (const ClipSpec& clip : clip_specs(s)) {
    doc.animations.push_back(make_animation(clip, sample_clip(s, mesh, clip)));
  }
  return doc;
}

}  // namespace

bool write_humanoid(const std::filesystem::path& dir) {
  gltf::Document doc;
  try {
    doc = make_document();
  } catch (const std::exception& e) {
    std::cerr << "make_assets: " << e.what() << "\n";
    return false;
  }
  const std::filesystem::path path = dir / "humanoid.glb";
  if (!gltf::write_glb(path.string(), doc)) return false;
  size_t triangles = 0;
  for (const gltf::Primitive& p : doc.meshes.front().primitives) triangles += p.triangles.size();
  std::cout << "wrote " << path.string() << " (" << triangles << " triangles, " << kJointCount << " joints, "
            << doc.animations.size() << " clips)\n";
  return true;
}

}  // namespace assets
