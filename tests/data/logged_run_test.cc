// Tests of the logged-run I/O module: CSV and MAT round trips, the real EMPS data, Validate()
// and the error messages.
#include "data/logged_run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/csv.h"
#include "data/mat.h"
#include "tests/data/data_test_util.h"

namespace adaptune {
namespace {

namespace fs = std::filesystem;
using data_testing::Contains;
using data_testing::ExpectSameRun;
using data_testing::MessageOf;
using data_testing::ReadFile;
using data_testing::SameBits;
using data_testing::TempDir;

const std::string kEmpsMat = ADAPTUNE_SHARED_DATA_DIR "/emps/DATA_EMPS.mat";
const std::string kEmpsCsv = ADAPTUNE_SHARED_DATA_DIR "/emps/DATA_EMPS.csv";
const std::string kPulsesMat = ADAPTUNE_SHARED_DATA_DIR "/emps/DATA_EMPS_PULSES.mat";
const std::string kPulsesCsv = ADAPTUNE_SHARED_DATA_DIR "/emps/DATA_EMPS_PULSES.csv";
constexpr std::size_t kEmpsSamples = 24841;

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A run with awkward values: every one must survive a round trip bit for bit.
LoggedRun SampleRun() {
  constexpr double kMax = std::numeric_limits<double>::max();
  constexpr double kMin = std::numeric_limits<double>::min();
  constexpr double kDenorm = std::numeric_limits<double>::denorm_min();
  LoggedRun run;
  run.Add("t", "s", {0.0, 0.1, 0.2, 0.30000000000000004, 1.0 / 3.0, 1e3, 123456789.123456789});
  run.Add("r", "m", {-0.0, 1e-300, kDenorm, kMin, kMax, -kMax, 2.0 / 3.0});
  run.Add("phi", "rad",
          {std::numbers::pi, -std::numbers::pi, std::numbers::e, 1e-17, 9007199254740993.0,
           -1.5e-320, 42.0});
  run.Add("F", "N", {0.1 + 0.2, 1.0 - 1e-16, 5e-324, 1.7976931348623157e308, -2.5, 3.0, 1e22});
  run.Add("v_cmd", "", {1, 2, 3, 4, 5, 6, 7});
  run.Add("omega", "rad/s", {0.5, 0.25, 0.125, 0.0625, 1e-5, 1e5, -1e-5});
  run.scalars["gtau"] = 35.15065188248547;
  run.scalars["kp"] = 160.18;
  run.scalars["tiny"] = -4.9406564584124654e-324;
  run.scalars["third"] = 1.0 / 3.0;
  return run;
}

// ---------------------------------------------------------------------------------------------
// Round trips.

TEST(LoggedRunRoundTrip, CsvIsBitExactWithUnitsAndScalars) {
  TempDir dir;
  const LoggedRun run = SampleRun();
  const std::string path = dir.File("run.csv");
  WriteCsv(run, path);
  const std::string text = ReadFile(path);
  EXPECT_EQ(text.rfind("# adaptune logged run\n", 0), 0u) << text;
  EXPECT_TRUE(Contains(text, "# scalar gtau = 35.150651882485469\n"));
  EXPECT_TRUE(Contains(text, "\nt [s],r [m],phi [rad],F [N],v_cmd,omega [rad/s]\n"));
  const LoggedRun back = ReadCsv(path);
  ExpectSameRun(run, back);
  EXPECT_EQ(back.source, path);
  EXPECT_EQ(back.NumSamples(), 7u);
  // Line of each sample: 1 title comment + 4 scalar comments + header = 6 lines before.
  ASSERT_EQ(back.source_lines.size(), 7u);
  EXPECT_EQ(back.source_lines.front(), 7u);
  // Writing the read run again gives the same bytes.
  WriteCsv(back, dir.File("again.csv"));
  EXPECT_EQ(ReadFile(dir.File("again.csv")), text);
}

TEST(LoggedRunRoundTrip, CsvKeepsInfinitiesAndNan) {
  TempDir dir;
  LoggedRun run;
  run.Add("t", "s", {0, 1, 2});
  run.Add("y", "",
          {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::quiet_NaN()});
  WriteLoggedRun(run, dir.File("inf.csv"));
  const LoggedRun back = ReadLoggedRun(dir.File("inf.csv"));
  const std::vector<double>& y = back.Get("y").values;
  EXPECT_TRUE(SameBits(y[0], run.channels[1].values[0]));
  EXPECT_TRUE(SameBits(y[1], run.channels[1].values[1]));
  EXPECT_TRUE(std::isnan(y[2]));
}

TEST(LoggedRunRoundTrip, MatIsBitExactWithUnitsAndScalars) {
  TempDir dir;
  const LoggedRun run = SampleRun();
  const std::string path = dir.File("run.mat");
  WriteMat(run, path);
  const std::string bytes = ReadFile(path);
  EXPECT_EQ(bytes.rfind("MATLAB 5.0 MAT-file", 0), 0u);
  const LoggedRun back = ReadMat(path);
  ExpectSameRun(run, back);
  EXPECT_EQ(back.source, path);
  EXPECT_TRUE(back.source_lines.empty());
}

TEST(LoggedRunRoundTrip, MatCompressedAndMat73AreBitExact) {
  TempDir dir;
  const LoggedRun run = SampleRun();
  const struct {
    const char* file;
    MatWriteOptions options;
  } cases[] = {{"zlib.mat", {MatVersion::kMat5, true}},
               {"v73.mat", {MatVersion::kMat73, false}},
               {"v73z.mat", {MatVersion::kMat73, true}}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    WriteMat(run, dir.File(c.file), c.options);
    ExpectSameRun(run, ReadMat(dir.File(c.file)));
  }
}

TEST(LoggedRunRoundTrip, CsvToMatToCsv) {
  TempDir dir;
  const LoggedRun run = SampleRun();
  WriteLoggedRun(run, dir.File("a.csv"));
  const LoggedRun from_csv = ReadLoggedRun(dir.File("a.csv"));
  WriteLoggedRun(from_csv, dir.File("b.mat"));
  const LoggedRun from_mat = ReadLoggedRun(dir.File("b.mat"));
  ExpectSameRun(from_csv, from_mat);
  ExpectSameRun(run, from_mat);
  WriteLoggedRun(from_mat, dir.File("c.csv"));
  EXPECT_EQ(ReadFile(dir.File("c.csv")), ReadFile(dir.File("a.csv")));
}

TEST(LoggedRunRoundTrip, ExtensionIsCaseInsensitive) {
  TempDir dir;
  const LoggedRun run = SampleRun();
  WriteLoggedRun(run, dir.File("UPPER.CSV"));
  WriteLoggedRun(run, dir.File("UPPER.Mat"));
  ExpectSameRun(run, ReadLoggedRun(dir.File("UPPER.CSV")));
  ExpectSameRun(run, ReadLoggedRun(dir.File("UPPER.Mat")));
}

// ---------------------------------------------------------------------------------------------
// The real EMPS data.

class EmpsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kEmpsMat)) GTEST_SKIP() << kEmpsMat << " not present";
  }
};

