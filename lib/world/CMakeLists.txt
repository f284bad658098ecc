# world: Rect, Pose, the world and robot configs with their validate(), the one cell rule. Uses
# core.
add_library(mightysim_world src/world.cpp)
add_library(mightysim::world ALIAS mightysim_world)
mightysim_package_library(mightysim_world)
target_link_libraries(mightysim_world PUBLIC mightysim::core PRIVATE fmt::fmt)
