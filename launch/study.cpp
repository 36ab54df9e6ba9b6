// coflux study's run loop: every variant as a real `coflux run`, one after the other, Ctrl-C
// passed on to the run in progress, then the errors, the tables, the plot and a summary on the
// terminal.
#include "launch/study.hpp"

#include <signal.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "launch/python_helper.hpp"
#include "launch/study_format.hpp"
#include "runtime/child_process.hpp"

namespace coflux::launch {

namespace fs = std::filesystem;
using study_detail::short_num;
using study_detail::variant_name;

namespace {

volatile sig_atomic_t g_study_interrupts = 0;
void on_study_interrupt(int) { g_study_interrupts = g_study_interrupts + 1; }

std::string default_study_dir(const std::string& scene_file) {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/study-" + fs::path(scene_file).stem().string() + "-" + buf;
}

}  // namespace

int run_study(const StudyRequest& req) {
  std::vector<Vary> varies;
  std::vector<Variant> variants;
  Reference ref;
  std::vector<std::string> metrics = req.metrics;
  std::vector<std::string> keys;
  try {
    if (req.varies.empty()) throw std::invalid_argument("give at least one --vary KEY=V1,V2,...");
    for (const auto& v : req.varies) varies.push_back(parse_vary(v));
    variants = expand_variants(varies);
    ref = parse_reference(req.references, req.finest, metrics);
    for (const auto& v : varies) keys.push_back(v.key);
  } catch (const std::exception& e) {
    std::cerr << "coflux study: " << e.what() << "\n";
    return 2;
  }
  const std::string out = req.out_dir.empty() ? default_study_dir(req.scene_file) : req.out_dir;
  fs::create_directories(out);
  const std::string self = (fs::path(req.bin_dir) / "coflux").string();

  struct sigaction sa = {};
  struct sigaction old_int = {};
  struct sigaction old_term = {};
  sa.sa_handler = on_study_interrupt;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  std::cerr << "coflux study: " << variants.size() << " variants of " << req.scene_file << " into "
            << out << "\n";
  std::vector<VariantResult> results;
  for (size_t i = 0; i < variants.size(); ++i) {
    const std::string dir = (fs::path(out) / variant_name(i)).string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::cerr << "  [" << i + 1 << "/" << variants.size() << "] " << variant_name(i) << "  "
              << describe(variants[i]) << "\n";
    std::vector<std::string> argv{self, "run", req.scene_file, "--out", dir, "--quiet"};
    for (const auto& o : req.overrides) argv.insert(argv.end(), {"--set", o});
    for (const auto& [k, v] : variants[i]) argv.insert(argv.end(), {"--set", k + "=" + v});
    if (!req.dds_config.empty()) argv.insert(argv.end(), {"--dds-config", req.dds_config});
    runtime::SpawnOptions o;
    o.stdout_file = dir + "/launcher.out";
    o.stderr_file = "=stdout";
    int code = -1;
    {
      runtime::ChildProcess run(argv, o);
      int forwarded = 0;
      for (;;) {
        if (auto c = run.wait_for(std::chrono::milliseconds(200))) {
          code = *c;
          break;
        }
        // The run is in its own process group: Ctrl-C reaches it only through here (its launcher
        // then stops the nodes cleanly; a second Ctrl-C makes it kill them).
        if (g_study_interrupts > forwarded) run.signal(SIGINT), forwarded = g_study_interrupts;
      }
    }
    results.push_back(read_variant(variants[i], dir, metrics, code));
    const auto& r = results.back();
    if (r.ok) {
      std::string ms;
      for (const auto& m : metrics) ms += "  " + m + " = " + short_num(r.metric.at(m));
      std::cerr << "      ok in " << short_num(r.wall_s) << " s" << ms << "\n";
    } else {
      std::cerr << "      failed: " << r.message << "\n";
    }
    if (g_study_interrupts) {
      std::cerr << "coflux study: interrupted after " << results.size() << " of " << variants.size()
                << " variants; writing what ran\n";
      break;
    }
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);

  const std::string problem = evaluate(results, metrics, ref);
  std::string ref_text;
  if (ref.finest) {
    ref_text = "the finest variant";
    for (const auto& r : results)
      if (r.is_reference) ref_text += " (" + describe(r.settings) + ")";
  } else {
    for (const auto& [k, v] : ref.values)
      ref_text += (ref_text.empty() ? "" : ", ") + k + " = " + short_num(v, 8);
  }
  write_csv(out + "/study.csv", results, keys, metrics);
  write_markdown(out + "/study.md", fs::path(req.scene_file).filename().string(), results, keys,
                 metrics, ref_text);
  std::cerr << "coflux study: errors against " << ref_text << "\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    std::cerr << "  " << variant_name(i) << "  " << describe(r.settings) << "  "
              << (r.ok
                      ? "wall " + short_num(r.wall_s) + " s  error " +
                            (r.is_reference ? std::string("(reference)") : short_num(r.max_error)) +
                            (r.on_front ? "  on the front" : "")
                      : std::string("failed"))
              << "\n";
  }
  if (!problem.empty()) std::cerr << "coflux study: " << problem << "\n";
  int plot_code = 0;
  if (!req.no_plot) {
    plot_code =
        run_python(plot_script("study_plot.py"), {out + "/study.csv", out + "/study.png", "--title",
                                                  fs::path(req.scene_file).stem().string()});
    if (plot_code != 0) std::cerr << "coflux study: the plot failed (exit " << plot_code << ")\n";
  }
  std::cerr << "coflux study: " << out << "/study.csv, " << out << "/study.md"
            << (req.no_plot || plot_code != 0 ? "" : ", " + out + "/study.png") << "\n";
  bool all_ok = results.size() == variants.size();
  for (const auto& r : results) all_ok = all_ok && r.ok;
  return all_ok && problem.empty() && plot_code == 0 ? 0 : 1;
}

}  // namespace coflux::launch
