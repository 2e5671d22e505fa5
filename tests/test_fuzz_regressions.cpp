// Every input the fuzzers found a problem with (fuzz/regressions/<target>/, one file per finding)
// replayed through the loaders under the fuzzers' contract (fuzz/fuzz_targets.hpp): it yields a
// valid object or a one-line InputError, nothing else. The seeds of fuzz/corpus/ are replayed too,
// as a check that the harness and the contract hold on real files. Each file is one test case.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "../fuzz/fuzz_targets.hpp"

namespace e2coop {
namespace {
namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(E2COOP_SOURCE_DIR) / "fuzz";

using Loader = std::function<void(std::string_view)>;
const std::map<std::string, Loader>& loaders() {
  static const std::map<std::string, Loader> table = {
      {"scenario", fuzz::loadScenarioInput},
      {"planner_config", fuzz::loadPlannerConfigInput},
      {"bench_spec", fuzz::loadBenchSpecInput},
      {"set", fuzz::loadSetInput},
  };
  return table;
}

struct Case {
  std::string target;  // the fuzz target's name without "fuzz_"
  fs::path file;
};

// What gtest prints for a failing case: the file, not the bytes of the struct.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file.string(); }

std::vector<Case> casesUnder(const std::string& folder) {
  std::vector<Case> cases;
  for (const auto& [target, load] : loaders()) {
    const fs::path dir = kFuzzDir / folder / target;
    if (!fs::is_directory(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) cases.push_back({target, f});
  }
  return cases;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class FuzzRegression : public testing::TestWithParam<Case> {};

TEST_P(FuzzRegression, YieldsAnObjectOrAOneLineInputError) {
  const Case& c = GetParam();
  const std::string data = readFile(c.file);
  const Loader& load = loaders().at(c.target);
  EXPECT_EQ(fuzz::checkContract([&] { load(data); }), "") << c.file.string();
}

std::string caseName(const testing::TestParamInfo<Case>& info) {
  std::string name = info.param.target + "_" + info.param.file.stem().string();
  std::replace_if(
      name.begin(), name.end(), [](unsigned char ch) { return !std::isalnum(ch); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Regressions, FuzzRegression, testing::ValuesIn(casesUnder("regressions")),
                         caseName);
INSTANTIATE_TEST_SUITE_P(Seeds, FuzzRegression, testing::ValuesIn(casesUnder("corpus")), caseName);
// No regression yet is not an error.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(FuzzRegression);

// The contract itself: what the checker accepts and refuses.
TEST(FuzzContract, AcceptsAnObjectAndAOneLineInputError) {
  EXPECT_EQ(fuzz::checkContract([] {}), "");
  EXPECT_EQ(fuzz::checkContract([] { throw InputError("f", "k", "expected x"); }), "");
  // InputError makes any message one line.
  EXPECT_EQ(fuzz::checkContract([] { throw InputError("f\n", "k\r", "a\nb"); }), "");
}

TEST(FuzzContract, RefusesAnyOtherException) {
  EXPECT_NE(fuzz::checkContract([] { throw std::runtime_error("x"); }), "");
  EXPECT_NE(fuzz::checkContract([] { throw 3; }), "");
}

// Issue 15 item 4: a huge key or value was echoed whole (a 5 MB message) and control characters
// went to the terminal as they were. Every loader's message stays short and printable.
TEST(FuzzContract, HostileInputsGiveShortPrintableMessages) {
  // An explicit key: yaml-cpp refuses an implicit one over 1024 characters.
  const std::string key = "? \"\\x1b[2J" + std::string(1 << 20, 'k') + "\"\n";
  const std::string value = "\"\\x1b[2J" + std::string(1 << 20, 'v') + "\"";
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"scenario", key + ": 1\n"},
      {"scenario", "swarm: {formation: " + value + "}\n"},
      {"scenario", "swarm: {count: " + value + "}\n"},
      {"scenario", "name: x\n#set\nswarm.count=" + std::string(1 << 20, 'z') + "\n"},
      {"planner_config", "planner_configs: {A: {type: e2coop/E2Coop, lambda1: " + value + "}}\n"},
      {"planner_config", key + ": 1\n"},
      {"bench_spec", "scenario: s.yaml\nplanners: [A]\ntime_limit: " + value + "\n"},
      {"bench_spec", key + ": 1\n"},
  };
  for (const auto& [target, data] : inputs) {
    std::string message = "no error";
    try {
      loaders().at(target)(data);
    } catch (const InputError& e) {
      message = e.what();
    }
    SCOPED_TRACE(target + ": " + message.substr(0, 200));
    EXPECT_LT(message.size(), 2500u);
    EXPECT_NE(message, "no error");
    for (const char c : message) EXPECT_GE(static_cast<unsigned char>(c), 0x20);
  }
}

TEST(FuzzContract, SplitsTheScenarioInputAtTheSetLine) {
  const auto [yaml, overrides] = fuzz::splitScenarioInput("swarm: {count: 2}\n#set\na=1\n\nb=2");
  EXPECT_EQ(yaml, "swarm: {count: 2}\n");
  EXPECT_EQ(overrides, (std::vector<std::string>{"a=1", "b=2"}));
  const auto [all, none] = fuzz::splitScenarioInput("name: x\n#settle: 1\n");
  EXPECT_EQ(all, "name: x\n#settle: 1\n");
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace e2coop
