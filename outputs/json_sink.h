#pragma once
// A JSON document made piece by piece, so that a large one is never held whole: summary.json at
// 10^4 trains is 35 MB of text, ~190 MB as nlohmann trees. The same calls either stream the text
// (JsonStreamWriter: exactly the bytes of nlohmann's dump(2) of the whole document) or build the
// tree (JsonTreeBuilder: to_json for callers that want the document as a value).
//
//   sink.begin_object(nullptr);          // the document
//   sink.value("seed", 7);
//   sink.begin_array("trains");
//   for (...) sink.value(nullptr, one_train);   // one small tree at a time
//   sink.end();
//   sink.end();
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace railcosim::outputs {

class JsonSink {
 public:
  virtual ~JsonSink() = default;
  // `key`: the member's name inside an object; nullptr for an array's element or the document.
  // Misuse (a key in an array, none in an object, a key given twice, end() without begin)
  // throws std::logic_error.
  virtual void value(const char* key, const nlohmann::ordered_json& v) = 0;
  virtual void begin_object(const char* key) = 0;
  virtual void begin_array(const char* key) = 0;
  virtual void end() = 0;  // closes the innermost open object or array
};

// Text indented by 2, as `out << std::setw(2) << document` writes it (no final newline). Strings
// that are not UTF-8 throw nlohmann's type_error, as that dump does.
class JsonStreamWriter final : public JsonSink {
 public:
  explicit JsonStreamWriter(std::ostream& out) : out_(out) {}
  void value(const char* key, const nlohmann::ordered_json& v) override;
  void begin_object(const char* key) override;
  void begin_array(const char* key) override;
  void end() override;

 private:
  struct Open {
    bool object;
    bool empty = true;
    std::vector<std::string> keys;  // an object's, to refuse one given twice
  };
  void member(const char* key);  // separator, indentation and key of the next member or element
  void indent(std::size_t depth);

  std::ostream& out_;
  std::vector<Open> open_;
};

class JsonTreeBuilder final : public JsonSink {
 public:
  void value(const char* key, const nlohmann::ordered_json& v) override;
  void begin_object(const char* key) override;
  void begin_array(const char* key) override;
  void end() override;
  // The document, once every begin has had its end.
  nlohmann::ordered_json take();

 private:
  nlohmann::ordered_json& slot(const char* key);  // where the next value goes

  nlohmann::ordered_json root_;
  // The open containers, outermost first: only ancestors of the next value, which inserting into
  // the innermost one never moves (its siblings may move; none is held).
  std::vector<nlohmann::ordered_json*> open_;
};

}  // namespace railcosim::outputs
