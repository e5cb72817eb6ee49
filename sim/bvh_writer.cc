#include "sim/bvh_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "core/check.h"
#include "core/units.h"

namespace eyecatch::sim {
namespace {

using scenes::kNumLinks;
using scenes::Link;

// The world's axes (x forward, y left, z up) to BVH's (X left, Y up, Z forward).
Eigen::Matrix3d P_BW() {
  Eigen::Matrix3d p;
  p << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  return p;
}

Eigen::Vector3d ToBvhCm(const Eigen::Vector3d& v_m) { return 100.0 * (P_BW() * v_m); }

struct Skeleton {
  std::array<Eigen::Vector3d, kNumLinks> offset_cm;              // in the parent's frame, BVH axes
  std::array<std::optional<Eigen::Vector3d>, kNumLinks> end_cm;  // End Site, in the link's frame
};

Skeleton SkeletonOf(const scenes::Humanoid& body) {
  const scenes::HumanoidPose pose = body.ForwardKinematics(scenes::JointVector::Zero());
  auto in_link = [&](Link l, const Eigen::Vector3d& p_W) { return ToBvhCm(pose.X_WL[l].inverse() * p_W); };
  Skeleton s;
  s.offset_cm[scenes::kPelvis] = Eigen::Vector3d::Zero();
  for (int l = 1; l < kNumLinks; ++l) s.offset_cm[l] = in_link(scenes::ParentLink(Link(l)), pose.X_WL[l].translation());
  s.end_cm[scenes::kHead] = in_link(scenes::kHead, body.HeadCentre_W(pose));
  s.end_cm[scenes::kRHand] = in_link(scenes::kRHand, body.PalmPosition_W(pose, scenes::Side::kRight));
  s.end_cm[scenes::kLHand] = in_link(scenes::kLHand, body.PalmPosition_W(pose, scenes::Side::kLeft));
  return s;
}

std::string Triple(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4f %.4f %.4f", v.x(), v.y(), v.z());
  return buf;
}

// Writes link `l` and its subtree; `order` collects the links in the order their channels appear.
void WriteJoint(const Skeleton& s, Link l, int depth, std::string* out, std::vector<Link>* order) {
  const std::string in(depth, '\t');
  order->push_back(l);
  *out += in + (l == scenes::kPelvis ? "ROOT " : "JOINT ") + scenes::LinkName(l) + "\n" + in + "{\n";
  *out += in + "\tOFFSET " + Triple(s.offset_cm[l]) + "\n";
  *out += in + (l == scenes::kPelvis ? "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                     : "\tCHANNELS 3 Zrotation Xrotation Yrotation\n");
  for (int c = 1; c < kNumLinks; ++c) {
    if (scenes::ParentLink(Link(c)) == l) WriteJoint(s, Link(c), depth + 1, out, order);
  }
  if (s.end_cm[l]) *out += in + "\tEnd Site\n" + in + "\t{\n" + in + "\t\tOFFSET " + Triple(*s.end_cm[l]) + "\n" + in + "\t}\n";
  *out += in + "}\n";
}

// One frame: the root's position (cm) and every link's rotation in its parent (the root's in the
// world), BVH axes.
struct BodyFrame {
  Eigen::Vector3d root_cm;
  std::array<Eigen::Quaterniond, kNumLinks> R;
};

BodyFrame FrameOf(const LinkPoses& X_WL) {
  const Eigen::Matrix3d P = P_BW();
  BodyFrame f;
  f.root_cm = ToBvhCm(X_WL[scenes::kPelvis].translation());
  for (int l = 0; l < kNumLinks; ++l) {
    const Eigen::Matrix3d R_WL = X_WL[l].linear();
    const Eigen::Matrix3d R = l == scenes::kPelvis ? R_WL : X_WL[scenes::ParentLink(Link(l))].linear().transpose() * R_WL;
    f.R[l] = Eigen::Quaterniond(P * R * P.transpose()).normalized();
  }
  return f;
}

BodyFrame Blend(const BodyFrame& a, const BodyFrame& b, double s) {
  BodyFrame f;
  f.root_cm = (1 - s) * a.root_cm + s * b.root_cm;
  for (int l = 0; l < kNumLinks; ++l) f.R[l] = a.R[l].slerp(s, b.R[l]);
  return f;
}

// The frame at time t from the ticks around it (the last tick's beyond it).
BodyFrame FrameAt(const std::vector<TickRecord>& ticks, double t) {
  const auto after = std::upper_bound(ticks.begin(), ticks.end(), t + 1e-7,
                                      [](double x, const TickRecord& r) { return x < r.t_s; });
  const std::size_t i = after == ticks.begin() ? 0 : static_cast<std::size_t>(after - ticks.begin()) - 1;
  const BodyFrame here = FrameOf(ticks[i].X_WL);
  if (i + 1 >= ticks.size() || std::abs(ticks[i].t_s - t) < 1e-7) return here;
  const double s = (t - ticks[i].t_s) / (ticks[i + 1].t_s - ticks[i].t_s);
  return Blend(here, FrameOf(ticks[i + 1].X_WL), std::clamp(s, 0.0, 1.0));
}

double Nearest(double angle, double previous) {
  return angle + 2 * kPi * std::round((previous - angle) / (2 * kPi));
}

// R = Rz(z) Rx(x) Ry(y): of the two solutions, with their full turns, the nearest to `previous`.
Eigen::Vector3d EulerZxy(const Eigen::Quaterniond& q, const Eigen::Vector3d& previous) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const double x = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
  const double z = std::atan2(-R(0, 1), R(1, 1)), y = std::atan2(-R(2, 0), R(2, 2));
  Eigen::Vector3d best = previous;
  double best_d = INFINITY;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(z, x, y), Eigen::Vector3d(z + kPi, kPi - x, y + kPi)}) {
    const Eigen::Vector3d n(Nearest(c[0], previous[0]), Nearest(c[1], previous[1]), Nearest(c[2], previous[2]));
    const double d = (n - previous).squaredNorm();
    if (d < best_d) best = n, best_d = d;
  }
  return best;
}

std::string MotionLine(const BodyFrame& f, const std::vector<Link>& order,
                       std::array<Eigen::Vector3d, kNumLinks>* euler_rad) {
  std::string line = Triple(f.root_cm);
  for (const Link l : order) {
    (*euler_rad)[l] = EulerZxy(f.R[l], (*euler_rad)[l]);
    line += " " + Triple((*euler_rad)[l] * kRadToDeg);
  }
  return line + "\n";
}

}  // namespace

std::string MotionBvh(const TrialResult& result, const scenes::Humanoid& body, double frame_time_s) {
  EYECATCH_CHECK(frame_time_s > 0, "the BVH frame time must be positive");
  std::string out = "HIERARCHY\n";
  std::vector<Link> order;
  WriteJoint(SkeletonOf(body), scenes::kPelvis, 0, &out, &order);
  const auto& ticks = result.timeline;
  const long frames = ticks.empty() ? 0 : std::lround(std::floor(ticks.back().t_s / frame_time_s + 1e-6)) + 1;
  char buf[96];
  std::snprintf(buf, sizeof buf, "MOTION\nFrames: %ld\nFrame Time: %.6f\n", frames, frame_time_s);
  out += buf;
  std::array<Eigen::Vector3d, kNumLinks> euler_rad;
  euler_rad.fill(Eigen::Vector3d::Zero());
  for (long k = 0; k < frames; ++k) out += MotionLine(FrameAt(ticks, k * frame_time_s), order, &euler_rad);
  return out;
}

}  // namespace eyecatch::sim
