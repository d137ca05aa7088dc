#include "adapters/mbdyn/mbdyn_input.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pdsim::mbdyn {
namespace {

// Drops `# ...` line comments and `/* ... */` blocks outside strings.
std::string strip_comments(const std::string& in) {
  std::string out;
  bool quoted = false;
  for (size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    if (c == '"') quoted = !quoted;
    if (!quoted && c == '#') {
      while (i < in.size() && in[i] != '\n') ++i;
      out += '\n';
      continue;
    }
    if (!quoted && c == '/' && i + 1 < in.size() && in[i + 1] == '*') {
      const size_t end = in.find("*/", i + 2);
      i = end == std::string::npos ? in.size() : end + 1;
      out += ' ';
      continue;
    }
    out += c;
  }
  return out;
}

// Splits at `sep` outside quotes; trims, collapses blanks, lower-cases outside quotes.
std::vector<std::string> split(const std::string& s, const std::string& seps) {
  std::vector<std::string> parts(1);
  bool quoted = false;
  for (const char c : s) {
    if (c == '"') quoted = !quoted;
    if (!quoted && seps.find(c) != std::string::npos) {
      parts.emplace_back();
      continue;
    }
    std::string& p = parts.back();
    if (!quoted && std::isspace(static_cast<unsigned char>(c))) {
      if (!p.empty() && p.back() != ' ') p += ' ';
      continue;
    }
    p += quoted ? c : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  for (std::string& p : parts)
    while (!p.empty() && p.back() == ' ') p.pop_back();
  return parts;
}

std::string unquote(const std::string& s) {
  return s.size() >= 2 && s.front() == '"' && s.back() == '"' ? s.substr(1, s.size() - 2) : s;
}

bool is_integer(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// Recursive descent over + - * / ( ), numbers and variables.
class Expr {
 public:
  Expr(const std::string& s, const std::map<std::string, double>& vars) : s_(s), vars_(vars) {}
  std::optional<double> run() {
    const std::optional<double> v = sum();
    skip();
    return pos_ == s_.size() ? v : std::nullopt;
  }

 private:
  void skip() { while (pos_ < s_.size() && s_[pos_] == ' ') ++pos_; }
  std::optional<double> sum() {
    std::optional<double> v = product();
    for (skip(); v && pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-'); skip()) {
      const char op = s_[pos_++];
      const std::optional<double> r = product();
      if (!r) return std::nullopt;
      v = op == '+' ? *v + *r : *v - *r;
    }
    return v;
  }
  std::optional<double> product() {
    std::optional<double> v = atom();
    for (skip(); v && pos_ < s_.size() && (s_[pos_] == '*' || s_[pos_] == '/'); skip()) {
      const char op = s_[pos_++];
      const std::optional<double> r = atom();
      if (!r) return std::nullopt;
      v = op == '*' ? *v * *r : *v / *r;
    }
    return v;
  }
  std::optional<double> atom() {
    skip();
    if (pos_ >= s_.size()) return std::nullopt;
    if (s_[pos_] == '-') { ++pos_; const auto v = atom(); return v ? std::optional<double>(-*v) : std::nullopt; }
    if (s_[pos_] == '+') { ++pos_; return atom(); }
    if (s_[pos_] == '(') {
      ++pos_;
      const std::optional<double> v = sum();
      skip();
      if (!v || pos_ >= s_.size() || s_[pos_] != ')') return std::nullopt;
      ++pos_;
      return v;
    }
    if (std::isalpha(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_') {
      const size_t start = pos_;
      while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
      const auto it = vars_.find(s_.substr(start, pos_ - start));
      return it == vars_.end() ? std::nullopt : std::optional<double>(it->second);
    }
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) return std::nullopt;
    pos_ += static_cast<size_t>(end - begin);
    return v;
  }

  const std::string& s_;
  const std::map<std::string, double>& vars_;
  size_t pos_ = 0;
};

// `set: [const] real|integer NAME = EXPR` (lower-cased names: MBDyn's are case-sensitive, but
// the scanner lower-cases everything outside strings, consistently).
void scan_set(const std::string& body, MbdynInput* in) {
  std::string s = body;
  for (const char* prefix : {"const ", "ifndef "})
    if (s.rfind(prefix, 0) == 0) s = s.substr(std::string(prefix).size());
  for (const char* type : {"real ", "integer "}) {
    if (s.rfind(type, 0) != 0) continue;
    const std::string rest = s.substr(std::string(type).size());
    const size_t eq = rest.find('=');
    if (eq == std::string::npos) return;
    std::string name = rest.substr(0, eq);
    while (!name.empty() && name.back() == ' ') name.pop_back();
    if (const std::optional<double> v = evaluate(rest.substr(eq + 1), in->variables)) in->variables[name] = *v;
  }
}

void scan_external_force(const std::vector<std::string>& args, ExternalForceSettings* f) {
  f->found = true;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const std::string next = i + 1 < args.size() ? args[i + 1] : "";
    if (a == "create") f->create = next == "yes";
    else if (a == "path" || a == "local") f->path = unquote(next);
    else if (a == "port") f->inet = true;
    else if (a == "coupling") f->coupling = next;
    else if (a == "send after predict") f->send_after_predict = next != "no";
    else if (a == "labels") f->labels = next == "yes";
    else if (a == "orientation") f->orientation = next;
    else if (a == "accelerations") f->accelerations = next == "yes";
    else if (a == "reference node") f->reference_node = true;
    else if (f->nodes < 0 && is_integer(a) && i > 0 && (args[i - 1] == "yes" || args[i - 1] == "no" ||
                                                         args[i - 1].rfind("orientation", 0) == 0 ||
                                                         args[i - 1] == "euler 123" || args[i - 1] == "none"))
      f->nodes = std::atoi(a.c_str());
  }
}

}  // namespace

std::optional<double> evaluate(const std::string& expr, const std::map<std::string, double>& vars) {
  return Expr(expr, vars).run();
}

MbdynInput scan_mbdyn_text(const std::string& text, const std::string& path) {
  MbdynInput in;
  in.path = path;
  for (const std::string& statement : split(strip_comments(text), ";")) {
    const size_t colon = statement.find(':');
    if (colon == std::string::npos) continue;
    std::string key = statement.substr(0, colon);
    while (!key.empty() && key.back() == ' ') key.pop_back();
    const std::string rest = statement.substr(colon + 1);
    const std::string value = rest.empty() || rest[0] != ' ' ? rest : rest.substr(1);
    if (key == "set") scan_set(value, &in);
    else if (key == "time step") {
      in.time_step_text = value;
      in.time_step = evaluate(value, in.variables);
    } else if (key == "final time") in.final_time = evaluate(value, in.variables);
    else if (key == "derivatives max iterations") in.derivatives_max_iterations = true;
    else if (key == "force") {
      const std::vector<std::string> args = split(value, ",");
      if (args.size() > 1 && args[1] == "external structural") scan_external_force(args, &in.force);
    }
  }
  return in;
}

MbdynInput scan_mbdyn_input(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read the MBDyn input `" + path + "`; check the path");
  std::stringstream text;
  text << file.rdbuf();
  return scan_mbdyn_text(text.str(), path);
}

}  // namespace pdsim::mbdyn
