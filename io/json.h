// A small JSON value for reports (a mesh's summary, a run's report): objects keep their keys in
// insertion order, so the same run gives the same bytes. Numbers are written with 17 significant
// digits (they read back as the same doubles); non-finite numbers are written as null.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace evomesh {

class Json {
public:
  enum class Type { Null, Bool, Number, Integer, String, Array, Object };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), bool_(b) {}
  Json(double x) : type_(Type::Number), number_(x) {}
  Json(int i) : type_(Type::Integer), integer_(i) {}
  Json(long i) : type_(Type::Integer), integer_(i) {}
  Json(long long i) : type_(Type::Integer), integer_(i) {}
  Json(unsigned long i) : type_(Type::Integer), integer_(static_cast<std::int64_t>(i)) {}
  Json(unsigned long long i) : type_(Type::Integer), integer_(static_cast<std::int64_t>(i)) {}
  Json(const char* s) : type_(Type::String), string_(s) {}
  Json(std::string s) : type_(Type::String), string_(std::move(s)) {}

  static Json array() { Json j; j.type_ = Type::Array; return j; }
  static Json object() { Json j; j.type_ = Type::Object; return j; }

  Type type() const { return type_; }
  /// Object member access; creates the key (in order) when absent. Turns a null into an object.
  Json& operator[](const std::string& key);
  /// Appends to an array. Turns a null into an array.
  Json& push_back(Json value);
  /// Object lookup without insertion (nullptr when absent).
  const Json* find(const std::string& key) const;
  std::size_t size() const;

  bool as_bool() const { return bool_; }
  double as_number() const { return type_ == Type::Integer ? static_cast<double>(integer_) : number_; }
  std::int64_t as_integer() const { return type_ == Type::Integer ? integer_ : static_cast<std::int64_t>(number_); }
  const std::string& as_string() const { return string_; }
  const std::vector<Json>& items() const { return items_; }
  const std::vector<std::pair<std::string, Json>>& members() const { return members_; }

  /// Compact (indent < 0) or pretty-printed text.
  std::string dump(int indent = 2) const;

private:
  void write(std::string& out, int indent, int depth) const;

  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0.0;
  std::int64_t integer_ = 0;
  std::string string_;
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

/// JSON string escaping (quotes included).
std::string json_quote(const std::string& s);

}  // namespace evomesh
