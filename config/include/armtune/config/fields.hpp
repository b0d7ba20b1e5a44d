// Each setting described once. A settings struct lists its settings in one FieldTable — the
// config key, the member the value lives in, what is allowed, and the unit or meaning — and
// that list is the struct's config reader (FieldTable::read), its validation
// (FieldTable::validate, behind the struct's validate()) and its run-record writer
// (FieldTable::for_each_value), so the three cannot drift apart. Cross-field rules (θ_lo < θ_hi)
// are listed in the same table as orders between two number fields.
//
// Messages have one shape everywhere: the key, the value, what is allowed —
//   reading:    configs/paper.toml: tuning.aspso.theta_lo = 1.5: must be in (0, 1)
//   validate(): aspso.theta_lo = 1.5: must be in (0, 1)
// A reader names the config key (`budget`); validate() names the field as a caller of the API
// and the run record know it (`max_evaluations`); for most settings the two are the same.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "armtune/config/enum_names.hpp"
#include "armtune/config/format.hpp"
#include "armtune/config/node.hpp"
#include "armtune/config/range.hpp"

namespace armtune {

// A setting's value as a run record holds it; std::monostate is null (a criterion that is off).
using FieldValue =
    std::variant<std::monostate, bool, std::int64_t, std::uint64_t, double, std::string, std::vector<std::string>>;

// The value as echoed in a message: 3, 0.25, true, "clamp", ["aspso", "pso"], null.
std::string describe_value(const FieldValue& value);

template <class S>
class Field {
 public:
  using Reader = std::function<void(const ConfigNode&, S&)>;
  using Checker = std::function<std::string(const S&)>;  // "" or "= 3: must be ..."
  using Getter = std::function<FieldValue(const S&)>;
  using Setter = std::function<void(S&, const FieldValue&)>;

  Field(std::string key, std::string allowed, std::string note, Reader read, Checker check, Getter get, Setter set)
      : key_(std::move(key)),
        allowed_(std::move(allowed)),
        note_(std::move(note)),
        read_(std::move(read)),
        check_(std::move(check)),
        get_(std::move(get)),
        set_(std::move(set)) {}

  // ---- modifiers, applied where a table is written: number_field(...).optional() ----
  // Absent from the file: the struct keeps the value it had (the caller's, e.g. the config's seed).
  Field&& optional() && {
    optional_ = true;
    return std::move(*this);
  }
  // Absent from the file: `off`, a value that switches the setting off; validate() accepts it and
  // the record writes null (e.g. no iteration cap).
  Field&& absent_means(FieldValue off) && {
    off_ = std::move(off);
    return std::move(*this);
  }
  // The name validate() and the run record use, when it differs from the config key.
  Field&& record_as(std::string name) && {
    record_key_ = std::move(name);
    return std::move(*this);
  }
  Field&& unrecorded() && {
    recorded_ = false;
    return std::move(*this);
  }
  // Read from the enclosing table (one value shared by several sub-tables, e.g.
  // tuning.early_termination for [tuning.aspso] and [tuning.pso]).
  Field&& from_parent() && {
    from_parent_ = true;
    return std::move(*this);
  }

  const std::string& key() const { return key_; }
  const std::string& record_key() const { return record_key_.empty() ? key_ : record_key_; }
  const std::string& allowed() const { return allowed_; }  // e.g. "in (0, 1]", "one of clamp, reflect"
  const std::string& note() const { return note_; }        // unit and meaning
  bool recorded() const { return recorded_; }
  bool reads_parent() const { return from_parent_; }

  // Reads the key from `node` into `s`; ConfigError naming file, key, value and what is allowed.
  void read(const ConfigNode& node, S& s) const {
    if ((optional_ || off_) && !node.has(key_)) {
      if (off_) set_(s, *off_);
      return;
    }
    read_(node, s);
  }
  // "" when the value in `s` is allowed, else what follows the name in a message.
  std::string check(const S& s) const {
    if (off_ && get_(s) == *off_) return {};
    return check_(s);
  }
  FieldValue value(const S& s) const {
    FieldValue v = get_(s);
    if (off_ && v == *off_) return std::monostate{};
    return v;
  }

