// The identification-signal detector (paper, section 3.1) and its relay policies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "core/scheduler.h"
#include "net/gsmr_network.h"
#include "net/identification_process.h"
#include "net/ideal_network.h"

namespace railcosim::net {
namespace {

using core::milliseconds;
using core::Time;
using core::whole_seconds;

IdentificationParams params(RelayPolicy policy, Time tau_i, Time guard = Time::zero()) {
  IdentificationParams p;
  p.alpha = 2.0;
  p.epsilon = 0.1;
  p.tau_i = tau_i;
  p.guard = guard;
  p.policy = policy;
  p.warmup = whole_seconds(10);  // the signal reaches train 3 of the chain within ~3 (τ_I + delay)
  return p;
}

TEST(IdentificationSignal, IsPositiveAndStrictlyIncreasing) {
  const IdentificationParams p = params(RelayPolicy::always, whole_seconds(1));
  double previous = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double v = identification_signal(p, milliseconds(500 * k));
    ASSERT_GT(v, previous);
    previous = v;
  }
  EXPECT_DOUBLE_EQ(identification_signal(p, Time::zero()), std::log(2.0) + 0.1);
}

TEST(IdentificationDetector, FlagsOnlyAfterAClosedWindowWithoutIncreaseAndClearsOnTheNextOne) {
  IdentificationParams p = params(RelayPolicy::always, whole_seconds(1));
  p.warmup = Time::zero();
  IdentificationDetector d(1, p);
  EXPECT_TRUE(d.on_signal(milliseconds(100), 1.0));
  EXPECT_FALSE(d.on_signal(milliseconds(200), 1.0));  // equal: no increase
  EXPECT_FALSE(d.evaluate(milliseconds(1100)));        // window (0.1, 1.1] closed at its end
  EXPECT_EQ(d.deadline(), milliseconds(1100) + core::nanoseconds(1));
  EXPECT_TRUE(d.evaluate(d.deadline(), true));
  EXPECT_TRUE(d.on_signal(milliseconds(1500), 2.0));
  EXPECT_FALSE(d.evaluate(milliseconds(1500), false));
  ASSERT_EQ(d.changes().size(), 2u);
  EXPECT_TRUE(d.changes()[0].beta);
  EXPECT_TRUE(d.changes()[0].truly_cut_off);
  EXPECT_FALSE(d.changes()[1].beta);
  EXPECT_EQ(d.counts().true_positive, 1u);
}

TEST(IdentificationDetector, RelayPolicyDecidesWhetherATriggeringTrainRelays) {
  IdentificationDetector paper(1, params(RelayPolicy::when_not_triggering, whole_seconds(1)));
  IdentificationDetector always(1, params(RelayPolicy::always, whole_seconds(1)));
  IdentificationDetector change(1, params(RelayPolicy::on_change, whole_seconds(1)));
  EXPECT_FALSE(paper.should_relay(Time::zero(), true));
  EXPECT_TRUE(paper.should_relay(Time::zero(), false));
  EXPECT_TRUE(always.should_relay(Time::zero(), true));
  EXPECT_FALSE(change.should_relay(Time::zero(), false));
  change.on_signal(Time::zero(), 3.0);
  EXPECT_TRUE(change.should_relay(Time::zero(), true));
  change.mark_relayed(Time::zero());
  EXPECT_FALSE(change.should_relay(Time::zero(), false));
}

TEST(IdentificationParams, RejectsAlphaNotAboveOneWithAMessage) {
  IdentificationParams p;
  p.alpha = 1.0;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("alpha must be > 1"), std::string::npos);
  }
}

