#include "io/scene.h"

#include <fmt/core.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sf_gamma.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/scene_estimate.h"
#include "specimen/specimen_file.h"
#include "io/schema.h"

namespace rockdem {

namespace fs = std::filesystem;

SceneError::SceneError(std::string file, int line, int column, std::string key, std::string given, std::string expected,
                       std::string hint)
    : std::runtime_error(fmt::format("{}:{}: key '{}': given {}; expected {}", file, line, key, given, expected)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      given_(std::move(given)),
      expected_(std::move(expected)),
      hint_(std::move(hint)) {}

std::string SceneError::format() const {
  std::string where = file_;
  if (line_ > 0) where += fmt::format(":{}", line_);
  if (line_ > 0 && column_ > 0) where += fmt::format(":{}", column_);
  std::string out = fmt::format("{}: key '{}': given {}; expected {}", where, key_.empty() ? "(file)" : key_, given_, expected_);
  if (!hint_.empty()) out += fmt::format(" ({})", hint_);
  return out;
}

double MaterialParams::resolved_damping_ratio() const {
  if (damping_ratio) return *damping_ratio;
  const double e = restitution.value_or(kDefaultRestitution);
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);  // VALIDATION_NOTES, "Time step and stability"
}

std::vector<double> CyclicParams::target_stresses() const {
  std::vector<double> out = targets;
  if (kind == TargetKind::Fraction)
    for (double& t : out) t *= reference_strength.value_or(0.0);
  return out;
}

namespace {

// ----------------------------------------------------------------------------------- reading values
struct Reader {
  Scene& scene;
  std::string file;                             // as shown in messages
  std::map<std::string, SourceLocation> where;  // key (or section) -> where it was given
  std::map<std::string, std::string> literal;   // key -> the value as given (TOML literal)