  // This field as a field of Outer; proj maps an Outer (const or not) to the S inside it.
  template <class Outer, class Proj>
  Field<Outer> lifted(Proj proj) const {
    Field<Outer> out(
        key_, allowed_, note_, [r = read_, proj](const ConfigNode& n, Outer& o) { r(n, proj(o)); },
        [c = check_, proj](const Outer& o) { return c(proj(o)); },
        [g = get_, proj](const Outer& o) { return g(proj(o)); },
        [st = set_, proj](Outer& o, const FieldValue& v) { st(proj(o), v); });
    out.copy_flags(*this);
    return out;
  }
  template <class Other>
  void copy_flags(const Field<Other>& f) {
    optional_ = f.optional_;
    off_ = f.off_;
    record_key_ = f.record_key_;
    recorded_ = f.recorded_;
    from_parent_ = f.from_parent_;
  }

 private:
  template <class Other>
  friend class Field;

  std::string key_, allowed_, note_, record_key_;
  Reader read_;
  Checker check_;
  Getter get_;
  Setter set_;
  bool optional_ = false, recorded_ = true, from_parent_ = false;
  std::optional<FieldValue> off_;
};

// A rule between two number fields of one table: lower < upper (strict) or lower <= upper.
struct FieldOrder {
  std::string lower, upper;  // config keys
  bool strict = false;
};

template <class S>
class FieldTable {
 public:
  // name: the prefix of validate()'s messages, e.g. "aspso".
  FieldTable(std::string name, std::vector<Field<S>> fields, std::vector<FieldOrder> orders = {})
      : name_(std::move(name)), fields_(std::move(fields)), orders_(std::move(orders)) {}

  // Adds the fields and orders of a table of a base class of S (the settings S inherits).
  template <class Base>
  FieldTable& include(const FieldTable<Base>& base) {
    static_assert(std::is_base_of_v<Base, S>, "include() takes the table of a base class");
    for (const Field<Base>& f : base.fields())
      fields_.push_back(f.template lifted<S>([](auto& o) -> auto& { return o; }));
    orders_.insert(orders_.end(), base.orders().begin(), base.orders().end());
    return *this;
  }
  // Adds the fields and orders of the table of member `m` (a settings struct inside S).
  template <class Inner>
  FieldTable& embed(Inner S::*m, const FieldTable<Inner>& inner) {
    for (const Field<Inner>& f : inner.fields())
      fields_.push_back(f.template lifted<S>([m](auto& o) -> auto& { return o.*m; }));
    orders_.insert(orders_.end(), inner.orders().begin(), inner.orders().end());
    return *this;
  }

  const std::string& name() const { return name_; }
  const std::vector<Field<S>>& fields() const { return fields_; }
  const std::vector<FieldOrder>& orders() const { return orders_; }

  // Reads every field from `node` (a field read from the parent table from `parent`, which must
  // then be given), then checks the orders. ConfigError on the first bad value.
  void read(const ConfigNode& node, S& s, const ConfigNode* parent = nullptr) const {
    for (const Field<S>& f : fields_) {
      if (f.reads_parent() && parent == nullptr)
        node.fail(f.key(), "read from the enclosing table, which is not given");
      f.read(f.reads_parent() ? *parent : node, s);
    }
    for (const FieldOrder& o : orders_) {
      // Blame the value given with --set, if only the lower one was.
      const bool lower = node.overridden(o.lower) && !node.overridden(o.upper);
      const std::string m = order_message(o, s, lower, [&](const Field<S>& f) { return node.key_path(f.key()); });
      if (!m.empty()) node.fail(lower ? o.lower : o.upper, m);
    }
  }
  // Throws std::invalid_argument("<name>.<field> = <value>: must be ...") for the first field
  // that is not allowed or order that does not hold.
  void validate(const S& s) const {
    for (const Field<S>& f : fields_) {
      const std::string m = f.check(s);
      if (!m.empty()) throw std::invalid_argument(qualified(f) + " " + m);
    }
    for (const FieldOrder& o : orders_) {
      const std::string m = order_message(o, s, false, [&](const Field<S>& f) { return qualified(f); });
      if (!m.empty()) throw std::invalid_argument(qualified(find(o.upper)) + " " + m);
    }
  }
  // Calls f(record name, value) for every recorded field, in table order.
  template <class F>
  void for_each_value(const S& s, F&& f) const {
    for (const Field<S>& field : fields_)
      if (field.recorded()) f(field.record_key(), field.value(s));
  }

