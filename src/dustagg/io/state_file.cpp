#include "dustagg/io/state_file.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "dustagg/io/checksum.hpp"
#include "dustagg/io/error.hpp"

namespace dustagg {

namespace {

void put(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, " %a", v);
  out += buf;
}
void put(std::string& out, const Vec3& v) { put(out, v.x); put(out, v.y); put(out, v.z); }

// Reads whitespace-separated fields of one line, with the line number for messages.
class LineReader {
 public:
  LineReader(const std::string& text, std::string src) : in_(text), src_(std::move(src)) {}
  std::istringstream& next(const char* what) {
    std::string line;
    if (!std::getline(in_, line)) fail(std::string("file ends early, expected ") + what);
    ++line_;
    fields_.clear();
    fields_.str(line);
    return fields_;
  }
  void expect_word(const char* word) {
    std::string w;
    next(word) >> w;
    if (w != word) fail(std::string("expected '") + word + "', got '" + w + "'");
  }
  double number() {
    std::string w;
    if (!(fields_ >> w)) fail("missing number");
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end != w.c_str() + w.size()) fail("'" + w + "' is not a number");
    return v;
  }
  Vec3 vec() { const double a = number(), b = number(); return {a, b, number()}; }
  std::uint64_t integer() {
    std::string w;
    if (!(fields_ >> w)) fail("missing integer");
    char* end = nullptr;
    const unsigned long long v = std::strtoull(w.c_str(), &end, 10);
    if (end != w.c_str() + w.size() || w.empty() || w[0] == '-') fail("'" + w + "' is not a count");
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(src_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  std::istringstream in_;
  std::istringstream fields_;
  std::string src_;
  int line_ = 0;
};

}  // namespace

std::string format_state(const SimulationState& s) {
  // Version 4 only for a mix of materials (a material index ends each particle line), so
  // that a one-material state keeps version 3's bytes.
  const bool mix = !s.material.empty();
  if (mix && s.material.size() != s.x.size()) throw std::invalid_argument("format_state: material indices do not match the particles");
  std::string out = mix ? "dustagg-state 4\n" : "dustagg-state 3\n";
  out += "step " + std::to_string(s.step) + "\ntime";
  put(out, s.time_s);
  out += "\nbox";
  put(out, s.box_length);
  put(out, s.box_length_rate);
  out += "\nledger";
  for (double v : {s.ledger.normal, s.ledger.sliding, s.ledger.rolling, s.ledger.twisting, s.ledger.damping,
                   s.ledger.normal_breaking, s.ledger.contacts_formed, s.ledger.contacts_broken})
    put(out, v);
  out += "\nelastic";
  for (double v : {s.elastic.normal, s.elastic.sliding, s.elastic.rolling, s.elastic.twisting}) put(out, v);
  out += "\nvirial";
  for (double v : s.virial) put(out, v);
  out += "\nboundary";
  put(out, s.boundary_work_J);
  put(out, s.boundary_power_W);
  out += "\nparticles " + std::to_string(s.x.size()) + "\n";
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    std::string line;
    put(line, s.x[i]);
    put(line, s.v[i]);
    put(line, s.omega[i]);
    put(line, s.force[i]);
    put(line, s.torque[i]);
    put(line, s.radius[i]);
    if (mix) line += " " + std::to_string(s.material[i]);
    out += line.substr(1) + "\n";
  }
  out += "contacts " + std::to_string(s.contacts.size()) + "\n";
  for (const auto& c : s.contacts) {
    std::string line = std::to_string(c.i) + " " + std::to_string(c.j);
    put(line, c.state.n1);
    put(line, c.state.n2);
    put(line, c.state.twist_rad);
    put(line, c.state.x_jkr);
    out += line + "\n";
  }
  char sum[40];
  std::snprintf(sum, sizeof sum, "checksum %016" PRIx64 "\n", fnv1a(out.data(), out.size()));
  return out + sum;
}

