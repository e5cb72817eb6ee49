// libFuzzer harness for the scene loader: any text is either a scene or an InputError. Anything else
// (a crash, a sanitizer report, another exception escaping) is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "scenes/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    eyecatch::scenes::LoadSceneText(text, "fuzz.yaml");
  } catch (const eyecatch::InputError&) {
  }
  return 0;
}
