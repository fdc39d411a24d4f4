// The MPI codec carries a RunResult exactly, NaN included, and refuses damaged bytes.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "campaign_test_support.h"
#include "campaigns/run_result_codec.h"

namespace railcosim::campaigns {
namespace {

RunResult sample() {
  RunResult r;
  r.run.run_id = 42;
  r.run.point = 3;
  r.run.sample = 7;
  r.run.seed = 18446744073709551615ull;
  r.run.values = {{SweptValue::Kind::integer, "34"}, {SweptValue::Kind::real, "0.5"}, {SweptValue::Kind::text, "34"},
                  {SweptValue::Kind::text, "radio:3"}, {SweptValue::Kind::text, "[0.5, 0.5]"}};
  r.run.status = RunStatus::diverged;
  r.run.error = "diverged at 45.3 s";
  r.run.outcome = OutcomeClass::severe;
  r.run.severe_reason = "diverged";
  r.run.golden_id = "ab12";
  r.run.velocity_deviation_mps = 0.25;  // position stays NaN
  outputs::TrainNumbers t;
  t.id = 3;
  t.min_spacing_m = std::numeric_limits<double>::quiet_NaN();
  t.peak_abs_position_error_m = -0.0;
  t.detector.detection_delays_s = {0.05, 0.1};
  t.packets_dropped.attack = 9;
  r.trains = {{42, t}};
  outputs::AttackNumbers a;
  a.target = "radio:3";
  a.cut_off = {3};
  r.attacks = {{42, 0, a}};
  r.packets = {{42, 0u, "state_sample", "delivered", "", 101}, {42, std::nullopt, "", "attack", "radio_down:3", 9}};
  r.golden = GoldenRow{"ab12", 1, RunStatus::completed, "", 7900.0, 0.5, 0.1};
  return r;
}

TEST(RunResultCodec, RoundTripIsExact) {
  const RunResult in = sample();
  const RunResult out = decode_run_result(encode(in));
  CampaignData a, b;
  a.runs = {in.run};
  a.trains = in.trains;
  a.attacks = in.attacks;
  a.packets = in.packets;
  a.goldens = {*in.golden};
  b.runs = {out.run};
  b.trains = out.trains;
  b.attacks = out.attacks;
  b.packets = out.packets;
  ASSERT_TRUE(out.golden.has_value());
  b.goldens = {*out.golden};
  EXPECT_EQ(campaign_testing::deterministic_rows(a), campaign_testing::deterministic_rows(b));
  EXPECT_TRUE(std::isnan(out.run.position_deviation_m));
  EXPECT_TRUE(std::signbit(out.trains[0].numbers.peak_abs_position_error_m));
  EXPECT_EQ(out.trains[0].numbers.detector.detection_delays_s, (std::vector<double>{0.05, 0.1}));
  EXPECT_EQ(out.attacks[0].numbers.cut_off, (std::vector<std::uint32_t>{3}));
  EXPECT_EQ(out.run.seed, in.run.seed);
  EXPECT_EQ(out.run.values, in.run.values);  // the kinds too: rank 0 stores what the worker's run read
  EXPECT_EQ(out.run.wall_time_s, in.run.wall_time_s);
}

TEST(RunResultCodec, RefusesTruncatedAndTrailingBytes) {
  const std::string bytes = encode(sample());
  EXPECT_THROW(decode_run_result(bytes.substr(0, bytes.size() - 1)), std::runtime_error);
  EXPECT_THROW(decode_run_result(bytes + "x"), std::runtime_error);
  EXPECT_THROW(decode_run_result(""), std::runtime_error);
}

}  // namespace
}  // namespace railcosim::campaigns
