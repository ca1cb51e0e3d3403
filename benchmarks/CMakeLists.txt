# Google Benchmark programs: speed targets are measured and reported here, never asserted in
# unit tests.
