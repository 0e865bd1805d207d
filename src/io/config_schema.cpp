#include "io/config_schema.hpp"

#include <algorithm>
#include <limits>

#include "io/config_text.hpp"

namespace shz::io::schema {

namespace {

using units::Dimension;

// A generic lambda returning a reference to one member, usable on const and
// non-const configs alike; the builders below wrap it into typed accessors.
#define SHZ_MEMBER(expr) [](auto& c) -> auto& { return c.expr; }

template <class Ref>
Field number(std::string key, Dimension dim, Ref ref) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::Number;
  f.dimension = dim;
  f.unit = units::si_unit(dim);
  f.get_number = [ref](const SimConfig& c) -> std::optional<double> { return ref(c); };
  f.set_number = [ref](SimConfig& c, std::optional<double> v) {
    if (v) ref(c) = *v;
  };
  return f;
}

// Plain numbers whose unit is not SI-by-dimension: degrees, radians of lambda.
Field with_unit(Field f, std::string unit) {
  f.unit = std::move(unit);
  return f;
}

// A double whose "automatic" setting is a sentinel value in the struct
// (inner_radius < 0, dt == 0, z_top < 0); the keyword stands for it.
template <class Ref, class IsAuto>
Field number_or_keyword(std::string key, Dimension dim, Ref ref, std::string keyword, double sentinel,
                        IsAuto is_auto) {
  Field f = number(std::move(key), dim, ref);
  f.keyword = std::move(keyword);
  f.get_number = [ref, is_auto](const SimConfig& c) -> std::optional<double> {
    const double v = ref(c);
    if (is_auto(v)) return std::nullopt;
    return v;
  };
  f.set_number = [ref, sentinel](SimConfig& c, std::optional<double> v) { ref(c) = v ? *v : sentinel; };
  return f;
}

// A std::optional<double> member; the keyword means "not set".
template <class Ref>
Field optional_number(std::string key, Dimension dim, Ref ref, std::string keyword) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::Number;
  f.dimension = dim;
  f.unit = units::si_unit(dim);
  f.keyword = std::move(keyword);
  f.get_number = [ref](const SimConfig& c) -> std::optional<double> { return ref(c); };
  f.set_number = [ref](SimConfig& c, std::optional<double> v) { ref(c) = v; };
  return f;
}

template <class Ref>
Field integer(std::string key, Ref ref, std::string keyword = {}) {
  using T = std::remove_reference_t<decltype(ref(std::declval<SimConfig&>()))>;
  Field f;
  f.key = std::move(key);
  f.kind = Kind::Integer;
  f.keyword = std::move(keyword);
  f.int_min = static_cast<std::int64_t>(std::numeric_limits<T>::min());
  f.int_max = static_cast<std::int64_t>(
      std::min<std::uint64_t>(std::numeric_limits<T>::max(), std::numeric_limits<std::int64_t>::max()));
  const bool has_keyword = !f.keyword.empty();
  // With a keyword, negative values mean "automatic" (counts = -1).
  f.get_integer = [ref, has_keyword](const SimConfig& c) -> std::optional<std::int64_t> {
    const auto v = static_cast<std::int64_t>(ref(c));
    if (has_keyword && v < 0) return std::nullopt;
    return v;
  };
  f.set_integer = [ref](SimConfig& c, std::optional<std::int64_t> v) { ref(c) = static_cast<T>(v ? *v : -1); };
  return f;
}

// Enum member whose enumerators are 0..n-1 in the order of `names`.
template <class Ref>
Field choice(std::string key, Ref ref, std::vector<std::string> names) {
  using E = std::remove_reference_t<decltype(ref(std::declval<SimConfig&>()))>;
  Field f;
  f.key = std::move(key);
  f.kind = Kind::Choice;
  f.choices = std::move(names);
  f.get_choice = [ref](const SimConfig& c) { return static_cast<int>(ref(c)); };
  f.set_choice = [ref](SimConfig& c, int i) { ref(c) = static_cast<E>(i); };
  return f;
}

template <class RefA, class RefB>
Field window(std::string key, RefA a, RefB b) {
  Field f;
  f.key = std::move(key);
  f.kind = Kind::Window;
  f.unit = "rad";
  f.get_window = [a, b](const SimConfig& c) { return std::array<double, 2>{a(c), b(c)}; };
  f.set_window = [a, b](SimConfig& c, std::array<double, 2> v) {
    a(c) = v[0];
    b(c) = v[1];
  };
  return f;
}

