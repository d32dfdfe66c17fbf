// Every file of tests/data/bad_inputs/ — hand-written broken scenarios and
// MAT files, and every input the fuzzers (tests/fuzz) found a defect with —
// is rejected by the library with scenario::InputError: a message that names
// the file and says what was expected. Never another exception, never a
// crash (the suite also runs under ASan + UBSan).
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "bad_input_files.h"
#include "model/qp_data.h"
#include "qp/mat_io.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"

// No allocator_may_return_null here: ReadQpMat checks every size a MAT file
// declares before matio allocates (mat_io.cc), so an oversized malloc under
// ASan is a defect this test must see.

namespace steplab::robustness {
namespace {

using scenario::InputError;

// Runs `load`, expects an InputError starting with "<path>:" and containing
// every expected fragment of the file.
template <typename Error = InputError, typename Load>
void ExpectRejected(const std::string& path, Load load) {
  SCOPED_TRACE(path);
  try {
    load();
    ADD_FAILURE() << "accepted: " << path;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << "the message must start with the file: " << msg;
    for (const std::string& fragment : ExpectedFragments(path))
      EXPECT_NE(msg.find(fragment), std::string::npos)
          << "expected '" << fragment << "' in: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not the expected error type (" << typeid(e).name() << "): " << e.what();
  }
}

class BadScenario : public testing::TestWithParam<std::string> {};

TEST_P(BadScenario, IsRejectedWithAMessageNamingFileAndKey) {
  ExpectRejected(GetParam(), [&] { scenario::LoadScenario(GetParam()); });
}

class BadMat : public testing::TestWithParam<std::string> {};

TEST_P(BadMat, IsRejectedWithAMessageNamingFileAndVariable) {
  ExpectRejected<qp::MatFileError>(GetParam(), [&] { qp::ReadQpMat(GetParam()); });
}

std::string TestName(const testing::TestParamInfo<std::string>& info) {
  std::string name = FileName(info.param);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Files, BadScenario, testing::ValuesIn(BadInputFiles("scenario", ".yaml")),
                         TestName);
INSTANTIATE_TEST_SUITE_P(Files, BadMat, testing::ValuesIn(BadInputFiles("mat", ".mat")), TestName);

// The corpus itself must not silently vanish (a moved folder would make the
// parameterised tests above empty).
TEST(BadInputCorpus, HasFiles) {
  EXPECT_GE(BadInputFiles("scenario", ".yaml").size(), 10u);
  EXPECT_GE(BadInputFiles("mat", ".mat").size(), 3u);
}

TEST(BadInputCorpus, MissingFilesAreInputErrors) {
  const std::string missing = BadInputsDir() + "/no_such_file.yaml";
  EXPECT_THROW(scenario::LoadScenario(missing), InputError);
  EXPECT_THROW(qp::ReadQpMat(BadInputsDir() + "/no_such_file.mat"), qp::MatFileError);
  EXPECT_THROW(qp::ReadQpMat(BadInputsDir()), qp::MatFileError);  // a directory
}

// A scenario file is read with a bounded reader (kMaxScenarioFileBytes):
// /dev/zero has no size and used to grow memory until bad_alloc.
TEST(BadInputCorpus, ScenarioFileWithoutEndIsRefusedAtTheCap) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  ExpectRejected("/dev/zero", [] { scenario::LoadScenario("/dev/zero"); });
  try {
    scenario::LoadScenario("/dev/zero");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a scenario file of at most 1048576 bytes"),
              std::string::npos)
        << e.what();
  }
}

// At the cap a valid file (padded with a comment) loads; one byte more is
// refused from its size, before it is read.
TEST(BadInputCorpus, ScenarioFileSizeIsCappedAt1MiB) {
  const std::string seed =
      ReadText(STEPLAB_SOURCE_DIR "/examples/scenarios/seed_push_sagittal.yaml");
  ASSERT_FALSE(seed.empty());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "steplab_scenario_size_cap";
  std::filesystem::create_directories(dir);
  const std::string at_cap = (dir / "at_cap.yaml").string();
  const std::string over = (dir / "over_cap.yaml").string();
  const size_t pad = static_cast<size_t>(scenario::kMaxScenarioFileBytes) - seed.size() - 2;
  const std::string padded = seed + "#" + std::string(pad, 'x') + "\n";
  ASSERT_EQ(padded.size(), static_cast<size_t>(scenario::kMaxScenarioFileBytes));
  { std::ofstream(at_cap, std::ios::binary) << padded; }
  { std::ofstream(over, std::ios::binary) << padded << "\n"; }
  EXPECT_NO_THROW(scenario::LoadScenario(at_cap));
  ExpectRejected(over, [&] { scenario::LoadScenario(over); });
  try {
    scenario::LoadScenario(over);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 1048576 bytes, got 1048577 bytes"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Every shipped scenario and every scenario fixture of the tests still loads
// under the tightened ranges (robot, leading zeros, one document).
TEST(BadInputCorpus, EveryShippedScenarioStillLoads) {
  int loaded = 0;
  for (const char* folder : {"/examples/scenarios", "/examples/scenarios/seed_limits",
                             "/tests/robustness/scenarios"}) {
    const std::filesystem::path dir = std::string(STEPLAB_SOURCE_DIR) + folder;
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() != ".yaml") continue;
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW(scenario::LoadScenario(e.path().string()));
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 8);
}

}  // namespace
}  // namespace steplab::robustness
