// src/config/schema.cpp — every parameter key of ringpatch (DESIGN.md contract), with its type,
// default, unit, range and help. Add a key here and it exists everywhere (TOML, --set, validate,
// docs/parameters.md, /RunParameters).
#include "ringpatch/config/schema.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "ringpatch/core/constants.hpp"

namespace ringpatch::config {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

ParamSpec spec(std::string section, std::string key, ValueType type, std::optional<Value> def,
               std::string unit, std::string help) {
  ParamSpec s;
  s.section = std::move(section);
  s.key = std::move(key);
  s.type = type;
  s.default_value = std::move(def);
  s.unit = std::move(unit);
  s.help = std::move(help);
  return s;
}
ParamSpec boolean(std::string s, std::string k, bool def, std::string help) {
  return spec(std::move(s), std::move(k), ValueType::boolean, Value{def}, "", std::move(help));
}
ParamSpec integer(std::string s, std::string k, std::optional<std::int64_t> def, double lo,
                  double hi, std::string unit, std::string help) {
  std::optional<Value> d;
  if (def) d = Value{*def};
  ParamSpec p =
      spec(std::move(s), std::move(k), ValueType::integer, d, std::move(unit), std::move(help));
  p.min = lo;
  p.max = hi;
  return p;
}
ParamSpec real(std::string s, std::string k, std::optional<double> def, std::string unit, double lo,
               double hi, bool lo_exclusive, std::string help) {
  std::optional<Value> d;
  if (def) d = Value{*def};
  ParamSpec p =
      spec(std::move(s), std::move(k), ValueType::real, d, std::move(unit), std::move(help));
  p.min = lo;
  p.max = hi;
  p.min_exclusive = lo_exclusive;
  return p;
}
ParamSpec text(std::string s, std::string k, std::optional<std::string> def, std::string help) {
  std::optional<Value> d;
  if (def) d = Value{*def};
  return spec(std::move(s), std::move(k), ValueType::text, d, "", std::move(help));
}
ParamSpec choice(std::string s, std::string k, std::string def, std::vector<std::string> choices,
                 std::string help) {
  ParamSpec p = spec(std::move(s), std::move(k), ValueType::choice, Value{std::move(def)}, "",
                     std::move(help));
  p.choices = std::move(choices);
  return p;
}

std::vector<ParamSpec> build_schema() {
  const bool open = false, exclusive = true;
  return {
      // [scene]
      choice("scene", "frame", "patch", {"patch", "inertial", "periodic"},
             "Reference frame: the rotating sliding patch with Hill's equations (Perrine (2011) "
             "eq. (1.1)), an inertial frame with no boundaries, or a periodic box without Hill "
             "terms."),
      real("scene", "central_gm", constants::saturn_gm, "m^3/s^2", 0, inf, exclusive,
           "G times the mass of the central planet (default Saturn)."),
      real("scene", "orbit_radius", 1.3653e8, "m", 0, inf, exclusive,
           "Orbital radius a of the patch centre; Omega = sqrt(central_gm / a^3) (default: A ring, "
           "Perrine (2011) §3.1)."),
      // [patch]
      real("patch", "lx", 350.0, "m", 0, inf, exclusive,
           "Radial width of the patch (Perrine (2011) §3.1: about 4 lambda_crit in the A ring)."),
      real("patch", "ly", 880.0, "m", 0, inf, exclusive,
           "Azimuthal length of the patch (about 10 lambda_crit in the A ring)."),
      integer(
          "patch", "replicas", 3, 0, 3, "",
          "Rings of sheared ghost patches around the patch for gravity (Perrine (2011) Fig. 1.1)."),
      choice(
          "patch", "azimuthal_wrap", "periodic", {"periodic", "random"},
          "What a free particle leaving azimuthally becomes: its periodic image, or (\"random\", "
          "Perrine (2011) §5.1.1) a fresh one at its guiding centre with a random epicycle of "
          "the equilibrium dispersion, erasing a moonlet's perturbation."),
      real("patch", "wrap_sigma_x", 0.0, "m/s", 0, inf, open,
           "Random wrap: radial velocity dispersion of re-entering particles."),
      real("patch", "wrap_sigma_y", 0.0, "m/s", 0, inf, open,
           "Random wrap: azimuthal velocity dispersion (relative to the shear)."),
      real("patch", "wrap_sigma_z", 0.0, "m/s", 0, inf, open,
           "Random wrap: vertical velocity dispersion (heights then scatter by sigma_z / Omega)."),
      text("patch", "wrap_dispersion_from", "",
           "Random wrap: a snapshot of an equilibrated unperturbed run whose measured dispersion "
           "replaces wrap_sigma_x/y/z (as Perrine (2011) §5.1.1 did)."),
      real("patch", "wrap_strip_min", 0.0, "m", 0, inf, open,
           "Random wrap only for guiding centres with |x| at least this (strips: e.g. a gap's "
           "edges)."),
      real("patch", "wrap_strip_max", inf, "m", 0, inf, open,
           "Random wrap only for guiding centres with |x| below this."),
      // [initial]
      choice("initial", "source", "random", {"random", "file"},
             "Where the initial particles come from: generated as in Perrine (2011) §3.1, or read "
             "from an HDF5 file in the snapshot layout."),
      text("initial", "file", std::nullopt,
           "Initial-condition file (HDF5 snapshot layout) when initial.source = \"file\"."),
      real("initial", "gap_half_width", 0.0, "m", 0, inf, open,
           "Random rings: leave |x| below this empty, a moonlet's gap (Perrine (2011) §5.1); "
           "surface_density is then the ring's outside it."),
      real("initial", "surface_density", 500.0, "kg/m^2", 0, inf, exclusive,
           "Surface mass density Sigma; the particle count is Sigma * lx * ly / <m>."),
      real("initial", "radius", 1.0, "m", 0, inf, exclusive,
           "Radius of a monodisperse population. Do not combine with radius_min/radius_max."),
      real("initial", "radius_min", std::nullopt, "m", 0, inf, exclusive,
           "Smallest radius of a polydisperse population (with radius_max and size_slope)."),
      real("initial", "radius_max", std::nullopt, "m", 0, inf, exclusive,
           "Largest radius of a polydisperse population."),
      real("initial", "size_slope", -3.0, "", -inf, inf, open,
           "Exponent of the differential size distribution n(R) ~ R^size_slope."),
      real("initial", "density", 500.0, "kg/m^3", 0, inf, exclusive,
           "Internal density of the particles (Perrine (2011): 0.5 g/cm^3, porous ice)."),
      real("initial", "thickness", 20.0, "m", 0, inf, exclusive,
           "Thickness of the uniform vertical slab the particles start in."),
      integer("initial", "seed", 1, 0, 9.2e18, "",
              "Seed of the initial-condition generator; the same seed gives the same particles on "
              "any rank count."),
      // [run]
      real("run", "dt", 5.0, "s", 0, inf, exclusive, "Time step (Perrine (2011) §3.1: about 5 s)."),
      real("run", "orbits", 1.0, "orbits", 0, inf, open,
           "Length of the run in orbital periods 2 pi / Omega (0 writes only the initial "
           "snapshot). Do not combine with run.t_end."),
      real("run", "t_end", std::nullopt, "s", 0, inf, open,
           "End time of the run in seconds, instead of run.orbits."),
      real("run", "max_wall_seconds", inf, "s", 0, inf, exclusive,
           "Wall-clock budget: when it is used up, every rank writes a checkpoint and the run "
           "exits with code 75 so a job script can resubmit."),
      // [gravity]
      boolean("gravity", "enabled", false,
              "Self-gravity by the parallel k-d tree with sheared replicas (Perrine (2011) §2.1)."),
      real("gravity", "theta", 0.5, "rad", 0, 1, open,
           "Tree opening angle (Perrine (2011) §3.1: 0.5)."),
      real("gravity", "softening", 0.0, "m", 0, inf, open, "Plummer softening length."),
      integer("gravity", "multipole_order", 4, 2, 4, "",
              "Highest multipole of tree cells: 2 quadrupole, 3 octupole, 4 hexadecapole."),
      integer("gravity", "bucket_size", 16, 1, 4096, "",
              "Most particles in a leaf of the tree (they share one interaction list)."),
      // [collisions]
      boolean("collisions", "enabled", false,
              "Hard-sphere collisions predicted during the drift (Perrine (2011) §2.1)."),
      choice("collisions", "restitution", "borderies", {"constant", "borderies", "bridges"},
             "Normal coefficient of restitution law (Perrine (2011) eq. (3.1) is \"borderies\")."),
      real("collisions", "eps_n", 0.5, "", 0, 1, open, "Normal restitution for the constant law."),
      real("collisions", "v_star", 1.0e-5, "m/s", 0, inf, exclusive,
           "Velocity scale v* of the Borderies et al. (1984) law (Perrine (2011): 0.001 cm/s)."),
      real("collisions", "restitution_floor", 0.0, "", 0, 1, open,
           "No restitution law returns less than this."),
      real("collisions", "eps_t", 1.0, "", -1, 1, open,
           "Tangential restitution (1 = smooth, no surface friction; -1 = perfectly rough)."),
      choice("collisions", "overlap", "repel", {"repel", "backstep", "adjust"},
             "How overlapping pairs are handled (Perrine (2011) §2.3.6)."),
      real("collisions", "repel_factor", 1.0, "", 0, inf, open,
           "Repulsion of overlap = \"repel\": relative acceleration at full overlap in units of "
           "the pair's contact gravity G (m1 + m2) / (R1 + R2)^2; linear in the depth."),
      real("collisions", "search_margin", 0.5, "radii", 0, inf, open,
           "Envelope of a particle's drift beyond its swept sphere, in radii: wider envelopes "
           "bring more ghosts, narrower ones more re-done drifts (never a missed collision)."),
      // [aggregates]
      boolean("aggregates", "enabled", false,
              "Cohesive rigid aggregates: impacts stick, bounce or break (Perrine (2011) §2.2)."),
      real("aggregates", "merge_limit", 0.5, "limit_units", 0, inf, open,
           "Impacts slower than this stick (Perrine (2011) §2.2; fiducial 0.5 v_esc)."),
      real("aggregates", "frag_limit", 1.0, "limit_units", 0, inf, open,
           "Impacts faster than this liberate the impacted particle (fiducial 1 or 2 v_esc)."),
      choice("aggregates", "limit_units", "v_esc", {"v_esc", "m/s"},
             "Units of merge_limit and frag_limit."),
      choice("aggregates", "impact_speed", "total", {"total", "normal"},
             "Speed compared with merge_limit and frag_limit: the full relative speed of the two "
             "particles' centres (grazing shear encounters do not stick, Perrine (2011) §4.5) or "
             "only its component along the line of centres."),
      real("aggregates", "strength_tensile", 100.0, "Pa", 0, inf, open,
           "Tensile bond strength (parameter strength, beta = 2; inf = unbreakable)."),
      real("aggregates", "strength_shear", 100.0, "Pa", 0, inf, open,
           "Shear bond strength (inf = unbreakable)."),
      real("aggregates", "strength_exponent", 0.0, "", -inf, inf, open,
           "Exponent of a size scaling of the strength (0 = none)."),
      choice("aggregates", "prediction", "quadratic", {"quadratic", "quartic"},
             "Order of the collision-time polynomial for members of rotating aggregates."),
      boolean("aggregates", "refine_contacts", true,
              "Revise predicted contact times of aggregates on their exact paths (Perrine (2011) "
              "§2.3.6 footnote 5): fewer overlaps."),
      real("aggregates", "rotation_tolerance", 1e-10, "rad", 0, inf, exclusive,
           "Error per step of the adaptive Runge-Kutta for Euler's equations (rotation angle and "
           "attitude entries)."),
      // [perturber]
      boolean(
          "perturber", "enabled", false,
          "External perturber (Perrine (2011) §5.1.1): a mass on its own epicycle through the "
          "patch, gravity only (not replicated, no collisions, no back-reaction; patch frame)."),
      real("perturber", "mass", 0.0, "kg", 0, inf, open, "Mass of the perturber."),
      real("perturber", "x", 0.0, "m", -inf, inf, open, "Radial guiding centre at t = 0."),
      real("perturber", "y", 0.0, "m", -inf, inf, open, "Azimuthal guiding centre at t = 0."),
      real("perturber", "eccentricity", 0.0, "", 0, 1, open, "Orbital eccentricity."),
      real("perturber", "inclination", 0.0, "rad", 0, constants::pi, open, "Orbital inclination."),
      real("perturber", "phase", 0.0, "rad", -inf, inf, open,
           "Epicyclic phase at t = 0 (0: at pericentre, x = x0 - a e; also the vertical phase)."),
      real("perturber", "radius", 0.0, "m", 0, inf, open,
           "Inside this distance the perturber pulls as a uniform sphere (0: a point mass)."),
      // [output]
      text("output", "dir", "out", "Output directory (the command line's --output overrides it)."),
      real("output", "snapshot_every", 0.0, "s", 0, inf, open,
           "Interval between snapshots (0: only the initial and the final state); shortened at a "
           "restart, it holds from the restart on."),
      real("output", "checkpoint_every", 0.0, "s", 0, inf, open,
           "Interval between checkpoints (0: only at the end and when stopped); shortened at a "
           "restart, it holds from the restart on."),
      integer("output", "keep_checkpoints", 0, 0, 9.2e18, "",
              "How many of the newest checkpoints to keep in the output directory (0 keeps all); "
              "older ones are deleted after a newer one is written whole."),
      integer("output", "log_every", 100, 1, 9.2e18, "steps",
              "Rank 0 prints a progress line every this many steps."),
      boolean("output", "accelerations", false,
              "Add self-gravity accelerations to snapshots (with gravity)."),
      boolean("output", "collision_log", false,
              "Write a log of every collision (with collisions)."),
  };
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string format_real(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buffer[40];
  // Whole numbers of ordinary size read best as 350.0, not 3.5e+02.
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.1f", v);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  // Shortest form that reads back to the same double.
  for (int precision = 1; precision <= 17; ++precision) {
    char trial[40];
    std::snprintf(trial, sizeof trial, "%.*g", precision, v);
    if (std::strtod(trial, nullptr) == v) {
      std::snprintf(buffer, sizeof buffer, "%s", trial);
      break;
    }
  }
  std::string s = buffer;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

const std::vector<ParamSpec>& schema() {
  static const std::vector<ParamSpec> specs = build_schema();
  return specs;
}

const ParamSpec* find_spec(std::string_view name) {
  for (const auto& s : schema())
    if (s.name() == name) return &s;
  return nullptr;
}

std::string nearest_name(std::string_view name) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& s : schema()) {
    const std::string candidate = s.name();
    std::size_t d = edit_distance(name, candidate);
    // A right key in the wrong section ("run.lx") is close too.
    const auto dot = name.find('.');
    if (dot != std::string_view::npos && name.substr(dot + 1) == s.key)
      d = std::min<std::size_t>(d, 1);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  const std::size_t tolerance = std::max<std::size_t>(2, name.size() / 3);
  return best_distance <= tolerance ? best : std::string{};
}

std::string type_name(ValueType type) {
  switch (type) {
    case ValueType::boolean:
      return "boolean";
    case ValueType::integer:
      return "integer";
    case ValueType::real:
      return "real number";
    case ValueType::text:
      return "string";
    case ValueType::choice:
      return "one of";
  }
  return "?";
}

std::string to_toml(const Value& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_real(d); }
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      return out + "\"";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string markdown_reference() {
  std::ostringstream out;
  out << "# ringpatch parameters\n\n"
      << "Generated by `ringpatch params --markdown` from the schema in `src/config/schema.cpp`; "
         "do not edit by hand (a test fails when this file is stale).\n\n"
      << "Parameters are read from a TOML file (`[section]` tables) and may be overridden with "
         "`--set section.key=value`. SI units unless stated. Unknown keys are errors.\n";
  std::string section;
  for (const auto& s : schema()) {
    if (s.section != section) {
      section = s.section;
      out << "\n## [" << section << "]\n\n| key | type | default | unit | allowed | meaning |\n"
          << "|---|---|---|---|---|---|\n";
    }
    std::string allowed;
    if (s.type == ValueType::choice) {
      for (const auto& c : s.choices)
        allowed += (allowed.empty() ? "" : ", ") + ("`\"" + c + "\"`");
    } else if (s.type == ValueType::real || s.type == ValueType::integer) {
      const bool has_lo = std::isfinite(s.min), has_hi = std::isfinite(s.max);
      auto num = [&](double v) {
        return s.type == ValueType::integer ? std::to_string(static_cast<long long>(v))
                                            : format_real(v);
      };
      if (has_lo) allowed += (s.min_exclusive ? "> " : ">= ") + num(s.min);
      if (has_hi && s.max < 1e18) allowed += (has_lo ? ", " : "") + ("<= " + num(s.max));
    }
    out << "| `" << s.key << "` | " << (s.type == ValueType::choice ? "string" : type_name(s.type))
        << " | " << (s.default_value ? "`" + to_toml(*s.default_value) + "`" : "(unset)") << " | "
        << s.unit << " | " << allowed << " | " << s.help << " |\n";
  }
  return out.str();
}

}  // namespace ringpatch::config
