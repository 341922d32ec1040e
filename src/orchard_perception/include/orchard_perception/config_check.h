/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_CONFIG_CHECK_H
#define ORCHARD_PERCEPTION_CONFIG_CHECK_H

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace orchard_perception
{
/**
 * @brief Checks the fields of a configuration one after the other and keeps
 * the first failure ("<field> must be ..."); the validate() methods of the
 * detector's configurations are chains of these calls.
 */
class ConfigCheck
{
public:
  /// @brief A field's name and value, for the checks that cover several fields.
  struct Field
  {
    const char* name;
    double value;
  };

  /// @brief Each of the fields must be finite and > lo.
  ConfigCheck& greater(std::initializer_list<Field> fields, double lo)
  {
    for (const Field& f : fields)
      greater(f.name, f.value, lo);
    return *this;
  }
  /// @brief Each of the fields must be finite and >= lo.
  ConfigCheck& atLeast(std::initializer_list<Field> fields, double lo)
  {
    for (const Field& f : fields)
      atLeast(f.name, f.value, lo);
    return *this;
  }
  /// @brief The field must be finite and > lo.
  ConfigCheck& greater(const char* field, double value, double lo)
  {
    return require(std::isfinite(value) && value > lo, field, "> " + num(lo));
  }
  /// @brief The field must be finite and >= lo.
  ConfigCheck& atLeast(const char* field, double value, double lo)
  {
    return require(std::isfinite(value) && value >= lo, field, ">= " + num(lo));
  }
  /// @brief The integer field must be >= lo.
  ConfigCheck& atLeast(const char* field, int value, int lo)
  {
    return require(value >= lo, field, ">= " + std::to_string(lo));
  }
  /// @brief The field must be finite and in the interval from lo to hi, each end open or closed.
  ConfigCheck& within(const char* field, double value, double lo, bool lo_open, double hi, bool hi_open)
  {
    const bool ok =
        std::isfinite(value) && (lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi);
    return require(ok, field,
                   std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]"));
  }
  /**
   * @brief A rule of its own: when ok is false, "<field> must be <rule>".
   * @param rule the requirement in words, e.g. "> min_row_width".
   */
  ConfigCheck& require(bool ok, const char* field, const std::string& rule)
  {
    if (!ok && error_.empty())
      error_ = std::string(field) + " must be " + rule;
    return *this;
  }
  /// @brief Keeps a sub-configuration's error (e.g. its validate()), when it is the first.
  ConfigCheck& then(const std::string& error)
  {
    if (error_.empty())
      error_ = error;
    return *this;
  }
  /// @return the first failure, empty when every check passed.
  const std::string& error() const { return error_; }

private:
  static std::string num(double v)
  {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return buf;
  }

  std::string error_;
};

/**
 * @brief A configuration that passed its validate(), for a constructor's initialiser list.
 * @param config the configuration. @param what its type's name, for the message.
 * @return config.
 * @throws std::invalid_argument "<what>: <first failure>".
 */
template <typename Config>
const Config& validated(const Config& config, const char* what)
{
  const std::string e = config.validate();
  if (!e.empty())
    throw std::invalid_argument(std::string(what) + ": " + e);
  return config;
}

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_CONFIG_CHECK_H
