// A follower agent stepped by hand, without a Fleet: scripted messages, and a replay of the
// exact inputs one follower saw inside a Fleet (the agent must decide the same, bit for bit).
#include <gtest/gtest.h>

#include <bit>
#include <memory>
#include <utility>
#include <vector>

#include "core/sim_context.h"
#include "net/ideal_network.h"
#include "net/topology.h"
#include "trains/agent.h"
#include "trains/fleet.h"

namespace railcosim::trains {
namespace {

using core::milliseconds;
using core::Time;
using core::whole_seconds;

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// An IdealNetwork that remembers every broadcast (with its id) and every copy delivered to
// `watched`, in order, with the delivery instant.
class RecordingNetwork final : public net::DeliveryModel {
 public:
  struct Delivery {
    Time at;
    net::Message message;
  };
  RecordingNetwork(core::Scheduler& s, const net::Topology& topology, net::NodeId watched)
      : scheduler_(s), inner_(s, topology), watched_(watched) {}
  void attach(net::NodeId node, Receiver receiver) override {
    if (node != watched_) {
      inner_.attach(node, std::move(receiver));
      return;
    }
    inner_.attach(node, [this, r = std::move(receiver)](const net::Message& m) {
      delivered.push_back({scheduler_.now(), m});
      r(m);
    });
  }
  std::uint64_t broadcast(net::Message m) override {
    m.id = inner_.broadcast(m);
    m.sent_at = scheduler_.now();
    sent.push_back(m);
    return m.id;
  }

  std::vector<net::Message> sent;
  std::vector<Delivery> delivered;

