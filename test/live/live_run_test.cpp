// A live co-simulation against the DES (live/live_run.h, docs/live.md): real UDP sockets on
// 127.0.0.1, paced at speed 1. With no datagram late the CSV outputs are the DES's byte for byte;
// a junk flood and a replay flood are refused to the last datagram without touching the other
// endpoints; the Python external controller gives the internal controller's trajectory.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>
#include <thread>

#include "live/datagram.h"
#include "live/live_run.h"
#include "live/live_scenario.h"
#include "live/pacer.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"
#include "temp_dir.h"
#include "test/sanitized_build.h"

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

const std::string kPaper = (kSource / "scenarios/paper/no-attack.yaml").string();

scenarios::Scenario paper(const std::vector<std::string>& overrides = {}) { return scenarios::load_scenario(kPaper, overrides); }

outputs::RunRecord des(scenarios::Scenario s, const fs::path& out, double duration_s) {
  s.simulation.duration_s = duration_s;
  scenarios::RunOptions o;
  o.out_dir = out.string();
  o.write_report = false;
  return outputs::run_scenario(s, o);
}

// As `railcosim live FILE --set OVERRIDES --duration D [--external N]`.
LiveResult live_run(const std::string& file, const std::vector<std::string>& overrides, const fs::path& out,
                    double duration_s, std::optional<std::uint32_t> external = {}) {
  LiveScenario s = load_live_scenario(file, overrides, duration_s, external);
  scenarios::RunOptions o;
  o.out_dir = out.string();
  o.write_report = false;
  LiveOptions l;
  l.speed = 1.0;
  l.external = external;
  l.notes = s.notes;
  return run_live(std::move(s.scenario), o, l);
}

// The run folder's scenario.yaml, read back.
scenarios::Scenario resolved(const fs::path& out) { return scenarios::load_scenario((out / "scenario.yaml").string()); }

const nlohmann::json& endpoint(const nlohmann::json& live, const std::string& name) {
  for (const auto& e : live["endpoints"]) {
    if (e["name"] == name) return e;
  }
  throw std::out_of_range(name);
}

