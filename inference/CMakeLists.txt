# The inference core: pure C++ and Eigen, no I/O (tests/purity_test.sh keeps it so).
add_library(situate_inference STATIC
  domain.cpp
  knowledge.cpp
  term.cpp
  diagnosis.cpp
  decision.cpp
  planning.cpp
  cycle.cpp
  emotion.cpp
)
target_include_directories(situate_inference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(situate_inference PUBLIC Eigen3::Eigen PRIVATE situate_warnings)
