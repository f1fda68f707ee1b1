#include "embedded_models.h"

#include <gtest/gtest.h>

#include <string>

#include "adapter_error.h"

namespace lfd_mujoco {
namespace {

TEST(EmbeddedModels, TableMatchesLookups) {
  const std::vector<std::string> names = embedded_model_names();
  EXPECT_EQ(names.size(), kNumEmbeddedModels);
  for (size_t i = 0; i < kNumEmbeddedModels; ++i) {
    const EmbeddedModel* e = find_embedded_model(names[i]);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e, &kEmbeddedModels[i]);
    EXPECT_EQ(e->data[e->size], '\0');  // NUL after the bytes
    const std::string text = embedded_model_text(names[i]);
    EXPECT_EQ(text.size(), e->size);
    EXPECT_NE(text.find("<mujoco"), std::string::npos) << names[i];
  }
}

TEST(EmbeddedModels, UnknownFileIsNotFoundListingTheKnownOnes) {
  EXPECT_EQ(find_embedded_model("nope.xml"), nullptr);
  try {
    embedded_model_text("nope.xml");
    ADD_FAILURE();
  } catch (const lfd_adapter::AdapterError& e) {
    EXPECT_EQ(e.status(), LFD_E_NOT_FOUND);
    EXPECT_NE(std::string(e.what()).find("nope.xml"), std::string::npos);
    if (kNumEmbeddedModels > 0) {
      EXPECT_NE(std::string(e.what()).find(kEmbeddedModels[0].name), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace lfd_mujoco
