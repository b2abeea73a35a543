// Tests of the .mat reader/writer details (data/mat.h). Files made directly with matio, and by hand
// from the format description, cross-check the own MAT 5 reader and writer against matio.
#include "data/mat.h"

#include <gtest/gtest.h>
#include <matio.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/data/data_test_util.h"

namespace adaptune {
namespace {

namespace fs = std::filesystem;
using data_testing::Contains;
using data_testing::ExpectSameRun;
using data_testing::MessageOf;
using data_testing::ReadFile;
using data_testing::TempDir;

// Writes variables to a MAT file with matio directly.
class MatMaker {
 public:
  explicit MatMaker(const std::string& path, mat_ft version = MAT_FT_MAT5,
                    matio_compression compression = MAT_COMPRESSION_NONE)
      : mat_(Mat_CreateVer(path.c_str(), nullptr, version)), compression_(compression) {
    EXPECT_NE(mat_, nullptr) << path;
  }
  ~MatMaker() { Close(); }
  void Close() {
    if (mat_ != nullptr) Mat_Close(mat_);
    mat_ = nullptr;
  }
  // Adds variable `name` of the given class/type and dims with `data`.
  void Add(const char* name, matio_classes c, matio_types t, std::vector<std::size_t> dims,
           void* data, int flags = 0) {
    matvar_t* var = Mat_VarCreate(name, c, t, static_cast<int>(dims.size()), dims.data(), data,
                                  flags | MAT_F_DONT_COPY_DATA);
    ASSERT_NE(var, nullptr) << name;
    EXPECT_EQ(Mat_VarWrite(mat_, var, compression_), 0) << name;
    Mat_VarFree(var);
  }
  void AddText(const char* name, std::string text) {
    texts_.push_back(text);
    Add(name, MAT_C_CHAR, MAT_T_UINT8, {1, text.size()}, texts_.back().data());
  }

