// The choice enums' names (core/choice.h): every enumerator's name parses back to it, nothing else
// parses, and the list the schema and messages show is the names in declaration order.

#include "core/choice.h"

#include <gtest/gtest.h>

#include "core/camera_model.h"
#include "core/choices.h"
#include "core/error.h"

namespace eyecatch {
namespace {

template <typename E>
void ExpectRoundTrip() {
  const auto& names = ChoiceNames<E>::kNames;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const E e = static_cast<E>(i);
    EXPECT_EQ(ToString(e), names[i]);
    EXPECT_EQ(Parse<E>(ToString(e)), e) << names[i];
  }
}

TEST(Choice, EveryNameParsesBackToItsEnumerator) {
  ExpectRoundTrip<CameraKind>();
  ExpectRoundTrip<FilterKind>();
  ExpectRoundTrip<NoiseModel>();
}

TEST(Choice, NamesAreTheFilesText) {
  EXPECT_EQ(ToString(CameraKind::kFisheye), "fisheye");
  EXPECT_EQ(ToString(FilterKind::kKf), "kf");
  EXPECT_EQ(ToString(NoiseModel::kImage), "image");
  EXPECT_EQ(ChoiceList<CameraKind>(), "foveated | pinhole | fisheye");
  EXPECT_EQ(ChoiceList<FilterKind>(), "ukf | ekf | kf");
  EXPECT_EQ(ChoiceList<NoiseModel>(), "neural | image");
}

TEST(Choice, OnlyExactNamesParse) {
  EXPECT_FALSE(Parse<FilterKind>("pf"));
  EXPECT_FALSE(Parse<FilterKind>("UKF"));
  EXPECT_FALSE(Parse<FilterKind>("ukf "));
  EXPECT_FALSE(Parse<FilterKind>(""));
  EXPECT_FALSE(Parse<CameraKind>("fisheye9"));
}

TEST(Choice, CameraDescriptionsRefuseAnUnknownModel) {
  EXPECT_EQ(CameraDescription::Parse("pinhole width=8 height=8 fx=8 fy=8 cx=3.5 cy=3.5").model, CameraKind::kPinhole);
  try {
    CameraDescription::Parse("orthographic width=8 height=8");
    FAIL() << "an unknown model parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "model");
    EXPECT_NE(e.problem().find("'orthographic' (foveated | pinhole | fisheye)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace eyecatch
