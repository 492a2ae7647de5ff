// Named controller parameters handed across the plugin boundary (off-RT only).
// The app fills a ParameterSet from YAML, recording where each value came from;
// a plugin takes what it knows and the app rejects the keys nobody took, so a
// typo in a task file is an error naming file, line and key, never silently ignored.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "purkinje/types/error.hpp"

namespace purkinje {

class ParameterSet {
 public:
  enum class Kind { kNumbers, kText, kFlag };

  struct Value {
    Kind kind = Kind::kNumbers;
    std::vector<double> numbers;  // a scalar is a list of one
    std::string text;
    bool flag = false;
    std::string origin;  // "file.yaml:12:5", for error messages
    mutable bool taken = false;
  };

  explicit ParameterSet(std::string context = {}) : context_(std::move(context)) {}

  const std::string& context() const { return context_; }

  void set_numbers(const std::string& key, std::vector<double> values, std::string origin = {}) {
    Value v;
    v.kind = Kind::kNumbers;
    v.numbers = std::move(values);
    v.origin = std::move(origin);
    values_[key] = std::move(v);
  }
  void set_text(const std::string& key, std::string text, std::string origin = {}) {
    Value v;
    v.kind = Kind::kText;
    v.text = std::move(text);
    v.origin = std::move(origin);
    values_[key] = std::move(v);
  }
  void set_flag(const std::string& key, bool flag, std::string origin = {}) {
    Value v;
    v.kind = Kind::kFlag;
    v.flag = flag;
    v.origin = std::move(origin);
    values_[key] = std::move(v);
  }

  bool has(const std::string& key) const { return values_.count(key) != 0; }

  // A scalar in [min, max]; `fallback` when absent.
  double number(const std::string& key, double fallback, double min, double max) const {
    const Value* v = find(key, Kind::kNumbers, "a number");
    if (v == nullptr) return fallback;
    if (v->numbers.size() != 1) fail(key, *v, "a single number, got a list of " + std::to_string(v->numbers.size()));
    check_range(key, *v, v->numbers[0], min, max);
    return v->numbers[0];
  }

  // A whole number in [min, max] (|min|, |max| <= 2^53, exact as doubles); a fraction is refused,
  // never cut; `fallback` when absent.
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max) const {
    const Value* v = find(key, Kind::kNumbers, "an integer");
    if (v == nullptr) return fallback;
    const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    if (v->numbers.size() != 1) fail(key, *v, expected + ", got a list of " + std::to_string(v->numbers.size()));
    const double x = v->numbers[0];
    if (!(x >= static_cast<double>(min) && x <= static_cast<double>(max)) || std::floor(x) != x)
      fail(key, *v, expected + ", got " + std::to_string(x));
    return static_cast<std::int64_t>(x);
  }

  // A list of exactly `count` numbers, each in [min, max]; `fallback` when absent.
  std::vector<double> numbers(const std::string& key, std::size_t count, std::vector<double> fallback,
                              double min, double max) const {
    const Value* v = find(key, Kind::kNumbers, "a list of " + std::to_string(count) + " numbers");
    if (v == nullptr) return fallback;
    if (v->numbers.size() != count)
      fail(key, *v, "a list of " + std::to_string(count) + " numbers, got " + std::to_string(v->numbers.size()));
    for (double x : v->numbers) check_range(key, *v, x, min, max);
    return v->numbers;
  }

  std::string text(const std::string& key, std::string fallback) const {
    const Value* v = find(key, Kind::kText, "a string");
    return v == nullptr ? fallback : v->text;
  }

  bool flag(const std::string& key, bool fallback) const {
    const Value* v = find(key, Kind::kFlag, "true or false");
    return v == nullptr ? fallback : v->flag;
  }

  // Keys present but never read by the consumer: the caller reports them as unknown.
  std::vector<std::pair<std::string, std::string>> untaken() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [key, v] : values_)
      if (!v.taken) out.emplace_back(key, v.origin);
    return out;
  }

 private:
  const Value* find(const std::string& key, Kind kind, const std::string& expected) const {
    auto it = values_.find(key);
    if (it == values_.end()) return nullptr;
    it->second.taken = true;
    if (it->second.kind != kind) fail(key, it->second, expected);
    return &it->second;
  }
  void check_range(const std::string& key, const Value& v, double x, double min, double max) const {
    if (!(x >= min && x <= max))
      fail(key, v, "values in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + std::to_string(x));
  }
  [[noreturn]] void fail(const std::string& key, const Value& v, const std::string& expected) const {
    std::string where = v.origin.empty() ? context_ : v.origin;
    throw ParameterError(where + ": " + (context_.empty() ? "" : context_ + ".") + key + ": expected " + expected);
  }

  std::string context_;
  std::map<std::string, Value> values_;
};

}  // namespace purkinje
