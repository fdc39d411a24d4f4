// The report's plots (outputs/report_plots.h) and figure files (outputs/report_figures.h): one
// colour per node in every plot, a readable subset with an envelope for long fleets, envelopes
// that keep what thinning drops, SI ticks, figure files named after the paper's figures, drop
// charts that say when nothing was recorded, and a figures folder that never replaces what is
// not ours.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "outputs/csv_reader.h"
#include "outputs/report.h"
#include "outputs/report_figures.h"
#include "outputs/report_plots.h"
#include "outputs/run.h"
#include "outputs/svg_plot.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kWork = fs::path(RAILCOSIM_BINARY_DIR) / "test-report-plots";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const RunRecord& attack_run() {
  static const RunRecord r = [] {
    scenarios::RunOptions o;
    // One folder per test: ctest runs the tests of this file in parallel processes.
    o.out_dir = (kWork / (std::string("attack-train3-") + testing::UnitTest::GetInstance()->current_test_info()->name())).string();
    o.force = true;
    return run_scenario(scenarios::load_scenario((kSource / "scenarios/paper/attack-train3.yaml").string()), o);
  }();
  return r;
}

// Each `opening` + "#RRGGBB" whose tag (with more attributes if `more_attributes`) is followed
// by <title>NODE</title>: NODE → the colour. A plain scan, not std::regex: libstdc++'s regex
// executor recurses once per character, and a polyline's thousands of points overflowed the
// stack of the sanitizer build at -O1.
void collect(const std::string& svg, const std::string& opening, bool more_attributes,
             std::map<std::string, std::set<std::string>>& out) {
  for (std::size_t at = svg.find(opening); at != std::string::npos; at = svg.find(opening, at + 1)) {
    const std::size_t colour = at + opening.size();
    if (svg.compare(colour, 1, "#") != 0) continue;
    const std::size_t tag_end = svg.find('>', colour);
    if (tag_end == std::string::npos || (!more_attributes && tag_end != colour + 8)) continue;
    if (svg.compare(tag_end + 1, 7, "<title>") != 0) continue;
    const std::size_t name = tag_end + 8;
    const std::size_t name_end = svg.find('<', name);
    if (name_end == std::string::npos || svg.compare(name_end, 8, "</title>") != 0) continue;
    out[svg.substr(name, name_end - name)].insert(svg.substr(colour, 7));
  }
}

// Every drawn series of every plot: its node (from its <title>) → the colours it was drawn in.
std::map<std::string, std::set<std::string>> colours_by_node(const std::vector<ReportPlot>& plots) {
  std::map<std::string, std::set<std::string>> out;
  for (const ReportPlot& p : plots) {
    collect(p.svg, "<polyline class=\"series\" fill=\"none\" stroke=\"", true, out);
    collect(p.svg, "<g class=\"series\" fill=\"", false, out);
  }
  return out;
}

TEST(ReportPlots, EveryNodeHasOneColourInEveryPlotAndTheLeaderIsBlack) {
  const RunFolder folder = read_run_folder(attack_run().out_dir);
  const std::vector<ReportPlot> plots = report_plots(folder.record, folder.series);
  const auto colours = colours_by_node(plots);
  ASSERT_EQ(colours.size(), 4u);  // leader, train 1..3
  std::set<std::string> all;
  for (const auto& [node, set] : colours) {
    EXPECT_EQ(set.size(), 1u) << node << " is drawn in " << set.size() << " colours";
    all.insert(*set.begin());
  }
  EXPECT_EQ(all.size(), 4u);  // no two nodes share a colour
  EXPECT_EQ(*colours.at("leader").begin(), "#000000");
  EXPECT_EQ(*colours.at("train 1").begin(), "#0072B2");
  // The β strip uses the same colours.
  const auto beta = std::find_if(plots.begin(), plots.end(), [](const ReportPlot& p) { return p.id == "beta"; });
  ASSERT_NE(beta, plots.end());
  EXPECT_NE(beta->svg.find("<g class=\"series\" fill=\"#009E73\"><title>train 3</title><rect"), std::string::npos)
      << "train 3 was cut off 30–34 s and detected: its strip has a bar in its colour";
}

