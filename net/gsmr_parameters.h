#pragma once
// The parameters of the GSM-R / RBC delivery model (net/gsmr_network.h), declared once
// (core/parameter.h). Scenario files set them in the `network` section (model: gsmr), on top of
// a preset: GsmrConfig::realistic() (the defaults shown) or GsmrConfig::ideal() (all zero).
// The layout (cells, core links, RBC of each train) is structure, read by scenarios/.
#include "core/parameter.h"
#include "net/gsmr_network.h"

namespace railcosim::net {
namespace gsmr_param {

// The radio rate is bounded to what a railway bearer can carry: GSM-R circuit/packet bearers are
// kbit/s (ETCS CSD 4.8 kbit/s, GPRS/EDGE tens to ~200 kbit/s); LTE-R / FRMCS (5G NR) at most a
// few hundred Mbit/s per cell. 1e10 bit/s (10 Gbit/s) leaves a wide margin and keeps
// serialization_time (net/fifo_link.h) far from any overflow. The model takes whole bit/s: a
// rate in (0, 1) would round to 0 (= unlimited) and is rejected by the scenario loader.
inline constexpr core::ParamInfo radio_rate{
    .key = "radio_rate", .unit = "bit/s", .range = core::ParamRange::closed(0.0, 1e10),
    .help = "radio data rate per train and direction (ETCS CSD: 4800); 0 = unlimited, else >= 1 (whole bit/s)"};
inline constexpr core::ParamInfo framing_overhead{
    .key = "framing_overhead", .unit = "byte", .range = core::ParamRange::closed(0, 1e6),
    .help = "bytes added to every message on the radio (HDLC framing)"};
inline constexpr core::ParamInfo radio_delay{
    .key = "radio_delay", .unit = "s", .range = core::ParamRange::closed(0, 60),
    .help = "fixed bearer latency per radio hop, without serialisation"};
inline constexpr core::ParamInfo radio_queue_capacity{
    .key = "radio_queue_capacity", .unit = "message", .range = core::ParamRange::closed(1, 1e6),
    .help = "messages waiting per radio FIFO; an arrival to a full FIFO is dropped"};
inline constexpr core::ParamInfo core_latency{
    .key = "core_latency", .unit = "s", .range = core::ParamRange::closed(0, 60),
    .help = "cell -> core -> RBC wired latency, per direction"};
inline constexpr core::ParamInfo rbc_service{
    .key = "rbc_service", .unit = "s", .range = core::ParamRange::closed(0, 60),
    .help = "RBC FIFO server time per message"};
inline constexpr core::ParamInfo rbc_processing{
    .key = "rbc_processing", .unit = "s", .range = core::ParamRange::closed(0, 60),
    .help = "RBC processing latency per message (docs/sources.md §6)"};
inline constexpr core::ParamInfo rbc_queue_capacity{
    .key = "rbc_queue_capacity", .unit = "message", .range = core::ParamRange::closed(1, 1e6),
    .help = "messages waiting in an RBC's FIFO"};
inline constexpr core::ParamInfo rbc_interconnect_latency{
    .key = "rbc_interconnect_latency", .unit = "s", .range = core::ParamRange::closed(0, 60),
    .help = "RBC-RBC wired link, added when the two trains are handled by different RBCs"};
inline constexpr core::ParamInfo loss{
    .key = "loss", .unit = "", .range = core::ParamRange::closed_open(0.0, 1.0),
    .help = "Bernoulli loss probability per radio hop (uplink and downlink)"};

inline constexpr core::ParamInfo header_bits{
    .key = "header_bits", .unit = "bit", .range = core::ParamRange::closed(0, 1e6),
    .help = "ETCS message header (Message 136: NID_MESSAGE, L_MESSAGE, T_TRAIN, NID_ENGINE)"};
inline constexpr core::ParamInfo state_sample_bits{
    .key = "state_sample_bits", .unit = "bit", .range = core::ParamRange::closed(0, 1e6),
    .help = "payload of a state sample (Packet 0 position report)"};
inline constexpr core::ParamInfo estimate_bits{
    .key = "estimate_bits", .unit = "bit", .range = core::ParamRange::closed(0, 1e6),
    .help = "payload of an estimate broadcast"};
inline constexpr core::ParamInfo identification_bits{
    .key = "identification_bits", .unit = "bit", .range = core::ParamRange::closed(0, 1e6),
    .help = "payload of an identification value (NID_PACKET, L_PACKET, a 32-bit value)"};
inline constexpr core::ParamInfo safety_bytes{
    .key = "safety_bytes", .unit = "byte", .range = core::ParamRange::closed(0, 1e6),
    .help = "Euroradio safety layer: header octet + 8-octet MAC"};

}  // namespace gsmr_param

// size = ceil((header_bits + payload_bits) / 8) + safety_bytes (net/gsmr_network.h).
template <class Archive>
void describe(Archive& a, MessageSizes& p) {
  a(gsmr_param::header_bits, p.header_bits);
  a(gsmr_param::state_sample_bits, p.state_sample_bits);
  a(gsmr_param::estimate_bits, p.estimate_bits);
  a(gsmr_param::identification_bits, p.identification_bits);
  a(gsmr_param::safety_bytes, p.safety_bytes);
}

template <class Archive>
void describe(Archive& a, GsmrConfig& p) {
  a(gsmr_param::radio_rate, p.radio_rate_bps);
  a(gsmr_param::framing_overhead, p.framing_overhead_bytes);
  a(gsmr_param::radio_delay, p.radio_delay);
  a(gsmr_param::radio_queue_capacity, p.radio_queue_capacity);
  a(gsmr_param::core_latency, p.core_latency);
  a(gsmr_param::rbc_service, p.rbc_service);
  a(gsmr_param::rbc_processing, p.rbc_processing);
  a(gsmr_param::rbc_queue_capacity, p.rbc_queue_capacity);
  a(gsmr_param::rbc_interconnect_latency, p.rbc_interconnect_latency);
  a(gsmr_param::loss, p.uplink.bernoulli_loss);  // the file's value sets both directions
  a.group("sizes", [&](auto& sub) { describe(sub, p.sizes); });
}

}  // namespace railcosim::net
