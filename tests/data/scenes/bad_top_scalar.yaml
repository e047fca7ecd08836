# expect: 2: the scene file: expected a mapping of keys, found a single value
just some words
