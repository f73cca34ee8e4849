# Image comparison: pixelmatch-compatible counts, metrics, clusters, diff images.
find_package(tomlplusplus 3.3 REQUIRED)
add_library(phasespace_compare STATIC
  compare.cpp
  diff_image.cpp
  golden_fingerprint.cpp
  golden_manifest.cpp
  golden_report.cpp
  golden_run.cpp
  metrics.cpp
  pixel_diff.cpp
)
target_link_libraries(phasespace_compare PUBLIC phasespace_io PRIVATE tomlplusplus::tomlplusplus Threads::Threads)
