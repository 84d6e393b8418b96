objects: []
supports: []
