#include "scenario/yaml_reader.h"

#include <gtest/gtest.h>

#include <string>

namespace steplab::scenario {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlReader, ReadsValuesAndDefaults) {
  YamlReader r(YAML::Load("a: 1.5\nb: 3\nc: yes\nd: foo\ne: [1, 2]\nsub: {x: 2}\n"), "f.yaml",
               "sec");
  EXPECT_DOUBLE_EQ(r.Double("a", 0, 0, 10), 1.5);
  EXPECT_EQ(r.Int("b", 0, 0, 10), 3);
  EXPECT_TRUE(r.Bool("c", false));
  EXPECT_EQ(r.String("d", "", {"foo", "bar"}), "foo");
  EXPECT_EQ(r.Vector("e", {}, 2, 0, 5), (std::vector<double>{1, 2}));
  YamlReader sub = r.Child("sub");
  EXPECT_DOUBLE_EQ(sub.RequiredDouble("x", 0, 5), 2.0);
  sub.Finish();
  EXPECT_DOUBLE_EQ(r.Double("missing", 7.0, 0, 1), 7.0);  // defaults are not range-checked
  EXPECT_TRUE(r.Has("a"));
  EXPECT_FALSE(r.Has("missing"));
  EXPECT_EQ(r.KeyPath("a"), "sec.a");
  r.Finish();
}

TEST(YamlReader, AbsentChildGivesDefaults) {
  YamlReader r(YAML::Load("a: 1"), "f.yaml", "");
  YamlReader c = r.Child("none");
  EXPECT_EQ(c.Int("k", 4, 0, 10), 4);
  EXPECT_NE(MessageOf([&] { c.RequiredInt("k", 0, 1); }).find("f.yaml: none.k: expected"),
            std::string::npos);
}

struct BadCase {
  const char* yaml;
  std::function<void(YamlReader&)> read;
  const char* fragment;
};

TEST(YamlReader, RejectsBadValuesWithFileKeyAndExpectation) {
  const BadCase cases[] = {
      {"a: .nan", [](YamlReader& r) { r.Double("a", 0, -10, 10); }, "f.yaml: s.a: expected"},
      {"a: .inf", [](YamlReader& r) { r.Double("a", 0, -10, 10); }, "got '.inf'"},
      {"a: abc", [](YamlReader& r) { r.Double("a", 0, -10, 10); }, "got 'abc'"},
      {"a: [1]", [](YamlReader& r) { r.Double("a", 0, -10, 10); }, "got a list"},
      {"a: 11", [](YamlReader& r) { r.Double("a", 0, -10, 10); }, "in [-10, 10], got 11"},
      {"a: 0", [](YamlReader& r) { r.Double("a", 1, 0, 10, true); }, "in (0, 10], got 0"},
      {"a: 1.5", [](YamlReader& r) { r.Int("a", 0, 0, 10); }, "an integer in [0, 10], got '1.5'"},
      {"a: -1", [](YamlReader& r) { r.Int("a", 0, 0, 10); }, "got -1"},
      {"a: maybe", [](YamlReader& r) { r.Bool("a", false); }, "true or false, got 'maybe'"},
      {"a: baz", [](YamlReader& r) { r.String("a", "", {"foo", "bar"}); },
       "one of foo|bar, got 'baz'"},
      {"a: {b: 1}", [](YamlReader& r) { r.String("a", ""); }, "a string, got a mapping"},
      {"a: [1, 2, 3]", [](YamlReader& r) { r.Vector("a", {}, 2, 0, 5); }, "got a list of 3"},
      {"a: [1, x]", [](YamlReader& r) { r.Vector("a", {}, 2, 0, 5); }, "s.a[1]: expected"},
      {"a: [1, 9]", [](YamlReader& r) { r.Vector("a", {}, 2, 0, 5); }, "got 9"},
      {"a: 3", [](YamlReader& r) { r.Child("a"); }, "expected a mapping, got '3'"},
      {"b: 1", [](YamlReader& r) { r.RequiredDouble("a", 0, 1); }, "s.a: expected"},
      {"a: 1\ntypo: 2", [](YamlReader& r) { r.Double("a", 0, 0, 5); r.Finish(); },
       "s.typo: expected one of the keys a, got an unknown key"},
  };
  for (const BadCase& c : cases) {
    const std::string msg = MessageOf([&] {
      YamlReader r(YAML::Load(c.yaml), "f.yaml", "s");
      c.read(r);
    });
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << c.yaml << " -> " << msg;
  }
}

// 010 is octal 8 in YAML 1.1 (and for yaml-cpp's integers), 10 in YAML 1.2:
// a number with a leading zero is refused, naming the key; zeros that are
// not leading digits read as before.
TEST(YamlReader, ALeadingZeroIsRefusedAsAmbiguous) {
  YamlReader ok(YAML::Load("a: 0\nb: 0.15\nc: -0.5\nd: 0e0\ne: [0, 10.05]\nf: -0\ng: 100\n"),
                "f.yaml", "");
  EXPECT_EQ(ok.Int("a", 1, 0, 10), 0);
  EXPECT_DOUBLE_EQ(ok.Double("b", 0, 0, 1), 0.15);
  EXPECT_DOUBLE_EQ(ok.Double("c", 0, -1, 1), -0.5);
  EXPECT_DOUBLE_EQ(ok.Double("d", 1, 0, 1), 0.0);
  EXPECT_EQ(ok.Vector("e", {}, 2, 0, 20), (std::vector<double>{0, 10.05}));
  EXPECT_EQ(ok.Int("f", 1, -1, 1), 0);
  EXPECT_EQ(ok.Int("g", 0, 0, 1000), 100);
  const YAML::Node n = YAML::Load("i: 010\nj: -07\nk: 00.5\nl: [1, 02]\n");
  EXPECT_NE(MessageOf([&] { YamlReader(n, "f.yaml", "s").Int("i", 0, 0, 100); })
                .find("f.yaml: s.i: expected an integer in [0, 100] (without leading zeros"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { YamlReader(n, "f.yaml", "s").Int("j", 0, -10, 10); }).find("'-07'"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { YamlReader(n, "f.yaml", "s").Double("k", 0, 0, 1); })
                .find("s.k: expected a number in [0, 1] (without leading zeros"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { YamlReader(n, "f.yaml", "s").Vector("l", {}, 2, 0, 5); })
                .find("s.l[1]: expected"),
            std::string::npos);
}

TEST(YamlReader, NonMappingNodeIsAnError) {
  EXPECT_THROW(YamlReader(YAML::Load("[1, 2]"), "f.yaml", "s"), InputError);
}

}  // namespace
}  // namespace steplab::scenario
