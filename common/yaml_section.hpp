// Reading YAML configuration files, written once for every host reader (the rig files of `jtf`
// and `jointd --config`, the H-infinity design spec, the sensor layout): every key is named once,
// where it is read; finish() then rejects any other key. Errors are jtf::InputError whose
// message starts with the dotted key: "servo.pid.kq: unknown key", "load.mass_kg: must be
// finite (NaN and Inf are rejected)", "servo.pid.kp: must be a number, got 'fast'".
// Host only (yaml-cpp, exceptions): library jtf_yaml.
#pragma once
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.hpp"

namespace jtf::yaml {

[[noreturn]] void fail(const std::string& key, const std::string& why);

// The YAML document in `text`; `where` names it in errors ("spec: yaml: ...", or "yaml: ..."
// when empty).
YAML::Node parse(const std::string& text, const std::string& where);
// The largest configuration file read_file() accepts.
inline constexpr std::uintmax_t kMaxConfigFileBytes = 1u << 20;  // 1 MiB
// The whole file; throws InputError "<path>: cannot open", "<path>: not a regular file" (a
// directory, /dev/zero, a FIFO) or "<path>: larger than 1048576 bytes ...".
std::string read_file(const std::string& path);

// Scalars and lists, checked: finite numbers, integers, non-empty lists of numbers.
double number(const YAML::Node& n, const std::string& key);
std::int64_t integer(const YAML::Node& n, const std::string& key);
// exact_size 0: any non-zero length.
std::vector<double> numbers(const YAML::Node& n, const std::string& key,
                            std::size_t exact_size = 0);

// A map section at `path` ("" for the document root, "servo.pid" below it).
class Section {
 public:
  Section(const YAML::Node& node, std::string path);

  // Throws for the first key that no has()/read() asked about.
  void finish() const;

  bool has(const char* key) const;
  YAML::Node node(const char* key) const { return node_[key]; }
  std::string path(const char* key) const;

  // Each read leaves `out` unchanged when the key is absent.
  void read(const char* key, double& out) const;
  void read(const char* key, float& out) const;
  void read(const char* key, int& out) const;
  void read(const char* key, std::int64_t& out) const;
  void read(const char* key, std::uint64_t& out) const;
  void read(const char* key, bool& out) const;
  void read(const char* key, std::vector<double>& out) const;
  template <std::size_t N>
  void read(const char* key, std::array<double, N>& out) const {
    if (!has(key)) return;
    const std::vector<double> v = numbers(node_[key], path(key), N);
    std::copy(v.begin(), v.end(), out.begin());
  }
  // One of a few words, e.g. anti_windup: clamp | back_calculation.
  template <class Enum>
  void read_choice(const char* key, std::initializer_list<std::pair<const char*, Enum>> choices,
                   Enum& out) const {
    if (!has(key)) return;
    const std::string word = node_[key].IsScalar() ? node_[key].Scalar() : "";
    std::string names;
    for (const auto& [name, value] : choices) {
      if (word == name) {
        out = value;
        return;
      }
      names += (names.empty() ? "" : " or ") + std::string(name);
    }
    fail(path(key), "must be " + names + ", got '" + word + "'");
  }

 private:
  YAML::Node node_;
  std::string path_;
  mutable std::set<std::string> known_;
};

}  // namespace jtf::yaml