  SourceLocation loc(const toml::source_region& r) const {
    return {file, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
  }
};

std::optional<double> as_number(const toml::node& n) {
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  if (auto f = n.as_floating_point()) return f->get();
  return std::nullopt;
}

std::string describe(const toml::node& n) {
  std::ostringstream os;
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: {
      std::string a = "the array [";
      bool first = true;
      for (const toml::node& e : *n.as_array()) {
        const auto num = as_number(e);
        a += (first ? "" : ", ") + (num ? toml_literal(*num) : describe(e));
        first = false;
      }
      return a + "]";
    }
    case toml::node_type::string: os << "the string " << toml::value<std::string>(n.as_string()->get()); return os.str();
    case toml::node_type::integer: os << "the integer " << n.as_integer()->get(); return os.str();
    case toml::node_type::floating_point: return "the real " + toml_literal(n.as_floating_point()->get());
    case toml::node_type::boolean: return std::string("the boolean ") + (n.as_boolean()->get() ? "true" : "false");
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: return "nothing";
  }
  return "a value";
}

std::string expectation(const KeySpec& k) {
  std::string e;
  switch (k.type) {
    case KeyType::Real: e = "a real"; break;
    case KeyType::Integer: e = "an integer"; break;
    case KeyType::Boolean: e = "a boolean (true or false)"; break;
    case KeyType::String: e = "a string"; break;
    case KeyType::Path: e = "a path (string)"; break;
    case KeyType::RealList: e = "a non-empty array of reals"; break;
    case KeyType::Choice: {
      e = "one of";
      for (std::size_t i = 0; i < k.choices.size(); ++i) e += fmt::format("{}\"{}\"", i ? ", " : " ", k.choices[i]);
      return e;
    }
  }
  if (k.type == KeyType::Real || k.type == KeyType::Integer || k.type == KeyType::RealList) {
    if (k.range.text() != "any") e += " in " + k.range.text();
    if (!k.unit.empty() && k.unit != "-") e += " " + k.unit;
  }
  return e;
}

// Converts and checks one value; throws SceneError naming `where`.
SceneValue convert(const KeySpec& k, const toml::node& n, const SourceLocation& at) {
  auto fail = [&](const std::string& given, std::string hint = {}) -> SceneError {
    return SceneError(at.file, at.line, at.column, k.key, given, expectation(k), std::move(hint));
  };
  switch (k.type) {
    case KeyType::Real: {
      const auto v = as_number(n);
      if (!v) throw fail(describe(n));
      if (!k.range.contains(*v)) throw fail(toml_literal(*v) + (k.unit.empty() || k.unit == "-" ? "" : " " + k.unit));
      return *v;
    }
    case KeyType::Integer: {
      const auto i = n.as_integer();
      if (!i) throw fail(describe(n));
      if (!k.range.contains(static_cast<double>(i->get()))) throw fail(fmt::format("{}", i->get()));
      return static_cast<std::int64_t>(i->get());
    }
    case KeyType::Boolean: {
      const auto b = n.as_boolean();
      if (!b) throw fail(describe(n));
      return b->get();
    }
    case KeyType::String:
    case KeyType::Path: {
      const auto s = n.as_string();
      if (!s) throw fail(describe(n));
      if (k.type == KeyType::Path && s->get().empty()) throw fail("an empty string");
      return s->get();
    }
    case KeyType::Choice: {
      const auto s = n.as_string();
      if (!s) throw fail(describe(n));
      const std::string word = s->get();
      std::string best;
      std::size_t best_d = std::string::npos;
      for (const auto& c : k.choices) {
        if (c == word) return word;
        const std::size_t d = edit_distance(word, c);
        if (d < best_d) best_d = d, best = c;
      }
      throw fail(fmt::format("\"{}\"", word), best_d <= 3 ? fmt::format("did you mean \"{}\"?", best) : "");
    }
    case KeyType::RealList: {
      const auto a = n.as_array();
      if (!a || a->empty()) throw fail(describe(n));
      std::vector<double> out;
      for (const auto& e : *a) {
        const auto v = as_number(e);
        if (!v) throw fail(describe(n) + " (element " + describe(e) + ")");
        if (!k.range.contains(*v)) throw fail(describe(n) + " (element " + toml_literal(*v) + ")");
        out.push_back(*v);
      }
      return out;
    }
  }
  throw fail(describe(n));
}

bool is_section(const std::string& dotted) {
  for (const auto& k : scene_schema())
    if (k.key.rfind(dotted + ".", 0) == 0) return true;
  return false;
}

void apply(Reader& r, const std::string& dotted, const toml::node& n, const SourceLocation& at) {
  const KeySpec* k = find_key(dotted);
  r.scene.given_keys.insert(dotted);
  const SceneValue v = convert(*k, n, at);
  k->set(r.scene, v);
  r.where[dotted] = at;
  r.literal[dotted] = toml_literal(v);
}

SceneError unknown_key(const std::string& dotted, const SourceLocation& at, const std::string& given) {
  const std::string near = nearest_key(dotted);
  const auto dot = dotted.rfind('.');
  std::string expected = "a key of the schema (rockdem schema lists them)";
  if (dot != std::string::npos && is_section(dotted.substr(0, dot)))
    expected = fmt::format("a key of [{}] (rockdem schema lists them)", dotted.substr(0, dot));
  return SceneError(at.file, at.line, at.column, dotted, "the unknown key '" + dotted + "' = " + given, expected,
                    near.empty() ? "" : fmt::format("did you mean '{}'?", near));
}

void walk(Reader& r, const toml::table& t, const std::string& prefix) {
  for (auto&& [key, node] : t) {
    const std::string dotted = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    const SourceLocation at = r.loc(key.source().begin.line ? key.source() : node.source());
    if (prefix.empty() && dotted == "fem" && node.is_table()) {
      // [fem] belongs to rockfem (fem_reference/), which reads the same scene file; rockdem skips it whole.
      continue;
    }
    if (find_key(dotted)) {
      apply(r, dotted, node, r.loc(node.source()));
    } else if (is_section(dotted)) {
      if (!node.is_table())
        throw SceneError(at.file, at.line, at.column, dotted, describe(node), fmt::format("a table [{}]", dotted));
      r.where[dotted] = r.loc(node.source());
      walk(r, *node.as_table(), dotted);
    } else {
      throw unknown_key(dotted, at, node.is_table() ? "a table" : describe(node));
    }
  }
}

std::pair<int, int> first_invalid_utf8(const std::string& t);
std::pair<int, int> first_bare_non_ascii(const std::string& t);

void apply_override(Reader& r, const std::string& text) {
  const SourceLocation at{"--set " + text, 0, 0};
  if (first_invalid_utf8(text).first > 0)
    throw SceneError(at.file, 0, 0, "", "a byte sequence that is not UTF-8", "key=value in UTF-8");
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(at.file, 0, 0, text, "'" + text + "'", "key=value, e.g. --set loading.platen_speed=0.01");
  std::string key = text.substr(0, eq);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  const std::string value = text.substr(eq + 1);
  if (!find_key(key)) throw unknown_key(key, at, "'" + value + "'");
  // The value is TOML ("0.01", "true", "[0.2, 0.4]", "\"fcc\""); a bare word is taken as a string.
  // A non-ASCII character outside a TOML string is not TOML (and toml++ 3.3 must not see it, see
  // first_bare_non_ascii): such a value is a bare word too.
  toml::table parsed{{"v", value}};
  if (first_bare_non_ascii("v = " + value).first == 0) {
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
    }
  }
  apply(r, key, *parsed.get("v"), at);
}

// ------------------------------------------------------------------------------------ cross checks
struct Checker {
  const Scene& s;
  const Reader& r;

