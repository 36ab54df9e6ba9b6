#pragma once
// `coflux study SCENE --vary KEY=V1,V2,... [--vary ...] --metric NAME --reference ...`: what
// accuracy costs in time. Runs every variant (study_variants.hpp) as a real `coflux run` into
// OUT/variant_NN/, one after the other (a study measures wall time: runs side by side would share
// the cores), reads each summary.json, takes the relative error of each figure of merit against
// the reference, and writes OUT/study.csv, OUT/study.md and OUT/study.png (error against wall time,
// the Pareto front marked; drawn by launch/plot/study_plot.py).
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "launch/study_variants.hpp"

namespace coflux::launch {

struct StudyRequest {
  std::string scene_file;
  std::vector<std::string> varies;      // --vary KEY=V1,V2,...
  std::vector<std::string> overrides;   // --set key=value, for every variant
  std::vector<std::string> metrics;     // --metric NAME (summary.json metrics.NAME)
  std::vector<std::string> references;  // --reference finest | NAME=VALUE
  std::vector<std::string> finest;      // --finest KEY=V: the reference variant
  std::string out_dir;                  // empty: runs/study-<scene file stem>-<date>-<time>
  std::string dds_config;
  std::string bin_dir;  // where the coflux launcher is
  bool no_plot = false;
};

// What the errors are measured against: the finest variant, or a value per metric.
struct Reference {
  bool finest = false;
  Variant finest_variant;  // empty: the last variant
  std::map<std::string, double> values;
};

// Parses --reference and --finest; fills `metrics` from NAME=VALUE references when none was named.
// Throws std::invalid_argument with a message for the user.
Reference parse_reference(const std::vector<std::string>& references,
                          const std::vector<std::string>& finest,
                          std::vector<std::string>& metrics);

struct VariantResult {
  Variant settings;
  std::string dir;
  bool ok = false;
  std::string message;  // why it failed
  double wall_s = 0.0;  // summary.json wall_s.total
  std::map<std::string, double> metric;
  // Filled by evaluate():
  std::map<std::string, double> reference, error;
  double max_error = 0.0;  // the worst of its metrics: the error the front is drawn on
  bool is_reference = false;
  bool on_front = false;
};

// Reads a finished variant's summary.json (missing or status error: failed, with its error).
VariantResult read_variant(const Variant& v, const std::string& dir,
                           const std::vector<std::string>& metrics, int launcher_exit_code);

// The relative error |m - ref| / |ref| of every metric of every variant that ran, the reference
// variant's flag and the Pareto front (wall s against max_error; the reference variant, whose
// error is zero by definition, takes no part). Returns "" or why no error could be computed (the
// reference variant failed, or was not found).
std::string evaluate(std::vector<VariantResult>& results, const std::vector<std::string>& metrics,
                     const Reference& ref);

void write_csv(const std::string& path, const std::vector<VariantResult>& results,
               const std::vector<std::string>& keys, const std::vector<std::string>& metrics);
void write_markdown(const std::string& path, const std::string& scene,
                    const std::vector<VariantResult>& results, const std::vector<std::string>& keys,
                    const std::vector<std::string>& metrics, const std::string& reference_text);

// 0: every variant ran and the tables and plot were written; 1: some variant failed or no error
// could be computed (the tables are written all the same); 2: a bad request.
int run_study(const StudyRequest& req);

}  // namespace coflux::launch
