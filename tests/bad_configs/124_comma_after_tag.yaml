# expect: exit=2 message="a ',' outside [ ] or { }"
# A tag that a comma ends: yaml-cpp 0.7 reads the comma as a flow entry outside any
# collection, and its LoadAll looped forever on it.
!t
,
