// OptionTable: each option declared once, and the declarations, the factory's struct and the
// range check all derived from that one line.
#include "core/planning/option_table.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <optional>

#include "formulations/builtin.hpp"
#include "formulations/centralized_enum.hpp"
#include "formulations/centralized_trajectory.hpp"
#include "formulations/decoupled.hpp"
#include "formulations/independent.hpp"

namespace cti {
namespace {

enum class Shape { Round, Square };

struct Example {
  int rounds = 12;
  long long budget = 1'000;
  double tol = 1e-6;
  bool prune = true;
  Shape shape = Shape::Square;
  std::optional<int> protocol;  // none: "ideal"
  struct Inner {
    double step = 0.5;
  } inner;

  static const OptionTable<Example>& table() {
    static const auto t = OptionTable<Example>()
                              .integer("rounds", &Example::rounds, 1, 100, "rounds")
                              .integer("budget", &Example::budget, 0, 10'000, "budget")
                              .real("tol", &Example::tol, 1e-12, 1e-2, "tolerance")
                              .boolean("prune", &Example::prune, "prune")
                              .choice("shape", &Example::shape, {{"round", Shape::Round}, {"square", Shape::Square}}, "shape")
                              .choice<std::optional<int>>("protocol", &Example::protocol,
                                                          {{"ideal", std::nullopt}, {"one", 1}, {"two", 2}}, "protocol")
                              .custom(OptionDeclaration::real("step", 0.0, 0.0, 1.0, "nested step"),
                                      [](const Example& e) { return OptionValue(e.inner.step); },
                                      [](Example& e, const OptionValue& v) { e.inner.step = std::get<double>(v); });
    return t;
  }
};

TEST(OptionTable, DefaultsAreTheStructsOwn) {
  const std::vector<OptionDeclaration> d = Example::table().declarations();
  ASSERT_EQ(d.size(), 7u);
  EXPECT_EQ(d[0].name, "rounds");
  EXPECT_EQ(std::get<long long>(d[0].default_value), 12);
  EXPECT_EQ(d[0].min, 1.0);
  EXPECT_EQ(d[0].max, 100.0);
  EXPECT_EQ(std::get<long long>(d[1].default_value), 1'000);
  EXPECT_EQ(std::get<double>(d[2].default_value), 1e-6);
  EXPECT_EQ(std::get<bool>(d[3].default_value), true);
  EXPECT_EQ(std::get<std::string>(d[4].default_value), "square");
  EXPECT_EQ(d[4].choices, (std::vector<std::string>{"round", "square"}));
  EXPECT_EQ(std::get<std::string>(d[5].default_value), "ideal");
  EXPECT_EQ(std::get<double>(d[6].default_value), 0.5);
  for (const OptionDeclaration& o : d) {
    std::string why;
    EXPECT_TRUE(o.IsValid(&why)) << why;
  }
}

TEST(OptionTable, ValuesSetByNameReachTheirMembers) {
  OptionValues v(Example::table().declarations());
  v.set("rounds", "7");
  v.set("budget", "0");
  v.set("tol", "1e-9");
  v.set("prune", "false");
  v.set("shape", "round");
  v.set("protocol", "two");
  v.set("step", "0.25");
  const Example e = Example::table().from(v);
  EXPECT_EQ(e.rounds, 7);
  EXPECT_EQ(e.budget, 0);
  EXPECT_EQ(e.tol, 1e-9);
  EXPECT_FALSE(e.prune);
  EXPECT_EQ(e.shape, Shape::Round);
  EXPECT_EQ(e.protocol, std::optional<int>(2));
  EXPECT_EQ(e.inner.step, 0.25);
  // Back at the defaults: the struct's own.
  const Example d = Example::table().from(OptionValues(Example::table().declarations()));
  EXPECT_EQ(d.rounds, 12);
  EXPECT_EQ(d.protocol, std::nullopt);
  EXPECT_EQ(d.shape, Shape::Square);
}

TEST(OptionTable, IsValidNamesTheMemberOutsideItsDeclaredRange) {
  std::string why;
  EXPECT_TRUE(Example::table().IsValid(Example{}, &why)) << why;
  Example e;
  e.rounds = 101;
  EXPECT_FALSE(Example::table().IsValid(e, &why));
  EXPECT_NE(why.find("rounds = 101"), std::string::npos) << why;
  EXPECT_NE(why.find("[1, 100]"), std::string::npos) << why;
  e = Example{};
  e.inner.step = 1.5;
  EXPECT_FALSE(Example::table().IsValid(e, &why));
  EXPECT_NE(why.find("step = 1.5"), std::string::npos) << why;
  e = Example{};
  e.tol = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Example::table().IsValid(e, &why));
  EXPECT_NE(why.find("tol"), std::string::npos) << why;
}

TEST(OptionTable, AnOptionDeclaredTwiceIsAnError) {
  OptionTable<Example> t;
  t.integer("rounds", &Example::rounds, 1, 100, "rounds");
  EXPECT_THROW(t.integer("rounds", &Example::rounds, 1, 100, "again"), std::logic_error);
}

// The built-in formulations: the defaults of their option structs are valid, and each
// registry entry lists exactly its table's declarations.
TEST(OptionTable, EveryBuiltinFormulationsDefaultsAreValid) {
  const FormulationRegistry& reg = builtin_formulations();
  ASSERT_EQ(reg.entries().size(), 4u);
  std::string why;
  EXPECT_TRUE(DecoupledOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(CentralizedEnumOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(CentralizedTrajectoryOptions{}.IsValid(&why)) << why;
  EXPECT_EQ(reg.entry(DecoupledFormulation::kName).options.size(), DecoupledOptions::table().declarations().size());
  EXPECT_TRUE(reg.entry(IndependentFormulation::kName).options.empty());
  CentralizedTrajectoryOptions bad;
  bad.quadrature_points = 65;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("quadrature_points = 65"), std::string::npos) << why;
}

}  // namespace
}  // namespace cti
