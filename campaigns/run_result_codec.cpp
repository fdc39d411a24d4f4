#include "campaigns/run_result_codec.h"

#include "campaigns/train_fields.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace railcosim::campaigns {
namespace {

struct Writer {
  std::string out;
  void raw(const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    u64(s.size());
    out += s;
  }
};

struct Reader {
  const std::string& in;
  std::size_t at = 0;
  void raw(void* p, std::size_t n) {
    if (in.size() - at < n) throw std::runtime_error("encoded run result truncated");
    std::memcpy(p, in.data() + at, n);
    at += n;
  }
  std::uint64_t u64() {
    std::uint64_t v;
    raw(&v, sizeof v);
    return v;
  }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u64()); }
  double f64() {
    double v;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    if (in.size() - at < n) throw std::runtime_error("encoded run result truncated");
    std::string s = in.substr(at, n);
    at += n;
    return s;
  }
};

// One field list for both directions, so encoder and decoder cannot drift apart.
template <class IO, class T>
void field(IO& io, T& v) {
  if constexpr (std::is_same_v<IO, Writer>) {
    if constexpr (std::is_same_v<T, double>) io.f64(v);
    else if constexpr (std::is_same_v<T, std::string>) io.str(v);
    else if constexpr (std::is_same_v<T, bool>) io.u64(v ? 1 : 0);
    else io.u64(static_cast<std::uint64_t>(v));
  } else {
    if constexpr (std::is_same_v<T, double>) v = io.f64();
    else if constexpr (std::is_same_v<T, std::string>) v = io.str();
    else if constexpr (std::is_same_v<T, bool>) v = io.u64() != 0;
    else v = static_cast<T>(io.u64());
  }
}

template <class IO, class T, class F>
void list(IO& io, std::vector<T>& v, F each) {
  std::uint64_t n = v.size();
  field(io, n);
  if constexpr (!std::is_same_v<IO, Writer>) {
    if (n > io.in.size()) throw std::runtime_error("encoded run result truncated");
    v.resize(n);
  }
  for (T& x : v) each(x);
}

template <class IO, class T>
void optional(IO& io, std::optional<T>& v) {
  bool has = v.has_value();
  field(io, has);
  if constexpr (!std::is_same_v<IO, Writer>) {
    if (has) v.emplace();
    else v.reset();
  }
  if (has) field(io, *v);
}

template <class IO>
void train(IO& io, outputs::TrainNumbers& t) {
  field(io, t.id);
  for_each_train_field(t, [&io](const char*, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::vector<double>>) {
      list(io, v, [&io](double& d) { field(io, d); });
    } else {
      field(io, v);
    }
  });
}

template <class IO>
void result(IO& io, RunResult& r) {
  RunRow& run = r.run;
  field(io, run.run_id), field(io, run.point), field(io, run.sample), field(io, run.seed);
  list(io, run.values, [&](SweptValue& v) { field(io, v.kind), field(io, v.text); });
  field(io, run.status), field(io, run.error);
  bool has_outcome = run.outcome.has_value();
  field(io, has_outcome);
  OutcomeClass outcome = run.outcome.value_or(OutcomeClass::benign);
  field(io, outcome);
  if constexpr (!std::is_same_v<IO, Writer>) {
    if (has_outcome) run.outcome = outcome;
  }
  field(io, run.severe_reason), field(io, run.golden_id);
  field(io, run.position_deviation_m), field(io, run.velocity_deviation_mps), field(io, run.wall_time_s);
  list(io, r.trains, [&](TrainRow& t) { field(io, t.run_id), train(io, t.numbers); });
  list(io, r.attacks, [&](AttackRow& a) {
    field(io, a.run_id), field(io, a.index), field(io, a.numbers.target), field(io, a.numbers.start_s);
    field(io, a.numbers.end_s), field(io, a.numbers.classification), field(io, a.numbers.cause);
    list(io, a.numbers.cut_off, [&](std::uint32_t& c) { field(io, c); });
    field(io, a.numbers.packets_dropped);
  });
  list(io, r.packets, [&](PacketRow& p) {
    field(io, p.run_id), optional(io, p.sender), field(io, p.kind), field(io, p.cause), field(io, p.link);
    field(io, p.count);
  });
  bool has_golden = r.golden.has_value();
  field(io, has_golden);
  if constexpr (!std::is_same_v<IO, Writer>) {
    if (has_golden) r.golden.emplace();
  }
  if (has_golden) {
    GoldenRow& g = *r.golden;
    field(io, g.golden_id), field(io, g.seed), field(io, g.status), field(io, g.error);
    field(io, g.min_spacing_m), field(io, g.peak_abs_position_error_m), field(io, g.wall_time_s);
  }
}

}  // namespace

std::string encode(const RunResult& r) {
  Writer w;
  result(w, const_cast<RunResult&>(r));  // the Writer only reads
  return std::move(w.out);
}

RunResult decode_run_result(const std::string& bytes) {
  Reader rd{bytes};
  RunResult r;
  result(rd, r);
  if (rd.at != bytes.size()) throw std::runtime_error("encoded run result has trailing bytes");
  return r;
}

}  // namespace railcosim::campaigns
