// The reference-data bank (tests/reference/, CONTRIBUTING.md "Reference data"): each case's
// packing, run on the scalar loop and on every instruction set of the vectorised kernels the
// processor has, matches its file within the tolerance the file states; and the comparison finds
// what differs, the files read back bit for bit and a run writes the same bytes twice.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pendular/liquid/pair_model.hpp"
#include "reference_data.hpp"
#include "simd_test_support.hpp"

namespace pendular::reference {
namespace {

using nlohmann::json;

std::filesystem::path file_of(const ReferenceCase& c) {
  return std::filesystem::path{PENDULAR_SOURCE_DIR} / "tests" / "reference" / (c.name + ".json");
}

void expect_run_matches_its_file(std::string_view name) {
  const ReferenceCase& c = reference_case(name);
  std::ifstream in(file_of(c));
  ASSERT_TRUE(in) << file_of(c) << " is missing: scripts/regenerate-reference-data.sh writes it";
  const json expected = json::parse(in);
  for (const DryContactSimd simd :
       {DryContactSimd::none, DryContactSimd::avx2, DryContactSimd::avx512}) {
    if (testing::processor_simd() < simd) continue;
    const std::optional<std::string> problem = mismatch(expected, run_reference_case(c, simd));
    const char* path = simd == DryContactSimd::none   ? "the scalar loop"
                       : simd == DryContactSimd::avx2 ? "the AVX2 kernels"
                                                      : "the AVX-512 kernels";
    if (problem) ADD_FAILURE() << file_of(c).string() << ", run on " << path << ":\n" << *problem;
  }
}

TEST(ReferenceData, Dry) {
  expect_run_matches_its_file("dry");
}
TEST(ReferenceData, Easo) {
  expect_run_matches_its_file("easo");
}
TEST(ReferenceData, Washino) {
  expect_run_matches_its_file("washino");
}
TEST(ReferenceData, DavisOg) {
  expect_run_matches_its_file("davis-og");
}
TEST(ReferenceData, DavisPgt) {
  expect_run_matches_its_file("davis-pgt");
}
TEST(ReferenceData, DavisPgtWashinoRabinovich) {
  expect_run_matches_its_file("davis-pgt-washino-rabinovich");
}
TEST(ReferenceData, DavisOgEasoWillettTangential) {
  expect_run_matches_its_file("davis-og-easo-willett-tangential");
}

TEST(ReferenceDataFormat, EveryPresetHasACase) {
  for (const std::string_view preset : pair_model_names()) {
    EXPECT_NO_THROW((void)reference_case(preset)) << preset;
  }
}

// The files' text is a fixed point: parsed and written again it is the same, so every real reads
// back bit for bit, and a comparison with no tolerance at all passes.
TEST(ReferenceDataFormat, FilesReadBackBitForBit) {
  for (const ReferenceCase& c : reference_cases()) {
    const Document d = run_reference_case(c);
    const std::string text = format_document(d);
    EXPECT_EQ(format_document(Document::parse(text)), text) << c.name;
    json exact = json::parse(text);
    exact["tolerance"]["relative"] = 0.0;
    for (auto& [field, floor] : exact["tolerance"]["absolute"].items()) floor = 0.0;
    EXPECT_EQ(mismatch(exact, d), std::nullopt) << c.name;
  }
}

TEST(ReferenceDataFormat, TwoRunsWriteTheSameBytes) {
  for (const char* name : {"easo", "davis-pgt"}) {
    EXPECT_EQ(format_document(run_reference_case(reference_case(name))),
              format_document(run_reference_case(reference_case(name))))
        << name;
  }
}

class ReferenceDataCheck : public ::testing::Test {
 protected:
  const Document run = run_reference_case(reference_case("washino"));
  json file = json::parse(format_document(run));
  json& last = file["snapshots"][1];
};

TEST_F(ReferenceDataCheck, NamesTheWorstValueOutsideTheTolerance) {
  EXPECT_EQ(mismatch(file, run), std::nullopt);
  // Within the tolerance: 1e-13 relative.
  json& within = file["snapshots"][0]["particles"][3]["torque_n_m"][0];
  within = within.get<double>() * (1.0 + 1e-13);
  EXPECT_EQ(mismatch(file, run), std::nullopt);
  json& force = last["particles"][17]["force_n"][2];
  force = force.get<double>() * (1.0 + 1e-9);
  json& spring = last["pairs"][4]["tangential_spring_m"][1];
  spring = spring.get<double>() + 1e-17;  // ten times the floor: a smaller excess than the force's
  const std::string report = mismatch(file, run).value_or("");
  EXPECT_NE(report.find("2 values outside the tolerance"), std::string::npos) << report;
  EXPECT_NE(report.find("the worst: after 100 steps: particle 17 force_n[2]: expected "),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("relative error 1e-09"), std::string::npos) << report;
}

TEST_F(ReferenceDataCheck, NamesPairsMissingOrWithOtherFlags) {
  const json removed = last["pairs"][2]["ids"];
  last["pairs"].erase(2);
  last["pairs"][5]["flags"].push_back("rebounded");
  const std::string report = mismatch(file, run).value_or("");
  EXPECT_NE(report.find("after 100 steps: pair " + removed.dump() +
                        " is in this run, not in "
                        "the file"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find(" flags: expected ["), std::string::npos) << report;
}

TEST_F(ReferenceDataCheck, RefusesAFileOfAnotherSetUp) {
  file["set_up"]["seed"] = 8;
  const std::string report = mismatch(file, run).value_or("");
  EXPECT_NE(report.find("the file's 'set_up' differs from the test's set-up"), std::string::npos)
      << report;
}

}  // namespace
}  // namespace pendular::reference
