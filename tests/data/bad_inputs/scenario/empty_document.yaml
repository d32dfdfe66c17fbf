# Bad input: a file with only comments.
# expect: <document>: expected a mapping of sections
