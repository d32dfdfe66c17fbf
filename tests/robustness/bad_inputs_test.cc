// Every file of tests/data/bad_inputs/ — hand-written broken scenarios and
// MAT files, and every input the fuzzers (tests/fuzz) found a defect with —
// is rejected by the library with scenario::InputError: a message that names
// the file and says what was expected. Never another exception, never a
// crash (the suite also runs under ASan + UBSan).
#include <gtest/gtest.h>

#include <cctype>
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
template <typename Load>
void ExpectRejected(const std::string& path, Load load) {
  SCOPED_TRACE(path);
  try {
    load();
    ADD_FAILURE() << "accepted: " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << "the message must start with the file: " << msg;
    for (const std::string& fragment : ExpectedFragments(path))
      EXPECT_NE(msg.find(fragment), std::string::npos)
          << "expected '" << fragment << "' in: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError (" << typeid(e).name() << "): " << e.what();
  }
}

class BadScenario : public testing::TestWithParam<std::string> {};

TEST_P(BadScenario, IsRejectedWithAMessageNamingFileAndKey) {
  ExpectRejected(GetParam(), [&] { scenario::LoadScenario(GetParam()); });
}

class BadMat : public testing::TestWithParam<std::string> {};

TEST_P(BadMat, IsRejectedWithAMessageNamingFileAndVariable) {
  ExpectRejected(GetParam(), [&] { qp::ReadQpMat(GetParam()); });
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
  EXPECT_THROW(qp::ReadQpMat(BadInputsDir() + "/no_such_file.mat"), InputError);
  EXPECT_THROW(qp::ReadQpMat(BadInputsDir()), InputError);  // a directory
}

}  // namespace
}  // namespace steplab::robustness
