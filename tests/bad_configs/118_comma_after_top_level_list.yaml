# expect: exit=2 message="a ',' outside [ ] or { }"
# yaml-cpp 0.7 loops forever, allocating, on a top-level flow node followed by a comma.
[1.0, -1.022, 1000.0],
