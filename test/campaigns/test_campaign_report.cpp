// The campaign report on a synthetic campaign: 2 grid keys x 3 values, 4 seeds per point, one
// failed run whose message needs escaping, one diverged run, drops on 3 links. One test also
// writes the page to build/test-campaign-report/report.html for the headless-Chromium check
// (tools/check-campaign-report.sh, registered in extra.cmake).
#include "campaigns/campaign_report.h"

#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "outputs/svg_plot.h"

namespace railcosim::campaigns {
namespace {
namespace svg = outputs::svg;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

const std::string kError = "validation: <script>alert(\"x\")</script> & \"quotes\"";

// `keys` = 2: grid over attacks[0].end x attacks[0].target; 1: attacks[0].end only.
CampaignData synthetic(int keys = 2, double drop_scale = 1.0) {
  CampaignData d;
  d.name = "end-vs-target";
  d.description = "How long an attack on which radio hurts";
  d.campaign_file = "scenarios/campaigns/end-vs-target.yaml";
  d.sha256 = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
  d.columns = {"attacks[0].end"};
  if (keys == 2) d.columns.push_back("attacks[0].target");
  const std::vector<std::string> ends = {"32", "34", "38"};
  const std::vector<std::string> targets = {"\"radio:1\"", "\"radio:2\"", "\"radio:3\""};
  const std::vector<std::string> links = {"radio_up:1", "rbc", "radio_down:2"};
  std::uint64_t id = 0;
  std::uint32_t point = 0;
  for (std::size_t e = 0; e < ends.size(); ++e) {
    for (std::size_t t = 0; t < (keys == 2 ? targets.size() : 1); ++t, ++point) {
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        RunRow r;
        r.run_id = ++id;
        r.point = point;
        r.seed = seed;
        r.values = {{SweptValue::Kind::integer, ends[e]}};
        if (keys == 2) r.values.push_back({SweptValue::Kind::text, targets[t]});
        r.status = RunStatus::completed;
        const double peak = 0.5 + 1.5 * static_cast<double>(e) + 0.7 * static_cast<double>(t) + 0.1 * static_cast<double>(seed);
        r.outcome = peak < 1 ? OutcomeClass::non_effective : peak < 2 ? OutcomeClass::negligible
                    : peak < 3.5                         ? OutcomeClass::benign
                                                         : OutcomeClass::severe;
        r.position_deviation_m = peak / 2;
        r.wall_time_s = 0.1 * static_cast<double>(id);
        if (id == 7) {
          r.status = RunStatus::failed;
          r.error = kError;
          r.outcome.reset();
          r.position_deviation_m = NAN;
        }
        if (id == 12) {
          r.status = RunStatus::diverged;
          r.error = "diverged at 45.3 s";
          r.outcome = OutcomeClass::severe;
        }
        if (r.status != RunStatus::failed) {
          for (std::uint32_t train = 1; train <= 2; ++train) {
            TrainRow tr;
            tr.run_id = id;
            tr.numbers.id = train;
            tr.numbers.peak_abs_position_error_m = peak * train / 2;
            tr.numbers.min_spacing_m = 2000 - 100 * peak * train;
            tr.numbers.suppressed_ratio = 0.3 + 0.05 * static_cast<double>(e);
            tr.numbers.packets_sent = 1000;
            tr.numbers.packets_dropped.attack = static_cast<std::uint64_t>(drop_scale * (10.0 * static_cast<double>(e + 1)));
            d.trains.push_back(tr);
          }
          for (std::size_t l = 0; l < links.size(); ++l) {
            const std::uint64_t n = static_cast<std::uint64_t>(drop_scale * static_cast<double>((e + 1) * (l + 1) + seed));
            d.packets.push_back({id, std::nullopt, "", l == 2 ? "loss" : "attack", links[l], n});
          }
          d.packets.push_back({id, 1u, "state", "attack", "", 5});  // sender view: not counted again
        }
        d.runs.push_back(r);
      }
    }
  }
  d.planned_runs = id;
  return d;
}

std::string report(const CampaignData& d) { return campaign_report_html(d, compute_statistics(d)); }

TEST(SvgTicks, AreInSiForm) {
  EXPECT_EQ(svg::tick_label(1500, 500), "1.5 k");
  EXPECT_EQ(svg::tick_label(30000, 10000), "30 k");
  EXPECT_EQ(svg::tick_label(-2000, 1000), "-2 k");
  EXPECT_EQ(svg::tick_label(2.5e6, 5e5), "2.5 M");
  EXPECT_EQ(svg::tick_label(500, 500), "500");
  EXPECT_EQ(svg::tick_label(0.05, 0.01), "0.05");
  EXPECT_EQ(svg::tick_label(0.3, 0.1), "0.3");
  EXPECT_EQ(svg::tick_label(1e-17, 0.1), "0");
  EXPECT_EQ(svg::number(123456.7), "123457");
  EXPECT_EQ(svg::number(2.5), "2.5");
  const std::vector<double> t = svg::ticks(0, 1);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 1.0);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
}

