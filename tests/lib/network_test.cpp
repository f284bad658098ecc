#include <gtest/gtest.h>

#include <filesystem>

#include "mightysim/core/error.hpp"
#include "mightysim/core/rng.hpp"
#include "mightysim/nn/network.hpp"

namespace mightysim {
namespace {

TEST(Network, ForwardPassMatchesHandComputedValues) {
  // 6 inputs x 2 hidden x 2 outputs, no delay. Inputs (1, 0.5, -0.5, -1, 1, -1).
  // hidden0 = sigmoid(0.1*1 + 0.2*0.5 + 0.3*-0.5 + 0.4*-1 + 0.5*1 + 0.6*-1) = sigmoid(-0.45)
  // hidden1 = sigmoid(-0.1*1 + ... + 0) = sigmoid(-0.1)
  // out0 = sigmoid(1*h0 - 1*h1), out1 = sigmoid(0.5*h0 + 2*h1).
  // Values from: python3 -c "import math; s=lambda x:1/(1+math.exp(-x)); h0=s(-0.45); h1=s(-0.1);
  //              print(repr(s(h0-h1)), repr(s(0.5*h0+2*h1)))"
  Weights w{{2, 0, false},
            {0.1, -0.1, 0.2, 0, 0.3, 0, 0.4, 0, 0.5, 0, 0.6, 0, 1.0, 0.5, -1.0, 2.0}};
  const std::vector<double> in = {1, 0.5, -0.5, -1, 1, -1};
  const auto out = forward_reference(w, in);
  EXPECT_NEAR(out[0], 0.4785980734246851, 1e-15);
  EXPECT_NEAR(out[1], 0.7585455501488867, 1e-15);
}

TEST(Network, ShapeCountsMatchThePaper) {
  EXPECT_EQ(NetworkShape::from({14, 0, false}).weight_count(), 112);
  EXPECT_EQ(NetworkShape::from({14, 1, false}).weight_count(), 140);
  EXPECT_EQ(NetworkShape::from({14, 2, false}).weight_count(), 168);
  EXPECT_EQ(NetworkShape::from({14, 2, true}).inputs(), 11);
}

TEST(WeightsFile, RoundTripsBitForBit) {
  for (const NetworkConfig nc :
       {NetworkConfig{14, 0, false}, NetworkConfig{14, 2, false}, NetworkConfig{3, 1, true}}) {
    Weights w{NetworkShape::from(nc), {}};
    Rng rng(nc.delay + 10);
    for (int i = 0; i < w.shape.weight_count(); ++i)
      w.values.push_back(rng.uniform(-1e3, 1e3) * rng.uniform01());
    w.values[0] = 1e-300;
    w.values[1] = -0.1;
    const auto path = std::filesystem::temp_directory_path() / "mightysim_roundtrip.weights";
    write_weights(path, w);
    const Weights back = read_weights(path);
    EXPECT_EQ(back.shape, w.shape);
    EXPECT_EQ(back.values, w.values);
    std::filesystem::remove(path);
  }
}

TEST(WeightsFile, HeaderAndRowsFollowTheListingFormat) {
  const Weights w{{2, 1, false}, std::vector<double>(8 * 2 + 2 * 2, 0.25)};
  const std::string text = format_weights(w);
  EXPECT_EQ(text.substr(0, text.find('\n')), "6 2 2 1");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 8 + 2);
  const Weights b{{2, 0, true}, std::vector<double>(7 * 2 + 2 * 2, 1.0)};
  EXPECT_EQ(format_weights(b).substr(0, 9), "6 2 2 0 1");
}

TEST(WeightsFile, MalformedFilesNameTheFileAndLine) {
  const auto expect_error = [](const std::string& text, const std::string& fragment) {
    try {
      parse_weights(text, "w.txt");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error("", "w.txt: empty");
  expect_error("6 1 2 0\n1\n1\n1\n1\n1\n1 2\n", "w.txt: expected 7 weight rows");
  expect_error("6 1 2 0\n1\n1\n1\n1\n1\nx\n1 2\n", "w.txt:7: 'x' is not a number");
  expect_error("6 1 2 0\n1\n1\n1\n1\n1\nnan\n1 2\n", "w.txt:7: 'nan' is not a finite number");
  expect_error("6 1 2 0\n1\n1\n1\n1\n1\n1 1\n1 2\n", "w.txt:7: expected 1 numbers, found 2");
  expect_error("5 1 2 0\n", "mightysim networks have 6 and 2");
  expect_error("6 1.5 2 0\n", "not a valid count");
  expect_error("6 1 2 0 7\n", "bias field");
  // CR line ends and blank lines are fine.
  const Weights ok = parse_weights("6 1 2 0\r\n1\r\n\r\n1\n1\n1\n1\n1\n1 2\n", "w.txt");
  EXPECT_EQ(ok.values.size(), 8u);
}

}  // namespace
}  // namespace mightysim