 private:
  mat_t* mat_;
  matio_compression compression_;
  std::vector<std::string> texts_;
};

// Writes a file with every kind of variable the reader meets (see the test below).
void MakeTypesFile(const std::string& path, mat_ft version = MAT_FT_MAT5,
                   matio_compression compression = MAT_COMPRESSION_NONE) {
  MatMaker m(path, version, compression);
  double t[] = {0, 0.5, 1};
  float f[] = {1.5f, 2.5f, -3.25f};
  std::int16_t i16[] = {-7, 0, 32767};
  std::uint8_t u8[] = {0, 5, 255};
  std::int64_t i64[] = {-(std::int64_t{1} << 40), 1, 2};
  std::uint8_t logical[] = {1, 0, 1};
  double matrix[] = {1, 2, 3, 4, 5, 6};
  double re[] = {1, 2, 3}, im[] = {4, 5, 6};
  mat_complex_split_t complex{re, im};
  double gain = 2.5;
  std::int32_t count = 12;
  m.Add("t", MAT_C_DOUBLE, MAT_T_DOUBLE, {3, 1}, t);
  m.Add("single_row", MAT_C_SINGLE, MAT_T_SINGLE, {1, 3}, f);
  m.Add("i16", MAT_C_INT16, MAT_T_INT16, {3, 1}, i16);
  m.Add("u8", MAT_C_UINT8, MAT_T_UINT8, {1, 3}, u8);
  m.Add("i64", MAT_C_INT64, MAT_T_INT64, {3, 1}, i64);
  m.Add("flag", MAT_C_UINT8, MAT_T_UINT8, {3, 1}, logical, MAT_F_LOGICAL);
  m.Add("matrix", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 3}, matrix);
  m.Add("z", MAT_C_DOUBLE, MAT_T_DOUBLE, {3, 1}, &complex, MAT_F_COMPLEX);
  m.Add("gain", MAT_C_DOUBLE, MAT_T_DOUBLE, {1, 1}, &gain);
  m.Add("count", MAT_C_INT32, MAT_T_INT32, {1, 1}, &count);
  m.Add("empty", MAT_C_DOUBLE, MAT_T_DOUBLE, {0, 0}, nullptr);
  m.AddText("note", "hello");
}

void ExpectTypesRun(const LoggedRun& run) {
  EXPECT_EQ(run.ChannelNames(),
            (std::vector<std::string>{"t", "single_row", "i16", "u8", "i64", "flag"}));
  EXPECT_EQ(run.Get("single_row").values, (std::vector<double>{1.5, 2.5, -3.25}));
  EXPECT_EQ(run.Get("i16").values, (std::vector<double>{-7, 0, 32767}));
  EXPECT_EQ(run.Get("u8").values, (std::vector<double>{0, 5, 255}));
  EXPECT_EQ(run.Get("i64").values, (std::vector<double>{-1099511627776.0, 1, 2}));
  EXPECT_EQ(run.Get("flag").values, (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(run.scalars.size(), 2u);
  EXPECT_EQ(run.scalars.at("gain"), 2.5);
  EXPECT_EQ(run.scalars.at("count"), 12.0);
  for (const Channel& c : run.channels) EXPECT_EQ(c.unit, "") << c.name;
}

MatReadOptions ViaMatio() {
  MatReadOptions o;
  o.backend = MatBackend::kMatio;
  return o;
}

TEST(MatRead, ConvertsNumericTypesAndSkipsOthers) {
  TempDir dir;
  const std::string path = dir.File("types.mat");
  MakeTypesFile(path);
  ExpectTypesRun(ReadMat(path));
}

// The own MAT 5 reader and matio agree on files matio wrote, compressed or not, and the other
// versions (MAT 4 without the complex/char/int64 variables it cannot hold, MAT 7.3) read alike.
TEST(MatRead, OwnReaderMatchesMatio) {
  TempDir dir;
  for (matio_compression c : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    const std::string path = dir.File("types.mat");
    MakeTypesFile(path, MAT_FT_MAT5, c);
    const LoggedRun own = ReadMat(path);
    ExpectTypesRun(own);
    ExpectSameRun(own, ReadMat(path, ViaMatio()));
  }
  const std::string v73 = dir.File("types73.mat");
  MakeTypesFile(v73, MAT_FT_MAT73);
  // HDF5 lists the variables by name, not in the order written.
  auto by_name = [](LoggedRun run) {
    std::sort(run.channels.begin(), run.channels.end(),
              [](const Channel& a, const Channel& b) { return a.name < b.name; });
    return run;
  };
  ExpectSameRun(by_name(ReadMat(dir.File("types.mat"))), by_name(ReadMat(v73)));
  const std::string v4 = dir.File("v4.mat");
  {
    MatMaker m(v4, MAT_FT_MAT4);
    double t[] = {0, 0.5, 1}, k = 3;
    m.Add("t", MAT_C_DOUBLE, MAT_T_DOUBLE, {3, 1}, t);
    m.Add("k", MAT_C_DOUBLE, MAT_T_DOUBLE, {1, 1}, &k);
  }
  const LoggedRun run4 = ReadMat(v4);
  EXPECT_EQ(run4.Get("t").values, (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(run4.scalars.at("k"), 3.0);
}

TEST(MatRead, OnlyTheListedChannelsAreRead) {
  TempDir dir;
  const std::string path = dir.File("types.mat");
  MakeTypesFile(path, MAT_FT_MAT5, MAT_COMPRESSION_ZLIB);
  for (MatBackend backend : {MatBackend::kAuto, MatBackend::kMatio}) {
    MatReadOptions options;
    options.backend = backend;
    options.channels = {"u8", "t", "absent"};
    const LoggedRun run = ReadMat(path, options);
    EXPECT_EQ(run.ChannelNames(), (std::vector<std::string>{"t", "u8"}));
    EXPECT_EQ(run.Get("u8").values, (std::vector<double>{0, 5, 255}));
    EXPECT_EQ(run.scalars.size(), 2u);
  }
}

TEST(MatRead, EmpsFilesAgreeWithMatio) {
  for (const char* name : {"DATA_EMPS.mat", "DATA_EMPS_PULSES.mat"}) {
    const std::string path = std::string(ADAPTUNE_SHARED_DATA_DIR "/emps/") + name;
    if (!fs::exists(path)) GTEST_SKIP() << path << " not present";
    const LoggedRun own = ReadMat(path);
    EXPECT_EQ(own.NumSamples(), 24841u) << name;
    EXPECT_TRUE(own.scalars.count("gtau")) << name;
    ExpectSameRun(own, ReadMat(path, ViaMatio()));
  }
}

// Appends `v` to `out` in big-endian byte order.
template <typename T>
void PutBigEndian(T v, std::string* out) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (std::size_t i = sizeof(T); i-- > 0;) out->push_back(static_cast<char>(b[i]));
}

// A MAT 5 file written on a big-endian machine ("MI"), by hand from the format description: a
// double column `x`, an int16 scalar `k` and a `units` row, with small elements for the short
// names and data.
TEST(MatRead, BigEndianFile) {
  std::string f(116, ' ');
  f.replace(0, 20, "MATLAB 5.0 MAT-file,");
  f.append(8, '\0');
  f += std::string("\x01\x00MI", 4);
  auto u32 = [&](std::uint32_t v) { PutBigEndian(v, &f); };
  auto small = [&](std::uint16_t type, std::string data) {
    PutBigEndian(static_cast<std::uint32_t>(data.size() << 16 | type), &f);
    data.resize(4, '\0');
    f += data;
  };
  auto header = [&](std::uint32_t nbytes, std::uint32_t cls, std::int32_t rows, std::int32_t cols,
                    const std::string& name) {
    u32(14);
    u32(nbytes);
    u32(6);
    u32(8);
    u32(cls);
    u32(0);
    u32(5);
    u32(8);
    PutBigEndian(rows, &f);
    PutBigEndian(cols, &f);
    if (name.size() <= 4) {
      small(1, name);
    } else {
      u32(1);
      u32(static_cast<std::uint32_t>(name.size()));
      f += name;
      f.append((8 - name.size() % 8) % 8, '\0');
    }
  };
  header(40 + 8 + 16, 6, 2, 1, "x");
  u32(9);
  u32(16);
  PutBigEndian(1.5, &f);
  PutBigEndian(-2.0, &f);
  header(40 + 8, 10, 1, 1, "k");
  std::string k;
  PutBigEndian(std::int16_t{7}, &k);
  small(3, k);
  header(48 + 8 + 8, 4, 1, 4, "units");
  u32(4);
  u32(8);
  for (char c : std::string("x=m;")) PutBigEndian(static_cast<std::uint16_t>(c), &f);
  TempDir dir;
  const std::string path = dir.File("big.mat");
  std::ofstream(path, std::ios::binary) << f;
  const LoggedRun run = ReadMat(path);
  EXPECT_EQ(run.Get("x").values, (std::vector<double>{1.5, -2.0}));
  EXPECT_EQ(run.Get("x").unit, "m");
  EXPECT_EQ(run.scalars.at("k"), 7.0);
}

TEST(MatRead, CorruptCompressedDataAndDuplicatesAreErrors) {
  TempDir dir;
  LoggedRun run;
  std::vector<double> t(2000), y(2000);
  for (int i = 0; i < 2000; ++i) {
    t[i] = i * 1e-3;
    y[i] = std::sin(0.01 * i);
  }
  run.Add("t", "s", t);
  run.Add("y", "m", y);
  const std::string path = dir.File("packed.mat");
  WriteMat(run, path, {MatVersion::kMat5, true});
  std::string bytes = ReadFile(path);
  std::string broken = bytes;
  for (std::size_t i = 300; i < 340; ++i) broken[i] = static_cast<char>(~broken[i]);
  std::ofstream(dir.File("broken.mat"), std::ios::binary) << broken;
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { ReadMat(dir.File("broken.mat")); }),
                       dir.File("broken.mat") + ": corrupt MAT 5 file: compressed variable 1"));
  // A flipped checksum (the last 4 bytes of the first variable's zlib stream).
  std::uint32_t packed_size = 0;
  std::memcpy(&packed_size, bytes.data() + 132, 4);
  std::string bad_sum = bytes;
  for (std::size_t i = 136 + packed_size - 4; i < 136 + packed_size; ++i) {
    bad_sum[i] = static_cast<char>(~bad_sum[i]);
  }
  std::ofstream(dir.File("sum.mat"), std::ios::binary) << bad_sum;
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { ReadMat(dir.File("sum.mat")); }),
                       dir.File("sum.mat") +
                           ": corrupt MAT 5 file: compressed variable 1: variable `t`: the zlib "
                           "stream is corrupt or cut short"));
  // Zero padding after the last variable is accepted, other stray bytes are not.
  std::ofstream(dir.File("padded.mat"), std::ios::binary) << bytes << std::string(4, '\0');
  EXPECT_EQ(ReadMat(dir.File("padded.mat")).Get("y").values, y);
  std::ofstream(dir.File("stray.mat"), std::ios::binary) << bytes << std::string(4, 'x');
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { ReadMat(dir.File("stray.mat")); }),
                       "4 stray byte(s) at offset"));
  // The same variables twice (the file's elements appended once more).
  std::ofstream(dir.File("twice.mat"), std::ios::binary) << bytes << bytes.substr(128);
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadMat(dir.File("twice.mat")); }),
            dir.File("twice.mat") + ": variable `t` appears twice; expected unique variable names");
}

