#pragma once
// libpcap (packets.pcap), opened with dlopen on first use instead of linked: through libdbus it
// pulls nine shared libraries (libsystemd, libgcrypt, liblzma, libzstd, liblz4, libcap, ...) that
// every railcosim process would otherwise load and relocate at start-up, while only runs with
// `outputs: {pcap: true}` write a capture.
#include <pcap/pcap.h>

namespace railcosim::outputs {

// The libpcap functions pcap_writer.cpp calls, resolved from the library.
struct PcapLibrary {
  decltype(&pcap_open_dead_with_tstamp_precision) open_dead_with_tstamp_precision;
  decltype(&pcap_close) close;
  decltype(&pcap_geterr) geterr;
  decltype(&pcap_dump_fopen) dump_fopen;
  decltype(&pcap_dump) dump;
  decltype(&pcap_dump_flush) dump_flush;
  decltype(&pcap_dump_close) dump_close;
};

// Loaded once per process (thread-safe). Throws WriteError (buffered_file.h) naming the library
// if it or one of the functions cannot be found.
const PcapLibrary& libpcap();

}  // namespace railcosim::outputs
