// The corpus of bad inputs in tests/data/bad_inputs/ (see its README.md):
// every file there must be rejected with an InputError naming the file.
// A file's expected message fragments are its lines starting "# expect: "
// (YAML files) or the lines of a sidecar FILE.expect (any file).
#ifndef STEPLAB_TESTS_ROBUSTNESS_BAD_INPUT_FILES_H_
#define STEPLAB_TESTS_ROBUSTNESS_BAD_INPUT_FILES_H_

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace steplab::robustness {

inline std::string BadInputsDir() { return STEPLAB_SOURCE_DIR "/tests/data/bad_inputs"; }

// The files of one sub-folder (scenario, mat) with the given extension, sorted.
inline std::vector<std::string> BadInputFiles(const std::string& folder, const std::string& ext) {
  std::vector<std::string> files;
  const std::filesystem::path dir = BadInputsDir() + "/" + folder;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ext) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The message fragments a file's rejection must contain.
inline std::vector<std::string> ExpectedFragments(const std::string& path) {
  std::vector<std::string> out;
  auto collect = [&out](const std::string& text, const std::string& prefix) {
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.rfind(prefix, 0) == 0 && line.size() > prefix.size())
        out.push_back(line.substr(prefix.size()));
    }
  };
  if (std::filesystem::exists(path + ".expect")) collect(ReadText(path + ".expect"), "");
  if (std::filesystem::path(path).extension() == ".yaml") collect(ReadText(path), "# expect: ");
  return out;
}

inline std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace steplab::robustness

#endif  // STEPLAB_TESTS_ROBUSTNESS_BAD_INPUT_FILES_H_