TEST(MatRead, UnitsVariableSetsUnitsAndOrder) {
  TempDir dir;
  const std::string path = dir.File("units.mat");
  {
    MatMaker m(path);
    double a[] = {1, 2}, b[] = {3, 4}, t[] = {0, 1};
    m.Add("a", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 1}, a);
    m.Add("b", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 1}, b);
    m.Add("t", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 1}, t);
    // Hand-written by a MATLAB user: blanks, a missing trailing `;`, an unknown name.
    m.AddText("units", " t = s ; b=m/s;gain=N/V; a = ");
  }
  const LoggedRun run = ReadMat(path);
  EXPECT_EQ(run.ChannelNames(), (std::vector<std::string>{"t", "b", "a"}));
  EXPECT_EQ(run.Get("t").unit, "s");
  EXPECT_EQ(run.Get("b").unit, "m/s");
  EXPECT_EQ(run.Get("a").unit, "");
}

TEST(MatRead, Errors) {
  TempDir dir;
  {
    MatMaker m(dir.File("ragged.mat"));
    double t[] = {0, 1, 2}, y[] = {1, 2};
    m.Add("t", MAT_C_DOUBLE, MAT_T_DOUBLE, {3, 1}, t);
    m.Add("y", MAT_C_DOUBLE, MAT_T_DOUBLE, {1, 2}, y);
  }
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadMat(dir.File("ragged.mat")); }),
            dir.File("ragged.mat") +
                ": vector `y` has 2 elements; expected 3 like vector `t` (all channel vectors "
                "must be equally long)");
  {
    MatMaker m(dir.File("badunits.mat"));
    double t[] = {0, 1};
    m.Add("t", MAT_C_DOUBLE, MAT_T_DOUBLE, {2, 1}, t);
    m.AddText("units", "t=s;volts");
  }
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadMat(dir.File("badunits.mat")); }),
            dir.File("badunits.mat") +
                ": variable `units`: entry `volts` is not NAME=UNIT; expected "
                "`name=unit;name=unit;...`");

  const std::string text = dir.File("text.mat");
  std::ofstream(text) << "t,y\n0,1\n";
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { ReadMat(text); }),
                       text + ": not a MATLAB .mat file"));
  const std::string empty = dir.File("empty.mat");
  std::ofstream(empty).close();
  EXPECT_EQ(MessageOf<std::invalid_argument>([&] { ReadMat(empty); }),
            empty + ": empty file; expected a MATLAB .mat file");
  EXPECT_TRUE(
      Contains(MessageOf<std::runtime_error>([&] { ReadMat(dir.File("")); }), "Is a directory"));
}