TEST_F(EmpsTest, MatReads) {
  const LoggedRun run = ReadLoggedRun(kEmpsMat);
  EXPECT_EQ(run.NumSamples(), kEmpsSamples);
  for (const char* name : {"t", "qm", "qg", "vir"}) {
    ASSERT_NE(run.Find(name), nullptr) << name;
    EXPECT_EQ(run.Get(name).values.size(), kEmpsSamples);
    EXPECT_EQ(run.Get(name).unit, "");
  }
  EXPECT_EQ(run.channels.size(), 4u);
  ASSERT_EQ(run.scalars.count("gtau"), 1u);
  EXPECT_DOUBLE_EQ(run.scalars.at("gtau"), 35.15065188248547);
  EXPECT_DOUBLE_EQ(run.scalars.at("kp"), 160.18);
  EXPECT_DOUBLE_EQ(run.scalars.at("kv"), 243.45);
  EXPECT_EQ(run.scalars.size(), 3u);
  EXPECT_NO_THROW(run.Validate("t"));
  const std::vector<double>& t = run.Get("t").values;
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 24.84, 1e-3);
  // qm lies on the 5e-8 m encoder grid.
  for (double q : run.Get("qm").values) {
    ASSERT_NEAR(q / 5e-8, std::round(q / 5e-8), 1e-6) << q;
  }
}

