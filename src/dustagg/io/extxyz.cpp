#include "dustagg/io/extxyz.hpp"

#include "dustagg/generate/aggregate.hpp"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "dustagg/io/error.hpp"

namespace dustagg {

namespace {

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool parse_double(const std::string& s, double& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

// key=value and key="quoted value" pairs of the comment line.
std::map<std::string, std::string> parse_header(const std::string& line, const std::string& where) {
  std::map<std::string, std::string> kv;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    const std::size_t eq = line.find('=', i);
    if (eq == std::string::npos) {
      // A bare word (ASE allows flags): keep it as key with an empty value.
      std::size_t e = i;
      while (e < line.size() && !std::isspace(static_cast<unsigned char>(line[e]))) ++e;
      kv[line.substr(i, e - i)] = "";
      i = e;
      continue;
    }
    std::string key = line.substr(i, eq - i);
    i = eq + 1;
    std::string value;
    if (i < line.size() && line[i] == '"') {
      const std::size_t close = line.find('"', i + 1);
      if (close == std::string::npos) throw InputError(where + ": unterminated quote in value of " + key);
      value = line.substr(i + 1, close - i - 1);
      i = close + 1;
    } else {
      std::size_t e = i;
      while (e < line.size() && !std::isspace(static_cast<unsigned char>(line[e]))) ++e;
      value = line.substr(i, e - i);
      i = e;
    }
    kv[key] = value;
  }
  return kv;
}

std::vector<double> parse_numbers(const std::string& s, std::size_t count, const std::string& what,
                                  const std::string& where) {
  const auto words = split_ws(s);
  if (words.size() != count)
    throw InputError(where + ": " + what + " needs " + std::to_string(count) + " numbers, got " +
                     std::to_string(words.size()));
  std::vector<double> out(count);
  for (std::size_t k = 0; k < count; ++k)
    if (!parse_double(words[k], out[k])) throw InputError(where + ": " + what + ": '" + words[k] + "' is not a finite number");
  return out;
}

struct Column { std::string name; std::size_t first, count; };

}  // namespace

ParticleFile parse_extxyz(const std::string& text, const std::string& src) {
  std::istringstream in(text);
  std::string line;
  ParticleFile out;

  if (!std::getline(in, line)) throw InputError(src + ":1: empty file, expected the particle count");
  const auto count_words = split_ws(line);
  long long n = -1;
  if (count_words.size() == 1) {
    auto [p, ec] = std::from_chars(count_words[0].data(), count_words[0].data() + count_words[0].size(), n);
    if (ec != std::errc() || p != count_words[0].data() + count_words[0].size()) n = -1;
  }
  if (n <= 0) throw InputError(src + ":1: expected a positive particle count, got '" + line + "'");
  // The count cannot exceed the lines the file holds: checked before anything is sized by it
  // (a corrupted count must not ask for terabytes; found by scripts/fuzz.sh).
  const long long lines = static_cast<long long>(std::count(text.begin(), text.end(), '\n')) + 1;
  if (n > lines - 2)
    throw InputError(src + ":1: the particle count " + std::to_string(n) + " exceeds the " +
                     std::to_string(std::max(0LL, lines - 2)) + " particle lines the file can hold");

  if (!std::getline(in, line)) throw InputError(src + ":2: missing the header line (Lattice=..., Properties=...)");
  const std::string where2 = src + ":2";
  const auto header = parse_header(line, where2);
  if (!header.count("Lattice")) throw InputError(where2 + ": missing Lattice=\"Lx 0 0 0 Ly 0 0 0 Lz\"");
  const auto lat = parse_numbers(header.at("Lattice"), 9, "Lattice", where2);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b && lat[3 * a + b] != 0.0)
        throw InputError(where2 + ": Lattice must be orthorhombic (off-diagonal entries zero)");
  out.box_length = {lat[0], lat[4], lat[8]};
  for (int a = 0; a < 3; ++a)
    if (!(out.box_length[a] > 0.0)) throw InputError(where2 + ": Lattice lengths must be positive");
  Vec3 origin{};
  if (header.count("Origin")) {
    const auto o = parse_numbers(header.at("Origin"), 3, "Origin", where2);
    origin = {o[0], o[1], o[2]};
  }
  if (!header.count("Properties")) throw InputError(where2 + ": missing Properties=pos:R:3[:velo:R:3:omega:R:3:radius:R:1]");