 private:
  std::string qualified(const Field<S>& f) const {
    return name_.empty() ? f.record_key() : name_ + "." + f.record_key();
  }

  const Field<S>& find(const std::string& key) const {
    for (const Field<S>& f : fields_)
      if (f.key() == key) return f;
    throw std::logic_error("FieldTable " + name_ + ": no field " + key);
  }

  // "" when the order holds, else the message that follows the blamed key (the upper one, or
  // the lower one when blame_lower).
  template <class Name>
  std::string order_message(const FieldOrder& o, const S& s, bool blame_lower, Name name) const {
    const Field<S>& lo = find(o.lower);
    const Field<S>& hi = find(o.upper);
    const FieldValue a = lo.value(s), b = hi.value(s);
    if (!std::holds_alternative<double>(a) || !std::holds_alternative<double>(b)) return {};
    const double x = std::get<double>(a), y = std::get<double>(b);
    if (o.strict ? x < y : x <= y) return {};
    if (blame_lower)
      return "= " + describe_value(a) + ": must be " + (o.strict ? "< " : "<= ") + name(hi) + " = " + describe_value(b);
    return "= " + describe_value(b) + ": must be " + (o.strict ? "> " : ">= ") + name(lo) + " = " + describe_value(a);
  }

  std::string name_;
  std::vector<Field<S>> fields_;
  std::vector<FieldOrder> orders_;
};

// ---- the kinds of field -------------------------------------------------------------------------

// A number in `range`.
template <class S>
Field<S> number_field(const std::string& key, double S::*member, const Range& range, std::string note) {
  return Field<S>(
      key, range.describe(), std::move(note),
      [key, member, range](const ConfigNode& n, S& s) { s.*member = n.number(key, range); },
      [member, range](const S& s) -> std::string {
        const double v = s.*member;
        return range.contains(v) ? std::string() : "= " + format_number(v) + ": must be " + range.describe();
      },
      [member](const S& s) { return FieldValue(s.*member); },
      [member](S& s, const FieldValue& v) { s.*member = std::get<double>(v); });
}

// A whole number in [lo, hi] (any integral member type).
template <class S, class T>
Field<S> integer_field(const std::string& key, T S::*member, long lo, long hi, std::string note) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>, "integer_field takes an integral member");
  using Stored = std::conditional_t<std::is_unsigned_v<T>, std::uint64_t, std::int64_t>;
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return Field<S>(
      key, allowed, std::move(note),
      [key, member, lo, hi](const ConfigNode& n, S& s) { s.*member = static_cast<T>(n.integer(key, lo, hi)); },
      [member, lo, hi, allowed](const S& s) -> std::string {
        const T v = s.*member;
        bool ok;
        if constexpr (std::is_unsigned_v<T>)
          ok = hi >= 0 && v <= static_cast<std::uint64_t>(hi) && (lo <= 0 || v >= static_cast<std::uint64_t>(lo));
        else
          ok = static_cast<std::int64_t>(v) >= lo && static_cast<std::int64_t>(v) <= hi;
        return ok ? std::string() : "= " + std::to_string(v) + ": must be " + allowed;
      },
      [member](const S& s) { return FieldValue(static_cast<Stored>(s.*member)); },
      [member](S& s, const FieldValue& v) { s.*member = static_cast<T>(std::get<Stored>(v)); });
}