SimulationState parse_state(const std::string& text, const std::string& src) {
  // Checksum first: a file cut short or altered anywhere is rejected as a whole.
  const std::size_t mark = text.rfind("checksum ");
  if (mark == std::string::npos || (mark > 0 && text[mark - 1] != '\n'))
    throw InputError(src + ": no checksum line: the state file is truncated or not a dustagg state");
  char expected[40];
  std::snprintf(expected, sizeof expected, "checksum %016" PRIx64, fnv1a(text.data(), mark));
  if (text.compare(mark, std::string(expected).size(), expected) != 0)
    throw InputError(src + ": checksum mismatch: the state file is corrupted");

  LineReader r(text.substr(0, mark), src);
  SimulationState s;
  std::string word;
  int version = 0;
  r.next("header") >> word >> version;
  // Version 1 had no boundary-work line (it reads as zero work); versions 1 and 2 no breaking
  // part of the normal channel and no event counts on the ledger line (they read as zero);
  // version 4 (a mix of materials) ends each particle line with its material index.
  if (word != "dustagg-state" || version < 1 || version > 4) r.fail("not a dustagg state file of version 1 to 4");
  r.expect_word("step");
  s.step = r.integer();
  r.expect_word("time");
  s.time_s = r.number();
  r.expect_word("box");
  s.box_length = r.vec();
  s.box_length_rate = r.vec();
  r.expect_word("ledger");
  s.ledger.normal = r.number();
  s.ledger.sliding = r.number();
  s.ledger.rolling = r.number();
  s.ledger.twisting = r.number();
  s.ledger.damping = r.number();
  if (version >= 3) {
    s.ledger.normal_breaking = r.number();
    s.ledger.contacts_formed = r.number();
    s.ledger.contacts_broken = r.number();
  }
  r.expect_word("elastic");
  s.elastic.normal = r.number();
  s.elastic.sliding = r.number();
  s.elastic.rolling = r.number();
  s.elastic.twisting = r.number();
  r.expect_word("virial");
  for (double& v : s.virial) v = r.number();
  if (version >= 2) {
    r.expect_word("boundary");
    s.boundary_work_J = r.number();
    s.boundary_power_W = r.number();
  }
  // Counts cannot exceed the lines the file holds: checked before anything is sized by them.
  const std::uint64_t lines = static_cast<std::uint64_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(mark), '\n'));
  r.expect_word("particles");
  const std::uint64_t n = r.integer();
  if (n > lines) r.fail("the particle count " + std::to_string(n) + " exceeds the lines in the file");
  s.x.resize(n); s.v.resize(n); s.omega.resize(n); s.force.resize(n); s.torque.resize(n); s.radius.resize(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    r.next("a particle line");
    s.x[i] = r.vec(); s.v[i] = r.vec(); s.omega[i] = r.vec(); s.force[i] = r.vec(); s.torque[i] = r.vec();
    s.radius[i] = r.number();
    if (version >= 4) {
      const std::uint64_t k = r.integer();
      if (k > 254) r.fail("a material index is at most 254, got " + std::to_string(k));
      s.material.push_back(static_cast<std::uint8_t>(k));
    }
  }
  r.expect_word("contacts");
  const std::uint64_t m = r.integer();
  if (m > lines) r.fail("the contact count " + std::to_string(m) + " exceeds the lines in the file");
  s.contacts.resize(m);
  for (std::uint64_t k = 0; k < m; ++k) {
    r.next("a contact line");
    SavedContact& c = s.contacts[k];
    const std::uint64_t ci = r.integer(), cj = r.integer();
    if (ci >= cj || cj >= n) r.fail("contact indices must satisfy i < j < N");
    c.i = static_cast<std::uint32_t>(ci);
    c.j = static_cast<std::uint32_t>(cj);
    c.state.n1 = r.vec();
    c.state.n2 = r.vec();
    c.state.twist_rad = r.number();
    c.state.x_jkr = r.number();
  }
  return s;
}

SimulationState read_state_file(const std::string& path) {
  return parse_state(read_text_file(path, "state file"), path);
}

}  // namespace dustagg
