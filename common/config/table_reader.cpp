#include "config/table_reader.hpp"

#include "core/errors.hpp"

#include <sstream>
#include <toml++/toml.h>

namespace gouge {

namespace {
std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_range(const TableReader& r, std::string_view key, double v, const Range& range) {
  if (!std::isfinite(v)) r.fail(key, "must be a finite number");
  const bool below = range.min_open ? !(v > range.min) : !(v >= range.min);
  const bool above = range.max_open ? !(v < range.max) : !(v <= range.max);
  if (below || above) {
    std::string lo = range.min_open ? "> " : ">= ";
    std::string hi = range.max_open ? "< " : "<= ";
    std::string want;
    if (std::isfinite(range.min) && std::isfinite(range.max))
      want = "must be " + lo + show(range.min) + " and " + hi + show(range.max);
    else if (std::isfinite(range.min))
      want = "must be " + lo + show(range.min);
    else
      want = "must be " + hi + show(range.max);
    r.fail(key, want + " (got " + show(v) + ")");
  }
}
} // namespace

TableReader::TableReader(const toml::table* table, std::string file, std::string section)
    : table_(table), file_(std::move(file)), section_(std::move(section)) {}

void TableReader::fail(std::string_view key, std::string_view message) const {
  std::string where = file_ + ": [" + section_ + "]";
  if (!key.empty()) where += " " + std::string(key);
  throw UserError(where + ": " + std::string(message));
}

bool TableReader::has(std::string_view key) const {
  return table_ && table_->contains(key);
}

double TableReader::number(std::string_view key, double fallback, Range range) {
  read_.emplace(key);
  if (!has(key)) return fallback;
  const toml::node* n = table_->get(key);
  double v = 0;
  if (auto f = n->as_floating_point())
    v = f->get();
  else if (auto i = n->as_integer())
    v = static_cast<double>(i->get());
  else
    fail(key, "must be a number");
  check_range(*this, key, v, range);
  return v;
}

double TableReader::required_number(std::string_view key, Range range) {
  if (!has(key)) {
    read_.emplace(key);
    fail(key, "is required");
  }
  return number(key, 0, range);
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                                  std::int64_t max) {
  read_.emplace(key);
  if (!has(key)) return fallback;
  const toml::node* n = table_->get(key);
  std::int64_t v = 0;
  if (auto i = n->as_integer())
    v = i->get();
  else if (auto f = n->as_floating_point(); f && std::isfinite(f->get()) &&
                                            f->get() == std::floor(f->get()) &&
                                            std::abs(f->get()) < 9e15)
    v = static_cast<std::int64_t>(f->get());
  else
    fail(key, "must be an integer");
  if (v < min || v > max)
    fail(key, "must be between " + std::to_string(min) + " and " + std::to_string(max) + " (got " +
                  std::to_string(v) + ")");
  return v;
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  read_.emplace(key);
  if (!has(key)) return fallback;
  auto b = table_->get(key)->as_boolean();
  if (!b) fail(key, "must be true or false");
  return b->get();
}

std::string TableReader::string(std::string_view key, std::string fallback) {
  read_.emplace(key);
  if (!has(key)) return fallback;
  auto s = table_->get(key)->as_string();
  if (!s) fail(key, "must be a string");
  return s->get();
}

std::vector<std::string> TableReader::strings(std::string_view key,
                                              std::vector<std::string> fallback) {
  read_.emplace(key);
  if (!has(key)) return fallback;
  auto a = table_->get(key)->as_array();
  if (!a) fail(key, "must be an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    auto s = e.as_string();
    if (!s) fail(key, "must be an array of strings");
    out.push_back(s->get());
  }
  return out;
}

std::vector<double> TableReader::numbers(std::string_view key, std::vector<double> fallback,
                                         Range range) {
  read_.emplace(key);
  if (!has(key)) return fallback;
  auto a = table_->get(key)->as_array();
  if (!a) fail(key, "must be an array of numbers");
  std::vector<double> out;
  for (const auto& e : *a) {
    if (auto f = e.as_floating_point())
      out.push_back(f->get());
    else if (auto i = e.as_integer())
      out.push_back(static_cast<double>(i->get()));
    else
      fail(key, "must be an array of numbers");
    check_range(*this, key, out.back(), range);
  }
  return out;
}

void TableReader::finish() const {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    if (!read_.contains(k.str())) fail(k.str(), "unknown key");
  }
}

} // namespace gouge
