# Benchmarks: built with WHAM_BUILD_BENCH, never run as timed tests. Each
# prints its figures beside the anchors named in the issues.