  SourceLocation at(const std::string& key) const {
    if (auto it = r.where.find(key); it != r.where.end()) return it->second;
    // Not given: point at its section header if there is one, else at the file.
    const std::string sect = key.substr(0, key.rfind('.'));
    if (auto it = r.where.find(sect); it != r.where.end()) return it->second;
    return {r.file, 0, 0};
  }
  // The value of a key as given (or its default), with its unit.
  std::string value(const std::string& key) const {
    const KeySpec* k = find_key(key);
    const std::string unit = k->unit.empty() || k->unit == "-" ? "" : " " + k->unit;
    if (auto it = r.literal.find(key); it != r.literal.end()) return it->second + unit;
    const auto v = k->get(s);
    if (!v) return "nothing";
    return toml_literal(*v) + unit + " (default)";
  }
  [[noreturn]] void fail(const std::string& key, const std::string& given, const std::string& expected,
                         const std::string& hint = {}) const {
    const SourceLocation l = at(key);
    throw SceneError(l.file, l.line, l.column, key, given, expected, hint);
  }
};

double truncated_mass(const StrengthDistributionParams& d) {
  const double lo = d.window_min * d.mean, hi = d.window_max * d.mean;
  if (d.law == StrengthLaw::Normal) {
    const double sd = d.std_dev.value_or(1.0);
    return gsl_cdf_gaussian_P(hi - d.mean, sd) - gsl_cdf_gaussian_P(lo - d.mean, sd);
  }
  // Weibull with shape m and the scale a that gives the mean: a = mean / Gamma(1 + 1/m) (VALIDATION_NOTES).
  const double m = d.shape.value_or(1.0);
  const double a = d.mean / gsl_sf_gamma(1.0 + 1.0 / m);
  return (std::isinf(hi) ? 1.0 : gsl_cdf_weibull_P(hi, a, m)) - gsl_cdf_weibull_P(lo, a, m);
}

// Windows that keep less than this fraction of the parent distribution are treated as empty: sampling
// would be dominated by round-off in the inverse CDF.
constexpr double kMinWindowMass = 1e-9;

void check_distribution(const Checker& c, const std::string& prefix, const StrengthDistributionParams& d) {
  if (!(d.window_min < d.window_max))
    c.fail(prefix + ".window_max", c.value(prefix + ".window_max"),
           fmt::format("a value above {}.window_min = {}", prefix, d.window_min));
  const double mass = truncated_mass(d);
  if (!(mass >= kMinWindowMass))
    c.fail(prefix + ".window_min",
           fmt::format("the window [{}, {}] x mean, which holds {:.3g} of the distribution's probability", d.window_min,
                       d.window_max, std::max(mass, 0.0)),
           fmt::format("a truncation window with probability mass (at least {:g})", kMinWindowMass));
}

void check_output_directory(const Checker& c, const std::string& dir) {
  // Find the nearest existing ancestor without creating anything; it must be a writable directory.
  fs::path p = fs::absolute(dir).lexically_normal();
  std::error_code ec;
  fs::path probe = p;
  while (!fs::exists(probe, ec) && probe.has_parent_path() && probe != probe.parent_path()) probe = probe.parent_path();
  const std::string given = fmt::format("\"{}\"", dir);
  if (!fs::is_directory(probe, ec))
    c.fail("output.directory", given, "a directory that can be created",
           fmt::format("'{}' exists and is not a directory", probe.string()));
  if (::access(probe.c_str(), W_OK | X_OK) != 0)
    c.fail("output.directory", given, "a writable directory", fmt::format("'{}' is not writable", probe.string()));
}

void check_specimen_file(const Checker& c, const std::string& file) {
  const std::string given = fmt::format("{} (looked for at {})", c.value("specimen.file"), file);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) c.fail("specimen.file", given, "an existing specimen file (HDF5)", "no such file");
  std::ifstream in(file, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  static const char kHdf5Signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  if (!in || !std::equal(sig, sig + 8, kHdf5Signature))
    c.fail("specimen.file", given, "an HDF5 specimen file", "the file does not start with the HDF5 signature");
  try {
    (void)read_specimen(file);
  } catch (const SpecimenFileError& e) {
    c.fail("specimen.file", given, "a specimen file with /specimen/{id, position, radius, bonds, bond_strength}", e.what());
  }
}

void check_scene(const Scene& s, const Reader& r) {
  const Checker c{s, r};
  // Required keys, and keys that are required where they have an effect.
  for (const auto& k : scene_schema()) {
    if (s.given(k.key)) continue;
    const bool needed = k.required() || (k.needed_when_relevant && !k.default_value && !irrelevance(s, k.key));
    if (needed) c.fail(k.key, "nothing (the key is missing)", expectation(k) + " (required)");
  }
  // Keys given where they have no effect.
  for (const auto& key : s.given_keys)
    if (auto why = irrelevance(s, key))
      c.fail(key, c.value(key), "no value for this key", fmt::format("it has no effect when {}", *why));

  const auto& sp = s.specimen;
  const double dmax = sp.packing == Packing::RandomDense && sp.file.empty() ? sp.size_max * sp.mean_diameter : sp.mean_diameter;
  const double smallest_side = std::min({sp.length, sp.width, sp.height});
  if (dmax >= smallest_side)
    c.fail("specimen.mean_diameter", c.value("specimen.mean_diameter"),
           fmt::format("particles smaller than the specimen: largest diameter {:g} m must be below the smallest side {:g} m",
                       dmax, smallest_side));
  if (sp.packing == Packing::RandomDense && sp.file.empty()) {
    if (!(sp.size_min < sp.size_max))
      c.fail("specimen.size_max", c.value("specimen.size_max"), fmt::format("a value above specimen.size_min = {}", sp.size_min));
    if (sp.size_distribution == SizeLaw::TruncatedNormal) {
      const double mass = gsl_cdf_gaussian_P(sp.size_max - 1.0, sp.size_std) - gsl_cdf_gaussian_P(sp.size_min - 1.0, sp.size_std);
      if (!(mass >= kMinWindowMass))
        c.fail("specimen.size_min", fmt::format("the window [{}, {}] x D, which holds {:.3g} of N(1, {}^2)", sp.size_min, sp.size_max, mass, sp.size_std),
               "a size window with probability mass");
    }
  }
  if (!sp.file.empty()) check_specimen_file(c, sp.file);

  const auto& m = s.measurement;
  if (!(sp.length - m.area_beta * sp.mean_diameter > 0.0 && sp.width - m.area_beta * sp.mean_diameter > 0.0))
    c.fail("measurement.area_beta", c.value("measurement.area_beta"),
           "beta * D below both L and B, so that A_e = (L - beta D)(B - beta D) > 0 (seed 001)");
  if (!(m.modulus_fit_from < m.modulus_fit_to))
    c.fail("measurement.modulus_fit_to", c.value("measurement.modulus_fit_to"),
           fmt::format("a value above measurement.modulus_fit_from = {}", m.modulus_fit_from));
  const int fit_on_face = static_cast<int>(std::floor(sp.height / sp.mean_diameter));
  if (m.particles_per_face > fit_on_face)
    c.fail("measurement.particles_per_face", c.value("measurement.particles_per_face"),
           fmt::format("at most H / D = {} particles, equally spaced along a vertical face", fit_on_face));

  if (s.bonds.enabled) {
    check_distribution(c, "bonds.tensile", s.bonds.tensile);
    if (s.bonds.shear_mode == ShearStrengthMode::Distribution) check_distribution(c, "bonds.shear", s.bonds.shear);
  }

  const auto& cy = s.loading.cyclic;
  if (s.loading.protocol == Protocol::Cyclic) {
    for (std::size_t i = 1; i < cy.targets.size(); ++i)
      if (!(cy.targets[i] > cy.targets[i - 1]))
        c.fail("loading.cyclic.targets", c.value("loading.cyclic.targets"),
               fmt::format("strictly increasing targets (element {} = {} follows {})", i + 1, cy.targets[i], cy.targets[i - 1]));
    if (cy.kind == TargetKind::Fraction && cy.targets.back() > 1.0)
      c.fail("loading.cyclic.targets", c.value("loading.cyclic.targets"),
             "fractions of the reference strength in (0, 1] (target_kind = \"fraction\")");
    const double first = cy.target_stresses().front();
    if (!(cy.holding_stress < first))
      c.fail("loading.cyclic.holding_stress", c.value("loading.cyclic.holding_stress"),
             fmt::format("a holding stress below the first target stress {:g} Pa", first));
  }
  check_output_directory(c, s.output.directory);

  if (s.numerics.fixed_dt) {
    const SceneEstimate e = estimate_scene(s);
    if (*s.numerics.fixed_dt > e.critical_dt)
      c.fail("numerics.fixed_dt", c.value("numerics.fixed_dt"),
             fmt::format("a step at most the critical time step estimate {:.4g} s", e.critical_dt),
             "estimate: smallest particle with 12 bonded neighbours, VALIDATION_NOTES 'Time step'");
  }
}

void fill_derived(Scene& s) {
  auto& cy = s.loading.cyclic;
  if (!s.given("loading.cyclic.load_speed")) cy.load_speed = s.loading.platen_speed;
  if (!s.given("loading.cyclic.unload_speed")) cy.unload_speed = s.loading.platen_speed;
  if (!s.given("loading.cyclic.reload_speed")) cy.reload_speed = cy.load_speed;
}

}  // namespace

