#include "mcb/core/printable.h"

#include <gtest/gtest.h>

namespace mcb {
namespace {

bool HasControl(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7F) return true;
  return false;
}

TEST(Printable, EscapesControlCharactersSoTheTextStaysOneLineWithoutTerminalEscapes) {
  EXPECT_EQ(Printable("a\nb\r\tc"), "a\\nb\\r\\tc");
  EXPECT_EQ(Printable("\x1b[31mred"), "\\x1b[31mred");
  EXPECT_EQ(Printable(std::string("nul\0x", 5)), "nul\\x00x");
  EXPECT_EQ(Printable("del\x7f"), "del\\x7f");
  EXPECT_EQ(Printable("\xc2\x9b" "2J"), "\\u009b2J");  // C1 CSI in UTF-8
  EXPECT_EQ(Printable("\x9b" "2J"), "\\x9b2J");        // a lone byte that is not UTF-8
  EXPECT_EQ(Printable("\xc0\xaf"), "\\xc0\\xaf");      // an overlong encoding
  EXPECT_FALSE(HasControl(Printable(std::string("\x00\x01\x1f\x7f\n", 5))));
}

TEST(Printable, KeepsPrintableTextAndUtf8AndIsIdempotent) {
  EXPECT_EQ(Printable("rail-ekf: /filter/x = 1e-09"), "rail-ekf: /filter/x = 1e-09");
  EXPECT_EQ(Printable("Ünïcödé ✓ 𝄞"), "Ünïcödé ✓ 𝄞");
  const std::string once = Printable("x\ny\x1b");
  EXPECT_EQ(Printable(once), once);
}

}  // namespace
}  // namespace mcb