// true or false.
template <class S>
Field<S> flag_field(const std::string& key, bool S::*member, std::string note) {
  return Field<S>(
      key, "true or false", std::move(note), [key, member](const ConfigNode& n, S& s) { s.*member = n.boolean(key); },
      [](const S&) { return std::string(); }, [member](const S& s) { return FieldValue(s.*member); },
      [member](S& s, const FieldValue& v) { s.*member = std::get<bool>(v); });
}

// One of `names`, kept as a string.
template <class S>
Field<S> choice_field(const std::string& key, std::string S::*member, std::vector<std::string> names,
                      std::string note) {
  const std::string allowed = "one of " + join(names);
  return Field<S>(
      key, allowed, std::move(note),
      [key, member, names](const ConfigNode& n, S& s) { s.*member = n.string(key, names); },
      [member, names, allowed](const S& s) -> std::string {
        for (const std::string& name : names)
          if (name == s.*member) return {};
        return "= \"" + s.*member + "\": must be " + allowed;
      },
      [member](const S& s) { return FieldValue(s.*member); },
      [member](S& s, const FieldValue& v) { s.*member = std::get<std::string>(v); });
}

// One of the names of an enum's table (enum_names.hpp), kept as the enum; recorded by name.
// `table` is the enum's one table, an array of static storage: the field refers to it.
template <class S, class E, std::size_t N>
Field<S> enum_field(const std::string& key, E S::*member, const EnumName<E> (&table)[N], std::string note) {
  const std::vector<std::string> names = enum_names(table);
  const std::string allowed = "one of " + join(names);
  return Field<S>(
      key, allowed, std::move(note),
      [key, member, names, &table](const ConfigNode& n, S& s) {
        string_to_enum(table, n.string(key, names), &(s.*member));
      },
      [member, &table, allowed](const S& s) -> std::string {
        if (std::string(enum_to_string(table, s.*member)) != "?") return {};
        return "= " + std::to_string(static_cast<long>(s.*member)) + ": must be " + allowed;
      },
      [member, &table](const S& s) { return FieldValue(std::string(enum_to_string(table, s.*member))); },
      [member, &table](S& s, const FieldValue& v) { string_to_enum(table, std::get<std::string>(v), &(s.*member)); });
}

// A non-empty list of distinct names, each one of `names` (ConfigNode::strings: an array or one
// comma-separated string). `canonical` (may be empty) maps each accepted name to the one stored,
// e.g. an alias to its canonical name; distinctness is checked after that mapping.
template <class S>
Field<S> names_field(const std::string& key, std::vector<std::string> S::*member, std::vector<std::string> names,
                     std::string note, std::function<std::string(const std::string&)> canonical = {}) {
  const std::string allowed = "distinct names, each one of " + join(names);
  auto check = [member, names, allowed](const S& s) -> std::string {
    const std::vector<std::string>& v = s.*member;
    const std::string shown = "= " + describe_value(FieldValue(v)) + ": ";
    if (v.empty()) return shown + "must name at least one";
    for (std::size_t i = 0; i < v.size(); ++i) {
      bool known = false;
      for (const std::string& name : names) known = known || name == v[i];
      if (!known) return shown + "\"" + v[i] + "\" must be one of " + join(names);
      for (std::size_t k = 0; k < i; ++k)
        if (v[k] == v[i]) return shown + "\"" + v[i] + "\" is named twice";
    }
    return {};
  };
  return Field<S>(
      key, allowed, std::move(note),
      [key, member, names, canonical, check](const ConfigNode& n, S& s) {
        std::vector<std::string> v = n.strings(key, names);
        if (canonical)
          for (std::string& name : v) name = canonical(name);
        s.*member = std::move(v);
        const std::string m = check(s);
        if (!m.empty()) n.fail(key, m);
      },
      check, [member](const S& s) { return FieldValue(s.*member); },
      [member](S& s, const FieldValue& v) { s.*member = std::get<std::vector<std::string>>(v); });
}

}  // namespace armtune
