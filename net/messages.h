#pragma once
// The typed bodies of the messages trains exchange (what used to be positional payload slots).
// Each body is one kind of information; net::Message carries one of them (message.h), and the
// codec (message_codec.h) turns them into the bytes a live mode puts on the wire.
//
// The ETCS message class the GSM-R model sizes and the packet log counts (MessageKind) follows
// from the body: a LeaderState travels as a state_sample, as the leader's state has always done.
#include <cstdint>
#include <optional>
#include <variant>

#include "core/time.h"

namespace railcosim::net {

enum class MessageKind : std::uint8_t;

// A follower's triggered sample x_i(t) for θ (eq. 10), with the leader acceleration it relays.
struct StateSample {
  double position = 0.0;  // S_i + i s, m (the follower's position in the leader's frame)
  double velocity = 0.0;  // v_i, m/s
  // â0: the newest leader acceleration the sender knows (0 under LeaderAcceleration::
  // unknown_input), and the instant of the leader sample it comes from (none until it knows one).
  double leader_acceleration = 0.0;
  std::optional<core::Time> leader_acceleration_at;
  // I_i piggy-backed on the sample under RelayPolicy::piggyback (section 3.1).
  std::optional<double> identification;

  friend bool operator==(const StateSample&, const StateSample&) = default;
};

// The leader's state [S0, v0, a0] (a0 = 0 unless the followers are told it, feedforward mode).
struct LeaderState {
  double position = 0.0;      // S0, m
  double velocity = 0.0;      // v0, m/s
  double acceleration = 0.0;  // a0, m/s^2

  friend bool operator==(const LeaderState&, const LeaderState&) = default;
};

// A follower's observer estimate x̂_i (needed by its neighbours' θ̂, eq. 15), and what its
// neighbours need to predict it between messages: its observer correction is
// L C (θ_mem,i − θ̂_i) = L (correction_input − l̄_ii C x̂_i) with
// correction_input = C (θ_mem,i + Σ_j a_ij x̂_j) at the send time (docs/model.md §2.3).
struct Estimate {
  double position = 0.0;  // m
  double velocity = 0.0;  // m/s
  double correction_input = 0.0;  // C (θ_mem,i + Σ_j a_ij x̂_j), m + m/s weighted by C

  friend bool operator==(const Estimate&, const Estimate&) = default;
};

// One identification value I (the leader's I0 or a follower's relayed largest value).
struct Identification {
  double value = 0.0;

  friend bool operator==(const Identification&, const Identification&) = default;
};

using MessageBody = std::variant<StateSample, LeaderState, Estimate, Identification>;

}  // namespace railcosim::net
