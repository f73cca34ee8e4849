# Golden image runs: manifests, fingerprints of the rendering environment, baseline sets, runs,
# reports.
add_library(phasespace_golden STATIC
  baselines.cpp
  fingerprint.cpp
  manifest.cpp
  report.cpp
  run.cpp
)
phasespace_include_root(phasespace_golden golden)
target_link_libraries(phasespace_golden PUBLIC phasespace_compare phasespace_toml phasespace_io)
