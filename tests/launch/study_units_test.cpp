// coflux study without runs: the variant expansion, the Pareto front, the references and the
// errors, on made-up results whose answers are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "launch/pareto.hpp"
#include "launch/study.hpp"
#include "launch/study_variants.hpp"

using namespace coflux::launch;

TEST(StudyVariants, ParsesValuesWithListsAndQuotes) {
  const auto v = parse_vary("domain.cells=[5,5,50],[10, 10, 100]");
  EXPECT_EQ(v.key, "domain.cells");
  ASSERT_EQ(v.values.size(), 2u);
  EXPECT_EQ(v.values[0], "[5,5,50]");
  EXPECT_EQ(v.values[1], "[10, 10, 100]");
  const auto s = parse_vary("contacts.model=\"a,b\",nscd");
  ASSERT_EQ(s.values.size(), 2u);
  EXPECT_EQ(s.values[0], "\"a,b\"");
  EXPECT_EQ(s.values[1], "nscd");
  EXPECT_EQ(parse_vary("dem.substeps=10").values.size(), 1u);
}

TEST(StudyVariants, RefusesMalformedVary) {
  for (const char* bad : {"dem.substeps", "=1,2", "dem.substeps=", "dem.substeps=1,,2",
                          "dem.substeps=1,", "domain.cells=[5,5", "a=]1", "a=\"x"})
    EXPECT_THROW(parse_vary(bad), std::invalid_argument) << bad;
}

TEST(StudyVariants, ExpandsTheCartesianProductFirstVaryOutermost) {
  const auto vs = expand_variants({{"a", {"1", "2", "3"}}, {"b", {"x", "y"}}});
  ASSERT_EQ(vs.size(), 6u);
  const std::vector<std::pair<std::string, std::string>> want[] = {
      {{"a", "1"}, {"b", "x"}}, {{"a", "1"}, {"b", "y"}}, {{"a", "2"}, {"b", "x"}},
      {{"a", "2"}, {"b", "y"}}, {{"a", "3"}, {"b", "x"}}, {{"a", "3"}, {"b", "y"}}};
  for (size_t i = 0; i < vs.size(); ++i) EXPECT_EQ(vs[i], want[i]) << i;
  EXPECT_EQ(describe(vs[3]), "a=2 b=y");
  EXPECT_EQ(expand_variants({{"a", {"1"}}, {"b", {"x"}}, {"c", {"p", "q"}}}).size(), 2u);
  EXPECT_THROW(expand_variants({{"a", {"1"}}, {"a", {"2"}}}), std::invalid_argument);
}

TEST(Pareto, FrontOfAHandDrawnSet) {
  // cost, error:   A(1, 0.5) B(2, 0.1) C(3, 0.2) D(4, 0.01) E(2, 0.1) F(0.5, 0.9) G(1, 0.6)
  // C is beaten by B (cheaper and better), G by A (same cost, worse); B and E are equal: both on.
  const std::vector<CostPoint> p{{1, 0.5}, {2, 0.1},   {3, 0.2}, {4, 0.01},
                                 {2, 0.1}, {0.5, 0.9}, {1, 0.6}};
  const std::vector<bool> want{true, true, false, true, true, true, false};
  EXPECT_EQ(pareto_front(p), want);
}

TEST(Pareto, ErrorsEqualToRoundOffAreTies) {
  // B is slower and better only in the 8th digit: A beats it. C is better by 1%: it stays on.
  const std::vector<CostPoint> p{{0.6, 1.6278211e-3}, {1.0, 1.6278210e-3}, {1.1, 1.61e-3}};
  EXPECT_EQ(pareto_front(p), (std::vector<bool>{true, false, true}));
  // With no tolerance B's gain counts.
  EXPECT_EQ(pareto_front(p, 0.0), (std::vector<bool>{true, true, true}));
}

TEST(Pareto, InvalidAndNonFinitePointsTakeNoPart) {
  // The invalid point would dominate everything; the NaN one must not.
  const std::vector<CostPoint> p{{1, 0.5}, {0.1, 0.0, false}, {2, NAN}, {3, 0.1}, {0.5, INFINITY}};
  const std::vector<bool> want{true, false, false, true, false};
  EXPECT_EQ(pareto_front(p), want);
  EXPECT_TRUE(pareto_front({}).empty());
  EXPECT_EQ(pareto_front({{5, 5}}), std::vector<bool>{true});
}

