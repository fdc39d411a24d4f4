#include "core/record_table.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace railcosim::core {
namespace {

TEST(RecordTable, CellsFormatAsExactTimesShortestRealsAndSymbolText) {
  Recorder rec;
  RecordTable& t = rec.table("packets", {{"t_s", ColumnKind::time}, {"train", ColumnKind::integer},
                                         {"latency_s", ColumnKind::real}, {"cause", ColumnKind::symbol}});
  t.append({Cell::of_time(milliseconds(1234)), Cell::of_int(3), Cell::of_real(0.1), t.symbol("attack")});
  t.append({Cell::of_time(nanoseconds(5)), Cell::of_int(1), Cell::of_real(1.0 / 3.0), t.symbol("queue")});
  t.append({Cell::of_time(Time::zero()), Cell::of_int(2), Cell::of_real(2.0), t.symbol("attack")});
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(format_cell(t, 0, 0), "1.234");
  EXPECT_EQ(format_cell(t, 0, 2), "0.1");
  EXPECT_EQ(format_cell(t, 1, 0), "0.000000005");
  EXPECT_EQ(format_cell(t, 1, 2), "0.3333333333333333");
  EXPECT_EQ(format_cell(t, 2, 3), "attack");
  EXPECT_EQ(format_cell(t, 1, 3), "queue");
  EXPECT_EQ(t.at(0, 3).integer, t.at(2, 3).integer);
}

TEST(RecordTable, ARowOfTheWrongWidthIsRejected) {
  RecordTable t("x", {{"a", ColumnKind::integer}, {"b", ColumnKind::real}});
  EXPECT_THROW(t.append({Cell::of_int(1)}), std::invalid_argument);
}

TEST(Recorder, AskingForAnExistingTableWithOtherColumnsIsAnError) {
  Recorder rec;
  rec.table("a", {{"x", ColumnKind::integer}});
  EXPECT_NO_THROW(rec.table("a", {{"x", ColumnKind::integer}}));
  EXPECT_THROW(rec.table("a", {{"y", ColumnKind::integer}}), std::invalid_argument);
}

}  // namespace
}  // namespace railcosim::core

namespace railcosim::core {
namespace {

TEST(Recorder, ATableReferenceStaysValidWhenMoreTablesAreAdded) {
  Recorder rec;
  RecordTable& first = rec.table("first", {{"x", ColumnKind::integer}});
  for (int i = 0; i < 100; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "t%d", i);  // (GCC 12 mis-warns -Wrestrict on "t" + string)
    rec.table(name, {{"x", ColumnKind::integer}});
  }
  first.append({Cell::of_int(42)});
  EXPECT_EQ(rec.find("first")->at(0, 0).integer, 42);
}

}  // namespace
}  // namespace railcosim::core

