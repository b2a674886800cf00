// docs/faults.md holds the table generated from firmware/faults.hpp (jointctl faults).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tools/can/can_text.hpp"

namespace {

TEST(FaultDocs, TheDocHasTheTableOfFaultsHpp) {
  std::ifstream in(JTF_SOURCE_DIR "/docs/faults.md");
  std::stringstream s;
  s << in.rdbuf();
  const std::string doc = s.str();
  const std::string begin = "<!-- faults:begin -->\n", end = "<!-- faults:end -->";
  const auto a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), jtf::can::markdown_fault_table())
      << "regenerate: jointctl faults";
}

}  // namespace