template <int I>
void add_species(std::vector<Field>& out) {
  const std::string p = std::string("species.") + (I == 0 ? "A" : "B") + ".";
  out.push_back(number(p + "diameter", Dimension::Length, SHZ_MEMBER(species[I].diameter)));
  out.push_back(number(p + "polydispersity", Dimension::None, SHZ_MEMBER(species[I].polydispersity)));
  out.push_back(number(p + "density", Dimension::Density, SHZ_MEMBER(species[I].density)));
  out.push_back(number(p + "youngs_modulus", Dimension::Pressure, SHZ_MEMBER(species[I].material.youngs_modulus)));
  out.push_back(number(p + "poisson_ratio", Dimension::None, SHZ_MEMBER(species[I].material.poisson_ratio)));
  out.push_back(number(p + "friction", Dimension::None, SHZ_MEMBER(species[I].material.friction)));
}

std::vector<Field> build() {
  const auto negative = [](double v) { return v < 0; };
  const auto zero = [](double v) { return v == 0; };
  std::vector<Field> f;

  f.push_back(number("cell.outer_radius", Dimension::Length, SHZ_MEMBER(cell.outer_radius)));
  f.push_back(number("cell.split_radius", Dimension::Length, SHZ_MEMBER(cell.split_radius)));
  f.push_back(with_unit(number("cell.wedge_angle", Dimension::None, SHZ_MEMBER(cell.wedge_angle_deg)), "deg"));
  f.push_back(number_or_keyword("cell.inner_radius", Dimension::Length, SHZ_MEMBER(cell.inner_radius), "auto", -1,
                                negative));
  f.push_back(number("cell.omega", Dimension::AngularVelocity, SHZ_MEMBER(cell.omega)));
  f.push_back(choice("cell.floor", SHZ_MEMBER(cell.floor), {"rough", "smooth"}));
  f.push_back(number("cell.gravity", Dimension::Acceleration, SHZ_MEMBER(cell.gravity)));

  f.push_back(optional_number("walls.youngs_modulus", Dimension::Pressure, SHZ_MEMBER(walls.youngs_modulus), "auto"));
  f.push_back(optional_number("walls.poisson_ratio", Dimension::None, SHZ_MEMBER(walls.poisson_ratio), "auto"));
  f.push_back(optional_number("walls.friction", Dimension::None, SHZ_MEMBER(walls.friction), "auto"));

  f.push_back(number("sample.X", Dimension::None, SHZ_MEMBER(sample.X)));
  f.push_back(integer("sample.seed", SHZ_MEMBER(sample.seed)));
  f.push_back(choice("sample.case", SHZ_MEMBER(sample.material_case),
                     {"real", "E_soft_mu_real", "E_hard_mu_real", "E_real_mu_soft", "E_real_mu_hard"}));
  f.push_back(integer("sample.count_A", SHZ_MEMBER(sample.count_A), "auto"));
  f.push_back(integer("sample.count_B", SHZ_MEMBER(sample.count_B), "auto"));

  f.push_back(number("prepare.insert_packing", Dimension::None, SHZ_MEMBER(prepare.insert_packing)));
  f.push_back(number("prepare.settle_energy", Dimension::None, SHZ_MEMBER(prepare.settle_energy)));
  f.push_back(number("prepare.settle_max_time", Dimension::Time, SHZ_MEMBER(prepare.settle_max_time)));
  f.push_back(number("prepare.settle_min_time", Dimension::Time, SHZ_MEMBER(prepare.settle_min_time)));
  f.push_back(number("prepare.glue_gap", Dimension::None, SHZ_MEMBER(prepare.glue_gap)));

  add_species<0>(f);
  add_species<1>(f);

  f.push_back(number("contact.A_n", Dimension::Time, SHZ_MEMBER(contact.A_n)));
  f.push_back(optional_number("contact.restitution", Dimension::None, SHZ_MEMBER(contact.restitution), "none"));
  f.push_back(optional_number("contact.restitution_speed", Dimension::Velocity, SHZ_MEMBER(contact.restitution_speed),
                              "auto"));

  f.push_back(with_unit(number("run.lambda_end", Dimension::None, SHZ_MEMBER(run.lambda_end)), "rad"));
  f.push_back(number_or_keyword("run.dt", Dimension::Time, SHZ_MEMBER(run.dt), "auto", 0, zero));
  f.push_back(number("run.dt_fraction", Dimension::None, SHZ_MEMBER(run.dt_fraction)));
  f.push_back(number("run.skin", Dimension::None, SHZ_MEMBER(run.skin)));
  f.push_back(integer("run.threads", SHZ_MEMBER(run.threads)));
  f.push_back(number("run.max_overlap", Dimension::None, SHZ_MEMBER(run.max_overlap)));

  f.push_back(with_unit(number("output.snapshot_interval", Dimension::None, SHZ_MEMBER(output.snapshot_interval)), "rad"));
  f.push_back(with_unit(number("output.timeseries_interval", Dimension::None, SHZ_MEMBER(output.timeseries_interval)), "rad"));
  f.push_back(number("output.settle_snapshot_interval", Dimension::Time, SHZ_MEMBER(output.settle_snapshot_interval)));
  f.push_back(integer("output.sample_snapshot_every", SHZ_MEMBER(output.sample_snapshot_every)));
  f.push_back(integer("output.vtu_pieces_from", SHZ_MEMBER(output.vtu_pieces_from)));

  f.push_back(number("checkpoint.interval_s", Dimension::Time, SHZ_MEMBER(checkpoint.interval_s)));
  f.push_back(integer("checkpoint.keep", SHZ_MEMBER(checkpoint.keep)));

  f.push_back(choice("analysis.kernel", SHZ_MEMBER(analysis.kernel), {"gauss", "lucy", "heaviside"}));
  f.push_back(number("analysis.width", Dimension::Length, SHZ_MEMBER(analysis.width)));
  f.push_back(number("analysis.grid", Dimension::Length, SHZ_MEMBER(analysis.grid)));
  f.push_back(window("analysis.lambda_window", SHZ_MEMBER(analysis.lambda_window_begin),
                     SHZ_MEMBER(analysis.lambda_window_end)));
  f.push_back(integer("analysis.samples", SHZ_MEMBER(analysis.samples)));
  f.push_back(number_or_keyword("analysis.z_top", Dimension::Length, SHZ_MEMBER(analysis.z_top), "auto", -1,
                                negative));
  f.push_back(integer("analysis.blocks", SHZ_MEMBER(analysis.blocks), "auto"));
  f.push_back(with_unit(number("analysis.evolution_interval", Dimension::None, SHZ_MEMBER(analysis.evolution_interval)),
                        "rad"));
  f.push_back(integer("analysis.evolution_samples", SHZ_MEMBER(analysis.evolution_samples)));
  return f;
}