namespace {
// Position (line, column, 1-based) of the first byte that is not well-formed UTF-8, or {0, 0}. toml++ 3.3
// reaches undefined behaviour on some malformed UTF-8 in keys (found by tests/fuzz), so a scene is checked
// before it is parsed. Overlong forms, surrogates and code points above U+10FFFF are rejected (RFC 3629).
std::pair<int, int> first_invalid_utf8(const std::string& t) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < t.size();) {
    const auto c = static_cast<unsigned char>(t[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) { n = 1; cp = c; }
    else if ((c & 0xE0) == 0xC0) { n = 2; cp = c & 0x1F; }
    else if ((c & 0xF0) == 0xE0) { n = 3; cp = c & 0x0F; }
    else if ((c & 0xF8) == 0xF0) { n = 4; cp = c & 0x07; }
    else return {line, col};
    if (i + n > t.size()) return {line, col};
    for (std::size_t k = 1; k < n; ++k) {
      const auto cc = static_cast<unsigned char>(t[i + k]);
      if ((cc & 0xC0) != 0x80) return {line, col};
      cp = (cp << 6) | (cc & 0x3F);
    }
    static constexpr std::uint32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return {line, col};
    if (c == '\n') { ++line; col = 1; } else { ++col; }
    i += n;
  }
  return {0, 0};
}

