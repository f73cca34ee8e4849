# Golden image runs: manifests, fingerprints of the rendering environment, baseline sets, runs,
# reports.
add_library(phasespace_golden STATIC
  approve.cpp
  baselines.cpp
  command_case.cpp
  fingerprint.cpp
  frames_case.cpp
  manifest.cpp
  merge.cpp
  report.cpp
  run.cpp
  side_file.cpp
)
phasespace_include_root(phasespace_golden golden)
# the review tool inlined in every report.html
phasespace_embed(phasespace_review_web review_web FILES
  ${PROJECT_SOURCE_DIR}/assets/web/review.js
  ${PROJECT_SOURCE_DIR}/assets/web/review.css
)
find_package(nlohmann_json 3.10 REQUIRED)
target_link_libraries(phasespace_golden PUBLIC phasespace_compare phasespace_toml phasespace_io
                      PRIVATE nlohmann_json::nlohmann_json phasespace_review_web)
