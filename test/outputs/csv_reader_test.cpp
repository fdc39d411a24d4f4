// outputs::CsvReader: RFC 4180 records, and a `file:line: error:` for every kind of damage.
#include "outputs/csv_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;

std::string write(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::path(RAILCOSIM_BINARY_DIR) / "test-csv-reader";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The message of the CsvError that reading all of `path` throws ("" if none).
std::string error_reading(const std::string& path, const char* column = nullptr) {
  try {
    CsvReader csv(path);
    if (column) csv.column(column);
    while (csv.next()) {
      for (std::size_t c = 0; c < csv.header().size(); ++c) csv.number(c);
    }
  } catch (const CsvError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvReader, ReadsQuotedFieldsWithCommasQuotesAndLineEnds) {
  const std::string path = write("quoted.csv", "a,b,c\r\n1,\"x,y\",\"say \"\"hi\"\"\"\n2,\"two\nlines\",\n");
  CsvReader csv(path);
  ASSERT_EQ(csv.header(), (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.field(1), "x,y");
  EXPECT_EQ(csv.field(2), "say \"hi\"");
  ASSERT_TRUE(csv.next());
  EXPECT_EQ(csv.line(), 3u);
  EXPECT_EQ(csv.field(1), "two\nlines");
  EXPECT_EQ(csv.field(2), "");
  EXPECT_FALSE(csv.next());
}

TEST(CsvReader, NumbersAcceptTheWrittenFormsIncludingNanAndInfinities) {
  CsvReader csv(write("numbers.csv", "v\n0.1\n-2.5e-7\nnan\ninf\n-inf\n"));
  std::vector<double> v;
  while (csv.next()) v.push_back(csv.number(0));
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], 0.1);
  EXPECT_EQ(v[1], -2.5e-7);
  EXPECT_TRUE(std::isnan(v[2]));
  EXPECT_EQ(v[3], INFINITY);
  EXPECT_EQ(v[4], -INFINITY);
}

TEST(CsvReader, AFileTruncatedMidLineIsAnErrorOnThatLine) {
  const std::string path = write("truncated.csv", "a,b\n1,2\n3,");
  EXPECT_EQ(error_reading(path), path + ":3: error: the file ends inside a line (truncated?): the last line has no line end");
}

TEST(CsvReader, AShortRowIsAnErrorNamingBothFieldCounts) {
  const std::string path = write("short.csv", "a,b,c\n1,2,3\n4,5\n");
  EXPECT_EQ(error_reading(path), path + ":3: error: the record has 2 field(s), the header has 3");
}

TEST(CsvReader, AMissingColumnIsAnErrorOnTheHeaderLine) {
  const std::string path = write("missing.csv", "a,b\n1,2\n");
  EXPECT_EQ(error_reading(path, "t_s"), path + ":1: error: missing column 't_s' in the header");
}

TEST(CsvReader, ABadNumberIsAnErrorNamingTheColumnAndTheText) {
  const std::string path = write("bad-number.csv", "a,b\n1,2\n3,4x\n");
  EXPECT_EQ(error_reading(path), path + ":3: error: column 'b': '4x' is not a number");
}

TEST(CsvReader, RandomBytesAreAnErrorNotACrash) {
  std::string bytes = "a,b\n1,2\n";
  std::uint32_t x = 12345;
  for (int i = 0; i < 4096; ++i) {
    x = x * 1664525u + 1013904223u;
    bytes += static_cast<char>(x >> 24);
  }
  const std::string path = write("random.csv", bytes);
  const std::string e = error_reading(path);
  EXPECT_EQ(e.rfind(path + ":", 0), 0u) << e;
  EXPECT_NE(e.find(": error: "), std::string::npos) << e;
}

TEST(CsvReader, AControlByteIsNamed) {
  const std::string path = write("nul.csv", std::string("a,b\n1,\0\n", 8));
  EXPECT_EQ(error_reading(path), path + ":2: error: unexpected control byte 0x00 (a damaged file?)");
}

TEST(CsvReader, AnUnterminatedQuoteIsAnErrorWhereTheRecordStarts) {
  const std::string path = write("quote.csv", "a,b\n1,\"open\n2,3\n");
  EXPECT_EQ(error_reading(path), path + ":2: error: the file ends inside a quoted field (truncated?)");
}

TEST(CsvReader, AnEmptyFileHasNoHeader) {
  const std::string path = write("empty.csv", "");
  EXPECT_EQ(error_reading(path), path + ":1: error: the file is empty (no header line)");
}

TEST(CsvReader, AMissingFileIsAnError) {
  EXPECT_EQ(error_reading("/nonexistent/x.csv"), "/nonexistent/x.csv: error: cannot open the file");
}

}  // namespace
}  // namespace railcosim::outputs