  // Properties=name:type:count:name:type:count...
  std::vector<Column> columns;
  std::size_t ncols = 0;
  {
    std::vector<std::string> f;
    std::stringstream ps(header.at("Properties"));
    for (std::string t; std::getline(ps, t, ':');) f.push_back(t);
    if (f.size() % 3 != 0) throw InputError(where2 + ": Properties must be name:type:count triples");
    for (std::size_t k = 0; k < f.size(); k += 3) {
      int c = 0;
      auto [p, ec] = std::from_chars(f[k + 2].data(), f[k + 2].data() + f[k + 2].size(), c);
      // Bounded, so that a corrupted count cannot size a huge row (found by scripts/fuzz.sh).
      if (ec != std::errc() || p != f[k + 2].data() + f[k + 2].size() || c <= 0 || c > 1000)
        throw InputError(where2 + ": bad column count in Properties for " + f[k] + " (a whole number 1-1000)");
      columns.push_back({f[k], ncols, static_cast<std::size_t>(c)});
      const bool real = f[k + 1] == "R";
      const bool known_real = f[k] == "pos" || f[k] == "velo" || f[k] == "omega" || f[k] == "radius";
      if (known_real && !real) throw InputError(where2 + ": property " + f[k] + " must be of type R");
      const std::size_t want = f[k] == "radius" ? 1 : 3;
      if (known_real && static_cast<std::size_t>(c) != want)
        throw InputError(where2 + ": property " + f[k] + " must have " + std::to_string(want) + " column(s)");
      if (f[k] == "material" && (f[k + 1] != "I" || c != 1))
        throw InputError(where2 + ": property material must be material:I:1 (each monomer's material index)");
      ncols += static_cast<std::size_t>(c);
    }
  }
  auto find = [&](const std::string& name) -> const Column* {
    for (const auto& c : columns) if (c.name == name) return &c;
    return nullptr;
  };
  const Column* pos = find("pos");
  if (!pos) throw InputError(where2 + ": Properties has no pos:R:3 column");
  const Column* velo = find("velo");
  const Column* omega = find("omega");
  const Column* radius = find("radius");
  const Column* material = find("material");
  if (header.count("pbc")) {
    const std::string pbc = header.at("pbc");
    if (pbc == "F F F") out.periodic = false;
    else if (pbc != "T T T") throw InputError(where2 + ": pbc=\"" + pbc + "\": dustagg reads \"T T T\" (a periodic box) or \"F F F\" (a free aggregate)");
  }
  for (const auto& [k, v] : header)
    if (k != "Lattice" && k != "Origin" && k != "Properties" && k != "pbc")
      out.comment_extra += (out.comment_extra.empty() ? "" : " ") + k + "=" + v;

  double unit = 1.0;
  if (header.count("units")) {
    const std::string u = header.at("units");
    if (u == "SI" || u == "m") unit = 1.0;
    else if (u == "um") unit = 1e-6;
    else if (u == "nm") unit = 1e-9;
    else throw InputError(where2 + ": units=" + u + ": allowed are SI (or m), um and nm (lengths; velocities per second)");
  }
  out.box_length = unit * out.box_length;
  origin = unit * origin;
  const Vec3 shift = origin + 0.5 * out.box_length;  // file coordinates -> centred box
  out.position.resize(n);
  out.velocity.assign(n, Vec3{});
  out.angular_velocity.assign(n, Vec3{});
  if (radius) out.radius.resize(n);
  if (material) out.material.resize(n);
  std::vector<double> values(ncols);
  for (long long i = 0; i < n; ++i) {
    const std::string where = src + ":" + std::to_string(i + 3);
    if (!std::getline(in, line))
      throw InputError(where + ": file ends after " + std::to_string(i) + " of " + std::to_string(n) + " particle lines");
    const auto words = split_ws(line);
    if (words.size() != ncols)
      throw InputError(where + ": expected " + std::to_string(ncols) + " columns, got " + std::to_string(words.size()));
    for (const auto& c : columns) {
      const bool numeric = c.name == "pos" || c.name == "velo" || c.name == "omega" || c.name == "radius";
      if (!numeric) continue;
      for (std::size_t k = 0; k < c.count; ++k)
        if (!parse_double(words[c.first + k], values[c.first + k]))
          throw InputError(where + ": " + c.name + ": '" + words[c.first + k] + "' is not a finite number");
    }
    out.position[i] = unit * Vec3{values[pos->first], values[pos->first + 1], values[pos->first + 2]} - shift;
    if (velo) out.velocity[i] = unit * Vec3{values[velo->first], values[velo->first + 1], values[velo->first + 2]};
    if (omega) out.angular_velocity[i] = {values[omega->first], values[omega->first + 1], values[omega->first + 2]};
    if (radius) {
      out.radius[i] = unit * values[radius->first];
      if (!(out.radius[i] > 0.0)) throw InputError(where + ": radius must be positive, got " + words[radius->first]);
    }
    if (material) {
      const std::string& w = words[material->first];
      unsigned k = 0;
      auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), k);
      if (ec != std::errc() || p != w.data() + w.size() || k > 254)
        throw InputError(where + ": material: '" + w + "' is not a material index (0 for [material], 1 for [mix])");
      out.material[i] = static_cast<std::uint8_t>(k);
    }
  }
  while (std::getline(in, line))
    if (!split_ws(line).empty())
      throw InputError(src + ": more lines than the " + std::to_string(n) + " particles the first line announces");
  return out;
}

