#include "outputs/pcap_library.h"

#include "outputs/dynamic_library.h"

#ifndef RAILCOSIM_PCAP_SONAME
#define RAILCOSIM_PCAP_SONAME "libpcap.so"
#endif

namespace railcosim::outputs {
namespace {

PcapLibrary load() {
  const DynamicLibrary library(RAILCOSIM_PCAP_SONAME, "packets.pcap");
  PcapLibrary p{};
  library.resolve(p.open_dead_with_tstamp_precision, "pcap_open_dead_with_tstamp_precision");
  library.resolve(p.close, "pcap_close");
  library.resolve(p.geterr, "pcap_geterr");
  library.resolve(p.dump_fopen, "pcap_dump_fopen");
  library.resolve(p.dump, "pcap_dump");
  library.resolve(p.dump_flush, "pcap_dump_flush");
  library.resolve(p.dump_close, "pcap_dump_close");
  return p;
}

}  // namespace

const PcapLibrary& libpcap() {
  static const PcapLibrary library = load();  // a load that threw is tried again by the next call
  return library;
}

}  // namespace railcosim::outputs
