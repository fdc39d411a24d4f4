#include "live/live_run.h"

#include <openssl/rand.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "live/endpoints.h"
#include "live/flood.h"
#include "live/key_ring.h"
#include "live/live_network.h"
#include "live/pacer.h"
#include "outputs/output_writer.h"
#include "outputs/run_folder_marker.h"
#include "scenarios/simulation.h"

namespace railcosim::live {
namespace {
namespace fs = std::filesystem;

nlohmann::json percentiles(std::vector<double> v) {
  nlohmann::json j;
  j["count"] = v.size();
  j["p50"] = quantile(v, 0.5);
  j["p99"] = quantile(v, 0.99);
  j["max"] = v.empty() ? 0.0 : v.back();  // sorted by quantile()
  return j;
}

nlohmann::json percentiles(const net::LatencyHistogram& h) {
  nlohmann::json j;
  j["count"] = h.count();
  j["p50"] = static_cast<double>(h.percentile_ns(50)) / 1e9;
  j["p99"] = static_cast<double>(h.percentile_ns(99)) / 1e9;
  j["max"] = static_cast<double>(h.max_ns()) / 1e9;
  return j;
}

nlohmann::json endpoint_json(EndpointId id, std::uint16_t port, const EndpointStats& s, std::uint64_t kernel_drops) {
  nlohmann::json j;
  j["name"] = endpoint_name(id);
  j["id"] = id;
  j["port"] = port;
  j["sent"] = s.sent;
  j["received"] = s.received;
  j["accepted"] = s.accepted;
  nlohmann::json rejected = nlohmann::json::object();
  for (std::size_t r = 0; r < kRejections; ++r) rejected[to_string(static_cast<Rejection>(r))] = s.rejected[r];
  j["rejected"] = rejected;
  j["rejected_total"] = s.rejected_total();
  j["socket_errors"] = s.socket_errors;
  j["kernel_drops"] = kernel_drops;
  if (is_train(id)) {
    j["delivered"] = s.delivered;
    j["late"] = s.late;
    j["missing"] = s.missing;
    j["expired"] = s.expired;
    j["unused"] = s.unused;
    j["lateness_s"] = percentiles(s.lateness_s);
  }
  return j;
}

// A stop signal during an event comes nested in the scheduler's EventError: the run was stopped,
// it did not fail. Throws that Interrupted; returns for anything else.
void rethrow_interruption(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    try {
      std::rethrow_if_nested(e);
    } catch (const Interrupted&) {
      throw;
    } catch (...) {
    }
  } catch (...) {
  }
}

// Whether `file` is somewhere in folder `dir` (a symbolic link at the end of `file` not followed:
// the link is what goes with the folder).
bool inside(const fs::path& file, const fs::path& dir) {
  std::error_code e;
  const fs::path f = fs::weakly_canonical(file.parent_path(), e) / file.filename();
  const fs::path d = fs::weakly_canonical(dir, e);
  const auto [in_d, in_f] = std::mismatch(d.begin(), d.end(), f.begin(), f.end());
  return in_d == d.end() && in_f != f.end();
}

std::vector<EndpointId> all_endpoints(const scenarios::Scenario& s, const std::optional<std::uint32_t>& external) {
  std::vector<EndpointId> ids = node_endpoints(s.followers.size(), s.network.rbc_of);
  if (external) ids.push_back(external_endpoint(*external));
  return ids;
}

}  // namespace