namespace railcosim::core {
namespace {

struct Collect : RowSink {
  std::vector<std::string> seen;
  void row(const RecordTable& table, std::size_t index) override {
    seen.push_back(format_cell(table, index, 0) + "," + format_cell(table, index, 1));
  }
};

TEST(RecordTable, ADrainHandsEveryRowToTheSinkInOrderAndForgetsThem) {
  RecordTable t("events", {{"t", ColumnKind::time}, {"kind", ColumnKind::symbol}});
  t.append({Cell::of_time(milliseconds(1)), t.symbol("trigger")});
  t.append({Cell::of_time(milliseconds(2)), t.symbol("hello")});
  Collect sink;
  t.drain(sink);
  EXPECT_EQ(sink.seen, (std::vector<std::string>{"0.001,trigger", "0.002,hello"}));
  EXPECT_EQ(t.rows(), 0u);
  EXPECT_EQ(t.appended(), 2u);
  // Symbols interned before the drain keep their codes.
  t.append({Cell::of_time(milliseconds(3)), t.symbol("trigger")});
  t.drain(sink);
  EXPECT_EQ(sink.seen.back(), "0.003,trigger");
  EXPECT_EQ(t.appended(), 3u);
}

TEST(RecordTable, ADrainOfAnEmptyTableCallsNothing) {
  RecordTable t("x", {{"a", ColumnKind::integer}, {"b", ColumnKind::integer}});
  Collect sink;
  t.drain(sink);
  EXPECT_TRUE(sink.seen.empty());
  EXPECT_EQ(t.appended(), 0u);
}

struct Throwing : RowSink {
  void row(const RecordTable&, std::size_t) override { throw std::runtime_error("disk full"); }
};

TEST(RecordTable, ADrainWhoseSinkThrowsKeepsTheRows) {
  RecordTable t("x", {{"a", ColumnKind::integer}, {"b", ColumnKind::integer}});
  t.append({Cell::of_int(1), Cell::of_int(2)});
  Throwing sink;
  EXPECT_THROW(t.drain(sink), std::runtime_error);
  EXPECT_EQ(t.rows(), 1u);
}

// Issue 12 (scale): the cells live in fixed blocks kept across drains; rows that straddle two
// blocks (3 columns into blocks of 4096 cells), many slices of them, and reserve() read back as
// appended.
TEST(RecordTable, RowsAcrossManyBlocksAndDrainsReadBackAsAppended) {
  RecordTable t("big", {{"a", ColumnKind::integer}, {"b", ColumnKind::real}, {"c", ColumnKind::time}});
  struct Check : RowSink {
    std::int64_t next = 0;
    void row(const RecordTable& table, std::size_t index) override {
      EXPECT_EQ(table.at(index, 0).integer, next);
      EXPECT_EQ(table.at(index, 1).real, 0.5 * static_cast<double>(next));
      EXPECT_EQ(table.at(index, 2).integer, 3 * next);
      ++next;
    }
  } sink;
  std::int64_t v = 0;
  for (int slice = 0; slice < 4; ++slice) {
    const int rows = slice == 2 ? 100 : 5000 + 3000 * slice;  // shrinking and growing slices
    if (slice == 3) t.reserve(20000);
    for (int r = 0; r < rows; ++r, ++v) {
      t.append({Cell::of_int(v), Cell::of_real(0.5 * static_cast<double>(v)), Cell::of_int(3 * v)});
    }
    EXPECT_EQ(t.rows(), static_cast<std::size_t>(rows));
    t.drain(sink);
    EXPECT_EQ(t.rows(), 0u);
  }
  EXPECT_EQ(sink.next, v);
  EXPECT_EQ(t.appended(), static_cast<std::uint64_t>(v));
}

}  // namespace
}  // namespace railcosim::core

namespace railcosim::core {
namespace {

// outputs/run_streams.h formats the series rows on another thread: hand_over moves the rows
// without a copy, carries the symbols interned since, counts them as drained here, and leaves
// both tables usable (the blocks go back and forth across many slices).
TEST(RecordTable, HandOverMovesTheRowsAndTheirSymbolsAndCountsThemDrained) {
  const std::vector<Column> columns{{"t", ColumnKind::time}, {"kind", ColumnKind::symbol}};
  RecordTable main("events", columns);
  RecordTable handed("events", columns);
  Collect sink;
  std::vector<std::string> expected;
  for (int slice = 0; slice < 3; ++slice) {
    const int rows = slice == 1 ? 5000 : 7;  // a slice over two blocks of cells
    for (int r = 0; r < rows; ++r) {
      const std::string kind = r == rows - 1 ? "new" + std::to_string(slice) : "trigger";
      main.append({Cell::of_time(milliseconds(slice * 10000 + r)), main.symbol(kind)});
      expected.push_back(format_cell(main, main.rows() - 1, 0) + "," + kind);
    }
    main.hand_over(handed);
    EXPECT_EQ(main.rows(), 0u);
    EXPECT_EQ(handed.rows(), static_cast<std::size_t>(rows));
    main.append({Cell::of_time(milliseconds(1)), main.symbol("after")});  // while `handed` is drained
    handed.drain(sink);
    Collect ignore;
    main.drain(ignore);
  }
  EXPECT_EQ(sink.seen, expected);
  EXPECT_EQ(main.appended(), 7u + 5000u + 7u + 3u);
}

TEST(RecordTable, HandOverRefusesOtherColumnsOrATableStillHoldingRows) {
  RecordTable t("x", {{"a", ColumnKind::integer}});
  t.append({Cell::of_int(1)});
  RecordTable other("x", {{"a", ColumnKind::real}});
  EXPECT_THROW(t.hand_over(other), std::invalid_argument);
  RecordTable full("x", {{"a", ColumnKind::integer}});
  full.append({Cell::of_int(2)});
  EXPECT_THROW(t.hand_over(full), std::logic_error);
  EXPECT_EQ(t.rows(), 1u);  // nothing moved
  EXPECT_EQ(full.rows(), 1u);
}

}  // namespace
}  // namespace railcosim::core
