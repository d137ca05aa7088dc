// The pieces of the structural-model SDK a model is written with: the sine excitation a sweep
// retunes (services/structure/sine_excitation.h) and the checkpoint header
// (services/structure/binary_io.h).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "structure/binary_io.h"
#include "structure/sine_excitation.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

double value(const SineExcitation& s, double t) {
  return s.amplitude * std::sin(kTwoPi * s.frequency * t + s.phase);
}
double rate(const SineExcitation& s, double t) {
  return kTwoPi * s.frequency * s.amplitude * std::cos(kTwoPi * s.frequency * t + s.phase);
}

// A sweep step at t keeps the sine and its slope's sign continuous there: with the amplitude
// unchanged the value is the same before and after, and the new frequency holds from t on.
// Tolerance: a few ulps of arguments 2 pi f t up to 1.4e3 rad, ~1e-12 rad, times amplitude 3.
TEST(SineExcitation, RetuneKeepsTheSineContinuous) {
  for (const double t : {0.0, 0.013, 1.7, 9.25}) {
    SineExcitation s{3, 19, 0.4};
    const double before = value(s, t), slope_before = rate(s, t);
    s.retune(3, 23.5, t);
    EXPECT_EQ(s.amplitude, 3);
    EXPECT_EQ(s.frequency, 23.5);
    EXPECT_NEAR(value(s, t), before, 1e-11) << "t = " << t;
    EXPECT_GT(rate(s, t) * slope_before, 0) << "t = " << t;
    EXPECT_LE(std::fabs(s.phase), M_PI) << "t = " << t;
  }
}

// The amplitude scales the continued sine; the same frequency leaves the phase as it was.
TEST(SineExcitation, RetuneScalesTheAmplitudeAndKeepsThePhaseAtTheSameFrequency) {
  SineExcitation s{2, 15, -1.1};
  const double before = value(s, 0.37);
  s.retune(5, 15, 0.37);
  EXPECT_EQ(s.phase, -1.1);
  EXPECT_NEAR(value(s, 0.37), 2.5 * before, 1e-12);
}

TEST(SineExcitation, DescribedAsTheModelReportsIt) {
  const Excitation e = SineExcitation{0.5, 12, 0.25}.described("m/s^2");
  EXPECT_EQ(e.amplitude, 0.5);
  EXPECT_EQ(e.frequency, 12);
  EXPECT_EQ(e.phase, 0.25);
  EXPECT_EQ(e.unit, "m/s^2");
}

std::string restore_error(const std::string& bytes, const char* model = "test",
                          const char* article = "a") {
  std::stringstream in(bytes);
  try {
    read_checkpoint_header(in, "pdsim-test-checkpoint-1", model, article);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The header is the magic with its NUL (the layout every existing checkpoint has); what follows
// it reads back where it was written.
TEST(CheckpointHeader, RoundTrip) {
  std::stringstream io;
  write_checkpoint_header(io, "pdsim-test-checkpoint-1");
  put(io, 2.5);
  EXPECT_EQ(io.str().substr(0, 24), std::string("pdsim-test-checkpoint-1", 24));
  EXPECT_EQ(io.str().size(), 24u + sizeof(double));
  read_checkpoint_header(io, "pdsim-test-checkpoint-1", "test");
  double v = 0;
  get(io, &v);
  EXPECT_TRUE(io);
  EXPECT_EQ(v, 2.5);
}

// Another model's checkpoint, a newer version, a truncated header, a missing NUL: each refused
// with the message that names the model and the header it expects.
TEST(CheckpointHeader, WrongHeaderIsRefusedByName) {
  const std::string message =
      "test restore: not a test checkpoint (expected header `pdsim-test-checkpoint-1`)";
  EXPECT_EQ(restore_error(std::string("pdsim-sdof-checkpoint-1", 24)), message);
  EXPECT_EQ(restore_error(std::string("pdsim-test-checkpoint-2", 24)), message);
  EXPECT_EQ(restore_error("pdsim-test-check"), message);
  EXPECT_EQ(restore_error(""), message);
  EXPECT_EQ(restore_error("pdsim-test-checkpoint-1x"), message);
  EXPECT_EQ(restore_error("", "sdof", "an"),
            "sdof restore: not an sdof checkpoint (expected header `pdsim-test-checkpoint-1`)");
  EXPECT_EQ(restore_error(std::string("pdsim-test-checkpoint-1", 24)), "");
}

}  // namespace
}  // namespace pdsim
