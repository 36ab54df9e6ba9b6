// coflux study's arithmetic and tables: the reference the errors are taken against, a finished
// variant's summary.json, the relative errors and the Pareto front, and study.csv and study.md.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "launch/pareto.hpp"
#include "launch/study.hpp"
#include "launch/study_format.hpp"

namespace coflux::launch {

using nlohmann::json;
using study_detail::short_num;
using study_detail::variant_name;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double parse_number(const std::string& text, const std::string& what) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw std::invalid_argument(what + ": '" + text + "' is not a number");
  return v;
}

// "1e-3" and "0.001" name the same variant.
bool same_value(const std::string& a, const std::string& b) {
  if (a == b) return true;
  try {
    size_t ua = 0, ub = 0;
    const double x = std::stod(a, &ua), y = std::stod(b, &ub);
    return ua == a.size() && ub == b.size() && x == y;
  } catch (const std::exception&) {
    return false;
  }
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string md_cell(std::string s) {
  for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  for (auto& c : s)
    if (c == '\n') c = ' ';
  return s;
}

}  // namespace

Reference parse_reference(const std::vector<std::string>& references,
                          const std::vector<std::string>& finest,
                          std::vector<std::string>& metrics) {
  Reference ref;
  if (references.empty())
    throw std::invalid_argument("--reference is required: 'finest' or NAME=VALUE for each metric");
  for (const auto& r : references) {
    if (r == "finest") {
      ref.finest = true;
      continue;
    }
    const auto eq = r.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--reference '" + r + "': expected 'finest' or NAME=VALUE");
    const std::string name = r.substr(0, eq);
    const double v = parse_number(r.substr(eq + 1), "--reference " + name);
    if (v == 0)
      throw std::invalid_argument("--reference " + name +
                                  "=0: the error is relative, |m - ref| / |ref|, so ref must not "
                                  "be 0");
    ref.values[name] = v;
  }
  if (ref.finest && !ref.values.empty())
    throw std::invalid_argument("--reference finest and --reference NAME=VALUE exclude each other");
  if (!finest.empty() && !ref.finest)
    throw std::invalid_argument("--finest names the reference variant of --reference finest");
  for (const auto& f : finest) {
    const auto eq = f.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--finest '" + f + "': expected KEY=VALUE");
    ref.finest_variant.emplace_back(f.substr(0, eq), f.substr(eq + 1));
  }
  if (metrics.empty())
    for (const auto& [name, v] : ref.values) metrics.push_back(name);
  if (metrics.empty())
    throw std::invalid_argument(
        "name the figures of merit with --metric NAME (summary.json "
        "metrics.NAME)");
  if (!ref.finest)
    for (const auto& m : metrics)
      if (!ref.values.count(m))
        throw std::invalid_argument("--metric " + m + " has no --reference " + m + "=VALUE");
  return ref;
}

VariantResult read_variant(const Variant& v, const std::string& dir,
                           const std::vector<std::string>& metrics, int launcher_exit_code) {
  VariantResult r;
  r.settings = v;
  r.dir = dir;
  std::ifstream f(dir + "/summary.json");
  json s = f ? json::parse(f, nullptr, false) : json();
  if (s.is_discarded() || !s.is_object()) {
    r.message = "no summary.json (launcher exit code " + std::to_string(launcher_exit_code) +
                "; see " + dir + "/launcher.out)";
    return r;
  }
  r.wall_s = s.contains("wall_s") ? s["wall_s"].value("total", kNaN) : kNaN;
  if (s.value("status", "") != "ok") {
    r.message = s.value("error", std::string("status ") + s.value("status", "missing"));
    return r;
  }
  for (const auto& m : metrics) {
    const auto& ms = s.contains("metrics") ? s["metrics"] : json::object();
    // A scene with a fluid.inlet_table reports each plateau ({velocity, branch, NAME, ...}); the
    // figure of merit is then the last plateau's, the one output.average_from moves.
    const json* value = ms.contains(m) ? &ms[m] : nullptr;
    if (value && value->is_array() && !value->empty() && value->back().is_object() &&
        value->back().contains(m))
      value = &value->back()[m];
    if (!value || !value->is_number()) {
      r.message = "summary.json has no number metrics." + m +
                  " (does the scene list it in output.metrics? --set output.metrics=[...])";
      return r;
    }
    r.metric[m] = value->get<double>();
  }
  r.ok = true;
  return r;
}