TEST(ReportPlots, EveryPlotHasAxisLabelsWithUnitsAndSiTicks) {
  const RunFolder folder = read_run_folder(attack_run().out_dir);
  for (const ReportPlot& p : report_plots(folder.record, folder.series)) {
    if (p.svg.rfind("<svg class=\"plot\"", 0) == 0) {
      const std::regex label(R"re(<text class="(xlabel|ylabel)"[^>]*>[^<]*\[[^\]<]+\]</text>)re");
      EXPECT_EQ(std::distance(std::sregex_iterator(p.svg.begin(), p.svg.end(), label), std::sregex_iterator()), 2) << p.id;
    }
    EXPECT_EQ(p.svg.find("e+"), std::string::npos) << p.id << ": a tick in exponent form";
  }
}

TEST(ReportPlots, FigureFilesAreNamedAfterThePapersFigures) {
  const RunFolder folder = read_run_folder(attack_run().out_dir);
  std::vector<std::string> files;
  for (const ReportPlot& p : report_plots(folder.record, folder.series)) files.push_back(p.file);
  const std::vector<std::string> expected{"fig10-position-error", "fig09-velocity-error", "fig12-position", "fig11-velocity",
                                          "accel-demand", "detector-beta", "trigger-threshold", "fig13-trigger-interval",
                                          "drops-by-train", "drops-by-cause", "drops-by-link", "drops-by-attack"};
  EXPECT_EQ(files, expected);
  RunRecord calm = folder.record;
  calm.attacks.clear();
  files.clear();
  for (const ReportPlot& p : report_plots(calm, folder.series)) files.push_back(p.file);
  EXPECT_EQ(files[0], "fig05-position-error");
  EXPECT_EQ(files[1], "fig04-velocity-error");
  EXPECT_EQ(files[2], "fig06-position");
  EXPECT_EQ(files[3], "fig07-velocity");
}

// A synthetic folder of N followers: timeseries.csv with an oscillating demand, positions along
// 400 km, and a record with the followers' numbers.
struct Fleet {
  RunRecord record;
  ReportSeries series{1};
};

Fleet synthetic_fleet(std::size_t followers, std::size_t rows, const std::string& name) {
  fs::create_directories(kWork);
  const fs::path csv = kWork / (name + ".csv");
  {
    std::ofstream out(csv);
    out << "t_s,train,position_m,velocity_mps,position_error_m,velocity_error_mps,accel_demand_mps2,threshold,beta\n";
    for (std::size_t r = 0; r < rows; ++r) {
      const double t = 0.1 * static_cast<double>(r);
      for (std::size_t i = 0; i <= followers; ++i) {
        const double e = i == 0 ? 0.0 : std::sin(t + static_cast<double>(i)) * static_cast<double>(i);
        out << t << ',' << i << ',' << 400000.0 - 8000.0 * static_cast<double>(i) + 60 * t << ",60," << e << ',' << e / 10
            << ',' << (r % 2 ? 1.0 : -1.0) * static_cast<double>(i) << ",0.05," << (i == 7 && t >= 3 && t < 4 ? 1 : 0) << '\n';
      }
    }
  }
  Fleet f;
  f.record.duration_s = 0.1 * static_cast<double>(rows - 1);
  for (std::size_t i = 1; i <= followers; ++i) {
    TrainNumbers t;
    t.id = static_cast<std::uint32_t>(i);
    t.peak_abs_position_error_m = i == 23 ? 1e3 : static_cast<double>(i % 5);
    f.record.trains.push_back(t);
  }
  f.series = ReportSeries(followers + 1);
  CsvReader reader(csv.string());
  f.series.read_timeseries(reader);
  f.series.has_events = false;
  return f;
}

