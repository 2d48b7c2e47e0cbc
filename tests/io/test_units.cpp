// Quantities with units in config files.
#include <gtest/gtest.h>

#include "io/units.hpp"

using namespace talus::io;

TEST(Units, ParsesSiAndScaledUnits) {
  std::string why;
  EXPECT_DOUBLE_EQ(*parse_quantity("14 MPa", Dim::kPressure, &why), 14e6);
  EXPECT_DOUBLE_EQ(*parse_quantity("2cm", Dim::kLength, &why), 0.02);
  EXPECT_DOUBLE_EQ(*parse_quantity("2500 kg/m3", Dim::kDensity, &why), 2500.0);
  EXPECT_DOUBLE_EQ(*parse_quantity("20 %", Dim::kFraction, &why), 0.2);
  EXPECT_DOUBLE_EQ(*parse_quantity("2e7 N/m", Dim::kStiffness, &why), 2e7);
  EXPECT_DOUBLE_EQ(*parse_quantity("40 GPa", Dim::kPressure, &why), 40e9);
  EXPECT_NEAR(*parse_quantity("90 deg", Dim::kAngle, &why), 1.5707963267948966, 1e-15);
  EXPECT_DOUBLE_EQ(*parse_quantity("3", Dim::kLength, &why), 3.0);
}

TEST(Units, RefusesAUnitOfTheWrongQuantity) {
  std::string why;
  EXPECT_FALSE(parse_quantity("2 kg", Dim::kPressure, &why));
  EXPECT_NE(why.find("does not fit"), std::string::npos);
  EXPECT_FALSE(parse_quantity("MPa", Dim::kPressure, &why));
  EXPECT_FALSE(parse_quantity("nan MPa", Dim::kPressure, &why));
  EXPECT_FALSE(parse_quantity("inf", Dim::kLength, &why));
}
