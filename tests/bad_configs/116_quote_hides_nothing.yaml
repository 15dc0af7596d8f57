# expect: exit=2 message="the YAML nesting is deeper than 40 levels"
# An apostrophe inside a plain scalar opens no quote, and a block scalar ends where its
# indentation does: the nesting after both is still counted.
name: it's_not_quoted
note: |
  'this quote is block scalar text
plant: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]