std::string evaluate(std::vector<VariantResult>& results, const std::vector<std::string>& metrics,
                     const Reference& ref) {
  std::string problem;
  const VariantResult* base = nullptr;
  if (ref.finest && !results.empty()) {
    size_t idx = results.size() - 1;
    if (!ref.finest_variant.empty()) {
      idx = results.size();
      for (size_t i = 0; i < results.size() && idx == results.size(); ++i) {
        bool all = true;
        for (const auto& [k, want] : ref.finest_variant) {
          bool hit = false;
          for (const auto& [key, val] : results[i].settings)
            hit = hit || (key == k && same_value(val, want));
          all = all && hit;
        }
        if (all) idx = i;
      }
      if (idx == results.size())
        problem = "no variant matches --finest " + describe(ref.finest_variant);
    }
    if (idx < results.size()) {
      results[idx].is_reference = true;
      if (results[idx].ok)
        base = &results[idx];
      else
        problem = "the reference variant (" + describe(results[idx].settings) +
                  ") failed: " + results[idx].message;
    }
  }
  for (auto& r : results) {
    r.max_error = kNaN;
    r.reference.clear();
    r.error.clear();
    if (!r.ok) continue;
    double worst = 0;
    bool have_all = true;
    for (const auto& m : metrics) {
      double rv = kNaN;
      if (ref.finest) {
        if (base) rv = base->metric.at(m);
      } else {
        rv = ref.values.at(m);
      }
      r.reference[m] = rv;
      const double e = std::fabs(r.metric.at(m) - rv) / std::fabs(rv);  // NaN when rv is 0 or NaN
      r.error[m] = e;
      if (std::isfinite(e))
        worst = std::max(worst, e);
      else
        have_all = false;
    }
    r.max_error = have_all ? worst : kNaN;
  }
  std::vector<CostPoint> pts;
  for (const auto& r : results) pts.push_back({r.wall_s, r.max_error, r.ok && !r.is_reference});
  const auto front = pareto_front(pts);
  for (size_t i = 0; i < results.size(); ++i) results[i].on_front = front[i];
  return problem;
}

void write_csv(const std::string& path, const std::vector<VariantResult>& results,
               const std::vector<std::string>& keys, const std::vector<std::string>& metrics) {
  std::ofstream f(path);
  f << "variant";
  for (const auto& k : keys) f << "," << csv_field(k);
  f << ",status,wall_s";
  for (const auto& m : metrics) f << "," << m << "," << m << "_reference," << m << "_rel_error";
  f << ",max_rel_error,on_front,is_reference,run_dir,message\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    f << variant_name(i);
    for (const auto& [k, v] : r.settings) f << "," << csv_field(v);
    f << "," << (r.ok ? "ok" : "failed") << "," << num(r.wall_s);
    for (const auto& m : metrics) {
      auto get = [&](const std::map<std::string, double>& mp) {
        return mp.count(m) ? num(mp.at(m)) : std::string();
      };
      f << "," << get(r.metric) << "," << get(r.reference) << "," << get(r.error);
    }
    f << "," << num(r.max_error) << "," << (r.on_front ? 1 : 0) << "," << (r.is_reference ? 1 : 0)
      << "," << csv_field(r.dir) << "," << csv_field(r.message) << "\n";
  }
}

void write_markdown(const std::string& path, const std::string& scene,
                    const std::vector<VariantResult>& results, const std::vector<std::string>& keys,
                    const std::vector<std::string>& metrics, const std::string& reference_text) {
  std::ofstream f(path);
  f << "Study of `" << scene << "`; errors are |m − ref| / |ref| against " << reference_text
    << "; ★ marks the Pareto front (no other variant is both faster and more accurate).\n\n";
  f << "| variant";
  for (const auto& k : keys) f << " | `" << k << "`";
  for (const auto& m : metrics) f << " | " << m << " | error";
  f << " | wall (s) | front |\n|---";
  for (size_t i = 0; i < keys.size() + 2 * metrics.size() + 2; ++i) f << "|---";
  f << "|\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    f << "| " << i;
    for (const auto& [k, v] : r.settings) f << " | " << md_cell(v);
    for (const auto& m : metrics) {
      if (!r.ok) {
        f << " | - | -";
        continue;
      }
      f << " | " << short_num(r.metric.at(m), 7) << " | "
        << (r.is_reference ? std::string("reference") : short_num(r.error.at(m), 3));
    }
    f << " | " << (r.ok ? short_num(r.wall_s, 3) : "-") << " | "
      << (r.ok ? (r.on_front ? "★" : "") : "failed: " + md_cell(r.message)) << " |\n";
  }
}

}  // namespace coflux::launch