#undef SHZ_MEMBER

}  // namespace

const std::vector<Field>& fields() {
  static const std::vector<Field> all = build();
  return all;
}

const Field* find(std::string_view key) {
  for (const auto& f : fields())
    if (f.key == key) return &f;
  return nullptr;
}

bool is_section(std::string_view path) {
  if (path == "species") return true;
  for (const auto& f : fields()) {
    const std::string_view k = f.key;
    if (k.size() > path.size() && k.substr(0, path.size()) == path && k[path.size()] == '.') return true;
  }
  return false;
}

std::string value_text(const Field& f, const SimConfig& c) {
  const auto keyword = [&] { return "\"" + f.keyword + "\""; };
  switch (f.kind) {
    case Kind::Number: {
      const auto v = f.get_number(c);
      return v ? text::format_double(*v) : keyword();
    }
    case Kind::Integer: {
      const auto v = f.get_integer(c);
      return v ? std::to_string(*v) : keyword();
    }
    case Kind::Choice: {
      const int i = f.get_choice(c);
      if (i < 0 || i >= static_cast<int>(f.choices.size())) return "\"invalid\"";
      return "\"" + f.choices[static_cast<std::size_t>(i)] + "\"";
    }
    case Kind::Window: {
      const auto w = f.get_window(c);
      return "[" + text::format_double(w[0]) + ", " + text::format_double(w[1]) + "]";
    }
  }
  return {};
}

SimConfig defaults() {
  SimConfig c;
  Species a;
  a.name = "A";
  a.diameter = 2.5e-3;
  a.polydispersity = 0.08;
  a.density = 1017;
  a.material = {50e3, 0.40, 0.005};
  Species b;
  b.name = "B";
  b.diameter = 3.0e-3;
  b.polydispersity = 0.08;
  b.density = 1017;
  b.material = {5000e3, 0.40, 0.20};
  c.species = {a, b};
  return c;
}

}  // namespace shz::io::schema