TEST(IdentificationNode, FeedsItsDetectorFromIdentificationsAndNamedPiggyBackedValuesOnly) {
  IdentificationNode node(2, params(RelayPolicy::piggyback, whole_seconds(1)), Time::zero());
  EXPECT_FALSE(node.receive(milliseconds(1), Message::make(kLeader, Time::zero(), LeaderState{5, 6, 7})));
  EXPECT_FALSE(node.receive(milliseconds(1), Message::make(1, Time::zero(), StateSample{})));
  EXPECT_FALSE(node.receive(milliseconds(1), Message::make(1, Time::zero(), Estimate{9.0, 9.0})));
  StateSample carrying;
  carrying.identification = 2.0;
  EXPECT_TRUE(node.receive(milliseconds(2), Message::make(1, Time::zero(), carrying)));
  EXPECT_EQ(node.best(), 2.0);
  EXPECT_TRUE(node.receive(milliseconds(3), Message::make(1, Time::zero(), Identification{3.0})));
  EXPECT_EQ(node.detector().counts().signals_received, 2u);
  // Piggyback: a triggered sample carries best() and counts as a relay.
  EXPECT_EQ(node.piggyback(milliseconds(4)), std::optional<double>(3.0));
  EXPECT_TRUE(node.detector().relayed());
  // The paper's rule at a τ_I tick: no relay while triggering.
  EXPECT_FALSE(node.relay(milliseconds(5), true).has_value());
  EXPECT_EQ(node.relay(milliseconds(5), false)->value, 3.0);
  IdentificationNode always(1, params(RelayPolicy::always, whole_seconds(1)), Time::zero());
  EXPECT_FALSE(always.piggyback(Time::zero()).has_value());
  EXPECT_TRUE(always.relay(Time::zero(), true).has_value());
}

TEST(IdentificationNode, TheLeaderEmitsI0OfTheTimeSinceTheStartOnTheTauIGrid) {
  const IdentificationParams p = params(RelayPolicy::always, milliseconds(500));
  const Time start = milliseconds(250);
  EXPECT_EQ(leader_emission(p, start, milliseconds(2250)).value, identification_signal(p, whole_seconds(2)));
  EXPECT_TRUE(is_identification_tick(p, start, milliseconds(750)));
  EXPECT_FALSE(is_identification_tick(p, start, milliseconds(500)));
  EXPECT_EQ(kind_of(Identification{}), MessageKind::identification);
  EXPECT_EQ(Message::make(kLeader, start, leader_emission(p, start, start), 31).size_bytes, 31u);
}

// A chain 0 -> 1 <-> 2 <-> 3 over deterministic GSM-R (4.8 kbit/s, fixed delays, no loss).
struct ChainRun {
  core::Scheduler scheduler;
  core::RandomStreams streams{1};
  Topology topology = Topology::chain(3);
  std::unique_ptr<DeliveryModel> network;
  PacketLog log{3};
  std::unique_ptr<IdentificationProcess> process;

  ChainRun(bool gsmr, GsmrConfig config, IdentificationParams p, Time h,
           IdentificationProcess::TriggeringFn trig, std::vector<AttackWindow> attacks = {}) {
    if (gsmr) {
      auto g = std::make_unique<GsmrNetwork>(scheduler, streams, topology, config);
      g->set_packet_log(&log);
      g->schedule_attacks(attacks);
      network = std::move(g);
    } else {
      network = std::make_unique<IdealNetwork>(scheduler, topology);
      network->set_packet_log(&log);
    }
    process = std::make_unique<IdentificationProcess>(scheduler, *network, topology, p, h,
                                                      std::move(trig), &log);
  }
};

