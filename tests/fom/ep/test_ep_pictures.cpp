// Activation pictures (fields/activation.svg, write_ep_fields): a node that never activated (non-conductive
// tissue, +inf activation time) is drawn grey with a "not activated" legend entry, not in the colour of the
// latest activation time, and the colour scale spans the finite times only.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "fom/ep/ep_driver.hpp"
#include "fom/mesh/surface_picture.hpp"

using namespace heartemu;
namespace fs = std::filesystem;

TEST(EpPictures, NeverActivatedNodesAreGrey) {
  // One cube of six tetrahedra (Kuhn split along the 0-7 diagonal): the six boundary triangles on
  // x = 0, y = 0, z = 0 contain vertex 0 and not vertex 7; the six on x = 1, y = 1, z = 1 contain vertex 7.
  ep::EpResult r;
  r.serial = mesh::structured_box(1e-3, 1e-3, 1e-3, 1, 1, 1, "myocardium");
  ASSERT_EQ(r.serial.n_vertices(), 8u);
  ASSERT_EQ(r.serial.n_triangles(), 12u);
  r.activation_time.assign(8, 1.0);
  r.activation_time[0] = 0.0;
  r.activation_time[7] = std::numeric_limits<double>::infinity();  // never activated
  r.potential.assign(8, -85.0);
  r.vertex_kind.assign(8, ep::IonicKind::ttp06_epi);
  r.vertex_kind[7] = ep::IonicKind::none;
  ep::EpCase c;
  c.ep.output_fields = true;
  const fs::path dir = fs::temp_directory_path() / "heartemu_ep_pictures";
  fs::remove_all(dir);
  ep::write_ep_fields(dir.string(), c, r);
  std::ifstream in(dir / "activation.svg");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string svg = buffer.str();
  ASSERT_FALSE(svg.empty());
  // The first of the two pictures (the whole surface, no clipping).
  const auto second = svg.find("<svg ", svg.find("<svg ", svg.find("<svg ") + 1) + 1);
  const std::string first = svg.substr(0, second);
  const std::regex polygon(R"re(<polygon points="[^"]*" fill="#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})")re");
  int grey = 0, coloured = 0;
  for (auto it = std::sregex_iterator(first.begin(), first.end(), polygon); it != std::sregex_iterator(); ++it) {
    const int red = std::stoi((*it)[1], nullptr, 16), green = std::stoi((*it)[2], nullptr, 16),
              blue = std::stoi((*it)[3], nullptr, 16);
    if (red == green && green == blue) {
      ++grey;
      EXPECT_LE(red, 0x8c);  // kNoValueColour, shaded
    } else {
      ++coloured;
      EXPECT_GT(red, green);  // 2/3 of the scale [0, 1]: towards red
    }
  }
  EXPECT_EQ(grey, 6);
  EXPECT_EQ(coloured, 6);
  // Legend: the scale ends at the latest finite time, and the grey entry is labelled.
  EXPECT_NE(first.find("AT [ms] = 1<"), std::string::npos);
  EXPECT_EQ(first.find("inf"), std::string::npos);
  EXPECT_NE(first.find(std::string("fill=\"") + mesh::kNoValueColour + "\" stroke=\"#333\"/>"), std::string::npos);
  EXPECT_NE(first.find(">not activated</text>"), std::string::npos);
  fs::remove_all(dir);
}
