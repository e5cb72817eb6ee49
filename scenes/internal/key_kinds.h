#pragma once
// The kinds of scene key (scenes/internal/scene_schema.h's KeyEntry): a number in a range, an integer,
// a flag, one of an enum's names, text, vectors, intervals and the like, each binding a YAML node to a
// Scene field (with a message naming the file, line and key for a bad value) and writing it back.
// Private to scene_schema.cc, whose table lists the keys.

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "core/choice.h"
#include "core/error.h"
#include "scenes/internal/scene_schema.h"

namespace eyecatch::scenes::internal {

using Src = const Source&;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The shortest text that reads back as the same double.
std::string Num(double x);
// A node as a message shows it: 'text', a map, a list, nothing (null).
std::string Describe(const YAML::Node& node);
// A finite number, else InputError naming the node's place and the key.
double ParseNumber(const YAML::Node& node, Src src, const std::string& key);

struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  std::string Text() const {
    if (lo == -kInf && hi == kInf) return "any";
    return std::string(lo_open ? "(" : "[") + (lo == -kInf ? "-inf" : Num(lo)) + ", " +
           (hi == kInf ? "inf" : Num(hi)) + (hi_open ? ")" : "]");
  }
  void Check(double x, const std::string& where, const std::string& key) const {
    const bool ok = (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    if (!ok) throw InputError(where, key, "must be in " + Text() + ", got " + Num(x));
  }
};
inline Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Range Positive(double hi = kInf) { return {0.0, hi, true, false}; }
inline Range NonNegative(double hi = kInf) { return {0.0, hi, false, false}; }

// [x, y, z] with each in `range`, else InputError.
Eigen::Vector3d ParseVec3(const YAML::Node& n, Src src, const std::string& path, const Range& range);
void EmitVec3(YAML::Emitter& out, const Eigen::Vector3d& v);

template <typename Get>
KeyEntry Number(std::string path, Range range, std::string doc, Get get) {
  KeyEntry e{path, "number in " + range.Text(), std::move(doc), nullptr, nullptr};
  e.bind = [path, range, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    const double x = ParseNumber(n, src, path);
    range.Check(x, w, path);
    get(s) = x;
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) { out << Num(get(const_cast<Scene&>(s))); };
  return e;
}

template <typename Get>
KeyEntry Integer(std::string path, long lo, long hi, std::string doc, Get get) {
  KeyEntry e{path, "integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", std::move(doc), nullptr,
             nullptr};
  e.bind = [path, lo, hi, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    const double x = ParseNumber(n, src, path);
    if (x != std::floor(x)) throw InputError(w, path, "expected an integer, got " + Describe(n));
    if (x < lo || x > hi) {
      throw InputError(w, path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + Num(x));
    }
    get(s) = static_cast<std::remove_reference_t<decltype(get(s))>>(x);
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) { out << std::to_string(get(const_cast<Scene&>(s))); };
  return e;
}

template <typename Get>
KeyEntry Bool(std::string path, std::string doc, Get get) {
  KeyEntry e{path, "true | false", std::move(doc), nullptr, nullptr};
  e.bind = [path, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    bool b = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
      throw InputError(w, path, "expected true or false, got " + Describe(n));
    }
    get(s) = b;
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) { out << get(const_cast<Scene&>(s)); };
  return e;
}

// One of an enum's names (core/choice.h), in the order the enum declares them.
template <typename E, typename Get>
KeyEntry Choice(std::string path, std::string doc, Get get) {
  const std::string type = ChoiceList<E>();
  KeyEntry e{path, type, std::move(doc), nullptr, nullptr};
  e.bind = [path, type, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    const std::optional<E> choice = n.IsScalar() ? Parse<E>(n.Scalar()) : std::nullopt;
    if (!choice) throw InputError(w, path, "expected one of " + type + ", got " + Describe(n));
    get(s) = *choice;
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) { out << ToString(get(const_cast<Scene&>(s))); };
  return e;
}

template <typename Get>
KeyEntry Text(std::string path, std::string doc, Get get) {
  KeyEntry e{path, "text", std::move(doc), nullptr, nullptr};
  e.bind = [path, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    if (!n.IsScalar()) throw InputError(w, path, "expected text, got " + Describe(n));
    get(s) = n.Scalar();
  };
  // Double-quoted, so that any text (newlines, colons, quotes, leading spaces) reads back as it was.
  e.emit = [get](YAML::Emitter& out, const Scene& s) { out << YAML::DoubleQuoted << get(const_cast<Scene&>(s)); };
  return e;
}

template <typename Get>
KeyEntry Vec3(std::string path, Range range, std::string doc, Get get) {
  KeyEntry e{path, "[x, y, z], each in " + range.Text(), std::move(doc), nullptr, nullptr};
  e.bind = [path, range, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src); get(s) = ParseVec3(n, src, path, range); };
  e.emit = [get](YAML::Emitter& out, const Scene& s) { EmitVec3(out, get(const_cast<Scene&>(s))); };
  return e;
}

template <typename Get>
KeyEntry OptionalVec3(std::string path, Range range, std::string doc, Get get) {
  KeyEntry e{path, "[x, y, z] or null, each in " + range.Text(), std::move(doc), nullptr, nullptr};
  e.bind = [path, range, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    if (n.IsNull()) {
      get(s).reset();
    } else {
      get(s) = ParseVec3(n, src, path, range);
    }
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) {
    const auto& v = get(const_cast<Scene&>(s));
    if (v) {
      EmitVec3(out, *v);
    } else {
      out << YAML::Null;
    }
  };
  return e;
}