void expect_same_csv(const fs::path& a, const fs::path& b) {
  for (const char* f : {"timeseries.csv", "packets.csv", "events.csv"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f << " differs between " << a << " and " << b;
  }
}

void expect_undisturbed(const nlohmann::json& live, const std::string& except = "") {
  for (const auto& e : live["endpoints"]) {
    if (e["name"] == except) continue;
    EXPECT_EQ(e["rejected_total"].get<std::uint64_t>(), 0u) << e.dump();
    EXPECT_EQ(e["socket_errors"].get<std::uint64_t>(), 0u) << e.dump();
    EXPECT_EQ(e["kernel_drops"].get<std::uint64_t>(), 0u) << e.dump();
    if (e.contains("late")) {
      // Missing datagrams would change the outputs: none. A late one (> 1 ms after it was
      // needed, but within the wait) changes nothing but the pacing; on loopback that takes the
      // process being preempted between send and receive, which a loaded CI machine does now
      // and then (16 of ~2300 once, while four builds ran; 0 on a quiet machine).
      EXPECT_EQ(e["missing"].get<std::uint64_t>(), 0u) << e.dump();
      EXPECT_LE(e["late"].get<std::uint64_t>() * 20, e["delivered"].get<std::uint64_t>()) << e.dump();
    }
  }
}

// Real time: the sanitized build has the same wall clock.
constexpr double kByteIdenticalSeconds = test::kSanitizedBuild ? 5.0 : 20.0;

TEST(LiveRun, ThePaperExampleAtSpeedOneGivesTheDesOutputsByteForByte) {
  const TempDir d("railcosim-live-");
  const outputs::RunRecord reference = des(paper(), d / "des", kByteIdenticalSeconds);
  const LiveResult r = live_run(kPaper, {}, d / "live", kByteIdenticalSeconds);
  const nlohmann::json& j = r.live;
  expect_undisturbed(j);
  EXPECT_EQ(j["content_mismatches"].get<std::uint64_t>(), 0u);
  // Every copy the model delivered came over the sockets: train 2 listens to 1 and 3, ...
  std::uint64_t delivered = 0;
  for (const auto& e : j["endpoints"]) {
    if (e.contains("delivered")) delivered += e["delivered"].get<std::uint64_t>();
  }
  EXPECT_GT(delivered, 1000u);
  ASSERT_TRUE(reference.packets.has_value());
  EXPECT_EQ(delivered, reference.packets->totals.delivered);
  // The RBC relayed each uplink datagram to every listener.
  const auto& rbc = endpoint(j, "rbc:0");
  EXPECT_EQ(rbc["sent"].get<std::uint64_t>(), delivered);
  expect_same_csv(d / "des", d / "live");
  // scenario.yaml is the scenario that ran: the duration of the live option, not the file's.
  EXPECT_EQ(resolved(d / "live").simulation.duration_s, kByteIdenticalSeconds);
  EXPECT_EQ(j["duration_s"].get<double>(), kByteIdenticalSeconds);
  // endpoints.json names every node with the port it had.
  const nlohmann::json ep = nlohmann::json::parse(slurp(d / "live" / "endpoints.json"));
  ASSERT_EQ(ep["endpoints"].size(), 5u);  // leader, 3 followers, rbc:0
  EXPECT_EQ(ep["endpoints"][4]["name"], "rbc:0");
  EXPECT_EQ(ep["endpoints"][4]["port"], rbc["port"]);
  struct stat st {};
  ASSERT_EQ(::stat((d / "live" / "live.keys").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_GT(j["pacing"]["events"].get<std::uint64_t>(), 5000u);
  // Pacing: simulated time kept up with the wall clock (a sanitized Debug build may not).
  if (!test::kSanitizedBuild) {
    EXPECT_LT(j["pacing"]["lag_s"]["p50"].get<double>(), 1e-3);
  }
}

TEST(LiveRun, OverRealisticGsmrWithTwoRbcsTheModelStillDecidesEveryDeliveryAndDrop) {
  const TempDir d("railcosim-live-");
  const std::string file = (kSource / "scenarios/what-if/realistic-gsmr-compensated.yaml").string();
  // Without its attack at 30-34 s, which a 6 s run cannot hold.
  const std::vector<std::string> overrides{"network.rbc_of=[0, 0, 1, 1]", "network.loss=0.05", "attacks=[]"};
  des(scenarios::load_scenario(file, overrides), d / "des", 6.0);
  const LiveResult r = live_run(file, overrides, d / "live", 6.0);
  const nlohmann::json& j = r.live;
  expect_undisturbed(j);
  expect_same_csv(d / "des", d / "live");
  // Train 1 (RBC 0) listens to train 2 (RBC 1): its copies cross from rbc:1 to rbc:0.
  EXPECT_GT(endpoint(j, "rbc:1")["sent"].get<std::uint64_t>(), 0u);
  EXPECT_GT(endpoint(j, "rbc:0")["received"].get<std::uint64_t>(), endpoint(j, "leader")["sent"].get<std::uint64_t>());
  // The 5 % radio loss of the model: datagrams of dropped copies are never delivered.
  std::uint64_t unused = 0;
  for (const auto& e : j["endpoints"]) {
    if (e.contains("unused")) unused += e["unused"].get<std::uint64_t>();
  }
  EXPECT_GT(unused, 0u);
  EXPECT_EQ(j["content_mismatches"].get<std::uint64_t>(), 0u);
}

TEST(LiveRun, AJunkFloodIsRefusedInFullAndTouchesNoOtherEndpoint) {
  const TempDir d("railcosim-live-");
  const double rate = test::kSanitizedBuild ? 10000 : 50000;  // the sanitized build handles fewer datagrams per second
  const std::string flood = "live.floods=[{target: train:2, kind: junk, rate: " + std::to_string(rate) +
                            ", start: 1, duration: 5}]";
  des(paper(), d / "des", 7.0);
  const LiveResult r = live_run(kPaper, {flood}, d / "live", 7.0);
  const nlohmann::json& j = r.live;
  ASSERT_EQ(j["floods"].size(), 1u);
  const auto& f = j["floods"][0];
  const std::uint64_t sent = f["sent"].get<std::uint64_t>();
  EXPECT_GE(sent, static_cast<std::uint64_t>(0.9 * rate * 5)) << f.dump();
  EXPECT_EQ(f["send_errors"].get<std::uint64_t>(), 0u);
  const auto& t2 = endpoint(j, "train:2");
  // 100 % of the junk rejected, each datagram for the reason it was made to fail; none lost in
  // the kernel.
  EXPECT_EQ(t2["kernel_drops"].get<std::uint64_t>(), 0u) << t2.dump();
  EXPECT_EQ(t2["rejected_total"].get<std::uint64_t>(), sent) << t2.dump();
  for (const auto& [reason, n] : f["expected_rejections"].items()) {
    EXPECT_EQ(t2["rejected"][reason], n) << reason;
    if (reason != "replayed" && reason != "too_old") {
      EXPECT_GT(n.get<std::uint64_t>(), 0u) << reason;
    }
  }
  // It kept serving: nothing missing, and the run is the DES's.
  EXPECT_EQ(t2["missing"].get<std::uint64_t>(), 0u);
  EXPECT_LE(t2["late"].get<std::uint64_t>() * 20, t2["delivered"].get<std::uint64_t>());
  expect_undisturbed(j, "train:2");
  expect_same_csv(d / "des", d / "live");
}

TEST(LiveRun, EveryReplayOfACapturedValidDatagramIsRefused) {
  const TempDir d("railcosim-live-");
  const std::string flood = "live.floods=[{target: train:3, kind: replay, rate: 5000, start: 2, duration: 2}]";
  const LiveResult r = live_run(kPaper, {flood}, d / "live", 5.0);
  const nlohmann::json& j = r.live;
  const auto& f = j["floods"][0];
  const std::uint64_t sent = f["sent"].get<std::uint64_t>();
  EXPECT_GT(f["replayable"].get<std::uint64_t>(), 10u) << f.dump();
  EXPECT_GE(sent, 9000u);
  const auto& t3 = endpoint(j, "train:3");
  EXPECT_EQ(t3["rejected"]["replayed"].get<std::uint64_t>() + t3["rejected"]["too_old"].get<std::uint64_t>(), sent)
      << t3.dump();
  EXPECT_EQ(t3["rejected_total"].get<std::uint64_t>(), sent);
  EXPECT_EQ(t3["missing"].get<std::uint64_t>(), 0u);
  expect_undisturbed(j, "train:3");
}

TEST(LiveRun, ThePythonExternalControllerGivesTheInternalControllersTrajectory) {
  ASSERT_EQ(std::system("python3 --version > /dev/null 2>&1"), 0) << "python3 is required (tools/install-deps.sh)";
  const TempDir d("railcosim-live-");
  const double seconds = test::kSanitizedBuild ? 3.0 : 10.0;
  des(paper({"controller.hold=sampled"}), d / "des", seconds);
  const std::string client = "python3 " + (kSource / "tools/examples/external_controller.py").string() + " " +
                             (d / "live").string() + " --train 2 --idle 3 > " + (d / "client.txt").string() + " 2>&1";
  auto done = std::async(std::launch::async, [&client] { return std::system(client.c_str()); });
  const LiveResult r = live_run(kPaper, {}, d / "live", seconds, 2);
  EXPECT_EQ(done.get(), 0) << slurp(d / "client.txt");
  const nlohmann::json& x = r.live["external"];
  const std::uint64_t instants = static_cast<std::uint64_t>(seconds / 0.001) + 1;
  EXPECT_EQ(x["requests"].get<std::uint64_t>(), instants);
  EXPECT_EQ(x["missed_deadlines"].get<std::uint64_t>(), 0u) << x.dump();
  EXPECT_NE(slurp(d / "client.txt").find(std::to_string(instants) + " requests answered, 0 skipped, 0 datagrams refused"),
            std::string::npos)
      << slurp(d / "client.txt");
  expect_same_csv(d / "des", d / "live");
  // scenario.yaml says how it ran (sampled hold, the live duration), and live.json why.
  EXPECT_EQ(resolved(d / "live").controller.hold, "sampled");
  EXPECT_EQ(resolved(d / "live").simulation.duration_s, seconds);
  ASSERT_EQ(r.live["notes"].size(), 1u);
  EXPECT_NE(r.live["notes"][0].get<std::string>().find("controller.hold set to sampled"), std::string::npos);
  // The held controller differs from the continuous one (so the comparison above means something).
  des(paper(), d / "continuous", seconds);
  EXPECT_FALSE(slurp(d / "continuous" / "timeseries.csv") == slurp(d / "des" / "timeseries.csv"));
}

TEST(LiveRun, AMissedDeadlineHoldsTheInternalLawsValueAndIsCounted) {
  const TempDir d("railcosim-live-");
  const double seconds = 2.0;
  des(paper({"controller.hold=sampled"}), d / "des", seconds);
  const std::string client = "python3 " + (kSource / "tools/examples/external_controller.py").string() + " " +
                             (d / "live").string() + " --train 3 --idle 2 --skip-every 10 > " +
                             (d / "client.txt").string() + " 2>&1";
  auto done = std::async(std::launch::async, [&client] { return std::system(client.c_str()); });
  const LiveResult r = live_run(kPaper, {"live.control_deadline=0.005"}, d / "live", seconds, 3);
  EXPECT_EQ(done.get(), 0) << slurp(d / "client.txt");
  const std::uint64_t instants = static_cast<std::uint64_t>(seconds / 0.001) + 1;
  const std::uint64_t skipped = instants / 10;
  EXPECT_NE(slurp(d / "client.txt").find(" " + std::to_string(skipped) + " skipped"), std::string::npos)
      << slurp(d / "client.txt");
  const nlohmann::json& x = r.live["external"];
  EXPECT_EQ(x["requests"].get<std::uint64_t>(), instants);
  // Every skipped request missed its deadline (a late answer of a loaded machine may add some).
  EXPECT_GE(x["missed_deadlines"].get<std::uint64_t>(), skipped) << x.dump();
  EXPECT_LE(x["missed_deadlines"].get<std::uint64_t>(), skipped + instants / 20) << x.dump();
  // The internal law's value was held instead, which is the client's law: the same trajectory.
  expect_same_csv(d / "des", d / "live");
}

TEST(LiveRun, ValidDatagramsResentToAnotherEndpointAreRefused) {
  const TempDir d("railcosim-live-");
  // Train 3's inbound datagrams (from rbc:0, valid, MACed) resent to train 2 and to rbc:0.
  const std::string floods =
      "live.floods=[{target: train:2, kind: replay, captured_at: train:3, rate: 2000, start: 2, duration: 1},"
      " {target: rbc:0, kind: replay, captured_at: train:3, rate: 2000, start: 2, duration: 1}]";
  des(paper(), d / "des", 4.0);
  const LiveResult r = live_run(kPaper, {floods}, d / "live", 4.0);
  const nlohmann::json& j = r.live;
  ASSERT_EQ(j["floods"].size(), 2u);
  const std::uint64_t to_train2 = j["floods"][0]["sent"].get<std::uint64_t>();
  const std::uint64_t to_rbc = j["floods"][1]["sent"].get<std::uint64_t>();
  EXPECT_GE(to_train2, 1800u);
  EXPECT_GE(to_rbc, 1800u);
  // At train 2: from rbc:0, valid MAC, fresh sequence for this receiver, but addressed to train 3.
  EXPECT_EQ(endpoint(j, "train:2")["rejected"]["replayed"].get<std::uint64_t>(), to_train2);
  EXPECT_EQ(endpoint(j, "train:2")["rejected_total"].get<std::uint64_t>(), to_train2);
  // At rbc:0: its own datagrams, valid, but for train 3.
  EXPECT_EQ(endpoint(j, "rbc:0")["rejected"]["replayed"].get<std::uint64_t>(), to_rbc);
  EXPECT_EQ(endpoint(j, "rbc:0")["rejected_total"].get<std::uint64_t>(), to_rbc);
  expect_same_csv(d / "des", d / "live");
}

TEST(LiveRun, ASpeedThatWouldTakeTooLongIsRefusedBeforeAnythingIsBound) {
  EXPECT_EQ(speed_problem(1.0, 1e7), "");
  EXPECT_EQ(speed_problem(0.001, 1e4), "");
  EXPECT_EQ(speed_problem(1e-300, 1.0), "--speed 1e-300: expected a speed in [0.001, 1e9]");
  EXPECT_EQ(speed_problem(2e9, 1.0), "--speed 2e+09: expected a speed in [0.001, 1e9]");
  EXPECT_EQ(speed_problem(0.5, 1e7), "--speed 0.5: 1e+07 s simulated would take 2e+07 s of wall-clock time; expected "
                                     "a speed >= 1 for this duration (a live run takes at most 1e7 s)");
  const TempDir d("railcosim-live-");
  LiveScenario s = load_live_scenario(kPaper, {}, 20.0, std::nullopt);
  scenarios::RunOptions o;
  o.out_dir = (d / "live").string();
  LiveOptions l;
  l.speed = 1e-300;
  EXPECT_THROW(run_live(std::move(s.scenario), o, l), std::invalid_argument);
  EXPECT_FALSE(fs::exists(d / "live"));
}

TEST(LiveRun, WithoutTheExternalControllerTheRunStopsAndLeavesNothing) {
  const TempDir d("railcosim-live-");
  LiveScenario s = load_live_scenario(kPaper, {"live.external_wait=0.3"}, 1.0, 2u);
  scenarios::RunOptions o;
  o.out_dir = (d / "live").string();
  o.write_report = false;
  LiveOptions l;
  l.external = 2;
  std::string endpoints_json, port;
  l.on_endpoints = [&](const std::string& path) {
    endpoints_json = path;
    const nlohmann::json j = nlohmann::json::parse(slurp(path));
    for (const auto& e : j["endpoints"]) {
      if (e["name"] == "train:2") port = std::to_string(e["port"].get<int>());
    }
  };
  try {
    run_live(std::move(s.scenario), o, l);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    // The port waited at, not a file that is gone with the run.
    ASSERT_FALSE(port.empty());
    EXPECT_EQ(std::string(e.what()), "no external controller registered for train 2 at 127.0.0.1:" + port +
                                         " (train:2) within live.external_wait (0.3 s); start the controller while "
                                         "the run waits, with the endpoints.json it names (\"railcosim: endpoints: "
                                         "PATH\"), which goes with the run");
    EXPECT_EQ(std::string(e.what()).find(endpoints_json), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(endpoints_json));
  EXPECT_FALSE(fs::exists(d / "live"));
  EXPECT_FALSE(fs::exists(d / ".live.partial"));
}

TEST(LiveRun, AStopSignalDuringAnEventUndoesTheRunAndIsThrownAsInterrupted) {
  const TempDir d("railcosim-live-");
  // The client answers nothing: the run waits in train 2's control request, inside an event (30 s
  // deadline), when the signal comes.
  const std::string client = "python3 " + (kSource / "tools/examples/external_controller.py").string() + " " +
                             (d / "live").string() + " --train 2 --idle 3 --skip-every 1 > " +
                             (d / "client.txt").string() + " 2>&1";
  auto done = std::async(std::launch::async, [&client] { return std::system(client.c_str()); });
  LiveScenario s = load_live_scenario(kPaper, {"live.control_deadline=30"}, 5.0, 2u);
  scenarios::RunOptions o;
  o.out_dir = (d / "live").string();
  o.write_report = false;
  LiveOptions l;
  l.external = 2;
  l.stop_signals = {SIGUSR1};
  std::thread signaller;
  l.on_endpoints = [&signaller](const std::string&) {
    signaller = std::thread([] {
      std::this_thread::sleep_for(std::chrono::seconds(1));
      ::kill(::getpid(), SIGUSR1);
    });
  };
  const auto started = std::chrono::steady_clock::now();
  int signal = 0;
  std::string other;
  try {
    run_live(std::move(s.scenario), o, l);
  } catch (const Interrupted& e) {
    signal = e.signal();
  } catch (const std::exception& e) {
    other = e.what();  // (a stop inside an event comes nested in the scheduler's EventError)
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (signaller.joinable()) signaller.join();
  done.get();
  EXPECT_EQ(signal, SIGUSR1) << other;
  EXPECT_LT(seconds, 10.0);  // the wait ended at the signal, not at its deadline
  EXPECT_FALSE(fs::exists(d / "live"));
  EXPECT_FALSE(fs::exists(d / ".live.partial"));
  EXPECT_NE(slurp(d / "client.txt").find("0 requests answered, 1 skipped"), std::string::npos) << slurp(d / "client.txt");
}

TEST(LiveRun, AnExternalControllerWithAContinuousHoldIsRefusedBeforeAnythingIsWritten) {
  const TempDir d("railcosim-live-");
  scenarios::RunOptions o;
  o.out_dir = (d / "live").string();
  LiveOptions l;
  l.external = 2;
  try {
    run_live(paper({"simulation.duration=1"}), o, l);  // not through load_live_scenario
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("it needs controller.hold: sampled"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "live"));
}

TEST(LiveRun, AKeyFileOthersCanReadIsRefusedBeforeAnythingIsWritten) {
  const TempDir d("railcosim-live-");
  const fs::path keys = d / "keys";
  std::ofstream(keys) << "leader " << std::string(64, '0') << "\n";
  ::chmod(keys.c_str(), 0644);
  scenarios::RunOptions o;
  o.out_dir = (d / "live").string();
  LiveOptions l;
  l.keys_path = keys.string();
  EXPECT_THROW(run_live(paper(), o, l), KeyFileError);
  EXPECT_FALSE(fs::exists(d / "live"));
  // A private file without every endpoint's key names the one missing.
  ::chmod(keys.c_str(), 0600);
  try {
    run_live(paper(), o, l);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no key for train:1"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "live"));
}

}  // namespace
}  // namespace railcosim::live
