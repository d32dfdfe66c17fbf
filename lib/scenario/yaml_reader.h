// Validated reading of one YAML mapping of a scenario file. Every getter
// checks presence, type, finiteness and range and throws InputError with a
// message of the form
//   "<file>: <path.to.key>: expected <what>, got <value>"
// Unknown keys are errors too: call Finish() after reading a mapping, and
// every key not asked for is reported. A number written with a leading zero
// (010: octal 8 in YAML 1.1, decimal 10 in YAML 1.2) is refused as ambiguous. Formulations parse
// their own sections (planner:, controller.dcm:, controller.ismpc:) with it.
//
//   YamlReader r(node, "examples/scenarios/seed_nominal.yaml", "controller.dcm");
//   double k = r.Double("gain", 1.1, /*min=*/1.0, /*max=*/100.0, /*open_min=*/true);
//   r.Finish();
#ifndef STEPLAB_SCENARIO_YAML_READER_H_
#define STEPLAB_SCENARIO_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "scenario/input_error.h"

namespace steplab::scenario {

class YamlReader {
 public:
  // `node` must be a mapping (or null/absent: then every getter returns its
  // default, and required getters throw). `path` is the dotted key of node.
  YamlReader(const YAML::Node& node, std::string file, std::string path);

  bool Has(const std::string& key) const;
  // Optional values with a default; range is inclusive unless open_*.
  double Double(const std::string& key, double default_value, double min, double max,
                bool open_min = false, bool open_max = false);
  int Int(const std::string& key, int default_value, int min, int max);
  bool Bool(const std::string& key, bool default_value);
  std::string String(const std::string& key, const std::string& default_value,
                     const std::vector<std::string>& choices = {});
  // Required values.
  double RequiredDouble(const std::string& key, double min, double max,
                        bool open_min = false, bool open_max = false);
  int RequiredInt(const std::string& key, int min, int max);
  std::string RequiredString(const std::string& key,
                             const std::vector<std::string>& choices = {});
  // A sequence of exactly `size` numbers (e.g. a 2-D point), each in range.
  std::vector<double> Vector(const std::string& key, const std::vector<double>& default_value,
                             int size, double min, double max);
  // A sub-mapping (absent → empty reader whose getters return defaults).
  YamlReader Child(const std::string& key);
  // The raw node of a key, marked as known (a null node when absent); for
  // values parsed elsewhere, e.g. lists of mappings.
  YAML::Node Raw(const std::string& key);
  // Throws for the first key of the mapping that no getter asked for.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& expected,
                         const std::string& got = "") const;
  const std::string& file() const { return file_; }
  std::string KeyPath(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> seen_;
};

}  // namespace steplab::scenario

#endif  // STEPLAB_SCENARIO_YAML_READER_H_
