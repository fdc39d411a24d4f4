#include "outputs/pcap_writer.h"

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "net/message_codec.h"
#include "outputs/buffered_file.h"
#include "outputs/pcap_library.h"

namespace railcosim::outputs {
namespace {

template <class T>
void put_le(std::vector<std::uint8_t>& out, T value) {
  auto u = static_cast<std::make_unsigned_t<T>>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
}

}  // namespace

std::vector<std::uint8_t> pcap_record_data(const net::CopyRow& row, std::string_view link) {
  if (!row.resolved) throw std::logic_error("pcap_record_data: the copy is still in flight");
  if (!row.body) throw std::logic_error("pcap_record_data: the copy has no body (PacketLog::keep_messages)");
  if (link.size() > 0xffff - kPcapFixedHeaderBytes) throw std::logic_error("pcap_record_data: link name too long");

  net::Message m;
  m.id = row.message_id;
  m.kind = row.kind;
  m.source = row.source;
  m.destination = row.destination;
  m.sent_at = row.sent_at;
  m.sampled_at = row.sampled_at();
  m.body = *row.body;
  const std::vector<std::uint8_t> wire = net::encode(m);

  std::vector<std::uint8_t> out;
  out.reserve(kPcapFixedHeaderBytes + link.size() + wire.size());
  out.push_back(kPcapHeaderVersion);
  out.push_back(row.delivered ? kPcapDelivered : kPcapDropped);
  out.push_back(static_cast<std::uint8_t>(row.delivered ? net::DropCause::none : row.cause));
  out.push_back(static_cast<std::uint8_t>(row.kind));
  put_le<std::uint16_t>(out, static_cast<std::uint16_t>(kPcapFixedHeaderBytes + link.size()));
  put_le<std::uint16_t>(out, 0);
  put_le<std::uint32_t>(out, row.source);
  put_le<std::uint32_t>(out, row.destination);
  put_le<std::uint64_t>(out, row.message_id);
  put_le<std::int64_t>(out, row.sent_at.ns());
  put_le<std::int64_t>(out, row.resolved_at.ns());
  put_le<std::uint32_t>(out, row.size_bytes);
  put_le<std::int32_t>(out, row.delivered ? net::kNoAttack : row.attack);
  put_le<std::uint16_t>(out, static_cast<std::uint16_t>(link.size()));
  out.insert(out.end(), link.begin(), link.end());
  out.insert(out.end(), wire.begin(), wire.end());
  return out;
}

PcapWriter::PcapWriter(std::string path, const net::PacketLog& log)
    : path_(std::move(path)), tmp_(path_ + ".tmp"), log_(log) {
  const PcapLibrary& pcap = libpcap();  // throws WriteError if libpcap cannot be loaded
  dead_ = pcap.open_dead_with_tstamp_precision(DLT_USER0, 65535, PCAP_TSTAMP_PRECISION_NANO);
  if (!dead_) throw WriteError("cannot create " + path_ + ": libpcap pcap_open_dead failed");
  // Our own FILE (not pcap_dump_open's path) so that every write error can be seen with ferror.
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) {
    const int error = errno;
    pcap.close(dead_);
    throw_write_error("create", tmp_, error);
  }
  errno = 0;
  dumper_ = pcap.dump_fopen(dead_, file_);
  if (!dumper_) {
    const std::string why = pcap.geterr(dead_);
    std::fclose(file_);
    std::remove(tmp_.c_str());
    pcap.close(dead_);
    throw WriteError("cannot write " + tmp_ + ": libpcap: " + why);
  }
  check_stream("write");
}

PcapWriter::~PcapWriter() {
  // dead_ is set only once libpcap() has loaded.
  if (dumper_) libpcap().dump_close(dumper_);  // closes file_
  if (dead_) libpcap().close(dead_);
  if (!committed_) std::remove(tmp_.c_str());
}

void PcapWriter::add(const net::CopyRow& row) {
  const std::uint64_t index = opened_++;
  if (!row.resolved) return;
  if (row.resolved_at < written_until_) {
    throw std::logic_error("PcapWriter: a copy resolved at " + std::to_string(row.resolved_at.ns()) +
                           " ns arrived after the records up to " + std::to_string(written_until_.ns()) +
                           " ns were written");
  }
  const bool on_link = row.link >= 0 && static_cast<std::size_t>(row.link) < log_.link_count();
  // links(): the log's spelt names, kept (also for links registered during the run).
  const std::string_view link = on_link ? std::string_view(log_.links()[static_cast<std::size_t>(row.link)]) : std::string_view();
  held_.push(Held{row.resolved_at, index, pcap_record_data(row, link)});
}

void PcapWriter::advance(core::Time t) {
  while (!held_.empty() && held_.top().at < t) {
    write(held_.top());
    held_.pop();
  }
  if (t > written_until_) written_until_ = t;
}

void PcapWriter::write(const Held& h) {
  if (h.at < core::Time::zero()) throw std::logic_error("PcapWriter: a copy resolved before t = 0");
  pcap_pkthdr header{};
  header.ts.tv_sec = static_cast<time_t>(h.at.ns() / 1'000'000'000);
  header.ts.tv_usec = static_cast<suseconds_t>(h.at.ns() % 1'000'000'000);  // ns: nanosecond precision
  header.caplen = header.len = static_cast<bpf_u_int32>(h.data.size());
  errno = 0;
  libpcap().dump(reinterpret_cast<u_char*>(dumper_), &header, h.data.data());
  ++records_;
  check_stream("write");
}

void PcapWriter::check_stream(const char* action) {
  if (std::ferror(file_)) throw_write_error(action, tmp_, errno ? errno : EIO);
}

void PcapWriter::commit() {
  advance(core::Time::max());
  while (!held_.empty()) {  // a copy resolved at Time::max()
    write(held_.top());
    held_.pop();
  }
  errno = 0;
  if (libpcap().dump_flush(dumper_) != 0) throw_write_error("write", tmp_, errno ? errno : EIO);
  check_stream("write");
  // pcap_dump_close() fclose()s without reporting; after the checked flush it has nothing left
  // to write.
  libpcap().dump_close(dumper_);
  dumper_ = nullptr;
  file_ = nullptr;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) throw_write_error("rename " + tmp_ + " to", path_, errno);
  committed_ = true;
}

}  // namespace railcosim::outputs
