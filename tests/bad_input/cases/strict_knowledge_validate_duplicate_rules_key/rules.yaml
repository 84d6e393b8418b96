rules: []
rules: []
