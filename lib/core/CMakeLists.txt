# core: the error type, the random engine, the one atomic writer, the fault injection points and
# the one text grammar (trim, split, number parse and format), SHA-256. Uses std and fmt only.
add_library(mightysim_core
  src/fault.cpp
  src/io.cpp
  src/sha256.cpp
  src/text.cpp
)
add_library(mightysim::core ALIAS mightysim_core)
mightysim_package_library(mightysim_core)
target_link_libraries(mightysim_core PRIVATE fmt::fmt)