// Position (line, column) of the first non-ASCII character outside a string or a comment, or of one that
// comes first after the line-ending backslash of a multi-line basic string; {0, 0} if none (for valid
// UTF-8). TOML 1.0 allows no non-ASCII character outside strings and comments, but toml++ 3.3 first asks
// its whitespace table (toml++/impl/unicode_autogenerated.h, is_non_ascii_horizontal_whitespace) about it,
// which reaches TOML_UNREACHABLE, i.e. undefined behaviour, for U+00A1..U+0499, U+2C5E..U+3057 (but
// U+3000) and U+FB26..U+FEFE: `d = 7µm` was enough (found by tests/fuzz). Such text is refused first.
std::pair<int, int> first_bare_non_ascii(const std::string& t) {
  enum class In { kToml, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral } in = In::kToml;
  int line = 1, col = 0;
  std::size_t i = 0;
  const auto visit = [&](std::size_t k) {  // line and column (in code points) of byte k
    const auto c = static_cast<unsigned char>(t[k]);
    if (c == '\n') { ++line; col = 0; } else if ((c & 0xC0) != 0x80) { ++col; }
  };
  const auto skip = [&](std::size_t n) { for (; n > 0 && i + 1 < t.size(); --n) visit(++i); };
  const auto at = [&](std::size_t k, const char* d) { return t.compare(k, 3, d) == 0; };
  const auto closing_quotes = [&](std::size_t k) {  // a multi-line string may end with 1 or 2 quotes
    std::size_t n = 0;
    while (n < 5 && k + n < t.size() && t[k + n] == t[k]) ++n;
    return n;
  };
  for (; i < t.size(); ++i) {
    visit(i);
    const char c = t[i];
    const bool ascii = static_cast<unsigned char>(c) < 0x80;
    switch (in) {
      case In::kToml:
        if (!ascii) return {line, col};
        if (c == '#') in = In::kComment;
        else if (c == '"' && at(i, "\"\"\"")) { in = In::kMultiBasic; skip(2); }
        else if (c == '"') in = In::kBasic;
        else if (c == '\'' && at(i, "'''")) { in = In::kMultiLiteral; skip(2); }
        else if (c == '\'') in = In::kLiteral;
        break;
      case In::kComment:
        if (c == '\n') in = In::kToml;
        break;
      case In::kBasic:  // an unterminated string ends at the line's end (toml++ reports it)
        if (c == '\\' && i + 1 < t.size() && t[i + 1] != '\n') skip(1);
        else if (c == '"' || c == '\n') in = In::kToml;
        break;
      case In::kLiteral:
        if (c == '\'' || c == '\n') in = In::kToml;
        break;
      case In::kMultiBasic:
        if (c == '\\') {
          std::size_t k = i + 1;
          while (k < t.size() && (t[k] == ' ' || t[k] == '\t' || t[k] == '\r')) ++k;
          if (k < t.size() && t[k] == '\n') {  // line-ending backslash: whitespace up to the next text is trimmed
            while (k < t.size() && (t[k] == ' ' || t[k] == '\t' || t[k] == '\r' || t[k] == '\n')) ++k;
            skip(k - i - 1);  // the loop goes on at t[k]
            if (k < t.size() && static_cast<unsigned char>(t[k]) >= 0x80) {
              skip(1);
              return {line, col};
            }
          } else {
            skip(1);
          }
        } else if (at(i, "\"\"\"")) {
          in = In::kToml;
          skip(closing_quotes(i) - 1);
        }
        break;
      case In::kMultiLiteral:
        if (at(i, "'''")) {
          in = In::kToml;
          skip(closing_quotes(i) - 1);
        }
        break;
    }
  }
  return {0, 0};
}
}  // namespace