TEST_F(EmpsTest, CsvReadsAndAgreesWithMatBitForBit) {
  if (!fs::exists(kEmpsCsv)) GTEST_SKIP() << kEmpsCsv << " not present";
  const LoggedRun csv = ReadLoggedRun(kEmpsCsv);
  const LoggedRun mat = ReadLoggedRun(kEmpsMat);
  EXPECT_EQ(csv.NumSamples(), kEmpsSamples);
  EXPECT_EQ(csv.ChannelNames(), (std::vector<std::string>{"t", "qm", "qg", "vir"}));
  EXPECT_TRUE(csv.scalars.empty());
  EXPECT_NO_THROW(csv.Validate());
  for (const char* name : {"t", "qm", "qg", "vir"}) {
    SCOPED_TRACE(name);
    const std::vector<double>& a = csv.Get(name).values;
    const std::vector<double>& b = mat.Get(name).values;
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  }
}

TEST_F(EmpsTest, PulsesMatAndCsvAgree) {
  if (!fs::exists(kPulsesMat) || !fs::exists(kPulsesCsv)) GTEST_SKIP() << "no PULSES files";
  const LoggedRun mat = ReadMat(kPulsesMat);
  const LoggedRun csv = ReadCsv(kPulsesCsv);
  EXPECT_EQ(mat.NumSamples(), kEmpsSamples);
  const std::vector<double>& pulses = mat.Get("pulses_N").values;
  for (std::size_t i = 0; i < pulses.size(); ++i) {
    ASSERT_TRUE(pulses[i] == 0.0 || pulses[i] == 5.0) << i;
    if (i < 344) {
      ASSERT_EQ(pulses[i], 0.0) << i;
    }
  }
  EXPECT_DOUBLE_EQ(mat.scalars.at("gtau"), 35.15065188248547);
  EXPECT_NO_THROW(mat.Validate());
  for (const Channel& c : csv.channels) {
    SCOPED_TRACE(c.name);
    const std::vector<double>& b = mat.Get(c.name).values;
    ASSERT_EQ(c.values.size(), b.size());
    EXPECT_EQ(std::memcmp(c.values.data(), b.data(), b.size() * sizeof(double)), 0);
  }
}

TEST_F(EmpsTest, MatToCsvAndBackIsBitExact) {
  TempDir dir;
  const LoggedRun mat = ReadMat(kEmpsMat);
  WriteCsv(mat, dir.File("emps.csv"));
  const LoggedRun csv = ReadCsv(dir.File("emps.csv"));
  ExpectSameRun(mat, csv);
  WriteMat(csv, dir.File("emps.mat"));
  ExpectSameRun(mat, ReadMat(dir.File("emps.mat")));
}

// ---------------------------------------------------------------------------------------------
// Validate().

TEST(LoggedRunValidate, NonMonotonicTimeNamesSampleAndLine) {
  std::string text = "t [s],y [m]\n";
  for (int k = 0; k < 10; ++k) text += "0.00" + std::to_string(k) + ",1\n";
  text += "0.012,1\n0.011,1\n0.013,1\n";
  const LoggedRun run = ParseCsv(text, "run.csv");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate(); }),
            "run.csv: channel `t` at sample 12 (line 13): 0.011 <= previous 0.012; expected "
            "strictly increasing time");
}

TEST(LoggedRunValidate, RepeatedTimeFromFileCountsCommentLines) {
  TempDir dir;
  const std::string path = dir.File("run.csv");
  WriteFile(path, "# comment\nt,y\n0,1\n# another comment\n\n1,2\n1,3\n");
  const LoggedRun run = ReadLoggedRun(path);
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate(); }),
            path +
                ": channel `t` at sample 3 (line 7): 1 <= previous 1; expected strictly "
                "increasing time");
}

TEST(LoggedRunValidate, NanSampleIsReported) {
  const LoggedRun run = ParseCsv("t,y,z\n0,1,2\n1,NaN,3\n2,4,5\n", "nan.csv");
  EXPECT_TRUE(std::isnan(run.Get("y").values[1]));
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate(); }),
            "nan.csv: channel `y` at sample 2 (line 3): nan; expected a finite value");
}