TEST(MatRead, TruncatedFileIsAnError) {
  const std::string emps = ADAPTUNE_SHARED_DATA_DIR "/emps/DATA_EMPS.mat";
  if (!fs::exists(emps)) GTEST_SKIP() << emps << " not present";
  TempDir dir;
  const std::string path = dir.File("truncated.mat");
  fs::copy_file(emps, path);
  fs::resize_file(path, fs::file_size(emps) / 2);
  EXPECT_TRUE(Contains(MessageOf<std::invalid_argument>([&] { ReadMat(path); }),
                       path + ": truncated MAT 5 file: variable "));
}

TEST(MatWrite, LayoutReadableByMatio) {
  TempDir dir;
  const std::string path = dir.File("layout.mat");
  LoggedRun run;
  run.Add("t", "s", {0, 1, 2});
  run.Add("F", "µN", {1, 2, 3});
  run.scalars["k"] = 4;
  WriteMat(run, path);
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat), MAT_FT_MAT5);
  matvar_t* t = Mat_VarRead(mat, "t");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->class_type, MAT_C_DOUBLE);
  EXPECT_EQ(t->rank, 2);
  EXPECT_EQ(t->dims[0], 3u);
  EXPECT_EQ(t->dims[1], 1u);
  Mat_VarFree(t);
  matvar_t* k = Mat_VarRead(mat, "k");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->dims[0] * k->dims[1], 1u);
  EXPECT_EQ(*static_cast<double*>(k->data), 4.0);
  Mat_VarFree(k);
  matvar_t* units = Mat_VarRead(mat, "units");
  ASSERT_NE(units, nullptr);
  EXPECT_EQ(units->class_type, MAT_C_CHAR);
  EXPECT_EQ(units->dims[0], 1u);
  EXPECT_EQ(units->dims[1], std::u16string(u"t=s;F=µN;").size());
  Mat_VarFree(units);
  Mat_Close(mat);
  EXPECT_EQ(ReadMat(path).Get("F").unit, "µN");
}