Scene parse_scene(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  if (const auto [line, col] = first_invalid_utf8(text); line > 0)
    throw SceneError(path, line, col, "", "a byte sequence that is not UTF-8", "a TOML file in UTF-8");
  if (const auto [line, col] = first_bare_non_ascii(text); line > 0)
    throw SceneError(path, line, col, "", "a non-ASCII character outside a string or comment",
                     "ASCII outside strings and comments (TOML 1.0; write units such as µm in a comment)");
  Scene s;
  s.path = path;
  s.text = text;
  s.overrides = overrides;
  for (const auto& k : scene_schema())
    if (k.default_value) k.set(s, *k.default_value);
  Reader r{s, path, {}, {}};
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw SceneError(path, static_cast<int>(b.line), static_cast<int>(b.column), "", "text that is not valid TOML",
                     std::string("valid TOML: ") + std::string(e.description()));
  }
  walk(r, root, "");
  for (const auto& o : overrides) apply_override(r, o);
  if (!s.specimen.file.empty() && fs::path(s.specimen.file).is_relative())
    s.specimen.file = fs::absolute(fs::path(path).parent_path() / s.specimen.file).lexically_normal().string();
  fill_derived(s);
  check_scene(s, r);
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || fs::is_directory(path, ec))
    throw SceneError(path, 0, 0, "", "a path that cannot be read", "a readable scene file (TOML)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path, overrides);
}

std::string Scene::resolved_toml() const {
  std::string out = fmt::format("# Resolved scene: {} with defaults filled in", path);
  for (const auto& o : overrides) out += fmt::format(", --set {}", o);
  out += "\n";
  std::string section;
  for (const auto& k : scene_schema()) {
    if (irrelevance(*this, k.key)) continue;
    const auto v = k.get(*this);
    if (!v) continue;
    if (k.section() != section) {
      section = k.section();
      out += fmt::format("\n[{}]\n", section);
    }
    out += fmt::format("{} = {}\n", k.key.substr(k.key.rfind('.') + 1), toml_literal(*v));
  }
  return out;
}

}  // namespace rockdem
