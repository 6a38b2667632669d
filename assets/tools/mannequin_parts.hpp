// The lofted closed parts of make_assets.cpp and its static mannequin (height 1), shared by
// make_assets.cpp (people/mannequin.obj) and humanoid.cpp (the rigged people/humanoid.glb,
// which skins the same parts). Frame: ROS REP 103 (x forward, y left, z up), metres.
// Changing anything here changes the committed mannequin.obj and humanoid.glb.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace assets::mannequin {

// ---------------------------------------------------------------------------
// Small vector type
// ---------------------------------------------------------------------------

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3 normalized(Vec3 a) {
  const double len = std::sqrt(dot(a, a));
  return len > 0.0 ? (1.0 / len) * a : Vec3{0.0, 0.0, 1.0};
}


struct Corner {
  int v = 0;  // index into Mesh::positions (0-based, local to the mesh)
  int n = 0;  // index into Mesh::normals (0-based, local to the mesh)
};

// One closed part with a single material (an OBJ object of make_assets).
struct Mesh {
  std::string name;
  std::string material;
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<std::array<Corner, 3>> faces;
};

// ---------------------------------------------------------------------------
// Lofted closed parts
//
// A part is swept along a straight axis: origin + t * w, t in metres. Its
// cross-section at t is a superellipse in the (u, v) plane, u _|_ w and
// v = w x u, so (u, v, w) is right-handed:
//   centre (cu, cv), half extent a along u, bPos along +v, bNeg along -v.
// Key sections are interpolated with a monotone cubic (Fritsch-Carlson), so
// the profile never overshoots the keys. Both ends are closed by quarter-
// ellipsoid caps of the given lengths that end in a single pole vertex, so
// each part is a closed, smooth, genus-0 surface.
// ---------------------------------------------------------------------------

struct Section {
  double t;     // position along the axis
  double cu;    // centre offset along u
  double cv;    // centre offset along v
  double a;     // half extent along u
  double bPos;  // half extent along +v
  double bNeg;  // half extent along -v
};

struct Loft {
  std::string name;
  std::string material;
  Vec3 origin;
  Vec3 axis;   // w, need not be unit length
  Vec3 uHint;  // u is this, made orthogonal to w
  std::vector<Section> keys;
  double capStart = 0.0;  // cap length before keys.front().t
  double capEnd = 0.0;    // cap length after keys.back().t
  int segments = 16;      // vertices around each ring
  int bodyRings = 8;      // rings from keys.front().t to keys.back().t inclusive
  int capRings = 3;       // rings inside each cap, poles excluded
  double exponentPos = 2.0;  // superellipse exponent on the +v half (2: ellipse)
  double exponentNeg = 2.0;  // superellipse exponent on the -v half
  double allowance = 0.0;    // added to every key's a, bPos and bNeg (clothing)
};

// Monotone cubic Hermite interpolation with zero end slopes.
class Pchip {
 public:
  Pchip(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
    const std::size_t n = x_.size();
    m_.assign(n, 0.0);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double h0 = x_[k] - x_[k - 1];
      const double h1 = x_[k + 1] - x_[k];
      const double d0 = (y_[k] - y_[k - 1]) / h0;
      const double d1 = (y_[k + 1] - y_[k]) / h1;
      if (d0 * d1 <= 0.0) continue;
      const double w0 = 2.0 * h1 + h0;
      const double w1 = h1 + 2.0 * h0;
      m_[k] = (w0 + w1) / (w0 / d0 + w1 / d1);
    }
  }

  double operator()(double t) const {
    if (t <= x_.front()) return y_.front();
    if (t >= x_.back()) return y_.back();
    std::size_t k = 0;
    while (t > x_[k + 1]) ++k;
    const double h = x_[k + 1] - x_[k];
    const double s = (t - x_[k]) / h;
    const double s2 = s * s;
    const double s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y_[k] + (s3 - 2 * s2 + s) * h * m_[k] +
           (-2 * s3 + 3 * s2) * y_[k + 1] + (s3 - s2) * h * m_[k + 1];
  }

 private:
  std::vector<double> x_, y_, m_;
};