TEST(IdentificationDetector, FlagsACutOffTrainWithinTauIPlusOneDeliveryTime) {
  const Time tau = whole_seconds(2);
  const Time onset = milliseconds(20'300);
  GsmrConfig c;  // deterministic defaults
  ChainRun run(true, c, params(RelayPolicy::always, tau), milliseconds(100),
               [](NodeId, Time) { return false; },
               {AttackWindow{AttackTarget::radio(3), onset, whole_seconds(40)}});
  run.scheduler.run_until(whole_seconds(60));
  const auto& g = static_cast<const GsmrNetwork&>(*run.network);
  const Time delivery = g.nominal_delay(2, 3, MessageKind::identification);
  const auto& changes = run.process->detector(3).changes();
  ASSERT_GE(changes.size(), 2u);
  EXPECT_TRUE(changes[0].beta);
  EXPECT_TRUE(changes[0].truly_cut_off);
  EXPECT_GE(changes[0].time, onset);
  EXPECT_LE(changes[0].time - onset, tau + delivery);
  EXPECT_FALSE(changes[1].beta);  // back to normal after the attack
  EXPECT_GE(changes[1].time, whole_seconds(40));
  EXPECT_TRUE(run.process->detector(1).changes().empty());
  EXPECT_TRUE(run.process->detector(2).changes().empty());
  EXPECT_EQ(run.process->counts().false_alarms, 0u);
  EXPECT_EQ(run.process->counts().detections, 1u);
  EXPECT_EQ(g.attacks()[0].classification, AttackClass::interruption);
  EXPECT_EQ(run.log.check(), "");
}

TEST(IdentificationDetector, NeverFlagsAConnectedTrainWhoseNeighboursAreMerelyNotTriggering) {
  // Paper case 3: nobody triggers for long stretches; relaying when not triggering keeps every
  // connected train's signal rising. Checked on the ideal network with the paper's window
  // W = τ_I and on deterministic GSM-R.
  // Triggering bursts never cover a relay tick (whole seconds): the neighbours are "merely not
  // triggering" at every relay opportunity (a neighbour triggering AT a tick is the next test).
  auto quiet_then_bursts = [](NodeId i, Time t) {
    const std::int64_t s = t.ns() / 1'000'000'000;  // second of the run
    const std::int64_t in = t.ns() % 1'000'000'000;
    return (s % 17) == static_cast<std::int64_t>(i) && in >= 300'000'000 && in < 600'000'000;
  };
  for (bool gsmr : {false, true}) {
    ChainRun run(gsmr, GsmrConfig{}, params(RelayPolicy::when_not_triggering, whole_seconds(1)),
                 milliseconds(100), quiet_then_bursts);
    run.scheduler.run_until(whole_seconds(300));
    const DetectorCounts c = run.process->counts();
    EXPECT_GT(c.evaluations, 8000u);
    EXPECT_EQ(c.false_positive, 0u) << (gsmr ? "gsmr" : "ideal");
    EXPECT_EQ(c.false_alarms, 0u);
    EXPECT_EQ(c.true_positive + c.false_negative, 0u);
  }
}

TEST(IdentificationDetector, PaperPolicyFalselyFlagsATrainWhoseOnlyUpstreamNeighbourKeepsTriggering) {
  // Train 1 (the only path from the leader to 2 and 3) triggers at every sample for 5 s.
  auto trig = [](NodeId i, Time t) { return i == 1 && t >= whole_seconds(10) && t < whole_seconds(15); };
  const Time tau = whole_seconds(1);
  ChainRun paper(false, {}, params(RelayPolicy::when_not_triggering, tau), milliseconds(100), trig);
  ChainRun piggy(false, {}, params(RelayPolicy::piggyback, tau), milliseconds(100), trig);
  ChainRun always(false, {}, params(RelayPolicy::always, tau), milliseconds(100), trig);
  for (ChainRun* r : {&paper, &piggy, &always}) r->scheduler.run_until(whole_seconds(30));
  EXPECT_GT(paper.process->counts().false_positive, 0u);
  EXPECT_TRUE(paper.process->detector(2).changes().at(0).beta);
  EXPECT_FALSE(paper.process->detector(2).changes().at(0).truly_cut_off);
  EXPECT_EQ(always.process->counts().false_positive, 0u);
  // Piggy-backing forwards a value as soon as it arrives while triggering, then falls back to
  // the τ_I grid: the grid relay repeats that value, so the neighbour waits up to 2 τ_I. With
  // W = τ_I this is a false alarm; a guard of τ_I removes it.
  EXPECT_GT(piggy.process->counts().false_alarms, 0u);
  ChainRun piggy_guarded(false, {}, params(RelayPolicy::piggyback, tau, tau), milliseconds(100), trig);
  piggy_guarded.scheduler.run_until(whole_seconds(30));
  EXPECT_EQ(piggy_guarded.process->counts().false_alarms, 0u);
}

TEST(IdentificationDetector, DelayJitterBeyondTheGuardCausesFalseAlarmsAndAGuardRemovesThem) {
  GsmrConfig c;
  c.uplink.extra_delay = c.downlink.extra_delay = ExtraDelayKind::uniform;
  c.uplink.extra_delay_seconds = c.downlink.extra_delay_seconds = 0.2;
  auto never = [](NodeId, Time) { return false; };
  ChainRun tight(true, c, params(RelayPolicy::always, whole_seconds(1)), milliseconds(100), never);
  // Jitter per path <= 0.2 s up + 0.2 s down; guard 0.5 s covers it.
  ChainRun guarded(true, c, params(RelayPolicy::always, whole_seconds(1), milliseconds(500)),
                   milliseconds(100), never);
  tight.scheduler.run_until(whole_seconds(300));
  guarded.scheduler.run_until(whole_seconds(300));
  EXPECT_GT(tight.process->counts().false_positive, 0u);
  EXPECT_EQ(guarded.process->counts().false_positive, 0u);
}

// The table behind docs/model.md §4: false-positive share of evaluations by relay policy,
// τ_I, guard and network, for a scripted triggering pattern (each follower triggers throughout
// 3 s blocks with probability 0.2). Pins the documented figures (seeded, deterministic) and the
// qualitative facts: `always` with W = τ_I on the ideal network has no false-positive time; the
// paper's policy has some.
TEST(IdentificationDetector, FalsePositiveTableByRelayPolicyTauAndNetwork) {
  struct Pin {
    int net;
    RelayPolicy policy;
    double share[4];  // (τ_I, guard) = (0.5, 0), (0.5, 0.5), (2, 0), (2, 0.5), as documented
    double tolerance;  // half a unit of the last documented digit
  };
  const Pin pins[] = {
      {0, RelayPolicy::when_not_triggering, {0.175, 0.154, 0.176, 0.156}, 5e-4},
      {0, RelayPolicy::piggyback, {0.021, 0.0018, 0.090, 0.070}, 5e-4},
      {0, RelayPolicy::always, {0, 0, 0, 0}, 0},
      {0, RelayPolicy::on_change, {0, 0, 0, 0}, 0},
      {1, RelayPolicy::when_not_triggering, {0.188, 0.165, 0.182, 0.161}, 5e-4},
      {1, RelayPolicy::piggyback, {0.028, 0, 0.041, 0.018}, 5e-4},
      {1, RelayPolicy::always, {0.0082, 0, 0.0070, 0.0037}, 5e-5},
      {1, RelayPolicy::on_change, {0.026, 0.0018, 0.016, 0.0013}, 5e-4},
      {2, RelayPolicy::when_not_triggering, {0.354, 0.193, 0.227, 0.172}, 5e-4},
      {2, RelayPolicy::piggyback, {0.204, 0.0117, 0.075, 0.0159}, 5e-4},
      {2, RelayPolicy::always, {0.254, 0.037, 0.079, 0.022}, 5e-4},
      {2, RelayPolicy::on_change, {0.238, 0.019, 0.090, 0.025}, 5e-4},
  };
  std::printf("network,policy,tau_i,guard,impairments,evaluations,false_positive_share,false_alarms,relays\n");
  for (int net = 0; net < 3; ++net) {
    for (RelayPolicy pol : {RelayPolicy::when_not_triggering, RelayPolicy::piggyback,
                            RelayPolicy::always, RelayPolicy::on_change}) {
      for (int tau_ms : {500, 2000}) {
        for (int guard_ms : {0, 500}) {
          GsmrConfig c;
          if (net == 2) c = GsmrConfig::realistic();
          const bool gsmr = net > 0;
          auto trig = [](NodeId i, Time t) {
            core::RandomStream r(static_cast<std::uint64_t>(t.ns() / 3'000'000'000) * 31 + i, "burst");
            return r.bernoulli(0.2);  // each follower triggers throughout some 3 s blocks
          };
          ChainRun run(gsmr, c, params(pol, milliseconds(tau_ms), milliseconds(guard_ms)),
                       milliseconds(100), trig);
          run.scheduler.run_until(whole_seconds(600));
          const DetectorCounts k = run.process->counts();
          const double share =
              static_cast<double>(k.false_positive) / static_cast<double>(k.evaluations);
          const int column = (tau_ms == 500 ? 0 : 2) + (guard_ms == 0 ? 0 : 1);
          for (const Pin& pin : pins) {
            if (pin.net == net && pin.policy == pol) {
              EXPECT_NEAR(share, pin.share[column], pin.tolerance + 1e-12)
                  << net << ' ' << to_string(pol) << ' ' << tau_ms << ' ' << guard_ms;
            }
          }
          if (net == 0 && pol == RelayPolicy::always && guard_ms == 0) {
            EXPECT_EQ(k.false_positive, 0u);  // the paper's W = τ_I, fixed τ_I grid
            EXPECT_EQ(k.false_alarms, 0u);
          }
          if (pol == RelayPolicy::when_not_triggering) {
            EXPECT_GT(k.false_positive, 0u);
          }
          std::printf("%s,%s,%.1f,%.1f,%s,%llu,%.5f,%llu,%llu\n",
                      net == 0 ? "ideal" : net == 1 ? "gsmr_deterministic" : "gsmr_realistic",
                      to_string(pol), tau_ms / 1000.0, guard_ms / 1000.0,
                      net == 2 ? "interference" : "none",
                      static_cast<unsigned long long>(k.evaluations),
                      static_cast<double>(k.false_positive) / static_cast<double>(k.evaluations),
                      static_cast<unsigned long long>(k.false_alarms),
                      static_cast<unsigned long long>(k.relays));
          EXPECT_EQ(run.log.check(), "");
        }
      }
    }
  }
}

// A DeliveryModel that forwards to another and remembers which receivers are attached.
class SpyNetwork final : public DeliveryModel {
 public:
  explicit SpyNetwork(DeliveryModel& inner, std::size_t nodes) : inner_(inner), attached(nodes, false) {}
  void attach(NodeId node, Receiver receiver) override {
    attached.at(node) = static_cast<bool>(receiver);
    inner_.attach(node, std::move(receiver));
  }
  std::uint64_t broadcast(Message message) override { return inner_.broadcast(message); }
  bool reaches_leader(NodeId follower) const override { return inner_.reaches_leader(follower); }

 private:
  DeliveryModel& inner_;

 public:
  std::vector<bool> attached;
};

TEST(IdentificationProcess, DestroyedMidRunLeavesNoEventAndNoReceiverPointingAtIt) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork gsmr(s, streams, Topology::chain(3), GsmrConfig{});
  SpyNetwork spy(gsmr, 4);
  std::unique_ptr<IdentificationProcess> process;
  std::size_t pending_after = 999;
  bool destroyed = false;
  // Destroyed from an event queued by the triggering function at 5.1 s, i.e. after that
  // instant's sampling tick and before the evaluation the tick schedules; identification
  // messages relayed at 5 s are still inside the GSM-R network then.
  auto trig = [&](NodeId, Time t) {
    if (t == milliseconds(5100) && !destroyed) {
      destroyed = true;
      s.schedule_at(t, [&] {
        const std::size_t in_network = s.pending();
        process.reset();
        pending_after = s.pending();
        EXPECT_LT(pending_after, in_network);
      });
    }
    return false;
  };
  process = std::make_unique<IdentificationProcess>(s, spy, Topology::chain(3),
                                                    params(RelayPolicy::always, whole_seconds(1)),
                                                    milliseconds(100), trig);
  s.run_until(milliseconds(5100));
  s.run_until(whole_seconds(20));  // the in-flight copies are delivered to no one
  EXPECT_TRUE(destroyed);
  EXPECT_EQ(process, nullptr);
  for (bool a : spy.attached) EXPECT_FALSE(a);
  // Only the network's deliveries of the messages sent before 5.1 s were left: all ran by now.
  EXPECT_GT(pending_after, 0u);
  EXPECT_EQ(s.pending(), 0u);
}

}  // namespace
}  // namespace railcosim::net
