#include "scenes/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/check.h"
#include "core/error.h"
#include "core/foveated_camera.h"
#include "core/units.h"
#include "scenes/ball_flight.h"
#include "scenes/internal/scene_schema.h"

namespace eyecatch::scenes {
namespace {

using internal::FindKey;
using internal::IsSection;
using internal::SceneKeys;
using internal::Source;
using internal::WhereOf;

constexpr int kMaxNesting = 32;

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string Suggest(const std::string& path) {
  std::string best;
  std::size_t best_d = 4;
  for (const auto& e : SceneKeys()) {
    const std::size_t d = EditDistance(path, e.path);
    if (d < best_d) best_d = d, best = e.path;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

// Binding state: the scene being filled and the keys that were given explicitly.
struct Binder {
  Scene scene;
  std::set<std::string> given;

  void Walk(const std::string& prefix, const YAML::Node& node, const Source& src, int depth) {
    if (depth > kMaxNesting) throw InputError(WhereOf(node, src), prefix, "nesting too deep");
    if (const auto* entry = FindKey(prefix); entry != nullptr) {
      entry->bind(scene, node, src);
      given.insert(prefix);
      return;
    }
    if (!prefix.empty() && !IsSection(prefix)) {
      throw InputError(WhereOf(node, src), prefix, "unknown key" + Suggest(prefix));
    }
    if (!node.IsMap()) {
      throw InputError(WhereOf(node, src), prefix, prefix.empty() ? "a scene must be a map of keys"
                                                                  : "is a section: expected a map of keys");
    }
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) throw InputError(WhereOf(kv.first, src), prefix, "keys must be plain names");
      const std::string name = kv.first.Scalar();
      const std::string path = prefix.empty() ? name : prefix + "." + name;
      if (!seen.insert(name).second) throw InputError(WhereOf(kv.first, src), path, "duplicate key");
      if (!FindKey(path) && !IsSection(path)) {
        throw InputError(WhereOf(kv.first, src), path, "unknown key" + Suggest(path));
      }
      Walk(path, kv.second, src, depth + 1);
    }
  }
};

// "ball.launch.position" -> {"ball", "launch", "position"}.
std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  for (std::size_t a = 0, b; a <= path.size(); a = b + 1) {
    b = path.find('.', a);
    if (b == std::string::npos) b = path.size();
    parts.push_back(path.substr(a, b - a));
  }
  return parts;
}

// Flow-collection nesting is parsed recursively by yaml-cpp; refuse absurd depths before it does.
void CheckNestingDepth(const std::string& text, const std::string& where) {
  int depth = 0, line = 1, col = 0;
  for (char c : text) {
    ++col;
    if (c == '\n') ++line, col = 0;
    if (c == '[' || c == '{') {
      if (++depth > kMaxNesting) {
        throw InputError(where + ":" + std::to_string(line) + ":" + std::to_string(col), "",
                         "nesting deeper than " + std::to_string(kMaxNesting) + " levels");
      }
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

YAML::Node ParseYaml(const std::string& text, const std::string& where, bool is_file) {
  CheckNestingDepth(text, where);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    const std::string pos = is_file && !e.mark.is_null()
                                ? where + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1)
                                : where;
    throw InputError(pos, "", "malformed YAML: " + e.msg);
  }
}

// Cross-key rules and derived values, after all keys are bound.
void Resolve(Binder& b) {
  Scene& s = b.scene;
  const std::string& file = s.source;
  auto given = [&](const char* key) { return b.given.count(key) > 0; };

  // Launch: a velocity, or a target with a flight time.
  BallLaunch& launch = s.ball.launch;
  if (launch.velocity && launch.target) {
    throw InputError(file, "ball.launch", "give either velocity or target (with flight_time_s), not both");
  }
  if (launch.position.z() < s.ball.radius_m) {
    throw InputError(file, "ball.launch.position", "is below the ground (z must be at least ball.radius_m)");
  }
  if (launch.target && launch.target->z() < s.ball.radius_m) {
    throw InputError(file, "ball.launch.target", "is below the ground (z must be at least ball.radius_m)");
  }
  const BallisticParams model = BallFlight::Model(s.ball);
  if (launch.target) {
    launch.velocity = SolveLaunchVelocity(launch.position, *launch.target, launch.flight_time_s, model);
    if (!launch.velocity) {
      throw InputError(file, "ball.launch.target", "no ballistic flight reaches it in flight_time_s");
    }
    s.derived.push_back("ball.launch.velocity");  } else if (!launch.velocity) {
    launch.velocity = Eigen::Vector3d(-3.8, -0.15, 5.6);
  }

  if (s.character.position.z() != 0.0) {
    throw InputError(file, "character.position", "the feet stand on the ground: z must be 0");
  }
  if (s.light.sun_direction.norm() < 1e-6) throw InputError(file, "light.sun_direction", "must not be zero");
  s.light.sun_direction.normalize();
  if ((s.third_person.look_at - s.third_person.position).norm() < 1e-6) {
    throw InputError(file, "third_person.look_at", "must differ from third_person.position");
  }

  // Eye: two of image_size, fov_deg and mar0_arcmin fix the third.
  EyeOptions& eye = s.eye;
  if (eye.mar0_arcmin > 0.0) {
    if (eye.camera != CameraKind::kFoveated) throw InputError(file, "eye.mar0_arcmin", "applies to the foveated camera only");
    const double mar0 = eye.mar0_arcmin * kArcminToRad, e2 = DegToRad(eye.e2_deg);
    if (given("eye.image_size") && given("eye.fov_deg")) {
      throw InputError(file, "eye.mar0_arcmin", "give two of eye.image_size, eye.fov_deg and eye.mar0_arcmin");
    }
    if (given("eye.image_size")) {
      if (eye.width != eye.height) throw InputError(file, "eye.image_size", "must be square with mar0_arcmin");
      eye.fov_deg = RadToDeg(2.0 * FoveatedCamera(eye.width, eye.height, mar0, e2).HalfFieldOfView());
      if (eye.fov_deg > 170.0) throw InputError(file, "eye.image_size", "gives a field of view over 170 degrees");
      s.derived.push_back("eye.fov_deg");
    } else {
      const int n = FoveatedCamera::SizeForFieldOfView(DegToRad(eye.fov_deg), mar0, e2);
      if (n > 4096) throw InputError(file, "eye.mar0_arcmin", "needs an image over 4096 pixels wide");
      eye.width = eye.height = n;
      s.derived.push_back("eye.image_size");
      // Keep mar0 exact: the field of view follows from the rounded size.
      eye.fov_deg = RadToDeg(2.0 * FoveatedCamera(n, n, mar0, e2).HalfFieldOfView());
    }
  } else if (eye.camera == CameraKind::kFoveated) {
    const auto cam = FoveatedCamera::FromFieldOfView(eye.width, eye.height, DegToRad(eye.fov_deg), DegToRad(eye.e2_deg));
    eye.mar0_arcmin = cam.mar0_rad() / kArcminToRad;
    s.derived.push_back("eye.mar0_arcmin");
  }
}

Scene Load(const std::string& text, const Source& src, std::span<const Override> overrides) {
  Binder b;
  b.scene.source = src.name;
  const YAML::Node root = ParseYaml(text, src.name, true);
  if (root.IsNull() || !root.IsDefined()) throw InputError(src.name, "", "empty scene (expected a map of keys)");
  b.Walk("", root, src, 0);
  for (const Override& o : overrides) {
    const Source osrc{"--set " + o.key + "=" + o.value, true};
    if (!FindKey(o.key) && !IsSection(o.key)) throw InputError(osrc.name, o.key, "unknown key" + Suggest(o.key));
    b.Walk(o.key, ParseYaml(o.value, osrc.name, false), osrc, 0);
  }
  Resolve(b);
  return b.scene;
}

}  // namespace

Override ParseOverride(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == argument.size()) {
    throw InputError("--set " + argument, "", "expected key=value (e.g. --set ball.radius_m=0.04)");
  }
  Override o{argument.substr(0, eq), argument.substr(eq + 1)};
  for (char c : o.key) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) {
      throw InputError("--set " + argument, o.key, "a key is a dotted path of names");
    }
  }
  return o;
}

