// `--set key.path=value` (scenarios/overrides.h): each kind of value and path, and every mistake
// reported like the same mistake in a file, naming the argument.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::scenarios {
namespace {

const std::string kScenario =
    "simulation:\n"
    "  duration: 100\n"
    "trains:\n"
    "  leader: {position: 24000, velocity: 60}\n"
    "  followers:\n"
    "    - {position: 16000, velocity: 55}\n"
    "    - {position: 8000, velocity: 65}\n"
    "    - {position: 0, velocity: 70}\n"
    "amets:\n"
    "  rho_max: 0.3\n"
    "attacks:\n"
    "  - {target: \"radio:3\", start: 20, end: 30}\n";

Scenario with(const std::vector<std::string>& sets) { return load_scenario_text(kScenario, "s.yaml", sets); }

std::string error_of(const std::vector<std::string>& sets, const std::string& text = kScenario) {
  try {
    load_scenario_text(text, "s.yaml", sets);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Overrides, ANumberReplacesTheFilesValue) {
  EXPECT_DOUBLE_EQ(with({"amets.rho_max=0.2"}).amets.rho_max, 0.2);
  EXPECT_DOUBLE_EQ(with({"simulation.duration=5000"}).simulation.duration_s, 5000.0);
}

TEST(Overrides, AWordReplacesTheFilesValue) {
  const Scenario s = with({"network.model=gsmr", "network.preset=ideal", "amets.threshold=fixed"});
  EXPECT_EQ(s.network.model, "gsmr");
  EXPECT_EQ(s.network.preset, "ideal");
  EXPECT_TRUE(s.amets.fixed_threshold);
}

TEST(Overrides, AListEntryIsAddressedByIndex) {
  const Scenario s = with({"attacks[0].end=40"});
  ASSERT_EQ(s.attacks.size(), 1u);
  EXPECT_DOUBLE_EQ(s.attacks[0].end_s, 40.0);
  EXPECT_DOUBLE_EQ(s.attacks[0].start_s, 20.0);
}

TEST(Overrides, ANestedIndexReachesOneFollower) {
  const Scenario s = with({"trains.followers[2].velocity=60"});
  EXPECT_DOUBLE_EQ(s.followers[2].velocity_mps, 60.0);
  EXPECT_DOUBLE_EQ(s.followers[1].velocity_mps, 65.0);
}

TEST(Overrides, AFlowListIsAValue) {
  EXPECT_EQ(with({"amets.weights=[0.5, 0.5]"}).amets.weights, (std::vector<double>{0.5, 0.5}));
}

TEST(Overrides, ADeclaredKeyTheFileDoesNotHoldIsCreatedWithItsSection) {
  const Scenario s = with({"outputs.record_period=10", "lmi.rho1=2", "network.model=gsmr", "network.sizes.safety_bytes=4"});
  EXPECT_DOUBLE_EQ(s.outputs.record_period_s, 10.0);
  EXPECT_DOUBLE_EQ(s.lmi.rho1, 2.0);
  EXPECT_EQ(s.network.sizes.safety_bytes, 4u);
}

TEST(Overrides, ALaterSetWins) {
  EXPECT_DOUBLE_EQ(with({"amets.rho_max=0.2", "amets.rho_max=0.25"}).amets.rho_max, 0.25);
}

TEST(Overrides, TheResolvedYamlShowsTheOverriddenValue) {
  EXPECT_NE(with({"amets.rho_max=0.2"}).resolved_yaml.find("rho_max: 0.2\n"), std::string::npos);
}

TEST(Overrides, AnUnknownKeyGetsTheFilesMessageAndHintNamingTheArgument) {
  EXPECT_EQ(error_of({"amets.rho_maxx=0.2"}),
            "--set 'amets.rho_maxx=0.2': error: unknown key 'rho_maxx' in amets; did you mean 'rho_max'?");
  EXPECT_EQ(error_of({"amet.rho_max=0.2"}),
            "--set 'amet.rho_max=0.2': error: unknown key 'amet' at the top level; did you mean 'amets'?");
}

TEST(Overrides, AnUnknownKeyWithoutACloseMatchListsTheKeys) {
  EXPECT_EQ(error_of({"outputs.colour=red"}),
            "--set 'outputs.colour=red': error: unknown key 'colour' in outputs; expected one of: record_period, pcap, mat, files");
}

TEST(Overrides, AnOutOfRangeValueIsRejectedWithTheDeclaredRange) {
  EXPECT_EQ(error_of({"amets.rho_max=5"}),
            "--set 'amets.rho_max=5': error: amets.rho_max = 5 is out of range; expected a number in (0, 1]");
}

TEST(Overrides, AValueOfTheWrongTypeIsRejected) {
  EXPECT_EQ(error_of({"simulation.duration=long"}),
            "--set 'simulation.duration=long': error: simulation.duration = 'long' is not a number; expected a number "
            "in (0, 1e+07] (s)");
  EXPECT_EQ(error_of({"simulation.duration=[1, 2]"}),
            "--set 'simulation.duration=[1, 2]': error: simulation.duration is a list; expected a number in (0, 1e+07] (s)");
}

TEST(Overrides, AnUnknownWordGetsAHint) {
  EXPECT_EQ(error_of({"detector.relay=alway"}),
            "--set 'detector.relay=alway': error: detector.relay = 'alway' is not known; did you mean 'always'?");
}

TEST(Overrides, ACrossCheckFailureNamesTheArgument) {
  EXPECT_EQ(error_of({"attacks[0].end=10"}),
            "--set 'attacks[0].end=10': error: attacks[0].end is not after .start; expected end > start (s)");
}

TEST(Overrides, AnIndexPastTheEndIsRejected) {
  EXPECT_EQ(error_of({"attacks[3].end=40"}),
            "--set 'attacks[3].end=40': error: attacks[3] does not exist (attacks has 1 entries); expected an index in "
            "[0, 0]");
  EXPECT_EQ(error_of({"trains.followers[3].velocity=1"}),
            "--set 'trains.followers[3].velocity=1': error: trains.followers[3] does not exist (trains.followers has 3 "
            "entries); expected an index in [0, 2]");
}

TEST(Overrides, AnIndexIntoAMissingListIsRejected) {
  EXPECT_EQ(error_of({"timeline[0].at=1"}),
            "--set 'timeline[0].at=1': error: timeline is empty; expected a list to take entry [0] of");
}

TEST(Overrides, AnIndexIntoAMappingIsRejected) {
  EXPECT_EQ(error_of({"amets[0]=1"}), "--set 'amets[0]=1': error: amets is a mapping; expected a list to take entry [0] of");
}

TEST(Overrides, AKeyBelowAScalarIsRejected) {
  EXPECT_EQ(error_of({"simulation.duration.value=1"}),
            "--set 'simulation.duration.value=1': error: simulation.duration is a scalar; expected a mapping to set "
            "'value' in");
}

TEST(Overrides, AMalformedAssignmentIsRejected) {
  EXPECT_EQ(error_of({"amets.rho_max"}),
            "--set 'amets.rho_max': error: no '=' in the assignment; expected key.path=value, e.g. amets.rho_max=0.2");
  EXPECT_EQ(error_of({"amets..rho_max=1"}),
            "--set 'amets..rho_max=1': error: the key path 'amets..rho_max' has an empty key; expected a key path such "
            "as amets.rho_max or attacks[0].end");
  EXPECT_EQ(error_of({"attacks[x].end=1"}),
            "--set 'attacks[x].end=1': error: '[x' in the key path 'attacks[x].end' is not a list index; expected [i] "
            "with i = 0, 1, 2, ...");
}

TEST(Overrides, AValueThatIsNotYamlIsRejected) {
  const std::string e = error_of({"amets.weights=[0.5, 0.5"});
  EXPECT_EQ(e.rfind("--set 'amets.weights=[0.5, 0.5': error: YAML syntax: ", 0), 0u) << e;
}

// An option that stands for an override (`run --seed N`): applied after the --set ones, read by
// the file's reader (decimal, [0, 2^63 - 1]), in the resolved scenario, and a message about it
// names the option.
TEST(Overrides, AnOptionsOverrideComesLastAndItsMessagesNameTheOption) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("railcosim-option-override-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << kScenario;
  auto seed_option = [](const std::string& n) { return OptionOverride{"simulation.seed=" + n, "--seed " + n}; };
  const Scenario s = load_scenario(file.string(), {"simulation.seed=3"}, {seed_option("08")});
  EXPECT_EQ(s.simulation.seed, 8u);
  EXPECT_NE(s.resolved_yaml.find("\n  seed: 08\n"), std::string::npos) << s.resolved_yaml;
  EXPECT_EQ(load_scenario(file.string(), {}, {seed_option("017")}).simulation.seed, 17u);
  auto message = [&](const std::string& n) {
    try {
      load_scenario(file.string(), {"simulation.seed=3"}, {seed_option(n)});
    } catch (const ValidationError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string in_range = "; expected an integer in [0, 9223372036854775807]";
  EXPECT_EQ(message("1.5"), "--seed 1.5: error: simulation.seed = '1.5' is not an integer" + in_range);
  EXPECT_EQ(message("-1"), "--seed -1: error: simulation.seed = -1 is out of range" + in_range);
  EXPECT_EQ(message("9223372036854775808"),
            "--seed 9223372036854775808: error: simulation.seed = 9223372036854775808 is out of range" + in_range);
  // A --set's own message still names the --set.
  try {
    load_scenario(file.string(), {"amets.rho_max=2"}, {seed_option("5")});
    ADD_FAILURE() << "rho_max = 2 accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set 'amets.rho_max=2': error: ", 0), 0u) << e.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace railcosim::scenarios
