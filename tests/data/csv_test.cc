// Tests of the CSV reader/writer details (data/csv.h).
#include "data/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace adaptune {
namespace {

::testing::AssertionResult Contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "`" << haystack << "` does not contain `" << needle << "`";
}

// What ParseCsv(text, "x.csv") throws (std::invalid_argument expected).
std::string ParseError(const std::string& text) {
  try {
    ParseCsv(text, "x.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument for: " << text;
  return "";
}

// What FormatCsv(run) throws (std::invalid_argument expected).
std::string FormatError(const LoggedRun& run) {
  try {
    FormatCsv(run);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

TEST(CsvParse, HeaderWithUnits) {
  const LoggedRun run = ParseCsv("t [s],r [m],phi [rad],F [N]\n0,1,2,3\n1,4,5,6\n", "x.csv");
  ASSERT_EQ(run.channels.size(), 4u);
  const char* names[] = {"t", "r", "phi", "F"};
  const char* units[] = {"s", "m", "rad", "N"};
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(run.channels[c].name, names[c]);
    EXPECT_EQ(run.channels[c].unit, units[c]);
  }
  EXPECT_EQ(run.Get("F").values, (std::vector<double>{3, 6}));
  EXPECT_EQ(run.source, "x.csv");
  EXPECT_EQ(run.source_lines, (std::vector<std::size_t>{2, 3}));
}

TEST(CsvParse, HeaderWithoutUnitsAndMixed) {
  const LoggedRun run = ParseCsv("t,qm,qg [m],vir[V], x [ m/s^2 ] ,y []\n1,2,3,4,5,6\n", "x.csv");
  EXPECT_EQ(run.ChannelNames(), (std::vector<std::string>{"t", "qm", "qg", "vir", "x", "y"}));
  EXPECT_EQ(run.Get("t").unit, "");
  EXPECT_EQ(run.Get("qg").unit, "m");
  EXPECT_EQ(run.Get("vir").unit, "V");
  EXPECT_EQ(run.Get("x").unit, "m/s^2");
  EXPECT_EQ(run.Get("y").unit, "");
}

TEST(CsvParse, TolerantSyntax) {
  // BOM, CRLF, blanks around fields, `+` signs, blank lines, comments anywhere, no final newline.
  const std::string text =
      "\xEF\xBB\xBF# made by hand\r\n"
      "\r\n"
      "  t [s] , y\r\n"
      " 0 , +1.5 \r\n"
      "# in between\r\n"
      "   \t\r\n"
      "1e-3,\t-2E+2\r\n"
      "2.5e-3,.5";
  const LoggedRun run = ParseCsv(text, "x.csv");
  EXPECT_EQ(run.ChannelNames(), (std::vector<std::string>{"t", "y"}));
  EXPECT_EQ(run.Get("t").values, (std::vector<double>{0, 1e-3, 2.5e-3}));
  EXPECT_EQ(run.Get("y").values, (std::vector<double>{1.5, -200, 0.5}));
  EXPECT_EQ(run.source_lines, (std::vector<std::size_t>{4, 7, 8}));
  EXPECT_NO_THROW(run.Validate());
}

TEST(CsvParse, NanAndInfTextAreValues) {
  const LoggedRun run = ParseCsv("t,y\n0,nan\n1,-inf\n2,Infinity\n3,+inf\n", "x.csv");
  const std::vector<double>& y = run.Get("y").values;
  EXPECT_TRUE(std::isnan(y[0]));
  EXPECT_EQ(y[1], -INFINITY);
  EXPECT_EQ(y[2], INFINITY);
  EXPECT_EQ(y[3], INFINITY);
  EXPECT_THROW(run.Validate(), std::invalid_argument);
}

TEST(CsvParse, Scalars) {
  const LoggedRun run = ParseCsv(
      "# adaptune logged run\n#scalar a=1\n# scalar  b_2 =  -2.5e-3 \n# scalars are fun\n"
      "t\n0\n# scalar late = 7\n",
      "x.csv");
  EXPECT_EQ(run.scalars.size(), 3u);
  EXPECT_EQ(run.scalars.at("a"), 1.0);
  EXPECT_EQ(run.scalars.at("b_2"), -2.5e-3);
  EXPECT_EQ(run.scalars.at("late"), 7.0);
}

TEST(CsvParse, HeaderOnlyGivesEmptyChannels) {
  const LoggedRun run = ParseCsv("t [s],y\n", "x.csv");
  EXPECT_EQ(run.channels.size(), 2u);
  EXPECT_EQ(run.NumSamples(), 0u);
}

TEST(CsvErrors, Messages) {
  EXPECT_EQ(ParseError(" \n\r\n"),
            "x.csv: empty file; expected a header line such as `t [s],y [m]`");
  EXPECT_EQ(ParseError("t,y\n0,\n"),
            "x.csv: line 2, column 2 (channel `y`): empty field; expected a number");
  EXPECT_EQ(ParseError("t,y\n0,1x\n"),
            "x.csv: line 2, column 2 (channel `y`): cannot parse `1x` as a number; expected a "
            "decimal number such as 0.001 or -1.5e-3");
  EXPECT_EQ(ParseError("t,y\n0,0x10\n"),
            "x.csv: line 2, column 2 (channel `y`): cannot parse `0x10` as a number; expected a "
            "decimal number such as 0.001 or -1.5e-3");
  EXPECT_EQ(ParseError("t,y\n0,++1\n"),
            "x.csv: line 2, column 2 (channel `y`): cannot parse `++1` as a number; expected a "
            "decimal number such as 0.001 or -1.5e-3");
  EXPECT_TRUE(Contains(ParseError("t,y\n1e999,1\n"),
                       "x.csv: line 2, column 1 (channel `t`): `1e999` is out of the range of a "
                       "double"));
  EXPECT_EQ(ParseError("t,y\n0,1,\n"),
            "x.csv: line 2: 3 fields in `0,1,`, expected 2 (one per channel: t, y)");
  EXPECT_EQ(ParseError("t,y\n\n0\n"),
            "x.csv: line 3: 1 field in `0`, expected 2 (one per channel: t, y)");
  EXPECT_EQ(ParseError("t,,y\n"),
            "x.csv: line 1, column 2: empty channel name in header `t,,y`; expected NAME or "
            "NAME [UNIT]");
  EXPECT_EQ(ParseError("t,y [m\n"),
            "x.csv: line 1, column 2: malformed header field `y [m`; expected NAME or NAME "
            "[UNIT]");
  EXPECT_EQ(ParseError("t,y [m] z\n"),
            "x.csv: line 1, column 2: malformed header field `y [m] z`; expected NAME or NAME "
            "[UNIT]");
  EXPECT_EQ(ParseError("t,y,t [s]\n"),
            "x.csv: line 1, column 3: duplicate channel name `t` in header; expected distinct "
            "names");
  EXPECT_EQ(ParseError("# scalar k\nt\n"),
            "x.csv: line 1: malformed scalar comment `# scalar k`; expected `# scalar NAME = "
            "VALUE`");
  EXPECT_EQ(ParseError("# scalar k = fast\nt\n"),
            "x.csv: line 1: scalar `k`: cannot parse `fast` as a number; expected `# scalar NAME "
            "= VALUE` with a decimal VALUE");
  EXPECT_EQ(ParseError("# scalar k = 1\n# scalar k = 2\nt\n"),
            "x.csv: line 2: scalar `k` is defined twice; expected one `# scalar NAME = VALUE` "
            "comment per scalar");
}

TEST(CsvErrors, LongLinesAreShortenedInMessages) {
  std::string row = "0";
  for (int i = 0; i < 100; ++i) row += ",1";
  const std::string message = ParseError("t,y\n" + row + "\n");
  EXPECT_TRUE(Contains(message, "x.csv: line 2: 101 fields in `0,1,1,"));
  EXPECT_TRUE(Contains(message, "...`, expected 2"));
  EXPECT_LT(message.size(), 160u);
}

TEST(CsvFormat, Layout) {
  LoggedRun run;
  run.Add("t", "s", {0, 0.001});
  run.Add("y", "", {1.0 / 3.0, -2});
  run.scalars["k"] = 0.1;
  EXPECT_EQ(FormatCsv(run),
            "# adaptune logged run\n"
            "# scalar k = 0.10000000000000001\n"
            "t [s],y\n"
            "0,0.33333333333333331\n"
            "0.001,-2\n");
}

TEST(CsvFormat, RejectsWhatCannotBeRepresented) {
  EXPECT_TRUE(Contains(FormatError(LoggedRun()), "cannot write a run without channels"));
  auto one = [](const std::string& name, const std::string& unit) {
    LoggedRun run;
    run.channels.push_back(Channel{name, unit, {1}});
    return run;
  };
  EXPECT_TRUE(Contains(FormatError(one("a,b", "")), "channel name `a,b` to CSV: contains"));
  EXPECT_TRUE(Contains(FormatError(one("a", "m]")), "unit `m]` of channel `a` to CSV"));
  EXPECT_TRUE(Contains(FormatError(one(" a", "")), "leading or trailing blanks"));
  EXPECT_TRUE(Contains(FormatError(one("#a", "")), "starts with `#`"));
  EXPECT_TRUE(Contains(FormatError(one("", "")), "empty name"));
  EXPECT_TRUE(Contains(FormatError(one("12", "")), "every channel name is a number"));
  LoggedRun ragged = one("t", "s");
  ragged.channels.push_back(Channel{"y", "", {1, 2}});
  EXPECT_TRUE(Contains(FormatError(ragged), "channel `y` with 2 samples to CSV; expected 1"));
  LoggedRun bad_scalar = one("t", "s");
  bad_scalar.scalars["a b"] = 1;
  EXPECT_TRUE(Contains(FormatError(bad_scalar), "cannot write scalar `a b` to CSV"));
}

}  // namespace
}  // namespace adaptune
