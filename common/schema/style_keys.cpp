// The keys the styles declare beside their code (common/scene_keys.hpp), collected by the build.
#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_style_keys(std::vector<KeySpec>& keys) {
  keys.insert(keys.end(), std::initializer_list<KeySpec>{
#include "common/style_scene_keys.inc"
                          });
}

}  // namespace coflux::scene::schema