TEST(CampaignReport, HasTheTitleAndTheCampaignFacts) {
  const std::string html = report(synthetic());
  EXPECT_NE(html.find("<title>railcosim campaign report: end-vs-target</title>"), std::string::npos);
  EXPECT_NE(html.find("scenarios/campaigns/end-vs-target.yaml"), std::string::npos);
  EXPECT_NE(html.find("How long an attack on which radio hurts"), std::string::npos);
  EXPECT_NE(html.find("id=\"swept-keys\""), std::string::npos);
  EXPECT_NE(html.find("<td>32, 34, 38</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>diverged</td><td>1</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>failed</td><td>1</td>"), std::string::npos);
}

TEST(CampaignReport, EscapesTheErrorMessageOfAFailedRun) {
  const std::string html = report(synthetic());
  EXPECT_NE(html.find("id=\"failures\""), std::string::npos);
  EXPECT_NE(html.find("validation: &lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &quot;quotes&quot;"),
            std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(CampaignReport, IsSelfContained) {
  const std::string html = report(synthetic());
  EXPECT_EQ(count(html, "http"), count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
}

TEST(CampaignReport, PlotsEveryKeyMetricAgainstTheNumericSweptKey) {
  const std::string html = report(synthetic());
  for (const char* m : {"max_peak_abs_position_error_m", "min_spacing_m", "mean_suppressed_ratio",
                        "packets_dropped_attack", "position_deviation_m"}) {
    EXPECT_EQ(count(html, std::string("<svg class=\"plot\" id=\"metric-") + m + "\""), 1u) << m;
  }
  EXPECT_EQ(count(html, "id=\"metric-"), 5u);
  // The unit of an attack time, on the 5 plots and the class map.
  EXPECT_EQ(count(html, ">attacks[0].end [s]</text>"), 6u);
  // One line per target (the other point key), each with its CI band (4 runs a point, some 3).
  EXPECT_EQ(count(html, "class=\"series\""), 15u);
  EXPECT_GE(count(html, "class=\"ci\""), 15u);
  EXPECT_NE(html.find("attacks[0].target=&quot;radio:2&quot;"), std::string::npos);
  EXPECT_EQ(html.find("e+0"), std::string::npos);  // no exponent form anywhere
}

TEST(CampaignReport, LargeCountsHaveSiTicks) {
  const std::string html = report(synthetic(2, 1000.0));  // 10^4 to 6.10^4 dropped copies per run
  EXPECT_NE(html.find(" k</text>"), std::string::npos);
  EXPECT_EQ(html.find("e+0"), std::string::npos);
}

TEST(CampaignReport, HasTheClassMapWithTwoPointKeys) {
  const std::string html = report(synthetic());
  EXPECT_NE(html.find("<svg class=\"plot\" id=\"class-map\""), std::string::npos);
  EXPECT_EQ(count(html, "<g class=\"cell\">"), 9u);
  EXPECT_EQ(html.find("id=\"no-class-map\""), std::string::npos);
  // Every class has its fixed colour in the legend.
  for (const char* c : {"#009E73", "#56B4E9", "#E69F00", "#D55E00"}) EXPECT_NE(html.find(c), std::string::npos) << c;
  EXPECT_NE(html.find("<svg class=\"plot\" id=\"class-shares\""), std::string::npos);
  EXPECT_EQ(count(html, "<g class=\"bar\">"), 18u);  // 9 points x (class shares, drop causes)
}

TEST(CampaignReport, OmitsTheClassMapWithOnePointKeyAndSaysWhy) {
  const std::string html = report(synthetic(1));
  EXPECT_EQ(html.find("id=\"class-map\""), std::string::npos);
  EXPECT_NE(html.find("id=\"no-class-map\""), std::string::npos);
  EXPECT_NE(html.find("<svg class=\"plot\" id=\"class-shares\""), std::string::npos);  // per point: always
  EXPECT_EQ(count(html, "class=\"series\""), 5u);  // one line ("all points") per metric
  EXPECT_NE(html.find(">all points</text>"), std::string::npos);
}

TEST(CampaignReport, SaysSoWhenNoSweptKeyIsNumeric) {
  CampaignData d = synthetic();
  for (RunRow& r : d.runs) r.values[0] = {SweptValue::Kind::text, "end" + r.values[0].text};
  const std::string html = report(d);
  EXPECT_NE(html.find("id=\"no-metric-plots\""), std::string::npos);
  EXPECT_EQ(count(html, "id=\"metric-"), 0u);
}

TEST(CampaignReport, ShowsDropsByCauseAndMeanDropsPerLink) {
  const std::string html = report(synthetic());
  EXPECT_NE(html.find("<svg class=\"plot\" id=\"drop-causes\""), std::string::npos);
  EXPECT_NE(html.find("id=\"drops-by-link\""), std::string::npos);
  // Point 0 (end 32, radio:1): radio_up:1 drops 1 + seed over seeds 1..4: mean 3.5.
  EXPECT_NE(html.find("<tr><td>#0: 32, &quot;radio:1&quot;</td><td>radio_up:1</td><td>3.5</td>"), std::string::npos);
  EXPECT_EQ(count(html, "<td>rbc</td>"), 9u);
}

TEST(CampaignReport, DescribesASampledKeyByItsSpread) {
  CampaignData d = synthetic(1);
  d.columns.push_back("amets.gamma");
  for (RunRow& r : d.runs) {
    r.values.push_back({SweptValue::Kind::real, shortest_decimal(0.05 + 0.01 * static_cast<double>(r.run_id % 7))});
  }
  const CampaignStats stats = compute_statistics(d);
  ASSERT_EQ(stats.point_columns, std::vector<std::string>{"attacks[0].end"});
  const std::string html = campaign_report_html(d, stats);
  EXPECT_NE(html.find("<td>amets.gamma</td><td>sampled (Monte Carlo)</td><td>7 distinct values in [0.05, 0.11]</td>"),
            std::string::npos);
  EXPECT_NE(html.find("id=\"no-class-map\""), std::string::npos);  // a sampled key is no map axis
}

TEST(CampaignReport, RendersACampaignWithNoRunsYet) {
  CampaignData d;
  d.name = "empty";
  d.planned_runs = 12;
  const std::string html = report(d);
  EXPECT_NE(html.find("<title>railcosim campaign report: empty</title>"), std::string::npos);
  EXPECT_NE(html.find("12 planned runs are not recorded yet"), std::string::npos);
  EXPECT_NE(html.find("id=\"no-metric-plots\""), std::string::npos);
  EXPECT_NE(html.find("No run failed."), std::string::npos);
  EXPECT_NE(html.find("</body></html>"), std::string::npos);
}

TEST(CampaignReport, WritesTheSyntheticReportForTheBrowserCheck) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(RAILCOSIM_BINARY_DIR) / "test-campaign-report";
  fs::create_directories(dir);
  const std::string html = report(synthetic());
  {
    std::ofstream out(dir / "report.html", std::ios::binary);
    out << html;
  }
  std::ifstream in(dir / "report.html", std::ios::binary);
  const std::string back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(back, html);
  EXPECT_GE(count(html, "<svg class=\"plot\""), 8u);  // what the browser check expects at least
}

}  // namespace
}  // namespace railcosim::campaigns
