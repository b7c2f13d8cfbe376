// Configs as hash keys without their text: the same configs config_key() tells apart are told
// apart here, and equal configs hash alike.
#include "core/config_identity.hpp"

#include <gtest/gtest.h>

#include <string>
#include <unordered_set>

namespace slamtune {
namespace {

TEST(ConfigIdentity, EqualConfigsMatchAndEveryDifferenceConfigKeySeesIsSeen) {
  const ConfigIdentityHash hash;
  const ConfigIdentityEqual equal;
  const Config a{{"x", 0.5}, {"n", std::int64_t{3}}, {"mode", std::string("fast")}, {"on", true}};
  const Config same = a;
  EXPECT_TRUE(equal(&a, &same));
  EXPECT_EQ(hash(&a), hash(&same));

  Config other_value = a;
  other_value["x"] = 0.25;
  Config other_type = a;
  other_type["n"] = 3.0;  // config_key: "n=3.0", not "n=3"
  Config other_name = a;
  other_name.erase("on");
  other_name["off"] = true;
  Config fewer = a;
  fewer.erase("mode");
  Config negative_zero = a;
  negative_zero["x"] = -0.0;
  Config zero = a;
  zero["x"] = 0.0;
  const std::vector<const Config*> all = {&a,     &other_value,   &other_type, &other_name,
                                          &fewer, &negative_zero, &zero};
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = 0; j < all.size(); ++j) {
      EXPECT_EQ(equal(all[i], all[j]), i == j) << i << " " << j;
      EXPECT_EQ(equal(all[i], all[j]), config_key(*all[i]) == config_key(*all[j])) << i << " " << j;
    }
  std::unordered_set<const Config*, ConfigIdentityHash, ConfigIdentityEqual> index(all.begin(),
                                                                                   all.end());
  EXPECT_EQ(index.size(), all.size());
  EXPECT_TRUE(index.contains(&same));
}

}  // namespace
}  // namespace slamtune
