// A live run folder is a run folder (docs/outputs.md "The run folder"): everything `railcosim live`
// writes into it (endpoints.json, live.json, live.keys, external-N.key) is railcosim's, so
// `live --force` replaces it; a file the user added to it makes --force refuse, touching nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <set>
#include <sstream>
#include <string>

#include "live/live_run.h"
#include "live/live_scenario.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"
#include "temp_dir.h"

namespace railcosim::live {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

LiveResult live_run(const fs::path& out, std::optional<std::uint32_t> external = {}) {
  scenarios::RunOptions o;
  o.out_dir = out.string();
  o.write_report = false;
  o.force = true;
  // As `railcosim live no-attack.yaml --duration 1 [--external N]` (LiveOptions has no duration
  // of its own; the external controller needs controller.hold: sampled, which this sets).
  LiveScenario s = load_live_scenario((kSource / "scenarios/paper/no-attack.yaml").string(), {}, 1.0, external);
  LiveOptions l;
  l.external = external;
  l.notes = s.notes;
  return run_live(std::move(s.scenario), o, l);
}

TEST(LiveFolder, LiveForceReplacesALiveRunFolderButNotOneHoldingAFileOfTheUsers) {
  ASSERT_EQ(std::system("python3 --version > /dev/null 2>&1"), 0) << "python3 is required (tools/install-deps.sh)";
  const TempDir d("railcosim-live-folder-");
  const fs::path out = d / "live";
  const std::string client = "python3 " + (kSource / "tools/examples/external_controller.py").string() + " " +
                             out.string() + " --train 2 --idle 2 > " + (d / "client.txt").string() + " 2>&1";
  auto done = std::async(std::launch::async, [&client] { return std::system(client.c_str()); });
  live_run(out, 2);
  ASSERT_EQ(done.get(), 0) << slurp(d / "client.txt");
  for (const char* f : {"endpoints.json", "live.json", "live.keys", "external-2.key"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  // Every file of it is railcosim's: replaced.
  live_run(out);
  EXPECT_FALSE(fs::exists(out / "external-2.key"));
  EXPECT_TRUE(fs::is_regular_file(out / "live.json"));
  // A file of the user's: refused before anything runs, the folder as it was.
  std::ofstream(out / "notes.txt") << "mine\n";
  const std::string live_json = slurp(out / "live.json");
  try {
    live_run(out);
    ADD_FAILURE() << "live --force replaced a folder holding the user's notes.txt";
  } catch (const outputs::OutputExistsError& e) {
    EXPECT_NE(std::string(e.what()).find(out.string() + " holds notes.txt, which railcosim does not write"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(slurp(out / "notes.txt"), "mine\n");
  EXPECT_EQ(slurp(out / "live.json"), live_json);
  EXPECT_FALSE(fs::exists(d / ".live.partial"));
}

// A new DIR is made as the live run starts (endpoints.json in it): a file the user puts there
// meanwhile makes the commit refuse, and the run removes only its own files, not the user's.
TEST(LiveFolder, AFileTheUserPutsIntoANewLiveFolderDuringTheRunStays) {
  const TempDir d("railcosim-live-folder-");
  const fs::path out = d / "live";
  scenarios::RunOptions o;
  o.out_dir = out.string();
  o.write_report = false;
  LiveScenario s = load_live_scenario((kSource / "scenarios/paper/no-attack.yaml").string(), {}, 1.0, {});
  LiveOptions l;
  l.notes = s.notes;
  l.on_endpoints = [&](const std::string&) { std::ofstream(out / "notes.txt") << "mine\n"; };
  try {
    run_live(std::move(s.scenario), o, l);
    ADD_FAILURE() << "the live run replaced a folder holding the user's notes.txt";
  } catch (const outputs::OutputExistsError& e) {
    EXPECT_NE(std::string(e.what()).find(out.string() + " holds notes.txt, which railcosim does not write"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(slurp(out / "notes.txt"), "mine\n");
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(d.path)) names.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(out)) names.insert("live/" + e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"live", ".live.lock", "live/notes.txt"}));
}

}  // namespace
}  // namespace railcosim::live
