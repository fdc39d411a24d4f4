// outputs::JsonSink: the streamed text is exactly nlohmann's dump(2) of the document the same
// calls build as a tree (summary.json keeps its bytes while it is no longer held whole).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "outputs/json_sink.h"

namespace railcosim::outputs {
namespace {

using Json = nlohmann::ordered_json;

// A document with every shape the layout has: nested and empty objects and arrays, opened with
// begin or given whole, strings with escapes and UTF-8, a non-finite number, large integers.
void document(JsonSink& out) {
  out.begin_object(nullptr);
  out.value("name", "line \"A\"\n\tbr\u00fccke \u2192 RBC");
  out.value("seed", std::uint64_t{18446744073709551615u});
  out.value("nan", std::numeric_limits<double>::quiet_NaN());
  out.value("tenth", 0.1);
  out.begin_array("empty_opened");
  out.end();
  out.value("empty_given", Json::array());
  out.value("object_given", Json::object());
  out.begin_object("empty_object_opened");
  out.end();
  out.begin_array("trains");
  for (int i = 0; i < 3; ++i) out.value(nullptr, {{"id", i}, {"dropped", {{"attack", i}, {"loss", 0}}}, {"d", {0.5, i}}});
  out.begin_array(nullptr);
  out.value(nullptr, Json::array());
  out.begin_object(nullptr);
  out.value("deep", {{"deeper", Json::array({1, Json::object()})}});
  out.end();
  out.end();
  out.end();
  out.begin_object("nested");
  out.value("a", nullptr);
  out.end();
  out.end();
}

TEST(JsonSink, TheStreamedTextIsTheDumpOfTheTreeTheSameCallsBuild) {
  JsonTreeBuilder tree;
  document(tree);
  const Json whole = tree.take();
  std::ostringstream text;
  JsonStreamWriter writer(text);
  document(writer);
  EXPECT_EQ(text.str(), whole.dump(2));
  EXPECT_NE(text.str().find("\"nan\": null,"), std::string::npos);  // as dump writes a NaN
  EXPECT_EQ(whole["trains"].size(), 4u);
}

TEST(JsonSink, AnEmptyDocumentAndATopLevelArrayAreWrittenAsDumpWritesThem) {
  for (bool array : {false, true}) {
    JsonTreeBuilder tree;
    std::ostringstream text;
    JsonStreamWriter writer(text);
    for (JsonSink* s : {static_cast<JsonSink*>(&tree), static_cast<JsonSink*>(&writer)}) {
      if (array) {
        s->begin_array(nullptr);
        s->value(nullptr, 1);
      } else {
        s->begin_object(nullptr);
      }
      s->end();
    }
    EXPECT_EQ(text.str(), tree.take().dump(2));
  }
}

TEST(JsonSink, AKeyInAnArrayOrNoneInAnObjectIsAProgrammingError) {
  std::ostringstream text;
  JsonStreamWriter writer(text);
  writer.begin_array(nullptr);
  EXPECT_THROW(writer.value("k", 1), std::logic_error);
  writer.end();
  EXPECT_THROW(writer.end(), std::logic_error);
  JsonTreeBuilder tree;
  tree.begin_object(nullptr);
  EXPECT_THROW(tree.value(nullptr, 1), std::logic_error);
  EXPECT_THROW(tree.take(), std::logic_error);  // still open
  // A key given twice: the tree would keep the last, the text both; either way it is refused.
  tree.value("k", 1);
  EXPECT_THROW(tree.value("k", 2), std::logic_error);
  JsonStreamWriter twice(text);
  twice.begin_object(nullptr);
  twice.value("k", 1);
  EXPECT_THROW(twice.begin_array("k"), std::logic_error);
}

TEST(JsonSink, AStringThatIsNotUtf8ThrowsAsDumpDoes) {
  std::ostringstream text;
  JsonStreamWriter writer(text);
  writer.begin_object(nullptr);
  EXPECT_THROW(writer.value("bad", std::string("\xff\xfe")), nlohmann::json::type_error);
}

}  // namespace
}  // namespace railcosim::outputs