LiveResult run_live(scenarios::Scenario scenario, scenarios::RunOptions options, const LiveOptions& live) {
  if (const std::string p = speed_problem(live.speed, scenario.simulation.duration_s); !p.empty()) throw std::invalid_argument(p);
  if (!scenario.platoons.empty() || scenario.network.line.enabled) {
    // The endpoints relay by a fixed topology and RBC map; several platoons and RBC handovers by
    // position would need both to change during the run. (load_live_scenario refuses such a
    // scenario at its key first; this guards other callers.)
    throw std::invalid_argument("a live run has one platoon on a fixed RBC map: this scenario has " +
                                (scenario.platoons.empty() ? std::string("network.line (handovers by position)")
                                                           : std::to_string(scenario.platoons.size()) + " platoons"));
  }
  const scenarios::LiveSpec& spec = scenario.live;
  nlohmann::json notes = live.notes;
  if (live.external) {
    if (*live.external < 1 || *live.external > scenario.followers.size()) {
      throw std::invalid_argument("--external " + std::to_string(*live.external) + ": no such follower (1.." +
                                  std::to_string(scenario.followers.size()) + ")");
    }
    // Set before validation (load_live_scenario), not here: scenario.yaml must be what ran.
    if (scenario.controller.hold != "sampled") {
      throw std::invalid_argument("an external controller answers at sampling instants: it needs controller.hold: "
                                  "sampled (load_live_scenario sets it)");
    }
  }
  // Keys: a given file (checked), or fresh ones written into the run folder.
  const bool generated = live.keys_path.empty();
  KeyRing keys = generated ? KeyRing::generate(all_endpoints(scenario, live.external)) : KeyRing::load(live.keys_path);
  // Whether the run folder holds the key file, DIR/live.keys: generated keys, and a given file
  // inside the folder --force replaces (it would go with the old folder: its keys are copied).
  bool keys_in_folder = generated;

  EndpointsConfig ec;
  ec.keys = keys;
  {
    // A fresh session per run: datagrams of an earlier run with the same key file are refused.
    std::uint64_t session = 0;
    if (RAND_bytes(reinterpret_cast<unsigned char*>(&session), sizeof session) != 1) {
      throw std::runtime_error("live: cannot draw a session id (OpenSSL RAND_bytes failed)");
    }
    ec.session = session;
  }
  const std::uint64_t session = ec.session;
  const trains::FleetConfig fleet_config = scenarios::make_fleet_config(scenario);
  ec.topology = fleet_config.topology;
  ec.rbc_of = scenarios::make_network_config(scenario).rbc_of;
  if (live.external) ec.external.insert(*live.external);
  ec.stop_signals = live.stop_signals;
  std::vector<EndpointId> flood_targets, flood_sources;
  for (const scenarios::FloodSpec& f : spec.floods) {
    const std::optional<EndpointId> target = parse_endpoint_name(f.target);
    const std::optional<EndpointId> source = parse_endpoint_name(f.captured_at.empty() ? f.target : f.captured_at);
    if (!target || !source) throw std::invalid_argument("live.floods: unknown endpoint " + f.target + " " + f.captured_at);
    flood_targets.push_back(*target);
    flood_sources.push_back(*source);
    if (f.kind == "replay") ec.capture.insert(*source);
  }
  Endpoints endpoints(std::move(ec));
  // Declared after the endpoints, so destroyed (threads joined) before them: a replay flood reads
  // the endpoints' captures.
  std::vector<std::unique_ptr<Flood>> floods;
  std::vector<EndpointId> senders;
  for (const auto& [id, port] : endpoints.ports()) senders.push_back(id);
  for (std::size_t i = 0; i < spec.floods.size(); ++i) {
    const scenarios::FloodSpec& f = spec.floods[i];
    FloodPlan plan;
    plan.target = flood_targets[i];
    plan.kind = f.kind == "replay" ? FloodKind::replay : FloodKind::junk;
    plan.rate = f.rate;
    plan.start_s = f.start_s;
    plan.duration_s = f.duration_s;
    plan.max_datagrams = f.max_datagrams;
    plan.seed = f.seed;
    floods.push_back(std::make_unique<Flood>(plan, endpoints.port(plan.target), senders));
  }

  Pacer pacer(live.speed, spec.late_tolerance_s, &endpoints);
  std::uint64_t control_requests = 0, control_missed = 0;
  auto start_clock = [&](std::int64_t t_ns) {
    pacer.start(t_ns);
    for (std::size_t i = 0; i < floods.size(); ++i) {
      const EndpointId source = flood_sources[i];
      const auto begin = pacer.due(t_ns + static_cast<std::int64_t>(floods[i]->plan().start_s * 1e9));
      floods[i]->start(begin, live.speed, [&endpoints, source] { return endpoints.captured(source); });
    }
  };
  options.pace = [&](std::int64_t t_ns) {
    if (!pacer.started()) start_clock(t_ns);
    pacer.pace(t_ns);
  };

  outputs::RunHooks hooks;
  const LiveTiming timing{spec.late_tolerance_s, spec.max_wait_s};
  hooks.simulation.wrap_network = [&](core::SimContext& ctx, net::DeliveryModel& inner, const net::Topology&) {
    // Owned by the simulation, which is gone before before_commit: nothing here may keep it.
    return std::unique_ptr<net::DeliveryModel>(std::make_unique<LiveNetwork>(ctx, inner, endpoints, pacer, timing));
  };
  const double deadline_s = spec.control_deadline_s;
  if (live.external) {
    hooks.simulation.on_fleet = [&](trains::Fleet& fleet) {
      fleet.set_control_source(*live.external, [&, deadline_s](const trains::ControlRequest& r) {
        ++control_requests;
        const auto deadline = WallClock::now() + std::chrono::duration_cast<WallClock::duration>(
                                                     std::chrono::duration<double>(deadline_s));
        const std::optional<double> u = endpoints.control(r, deadline);
        if (!u) ++control_missed;
        return u.value_or(r.internal);
      });
    };
  }
  bool created_out = false;
  fs::path out_dir, folder;  // folder: where endpoints.json and the keys are while the run goes
  const std::string external_key_file = live.external ? "external-" + std::to_string(*live.external) + ".key" : "";
  auto endpoints_json = [&] {
    nlohmann::json j;
    j["host"] = "127.0.0.1";
    j["pid"] = static_cast<long>(::getpid());
    j["session"] = std::to_string(session);  // a string: JSON numbers lose u64 precision in many readers
    j["speed"] = live.speed;
    j["keys"] = keys_in_folder ? (folder / "live.keys").string() : fs::absolute(live.keys_path).string();
    j["external"] = live.external ? nlohmann::json(*live.external) : nlohmann::json(nullptr);
    j["external_key"] = live.external ? nlohmann::json((folder / external_key_file).string()) : nlohmann::json(nullptr);
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [id, port] : endpoints.ports()) list.push_back({{"name", endpoint_name(id)}, {"id", id}, {"port", port}});
    j["endpoints"] = list;
    return j.dump(2) + "\n";
  };
  hooks.on_started = [&](const std::string& out, const std::string& tmp) {
    out_dir = fs::absolute(out);
    // endpoints.json now, before the simulation, in DIR if DIR is new (then ours: marked as a run
    // folder so that --force may replace it, removed if the run fails). An existing DIR (--force)
    // is left untouched until the commit: the files are then only in the temporary folder, whose
    // path on_endpoints reports.
    std::error_code e;
    const bool exists = fs::exists(fs::symlink_status(out_dir, e));
    if (!exists) {
      fs::create_directory(out_dir, e);
      if (e) throw outputs::WriteError("cannot create " + out_dir.string() + ": " + e.message());
      created_out = true;
      outputs::write_file_atomically((out_dir / ".railcosim-run").string(),
                                     "railcosim run folder, being written by railcosim live (docs/live.md)\n");
    }
    folder = exists ? fs::absolute(tmp) : out_dir;
    if (exists && !generated && inside(fs::absolute(live.keys_path), out_dir)) keys_in_folder = true;
    std::vector<fs::path> places{fs::path(tmp)};
    if (!exists) places.push_back(out_dir);
    for (const fs::path& place : places) {
      try {
        // Both places are folders this run has just created: save() never replaces a file.
        if (keys_in_folder) keys.save((place / "live.keys").string());
        if (live.external) {
          // The controller's process gets the key of its link only.
          KeyRing own;
          own.set(external_endpoint(*live.external), *keys.find(external_endpoint(*live.external)));
          own.save((place / external_key_file).string());
        }
      } catch (const KeyFileError& k) {
        throw outputs::WriteError(k.what());
      }
    }
    // Naming the key files where they are now; before_commit rewrites the temporary folder's copy
    // to name the final folder's.
    const std::string text = endpoints_json();
    outputs::write_file_atomically((fs::path(tmp) / "endpoints.json").string(), text);
    if (!exists) outputs::write_file_atomically((out_dir / "endpoints.json").string(), text);
    if (live.on_endpoints) live.on_endpoints((folder / "endpoints.json").string());
    if (live.external &&
        !endpoints.wait_client(*live.external,
                               WallClock::now() + std::chrono::duration_cast<WallClock::duration>(
                                                      std::chrono::duration<double>(spec.external_wait_s)))) {
      // The folder with endpoints.json goes with the failed run: the message names the port itself.
      const EndpointId train = train_endpoint(*live.external);
      char wait[32];
      std::snprintf(wait, sizeof wait, "%g", spec.external_wait_s);
      throw std::runtime_error("no external controller registered for train " + std::to_string(*live.external) +
                               " at 127.0.0.1:" + std::to_string(endpoints.port(train)) + " (" + endpoint_name(train) +
                               ") within live.external_wait (" + wait +
                               " s); start the controller while the run waits, with the endpoints.json it names "
                               "(\"railcosim: endpoints: PATH\"), which goes with the run");
    }
  };
  nlohmann::json result;
  hooks.before_commit = [&](const std::string& tmp, outputs::RunRecord& record) {
    folder = out_dir;
    outputs::write_file_atomically((fs::path(tmp) / "endpoints.json").string(), endpoints_json());
    for (auto& fl : floods) fl->stop();
    nlohmann::json flood_list = nlohmann::json::array();
    for (auto& fl : floods) {
      const FloodResult r = fl->finish();
      nlohmann::json j;
      j["target"] = endpoint_name(fl->plan().target);
      j["kind"] = fl->plan().kind == FloodKind::junk ? "junk" : "replay";
      j["rate"] = fl->plan().rate;
      j["start_s"] = fl->plan().start_s;
      j["duration_s"] = fl->plan().duration_s;
      j["sent"] = r.sent;
      j["send_errors"] = r.send_errors;
      j["wall_s"] = r.wall_s;
      if (fl->plan().kind == FloodKind::junk) {
        nlohmann::json expected = nlohmann::json::object();
        for (std::size_t k = 0; k < kRejections; ++k) expected[to_string(static_cast<Rejection>(k))] = r.expected[k];
        j["expected_rejections"] = expected;
      } else {
        j["captured_at"] = endpoint_name(flood_sources[static_cast<std::size_t>(&fl - floods.data())]);
        j["replayable"] = r.replayable;
      }
      flood_list.push_back(j);
    }
    endpoints.poll();  // what the floods sent last
    // What is still in an inbox was sent but never delivered by the model (dropped, or in flight at the end).
    endpoints.forget_sent_before(std::numeric_limits<std::int64_t>::max());
    nlohmann::json list = nlohmann::json::array();
    const auto ports = endpoints.ports();
    const auto stats = endpoints.stats();
    const std::map<std::uint16_t, std::uint64_t> drops = kernel_drops();
    for (std::size_t i = 0; i < stats.size(); ++i) {
      const auto d = drops.find(ports[i].second);
      list.push_back(endpoint_json(stats[i].first, ports[i].second, stats[i].second, d == drops.end() ? 0 : d->second));
    }
    result["receive_buffer_bytes"] = endpoints.receive_buffer_bytes();
    result["speed"] = live.speed;
    result["duration_s"] = scenario.simulation.duration_s;
    result["late_tolerance_s"] = spec.late_tolerance_s;
    result["max_wait_s"] = spec.max_wait_s;
    result["wire_version"] = kLiveWireVersion;
    result["endpoints"] = list;
    nlohmann::json pacing;
    pacing["events"] = pacer.events();
    pacing["overruns"] = pacer.overruns();
    pacing["lag_s"] = percentiles(pacer.lags());
    result["pacing"] = pacing;
    result["floods"] = flood_list;
    result["content_mismatches"] = endpoints.mismatches();
    if (live.external) {
      result["external"] = {{"train", *live.external},
                             {"requests", control_requests},
                             {"missed_deadlines", control_missed},
                             {"deadline_s", deadline_s}};
    } else {
      result["external"] = nullptr;
    }
    result["notes"] = notes;
    outputs::write_file_atomically((fs::path(tmp) / "live.json").string(), result.dump(2) + "\n");
    record.files.emplace_back("endpoints.json");
    record.files.emplace_back("live.json");
    if (keys_in_folder) record.files.emplace_back("live.keys");
    if (live.external) record.files.emplace_back(external_key_file);
    record.live = result;
  };
  LiveResult r;
  try {
    r.record = outputs::run_scenario(scenario, options, hooks);
    r.live = result;
  } catch (...) {
    for (auto& fl : floods) {
      fl->stop();
      fl->finish();
    }
    std::error_code e;
    // Only what this run created: a file the user put into DIR meanwhile (the commit refuses
    // then) stays, and so does DIR with it.
    if (created_out) {
      const std::vector<std::string> theirs = outputs::foreign_entries(out_dir, e);
      if (!e && theirs.empty()) {
        fs::remove_all(out_dir, e);
      } else if (!e) {
        std::vector<fs::path> ours;
        for (fs::directory_iterator it(out_dir, e), end; !e && it != end; it.increment(e)) {
          std::string name = it->path().filename().string();
          if (fs::is_directory(it->symlink_status(e))) name += "/";  // as foreign_entries names a folder
          if (std::find(theirs.begin(), theirs.end(), name) == theirs.end()) ours.push_back(it->path());
        }
        for (const fs::path& p : ours) fs::remove_all(p, e);
      }
    }
    rethrow_interruption(std::current_exception());
    throw;
  }
  // Committed. A signal that came while the outputs were written did not stop that (nothing polls
  // then): the caller hears of it.
  try {
    endpoints.poll();
  } catch (const Interrupted& i) {
    r.signal_after_end = i.signal();
  }
  return r;
}

}  // namespace railcosim::live
