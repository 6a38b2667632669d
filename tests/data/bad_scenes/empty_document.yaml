# expect-line: 0
# expect: expected a mapping, got nothing
