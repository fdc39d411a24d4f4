#pragma once
// packets.pcap (`outputs: {pcap: true}`): one libpcap record per delivered or dropped packet copy,
// at the simulated instant it was delivered or dropped, in time order (ties: the order the network
// opened the copies). A copy still in flight when the run ends has no record (packets.csv has it).
//
// FILE. libpcap's savefile format with nanosecond timestamps (magic a1b23c4d), link type
// LINKTYPE_USER0 (147, DLT_USER0), snaplen 65535. Record timestamp = the delivery or drop time in
// simulated seconds and nanoseconds since t = 0 (not a wall clock).
//
// RECORD DATA (docs/outputs.md "packets.pcap"; the Wireshark dissector tools/wireshark/railcosim.lua
// names every field): a railcosim pseudo-header, little-endian, then the message in the codec's wire
// format (net/message_codec.h, docs/wire-format.md, version 2) with `destination` = this copy's
// listener.
//   offset size  field
//   0      1     header version   = kPcapHeaderVersion (1)
//   1      1     event            1 delivered, 2 dropped
//   2      1     drop cause       net::DropCause: 0 none, 1 attack, 2 loss, 3 queue, 4 failure
//   3      1     message class    net::MessageKind: 0 state_sample, 1 estimate, 2 identification
//   4      2     header length    u16 = 50 + n: the offset of the codec's bytes
//   6      2     reserved         0
//   8      4     source           u32 (0 = leader)
//   12     4     destination      u32 (the listener of this copy)
//   16     8     message id       u64 (all copies of a broadcast share it)
//   24     8     sent_at          i64 ns
//   32     8     resolved_at      i64 ns (delivery or drop time: the record's timestamp)
//   40     4     size_bytes       u32 modelled on-air size (GsmrConfig::sizes), B
//   44     4     attack           i32 index into summary.json `attacks` that dropped it, -1 none
//   48     2     link name length n (u16; 0 when the drop names no link, and for deliveries)
//   50     n     link name        ASCII, e.g. "radio_up:3" (packets.csv `link`)
//   50+n   ...   codec bytes      (42 to 75 bytes)
//
// STREAMING. add() takes each copy as the packet log hands it over (open order, rows drained from
// the log); advance(t) writes every held copy resolved before t, in (time, open index) order.
// The caller passes a t before which no copy can still be handed over (RunStreams: the end of the
// slice, or the earliest resolution among the rows the log still holds), so memory is bounded by
// the log's own window of rows. Same scenario and seed => byte-identical file.
//
// ERRORS. Written under NAME.tmp and renamed by commit(); destroyed without commit() it removes the
// temporary file. A failed write (disk full, file size limit) throws WriteError naming the file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <queue>
#include <string>
#include <string_view>
#include <vector>

#include "net/packet_log.h"

typedef struct pcap pcap_t;
typedef struct pcap_dumper pcap_dumper_t;

namespace railcosim::outputs {

constexpr int kPcapLinkType = 147;  // LINKTYPE_USER0 / DLT_USER0
constexpr std::uint8_t kPcapHeaderVersion = 1;
constexpr std::size_t kPcapFixedHeaderBytes = 50;  // without the link name
constexpr std::uint8_t kPcapDelivered = 1;
constexpr std::uint8_t kPcapDropped = 2;

// The record data of one resolved copy (pseudo-header + codec bytes). The row must carry its
// body (net::PacketLog::keep_messages(true)); throws std::logic_error otherwise or if in flight.
// `link_name`: the name of the link where a dropped copy was lost (net::PacketLog::link_name).
std::vector<std::uint8_t> pcap_record_data(const net::CopyRow& row, std::string_view link_name);

class PcapWriter {
 public:
  // Creates `path`.tmp. `log` (the run's packet log, whose copies are added) must outlive this:
  // each copy's link is spelt from it when the copy is added (a network may register links
  // during the run, so no list of names taken at the start would do).
  PcapWriter(std::string path, const net::PacketLog& log);
  ~PcapWriter();
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;

  // A copy handed over by the log, in open order (in-flight copies are ignored).
  void add(const net::CopyRow& row);
  // Writes every held copy resolved strictly before `t`. Throws std::logic_error if a later add()
  // brings a copy resolved before what was written (the caller's bound was wrong).
  void advance(core::Time t);
  // Writes the rest, flushes, closes and renames. Throws WriteError.
  void commit();
  const std::string& path() const { return path_; }
  std::uint64_t records() const { return records_; }

 private:
  struct Held {
    core::Time at;
    std::uint64_t index;  // open order, for ties
    std::vector<std::uint8_t> data;
    bool operator>(const Held& o) const { return at != o.at ? at > o.at : index > o.index; }
  };
  void write(const Held& h);
  void check_stream(const char* action);

  std::string path_, tmp_;
  const net::PacketLog& log_;
  pcap_t* dead_ = nullptr;
  std::FILE* file_ = nullptr;
  pcap_dumper_t* dumper_ = nullptr;
  std::priority_queue<Held, std::vector<Held>, std::greater<Held>> held_;
  std::uint64_t opened_ = 0;   // copies handed over so far
  std::uint64_t records_ = 0;  // records written
  core::Time written_until_;   // every copy before this has been written
  bool committed_ = false;
};

}  // namespace railcosim::outputs
