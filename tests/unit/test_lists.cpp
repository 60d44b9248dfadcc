// SPDX-License-Identifier: MIT
// Comma-separated number lists (io/lists.hpp): values in order, and every bad entry refused by name.
#include <string>
#include <vector>

#include "icedem/io/lists.hpp"
#include "support/doctest_config.hpp"

namespace io = icedem::io;

namespace {

/// The message parse_list throws for text, or "" when it accepts it.
std::string refusal(const std::string& text) {
  try {
    (void)io::parse_list(text, "thicknesses", io::above(0.0).upto(10.0), "m");
  } catch (const io::ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("parse_list reads the numbers in order, blanks around entries ignored") {
  const auto hs = io::parse_list("0.1, 0.15,\t0.2 ", "thicknesses", io::above(0.0).upto(10.0), "m");
  CHECK(hs == std::vector<double>{0.1, 0.15, 0.2});
  CHECK(io::parse_list("10", "thicknesses", io::above(0.0).upto(10.0), "m") == std::vector<double>{10.0});
}

TEST_CASE("parse_list refuses an empty, malformed, out-of-range or repeated entry, naming key and range") {
  const std::string negative = refusal("0.1,-0.2");
  CHECK(negative.find("parameter thicknesses = \"0.1,-0.2\"") != std::string::npos);
  CHECK(negative.find("entry -0.2 is out of range") != std::string::npos);
  CHECK(negative.find(io::above(0.0).upto(10.0).to_string("m")) != std::string::npos);
  CHECK(refusal("0.1,,0.2").find("entry 2 is empty") != std::string::npos);
  CHECK(refusal("0.1m").find("entry \"0.1m\" is not a number") != std::string::npos);
  CHECK(refusal("0.1,0.1").find("entry 0.1 is given twice") != std::string::npos);
  CHECK(refusal("0.1,").find("the list ends with an empty entry") != std::string::npos);
  CHECK(refusal("").find("no entry") != std::string::npos);
  CHECK(refusal("0.1,0.2") == "");
}