ParticleFile read_extxyz(const std::string& path) {
  const std::string text = read_text_file(path, "particle file");
  // A binary file would otherwise be quoted byte for byte in the parser's messages.
  const std::size_t head = std::min<std::size_t>(text.size(), 4096);
  for (std::size_t k = 0; k < head; ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c == 0 || (c < 32 && c != '\n' && c != '\r' && c != '\t'))
      throw InputError(path + ": not a text file (byte " + std::to_string(k) + " is a control character): an extended XYZ file is text");
  }
  return parse_extxyz(text, path);
}

std::string species_symbol(const std::string& material_name) {
  if (material_name == "ice") return "O";
  if (material_name == "silicate") return "Si";
  return "X";
}

std::string format_extxyz(const Vec3& L, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
                          const std::vector<Vec3>& omega, const std::vector<double>& radius,
                          const std::string& header_extra, const std::string& species, const std::vector<double>& mass,
                          const std::vector<std::uint8_t>& material, const std::vector<std::string>& material_species) {
  const bool masses = !mass.empty(), mixed = !material.empty();
  std::string out;
  char buf[768];
  out += std::to_string(x.size()) + "\n";
  std::snprintf(buf, sizeof buf,
                "Lattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Origin=\"%.17g %.17g %.17g\" "
                "Properties=species:S:1:pos:R:3:velo:R:3:omega:R:3:radius:R:1%s%s pbc=\"T T T\"",
                L.x, L.y, L.z, -0.5 * L.x, -0.5 * L.y, -0.5 * L.z, masses ? ":masses:R:1:momenta:R:3" : "",
                mixed ? ":material:I:1" : "");
  out += buf;
  if (!header_extra.empty()) out += " " + header_extra;
  out += "\n";
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::string& symbol = mixed ? material_species.at(material[i]) : species;
    int k = std::snprintf(buf, sizeof buf, "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g", symbol.c_str(),
                          x[i].x, x[i].y, x[i].z, v[i].x, v[i].y, v[i].z, omega[i].x, omega[i].y, omega[i].z, radius[i]);
    if (masses)
      k += std::snprintf(buf + k, sizeof buf - static_cast<std::size_t>(k), " %.17g %.17g %.17g %.17g", mass[i],
                         mass[i] * v[i].x, mass[i] * v[i].y, mass[i] * v[i].z);
    if (mixed) std::snprintf(buf + k, sizeof buf - static_cast<std::size_t>(k), " %u", static_cast<unsigned>(material[i]));
    out += buf;
    out += "\n";
  }
  return out;
}

std::string format_aggregate_xyz(const Aggregate& a, const std::string& species,
                                 const std::vector<std::string>& material_species) {
  double extent = 0.0;
  for (const auto& p : a.x) extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const std::size_t n = a.x.size();
  std::vector<double> radius(n);
  for (std::size_t k = 0; k < n; ++k) radius[k] = a.radius_of(k);
  const double r_max = n ? *std::max_element(radius.begin(), radius.end()) : a.radius_m;
  const double L = 2.0 * (extent + 2.0 * r_max);
  char extra[400];
  std::snprintf(extra, sizeof extra, "generator=%s N=%zu seed=%llu r0_m=%.17g radius_of_gyration_m=%.17g units=SI",
                a.generator.c_str(), n, static_cast<unsigned long long>(a.seed), a.radius_m, radius_of_gyration(a.x));
  std::string header = extra;
  // Unequal monomers: r0_m is their number mean, and the header names their distribution.
  if (!a.radii_m.empty()) header += " radius_distribution=\"" + a.radius_distribution + "\"";
  if (!a.material.empty()) {
    const auto n1 = static_cast<std::size_t>(std::count(a.material.begin(), a.material.end(), std::uint8_t{1}));
    header += " mix_number_fraction=" + std::to_string(static_cast<double>(n1) / static_cast<double>(n));
  }
  std::string text = format_extxyz({L, L, L}, a.x, std::vector<Vec3>(n), std::vector<Vec3>(n), radius, header, species, {},
                                   a.material, material_species);
  // A free aggregate, not a periodic system.
  const std::size_t pbc = text.find("pbc=\"T T T\"");
  if (pbc != std::string::npos) text.replace(pbc, 11, "pbc=\"F F F\"");
  return text;
}

}  // namespace dustagg