TEST(ReportPlots, FiftyFollowersDrawSixInColourAndTheEnvelopeOfAll) {
  const Fleet f = synthetic_fleet(50, 200, "fifty");
  const NodeColors colors = node_colors(f.record);
  EXPECT_TRUE(colors.subset);
  EXPECT_EQ(colors.drawn.size(), 6u);
  const std::set<std::uint32_t> drawn(colors.drawn.begin(), colors.drawn.end());
  EXPECT_TRUE(drawn.count(1) && drawn.count(50) && drawn.count(23)) << "first, last and the worst (23) are drawn";
  EXPECT_EQ(colors.color_of(0), "#000000");
  const std::vector<ReportPlot> plots = report_plots(f.record, f.series);
  for (const ReportPlot& p : plots) {
    if (p.id != "position_error" && p.id != "velocity_error" && p.id != "threshold") continue;
    const std::regex series("class=\"series\"");
    EXPECT_EQ(std::distance(std::sregex_iterator(p.svg.begin(), p.svg.end(), series), std::sregex_iterator()), 6) << p.id;
    EXPECT_NE(p.svg.find("<title>all 50 (min–max)</title>"), std::string::npos) << p.id;
    EXPECT_NE(p.svg.find("Drawn: trains 1, "), std::string::npos) << p.id;
  }
  // The envelope spans every follower: position errors reach ±50 (train 50's amplitude).
  const auto pe = std::find_if(plots.begin(), plots.end(), [](const ReportPlot& p) { return p.id == "position_error"; });
  ASSERT_NE(pe, plots.end());
  EXPECT_NE(pe->svg.find(">50</text>"), std::string::npos);
  EXPECT_NE(pe->svg.find(">-50</text>"), std::string::npos);
  // β: one row per follower, every one labelled or skipped evenly; train 7's detection in grey
  // (not drawn in colour) at 3–4 s.
  const auto beta = std::find_if(plots.begin(), plots.end(), [](const ReportPlot& p) { return p.id == "beta"; });
  ASSERT_NE(beta, plots.end());
  const std::regex strip("<g class=\"series\"");
  EXPECT_EQ(std::distance(std::sregex_iterator(beta->svg.begin(), beta->svg.end(), strip), std::sregex_iterator()), 50);
  EXPECT_NE(beta->svg.find("<g class=\"series\" fill=\"#888888\"><title>train 7</title><rect"), std::string::npos);
  // Positions along 400 km are ticked in km.
  const auto pos = std::find_if(plots.begin(), plots.end(), [](const ReportPlot& p) { return p.id == "position"; });
  ASSERT_NE(pos, plots.end());
  EXPECT_NE(pos->svg.find("position S_i [km]"), std::string::npos);
  EXPECT_NE(pos->svg.find(">400</text>"), std::string::npos);
}

TEST(ReportPlots, TheDemandIsOnePanelPerTrain) {
  const Fleet f = synthetic_fleet(3, 100, "three");
  for (const ReportPlot& p : report_plots(f.record, f.series)) {
    if (p.id != "accel_demand") continue;
    const std::regex frame("<rect x=\"72\" y=\"[0-9.]+\" width=\"618\"");
    EXPECT_EQ(std::distance(std::sregex_iterator(p.svg.begin(), p.svg.end(), frame), std::sregex_iterator()), 3);
    return;
  }
  FAIL() << "no accel_demand plot";
}

TEST(ReportSeriesEnvelope, EachPointKeepsTheSmallestAndLargestValueOfItsBucket) {
  // 1 train + leader: cap 1500 points; 20000 rows thin it to a stride of 8 or more.
  const Fleet f = synthetic_fleet(1, 20000, "long");
  const ThinnedSeries& s = f.series.series().at(1);
  ASSERT_GT(s.offered, s.t.size());
  std::uint64_t stride = s.offered / s.t.size();
  while (s.offered > stride * s.t.size()) ++stride;
  EXPECT_EQ(stride, s.stride);
  const std::size_t demand = static_cast<std::size_t>(Plotted::accel_demand);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    // The demand alternates ±1 row by row: every bucket of two or more rows spans [-1, 1], while
    // the kept value alone is always −1 (even rows).
    EXPECT_EQ(s.y[demand][i], -1.0);
    EXPECT_EQ(s.low[demand][i], -1.0) << i;
    EXPECT_EQ(s.high[demand][i], 1.0) << i;
  }
}

TEST(ReportPlots, DropChartsSayWhetherNothingWasDroppedOrNothingWasRecorded) {
  const Fleet f = synthetic_fleet(3, 10, "drops");
  auto chart = [](const std::vector<ReportPlot>& plots, const std::string& id) {
    return std::find_if(plots.begin(), plots.end(), [&](const ReportPlot& p) { return p.id == id; })->svg;
  };
  const std::vector<ReportPlot> known = report_plots(f.record, f.series, true);
  EXPECT_NE(chart(known, "drops_by_cause").find("no copy was dropped"), std::string::npos);
  const std::vector<ReportPlot> unknown = report_plots(f.record, f.series, false);
  for (const char* id : {"drops_by_train", "drops_by_cause", "drops_by_link"}) {
    EXPECT_EQ(chart(unknown, id).find("no copy was dropped"), std::string::npos) << id;
    EXPECT_NE(chart(unknown, id).find("not recorded"), std::string::npos) << id;
  }
}