// sign(c) * |c|^(2/n): superellipse parameterisation.
inline double se(double c, double n) {
  const double mag = std::pow(std::fabs(c), 2.0 / n);
  return c < 0.0 ? -mag : mag;
}

inline Mesh make_loft(const Loft& spec) {
  const Vec3 w = normalized(spec.axis);
  const Vec3 u = normalized(spec.uHint - dot(spec.uHint, w) * w);
  const Vec3 v = cross(w, u);

  std::vector<double> kt, kcu, kcv, ka, kbp, kbn;
  for (const Section& s : spec.keys) {
    kt.push_back(s.t);
    kcu.push_back(s.cu);
    kcv.push_back(s.cv);
    ka.push_back(s.a + spec.allowance);
    kbp.push_back(s.bPos + spec.allowance);
    kbn.push_back(s.bNeg + spec.allowance);
  }
  const Pchip icu(kt, kcu), icv(kt, kcv), ia(kt, ka), ibp(kt, kbp), ibn(kt, kbn);

  // Rings from the start pole to the end pole, t increasing.
  std::vector<Section> rings;
  const Section& first = spec.keys.front();
  const Section& last = spec.keys.back();
  const double halfPi = std::numbers::pi / 2.0;
  const double add = spec.allowance;
  auto cap_ring = [add](const Section& end, double t, double scale) {
    return Section{t, end.cu, end.cv, scale * (end.a + add), scale * (end.bPos + add),
                   scale * (end.bNeg + add)};
  };
  for (int k = 1; k <= spec.capRings; ++k) {  // polar angle from the start pole
    const double theta = halfPi * k / (spec.capRings + 1);
    rings.push_back(cap_ring(first, first.t - spec.capStart * std::cos(theta), std::sin(theta)));
  }
  for (int k = 0; k < spec.bodyRings; ++k) {
    const double t = first.t + (last.t - first.t) * k / (spec.bodyRings - 1);
    rings.push_back(Section{t, icu(t), icv(t), ia(t), ibp(t), ibn(t)});
  }
  for (int k = spec.capRings; k >= 1; --k) {  // polar angle from the end pole
    const double theta = halfPi * k / (spec.capRings + 1);
    rings.push_back(cap_ring(last, last.t + spec.capEnd * std::cos(theta), std::sin(theta)));
  }

  auto point = [&](double t, double pu, double pv) {
    return spec.origin + t * w + pu * u + pv * v;
  };

  Mesh m;
  m.name = spec.name;
  m.material = spec.material;
  const int n = spec.segments;
  const int startPole = 0;
  m.positions.push_back(point(first.t - spec.capStart, first.cu, first.cv));
  for (const Section& r : rings) {
    for (int j = 0; j < n; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / n;
      const double c = std::cos(phi);
      const double s = std::sin(phi);
      const bool upper = s >= 0.0;
      const double e = upper ? spec.exponentPos : spec.exponentNeg;
      const double pu = r.a * se(c, e);
      const double pv = (upper ? r.bPos : r.bNeg) * se(s, e);
      m.positions.push_back(point(r.t, r.cu + pu, r.cv + pv));
    }
  }
  const int endPole = static_cast<int>(m.positions.size());
  m.positions.push_back(point(last.t + spec.capEnd, last.cu, last.cv));

  auto ring_vertex = [n](int ring, int j) { return 1 + ring * n + ((j % n) + n) % n; };
  std::vector<std::array<int, 3>> tris;
  const int ringCount = static_cast<int>(rings.size());
  for (int j = 0; j < n; ++j) {
    tris.push_back({startPole, ring_vertex(0, j + 1), ring_vertex(0, j)});
  }
  for (int r = 0; r + 1 < ringCount; ++r) {
    for (int j = 0; j < n; ++j) {
      const int a = ring_vertex(r, j), b = ring_vertex(r, j + 1);
      const int c = ring_vertex(r + 1, j + 1), d = ring_vertex(r + 1, j);
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  }
  for (int j = 0; j < n; ++j) {
    tris.push_back({ring_vertex(ringCount - 1, j), ring_vertex(ringCount - 1, j + 1), endPole});
  }

  // Smooth vertex normals: area-weighted mean of the adjacent face normals.
  std::vector<Vec3> acc(m.positions.size());
  for (const auto& t : tris) {
    const Vec3 fn = cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    for (int i : t) acc[i] = acc[i] + fn;
  }
  for (const Vec3& a : acc) m.normals.push_back(normalized(a));
  for (const auto& t : tris) {
    m.faces.push_back({Corner{t[0], t[0]}, Corner{t[1], t[1]}, Corner{t[2], t[2]}});
  }
  return m;
}

// ---------------------------------------------------------------------------
// Mannequin
//
// Heights, lengths and breadths are fractions of the body height H (H = 1 here;
// the simulator scales the mesh by the person's height). The "k..." constants
// below are the segment lengths and landmark heights of
//   R. Drillis and R. Contini, "Body Segment Parameters", Technical Report
//   1166-03, Office of Vocational Rehabilitation, New York University, 1966,
// as tabulated in D. A. Winter, "Biomechanics and Motor Control of Human
// Movement", 4th ed., Wiley, 2009, Figure 4.1 ("Body segment lengths expressed
// as a fraction of body height H").
// Girths, depths and the lateral joint positions are not in that table; they
// are model choices ("g..." constants) taken to match typical adult values,
// e.g. chest depth ~0.13 H. Table breadths are of the body; clothed parts get
// gClothing added all round. The frontal projected area is ~0.193 H^2, i.e.
// ~0.61 m^2 for H = 1.78 m.
// ---------------------------------------------------------------------------

// Landmark heights above the ground (Drillis & Contini).
inline constexpr double kHeadTop = 1.000;
inline constexpr double kEye = 0.936;
inline constexpr double kChin = 0.870;
inline constexpr double kShoulder = 0.818;
inline constexpr double kChest = 0.720;
inline constexpr double kElbow = 0.630;
inline constexpr double kHip = 0.530;
inline constexpr double kWrist = 0.485;
inline constexpr double kFingertip = 0.377;
inline constexpr double kKnee = 0.285;
inline constexpr double kAnkle = 0.039;
// Breadths and the foot (Drillis & Contini).
inline constexpr double kShoulderWidth = 0.259;
inline constexpr double kChestWidth = 0.174;
inline constexpr double kHipWidth = 0.191;
inline constexpr double kFootLength = 0.152;
inline constexpr double kFootWidth = 0.055;
// Segment lengths (Drillis & Contini); consistent with the heights above.
inline constexpr double kUpperArm = 0.186;
inline constexpr double kForearm = 0.146;
inline constexpr double kHand = 0.108;
inline constexpr double kThigh = 0.245;
inline constexpr double kShank = 0.246;

constexpr double cabs(double x) { return x < 0.0 ? -x : x; }
static_assert(cabs((kShoulder - kElbow) - kUpperArm) < 0.005);
static_assert(cabs((kElbow - kWrist) - kForearm) < 0.005);
static_assert(cabs((kWrist - kFingertip) - kHand) < 0.005);
static_assert(cabs((kHip - kKnee) - kThigh) < 0.005);
static_assert(cabs((kKnee - kAnkle) - kShank) < 0.005);

// Model choices (fractions of H), not from the table.
inline constexpr double gChestDepth = 0.130;      // antero-posterior chest depth
inline constexpr double gWaistWidth = 0.165;      // waist breadth
inline constexpr double gWaistDepth = 0.112;      // waist depth
inline constexpr double gHipDepth = 0.128;        // buttock depth
inline constexpr double gCrotch = 0.465;          // lowest point of the torso (crotch)
inline constexpr double gHipJointY = kHipWidth / 4.0;  // hip joint centres at +-y
inline constexpr double gKneeY = 0.050;           // knee centres at +-y
inline constexpr double gAnkleY = 0.055;          // ankle centres at +-y (feet slightly apart)
inline constexpr double gHeelBehindAnkle = 0.23 * kFootLength;  // heel is behind the ankle
inline constexpr double gClothing = 0.006;        // clothing thickness added to clothed parts
inline constexpr double gUpperArmRadius = 0.030;  // deltoid, without clothing
inline constexpr double gShoulderJointY = kShoulderWidth / 2.0 - gUpperArmRadius - gClothing;
inline constexpr double gElbowY = 0.136;          // arms hang slightly away from the torso
inline constexpr double gWristY = 0.155;
inline constexpr double gWristX = 0.012;          // elbows slightly flexed, forearms forward
inline constexpr double gHeadLength = 0.112;      // glabella to back of the skull
inline constexpr double gHeadBreadth = 0.088;
inline constexpr double gNeckRadius = 0.034;

inline constexpr double kNoVOffset = 0.0;  // section centre offset along v (breadth) for symmetric parts

// Joint centres of one side of the mannequin (side +1: left, +y; -1: right, -y), H = 1.
struct LimbJoints {
  Vec3 shoulder, elbow, wrist, fingertip, hip, knee, ankle;
};

inline LimbJoints limb_joints(double side) {
  LimbJoints j;
  j.shoulder = {-0.006, side * gShoulderJointY, kShoulder};
  j.elbow = {-0.004, side * gElbowY, kElbow};
  j.wrist = {gWristX, side * gWristY, kWrist};
  const double handDir = kHand / std::sqrt(dot(j.wrist - j.elbow, j.wrist - j.elbow));
  j.fingertip = j.wrist + handDir * (j.wrist - j.elbow);
  j.hip = {0.0, side * gHipJointY, kHip};
  j.knee = {0.0, side * gKneeY, kKnee};
  j.ankle = {0.0, side * gAnkleY, kAnkle};
  return j;
}

inline Loft limb(const std::string& name, const std::string& material, Vec3 from, Vec3 to,
                 std::vector<Section> keysAsFractions, double capStart, double capEnd,
                 int segments, int bodyRings, int capRings, double allowance) {
  const Vec3 d = to - from;
  const double length = std::sqrt(dot(d, d));
  for (Section& s : keysAsFractions) s.t *= length;
  Loft l;
  l.name = name;
  l.material = material;
  l.origin = from;
  l.axis = d;
  l.uHint = {1.0, 0.0, 0.0};  // u ~ +x (front-back), v = w x u
  l.keys = std::move(keysAsFractions);
  l.capStart = capStart;
  l.capEnd = capEnd;
  l.segments = segments;
  l.bodyRings = bodyRings;
  l.capRings = capRings;
  l.allowance = allowance;
  return l;
}

inline std::vector<Mesh> make_mannequin() {
  std::vector<Mesh> parts;
  const Vec3 up{0.0, 0.0, 1.0};
  const Vec3 forward{1.0, 0.0, 0.0};

  // Head: swept up the z axis, u = +x (depth), v = +y (breadth). The lowest
  // section is shifted forward so that the chin is at kChin.
  {
    Loft l;
    l.name = "head";
    l.material = "skin";
    l.origin = {0.0, 0.0, 0.0};
    l.axis = up;
    l.uHint = forward;
    const double a = gHeadLength / 2.0, b = gHeadBreadth / 2.0;
    l.keys = {
        {kChin + 0.014, 0.016, kNoVOffset, 0.62 * a, 0.74 * b, 0.74 * b},  // jaw
        {kChin + 0.036, 0.009, kNoVOffset, 0.88 * a, 0.88 * b, 0.88 * b},  // mouth
        {kEye - 0.008, 0.002, kNoVOffset, 1.00 * a, 1.00 * b, 1.00 * b},   // cheekbones
        {kEye + 0.022, -0.001, kNoVOffset, 1.00 * a, 1.00 * b, 1.00 * b},  // forehead
        {kHeadTop - 0.030, -0.002, kNoVOffset, 0.93 * a, 0.95 * b, 0.95 * b},
    };
    l.capStart = 0.014;  // bottom pole at kChin
    l.capEnd = 0.030;    // top pole at kHeadTop
    l.segments = 28;
    l.bodyRings = 12;
    l.capRings = 4;
    parts.push_back(make_loft(l));
  }

  // Neck: reaches into the head and the torso.
  {
    Loft l;
    l.name = "neck";
    l.material = "skin";
    l.origin = {0.0, 0.0, 0.0};
    l.axis = up;
    l.uHint = forward;
    const double r = gNeckRadius;
    l.keys = {
        {kShoulder + 0.000, -0.010, kNoVOffset, 1.15 * r, 1.20 * r, 1.20 * r},
        {kShoulder + 0.030, -0.007, kNoVOffset, 1.00 * r, 1.00 * r, 1.00 * r},
        {kChin + 0.020, -0.004, kNoVOffset, 1.00 * r, 0.98 * r, 0.98 * r},
    };
    l.capStart = 0.020;
    l.capEnd = 0.020;
    l.segments = 20;
    l.bodyRings = 6;
    l.capRings = 2;
    parts.push_back(make_loft(l));
  }

  // Torso: pelvis, abdomen and chest as one smooth part, u = +x (depth),
  // v = +y (breadth), slightly squared cross-sections.
  {
    Loft l;
    l.name = "torso";
    l.material = "clothing";
    l.origin = {0.0, 0.0, 0.0};
    l.axis = up;
    l.uHint = forward;
    const double hipW = kHipWidth / 2.0;
    l.keys = {
        {gCrotch + 0.030, -0.010, kNoVOffset, 0.88 * gHipDepth / 2, 0.86 * hipW, 0.86 * hipW},
        {kHip - 0.010, -0.012, kNoVOffset, gHipDepth / 2, 1.00 * hipW, 1.00 * hipW},  // pelvis
        {kHip + 0.030, -0.008, kNoVOffset, 0.95 * gHipDepth / 2, 0.97 * hipW, 0.97 * hipW},
        {0.610, 0.000, kNoVOffset, gWaistDepth / 2, gWaistWidth / 2, gWaistWidth / 2},  // abdomen
        {0.660, 0.002, kNoVOffset, 0.92 * gChestDepth / 2, 0.95 * kChestWidth / 2, 0.95 * kChestWidth / 2},
        {kChest, 0.004, kNoVOffset, gChestDepth / 2, kChestWidth / 2, kChestWidth / 2},  // chest
        {0.770, 0.000, kNoVOffset, 0.98 * gChestDepth / 2, 1.08 * kChestWidth / 2, 1.08 * kChestWidth / 2},
        {kShoulder - 0.012, -0.006, kNoVOffset, 0.86 * gChestDepth / 2, 0.42 * kShoulderWidth, 0.42 * kShoulderWidth},
    };
    l.capStart = 0.030;  // bottom pole at the crotch
    l.capEnd = 0.044;    // rounded shoulders up to the neck
    l.segments = 36;
    l.bodyRings = 20;
    l.capRings = 4;
    l.exponentPos = 2.5;
    l.exponentNeg = 2.5;
    l.allowance = gClothing;
    parts.push_back(make_loft(l));
  }

  for (const double side : {1.0, -1.0}) {  // +1: left (+y), -1: right (-y)
    const std::string sfx = side > 0 ? "_left" : "_right";
    const LimbJoints joints = limb_joints(side);
    const Vec3 shoulder = joints.shoulder;
    const Vec3 elbow = joints.elbow;
    const Vec3 wrist = joints.wrist;
    const Vec3 fingertip = joints.fingertip;
    const Vec3 hip = joints.hip;
    const Vec3 knee = joints.knee;
    const Vec3 ankle = joints.ankle;

    // Keys: {fraction of segment length, x offset (u), 0, a (u ~ x), b, b}.
    const double ra = gUpperArmRadius;
    parts.push_back(make_loft(limb("upper_arm" + sfx, "clothing", shoulder, elbow,
                                   {{0.00, 0.000, 0.0, 1.05 * ra, 1.00 * ra, 1.00 * ra},
                                    {0.25, 0.000, 0.0, 0.98 * ra, 0.95 * ra, 0.95 * ra},
                                    {0.55, 0.002, 0.0, 0.92 * ra, 0.86 * ra, 0.86 * ra},
                                    {1.00, 0.000, 0.0, 0.80 * ra, 0.76 * ra, 0.76 * ra}},
                                   0.014, 0.018, 16, 10, 3, gClothing)));
    parts.push_back(make_loft(limb("forearm" + sfx, "clothing", elbow, wrist,
                                   {{0.00, 0.000, 0.0, 0.024, 0.023, 0.023},
                                    {0.25, 0.000, 0.0, 0.026, 0.023, 0.023},
                                    {0.60, 0.000, 0.0, 0.022, 0.017, 0.017},
                                    {1.00, 0.000, 0.0, 0.018, 0.012, 0.012}},
                                   0.018, 0.012, 16, 10, 3, gClothing)));
    // Hand: palm faces the thigh, so its breadth lies along x.
    parts.push_back(make_loft(limb("hand" + sfx, "skin", wrist, fingertip,
                                   {{0.04, 0.000, 0.0, 0.018, 0.011, 0.011},
                                    {0.30, 0.002, 0.0, 0.025, 0.0145, 0.0145},
                                    {0.52, 0.002, 0.0, 0.024, 0.012, 0.012},
                                    {0.80, 0.000, 0.0, 0.019, 0.009, 0.009}},
                                   0.010, 0.20 * kHand, 12, 8, 3, 0.0)));
    parts.push_back(make_loft(limb("thigh" + sfx, "clothing", hip, knee,
                                   {{0.00, -0.004, 0.0, 0.050, 0.049, 0.049},
                                    {0.30, 0.000, 0.0, 0.047, 0.047, 0.047},
                                    {0.65, 0.002, 0.0, 0.040, 0.041, 0.041},
                                    {1.00, 0.002, 0.0, 0.031, 0.032, 0.032}},
                                   0.045, 0.020, 20, 10, 3, gClothing)));
    parts.push_back(make_loft(limb("shank" + sfx, "clothing", knee, ankle,
                                   {{0.00, 0.000, 0.0, 0.030, 0.031, 0.031},
                                    {0.28, -0.007, 0.0, 0.035, 0.033, 0.033},   // calf
                                    {0.65, -0.003, 0.0, 0.026, 0.025, 0.025},
                                    {1.00, -0.002, 0.0, 0.019, 0.019, 0.019}},
                                   0.020, 0.018, 20, 10, 3, gClothing)));

    // Foot: swept forward from the heel, u = +y (breadth), v = +z (up); the
    // axis lies on the ground and the flatter lower half is the sole.
    Loft f;
    f.name = "foot" + sfx;
    f.material = "clothing";
    f.origin = {ankle.x - gHeelBehindAnkle, ankle.y, 0.0};
    f.axis = forward;
    f.uHint = {0.0, 1.0, 0.0};
    const double L = kFootLength, hw = kFootWidth / 2.0;
    // {t from heel, y offset, centre height = bNeg (sole on z = 0), a, bPos, bNeg}
    f.keys = {
        {0.10 * L, 0.000, 0.013, 0.66 * hw, 0.028, 0.013},  // heel
        {0.25 * L, 0.000, 0.014, 0.75 * hw, 0.032, 0.014},  // under the ankle
        {0.48 * L, side * 0.002, 0.012, 0.90 * hw, 0.022, 0.012},  // instep
        {0.72 * L, side * 0.002, 0.009, 1.00 * hw, 0.012, 0.009},  // ball of the foot
        {0.86 * L, side * 0.001, 0.007, 0.92 * hw, 0.009, 0.007},  // toes
    };
    f.capStart = 0.10 * L;  // heel
    f.capEnd = 0.14 * L;    // toe tip at the full foot length
    f.segments = 16;        // a multiple of 4: a vertex lies exactly on z = 0
    f.bodyRings = 10;
    f.capRings = 3;
    f.exponentPos = 2.0;
    f.exponentNeg = 4.0;
    parts.push_back(make_loft(f));
  }
  return parts;
}

}  // namespace assets::mannequin