TEST(StudyReference, ParsesAndChecks) {
  std::vector<std::string> metrics;
  const auto r = parse_reference({"terminal_velocity=0.261"}, {}, metrics);
  EXPECT_FALSE(r.finest);
  EXPECT_DOUBLE_EQ(r.values.at("terminal_velocity"), 0.261);
  EXPECT_EQ(metrics, std::vector<std::string>{"terminal_velocity"});

  std::vector<std::string> m2{"kinetic_energy"};
  EXPECT_THROW(parse_reference({"terminal_velocity=0.261"}, {}, m2), std::invalid_argument);
  std::vector<std::string> none;
  EXPECT_THROW(parse_reference({"finest"}, {}, none), std::invalid_argument);  // no metric
  std::vector<std::string> m3{"x"};
  EXPECT_THROW(parse_reference({"x=0"}, {}, m3), std::invalid_argument);
  EXPECT_THROW(parse_reference({"x=abc"}, {}, m3), std::invalid_argument);
  EXPECT_THROW(parse_reference({}, {}, m3), std::invalid_argument);
  EXPECT_THROW(parse_reference({"x=1"}, {"a=1"}, m3), std::invalid_argument);
  const auto f = parse_reference({"finest"}, {"dem.substeps=20"}, m3);
  EXPECT_TRUE(f.finest);
  ASSERT_EQ(f.finest_variant.size(), 1u);
  EXPECT_EQ(f.finest_variant[0].second, "20");
}

namespace {
VariantResult ok(Variant v, double wall, double m) {
  VariantResult r;
  r.settings = std::move(v);
  r.ok = true;
  r.wall_s = wall;
  r.metric["m"] = m;
  return r;
}
}  // namespace

TEST(StudyErrors, AgainstAValue) {
  std::vector<VariantResult> rs{ok({{"k", "1"}}, 1.0, 0.9), ok({{"k", "2"}}, 2.0, 1.05),
                                ok({{"k", "4"}}, 4.0, 0.99)};
  rs.push_back(VariantResult{});  // a failed one
  rs.back().settings = {{"k", "8"}};
  rs.back().message = "boom";
  Reference ref;
  ref.values["m"] = 1.0;
  EXPECT_EQ(evaluate(rs, {"m"}, ref), "");
  EXPECT_NEAR(rs[0].error.at("m"), 0.1, 1e-15);
  EXPECT_NEAR(rs[1].error.at("m"), 0.05, 1e-15);
  EXPECT_NEAR(rs[2].error.at("m"), 0.01, 1e-15);
  EXPECT_TRUE(std::isnan(rs[3].max_error));
  EXPECT_TRUE(rs[0].on_front && rs[1].on_front && rs[2].on_front);
  EXPECT_FALSE(rs[3].on_front);
  for (const auto& r : rs) EXPECT_FALSE(r.is_reference);
}

TEST(StudyErrors, AgainstTheFinestVariant) {
  auto make = [] {
    return std::vector<VariantResult>{ok({{"dt", "1e-3"}, {"n", "1"}}, 1.0, 2.0),
                                      ok({{"dt", "1e-4"}, {"n", "1"}}, 9.0, 2.2),
                                      ok({{"dt", "1e-3"}, {"n", "2"}}, 3.0, 2.1)};
  };
  Reference ref;
  ref.finest = true;
  // Default: the last variant.
  auto rs = make();
  EXPECT_EQ(evaluate(rs, {"m"}, ref), "");
  EXPECT_TRUE(rs[2].is_reference);
  EXPECT_NEAR(rs[0].error.at("m"), 0.1 / 2.1, 1e-15);
  EXPECT_NEAR(rs[1].error.at("m"), 0.1 / 2.1, 1e-15);
  EXPECT_EQ(rs[2].error.at("m"), 0.0);
  EXPECT_FALSE(rs[2].on_front);  // the reference takes no part
  EXPECT_TRUE(rs[0].on_front);
  EXPECT_FALSE(rs[1].on_front);  // as good as variant 0, and slower
  // Named, with another spelling of the same number.
  ref.finest_variant = {{"dt", "0.0001"}};
  rs = make();
  EXPECT_EQ(evaluate(rs, {"m"}, ref), "");
  EXPECT_TRUE(rs[1].is_reference);
  EXPECT_NEAR(rs[0].error.at("m"), 0.2 / 2.2, 1e-15);
  EXPECT_NEAR(rs[2].error.at("m"), 0.1 / 2.2, 1e-15);
  // A reference that failed, or matches nothing, is reported, and no error is made up.
  rs = make();
  rs[1].ok = false;
  rs[1].message = "diverged";
  EXPECT_NE(evaluate(rs, {"m"}, ref).find("diverged"), std::string::npos);
  EXPECT_TRUE(std::isnan(rs[0].max_error));
  ref.finest_variant = {{"dt", "5e-4"}};
  rs = make();
  EXPECT_NE(evaluate(rs, {"m"}, ref).find("no variant matches"), std::string::npos);
}