 private:
  core::Scheduler& scheduler_;
  net::IdealNetwork inner_;
  net::NodeId watched_;
};

TEST(Agent, ReplayingTheFleetsInputsReproducesItsDecisionsAndStateBitForBit) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = whole_seconds(20);
  config.record_period = Time::zero();
  for (net::NodeId watched : {1u, 3u}) {
    core::SimContext ctx(5);
    RecordingNetwork network(ctx.scheduler, config.topology, watched);
    Fleet fleet(ctx, network, config);
    const FleetSummary summary = fleet.run();

    Agent agent(agent_params(config, watched, Time::zero()));
    std::size_t next_delivery = 0;
    std::vector<net::Message> own;  // what the fleet broadcast for `watched`, in order
    for (const net::Message& m : network.sent) {
      if (m.source == watched) own.push_back(m);
    }
    std::size_t next_own = 0;
    std::uint64_t triggers = 0;
    const Time h = config.sampling_period;
    for (std::int64_t k = 0; h * k <= config.duration; ++k) {
      const Time t = h * k;
      agent.propagate(t, k > 0);
      const Decision d = agent.decide(t, config.amets, config.hybrid_period, false);
      if (d.sends()) {
        ASSERT_LT(next_own + 1, own.size());
        const net::Message& s = own[next_own++];
        const net::Message& e = own[next_own++];
        ASSERT_EQ(s.sampled_at, t);
        const auto& sample = std::get<net::StateSample>(s.body);
        EXPECT_TRUE(same(sample.position, d.sample->position)) << t.to_string();
        EXPECT_TRUE(same(sample.velocity, d.sample->velocity));
        EXPECT_TRUE(same(sample.leader_acceleration, d.sample->leader_acceleration));
        EXPECT_EQ(sample.leader_acceleration_at, d.sample->leader_acceleration_at);
        const auto& estimate = std::get<net::Estimate>(e.body);
        EXPECT_TRUE(same(estimate.position, d.estimate->position));
        EXPECT_TRUE(same(estimate.velocity, d.estimate->velocity));
        if (d.action == Decision::Action::trigger) ++triggers;
      }
      if (t % config.identification.tau_i == Time::zero()) {
        const std::optional<net::Identification> relay = agent.identification_relay(t);
        ASSERT_TRUE(relay.has_value());  // policy `always`
        ASSERT_LT(next_own, own.size());
        const net::Message& r = own[next_own++];
        ASSERT_EQ(r.sampled_at, t);
        EXPECT_TRUE(same(std::get<net::Identification>(r.body).value, relay->value));
      }
      // Ideal network: what was sent at t is delivered at t, after the sampling instant.
      while (next_delivery < network.delivered.size() && network.delivered[next_delivery].at == t) {
        agent.receive(t, network.delivered[next_delivery++].message);
      }
    }
    EXPECT_EQ(next_delivery, network.delivered.size());
    EXPECT_EQ(next_own, own.size());
    const FollowerSummary& fs = summary.followers[watched - 1];
    const FollowerSummary as = agent.summary(config.duration);
    EXPECT_EQ(as.sent, fs.sent);
    EXPECT_EQ(as.suppressed, fs.suppressed);
    EXPECT_EQ(as.samples, fs.samples);
    EXPECT_GT(triggers, 10u);
    EXPECT_GT(fs.suppressed, fs.sent);  // AMETS discards most samples
    const Eigen::VectorXd& z = fleet.state(watched);
    ASSERT_EQ(z.size(), agent.state().z.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) EXPECT_TRUE(same(z(i), agent.state().z(i))) << i;
    EXPECT_EQ(&fleet.agent(watched).model(), &fleet.model(watched));
  }
}

// A one-follower fleet: the follower listens to the leader only.
FleetConfig single() {
  FleetConfig config = FleetConfig::paper_example();
  config.topology = net::Topology::chain(1);
  config.followers.resize(1);
  return config;
}
Agent first_follower(const FleetConfig& config) { return Agent(agent_params(config, 1, Time::zero())); }

net::Message leader_state(Time t, double pos, double vel, double acc) {
  return net::Message::make(net::kLeader, t, net::LeaderState{pos, vel, acc});
}

TEST(Agent, ScriptedMessagesDriveHelloWaitMemoryFillAtTimeZeroAndSuppression) {
  const FleetConfig config = single();
  Agent agent = first_follower(config);
  ASSERT_EQ(agent.params().sources, std::vector<net::NodeId>{net::kLeader});
  const Time h = config.sampling_period;
  agent.propagate(Time::zero(), false);
  Decision d = agent.decide(Time::zero(), config.amets, config.hybrid_period, false);
  EXPECT_EQ(d.action, Decision::Action::hello);
  EXPECT_EQ(d.sample->position, 16000.0 + 8000.0);  // S_1(0) + 1 s
  EXPECT_EQ(d.sample->velocity, 55.0);
  EXPECT_FALSE(d.sample->leader_acceleration_at.has_value());
  EXPECT_FALSE(d.sample->identification.has_value());  // policy `always`: nothing piggy-backed
  // Nothing heard from the leader yet: no evaluation.
  agent.propagate(h, true);
  EXPECT_EQ(agent.decide(h, config.amets, config.hybrid_period, false).action, Decision::Action::none);
  EXPECT_FALSE(agent.evaluates_detector());
  // An estimate from a train that is not a source, and the leader's sample of t = 0 (delivered
  // now): only the latter counts.
  agent.receive(h, net::Message::make(2, h, net::Estimate{1.0, 2.0}));
  agent.receive(h, leader_state(Time::zero(), 24000.0, 60.0, 0.25));
  EXPECT_EQ(agent.state().a0, 0.25);
  EXPECT_EQ(agent.state().a0_at, Time::zero());
  agent.propagate(h * 2, true);
  EXPECT_TRUE(agent.evaluates_detector());
  d = agent.decide(h * 2, config.amets, config.hybrid_period, false);
  // The memory now holds θ_1(0) exactly (eq. 13: filled at t_0, the hello): the own x_1(0) minus
  // the leader's sample of t_0.
  ASSERT_EQ(agent.state().memory.stored(), 1u);
  EXPECT_EQ(agent.state().memory.newest()[0], 0.0);
  EXPECT_EQ(agent.state().memory.newest()[1], 55.0 - 60.0);
  // The fill is announced at once (its estimate carries the new θ_mem in q), and stored once.
  EXPECT_EQ(d.action, Decision::Action::trigger);
  EXPECT_DOUBLE_EQ(d.estimate->correction_input, 1.0 * 0.0 + 1.0 * (55.0 - 60.0));
  // θ has barely moved since t_0: eq. (12) does not fire.
  agent.propagate(h * 3, true);
  d = agent.decide(h * 3, config.amets, config.hybrid_period, false);
  EXPECT_EQ(d.action, Decision::Action::suppressed);
  EXPECT_GT(agent.state().threshold.value(), 0.0);
  // A leader sample that moves θ by far more than the threshold allows fires it; an older one
  // arriving late changes neither the sample nor â0.
  const double hs = h.seconds();
  agent.receive(h * 3, leader_state(h * 3, 24000.0 + 60.0 * 3 * hs + 50.0, 60.0, 0.5));
  agent.receive(h * 3, leader_state(h, 0.0, 0.0, 9.0));
  EXPECT_EQ(agent.state().a0, 0.5);
  EXPECT_EQ(agent.state().latest[0].pos, 24000.0 + 60.0 * 3 * hs + 50.0);
  agent.propagate(h * 4, true);
  d = agent.decide(h * 4, config.amets, config.hybrid_period, false);
  EXPECT_EQ(d.action, Decision::Action::trigger);
  EXPECT_EQ(d.sample->leader_acceleration, 0.5);
  EXPECT_EQ(d.sample->leader_acceleration_at, h * 3);  // â0 is relayed with its stamp
  EXPECT_EQ(agent.state().memory.stored(), 2u);
  const FollowerSummary s = agent.summary(h * 4);
  EXPECT_EQ(s.sent, 3u);  // the hello, the fill and the trigger
  EXPECT_EQ(s.samples, 4u);  // the hello counts: sent + suppressed = samples
  EXPECT_EQ(s.suppressed, 1u);
}

// The agent's model reads its spec from the agent's own AgentParams: a move (a vector growing,
// a move assignment) must re-point it, or the moved agent reads a destroyed agent's spec.
TEST(Agent, AMovedAgentWhoseSourceIsDestroyedStepsBitIdenticallyToOneNeverMoved) {
  const FleetConfig config = single();
  Agent still = first_follower(config);
  auto source = std::make_unique<Agent>(first_follower(config));
  Agent moved(std::move(*source));
  source.reset();
  Agent assigned = first_follower(config);
  {
    Agent temporary = first_follower(config);
    assigned = std::move(temporary);
  }
  for (const Agent* a : {&still, &moved, &assigned}) EXPECT_EQ(&a->model().spec(), &a->params().model);
  const Time h = config.sampling_period;
  std::vector<Agent*> agents = {&still, &moved, &assigned};
  for (int k = 0; k < 200; ++k) {
    const Time t = h * k;
    std::vector<Decision::Action> actions;
    for (Agent* a : agents) {
      a->receive(t, leader_state(t, 24000.0 + 60.0 * t.seconds() + (k % 7 == 0 ? 3.0 : 0.0), 60.0, 0.1));
      a->propagate(t, k > 0);
      actions.push_back(a->decide(t, config.amets, config.hybrid_period, false).action);
    }
    EXPECT_EQ(actions[1], actions[0]);
    EXPECT_EQ(actions[2], actions[0]);
    // model().demand() and applied() read the spec (gains, feed-forward, mass).
    const double u = still.model().demand(still.state().z);
    for (const Agent* a : {&moved, &assigned}) {
      for (Eigen::Index i = 0; i < still.state().z.size(); ++i) ASSERT_TRUE(same(a->state().z(i), still.state().z(i)));
      ASSERT_TRUE(same(a->model().demand(a->state().z), u));
      ASSERT_TRUE(same(a->model().applied(a->state().z), still.model().applied(still.state().z)));
    }
  }
  EXPECT_GT(still.summary(h * 200).sent, 2u);
}

TEST(Agent, AMemoryFilledLateStartsFromTheCurrentThetaNotFromSamplesPredictedBackToTimeZero) {
  // The leader's t_0 sample was lost; the first one heard is of 10 h. Predicting it back to t_0
  // would mix the own x(t_0) with an extrapolation: the memory starts from θ at this instant.
  const FleetConfig config = single();
  Agent agent = first_follower(config);
  const Time h = config.sampling_period;
  agent.propagate(Time::zero(), false);
  agent.decide(Time::zero(), config.amets, config.hybrid_period, false);
  for (int k = 1; k <= 10; ++k) {
    agent.propagate(h * k, true);
    agent.decide(h * k, config.amets, config.hybrid_period, false);
  }
  agent.receive(h * 10, leader_state(h * 10, 24000.0 + 60.0 * 10 * h.seconds(), 60.0, 0.0));
  agent.propagate(h * 11, true);
  agent.decide(h * 11, config.amets, config.hybrid_period, false);
  ASSERT_EQ(agent.state().memory.stored(), 1u);
  const double lead = 24000.0 + 60.0 * 11 * h.seconds();
  EXPECT_DOUBLE_EQ(agent.state().memory.newest()[0], agent.state().z(0) - lead);
  EXPECT_DOUBLE_EQ(agent.state().memory.newest()[1], agent.state().z(1) - 60.0);
}

TEST(Agent, WithoutIdentificationIncreasesItFlagsItselfAndSendsPeriodicAttempts) {
  const FleetConfig config = single();
  Agent agent = first_follower(config);
  const Time h = config.sampling_period;
  const Time tau = config.identification.tau_i;
  Time t = Time::zero();
  std::uint64_t attempts = 0;
  bool flagged = false;
  for (std::int64_t k = 0; t <= tau * 3; ++k, t = h * k) {
    agent.propagate(t, k > 0);
    const Decision d = agent.decide(t, config.amets, config.hybrid_period, true);
    if (d.beta_change && d.beta_change->beta) {
      flagged = true;
      EXPECT_TRUE(d.beta_change->truly_cut_off);
      EXPECT_GT(t, tau);  // armed at the start (one hop), window τ_I + guard
    }
    if (d.action == Decision::Action::attempt) ++attempts;
    // The leader's state keeps arriving, its identification signal never does.
    agent.receive(t, leader_state(t, 24000.0 + 60.0 * t.seconds(), 60.0, 0.0));
  }
  EXPECT_TRUE(flagged);
  EXPECT_TRUE(agent.state().beta);
  // While flagged, one attempt every ϑ.
  EXPECT_GE(attempts, static_cast<std::uint64_t>((tau * 3 - tau - config.identification.guard) /
                                                 config.hybrid_period) - 1);
  const FollowerSummary s = agent.summary(t);
  EXPECT_EQ(s.attempts, attempts);
  EXPECT_EQ(s.cut_offs, 1u);
  EXPECT_EQ(s.false_alarms, 0u);
  // A relayed value clears β at the next evaluation.
  agent.receive(t, net::Message::make(net::kLeader, t, net::Identification{10.0}));
  agent.propagate(t + h, true);
  const Decision d = agent.decide(t + h, config.amets, config.hybrid_period, false);
  ASSERT_TRUE(d.beta_change.has_value());
  EXPECT_FALSE(d.beta_change->beta);
  EXPECT_EQ(d.beta_change->best, 10.0);
}

TEST(Fleet, BroadcastsLeaderThenFollowersInOrderThenIdentificationAndNamesThePiggyBackedValue) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = whole_seconds(3);
  config.record_period = Time::zero();
  config.identification.policy = net::RelayPolicy::piggyback;
  // τ_I = 1 s: with the paper's piggy-back policy and τ_I = 50 ms (the default) the increases
  // two hops away arrive irregularly and raise false alarms (docs/model.md §4).
  config.identification.tau_i = whole_seconds(1);
  config.identification.guard = config.identification.tau_i;
  core::SimContext ctx(5);
  RecordingNetwork network(ctx.scheduler, config.topology, 1);
  Fleet fleet(ctx, network, config);
  fleet.run();
  // The instant t = 0: every train announces itself, then the identification tick.
  std::vector<std::pair<net::NodeId, std::size_t>> first;  // (source, body index)
  for (const net::Message& m : network.sent) {
    if (m.sampled_at == Time::zero()) first.emplace_back(m.source, m.body.index());
  }
  const std::size_t sample = 0, leader = 1, estimate = 2, ident = 3;
  const std::vector<std::pair<net::NodeId, std::size_t>> expected = {
      {0, leader}, {1, sample}, {1, estimate}, {2, sample}, {2, estimate}, {3, sample},
      {3, estimate}, {0, ident}};  // piggyback: no relay while triggering (every train sent)
  EXPECT_EQ(first, expected);
  std::uint64_t carried = 0;
  for (std::size_t i = 0; i < network.sent.size(); ++i) {
    const net::Message& m = network.sent[i];
    if (i > 0) {
      EXPECT_GT(m.id, network.sent[i - 1].id);
    }
    if (const auto* s = std::get_if<net::StateSample>(&m.body)) {
      ASSERT_TRUE(s->identification.has_value());  // every follower sample carries I_i
      if (*s->identification > 0.0) ++carried;
      EXPECT_EQ(m.kind, net::MessageKind::state_sample);
    }
    if (std::holds_alternative<net::LeaderState>(m.body)) {
      EXPECT_EQ(m.kind, net::MessageKind::state_sample);
    }
  }
  EXPECT_GT(carried, 0u);
  for (const FollowerSummary& f : fleet.summary().followers) EXPECT_EQ(f.false_alarms, 0u);
}

