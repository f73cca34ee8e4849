# Image comparison: pixelmatch-compatible counts, metrics, clusters, diff images.
add_library(phasespace_compare STATIC
  compare.cpp
  delta_e.cpp
  diff_image.cpp
  metrics.cpp
  pixel_diff.cpp
  ssim.cpp
)
phasespace_include_root(phasespace_compare compare)
target_link_libraries(phasespace_compare PUBLIC phasespace_io)