TEST(LoggedRunValidate, InfiniteTimeIsReported) {
  const LoggedRun run = ParseCsv("t,y\n0,1\n-inf,2\n", "inf.csv");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate(); }),
            "inf.csv: channel `t` at sample 2 (line 3): -inf; expected a finite time");
}

TEST(LoggedRunValidate, InMemoryRunHasNoLineNumbers) {
  LoggedRun run;
  run.Add("time", "s", {0, 2, 1});
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate("time"); }),
            "<in-memory run>: channel `time` at sample 3: 1 <= previous 2; expected strictly "
            "increasing time");
  run.source = "sim.mat";
  run.channels[0].values = {0, 1, 2};
  run.Add("x", "", {0, std::numeric_limits<double>::infinity(), 0});
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate("time"); }),
            "sim.mat: channel `x` at sample 2: inf; expected a finite value");
}

TEST(LoggedRunValidate, StaleSourceLinesAreIgnored) {
  LoggedRun run = ParseCsv("t,y\n0,1\n1,2\n2,3\n", "edited.csv");
  for (Channel& c : run.channels) c.values = {c.values[2], c.values[0]};
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate(); }),
            "edited.csv: channel `t` at sample 2: 0 <= previous 2; expected strictly increasing "
            "time");
}

TEST(LoggedRunValidate, MissingTimeChannelListsChannels) {
  LoggedRun run;
  run.Add("time", "s", {0, 1});
  run.Add("y", "", {0, 1});
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Validate(); }),
            "<in-memory run>: no time channel `t`; available channels: time, y");
  EXPECT_NO_THROW(run.Validate("time"));
}

TEST(LoggedRunValidate, RejectsEmptyAndRaggedRuns) {
  LoggedRun empty = ParseCsv("t,y\n", "empty.csv");
  EXPECT_EQ(empty.NumSamples(), 0u);
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { empty.Validate(); }),
                       "empty.csv: time channel `t` has no samples"));
  LoggedRun ragged;
  ragged.Add("t", "s", {0, 1, 2});
  ragged.channels.push_back(Channel{"y", "", {1, 2}});
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ragged.Validate(); }),
            "<in-memory run>: channel `y` has 2 samples; expected 3 like time channel `t`");
}

// ---------------------------------------------------------------------------------------------
// LoggedRun accessors.

TEST(LoggedRunAccess, GetMissingChannelListsAvailableOnes) {
  const LoggedRun run = ParseCsv("t [s],qm [m],vir [V]\n0,1,2\n", "emps.csv");
  EXPECT_EQ(run.Find("qg"), nullptr);
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { run.Get("qg"); }),
            "emps.csv: no channel `qg`; available channels: t, qm, vir");
  EXPECT_EQ(run.Get("vir").unit, "V");
  EXPECT_EQ(LoggedRun().NumSamples(), 0u);
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { LoggedRun().Get("t"); }),
            "<in-memory run>: no channel `t`; available channels: (none)");
}

TEST(LoggedRunAccess, AddRejectsWrongLengthDuplicatesAndEmptyNames) {
  LoggedRun run;
  run.Add("t", "s", {0, 1, 2});
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] {
              run.Add("y", "m", {1, 2});
            }),
            "<in-memory run>: cannot add channel `y` with 2 samples; expected 3 like channel `t`");
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] {
                         run.Add("t", "", {1, 2, 3});
                       }),
                       "channel `t`: a channel of that name already exists"));
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] {
                         run.Add("", "", {1, 2, 3});
                       }),
                       "empty name"));
  EXPECT_EQ(run.channels.size(), 1u);
}

// ---------------------------------------------------------------------------------------------
// Reading errors.

TEST(LoggedRunErrors, WrongColumnCount) {
  TempDir dir;
  const std::string path = dir.File("cols.csv");
  WriteFile(path, "t,qm,vir\n0,1,2\n1,2\n");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadCsv(path); }),
            path + ": line 3: 2 fields in `1,2`, expected 3 (one per channel: t, qm, vir)");
  WriteFile(path, "t,qm\n0,1,2\n");
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { ReadCsv(path); }),
                       ": line 2: 3 fields in `0,1,2`, expected 2"));
}