TEST(MatWrite, RejectsWhatCannotBeRepresented) {
  TempDir dir;
  const std::string path = dir.File("bad.mat");
  auto error = [&](const LoggedRun& run) {
    return MessageOf<std::invalid_argument>([&] { WriteMat(run, path); });
  };
  LoggedRun run;
  run.Add("t", "s", {0, 1});
  LoggedRun bad = run;
  bad.Add("F [N]", "", {1, 2});
  EXPECT_TRUE(Contains(error(bad),
                       "cannot write channel `F [N]` to a .mat file: not a valid "
                       "MATLAB variable name"));
  bad = run;
  bad.Add("units", "", {1, 2});
  EXPECT_TRUE(Contains(error(bad), "reserved for the units variable"));
  bad = run;
  bad.scalars["t"] = 1;
  EXPECT_TRUE(Contains(error(bad),
                       "cannot write scalar `t` to a .mat file: the name is already "
                       "used"));
  bad = run;
  bad.channels[0].unit = "m;s";
  EXPECT_TRUE(Contains(error(bad), "cannot write unit `m;s` of channel `t`"));
  bad = run;
  bad.channels[0].unit = "\xff";
  EXPECT_TRUE(Contains(error(bad), "not valid UTF-8"));
  LoggedRun single;
  single.Add("t", "s", {0});
  EXPECT_TRUE(Contains(error(single), "cannot write a run with 1 sample(s) to a .mat file"));
  EXPECT_FALSE(fs::exists(path));
  // Scalars only is fine.
  LoggedRun scalars;
  scalars.scalars["kp"] = 160.18;
  WriteMat(scalars, path);
  EXPECT_EQ(ReadMat(path).scalars.at("kp"), 160.18);
}

