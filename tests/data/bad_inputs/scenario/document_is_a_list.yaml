# Bad input: a list instead of a mapping.
# expect: <document>: expected a mapping of sections
# expect: a list
- robot
- walk
