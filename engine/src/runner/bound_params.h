#pragma once
// A parameter table bound to a parameter struct P: each row describes one filter field
// (ParamDef: name, type, range, unit, doc) and knows where it lives in P. From one table come
// both the spec reader (FieldReader's error contract: JSON pointer, value, rule, "did you mean")
// and the listing (Describe(): defaults read off a default-built P, so no default is written
// twice). Built-in filters bind their own structs; plugin parameters are read into a vector of doubles
// (ReadPluginParams). Private to the engine (exposes nlohmann::json).
//
//   BoundTable<ParticleFilterParams> t;
//   t.Int("particles", [](auto& p) -> int& { return p.particles; }, 1, 1000000, "", "particles");
//   t.Enum("resampling", [](auto& p) -> auto& { return p.resampling; }, {{"systematic", ...}}, "...");
//   if (auto err = t.Read(filter_json, "/filter", &params)) return *err;
// A dotted name ("init.type") is read inside the nested object ("init").
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mcb/runner/param_table.h"
#include "core/field_reader.h"

namespace mcb {

// Reads key as one of `names`; sets *index. The message is FieldReader::Enum's.
void ReadEnumIndex(FieldReader& r, std::string_view key, const std::vector<std::string>& names,
                   int* index);
// Reads key as a list of distinct names from `names`; sets *indices (in the order given).
void ReadNameSet(FieldReader& r, std::string_view key, const std::vector<std::string>& names,
                 std::vector<int>* indices);

template <class P>
class BoundTable {
 public:
  template <class T>
  using Ref = std::function<T&(P&)>;

  BoundTable& Double(std::string name, Ref<double> ref, double min, double max, std::string unit,
                     std::string doc) {
    ParamDef d{std::move(name), ParamType::kDouble, 0.0, min, max, 0, {}, std::move(unit),
               std::move(doc)};
    Add(d, [ref, min, max](FieldReader& r, std::string_view key, P& p) {
          r.Double(key, &ref(p), min, max);
        },
        [ref](P& p) { return ParamValue(ref(p)); });
    return *this;
  }
  template <class I>  // int or std::int64_t
  BoundTable& Int(std::string name, Ref<I> ref, I min, I max, std::string unit, std::string doc) {
    ParamDef d{std::move(name), ParamType::kInt, 0.0, static_cast<double>(min),
               static_cast<double>(max), 0, {}, std::move(unit), std::move(doc)};
    Add(d, [ref, min, max](FieldReader& r, std::string_view key, P& p) {
          r.Int(key, &ref(p), min, max);
        },
        [ref](P& p) { return ParamValue(static_cast<double>(ref(p))); });
    return *this;
  }
  BoundTable& Bool(std::string name, Ref<bool> ref, std::string doc) {
    ParamDef d{std::move(name), ParamType::kBool, false, 0, 1, 0, {}, "", std::move(doc)};
    Add(d, [ref](FieldReader& r, std::string_view key, P& p) { r.Bool(key, &ref(p)); },
        [ref](P& p) { return ParamValue(ref(p)); });
    return *this;
  }
  // Each option maps a name to a value of E; the first name of a value is its listed default.
  template <class E>
  BoundTable& Enum(std::string name, Ref<E> ref,
                   std::initializer_list<std::pair<const char*, E>> options, std::string doc) {
    std::vector<std::string> names;
    std::vector<E> values;
    for (const auto& [n, v] : options) {
      names.emplace_back(n);
      values.push_back(v);
    }
    ParamDef d{std::move(name), ParamType::kEnum, std::string(), 0, 0, 0, names, "",
               std::move(doc)};
    Add(d, [ref, names, values](FieldReader& r, std::string_view key, P& p) {
          int i = -1;
          ReadEnumIndex(r, key, names, &i);
          if (i >= 0) ref(p) = values[static_cast<std::size_t>(i)];
        },
        [ref, names, values](P& p) {
          for (std::size_t i = 0; i < values.size(); ++i)
            if (values[i] == ref(p)) return ParamValue(names[i]);
          return ParamValue(std::string());
        });
    return *this;
  }
  // An enum whose only accepted value is `name0` (nothing is stored): keeps a field that
  // another filter varies (e.g. "init.type") valid and listed.
  BoundTable& Fixed(std::string name, std::string value, std::string doc) {
    ParamDef d{std::move(name), ParamType::kEnum, value, 0, 0, 0, {value}, "", std::move(doc)};
    const std::vector<std::string> names{value};
    Add(d, [names](FieldReader& r, std::string_view key, P&) {
          int i = -1;
          ReadEnumIndex(r, key, names, &i);
        },
        [value](P&) { return ParamValue(value); });
    return *this;
  }
  template <std::size_t N>
  BoundTable& DoubleArray(std::string name, Ref<std::array<double, N>> ref, double min,
                          double max, std::string unit, std::string doc) {
    ParamDef d{std::move(name), ParamType::kDoubleList, 0.0, min, max, static_cast<int>(N), {},
               std::move(unit), std::move(doc)};
    Add(d, [ref, min, max](FieldReader& r, std::string_view key, P& p) {
          std::vector<double> v;
          r.DoubleList(key, &v, N, min, max);
          if (v.size() == N)
            for (std::size_t i = 0; i < N; ++i) ref(p)[i] = v[i];
        },
        [ref](P& p) { return ParamValue(std::vector<double>(ref(p).begin(), ref(p).end())); });
    return *this;
  }
  // A subset of the named values of E, each at most once, in the order given.
  template <class E>
  BoundTable& NameSet(std::string name, Ref<std::vector<E>> ref,
                      std::initializer_list<std::pair<const char*, E>> options, std::string doc) {
    std::vector<std::string> names;
    std::vector<E> values;
    for (const auto& [n, v] : options) {
      names.emplace_back(n);
      values.push_back(v);
    }
    ParamDef d{std::move(name), ParamType::kStringList, std::vector<std::string>(), 0, 0, 0,
               names, "", std::move(doc)};
    Add(d, [ref, names, values](FieldReader& r, std::string_view key, P& p) {
          if (!r.Has(key)) {
            r.Accept(key);
            return;
          }
          std::vector<int> idx;
          ReadNameSet(r, key, names, &idx);
          if (r.failed()) return;
          ref(p).clear();
          for (int i : idx) ref(p).push_back(values[static_cast<std::size_t>(i)]);
        },
        [ref, names, values](P& p) {
          std::vector<std::string> out;
          for (const E& e : ref(p))
            for (std::size_t i = 0; i < values.size(); ++i)
              if (values[i] == e) out.push_back(names[i]);
          return ParamValue(out);
        });
    return *this;
  }

