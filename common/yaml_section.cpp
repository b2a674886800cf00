#include "common/yaml_section.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

namespace jtf::yaml {
namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace

void fail(const std::string& key, const std::string& why) { throw InputError(key + ": " + why); }

namespace {

// Every key of every map a plain scalar, and each once: yaml-cpp keeps a duplicate key
// ({kp: 1, kp: 2}) and reads the first, and a map or a list as a key fails as "bad conversion".
// Depth-first over a tree: StructureCheck has refused aliases (which made the tree a graph: a
// cycle recursed without end, nested aliases multiplied the walk 9x a level) and bounded the
// depth before the nodes were built.
void check_keys(const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_keys(node[i], path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar())
      fail(path.empty() ? "yaml" : path, "a key must be a plain name, not a map or a list");
    const std::string key = join(path, item.first.Scalar());
    if (!seen.insert(item.first.Scalar()).second) fail(key, "duplicate key");
    check_keys(item.second, key);
  }
}

// The parser's events, before any node is built: refuses anchors and
// aliases (a configuration does not need them; an alias to its own map, `a: &a {b: *a}`, made
// every reader of the tree recurse until the stack overflowed) and nesting deeper than
// kMaxNesting maps and lists.
struct StructureCheck final : YAML::EventHandler {
  std::string where;
  int depth = 0;

  static constexpr int kMaxNesting = 64;  // our files nest 4 deep

  [[noreturn]] void refuse(const YAML::Mark& mark, const std::string& why) const {
    fail((where.empty() ? "yaml" : where) + ": line " + std::to_string(mark.line + 1) +
             ", column " + std::to_string(mark.column + 1),
         why);
  }
  void anchor(const YAML::Mark& mark, YAML::anchor_t id) const {
    if (id != YAML::NullAnchor)
      refuse(mark, "an anchor (&name): anchors and aliases are not accepted in a configuration");
  }
  void open(const YAML::Mark& mark, YAML::anchor_t id) {
    anchor(mark, id);
    if (++depth > kMaxNesting)
      refuse(mark, "maps and lists nested deeper than " + std::to_string(kMaxNesting));
  }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t id) override { anchor(mark, id); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    refuse(mark, "an alias (*name): anchors and aliases are not accepted in a configuration");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t id,
                const std::string&) override {
    anchor(mark, id);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t id,
                       YAML::EmitterStyle::value) override {
    open(mark, id);
  }
  void OnSequenceEnd() override { --depth; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t id,
                  YAML::EmitterStyle::value) override {
    open(mark, id);
  }
  void OnMapEnd() override { --depth; }
};

}  // namespace

YAML::Node parse(const std::string& text, const std::string& where) {
  YAML::Node root;
  StructureCheck check;
  check.where = where;
  int documents = 0;
  try {
    // The events first, at most two documents: yaml-cpp's LoadAll never returns for a stray ','
    // (an endless run of empty documents; the fuzzer found it).
    std::stringstream in(text);
    YAML::Parser parser(in);
    while (documents < 2 && parser.HandleNextDocument(check)) ++documents;
    root = YAML::Load(text);  // the first document, a tree of bounded depth
  } catch (const YAML::Exception& e) {
    throw InputError((where.empty() ? "" : where + ": ") + "yaml: " + e.what());
  }
  if (documents > 1)
    fail(where.empty() ? "yaml" : where,
         "a second document (after --- or a stray ','): a configuration is one document");
  check_keys(root, "");
  return root;
}

std::string read_file(const std::string& path) {
  // A regular file of bounded size only: a directory, /dev/zero or a FIFO would be read forever
  // (or not at all), a huge file would fill the memory.
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) fail(path, "cannot open");
  if (!std::filesystem::is_regular_file(status)) fail(path, "not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) fail(path, "cannot open");
  if (size > kMaxConfigFileBytes)
    fail(path, "larger than " + std::to_string(kMaxConfigFileBytes) +
                   " bytes (a configuration "
                   "file is a few kB)");
  std::ifstream in(path);
  if (!in) fail(path, "cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

double number(const YAML::Node& n, const std::string& key) {
  double v = 0.0;
  if (!n.IsScalar()) fail(key, "must be a number");
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail(key, "must be finite (NaN and Inf are rejected)");
  return v;
}

std::int64_t integer(const YAML::Node& n, const std::string& key) {
  const double v = number(n, key);
  if (v != std::floor(v) || std::fabs(v) > 9.0e15) fail(key, "must be an integer");
  return static_cast<std::int64_t>(v);
}

std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t exact_size) {
  if (!n.IsSequence() || n.size() == 0) fail(key, "must be a non-empty list of numbers");
  if (exact_size != 0 && n.size() != exact_size)
    fail(key, "must have " + std::to_string(exact_size) + " entries");
  std::vector<double> v;
  for (std::size_t i = 0; i < n.size(); ++i)
    v.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
  return v;
}

Section::Section(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
  if (!node_.IsMap()) fail(path_.empty() ? "yaml" : path_, "must be a map of keys");
}

void Section::finish() const {
  for (const auto& item : node_) {
    const std::string key = item.first.as<std::string>();
    if (known_.count(key) == 0) fail(join(path_, key), "unknown key");
  }
}

bool Section::has(const char* key) const {
  known_.insert(key);
  return static_cast<bool>(node_[key]);
}

std::string Section::path(const char* key) const { return join(path_, key); }

void Section::read(const char* key, double& out) const {
  if (has(key)) out = number(node_[key], path(key));
}
void Section::read(const char* key, float& out) const {
  if (!has(key)) return;
  // Within a float: 1e300 became Inf, which the range checks then reported as "must be >= 0".
  const double v = number(node_[key], path(key));
  if (std::fabs(v) > std::numeric_limits<float>::max())
    fail(path(key), "must be within +/-3.4e38 (a 32-bit float), got " + node_[key].Scalar());
  out = static_cast<float>(v);
}
void Section::read(const char* key, int& out) const {
  if (!has(key)) return;
  // Within an int: 4294967312 was cast to 16 (adc_bits) and taken.
  const std::int64_t v = integer(node_[key], path(key));
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    fail(path(key), "must be an integer within +/-2147483647");
  out = static_cast<int>(v);
}
void Section::read(const char* key, std::int64_t& out) const {
  if (has(key)) out = integer(node_[key], path(key));
}
void Section::read(const char* key, std::uint64_t& out) const {
  if (!has(key)) return;
  const std::int64_t v = integer(node_[key], path(key));
  if (v < 0) fail(path(key), "must be >= 0");
  out = static_cast<std::uint64_t>(v);
}
void Section::read(const char* key, bool& out) const {
  if (!has(key)) return;
  try {
    out = node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(path(key), "must be true or false");
  }
}
void Section::read(const char* key, std::vector<double>& out) const {
  if (has(key)) out = numbers(node_[key], path(key));
}

}  // namespace jtf::yaml
