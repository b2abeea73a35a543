// Figures (--plot), the HTML report (--html, pipeline's index.html) and the progress line: valid
// SVG/PNG files, byte-identical SVGs for the same input, units on every axis, the report
// rendered by headless Chromium with every image loaded.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>

#include "cli/progress.h"
#include "data/plot/plot_writer.h"
#include "data/sim_figures.h"
#include "design/design_figures.h"
#include "identify/identify_figures.h"
#include "tests/cli/cli_test_util.h"
#include "tests/run_binary.h"

namespace adaptune::cli::testing {
namespace {

namespace fs = std::filesystem;

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// A PNG's width and height from its IHDR chunk (0, 0 when the signature or IHDR is missing).
std::pair<unsigned, unsigned> PngSize(const std::string& bytes) {
  if (bytes.size() < 24 || !StartsWith(bytes, "\x89PNG\r\n\x1a\n") ||
      bytes.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&](std::size_t at) {
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

// Distinct byte values in the inflated IDAT data of a PNG: a blank (single-colour) image has
// only a handful (filter bytes, one colour), a rendered page many.
std::size_t DistinctPixelBytes(const std::string& png) {
  std::string idat;
  for (std::size_t at = 8; at + 8 <= png.size();) {
    unsigned len = 0;
    for (int i = 0; i < 4; ++i) len = (len << 8) | static_cast<unsigned char>(png[at + i]);
    const std::string type = png.substr(at + 4, 4);
    if (type == "IDAT") idat += png.substr(at + 8, len);
    at += 12 + len;
  }
  std::string raw(64u << 20, '\0');
  uLongf n = raw.size();
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &n,
                 reinterpret_cast<const Bytef*>(idat.data()), idat.size()) != Z_OK)
    return 0;
  std::set<unsigned char> seen(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(n));
  return seen.size();
}

::testing::AssertionResult ValidImage(const fs::path& path) {
  const std::string bytes = ReadText(path.string());
  if (path.extension() == ".svg") {
    if (StartsWith(bytes, "<?xml") && bytes.find("<svg") != std::string::npos &&
        bytes.find("</svg>") != std::string::npos)
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << path << " is not an SVG document";
  }
  if (path.extension() == ".png") {
    const auto [w, h] = PngSize(bytes);
    if (w > 0 && h > 0) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << path << " is not a PNG image";
  }
  return ::testing::AssertionFailure() << path << ": not an image name";
}

std::vector<std::string> ImageFiles(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".svg" || e.path().extension() == ".png")
      names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

// Every axis label names its unit in brackets; every panel has a title.
::testing::AssertionResult LabelledWithUnits(const std::vector<plot::Figure>& figures) {
  for (const auto& f : figures)
    for (const auto& p : f.panels) {
      if (p.title.empty())
        return ::testing::AssertionFailure() << f.name << ": a panel has no title";
      for (const std::string* l : {&p.y_label, &p.x_label}) {
        if (l == &p.x_label && !p.x_categories.empty()) continue;
        if (!std::regex_search(*l, std::regex("\\[[^\\]]+\\]")))
          return ::testing::AssertionFailure()
                 << f.name << ", panel '" << p.title << "': label '" << *l << "' has no [unit]";
      }
    }
  return ::testing::AssertionSuccess();
}

plot::Figure LineFigure() {
  plot::Figure f;
  f.name = "line";
  plot::Panel p;
  p.title = "a line";
  p.x_label = "time [s]";
  p.y_label = "position [m]";
  plot::Series s;
  s.label = "q";
  for (int k = 0; k <= 100; ++k) {
    s.x.push_back(0.01 * k);
    s.y.push_back(std::sin(0.1 * k));
  }
  p.series.push_back(s);
  f.panels.push_back(p);
  return f;
}

TEST(Plots, SvgIsByteIdenticalWhenDrawnTwiceAndPngIsValid) {
  const fs::path dir = TestDir();
  const plot::Figure f = LineFigure();
  plot::DrawFigure(f, (dir / "a.svg").string(), plot::ImageFormat::kSvg);
  plot::DrawFigure(f, (dir / "b.svg").string(), plot::ImageFormat::kSvg);
  plot::DrawFigure(f, (dir / "a.png").string(), plot::ImageFormat::kPng);
  EXPECT_TRUE(ValidImage(dir / "a.svg"));
  EXPECT_TRUE(ValidImage(dir / "a.png"));
  EXPECT_EQ(ReadText((dir / "a.svg").string()), ReadText((dir / "b.svg").string()));
  EXPECT_EQ(PngSize(ReadText((dir / "a.png").string())), std::make_pair(960u, 480u));
  EXPECT_GT(DistinctPixelBytes(ReadText((dir / "a.png").string())), 8u);
}

TEST(Plots, SeriesOfUnequalSizesIsRefusedNamingIt) {
  plot::Figure f = LineFigure();
  f.panels[0].series[0].y.pop_back();
  try {
    plot::WriteFigures({f}, (TestDir() / "out").string());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(Has(e.what(), "series 'q': 101 x, 100 y")) << e.what();
    EXPECT_TRUE(Has(e.what(), "expected as many x as y"));
  }
  EXPECT_FALSE(fs::exists(TestDir() / "out"));
}

// r(k)/r(0) of the alternating sequence +1, -1, ... (mean 0, N even) is (-1)^k (N - k) / N.
TEST(Plots, ResidualAutocorrelationOfAnAlternatingSequence) {
  std::vector<double> e;
  for (int k = 0; k < 100; ++k) e.push_back(k % 2 ? -1.0 : 1.0);
  const std::vector<double> r = ResidualAutocorrelation(e, 3);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(r[0], 1.0);
  EXPECT_DOUBLE_EQ(r[1], -0.99);
  EXPECT_DOUBLE_EQ(r[2], 0.98);
  EXPECT_DOUBLE_EQ(r[3], -0.97);
  EXPECT_TRUE(ResidualAutocorrelation({1.0}, 3).empty());
}

TEST(Plots, ProgressTextEstimatesTheTimeLeft) {
  EXPECT_EQ(ProgressText(40, 200, 0.5, 10.0),
            "evaluations 40/200 (20 %), best 0.5, 10.0 s elapsed, ~40.0 s left");
  // A wall-clock budget of 20 s leaves at most 10 s.
  EXPECT_EQ(ProgressText(40, 200, 0.5, 10.0, 20.0),
            "evaluations 40/200 (20 %), best 0.5, 10.0 s elapsed, ~10.0 s left");
  EXPECT_EQ(ProgressText(3, 0, HUGE_VAL, 75.0),
            "evaluations 3, no feasible point yet, 1 min 15 s elapsed");
}

TEST(Plots, FigureBuildersLabelEveryAxisWithItsUnit) {
  SimulationLog log;
  log.names = {"t", "e_x", "F_cmd", "M_hat"};
  log.units = {"s", "m", "N", "kg"};
  log.columns = {{0, 1, 2}, {0.1, 0.0, -0.1}, {1, 2, 3}, {1.0, 1.1, 1.2}};
  const auto sim = plot::SimulationFigures({{"a", &log}, {"b", &log}});
  ASSERT_EQ(sim.size(), 3u);
  EXPECT_EQ(sim[0].panels[0].series.size(), 2u);  // overlaid
  EXPECT_TRUE(LabelledWithUnits(sim));

  IdentificationResult res;
  RunOutcome run;
  run.traces.push_back({"run axis 0", "N", {0, 1, 2, 3}, {1, 2, 3, 4}, {1.1, 1.9, 3.2, 3.9}});
  res.runs = {run};
  res.idim.fit.parameters.push_back({"M", "kg", 2.0, 0.1});
  const auto id = IdentificationFigures(res);
  ASSERT_EQ(id.size(), 4u);
  EXPECT_TRUE(LabelledWithUnits(id));

  PoleAnalysis a;
  Pole p;
  p.re = -3;
  p.im = 4;
  a.poles = {p};
  EXPECT_TRUE(LabelledWithUnits({PoleMapFigure({a}, {10.0, 0.5}, "poles_map", "poles")}));
}

TEST(Plots, SimulateOverlaysConfigsAndDrawsTheSameFiguresTwice) {
  const fs::path dir = TestDir();
  const std::vector<std::string> base = {"simulate", Example("rt_robot_ch3_case1_pd.yaml"),
                                         Example("rt_robot_ch3_case2_adaptive_0pct.yaml")};
  const CliResult plain = RunCli(base);
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCli(args);
  };
  const CliResult a = with({"--plot", (dir / "a").string()});
  const CliResult b = with({"--plot", (dir / "b").string(), "--html", (dir / "h").string()});
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, plain.out);  // the printed report is unchanged by --plot
  const std::vector<std::string> files = ImageFiles(dir / "a");
  EXPECT_EQ(files, (std::vector<std::string>{"simulate_commands.png", "simulate_commands.svg",
                                             "simulate_errors.png", "simulate_errors.svg",
                                             "simulate_estimates.png", "simulate_estimates.svg"}));
  EXPECT_EQ(ImageFiles(dir / "b"), files);
  for (const auto& f : files) {
    EXPECT_TRUE(ValidImage(dir / "a" / f));
    if (f.ends_with(".svg")) {
      EXPECT_EQ(ReadText((dir / "a" / f).string()), ReadText((dir / "b" / f).string())) << f;
    }
  }
  const std::string html = ReadText((dir / "h" / "index.html").string());
  EXPECT_TRUE(Has(html, "<img src=\"simulate_errors.svg\""));
  EXPECT_EQ(html.find("<script"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
}

TEST(Plots, PolesDrawsTimeAndGammaSweeps) {
  const fs::path dir = TestDir();
  const CliResult t =
      RunCli({"poles", Example("poles_app_f_x.yaml"), "--sweep-time", "0:1:5", "--mode", "adaptive",
              "--plot", (dir / "t").string(), "--omega-max", "200", "--zeta-min", "0.5"});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(ImageFiles(dir / "t"), (std::vector<std::string>{"poles_map.png", "poles_map.svg"}));
  const CliResult g = RunCli({"poles", Example("poles_app_f_x.yaml"), "--at", "0.01",
                              "--sweep-gamma", "0", "--plot", (dir / "g").string()});
  ASSERT_EQ(g.code, 0) << g.err;
  const std::vector<std::string> files = ImageFiles(dir / "g");
  EXPECT_EQ(files, (std::vector<std::string>{"poles_gamma_loci.png", "poles_gamma_loci.svg",
                                             "poles_gamma_sweep.png", "poles_gamma_sweep.svg"}));
  for (const auto& f : files) EXPECT_TRUE(ValidImage(dir / "g" / f));
}

TEST(Plots, PlotFolderThatIsAFileIsRefusedBeforeTheRun) {
  const fs::path dir = TestDir();
  WriteText(dir / "file", "x\n");
  const CliResult r = RunCli(
      {"poles", Example("poles_app_f_x.yaml"), "--at", "0.01", "--plot", (dir / "file").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(Has(r.err, "--plot " + (dir / "file").string() + ": exists and is not a folder"));
}

TEST(Plots, PlotFolderUnderAFileIsRefusedBeforeAnyOtherOutputIsWritten) {
  // The folder is missing and cannot be created (its parent is a file): refused before the run,
  // so the log of -o is not written either (all or nothing).
  const fs::path dir = TestDir();
  WriteText(dir / "file", "x\n");
  const std::string log = (dir / "log.csv").string();
  const CliResult r = RunCli({"simulate", Example("rt_robot_ch3_case1_pd.yaml"), "-o", log,
                              "--plot", (dir / "file" / "plots").string()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(Has(r.err, (dir / "file").string() + " is not a folder")) << r.err;
  EXPECT_FALSE(fs::exists(log));
}

// The pipeline's index.html: every <img> names an existing valid SVG with a PNG beside it, no
// script and no network reference; headless Chromium (skipped when absent) renders a non-blank
// page with every image loaded.
TEST(Plots, PipelineReportRendersInHeadlessChromiumWithEveryImage) {
  const fs::path dir = TestDir() / "out";
  const CliResult r = RunCli({"pipeline", Example("pipeline_xy_table.yaml"), "-d", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = ReadText((dir / "index.html").string());
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  const std::regex img("<img src=\"([^\"]+)\"");
  int images = 0;
  std::set<std::string> kinds;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator();
       ++it) {
    const fs::path svg = dir / (*it)[1].str();
    EXPECT_TRUE(ValidImage(svg));
    EXPECT_TRUE(ValidImage(fs::path(svg).replace_extension(".png")));
    kinds.insert(svg.stem().string().substr(0, svg.stem().string().find('_')));
    ++images;
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"design", "identify", "poles", "simulate"}));
  const std::regex link("<a href=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it)
    EXPECT_TRUE(fs::is_regular_file(dir / (*it)[1].str())) << (*it)[1].str();

  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "chromium is not installed";
  // A copy with a load handler (the report itself has no script) counts the loaded images.
  WriteText(dir / "check.html",
            html +
                "<script>window.addEventListener('load',()=>{const i=[...document.images];"
                "document.body.dataset.loaded=i.filter(x=>x.complete&&x.naturalWidth>0)"
                ".length+'/'+i.length;})</script>\n");
  const std::string chromium = "/usr/bin/chromium --headless --no-sandbox --disable-gpu ";
  auto run = [](const std::string& cmd) {
    std::string out;
    FILE* pipe = ::popen((cmd + " 2>/dev/null").c_str(), "r");
    if (!pipe) return out;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof(buf), pipe)) > 0;) out.append(buf, n);
    ::pclose(pipe);
    return out;
  };
  const std::string dom =
      run(chromium + "--dump-dom 'file://" + (dir / "check.html").string() + "'");
  const std::string all = std::to_string(images);
  EXPECT_TRUE(Has(dom, "data-loaded=\"" + all + "/" + all + "\"")) << dom.substr(0, 400);
  run(chromium + "--window-size=1000,1400 --screenshot='" + (dir / "shot.png").string() +
      "' 'file://" + (dir / "index.html").string() + "'");
  const std::string shot = ReadText((dir / "shot.png").string());
  EXPECT_EQ(PngSize(shot), std::make_pair(1000u, 1400u));
  EXPECT_GT(DistinctPixelBytes(shot), 32u);
}

}  // namespace
}  // namespace adaptune::cli::testing