// The own MAT 5 writer and matio's give files that both readers read back alike; the own writer's
// output does not depend on the time of writing.
TEST(MatWrite, OwnWriterMatchesMatio) {
  TempDir dir;
  LoggedRun run;
  run.Add("t", "s", {0, 0.001, 0.002, 0.003});
  run.Add("qm", "m", {1e-3, -2.5e-3, 3.25, 4});
  run.Add("F", "µN", {1, 2, 3, 4});
  run.scalars["gtau"] = 35.15;
  run.scalars["kp"] = 160.18;
  for (bool compress : {false, true}) {
    const std::string own = dir.File("own.mat");
    const std::string by_matio = dir.File("matio.mat");
    WriteMat(run, own, {MatVersion::kMat5, compress});
    WriteMat(run, by_matio, {MatVersion::kMat5, compress, MatBackend::kMatio});
    for (const std::string& path : {own, by_matio}) {
      ExpectSameRun(run, ReadMat(path));
      ExpectSameRun(run, ReadMat(path, ViaMatio()));
    }
    const std::string first = ReadFile(own);
    WriteMat(run, own, {MatVersion::kMat5, compress});
    EXPECT_EQ(first, ReadFile(own));
  }
}

// The subsystem-data offset in the header (MATLAB objects) skips the element there, also for an
// offset such as 0x2000 whose bytes are all 0x00 or 0x20 like a blank field.
TEST(MatRead, SubsystemElementIsSkipped) {
  TempDir dir;
  LoggedRun run;
  // Header 128 bytes + `t` (8 tag + 48 header + 8 * 1001 data) = 8192: `s` starts at 0x2000.
  std::vector<double> t(1001), v(1001, 7.0);
  for (int i = 0; i < 1001; ++i) t[i] = i;
  run.Add("t", "s", t);
  run.Add("s", "", v);
  const std::string path = dir.File("subsys.mat");
  WriteMat(run, path);
  std::string bytes = ReadFile(path);
  std::uint32_t type = 0;
  std::memcpy(&type, bytes.data() + 0x2000, 4);
  ASSERT_EQ(type, 14u);  // miMATRIX `s` at 0x2000
  EXPECT_EQ(ReadMat(path).ChannelNames(), (std::vector<std::string>{"t", "s"}));
  const char offset[8] = {0x00, 0x20, 0, 0, 0, 0, 0, 0};
  bytes.replace(116, 8, offset, 8);
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(ReadMat(path).ChannelNames(), (std::vector<std::string>{"t"}));
  bytes.replace(116, 8, std::string(8, ' '));
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(ReadMat(path).ChannelNames(), (std::vector<std::string>{"t", "s"}));
}

TEST(MatWrite, HeaderIsMat5WithoutATimestamp) {
  TempDir dir;
  LoggedRun run;
  run.Add("t", "s", {0, 1});
  const std::string path = dir.File("header.mat");
  WriteMat(run, path);
  const std::string bytes = ReadFile(path);
  ASSERT_GE(bytes.size(), 128u);
  EXPECT_EQ(bytes.substr(0, 60), "MATLAB 5.0 MAT-file, Platform: GLNXA64, Created by: adaptune");
  EXPECT_EQ(bytes.substr(60, 56), std::string(56, ' '));
  EXPECT_EQ(bytes.substr(116, 12), std::string("\0\0\0\0\0\0\0\0\x00\x01IM", 12));
}

TEST(MatWrite, ConcurrentWritesAndReads) {
  TempDir dir;
  std::vector<std::thread> threads;
  std::vector<int> ok(8, 0);
  for (int k = 0; k < 8; ++k) {
    threads.emplace_back([&, k] {
      LoggedRun run;
      std::vector<double> t(1000), y(1000);
      for (int i = 0; i < 1000; ++i) {
        t[i] = i * 1e-3;
        y[i] = k + i;
      }
      run.Add("t", "s", t);
      run.Add("y", "m", y);
      run.scalars["k"] = k;
      const std::string path = dir.File("run" + std::to_string(k) + ".mat");
      for (int rep = 0; rep < 5; ++rep) {
        WriteMat(run, path, {k % 2 == 0 ? MatVersion::kMat5 : MatVersion::kMat73, rep % 2 == 0});
        const LoggedRun back = ReadMat(path);
        if (back.Get("y").values != y || back.scalars.at("k") != k) return;
      }
      ok[k] = 1;
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(ok, std::vector<int>(8, 1));
}

}  // namespace
}  // namespace adaptune