  // Reads every row from `object` (at JSON pointer `pointer`) into *p, rows absent from the
  // object keep *p's values; `accepted` keys are read by the caller. The first error wins;
  // unknown fields are errors.
  std::optional<InputError> Read(const nlohmann::json& object, const std::string& pointer, P* p,
                                 std::initializer_list<std::string_view> accepted = {"type"}) const {
    FieldReader r(object, pointer);
    for (std::string_view key : accepted) r.Accept(key);
    ReadInto(r, p);
    return r.Finish();
  }
  // The same into an existing reader (the caller adds its own fields and checks).
  void ReadInto(FieldReader& r, P* p) const {
    std::vector<std::string> groups_done;
    for (std::size_t i = 0; i < rows_.size() && !r.failed(); ++i) {
      const std::string& name = rows_[i].def.name;
      const auto dot = name.find('.');
      if (dot == std::string::npos) {
        rows_[i].read(r, name, *p);
        continue;
      }
      const std::string group = name.substr(0, dot);
      if (std::find(groups_done.begin(), groups_done.end(), group) != groups_done.end()) continue;
      groups_done.push_back(group);
      r.Object(group, [&](FieldReader& sub) {
        for (const Row& row : rows_)
          if (row.def.name.rfind(group + ".", 0) == 0) row.read(sub, row.def.name.substr(dot + 1), *p);
      });
    }
  }

  // The rows with their defaults taken from `defaults`.
  ParamTable Describe(const P& defaults) const {
    ParamTable out;
    for (const Row& row : rows_) {
      P copy = defaults;
      ParamDef d = row.def;
      d.default_value = row.get(copy);
      out.push_back(std::move(d));
    }
    return out;
  }

 private:
  struct Row {
    ParamDef def;
    std::function<void(FieldReader&, std::string_view, P&)> read;
    std::function<ParamValue(P&)> get;
  };
  void Add(ParamDef def, std::function<void(FieldReader&, std::string_view, P&)> read,
           std::function<ParamValue(P&)> get) {
    rows_.push_back(Row{std::move(def), std::move(read), std::move(get)});
  }
  std::vector<Row> rows_;
};

// A plugin's parameters (kDouble, kInt, kBool, kEnum rows) read from `r` into values in table
// order (enum: the index, bool: 0 / 1; absent fields: the defaults).
void ReadPluginParams(FieldReader& r, const ParamTable& table, std::vector<double>* values);
// The table's defaults as values in table order.
std::vector<double> PluginDefaults(const ParamTable& table);

}  // namespace mcb
