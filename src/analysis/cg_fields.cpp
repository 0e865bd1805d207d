#include "analysis/cg_fields.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/csv.hpp"

namespace shz {

namespace {
const CgField* find(const std::vector<CgField>& v, const std::string& name) {
  for (const auto& f : v)
    if (f.name == name) return &f;
  return nullptr;
}
}  // namespace

bool CgFields::has(const std::string& name) const { return find(fields, name) != nullptr; }

const std::vector<double>& CgFields::at(const std::string& name) const {
  const CgField* f = find(fields, name);
  if (!f) throw std::runtime_error("coarse-grained fields: no field '" + name + "'");
  return f->values;
}

const std::string& CgFields::unit(const std::string& name) const {
  const CgField* f = find(fields, name);
  if (!f) throw std::runtime_error("coarse-grained fields: no field '" + name + "'");
  return f->unit;
}

void CgFields::set(const std::string& name, const std::string& u, std::vector<double> values) {
  if (values.size() != nodes())
    throw std::invalid_argument("coarse-grained fields: field '" + name + "' has the wrong size");
  for (auto& f : fields)
    if (f.name == name) { f.unit = u; f.values = std::move(values); return; }
  fields.push_back({name, u, std::move(values)});
}

DataBundle CgFields::to_bundle() const {
  DataBundle b;
  b.attrs["kind"] = "shz.CgFields";
  b.attrs["layout"] = "field.<name>[iz * nr + ir]; node r = r[ir], z = z[iz]";
  b.attrs["kernel"] = kernel;
  b.f64["r"] = r;
  b.f64["z"] = z;
  b.i64["shape"] = {static_cast<std::int64_t>(nz), static_cast<std::int64_t>(nr)};
  b.i64["samples"] = {samples};
  b.f64["spacing"] = {spacing};
  b.f64["wedge_angle"] = {wedge_angle};
  b.f64["kernel_width"] = {kernel_width};
  b.f64["kernel_cutoff"] = {kernel_cutoff};
  b.f64["kernel_axis_std"] = {kernel_axis_std};
  b.f64["lambda_first"] = {lambda_first};
  b.f64["lambda_last"] = {lambda_last};
  b.f64["mean_diameter"] = {mean_diameter};
  for (const auto& f : fields) {
    b.f64["field." + f.name] = f.values;
    b.attrs["unit." + f.name] = f.unit;
  }
  return b;
}

std::string fields_csv(const CgFields& f) {
  csv::Table t;
  t.reserve((f.fields.size() + 2) * 14 * (f.nodes() + 1));
  t.field("r[m]").field("z[m]");
  for (const auto& c : f.fields) t.field(c.name + "[" + c.unit + "]");
  t.end_row();
  for (std::size_t iz = 0; iz < f.nz; ++iz)
    for (std::size_t ir = 0; ir < f.nr; ++ir) {
      const std::size_t n = f.index(ir, iz);
      t.num(f.r[ir]).num(f.z[iz]);
      for (const auto& c : f.fields) t.num(c.values[n]);
      t.end_row();
    }
  return t.take();
}

}  // namespace shz
