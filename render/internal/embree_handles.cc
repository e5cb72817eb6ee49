#include "render/internal/embree_handles.h"

#include <cstdio>
#include <cstdlib>

namespace eyecatch::render::internal {
namespace {
void OnEmbreeError(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "eyecatch: Embree error %d: %s\n", static_cast<int>(code), message ? message : "");
  std::abort();
}
}  // namespace

Device::Device(const std::string& isa) {
  const std::string config = "isa=" + isa;
  device_ = rtcNewDevice(config.c_str());
  if (device_ == nullptr) {
    std::fprintf(stderr, "eyecatch: cannot create an Embree device with '%s'\n", config.c_str());
    std::abort();
  }
  rtcSetDeviceErrorFunction(device_, OnEmbreeError, nullptr);
}

Device::~Device() { rtcReleaseDevice(device_); }

Scene::Scene(const Device& device) : scene_(rtcNewScene(device.get())) {}
Scene::~Scene() { rtcReleaseScene(scene_); }

}  // namespace eyecatch::render::internal
