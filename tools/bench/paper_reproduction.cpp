// Reproduces the section 4 experiments of the paper with trains::Fleet and prints one Markdown
// table row per run (docs/paper-reproduction.md is written from this output).
//   paper_reproduction            all runs
//   paper_reproduction --quick    20 s runs (smoke test)
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/sim_context.h"
#include "net/gsmr_network.h"
#include "net/ideal_network.h"
#include "trains/fleet.h"
#include "synthesis/gain_synthesis.h"

using namespace railcosim;

namespace {

struct GainChoice {
  std::string name;
  trains::ControlGains gains;
};

struct Run {
  std::string label;
  trains::FleetConfig config;
  bool attack = false;  // radio of train 3 denied on [30.5, 35.5) s and [60.5, 62.5) s over an ideal GSM-R
};

// The paper's harmonic gusts are normalised: F d reaches 4 m/s^2, far beyond what a CRH380
// can brake or pull (0.7 / ~0.3 m/s^2 at 60 m/s). In the realistic mode they are scaled by 1/100
// (|F d| <= 0.04 m/s^2) and each train also meets a physical 1-cos head-wind gust of 31.6 kN over
// 4 s (docs/sources.md section 4), at t = 40 + 5 i s.
void physical_gusts(trains::FleetConfig& c) {
  for (std::size_t i = 0; i < c.followers.size(); ++i) {
    trains::FollowerConfig& f = c.followers[i];
    f.harmonic.d0[0] *= 0.01;
    f.harmonic.d0[1] *= 0.01;
    const double t0 = 40.0 + 5.0 * static_cast<double>(i + 1);
    f.cosine_gusts = {{31.6e3, t0, t0 + 4.0}};
  }
}

trains::FleetSummary execute(const Run& run) {
  core::SimContext ctx(42);
  if (!run.attack) {
    net::IdealNetwork network(ctx.scheduler, run.config.topology);
    trains::Fleet fleet(ctx, network, run.config);
    return fleet.run();
  }
  net::GsmrNetwork network(ctx.scheduler, ctx.random, run.config.topology, net::GsmrConfig::ideal());
  net::PacketLog log(run.config.followers.size());
  network.set_packet_log(&log);
  network.schedule_attacks({{net::AttackTarget::radio(3), core::milliseconds(30500), core::milliseconds(35500)},
                            {net::AttackTarget::radio(3), core::milliseconds(60500), core::milliseconds(62500)}});
  trains::Fleet fleet(ctx, network, run.config);
  return fleet.run();
}

void print_row(const Run& run, const trains::FleetSummary& s) {
  std::printf("| %s |", run.label.c_str());
  if (s.diverged) {
    std::printf(" diverged at %.2f s | | | | | | |\n", s.diverged_at);
    return;
  }
  std::string pe, ve, sent, share, iet, peak, det;
  char buf[128];
  for (const trains::FollowerSummary& f : s.followers) {
    const char* sep = f.train == 1 ? "" : " / ";
    std::snprintf(buf, sizeof buf, "%s%.2g", sep, f.final_abs_position_error); pe += buf;
    std::snprintf(buf, sizeof buf, "%s%.2g", sep, f.final_abs_velocity_error); ve += buf;
    std::snprintf(buf, sizeof buf, "%s%llu", sep, static_cast<unsigned long long>(f.sent)); sent += buf;
    std::snprintf(buf, sizeof buf, "%s%.2f", sep, 100.0 * f.discarded_share); share += buf;
    std::snprintf(buf, sizeof buf, "%s%.3g", sep, f.min_inter_event); iet += buf;
    std::snprintf(buf, sizeof buf, "%s%.3g", sep, f.peak_abs_demand); peak += buf;
    std::snprintf(buf, sizeof buf, "%s%llu/%llu/%.3g", sep, static_cast<unsigned long long>(f.false_alarms),
                  static_cast<unsigned long long>(f.cut_offs), f.max_detection_delay);
    det += buf;
  }
  std::printf(" %s | %s | %s | %s | %s | %s | %s |\n", pe.c_str(), ve.c_str(), sent.c_str(),
              share.c_str(), iet.c_str(), peak.c_str(), det.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const core::Time duration = core::whole_seconds(quick ? 20 : 100);

  std::vector<GainChoice> gains;
  {
    const synthesis::SynthesisResult syn = synthesis::synthesize(synthesis::paper_example());
    trains::ControlGains g;
    if (syn.feasible) {
      g.k = {syn.K(0, 0), syn.K(0, 1)};
      g.l = {syn.L(0, 0), syn.L(1, 0)};
      std::printf("synthesized: K = [%.6g %.6g], L = [%.6g; %.6g], certified rho_M = %.3g\n",
                  g.k[0], g.k[1], g.l[0], g.l[1], syn.max_certified_rho_M);
      gains.push_back({"synth", g});
    } else {
      std::printf("synthesis failed: %s\n", syn.message.c_str());
    }
    trains::ControlGains p;
    p.k = {864.8314, 767.2462};  // printed K with the sign flipped for u = -K x̂
    p.l = {-1.2269, 0.2324};     // printed L (unstable under either sign)
    gains.push_back({"paper K(-), L", p});
    if (syn.feasible) {
      trains::ControlGains q = p;
      q.l = {syn.L(0, 0), syn.L(1, 0)};
      gains.push_back({"paper K(-), synth L", q});
    }
    gains.push_back({"provisional", trains::ControlGains{}});
  }

  std::vector<Run> runs;
  for (const GainChoice& g : gains) {
    for (trains::TrainMode mode : {trains::TrainMode::ideal, trains::TrainMode::realistic}) {
      // Every run starts from the paper's example with these gains and this train mode.
      const auto base_run = [&] {
        Run r;
        r.config = trains::FleetConfig::paper_example();
        r.config.duration = duration;
        r.config.gains = g.gains;
        r.config.mode = mode;
        r.config.record_period = core::Time::zero();
        return r;
      };
      for (double h : {0.001, 0.01}) {
        for (trains::DobMode dob : {trains::DobMode::local, trains::DobMode::none, trains::DobMode::literal}) {
          if (dob != trains::DobMode::local && (h != 0.001 || mode != trains::TrainMode::ideal)) continue;
          Run r = base_run();
          r.config.dob = dob;
          r.config.sampling_period = core::Time::from_seconds(h);
          r.config.identification.guard = r.config.sampling_period;
          char label[160];
          std::snprintf(label, sizeof label, "%s, %s, h=%g, DOB %s", g.name.c_str(),
                        trains::to_string(mode), h, trains::to_string(dob));
          r.label = label;
          runs.push_back(r);
        }
      }
      // Fixed threshold (Table 2), h = 1 ms.
      Run f = base_run();
      f.config.amets.law = trains::ThresholdLaw::fixed;
      f.label = g.name + ", " + trains::to_string(mode) + ", h=0.001, fixed threshold 0.175";
      runs.push_back(f);
      // Continuous operation.
      for (trains::LeaderAcceleration la :
           {trains::LeaderAcceleration::feedforward, trains::LeaderAcceleration::unknown_input}) {
        Run c = base_run();
        c.config.leader = trains::LeaderProfile::continuous_operation(60.0);
        c.config.leader_acceleration = la;
        c.label = g.name + ", " + trains::to_string(mode) + ", continuous operation, a0 " + trains::to_string(la);
        runs.push_back(c);
      }
      // Attack on train 3.
      for (trains::AttackObserver ao : {trains::AttackObserver::memory, trains::AttackObserver::open_loop}) {
        Run a = base_run();
        a.config.attack_observer = ao;
        a.attack = true;
        a.label = g.name + ", " + trains::to_string(mode) + ", attack on train 3, observer " + trains::to_string(ao);
        runs.push_back(a);
      }
    }
  }

  std::printf("\n| run | final abs position error (m), trains 1/2/3 | final abs velocity error (m/s) | "
              "state samples sent | discarded %% | min inter-event (s) | peak abs demand (m/s^2) | "
              "false alarms / cut-offs / max detection delay (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (Run& r : runs) {
    if (r.config.mode == trains::TrainMode::realistic) physical_gusts(r.config);
    print_row(r, execute(r));
  }
  return 0;
}
