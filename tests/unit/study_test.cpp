// The library layers as a program uses them: errors are data (kind, field, value, expected,
// file and line), the config layer places them by field, and every command meets the same
// error of a file first.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "mpctune/config/config.hpp"
#include "mpctune/core/error.hpp"
#include "mpctune/study/study.hpp"

namespace mpctune {
namespace {

const char* kShaft = R"(name: layer_test
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
)";

Error error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error(ErrorKind::kInvalidInput, "none");
}

TEST(Error, CarriesItsFieldValueAndExpectationAsData) {
  const Error e(ErrorKind::kInvalidInput, "plant.inertia", "-1", "a finite inertia > 0 [kg m^2]");
  EXPECT_EQ(e.field(), "plant.inertia");
  EXPECT_EQ(e.value(), "-1");
  EXPECT_EQ(e.expected(), "a finite inertia > 0 [kg m^2]");
  EXPECT_STREQ(e.what(), "plant.inertia: got -1; expected a finite inertia > 0 [kg m^2]");
  const Error placed = e.at("shift.yaml", 4);
  EXPECT_EQ(placed.file(), "shift.yaml");
  EXPECT_EQ(placed.line(), 4);
  EXPECT_EQ(placed.field(), "plant.inertia");
  EXPECT_STREQ(placed.what(), "shift.yaml:4: plant.inertia: got -1; expected a finite inertia > 0 [kg m^2]");
  EXPECT_STREQ(e.renamed("--inertia").what(), "--inertia: got -1; expected a finite inertia > 0 [kg m^2]");
  const Error whole = Error(ErrorKind::kInvalidInput, "cannot open the config file").at("x.yaml", 0);
  EXPECT_STREQ(whole.what(), "x.yaml: cannot open the config file");
  EXPECT_EQ(whole.field(), "");
}

TEST(Config, AnErrorOfCorePlacedAtItsKeyCarriesFileLineAndValue) {
  std::string text = kShaft;
  text.replace(text.find("inertia: 0.0192"), 15, "inertia: -0.0192");
  const Error e = error_of([&] { load_config("shaft.yaml", text); });
  EXPECT_EQ(e.kind(), ErrorKind::kInvalidInput);
  EXPECT_EQ(e.field(), "plant.inertia");
  EXPECT_EQ(e.value(), "-0.0192");
  EXPECT_EQ(e.file(), "shaft.yaml");
  EXPECT_EQ(e.line(), 3);
}

TEST(Config, AReaderErrorCarriesItsKeyAndLine) {
  const Error e = error_of([&] { load_config("shaft.yaml", std::string(kShaft) + "mpc: {prediction_horizon: 6, control_horizon: x}\n"); });
  EXPECT_EQ(e.field(), "mpc.control_horizon");
  EXPECT_EQ(e.value(), "'x'");
  EXPECT_EQ(e.line(), 11);
}

// The observer's range needs the discrete plant, so the study finds it; locate() places it by
// the error's field, never by its text: here the text names another key first.
TEST(Study, AStudyErrorIsPlacedByItsField) {
  const LoadedConfig loaded = load_config("shaft.yaml", std::string(kShaft) + "observer: {gain: 4}\n");
  const Error e = error_of([&] { run_study(StudyCommand::kDesign, loaded.config, false); });
  EXPECT_EQ(e.field(), "observer.gain");
  EXPECT_EQ(e.file(), "");
  const Error placed = locate(e, loaded.source);
  EXPECT_EQ(placed.line(), 11);
  const Error misleading = locate(Error::about(ErrorKind::kInvalidInput, "observer.gain", "plant.inertia: text"), loaded.source);
  EXPECT_EQ(misleading.line(), 11);
}

// A file error comes before what a command needs of the file, so every command reports it.
TEST(Study, EveryCommandReportsTheSameFileErrorFirst) {
  const LoadedConfig loaded = load_config("shaft.yaml", std::string(kShaft) + "observer: {gain: 4}\n");
  for (StudyCommand command : {StudyCommand::kDesign, StudyCommand::kTune, StudyCommand::kVerify, StudyCommand::kSim}) {
    const Error e = error_of([&] { run_study(command, loaded.config, true); });
    EXPECT_EQ(e.field(), "observer.gain") << to_string(command);
  }
  // Without the file error, each command's own need shows.
  const LoadedConfig plain = load_config("shaft.yaml", kShaft);
  EXPECT_EQ(error_of([&] { run_study(StudyCommand::kTune, plain.config, false); }).field(), "mpc");
  EXPECT_EQ(error_of([&] { run_study(StudyCommand::kVerify, plain.config, false); }).field(), "weights");
}

TEST(Study, RunsWithoutFilesAndGivesAVerdict) {
  const LoadedConfig loaded = load_config("shaft.yaml", std::string(kShaft) + "mpc: {prediction_horizon: 6}\n");
  const Study study = run_study(StudyCommand::kTune, loaded.config, true);
  ASSERT_EQ(study.verdict, Verdict::kPass) << study.failure;
  ASSERT_TRUE(study.artifact.has_value());
  EXPECT_EQ(study.artifact->name, "layer_test");
  EXPECT_EQ(study.artifact->gain.Kx, study.mpc->gain.Kx);
}

}  // namespace
}  // namespace mpctune
