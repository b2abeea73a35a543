// The schema of identify specs (identify/identify_spec_schema.h): every shipped spec passes it,
// its documented defaults are the parser's, and a bad value is reported from the declaration.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "identify/identify_spec.h"
#include "identify/identify_spec_schema.h"
#include "tests/temp_cleanup.h"

namespace adaptune {
namespace {

namespace fs = std::filesystem;

TEST(IdentifySchema, AcceptsEveryShippedIdentifySpec) {
  int checked = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(ADAPTUNE_SOURCE_DIR) + "/data/examples")) {
    if (entry.path().extension() != ".yaml") continue;
    const Field root = LoadYamlFile(entry.path().string(), {});
    if (!root.IsMap() || !root["runs"].IsDefined()) continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(schema::Validate(root, IdentifySpecSchema().root));
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

class IdentifySchemaSpec : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_cleanup::RemoveWhenTestEnds(fs::temp_directory_path() /
                                            ("adaptune_id_schema_" + std::to_string(::getpid())));
    fs::create_directories(dir_);
    std::ofstream csv(dir_ / "log.csv");
    csv << "t,r,F,phi,M\n";
    for (int k = 0; k < 50; ++k) csv << 0.001 * k << "," << k << ",1," << k << ",1\n";
  }
  IdentifySpec Parse(const std::string& extra) {
    std::ofstream(dir_ / "spec.yaml")
        << "method: idim\nmodel: rt_robot\nruns: [{file: log.csv}]\n"
           "channels: {axes: [{position: r, force: F}, {position: phi, force: M}]}\n"
        << extra;
    return LoadIdentifySpec((dir_ / "spec.yaml").string());
  }
  fs::path dir_;
};

double Default(const schema::Section& s, const std::string& key) {
  return std::stod(s.Find(key)->default_text);
}

// The parser's literal defaults against the ones the reference documents.
TEST_F(IdentifySchemaSpec, DocumentedDefaultsAreTheParsersDefaults) {
  const IdentifySpec s = Parse("");
  const IdentifySchema& sc = IdentifySpecSchema();
  EXPECT_EQ(Default(sc.idim, "max_iterations"), s.idim.max_iterations);
  EXPECT_EQ(Default(sc.idim, "rank_tolerance"), s.idim.rank_tolerance);
  EXPECT_EQ(Default(sc.idim, "loss_scale"), s.idim.loss_scale);
  EXPECT_EQ(Default(sc.residual_analysis, "max_lags"), s.idim.residual_analysis.max_lags);
  EXPECT_EQ(Default(sc.residual_analysis, "confidence"), s.idim.residual_analysis.confidence);
  EXPECT_EQ(Default(sc.lowpass, "order"), s.preprocess.lowpass_order);
  EXPECT_EQ(Default(sc.lowpass, "cutoff_normalised"), s.preprocess.lowpass_cutoff_normalised);
  EXPECT_EQ(Default(sc.preprocessing, "decimate"), s.preprocess.decimation);
  EXPECT_EQ(sc.idim.Find("covariance")->default_text, "hac");
  EXPECT_EQ(s.idim.covariance, SigmaCovariance::kHac);
}

TEST_F(IdentifySchemaSpec, BadValuesAreReportedFromTheDeclaration) {
  auto error = [&](const std::string& extra) {
    try {
      Parse(extra);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("idim: {max_iterations: 0}\n").find("idim.max_iterations = 0; expected >= 1"),
            std::string::npos);
  EXPECT_NE(error("preprocessing: {decimate: 2.5}\n")
                .find("preprocessing.decimate = 2.5; expected a whole number"),
            std::string::npos);
  EXPECT_NE(error("idim: {residual_analysis: {confidence: 1}}\n")
                .find("idim.residual_analysis.confidence = 1; expected within (0, 1)"),
            std::string::npos);
  const std::string typo = error("preprocesing: {}\n");
  EXPECT_NE(typo.find("spec.yaml:5:1: unknown field preprocesing"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean preprocessing?"), std::string::npos) << typo;
}

}  // namespace
}  // namespace adaptune