TEST(LoggedRunErrors, UnparsableNumber) {
  TempDir dir;
  const std::string path = dir.File("bad.csv");
  WriteFile(path, "t [s],y [m]\n0,1\n0.001,1.2.3\n");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadLoggedRun(path); }),
            path +
                ": line 3, column 2 (channel `y`): cannot parse `1.2.3` as a number; expected a "
                "decimal number such as 0.001 or -1.5e-3");
}

TEST(LoggedRunErrors, EmptyFileAndMissingHeader) {
  TempDir dir;
  const std::string path = dir.File("empty.csv");
  WriteFile(path, "");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadCsv(path); }),
            path + ": empty file; expected a header line such as `t [s],y [m]`");
  WriteFile(path, "# adaptune logged run\n# scalar k = 1\n\n");
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { ReadCsv(path); }),
                       path + ": missing header"));
  WriteFile(path, "# comment\n0,1.5\n1,2.5\n");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadCsv(path); }),
            path +
                ": line 2: missing header: `0,1.5` looks like data; expected a header line of "
                "channel names such as `t [s],y [m]` first");
}

TEST(LoggedRunErrors, MissingFile) {
  TempDir dir;
  const std::string path = dir.File("nope.csv");
  EXPECT_EQ(MessageOf<std::runtime_error>([&] { ReadLoggedRun(path); }),
            path + ": cannot open for reading: No such file or directory");
  EXPECT_EQ(MessageOf<std::runtime_error>([&] { ReadLoggedRun(dir.File("nope.mat")); }),
            dir.File("nope.mat") + ": cannot open for reading: No such file or directory");
}

TEST(LoggedRunErrors, UnknownExtension) {
  TempDir dir;
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadLoggedRun("run.txt"); }),
            "run.txt: unknown logged-run file extension `.txt`; expected .csv or .mat");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadLoggedRun("dir.d/run"); }),
            "dir.d/run: unknown logged-run file extension (none); expected .csv or .mat");
  const std::string out = dir.File("run.json");
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { WriteLoggedRun(SampleRun(), out); }),
            out + ": unknown logged-run file extension `.json`; expected .csv or .mat");
  EXPECT_TRUE(dir.List().empty());
}

// ---------------------------------------------------------------------------------------------
// Writing errors.

TEST(LoggedRunErrors, UnwritableOutputLeavesNoFile) {
  TempDir dir;
  const LoggedRun run = SampleRun();
  for (const char* name : {"run.csv", "run.mat"}) {
    SCOPED_TRACE(name);
    const std::string path = dir.File(std::string("missing_folder/") + name);
    const std::string message = MessageOf<std::runtime_error>([&] { WriteLoggedRun(run, path); });
    EXPECT_TRUE(Contains(message, path + ": cannot create temporary file"));
    EXPECT_TRUE(Contains(message, "No such file or directory"));
    EXPECT_FALSE(fs::exists(path));
  }
  EXPECT_TRUE(dir.List().empty());

  // The target is a folder: the temporary file is written, the rename fails and it is removed.
  fs::create_directory(dir.File("taken.csv"));
  const std::string message =
      MessageOf<std::runtime_error>([&] { WriteLoggedRun(run, dir.File("taken.csv")); });
  EXPECT_TRUE(Contains(message, dir.File("taken.csv") + ": cannot rename temporary file"));
  EXPECT_TRUE(Contains(message, "Is a directory"));
  EXPECT_EQ(dir.List(), std::vector<std::string>{"taken.csv"});
  EXPECT_TRUE(fs::is_directory(dir.File("taken.csv")));
}

TEST(LoggedRunErrors, FailedWriteKeepsThePreviousFile) {
  TempDir dir;
  const std::string path = dir.File("keep.mat");
  const LoggedRun run = SampleRun();
  WriteMat(run, path);
  const std::string before = ReadFile(path);
  LoggedRun bad = run;
  bad.scalars["not a name"] = 1;
  EXPECT_THROW(WriteMat(bad, path), std::invalid_argument);
  EXPECT_EQ(ReadFile(path), before);
  EXPECT_EQ(dir.List(), std::vector<std::string>{"keep.mat"});
}

}  // namespace
}  // namespace adaptune