Scene LoadSceneFile(const std::string& path, std::span<const Override> overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "cannot read the scene file");
  return Load(buffer.str(), Source{path, false}, overrides);
}

Scene LoadSceneText(const std::string& yaml, const std::string& source, std::span<const Override> overrides) {
  return Load(yaml, Source{source, false}, overrides);
}

Scene DefaultScene(std::span<const Override> overrides) {
  return Load(DefaultSceneText(), Source{"scenes/default.yaml", false}, overrides);
}

std::string DescribeKeys() {
  const Scene defaults;
  std::string out;
  for (const auto& e : SceneKeys()) {
    out += e.path + "\n    " + e.type + "; default " + internal::Show(e, defaults) + "\n    " + e.doc + "\n";
  }
  return out;
}

std::string ToYaml(const Scene& scene) {
  YAML::Emitter out;
  internal::ConfigureEmitter(out);
  out << YAML::Comment("resolved scene: every key; derived values as comments") << YAML::BeginMap;
  std::vector<std::string> open;  // the sections (maps) being written
  for (const auto& e : SceneKeys()) {
    const std::vector<std::string> parts = SplitPath(e.path);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    for (; open.size() > common; open.pop_back()) out << YAML::EndMap;
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      out << YAML::Key << parts[i] << YAML::Value << YAML::BeginMap;
      open.push_back(parts[i]);
    }
    // A derived key is echoed as a comment: given, it would over-determine the scene on reload.
    if (std::find(scene.derived.begin(), scene.derived.end(), e.path) != scene.derived.end()) {
      out << YAML::Newline << YAML::Comment(parts.back() + ": " + internal::Show(e, scene) + "  # derived");
    } else {
      out << YAML::Key << parts.back() << YAML::Value;
      e.emit(out, scene);
    }
  }
  for (; !open.empty(); open.pop_back()) out << YAML::EndMap;
  out << YAML::EndMap;
  EYECATCH_CHECK(out.good(), "cannot write the scene as YAML: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

}  // namespace eyecatch::scenes
