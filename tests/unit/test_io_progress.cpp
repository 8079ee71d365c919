// The progress reporter: plain lines when not on a terminal, one rewritten line on a terminal, and an
// ETA from the elapsed time and the fraction done.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "io/progress.h"

using rockdem::ProgressReporter;
using rockdem::ProgressState;

namespace {
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}
ProgressState state(double strain) {
  ProgressState s;
  s.step = 1000;
  s.strain = strain;
  s.stress = 1.5e8;
  s.ae_count = 42;
  s.fraction = strain / 0.01;
  return s;
}
}  // namespace

TEST(IoProgress, LineNamesStrainStressAeAndEta) {
  const std::string l = ProgressReporter::line(state(0.005), 10.0);
  EXPECT_NE(l.find("strain 5.000e-03"), std::string::npos) << l;
  EXPECT_NE(l.find("150.00 MPa"), std::string::npos) << l;
  EXPECT_NE(l.find("AE      42"), std::string::npos) << l;
  EXPECT_NE(l.find("ETA 10s"), std::string::npos) << l;  // half done after 10 s: 10 s to go
  EXPECT_NE(ProgressReporter::line(state(0.0), 3.0).find("ETA ?"), std::string::npos);
  // A run that may stop early (before its peak nobody knows where it will fail) shows the ETA as a bound.
  auto bound = state(0.005);
  bound.upper_bound = true;
  EXPECT_NE(ProgressReporter::line(bound, 10.0).find("ETA <= 10s"), std::string::npos);
}

TEST(IoProgress, PlainLinesWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressReporter p(f, 0.0, ProgressReporter::Style::Auto);  // a file is not a terminal
    EXPECT_FALSE(p.terminal());
    p.update(state(0.001));
    p.update(state(0.002));
    p.finish(state(0.003));
  }
  const std::string out = contents(f);
  std::fclose(f);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3) << out;
  EXPECT_EQ(out.find('\r'), std::string::npos) << out;
}

TEST(IoProgress, OneRewrittenLineOnATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressReporter p(f, 1e9, ProgressReporter::Style::Terminal, 1e9);
    p.update(state(0.001));  // the first report is printed at once
    p.update(state(0.002));  // not yet due: skipped
    p.finish(state(0.003));
  }
  const std::string out = contents(f);
  std::fclose(f);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\r'), 2) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;  // only the final report ends the line
  EXPECT_EQ(out.back(), '\n');
  EXPECT_NE(out.find("\x1b[K"), std::string::npos);
}

// The genesis's line (issue 19): stage, porosity, unbalanced ratio, wall stress, and an ETA from the cost
// model's expected steps with the most it can take at the step bound. 2000 of 8000 expected steps in 10 s:
// ETA 30 s; the bound of 24000 steps is 22000 steps = 110 s away at that rate.
TEST(IoProgress, GenesisLineShowsStagePorosityRatioAndEta) {
  rockdem::GenesisProgressState g;
  g.stage = "stabilisation";
  g.step = 2000;
  g.expected_steps = 8000;
  g.step_bound = 24000;
  g.porosity = 0.4012;
  g.unbalanced_ratio = 0.0123;
  g.wall_stress = 1.1e6;
  const std::string l = ProgressReporter::line(g, 10.0);
  for (const char* part : {"genesis: stabilisation", "step    2000", "porosity 0.4012", "unbalanced 0.0123",
                           "wall stress 1.100 MPa", "elapsed 10s", "ETA ~30s", "<= 1m50s at the step bound 24000"})
    EXPECT_NE(l.find(part), std::string::npos) << part << " not in: " << l;
  // Past the expected steps the ETA does not go negative (the fraction is capped below 1).
  g.step = 9000;
  EXPECT_EQ(ProgressReporter::line(g, 10.0).find("ETA ~?"), std::string::npos);
  // Plain lines, at most one per interval, and the final one always.
  std::FILE* f = std::tmpfile();
  ProgressReporter r(f, 3600.0, ProgressReporter::Style::Plain);
  r.update(g);
  r.update(g);
  r.finish(g);
  const std::string out = contents(f);
  std::fclose(f);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;
}
