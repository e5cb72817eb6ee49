#pragma once
// RAII owners for Embree objects, with the device's error callback turning errors into loud aborts
// (an Embree error here is a programming error, not bad input).

#include <embree3/rtcore.h>

#include <string>

namespace eyecatch::render::internal {

class Device {
 public:
  // `isa` pins the instruction set ("avx2"), so images do not depend on the machine's best ISA.
  explicit Device(const std::string& isa);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  RTCDevice get() const { return device_; }

 private:
  RTCDevice device_;
};

class Scene {
 public:
  explicit Scene(const Device& device);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  RTCScene get() const { return scene_; }

 private:
  RTCScene scene_;
};

}  // namespace eyecatch::render::internal
