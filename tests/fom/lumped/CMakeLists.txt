# Lumped heart tests: pointwise laws, chamber model, parameters (unit); limit cycle, conservation,
# solver agreement, the partitioned scheme against CVODE, the column-E calibration and the seed's
# trends over A-E and LBBB (verification); the shipped calcium tables against a fresh pacing (slow).
# The calcium transients of the default pacing are shipped (fom/lumped/calcium_tables.cpp); others
# are cached in the build folder (lumped.calcium.cache_dir).
heartemu_add_gtest(lumped_test_one_fibre SOURCES test_one_fibre.cpp LINKS heartemu_lumped LABELS unit)
heartemu_add_gtest(lumped_verify_lumped_heart SOURCES verify_lumped_heart.cpp LINKS heartemu_lumped
  LABELS verification)
heartemu_add_gtest(lumped_verify_seed_trends SOURCES verify_seed_trends.cpp LINKS heartemu_lumped
  LABELS verification)
# The two trends the lumped heart does not reproduce (docs/models/lumped_heart.md §7): fails, slow only.
heartemu_add_gtest(lumped_verify_seed_disagreements SOURCES verify_seed_disagreements.cpp LINKS heartemu_lumped
  LABELS slow)
heartemu_add_gtest(lumped_verify_partitioned_scheme SOURCES verify_partitioned_scheme.cpp LINKS heartemu_lumped
  LABELS verification)
heartemu_add_gtest(lumped_verify_calcium_tables SOURCES verify_calcium_tables.cpp LINKS heartemu_lumped
  LABELS slow)
# lumped_beat_series: a diagnostic (always passes): the beat-to-beat biomarkers of CASE (a cases/lumped name)
# with SETS="key=value ..." overrides, BEATS beats; e.g. CASE=rdq20_B BEATS=40 lumped_beat_series.
heartemu_add_gtest(lumped_beat_series SOURCES beat_series.cpp LINKS heartemu_lumped LABELS slow)
# lumped_verify_design_corners: four corners of cases/designs/lumped_rdq20.toml run without a solver
# failure (slow: up to 100 beats each).
heartemu_add_gtest(lumped_verify_design_corners SOURCES verify_design_corners.cpp LINKS heartemu_lumped LABELS slow)
# lumped_verify_series_segments: LV segments in series (docs/models/lumped_heart.md §1): slopes, the
# synchronous consistency with shared stretches, and LBBB lowering EF_LV.
heartemu_add_gtest(lumped_verify_series_segments SOURCES verify_series_segments.cpp LINKS heartemu_lumped
  LABELS verification)
# lumped_verify_cycle_extrapolation: circulation.cycle_extrapolation at column E (fewer beats, closer
# to the converged limit cycle).
heartemu_add_gtest(lumped_verify_cycle_extrapolation SOURCES verify_cycle_extrapolation.cpp LINKS heartemu_lumped
  LABELS verification)
