#pragma once
// A small reader of Biovision hierarchies for the tests of motion.bvh (sim/bvh_writer.h): the joint tree
// with offsets, channels and End Sites, the motion's values, and forward kinematics as animation tools
// read a BVH.

#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace eyecatch::testing {

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<std::string> channels;
  std::optional<Eigen::Vector3d> end_site;
};

struct Bvh {
  std::vector<BvhJoint> joints;  // in file order
  int frames = -1;
  double frame_time = 0;
  std::vector<std::vector<double>> motion;
};

inline Eigen::Vector3d ReadTriple(std::istream& in) {
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  return v;
}

// ROOT/JOINT name { OFFSET x y z CHANNELS n ... (JOINT ... | End Site { OFFSET x y z })* }
inline void ParseJoint(std::istream& in, int parent, Bvh* bvh) {
  BvhJoint j;
  j.parent = parent;
  std::string tok;
  in >> j.name >> tok;
  ASSERT_EQ(tok, "{");
  const int self = static_cast<int>(bvh->joints.size());
  bvh->joints.push_back(j);
  while (in >> tok && tok != "}") {
    if (tok == "OFFSET") {
      bvh->joints[self].offset = ReadTriple(in);
    } else if (tok == "CHANNELS") {
      int n = 0;
      in >> n;
      for (int k = 0; k < n && in >> tok; ++k) bvh->joints[self].channels.push_back(tok);
    } else if (tok == "JOINT") {
      ParseJoint(in, self, bvh);
    } else if (tok == "End") {
      std::string site, brace, offset, close;
      in >> site >> brace >> offset;
      ASSERT_EQ(site + brace + offset, "Site{OFFSET");
      bvh->joints[self].end_site = ReadTriple(in);
      in >> close;
      ASSERT_EQ(close, "}");
    } else {
      FAIL() << "unexpected " << tok << " in " << bvh->joints[self].name;
    }
  }
}

inline Bvh ParseBvh(const std::string& text) {
  Bvh bvh;
  std::istringstream in(text);
  std::string tok;
  in >> tok;
  EXPECT_EQ(tok, "HIERARCHY");
  in >> tok;
  EXPECT_EQ(tok, "ROOT");
  ParseJoint(in, -1, &bvh);
  std::string frame, time;
  in >> tok >> frame >> bvh.frames >> frame >> time >> bvh.frame_time;
  EXPECT_EQ(tok, "MOTION");
  EXPECT_EQ(frame + time, "FrameTime:");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<double> v;
    for (double x; s >> x;) v.push_back(x);
    if (!v.empty()) bvh.motion.push_back(v);
  }
  return bvh;
}

// Forward kinematics as a BVH reader does it: each joint's transform in its parent is T(OFFSET), then
// its channels in their listed order. Returns every joint's pose in the BVH's world, in file order.
inline std::vector<Eigen::Isometry3d> JointPoses(const Bvh& bvh, const std::vector<double>& values) {
  std::vector<Eigen::Isometry3d> X(bvh.joints.size());
  std::size_t at = 0;
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    const BvhJoint& j = bvh.joints[i];
    Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
    local.translate(j.offset);
    for (const std::string& c : j.channels) {
      const double x = values.at(at++);
      const int axis = c[0] - 'X';
      if (c.substr(1) == "position") local.translation()[axis] += x;
      else local.rotate(Eigen::AngleAxisd(x * M_PI / 180, Eigen::Vector3d::Unit(axis)));
    }
    X[i] = j.parent < 0 ? local : X[j.parent] * local;
  }
  return X;
}

// Each End Site's position, by its joint's name.
inline std::map<std::string, Eigen::Vector3d> EndSites(const Bvh& bvh, const std::vector<double>& values) {
  const std::vector<Eigen::Isometry3d> X = JointPoses(bvh, values);
  std::map<std::string, Eigen::Vector3d> ends;
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    if (bvh.joints[i].end_site) ends[bvh.joints[i].name] = X[i] * *bvh.joints[i].end_site;
  }
  return ends;
}

}  // namespace eyecatch::testing