TEST(ReportFigures, WritesEveryPlotAsAStandaloneSvgNamedAfterThePaper) {
  const fs::path out = kWork / "figures-of-attack-train3";
  fs::remove_all(out);
  const FigureFiles files = write_figures(attack_run().out_dir, out.string());
  EXPECT_TRUE(fs::exists(out / ".railcosim-figures"));
  for (const char* name : {"fig09-velocity-error.svg", "fig10-position-error.svg", "fig11-velocity.svg", "fig12-position.svg",
                           "fig13-trigger-interval.svg", "accel-demand.svg", "drops-by-cause.svg"}) {
    const std::string svg = slurp(out / name);
    EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg ", 0), 0u) << name;
    EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos) << name;
  }
  const bool converter = files.note.find("rsvg-convert not found") == std::string::npos;
  EXPECT_EQ(files.written.size(), converter ? 36u : 12u);
  if (converter) {
    EXPECT_EQ(slurp(out / "fig10-position-error.pdf").rfind("%PDF", 0), 0u);
    EXPECT_EQ(slurp(out / "fig10-position-error.png").substr(1, 3), "PNG");
  }
  // Ours: written again in place, with nothing left beside it.
  std::ofstream(out / "fig99-stale.svg") << "old";
  write_figures(attack_run().out_dir, out.string());
  EXPECT_FALSE(fs::exists(out / "fig99-stale.svg"));
  std::size_t beside = 0;
  for (const auto& e : fs::directory_iterator(kWork)) {
    beside += e.path().filename().string().rfind(".figures-of-attack-train3.", 0) == 0;
  }
  EXPECT_EQ(beside, 0u);
}

TEST(ReportFigures, RefusesAFolderItDidNotWriteAndLeavesItAsItIs) {
  const fs::path mine = kWork / "my-papers";
  fs::remove_all(mine);
  fs::create_directories(mine);
  std::ofstream(mine / "thesis.tex") << "chapter 1";
  EXPECT_THROW(write_figures(attack_run().out_dir, mine.string()), OutputExistsError);
  EXPECT_EQ(slurp(mine / "thesis.tex"), "chapter 1");
  EXPECT_EQ(std::distance(fs::directory_iterator(mine), fs::directory_iterator()), 1);
  const fs::path file = kWork / "a-file";
  std::ofstream(file) << "x";
  EXPECT_THROW(write_figures(attack_run().out_dir, file.string()), OutputExistsError);
  EXPECT_EQ(slurp(file), "x");
}

TEST(ReportFigures, AFiguresFolderWithAFileOfTheUsersIsNotOursToReplace) {
  const fs::path out = kWork / "figures-with-notes";
  fs::remove_all(out);
  write_figures(attack_run().out_dir, out.string());
  std::ofstream(out / "my-notes.txt") << "keep";
  EXPECT_THROW(write_figures(attack_run().out_dir, out.string()), OutputExistsError);
  EXPECT_EQ(slurp(out / "my-notes.txt"), "keep");
  fs::remove(out / "my-notes.txt");
  fs::create_directories(out / "sub");
  EXPECT_THROW(write_figures(attack_run().out_dir, out.string()), OutputExistsError);
  EXPECT_TRUE(fs::exists(out / "sub"));
}