template <typename Get>
KeyEntry Size2(std::string path, int lo, int hi, std::string doc, Get get) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  KeyEntry e{path, "[width, height], integers in " + range, std::move(doc), nullptr, nullptr};
  e.bind = [path, lo, hi, range, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    if (!n.IsSequence() || n.size() != 2) throw InputError(w, path, "expected [width, height], got " + Describe(n));
    for (int i = 0; i < 2; ++i) {
      const std::string wi = WhereOf(n[i], src);
      const double x = ParseNumber(n[i], src, path);
      if (x != std::floor(x) || x < lo || x > hi) {
        throw InputError(wi, path, "expected an integer in " + range + ", got " + Describe(n[i]));
      }
      (i == 0 ? get(s).first : get(s).second) = static_cast<int>(x);
    }
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) {
    auto [a, b] = get(const_cast<Scene&>(s));
    out << YAML::Flow << YAML::BeginSeq << std::to_string(a) << std::to_string(b) << YAML::EndSeq;
  };
  return e;
}

// A pair of int references viewed as one value.
struct IntPairRef {
  int& first;
  int& second;
};

template <typename Get>
KeyEntry Intervals(std::string path, std::string doc, Get get) {
  KeyEntry e{path, "list of [from_s, to_s] with 0 <= from_s < to_s", std::move(doc), nullptr, nullptr};
  e.bind = [path, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    if (!n.IsSequence()) throw InputError(w, path, "expected a list of [from_s, to_s], got " + Describe(n));
    std::vector<Interval> out;
    for (const auto& item : n) {
      const std::string wi = WhereOf(item, src);
      if (!item.IsSequence() || item.size() != 2) {
        throw InputError(wi, path, "expected [from_s, to_s], got " + Describe(item));
      }
      Interval iv{ParseNumber(item[0], src, path), ParseNumber(item[1], src, path)};
      if (!(iv.from_s >= 0 && iv.from_s < iv.to_s)) {
        throw InputError(wi, path, "expected 0 <= from_s < to_s, got [" + Num(iv.from_s) + ", " + Num(iv.to_s) + "]");
      }
      out.push_back(iv);
    }
    get(s) = std::move(out);
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& iv : get(const_cast<Scene&>(s))) out << YAML::BeginSeq << Num(iv.from_s) << Num(iv.to_s) << YAML::EndSeq;
    out << YAML::EndSeq;
  };
  return e;
}

// [min, max] with min <= max, or [] for none.
template <typename Get>
KeyEntry RangeKey(std::string path, Range range, std::string doc, Get get) {
  KeyEntry e{path, "[min, max] in " + range.Text() + " or []", std::move(doc), nullptr, nullptr};
  e.bind = [path, range, get](Scene& s, const YAML::Node& n, Src src) {
    const std::string w = WhereOf(n, src);
    if (!n.IsSequence() || (n.size() != 0 && n.size() != 2)) {
      throw InputError(w, path, "expected [min, max] or [], got " + Describe(n));
    }
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) {
      v.push_back(ParseNumber(n[i], src, path));
      range.Check(v.back(), WhereOf(n[i], src), path);
    }
    if (v.size() == 2 && v[0] > v[1]) throw InputError(w, path, "min must not exceed max");
    get(s) = std::move(v);
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) {
    out << YAML::Flow << YAML::BeginSeq;
    for (double x : get(const_cast<Scene&>(s))) out << Num(x);
    out << YAML::EndSeq;
  };
  return e;
}

template <typename Get>
KeyEntry Distractors(std::string path, std::string doc, Get get) {
  KeyEntry e{path, "list of {position, radius_m, color}", std::move(doc), nullptr, nullptr};
  e.bind = [path, get](Scene& s, const YAML::Node& n, Src src) {
    if (!n.IsSequence()) throw InputError(WhereOf(n, src), path, "expected a list of {position, radius_m, color}, got " + Describe(n));
    std::vector<Distractor> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const YAML::Node item = n[i];
      const std::string item_path = path + "[" + std::to_string(i) + "]";
      if (!item.IsMap()) throw InputError(WhereOf(item, src), item_path, "expected a map, got " + Describe(item));
      Distractor d;
      bool has_position = false;
      for (const auto& kv : item) {
        const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : "";
        const std::string key = item_path + "." + name;
        if (name == "position") {
          d.position = ParseVec3(kv.second, src, key, Closed(-100.0, 100.0));
          has_position = true;
        } else if (name == "radius_m") {
          d.radius_m = ParseNumber(kv.second, src, key);
          Closed(0.005, 5.0).Check(d.radius_m, WhereOf(kv.second, src), key);
        } else if (name == "color") {
          d.color = ParseVec3(kv.second, src, key, Closed(0.0, 1.0));
        } else {
          throw InputError(WhereOf(kv.first, src), key, "unknown key (position, radius_m, color)");
        }
      }
      if (!has_position) throw InputError(WhereOf(item, src), item_path + ".position", "is required");
      out.push_back(d);
    }
    get(s) = std::move(out);
  };
  e.emit = [get](YAML::Emitter& out, const Scene& s) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& d : get(const_cast<Scene&>(s))) {
      out << YAML::BeginMap << YAML::Key << "position" << YAML::Value;
      EmitVec3(out, d.position);
      out << YAML::Key << "radius_m" << YAML::Value << Num(d.radius_m) << YAML::Key << "color" << YAML::Value;
      EmitVec3(out, d.color);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  };
  return e;
}

}  // namespace eyecatch::scenes::internal