TEST(StudyErrors, WorstMetricSetsTheFront) {
  auto a = ok({{"k", "1"}}, 1.0, 1.1), b = ok({{"k", "2"}}, 2.0, 1.01);
  a.metric["q"] = 1.0;  // exact
  b.metric["q"] = 1.3;  // 30% off: b is now worse than a on its worst metric
  std::vector<VariantResult> rs{a, b};
  Reference ref;
  ref.values = {{"m", 1.0}, {"q", 1.0}};
  EXPECT_EQ(evaluate(rs, {"m", "q"}, ref), "");
  EXPECT_NEAR(rs[0].max_error, 0.1, 1e-15);
  EXPECT_NEAR(rs[1].max_error, 0.3, 1e-15);
  EXPECT_TRUE(rs[0].on_front);
  EXPECT_FALSE(rs[1].on_front);
}

TEST(StudyTables, CsvQuotesListValues) {
  auto r = ok({{"domain.cells", "[5,5,50]"}}, 1.5, 0.25);
  Reference ref;
  ref.values["m"] = 0.5;
  std::vector<VariantResult> rs{r};
  evaluate(rs, {"m"}, ref);
  const auto path = std::filesystem::temp_directory_path() / "coflux-study-units.csv";
  write_csv(path.string(), rs, {"domain.cells"}, {"m"});
  std::ifstream f(path);
  std::string header, row;
  std::getline(f, header);
  std::getline(f, row);
  EXPECT_EQ(header,
            "variant,domain.cells,status,wall_s,m,m_reference,m_rel_error,max_rel_error,on_front,"
            "is_reference,run_dir,message");
  EXPECT_EQ(row, "variant_00,\"[5,5,50]\",ok,1.5,0.25,0.5,0.5,0.5,1,0,,");
  std::filesystem::remove(path);
}

// A scene with an inlet table reports its metrics per plateau; the study takes the last plateau's
// (the fluidized one, which output.average_from moves), and a plain number as it is.
TEST(StudyRead, TakesTheLastPlateauOfAPerPlateauMetric) {
  const auto dir = std::filesystem::temp_directory_path() / "coflux-study-read-plateaus";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "summary.json");
    f << R"({"status": "ok", "wall_s": {"total": 12.5}, "metrics": {
      "pressure_drop": [{"velocity": 0.0, "branch": "fluidization", "pressure_drop": 537.9},
                        {"velocity": 0.05, "branch": "fluidization", "pressure_drop": 858.97}],
      "particle_count": 20100}})";
  }
  const auto r = read_variant({{"dem.porosity_model", "kernel"}}, dir.string(),
                              {"pressure_drop", "particle_count"}, 0);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_DOUBLE_EQ(r.metric.at("pressure_drop"), 858.97);
  EXPECT_DOUBLE_EQ(r.metric.at("particle_count"), 20100.0);
  EXPECT_DOUBLE_EQ(r.wall_s, 12.5);
  // A list that is not of plateaus is no figure of merit.
  {
    std::ofstream f(dir / "summary.json");
    f << R"({"status": "ok", "wall_s": {"total": 1}, "metrics": {"pressure_drop": [1.0, 2.0]}})";
  }
  const auto bad = read_variant({}, dir.string(), {"pressure_drop"}, 0);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("no number metrics.pressure_drop"), std::string::npos) << bad.message;
  std::filesystem::remove_all(dir);
}
