// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/mass_table_file.h"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unordered_set>

#include "io/json_document.h"
#include "io/json_fields.h"

namespace ikopt {
namespace {

using json = nlohmann::json;
namespace jf = json_fields;

double Fraction(const json& j, const std::string& path) {
  const double v = jf::Number(j, path);
  if (!(v >= 0.0 && v <= 1.0)) jf::Fail(path, "must be in [0, 1]");
  return v;
}

std::vector<SegmentMass> ReadTable(const JsonDocument& doc) {
  const json& root = doc.root();
  jf::RequireObject(root, "");
  jf::CheckKeys(root, "", {"comment", "segments"});
  if (const json* c = jf::Find(root, "comment")) (void)jf::String(*c, "comment");
  const json& rows = jf::Required(root, "", "segments");
  if (!rows.is_array()) jf::Fail("segments", "expected an array of segments");
  std::vector<SegmentMass> table;
  std::unordered_set<std::string> joints;
  double sum = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string path = jf::Index("segments", i);
    const json& row = rows[i];
    jf::RequireObject(row, path);
    jf::CheckKeys(row, path, {"joint", "mass_fraction", "com_fraction", "segment"});
    SegmentMass s;
    s.joint = jf::String(jf::Required(row, path, "joint"), jf::Sub(path, "joint"));
    if (s.joint.empty()) jf::Fail(jf::Sub(path, "joint"), "empty name");
    if (!joints.insert(s.joint).second) {
      jf::Fail(jf::Sub(path, "joint"), "'" + s.joint + "' is listed twice");
    }
    s.mass_fraction =
        Fraction(jf::Required(row, path, "mass_fraction"), jf::Sub(path, "mass_fraction"));
    s.com_fraction =
        Fraction(jf::Required(row, path, "com_fraction"), jf::Sub(path, "com_fraction"));
    if (const json* seg = jf::Find(row, "segment")) {
      s.segment = jf::String(*seg, jf::Sub(path, "segment"));
    }
    sum += s.mass_fraction;
    table.push_back(std::move(s));
  }
  if (sum > 1.0 + 1e-9) jf::Fail("segments", "mass fractions sum to more than 1");
  return table;
}

}  // namespace

Expected<std::vector<SegmentMass>> ParseSegmentMassTable(const std::string& json_text,
                                                         const std::string& source_name) {
  return ReadJson<std::vector<SegmentMass>>(json_text, source_name, ReadTable);
}

Expected<std::vector<SegmentMass>> ReadSegmentMassTableFile(const std::string& path) {
  Expected<std::string> text = ReadJsonText(path);
  if (!text.ok()) return Expected<std::vector<SegmentMass>>::Error(text.error());
  return ParseSegmentMassTable(*text, path);
}

const std::vector<SegmentMass>& DefaultSegmentMassTable() {
  static const std::vector<SegmentMass> table = [] {
    auto t = ParseSegmentMassTable(DefaultSegmentMassTableJson(), kDefaultSegmentMassTableName);
    if (!t.ok()) throw std::logic_error("embedded mass table: " + t.error());
    return std::move(t).value();
  }();
  return table;
}

}  // namespace ikopt