// A link to a folder was refused as "exists and is not a folder". It stands for its target now
// (as `report DIR` writes through a link to a run folder): the figures go there, the link stays.
// A link to nothing or to a file is refused as a link, and left as it is.
TEST(ReportFigures, ALinkToAFolderIsWrittenThroughAndALinkToNothingIsRefusedAsALink) {
  const fs::path target = kWork / "figures-link-target", link = kWork / "figures-link";
  fs::remove_all(target);
  fs::remove(link);
  fs::create_directories(target);
  fs::create_directory_symlink(target, link);
  const FigureFiles files = write_figures(attack_run().out_dir, link.string());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::exists(target / ".railcosim-figures"));
  EXPECT_TRUE(fs::exists(target / "fig10-position-error.svg"));
  ASSERT_FALSE(files.written.empty());
  EXPECT_EQ(fs::path(files.written.front()).parent_path(), link);
  write_figures(attack_run().out_dir, link.string() + "/");  // ours now: replaced, through the link
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::exists(target / "fig10-position-error.svg"));
  check_figures_folder(link.string());

  const fs::path dangling = kWork / "figures-link-to-nothing";
  fs::remove(dangling);
  fs::create_directory_symlink(kWork / "no-such-folder", dangling);
  try {
    write_figures(attack_run().out_dir, dangling.string());
    ADD_FAILURE() << "a link to nothing was accepted";
  } catch (const OutputExistsError& e) {
    EXPECT_EQ(std::string(e.what()), dangling.string() + " is a symbolic link to " + (kWork / "no-such-folder").string() +
                                         ", which does not exist; give a new folder for the figures, or a link to one");
  }
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_FALSE(fs::exists(kWork / "no-such-folder"));
  const fs::path file = kWork / "figures-a-file", to_file = kWork / "figures-link-to-file";
  std::ofstream(file) << "x";
  fs::remove(to_file);
  fs::create_symlink(file, to_file);
  try {
    check_figures_folder(to_file.string());
    ADD_FAILURE() << "a link to a file was accepted";
  } catch (const OutputExistsError& e) {
    EXPECT_NE(std::string(e.what()).find("is a symbolic link to " + file.string() + ", which is not a folder"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(file), "x");
}

TEST(ReportFigures, AFolderNamedWithATrailingSlashIsTheFolder) {
  const fs::path out = kWork / "figures-slash";
  fs::remove_all(out);
  write_figures(attack_run().out_dir, out.string() + "/");
  EXPECT_TRUE(fs::exists(out / "fig10-position-error.svg"));
  write_figures(attack_run().out_dir, out.string() + "/");  // ours: replaced in place
  EXPECT_TRUE(fs::exists(out / "fig10-position-error.svg"));
}

TEST(ReportFigures, TheSameRunGivesTheSameBytesPdfIncluded) {
  const fs::path a = kWork / "figures-a", b = kWork / "figures-b";
  fs::remove_all(a);
  fs::remove_all(b);
  const FigureFiles fa = write_figures(attack_run().out_dir, a.string());
  write_figures(attack_run().out_dir, b.string());
  for (const std::string& path : fa.written) {
    const fs::path name = fs::path(path).filename();
    EXPECT_EQ(slurp(a / name), slurp(b / name)) << name;
  }
}

TEST(ReportFigures, AFolderWithoutTimeseriesSaysWhichPlotsItCannotHave) {
  const fs::path run = kWork / "no-csv";
  fs::remove_all(run);
  fs::copy(attack_run().out_dir, run, fs::copy_options::recursive);
  fs::remove(run / "timeseries.csv");
  fs::remove(run / "events.csv");
  // summary.json lists them: a folder that says it has them but has not is damaged, so take
  // them out of `files` as a run with outputs.files would.
  std::string summary = slurp(run / "summary.json");
  for (const char* f : {"\"timeseries.csv\",", "\"events.csv\","}) {
    const auto at = summary.find(f);
    ASSERT_NE(at, std::string::npos) << f;
    summary.erase(at, std::string(f).size());
  }
  std::ofstream(run / "summary.json", std::ios::trunc) << summary;
  const fs::path out = kWork / "figures-no-csv";
  fs::remove_all(out);
  const FigureFiles files = write_figures(run.string(), out.string());
  EXPECT_NE(files.note.find("no time plots: the run folder has no timeseries.csv"), std::string::npos) << files.note;
  EXPECT_NE(files.note.find("no trigger-interval plot"), std::string::npos) << files.note;
  EXPECT_FALSE(fs::exists(out / "fig10-position-error.svg"));
  EXPECT_TRUE(fs::exists(out / "drops-by-cause.svg"));
}

TEST(ReportPlots, TheDropChartBySenderUsesEachNodesColour) {
  const RunFolder folder = read_run_folder(attack_run().out_dir);
  for (const ReportPlot& p : report_plots(folder.record, folder.series)) {
    if (p.id != "drops_by_train") continue;
    EXPECT_NE(p.svg.find("fill=\"#000000\""), std::string::npos);  // the leader's bar
    EXPECT_NE(p.svg.find("fill=\"#009E73\""), std::string::npos);  // train 3's
    EXPECT_NE(p.svg.find("<text class=\"xlabel\""), std::string::npos);
    EXPECT_NE(p.svg.find("dropped copies [copies]"), std::string::npos);
    return;
  }
  FAIL() << "no drops_by_train chart";
}

TEST(ReportFigures, ADamagedRunFolderWritesNothing) {
  const fs::path damaged = kWork / "damaged";
  fs::remove_all(damaged);
  fs::create_directories(damaged);
  fs::copy(attack_run().out_dir, damaged, fs::copy_options::recursive);
  fs::resize_file(damaged / "timeseries.csv", 5000);
  const fs::path out = kWork / "figures-of-damaged";
  fs::remove_all(out);
  EXPECT_THROW(write_figures(damaged.string(), out.string()), DamagedInputError);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace railcosim::outputs
