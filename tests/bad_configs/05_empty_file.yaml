# expect: exit=2 message="the file holds no configuration"
# The file holds nothing but these comments.
