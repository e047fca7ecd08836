# expect: 0: the file is empty (it holds no YAML document)
# status: parse

# nothing else
