// SHA-256 against the FIPS 180-2 example vectors and coreutils' sha256sum.
#include "mightysim/core/sha256.hpp"

#include <gtest/gtest.h>

#include "mightysim/core/error.hpp"
#include "support.hpp"

namespace mightysim {
namespace {

TEST(Sha256, FipsExampleVectors) {
  // FIPS 180-2, appendix B (also `printf %s TEXT | sha256sum`).
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesGiveTheDigestOfTheWhole) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += static_cast<char>(i * 7 + 3);
  const std::string whole = sha256_hex(text);
  // Every split point around the 64-byte block and the 56-byte padding boundaries.
  for (const std::size_t cut : {0, 1, 55, 56, 57, 63, 64, 65, 119, 120, 128, 999, 1000}) {
    Sha256 hash;
    hash.update(std::string_view(text).substr(0, cut));
    hash.update(std::string_view(text).substr(cut));
    EXPECT_EQ(hash.hex_digest(), whole) << cut;
  }
  // Lengths around the padding boundary, against each other's prefix property: all distinct.
  EXPECT_NE(sha256_hex(text.substr(0, 55)), sha256_hex(text.substr(0, 56)));
}

TEST(Sha256, FileDigestIsWhatSha256sumPrints) {
  // The binary itself: several MB, many blocks, an odd length.
  const slurm_test::Result r = slurm_test::run_program({"sha256sum", slurm_test::kBinary});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(sha256_file_hex(slurm_test::kBinary), r.output.substr(0, 64));
  for (const std::size_t length : {0, 55, 56, 64, 1000}) {
    const auto file = slurm_test::scratch("sha") / "data";
    slurm_test::write_text(file, std::string(length, 'x'));
    const slurm_test::Result s = slurm_test::run_program({"sha256sum", file.string()});
    EXPECT_EQ(sha256_file_hex(file), s.output.substr(0, 64)) << length;
  }
  EXPECT_THROW(sha256_file_hex("/nonexistent/file"), InputError);
}

}  // namespace
}  // namespace mightysim