TEST(Fleet, UnderOnChangeFollowersRelayAtAnySamplingInstantNotOnlyOnTheTauIGrid) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = whole_seconds(2);
  config.record_period = Time::zero();
  config.identification.policy = net::RelayPolicy::on_change;
  core::SimContext ctx(5);
  RecordingNetwork network(ctx.scheduler, config.topology, 1);
  Fleet fleet(ctx, network, config);
  fleet.run();
  std::uint64_t leader_off_grid = 0, relays = 0, relays_off_grid = 0;
  for (const net::Message& m : network.sent) {
    if (!std::holds_alternative<net::Identification>(m.body)) continue;
    const bool on_grid = m.sampled_at % config.identification.tau_i == Time::zero();
    if (m.source == net::kLeader) {
      if (!on_grid) ++leader_off_grid;
    } else {
      ++relays;
      if (!on_grid) ++relays_off_grid;
    }
  }
  EXPECT_EQ(leader_off_grid, 0u);  // the leader emits on the τ_I grid only
  EXPECT_GT(relays, 0u);
  // Train 1 hears I0 at t (delivered at t, seen at t + h), so its relay of the grown value falls
  // one sampling period after the grid; the trains behind it follow later still.
  EXPECT_GT(relays_off_grid, 0u);
}

}  // namespace
}  // namespace railcosim::trains
