// Enum name tables (core/enum_names.hpp): every table round-trips, its names are distinct, and a
// bad name throws one InputError line that names the field, the value and every valid name.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/controller.hpp"
#include "core/enum_names.hpp"
#include "core/integrator.hpp"
#include "core/reaching_law.hpp"
#include "core/reference.hpp"
#include "core/surface.hpp"
#include "tuner/problem.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

template <class E>
void ExpectTableRoundTrips(std::size_t expected_size) {
  const auto table = EnumNames(E{});
  EXPECT_EQ(table.size(), expected_size);
  std::set<std::string> names;
  std::set<int> values;
  for (const auto& n : table) {
    EXPECT_EQ(ToString(n.value), n.name);
    EXPECT_EQ(FromString<E>(n.name, "field"), n.value);
    names.insert(std::string(n.name));
    values.insert(static_cast<int>(n.value));
  }
  EXPECT_EQ(names.size(), table.size()) << "duplicate name";
  EXPECT_EQ(values.size(), table.size()) << "duplicate value";
  // Enumerators are 0..N-1 (no explicit values), so a table of N distinct values covers them all.
  EXPECT_EQ(*values.begin(), 0);
  EXPECT_EQ(*values.rbegin(), static_cast<int>(table.size()) - 1);
}

TEST(CoreEnumNames, EveryTableRoundTrips) {
  ExpectTableRoundTrips<SurfaceKind>(2);
  ExpectTableRoundTrips<ReachingKind>(2);
  ExpectTableRoundTrips<ModelKind>(2);
  ExpectTableRoundTrips<ReferenceFilter>(3);
  ExpectTableRoundTrips<PaperController>(5);
  ExpectTableRoundTrips<IntegratorKind>(2);
  ExpectTableRoundTrips<ReferenceKind>(7);
  ExpectTableRoundTrips<StageTermination>(5);
}

TEST(CoreEnumNames, NamesAreTheFileAndCommandLineSpellings) {
  EXPECT_EQ(ToString(SurfaceKind::kNftsm), "nftsm");
  EXPECT_EQ(ToString(ReachingKind::kSecondPower), "second_power");
  EXPECT_EQ(ToString(ReferenceFilter::kAtd), "atd");
  EXPECT_EQ(ToString(PaperController::kRbfdospnftsm), "RBFDOSPNFTSM");
  EXPECT_EQ(ToString(IntegratorKind::kDopri5), "dopri5");
  EXPECT_EQ(ToString(ReferenceKind::kPaperEq58), "paper-eq58");
  EXPECT_EQ(ToString(StageTermination::kNoFeasible), "no-feasible");
  EXPECT_EQ(EnumNameList<ReferenceFilter>(), "none, fd, atd");
}

TEST(CoreEnumNames, BadNameNamesFieldValueAndChoices) {
  try {
    FromString<IntegratorKind>("euler", "integrator");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "integrator = \"euler\" is not one of: rk4, dopri5");
  }
  // Case matters unless asked otherwise; the message shows the value as given.
  EXPECT_THROW(FromString<IntegratorKind>("RK4", "integrator"), InputError);
  EXPECT_EQ(FromString<IntegratorKind>("RK4", "integrator", true), IntegratorKind::kRk4);
  EXPECT_EQ(PaperControllerFromString("rbfDOspnftsm"), PaperController::kRbfdospnftsm);
  try {
    PaperControllerFromString("Pid");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "controller = \"Pid\" is not one of: NTSM, NFTSM, SPNFTSM, RBFSPNFTSM, "
                 "RBFDOSPNFTSM");
  }
  EXPECT_THAT([] { ReferenceFilterFromString("kalman"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("reference_filter = \"kalman\" is not one of: none, fd, atd")));
  EXPECT_THAT([] { ReferenceKindFromString("square"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("reference.type = \"square\" is not one of: constant, paper-eq58, "
                            "step, ramp, sine, table")));
}

TEST(CoreEnumNames, PaperControllersInTableOrder) {
  const auto& all = AllPaperControllers();
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all.front(), PaperController::kNtsm);
  EXPECT_EQ(all.back(), PaperController::kRbfdospnftsm);
}

}  // namespace
}  // namespace smctune
